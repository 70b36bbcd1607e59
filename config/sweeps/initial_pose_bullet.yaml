# Sweep `initial_pose_bullet`: the `initial_pose` domain (case IV over initial rx, rz in [-40, 40]
# deg at 0.35 and 0.57 m) on the BULLET plant (the simulated Panda: an initial pose out of reach of
# the inverse kinematics is refused, and so is one where a sensor misses the 0.8 m board, as in
# initial_pose.yaml; joint limits and singularities stop runs), coarser: 10 deg
# steps, 2 x 9 x 9 = 162 points x 4 = 648 point-runs.
sweep:
  case: 4
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: bullet
  design: grid
  seed: 1
  axes:
    - key: initial.distance_m
      values: [0.35, 0.57]
    - key: initial.rx_deg
      range: {start: -40, stop: 40, count: 9}
    - key: initial.rz_deg
      range: {start: -40, stop: 40, count: 9}
