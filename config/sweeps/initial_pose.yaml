# Sweep `initial_pose` (issue 13): the convergence domain of each law in case IV (normal error
# 27 deg, exact extrinsics) over the initial orientation, rx and rz from -40 to 40 deg in 4 deg
# steps, at two initial distances (0.35 m and the paper's 0.57 m). An initial pose where a sensor
# does not see the board is refused by the configuration and recorded as such: with the paper's
# 0.8 m board the sensed domain is the central part of the map (at 0.57 m about |rz| <= 12 deg,
# |rx| <= 28 deg; wider at 0.35 m), so the map also shows where the sensors bound the domain.
# KINEMATIC plant: the dense map, 2 x 21 x 21 = 882 points x 4 = 3528 point-runs.
# Bullet counterpart (where the arm's reach and joint limits also count): initial_pose_bullet.yaml.
sweep:
  case: 4
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: kinematic
  design: grid
  seed: 1
  axes:
    - key: initial.distance_m
      values: [0.35, 0.57]
    - key: initial.rx_deg
      range: {start: -40, stop: 40, count: 21}
    - key: initial.rz_deg
      range: {start: -40, stop: 40, count: 21}
