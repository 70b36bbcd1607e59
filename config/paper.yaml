# Case studies of J. Thomas & F. Chaumette, "Stability Analysis of Plane-to-Plane Positioning by
# Proximity-based Control", RA-L 2023, Section IV (Tables I, II, III and case IV).
#
# Units: SI (m, s, rad) unless a key ends in _deg. Frames: F_B robot base (x forward, z up),
# F_E the array frame (Fig. 2: rings parallel to its x-y plane, sensor i at angle alpha_i about z_E
# from x_E, ring i at height d_i along z_E). Every key is checked when loaded
# (src/casestudy/vpCaseConfig.cpp): an unknown key, a wrong type or a value out of range is an
# error naming the file, the key, the value and what is allowed. Any key can be overridden from the
# command line with --set key=value (e.g. --set control.lambda=0.5, --set
# cases[1].normal_error_deg=5).
#
# The key lists between "# schema:... begin" and "# schema:... end" are generated from the
# loader's schema (type, allowed values, unit, default, meaning), so they say exactly what is
# checked: scripts/update_schema_docs.sh regenerates them (with the README's tables), and a
# test fails when they differ. The comments around them say why each value is chosen.
#
# These values are fixed across cases: none of them is tuned so that a case shows what the paper
# shows.
#
# Checked across keys, after each key's own type and range:
# schema:rules begin
#   - control.period_s and sensors.sampling_period_s are multiples of robot.physics_dt_s;
#     sensors.latency_s is 0 or a multiple of it
#   - control.duration_s >= control.period_s; sensors.latency_s < control.duration_s;
#     stop.convergence_hold_s <= control.duration_s
#   - control.secondary_task other than none needs control.command = joint_velocities
#   - desired.distance_m < sensors.max_range_m
#   - every true sensor faces the plane at the desired pose (180 < alpha_deg < 360 mod 360) with a
#     desired reading in (0, sensors.max_range_m)
#   - case ids and names are unique; every estimated sensor faces the estimated plane at the desired
#     pose (180 < alpha^ - theta < 360 mod 360)
# schema:rules end

# ---------------------------------------------------------------------------------------------
# arrays: the proximity arrays (true extrinsics, Table I), by name: minimal (e_m, eq. (6)) and
# redundant (e_r, with the matrix C of eq. (9)).
# schema:arrays begin
#   <name>.sensors: list, 3 to 16 entries; required. sensors {r, d, alpha_deg, ring}; sensor i of
#       the paper = entry i
#   <name>.sensors[i].r: number, in [0, 1]; m; required. ring radius
#   <name>.sensors[i].d: number, in [-1, 1]; m; required. ring height along z_E
#   <name>.sensors[i].alpha_deg: number, in [-360, 360]; deg; required. sensor angle about z_E from
#       x_E; axis n_S = (cos a, sin a, 0)
#   <name>.sensors[i].ring: an integer in [1, 16]; default 1. ring index, for per-ring alpha offsets
#   <name>.C: list, 3 rows of N numbers in [-1e6, 1e6], rank 3 (SVD); optional for N = 3 (then I3);
#       optional. combination matrix: e = C (delta - delta*), eq. (9)
# schema:arrays end
# ---------------------------------------------------------------------------------------------
arrays:
  minimal:
    # Table I, e_m: 1 = 250 deg and 2 = 290 deg on ring 1 (d = 5.5 cm), 3 = 270 deg on ring 2
    # (d = -5.5 cm), r = 7 cm on both rings.
    sensors:
      - {r: 0.07, d: 0.055, alpha_deg: 250, ring: 1}
      - {r: 0.07, d: 0.055, alpha_deg: 290, ring: 1}
      - {r: 0.07, d: -0.055, alpha_deg: 270, ring: 2}
  redundant:
    # Table I, e_r: 1 = 250, 2 = 290 on ring 1; 3 = 250, 4 = 290 on ring 2; so that eq. (9)'s C
    # applies as printed.
    sensors:
      - {r: 0.07, d: 0.055, alpha_deg: 250, ring: 1}
      - {r: 0.07, d: 0.055, alpha_deg: 290, ring: 1}
      - {r: 0.07, d: -0.055, alpha_deg: 250, ring: 2}
      - {r: 0.07, d: -0.055, alpha_deg: 290, ring: 2}
    C:
      - [1, -1, 1, -1]
      - [1, 1, -1, -1]
      - [1, 1, 1, 1]

# ---------------------------------------------------------------------------------------------
# cases: the paper's four error cases (Section IV-A to IV-D); the keys of each entry:
# schema:cases begin
#   id: an integer in [1, 1000]; required. case id, unique (the paper: 1..4); selects the case
#       (--case)
#   name: name, 1 to 64 characters among a-z 0-9 _ -; required. short name, unique, used in output
#       names
#   description: a text of 1 to 500 characters; optional. one sentence
#   estimated_array_file: a text of 1 to 4096 characters; a readable file whose arrays are arrays of
#       this configuration with the same sensor count and C; optional. an arrays file (the format of
#       arrays:, e.g. vpprox_calibrate's calibrated_array.yaml), relative to the working directory:
#       its arrays are this case's estimated models, in place of model_errors for them
#   normal_error_deg: number, in (-90, 90); deg; default 0. theta: the error on n^_T, a rotation
#       R_z(theta) about z_E (Section IV-B)
#   normal_estimate: name, one of rotated_true, fixed_desired, fixed_in_base, fitted; default
#       rotated_true. where n^_T comes from (README, the four readings of theta)
#   model_errors: map of names, 0 to 16 named entries; optional. the estimated model's errors, per
#       array name; an array not listed has an exact model
#   model_errors.<array>.alpha_offset_deg: list, N offsets (one per sensor) in [-180, 180]; deg;
#       optional. alpha^_i = alpha_i + offset_i (default 0)
#   model_errors.<array>.ring_alpha_offset_deg: list, one offset per ring in [-180, 180]; not with
#       alpha_offset_deg; deg; optional. the same offset for every sensor of a ring
#   model_errors.<array>.r_scale: number, in (0, 10]; default 1. r^_i = r_scale r_i
#   model_errors.<array>.d_scale: number, in (0, 10]; default 1. d^_i = d_scale d_i
# schema:cases end
# normal_estimate, the four readings of theta (README, "Where the estimated normal comes from"):
#   rotated_true:  n^_T = R_z(theta) n_T, n_T the true unit normal in F_E at each step
#   fixed_desired: n^_T = R_z(theta) n*_T, a constant in F_E (n*_T: the true normal at the desired pose)
#   fixed_in_base: the true normal at the start turned by theta about z_E of the initial pose,
#                  held constant in the robot base and expressed in F_E through the robot's pose
#   fitted:        R_z(theta) times the normal of the plane fitted to the measured readings with
#                  the estimated extrinsics (vpProximityPlaneEstimator)
# rotated_true is the paper's reading: the only one in which the law's normal error is theta at
# every instant, as Section IV states it.
# The estimated model's readings are the measured (noisy) ones; the true model's are the
# noise-free ones (used for the closed-loop matrices M_p, M_n of eq. (28)-(29) and the criterion
# min{O_i - rho_i} of eq. (18), (33), (37)).
# ---------------------------------------------------------------------------------------------
cases:
  - id: 1
    name: perfect
    description: "Case I (Section IV-A): perfect model."
    normal_error_deg: 0
    normal_estimate: rotated_true
    model_errors:
      minimal:   {alpha_offset_deg: [0, 0, 0], r_scale: 1.0, d_scale: 1.0}
      redundant: {alpha_offset_deg: [0, 0, 0, 0], r_scale: 1.0, d_scale: 1.0}
  - id: 2
    name: all_errors
    description: "Case II (Section IV-B, Table II): errors on all parameters."
    normal_error_deg: 10
    normal_estimate: rotated_true
    model_errors:
      # +10 deg on ring 1 (sensors 1, 2), -10 deg on ring 2 (sensor 3, or 3 and 4).
      minimal:   {alpha_offset_deg: [10, 10, -10], r_scale: 1.2, d_scale: 1.2}
      redundant: {alpha_offset_deg: [10, 10, -10, -10], r_scale: 1.2, d_scale: 1.2}
  - id: 3
    name: extrinsic_errors
    description: "Case III (Section IV-C, Table III): errors on the extrinsic parameters only."
    normal_error_deg: 0
    normal_estimate: rotated_true
    model_errors:
      minimal:   {alpha_offset_deg: [18, 18, -18], r_scale: 1.2, d_scale: 1.2}
      redundant: {alpha_offset_deg: [18, 18, -18, -18], r_scale: 1.2, d_scale: 1.2}
  - id: 4
    name: normal_error
    description: "Case IV (Section IV-D): surface normal error only, exact extrinsics."
    normal_error_deg: 27
    normal_estimate: rotated_true
    model_errors:
      minimal:   {alpha_offset_deg: [0, 0, 0], r_scale: 1.0, d_scale: 1.0}
      redundant: {alpha_offset_deg: [0, 0, 0, 0], r_scale: 1.0, d_scale: 1.0}

# ---------------------------------------------------------------------------------------------
# control: the control law.
# schema:control begin
#   lambda: number, in (0, 1000]; 1/s; required. gain (Section IV: 0.8); at most 1000: lambda T
#       stays <= 1 for T = 1 ms, and the twist -lambda L^+ e and its norm stay finite
#   laws: list, 1 or 2 of classical, new, no repeats; default [classical, new]. laws run for every
#       case and array: classical v = -lambda L^+ e, new v = -lambda L^- e
#   period_s: number, in (0, 0.1]; a multiple of robot.physics_dt_s; s; required. control period
#       (100 Hz)
#   duration_s: number, in (0, 3600]; >= control.period_s; s; required. length of one run
#   interaction: name, one of current, desired; default current. where L_e is evaluated (as
#       vpServo's CURRENT / DESIRED)
#   command: name, one of twist, joint_velocities; default twist. twist: the robot resolves the
#       twist of F_E at every physics step (the paper's setting); joint_velocities: the law computes
#       q_dot from eJe (vpServo's EYEINHAND_L_cVe_eJe), held for one period (bullet plant only)
#   secondary_task: name, one of none, joint_limits; default none. joint_limits: ViSP's joint-limit
#       avoidance projected in the null space of J = L_e eJe
# schema:control end
# lambda = 0.8 for both laws is Section IV's. period_s = 10 ms (100 Hz): a usual rate for
# time-of-flight proximity sensors and a Panda velocity interface; lambda * period = 0.008 << 1, so
# the discrete loop behaves like the continuous law the paper analyses. duration_s = 10 s = 8 time
# constants 1/lambda: exp(-8) = 3e-4 of the initial error, far below the 5 mm noise.
# ---------------------------------------------------------------------------------------------
control:
  lambda: 0.8
  laws: [classical, new]
  period_s: 0.01
  duration_s: 10.0
  interaction: current

# ---------------------------------------------------------------------------------------------
# sensors: the simulated readings.
# schema:sensors begin
#   noise_amplitude_m: number, in [0, 0.1]; m; required. uniform noise in [-a, a] on each measured
#       reading
#   max_range_m: number, in (0, 10]; > desired.distance_m and every desired reading; m; required.
#       readings beyond are lost
#   sampling_period_s: number, in (0, 1]; a multiple of robot.physics_dt_s; s; required. a new
#       reading every sampling period
#   latency_s: number, in [0, 1]; 0 or a multiple of robot.physics_dt_s, < control.duration_s; s;
#       default 0. delay between a measurement and its use (the paper: none)
#   seed: an integer in [0, 4294967295]; required. seed of the noise generator (std::mt19937): same
#       seed, same CSV bytes
# schema:sensors end
# 5 mm of noise is Section IV's. max_range_m = 1 m: above the 50 cm initial readings, typical of
# time-of-flight sensors. One reading per control step (sampling period = control period); the
# paper models no latency.
# ---------------------------------------------------------------------------------------------
sensors:
  noise_amplitude_m: 0.005
  max_range_m: 1.0
  sampling_period_s: 0.01
  latency_s: 0.0
  seed: 1

# ---------------------------------------------------------------------------------------------
# desired: the desired pose (Section IV): F_E parallel to the plane, its origin at distance_m
# from it along F_E's y axis (the plane is y_E = -distance_m, n_T = (0, 1, 0) in F_E); the desired
# readings delta* follow from the array's true extrinsics.
# schema:desired begin
#   distance_m: number, in (0, 10]; < sensors.max_range_m; m; required. F_E parallel to the plane at
#       this distance along y_E
# schema:desired end
# ---------------------------------------------------------------------------------------------
desired:
  distance_m: 0.20

# ---------------------------------------------------------------------------------------------
# initial: the initial pose of F_E (Section IV: "the proximity signal readings are near 50 cm"),
# relative to the desired pose: moved back along y_E until its origin is distance_m from the plane,
# then turned by rx_deg about x_E and rz_deg about z_E (the two rotations the task controls; a
# turn about y_E, the plane normal, would change nothing the sensors see). The joint
# configuration is the inverse kinematics of that pose, started from robot.q0_rad; the run is
# refused (no file written) when it is not reachable within the joint limits.
# schema:initial begin
#   distance_m: number, in (0, 10]; m; required. the desired pose moved back to this distance from
#       the plane (readings near 50 cm) ...
#   rx_deg: number, in (-90, 90); deg; required. ... turned about x_E ...
#   rz_deg: number, in (-90, 90); deg; required. ... and about z_E; reached by inverse kinematics
#       from robot.q0_rad
# schema:initial end
# distance_m = 0.57 m: the ring sensors, 7 cm from the origin, then read about 50 cm. rx_deg =
# rz_deg = 10 deg: a moderate misalignment in both tilt directions, chosen once and kept for every
# case (not tuned per case).
# ---------------------------------------------------------------------------------------------
initial:
  distance_m: 0.57
  rx_deg: 10
  rz_deg: 10

# ---------------------------------------------------------------------------------------------
# scene: the planar target board, in the base frame F_B (x forward, y lateral, z up).
# schema:scene begin
#   target.position_m: 3 numbers in [-3, 3]; m; required. centre of the board's face in the base
#       frame
#   target.size_m: 2 numbers in (0, 5]; m; required. board width and height
#   target.tilt_deg: number, in (-90, 90); deg; required. tilt from the horizontal about the base's
#       lateral axis, face toward the robot: normal (-sin t, 0, cos t)
# schema:scene end
# The board's frame is F_T = Trans(position_m) R_y(-tilt), its sensed face +z_T, its normal in F_B
# (-sin tilt, 0, cos tilt), the face turned toward the robot. Section IV: "a planar target at an
# orientation of 30 deg wrt. the lateral axis of the base frame". The paper does not say from
# which reference the 30 deg is counted; we count it from the horizontal. The other reading (a
# wall leaning back 30 deg) makes the Panda point its flange nearly horizontally (joint 6 near
# 3.1 rad) and was measured to stop case I at a low-manipulability configuration
# (sigma_min(fJe) < 0.05) after 2 s: not a set-up the authors could have used (see
# docs/differences.md).
# The face centre (0.60, 0, 0.25) puts the desired pose (20 cm above the face) and the initial
# pose (57 cm) in the middle of the Panda's workspace with the flange pointing down and forward;
# the 0.8 m x 0.8 m board keeps every ray on it and its lower edge 5 cm above the base plane.
# ---------------------------------------------------------------------------------------------
scene:
  target:
    position_m: [0.60, 0.0, 0.25]
    size_m: [0.8, 0.8]
    tilt_deg: 30

# ---------------------------------------------------------------------------------------------
# robot: the Franka Emika Panda.
# schema:robot begin
#   model_file: a text of 1 to 4096 characters; relative to the repository root (or the installed
#       data's root): no leading /, no ..; required. robot data file (kinematics, limits, dynamics,
#       capsules)
#   q0_rad: 7 numbers: in [-2.8973, 2.8973]; in [-1.7628, 1.7628]; in [-2.8973, 2.8973]; in
#       [-3.0718, -0.0698]; in [-2.8973, 2.8973]; in [-0.0175, 3.7525]; in [-2.8973, 2.8973]; rad;
#       required. seed of the inverse kinematics of the initial pose, within the Panda's joint
#       limits
#   mount.translation_m: 3 numbers in [-0.5, 0.5]; m; required. origin of F_E in the flange frame
#   mount.rxyz_deg: 3 numbers in [-360, 360]; deg; required. rotation flange -> F_E, R = Rx Ry Rz
#   physics_dt_s: number, in (0, 0.01]; s; required. physics step (1 kHz)
#   solver_iterations: an integer in [1, 1000]; required. iterations of the PGS solver Bullet falls
#       back to when the direct MLCP solver fails on a step
#   ik_seed: name, one of q0, max_margin; default q0. initial joints: the IK solution from
#       robot.q0_rad, or the one with the largest joint-limit margin among those from q0 and 24
#       fixed seeds
# schema:robot end
# model_file is relative to the package root: the repository, or when installed
# <prefix>/share/visp_proximity, which has the same layout. mount.rxyz_deg: R = Rx(a) Ry(b) Rz(c)
# (ViSP vpRxyzVector); Rx(-90) gives y_E = -z_flange, so the sensors (alpha 250-290 deg, i.e. along
# -y_E) look along the flange axis z, and z_E (ring axis) = y_flange. physics_dt_s = 1 ms
# (FrankaSim: 1-3 ms). solver_iterations = 50: 2.5e-7 rad/s velocity-tracking error at 1 ms
# (test_sim_robot); Bullet uses them only when the direct MLCP (Dantzig) solver, the simulator's
# default, fails on a step (rare without contact).
# ---------------------------------------------------------------------------------------------
robot:
  model_file: data/panda.yaml
  # Seed of the inverse kinematics of the initial pose (see initial:): an elbow-up configuration
  # with the flange pointing forward and down, within the joint limits.
  q0_rad: [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785]
  mount:
    translation_m: [0.0, 0.0, 0.05]
    rxyz_deg: [-90, 0, 0]
  physics_dt_s: 0.001
  solver_iterations: 50

# ---------------------------------------------------------------------------------------------
# stop: how a run is classified, always on the noise-free task error |e| = ||C (delta - delta*)||
# from the true readings. A run also diverges, and ends, when a true reading is lost (out of range)
# or the robot reaches a joint limit.
# schema:stop begin
#   convergence_threshold_m: number, in (0, 1]; m; required. converged when every |e_true_i| is
#       below ...
#   convergence_hold_s: number, > 0 (finite); <= control.duration_s; s; required. ... during the
#       last hold seconds of the run
#   divergence_factor: number, in (1, 1000000); required. diverged when ||e_true|| > factor
#       ||e_true(0)||
#   end_on_convergence: boolean, true or false; default false. end a run as soon as it has converged
#       (else run control.duration_s)
# schema:stop end
# 5 mm = the noise amplitude, held 1 s = 100 control steps. Runs do not end on convergence, so that
# the figures span the whole duration.
# ---------------------------------------------------------------------------------------------
stop:
  convergence_threshold_m: 0.005
  convergence_hold_s: 1.0
  divergence_factor: 3.0
  end_on_convergence: false

# ---------------------------------------------------------------------------------------------
# output: where the results go.
# schema:output begin
#   dir: a text of 1 to 4096 characters; required. folder of the CSV files and plots, relative to
#       the working directory (-o overrides it)
# schema:output end
# ---------------------------------------------------------------------------------------------
output:
  dir: results
