# Sweep `scale` (issue 13): the scale errors of the estimated extrinsics alone, r^ = s_r r and
# d^ = s_d d with s_r, s_d from 0.5 to 2 in steps of 0.1, from case I (otherwise perfect model:
# exact alpha, exact normal). Each scale is one axis: the minimal array's key, the redundant
# array's linked to it (the same factor on both arrays).
# KINEMATIC plant: the dense map, 16 x 16 = 256 points x 4 = 1024 point-runs.
# Bullet counterpart: scale_bullet.yaml.
sweep:
  case: 1
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: kinematic
  design: grid
  seed: 1
  axes:
    - key: cases[id=1].model_errors.minimal.r_scale
      range: {start: 0.5, stop: 2, count: 16}
      linked:
        - {key: 'cases[id=1].model_errors.redundant.r_scale', factor: 1}
    - key: cases[id=1].model_errors.minimal.d_scale
      range: {start: 0.5, stop: 2, count: 16}
      linked:
        - {key: 'cases[id=1].model_errors.redundant.d_scale', factor: 1}
