# Sweep `theta_bullet`: the `theta` sweep (normal error of case IV, -60..60 deg) on the BULLET plant
# (the simulated Panda: joint limits, singularities, the arm against the board), coarser: 5 deg
# steps, 25 points x 2 arrays x 2 laws = 100 point-runs (~0.15 s of CPU each).
sweep:
  case: 4
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: bullet
  design: grid
  seed: 1
  axes:
    - key: cases[id=4].normal_error_deg
      range: {start: -60, stop: 60, count: 25}
