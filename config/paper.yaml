# Case studies of J. Thomas & F. Chaumette, "Stability Analysis of Plane-to-Plane Positioning by
# Proximity-based Control", RA-L 2023, Section IV (Tables I, II, III and case IV).
#
# Units: SI (m, s, rad) unless a key ends in _deg. Frames: F_B robot base (x forward, z up),
# F_E the array frame (Fig. 2: rings parallel to its x-y plane, sensor i at angle alpha_i about z_E
# from x_E, ring i at height d_i along z_E). Every key is checked when loaded (src/casestudy/
# vpCaseConfig.cpp): an unknown key, a wrong type or a value out of range is an error naming the
# file, the key, the value and what is allowed. Any key can be overridden from the command line
# with --set key=value (e.g. --set control.lambda=0.5, --set cases[1].normal_error_deg=5).
#
# These values are fixed across cases: none of them is tuned so that a case shows what the paper
# shows.

# ---------------------------------------------------------------------------------------------
# arrays: the proximity arrays (true extrinsics, Table I). Each entry is named (minimal,
# redundant) and holds:
#   sensors: list of N sensors (3 <= N <= 16), sensor i of the paper = entry i (1-based):
#     r:         ring radius (m), 0 <= r <= 1
#     d:         ring height along z_E (m), |d| <= 1
#     alpha_deg: sensor angle about z_E from x_E (deg), in [-360, 360]; axis n_S = (cos a, sin a, 0)
#     ring:      ring index (integer >= 1), used by per-ring alpha offsets (ring_alpha_offset_deg)
#   C: 3 rows of N numbers, task e = C (delta - delta*) (eq. (9)); optional when N = 3 (then C = I3,
#      eq. (6)); must have rank 3 (checked by SVD).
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
# cases: list of the cases; each entry:
#   id:               positive integer, unique (1..4 here)
#   name:             short name [a-z0-9_-], used in output file names
#   description:      one sentence (free text)
#   normal_error_deg: theta (deg), |theta| < 90: the error on the estimated normal n^_T, a rotation
#                     R_z(theta) about z_E (Section IV-B), applied as normal_estimate says
#   normal_estimate:  where n^_T comes from (optional, default rotated_true):
#     rotated_true:   n^_T = R_z(theta) n_T, n_T the true unit normal in F_E at each step
#     fixed_desired:  n^_T = R_z(theta) n*_T, a constant in F_E (n*_T: the true normal at the desired pose)
#     fixed_in_base:  the true normal at the start turned by theta about z_E of the initial pose,
#                     held constant in the robot base and expressed in F_E through the robot's pose
#     fitted:         R_z(theta) times the normal of the plane fitted to the measured readings with
#                     the estimated extrinsics (vpProximityPlaneEstimator)
#                     rotated_true is the paper's reading: the only one in which the law's normal error
#                     is theta at every instant, as Section IV states it (README, "Where the estimated
#                     normal comes from")
#   model_errors:     per array name (optional; an array not listed has an exact model):
#     alpha_offset_deg:      one offset per sensor (deg, |offset| <= 180): alpha^_i = alpha_i + offset_i
#     ring_alpha_offset_deg: alternatively one offset per ring (deg), given to all its sensors
#                            (at most one of the two; neither means 0)
#     r_scale:               r^_i = r_scale r_i (0 < r_scale <= 10, default 1)
#     d_scale:               d^_i = d_scale d_i (0 < d_scale <= 10, default 1)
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
# control:
#   lambda:      gain (1/s), in (0, 1000] (Section IV: 0.8 for both laws); the bound keeps the twist finite
#   laws:        list of laws run for every case and array: classical (v = -lambda L^+ e, eq. (12),
#                (19)) and/or new (v = -lambda L^- e, Section III-B); non-empty, no repeats
#   period_s:    control period (s), >= robot.physics_dt_s and a multiple of it, <= 0.1.
#                100 Hz: a usual rate for time-of-flight proximity sensors and a Panda velocity
#                interface; lambda * period = 0.008 << 1, so the discrete loop behaves like the
#                continuous law the paper analyses.
#   duration_s:  length of one run (s), > 0 and >= period_s. 10 s = 8 time constants 1/lambda:
#                exp(-8) = 3e-4 of the initial error, far below the 5 mm noise.
#   interaction: where L_e is evaluated: current (at the current readings and normal estimate, as
#                in the paper) or desired (at delta* and the normal estimate, as vpServo::DESIRED)
# ---------------------------------------------------------------------------------------------
control:
  lambda: 0.8
  laws: [classical, new]
  period_s: 0.01
  duration_s: 10.0
  interaction: current

# ---------------------------------------------------------------------------------------------
# sensors: the simulated readings
#   noise_amplitude_m: a >= 0 (m), each measured reading gets uniform noise in [-a, a]
#                      (Section IV: 5 mm)
#   max_range_m:       readings farther than this are lost (m), > desired.distance_m, <= 10.
#                      1 m: above the 50 cm initial readings, typical of time-of-flight sensors.
#   sampling_period_s: a new reading every sampling period (s), > 0, a multiple of
#                      robot.physics_dt_s; equal to the control period (one reading per step)
#   latency_s:         delay between a measurement and its use (s), >= 0, a multiple of
#                      robot.physics_dt_s, < control.duration_s; the paper models none
#   seed:              seed of the noise generator (std::mt19937), integer in [0, 4294967295]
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
#   distance_m: > 0 (m), < sensors.max_range_m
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
#   distance_m: > 0 (m). 0.57 m: the ring sensors, 7 cm from the origin, then read about 50 cm.
#   rx_deg, rz_deg: (-90, 90) (deg). 10 deg each: a moderate misalignment in both tilt
#                   directions, chosen once and kept for every case (not tuned per case).
# ---------------------------------------------------------------------------------------------
initial:
  distance_m: 0.57
  rx_deg: 10
  rz_deg: 10

# ---------------------------------------------------------------------------------------------
# scene: the planar target board, in the base frame F_B (x forward, y lateral, z up).
#   target.position_m: centre of the sensed face in F_B (m), finite, |.| <= 3
#   target.size_m:     (width along x_T, height along y_T) of the board (m), each in (0, 5]
#   target.tilt_deg:   tilt of the board from the horizontal about the base's lateral axis y_B
#                      (deg, |tilt| < 90), its face turned toward the robot: F_T =
#                      Trans(position_m) R_y(-tilt), sensed face +z_T, normal in F_B
#                      (-sin tilt, 0, cos tilt). Section IV: "a planar target at an orientation of
#                      30 deg wrt. the lateral axis of the base frame". The paper does not say from
#                      which reference the 30 deg is counted; we count it from the horizontal. The
#                      other reading (a wall leaning back 30 deg) makes the Panda point its flange
#                      nearly horizontally (joint 6 near 3.1 rad) and was measured to stop case I
#                      at a low-manipulability configuration (sigma_min(fJe) < 0.05) after 2 s: not a
#                      set-up the authors could have used (see docs/differences.md).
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
# robot: the Franka Emika Panda
#   model_file:          robot description, relative to the package root (the repository; when
#                        installed, <prefix>/share/visp_proximity, which has the same layout)
#   q0_rad:              seed of the inverse kinematics of the initial pose (7 values, rad), each
#                        within the Panda's joint limits (Franka documentation, see data/panda.yaml)
#   mount.translation_m: origin of F_E in the flange frame (m), |.| <= 0.5
#   mount.rxyz_deg:      rotation flange -> F_E, R = Rx(a) Ry(b) Rz(c) (deg, ViSP vpRxyzVector);
#                        Rx(-90) gives y_E = -z_flange, so the sensors (alpha 250-290 deg, i.e.
#                        along -y_E) look along the flange axis z, and z_E (ring axis) = y_flange
#   physics_dt_s:        physics step (s), in (0, 0.01]; 1 ms (FrankaSim: 1-3 ms)
#   solver_iterations:   iterations of the projected Gauss-Seidel solver that Bullet falls back to
#                        when the direct MLCP (Dantzig) solver, the simulator's default, fails on a
#                        step (rare without contact), integer in [1, 1000]; 50: 2.5e-7 rad/s
#                        velocity-tracking error at 1 ms (test_sim_robot)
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
# stop: how a run is classified (always on the noise-free task error |e| = ||C (delta - delta*)||
# from the true readings)
#   convergence_threshold_m: converged when |e| < threshold (m, > 0) ...
#   convergence_hold_s:      ... during the last hold seconds of the run (s, > 0, <= duration_s);
#                            5 mm = the noise amplitude, held 1 s = 100 control steps
#   divergence_factor:       diverged when |e| > factor |e(0)| (> 1), or when a true reading is
#                            lost (out of range) or the robot reaches a joint limit; a divergence
#                            ends the run
#   end_on_convergence:      true: end the run once converged; false: run control.duration_s
#                            (figures span the whole duration)
# ---------------------------------------------------------------------------------------------
stop:
  convergence_threshold_m: 0.005
  convergence_hold_s: 1.0
  divergence_factor: 3.0
  end_on_convergence: false

# ---------------------------------------------------------------------------------------------
# output:
#   dir: folder of the CSV files and plots, relative to the working directory (non-empty)
# ---------------------------------------------------------------------------------------------
output:
  dir: results
