# Sweep `theta` (issue 13): the surface-normal error theta of case IV (exact extrinsics) from -60 to
# 60 deg in 1 deg steps, both arrays, both laws. Where does each law fail, by simulation and by the
# Gershgorin prediction (eq. 18 at the initial and desired poses)?
# KINEMATIC plant (the ideal end effector: what the law does, without the arm): the dense map,
# 121 points x 2 arrays x 2 laws = 484 point-runs of 10 s. Its Bullet counterpart: theta_bullet.yaml.
#   build/apps/vpprox_sweep -c config/paper.yaml -s config/sweeps/theta.yaml -o results/sweeps/theta
sweep:
  case: 4
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: kinematic
  design: grid
  seed: 1
  axes:
    - key: cases[id=4].normal_error_deg
      range: {start: -60, stop: 60, count: 121}
