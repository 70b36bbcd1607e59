# Sweep `scale_bullet`: the `scale` map (case I with r^ = s_r r, d^ = s_d d, 0.5..2) on the BULLET
# plant (the simulated Panda), coarser: steps of 0.25, 7 x 7 = 49 points x 4 = 196 point-runs.
sweep:
  case: 1
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: bullet
  design: grid
  seed: 1
  axes:
    - key: cases[id=1].model_errors.minimal.r_scale
      range: {start: 0.5, stop: 2, count: 7}
      linked:
        - {key: 'cases[id=1].model_errors.redundant.r_scale', factor: 1}
    - key: cases[id=1].model_errors.minimal.d_scale
      range: {start: 0.5, stop: 2, count: 7}
      linked:
        - {key: 'cases[id=1].model_errors.redundant.d_scale', factor: 1}
