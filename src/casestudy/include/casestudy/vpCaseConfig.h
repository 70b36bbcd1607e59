// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseConfig.h
  \brief Configuration of the case studies of Thomas & Chaumette, RA-L 2023, Section IV
  (Tables I-III and case IV), loaded from YAML (`config/paper.yaml`) and validated.

  Plain data: no ViSP, Bullet or yaml-cpp type in this header. Every number is in SI units
  (m, s, rad) except where the member name says `_deg`. Every key of the YAML file is checked
  when it is loaded (type, range, unknown keys with a suggestion); any problem throws a
  vpConfigError whose message names the file, the key, the value and what is allowed.

  \code
  vpCaseConfig cfg = loadCaseConfig(VPPROX_CONFIG_DIR "/paper.yaml");
  applyOverride(cfg, "control.lambda", "0.5");     // --set control.lambda=0.5, re-validated
  const vpCaseArrayConfig &a = cfg.array("minimal");
  std::vector<vpCaseSensorExtrinsics> est = cfg.cases[1].estimatedExtrinsics(a);   // Table II
  \endcode
*/
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

/*! Error in a configuration file or override: the message names the file (and line when known),
    the key, the value and what is allowed, e.g.
    `config/paper.yaml:42: key 'control.lambda': value -1 is out of range; allowed: > 0 (finite)`. */
class vpConfigError : public std::runtime_error
{
public:
  explicit vpConfigError(const std::string &msg) : std::runtime_error(msg) {}
};

/*! Extrinsic parameters of one sensor (Fig. 2), mirroring vpRingExtrinsics of the servo library:
    ring radius r (m, >= 0), ring height d along z of F_E (m), angle alpha about z of F_E from its
    x axis (rad). The sensor axis is n_S = (cos alpha, sin alpha, 0) in F_E (eq. (8)). */
struct vpCaseSensorExtrinsics {
  double r{0.0};
  double d{0.0};
  double alpha{0.0};
  int ring{1}; //!< ring index (1-based), used by per-ring alpha offsets
};

/*! One proximity array: N sensors (3 <= N <= 16) and the 3xN combination matrix C of e = C (delta -
    delta*) (eq. (6) with C = I3 for N = 3, eq. (9) otherwise). C has full rank 3. */
struct vpCaseArrayConfig {
  std::string name;                            //!< key under `arrays:` (e.g. "minimal")
  std::vector<vpCaseSensorExtrinsics> sensors; //!< true extrinsics (Table I), sensor i = index i-1
  std::vector<std::vector<double>> C;          //!< 3 rows of N entries
};

/*! Model errors of the estimated model for one array (Tables II, III): the estimated extrinsics are
    alpha^_i = alpha_i + alpha_offset_i, r^_i = r_scale r_i, d^_i = d_scale d_i. */
struct vpCaseModelError {
  std::vector<double> alpha_offset_deg; //!< one per sensor of the array (deg)
  double r_scale{1.0};
  double d_scale{1.0};
};

/*! Where the estimated normal n^_T of the law comes from (issue 12: the paper's theta read four
    ways). theta is the case's normal_error_deg, R_z the rotation about z of F_E.
    - rotatedTrue: n^_T = R_z(theta) n_T, n_T the true current normal in F_E, at every step (the
      literal reading of Section IV-B: a constant error epsilon = |n_T x n^_T| = |sin theta|);
    - fixedDesired: n^_T = R_z(theta) n*_T, a constant in F_E, n*_T the true normal in F_E at the
      desired pose (a system that only knows the normal it expects at the goal);
    - fixedInBase: a constant in the robot base F_0, the true normal at the start turned by theta
      about z_E of the initial pose, expressed in F_E at every step through the robot's measured
      pose (a plane known once, in the world);
    - fitted: R_z(theta) times the normal of the plane fitted to the measured readings with the
      estimated extrinsics (vpProximityPlaneEstimator): no knowledge of the plane at all. */
enum class vpNormalEstimate { rotatedTrue, fixedDesired, fixedInBase, fitted };
/*! The names in files: "rotated_true", "fixed_desired", "fixed_in_base", "fitted". */
const char *toString(vpNormalEstimate e);
/*! The four names, in the order of the enum. */
const std::vector<std::string> &vpNormalEstimateNames();
/*! The value named \p name, or nullopt. */
std::optional<vpNormalEstimate> parseNormalEstimate(const std::string &name);

/*! One case of Section IV. */
struct vpCaseDefinition {
  int id{0};               //!< 1..4 in the paper
  std::string name;        //!< short name (used for output folders)
  std::string description; //!< one sentence
  /*! theta (deg): the estimated normal is n^_T = R_z(theta) n_T, n_T the true unit normal of the
      plane in F_E at each step, R_z about the z axis of F_E (Section IV-B). |theta| < 90. */
  double normal_error_deg{0.0};
  /*! How theta is applied (key normal_estimate; default rotated_true). */
  vpNormalEstimate normal_estimate{vpNormalEstimate::rotatedTrue};
  /*! Per array name; an array not listed has an exact estimated model. */
  std::vector<std::pair<std::string, vpCaseModelError>> model_errors;
  /*! Key estimated_array_file: an arrays file whose arrays are this case's estimated models (in place
      of model_errors for them); empty when not given. */
  std::string estimated_array_file;
  std::vector<vpCaseArrayConfig> estimated_arrays;  //!< the arrays read from estimated_array_file

  /*! The model error of array \p arrayName (an exact one if not listed). */
  vpCaseModelError modelError(const std::string &arrayName, std::size_t nSensors) const;
  /*! The estimated extrinsics of \p array under this case (rad, m). */
  std::vector<vpCaseSensorExtrinsics> estimatedExtrinsics(const vpCaseArrayConfig &array) const;
};

/*! Control law of Section III: classical v = -lambda L^+ e (eq. (12), (19)) or new
    v = -lambda L^- e (Section III-B). */
enum class vpCaseLaw { classical, newLaw };
/*! Where the interaction matrix is evaluated (ViSP convention): at the current readings and
    normal estimate, or at the desired ones (vpServoProximity::CURRENT / DESIRED). */
enum class vpCaseInteraction { current, desired };
/*! What the law outputs: the twist of F_E (resolved into joint velocities by the robot at every
    physics step, the paper's setting) or joint velocities computed by the law itself from the
    robot Jacobian (vpServoProximity::computeJointControlLaw, as vpServo's EYEINHAND_L_cVe_eJe),
    held for one control period. */
enum class vpCaseCommand { twist, joint_velocities };
/*! A secondary task in the null space of the proximity task (joint-space command only): none, or
    joint-limit avoidance (vpServoProximity::computeJointLimitAvoidance, ViSP's formulation with
    its default thresholds rho = 0.1, rho1 = 0.3, lambda_tune = 0.7). */
enum class vpCaseSecondaryTask { none, joint_limits };
/*! How the initial joint configuration is chosen among the inverse-kinematics solutions of the
    initial pose: the one reached from robot.q0_rad, or the one with the largest joint-limit margin
    among those reached from q0_rad and from a fixed set of seeds (vpCaseScene). */
enum class vpCaseIkSeed { q0, max_margin };

struct vpCaseControlConfig {
  double lambda{0.8};                //!< gain (> 0), Section IV
  std::vector<vpCaseLaw> laws;       //!< laws run for every case and array
  double period_s{0.01};             //!< control period (s)
  double duration_s{10.0};           //!< length of one run (s)
  vpCaseInteraction interaction{vpCaseInteraction::current};
  vpCaseCommand command{vpCaseCommand::twist};                    //!< optional key, default twist
  vpCaseSecondaryTask secondary_task{vpCaseSecondaryTask::none};  //!< optional key, default none
};

struct vpCaseSensorsConfig {
  double noise_amplitude_m{0.005}; //!< uniform noise in [-a, a] (m) on every measured reading
  double max_range_m{1.0};         //!< readings beyond are lost (m)
  double sampling_period_s{0.01};  //!< a new reading every sampling period (s)
  double latency_s{0.0};           //!< delay between a measurement and its use (s)
  std::uint32_t seed{0};           //!< seed of the noise generator (std::mt19937)
};

struct vpCaseSceneConfig {
  /*! The target board in the base frame F_B: a rectangle of size_m = (width along x_T, height
      along y_T) centred on position_m, the horizontal plane turned by tilt_deg about the base's
      lateral axis y_B so that its face turns toward the robot: F_T = Trans(position_m) R_y(-tilt),
      sensed face +z_T, normal in F_B (-sin tilt, 0, cos tilt). */
  double position_m[3]{0.0, 0.0, 0.0};
  double size_m[2]{0.0, 0.0};
  double tilt_deg{30.0};
};

struct vpCaseRobotConfig {
  std::string model_file;       //!< robot description, relative to the package root (vpPackagePaths.h) or absolute
  double q0_rad[7]{};           //!< initial joint configuration (rad), within the Panda limits
  double mount_translation_m[3]{}; //!< origin of F_E in the flange frame (m)
  double mount_rxyz_deg[3]{};   //!< flange->F_E rotation R = Rx Ry Rz (deg, vpRxyzVector convention)
  double physics_dt_s{0.001};   //!< physics step (s)
  int solver_iterations{50};    //!< constraint solver iterations per step
  vpCaseIkSeed ik_seed{vpCaseIkSeed::q0}; //!< optional key, default q0
};

struct vpCaseStopConfig {
  double convergence_threshold_m{0.005}; //!< converged: noise-free |e| below this ...
  double convergence_hold_s{1.0};        //!< ... for the last hold seconds of the run
  double divergence_factor{3.0};         //!< diverged: noise-free |e| > factor |e(0)| (> 1)
  bool end_on_convergence{false};        //!< stop the run once converged (else run duration_s)
};

/*! The initial pose of F_E, relative to the desired one (Section IV: "readings near 50 cm"): the
    desired pose moved back along y_E to distance_m from the plane, then turned by rx_deg about
    x_E and rz_deg about z_E (the two rotations the task controls). The initial joint
    configuration is its inverse kinematics from robot.q0_rad (the seed). */
struct vpCaseInitialConfig {
  double distance_m{0.57};  //!< > 0 (m)
  double rx_deg{10.0};      //!< (-90, 90) (deg)
  double rz_deg{10.0};      //!< (-90, 90) (deg)
};

/*! The whole, validated configuration. */
struct vpCaseConfig {
  std::vector<vpCaseArrayConfig> arrays;
  std::vector<vpCaseDefinition> cases;
  vpCaseControlConfig control;
  vpCaseSensorsConfig sensors;
  double desired_distance_m{0.20}; //!< desired pose: F_E parallel to the plane at this distance along y_E
  vpCaseInitialConfig initial;
  vpCaseSceneConfig scene;
  vpCaseRobotConfig robot;
  vpCaseStopConfig stop;
  std::string output_dir{"results"};

  std::string source_name; //!< the file name (or the name given to loadCaseConfigFromString)
  std::string source_text; //!< the YAML text, kept to re-validate after overrides
  std::vector<std::pair<std::string, std::string>> overrides; //!< applied (key, value), in order

  /*! \throw vpConfigError if there is no array \p name (naming the closest). */
  const vpCaseArrayConfig &array(const std::string &name) const;
  /*! \throw vpConfigError if there is no case \p id. */
  const vpCaseDefinition &caseById(int id) const;
};

/*! Reads an arrays file (the `arrays:` section of a configuration alone, e.g. vpprox_calibrate's
    calibrated_array.yaml) with the configuration's own keys and checks. \throw vpConfigError naming
    the file, the key and what is allowed. */
std::vector<vpCaseArrayConfig> vpLoadArraysFile(const std::string &path);

/*! Loads and validates \p path. \throw vpConfigError (unreadable file, YAML syntax error with its
    line, wrong type, value out of range, missing or unknown key). */
vpCaseConfig loadCaseConfig(const std::string &path);
/*! Same from a text; \p name is used in the messages in place of a file name. */
vpCaseConfig loadCaseConfigFromString(const std::string &text, const std::string &name);
/*! Sets \p key (dotted path, list entries by index: `arrays.minimal.sensors.0.r` or
    `cases[1].normal_error_deg`) to \p value (parsed as YAML, e.g. "0.5", "[1, 2]") and re-validates
    the whole configuration as if the file held that value. \p cfg is unchanged if it throws.
    \throw vpConfigError naming the key, the value and what is allowed. */
void applyOverride(vpCaseConfig &cfg, const std::string &key, const std::string &value);
/*! Parses one `--set key=value` argument and applies it. \throw vpConfigError if there is no '='. */
void applyOverride(vpCaseConfig &cfg, const std::string &assignment);
/*! Applies every `key=value` of \p assignments (the --set options) to the document first, then
    validates the whole once: the order of the options does not matter, and two values valid only
    together are accepted (the last one wins for the same key). \p cfg is unchanged if it throws. */
void applyOverrides(vpCaseConfig &cfg, const std::vector<std::string> &assignments);

/*! The configuration reference generated from the schema (the table of README.md between the
    markers `<!-- schema:config begin -->` and `<!-- schema:config end -->`). */
std::string vpCaseConfigSchemaMarkdown();
/*! The key names and value names of the schema (the fuzz dictionary's entries). */
std::vector<std::string> vpCaseConfigFuzzWords();
/*! The configuration text \p text (file \p name) with its comment blocks generated from the schema
    (`# schema:<section> begin` ... `# schema:<section> end`, one per top-level key, and
    `# schema:rules` for the cross-key rules) regenerated. \throw vpConfigError when a block's
    markers are missing. */
std::string vpCaseConfigUpdateComments(const std::string &text, const std::string &name);
/*! [lo, hi] of the integer key \p path of the schema (e.g. "cases[].id"), for the command lines. */
std::pair<long long, long long> vpCaseConfigIntegerRange(const std::string &path);

/*! Panda joint limits (rad) from the Franka documentation (shared/reference/panda-and-bullet.md). */
extern const double kPandaQMin[7];
extern const double kPandaQMax[7];

/*! Levenshtein distance (used for "did you mean" suggestions). */
std::size_t vpEditDistance(const std::string &a, const std::string &b);
