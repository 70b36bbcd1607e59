# Sweep `extrinsics_vs_theta` (issue 13): the paper's two error families on one map. Case II (all
# errors: r^ = 1.2 r, d^ = 1.2 d) with its ring alpha offset a (+a on ring 1, -a on ring 2, as
# Tables II-III: +10 in case II, +18 in case III) from -30 to 30 deg against the normal error theta
# from -40 to 40 deg, both in 2.5 deg steps. The offset is one axis: the key of sensor 1 of the
# minimal array, the other sensors' offsets linked to it (factor +1 on ring 1, -1 on ring 2).
# Points where an estimated sensor no longer faces the estimated plane (alpha^ - theta outside
# (180, 360) deg, e.g. a - theta >= 70) are refused by the configuration and recorded as such.
# KINEMATIC plant: the dense map, 25 x 33 = 825 points x 4 = 3300 point-runs.
# Bullet counterpart: extrinsics_vs_theta_bullet.yaml.
sweep:
  case: 2
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: kinematic
  design: grid
  seed: 1
  axes:
    - key: cases[id=2].model_errors.minimal.alpha_offset_deg[0]
      range: {start: -30, stop: 30, count: 25}
      linked:
        - {key: 'cases[id=2].model_errors.minimal.alpha_offset_deg[1]', factor: 1}
        - {key: 'cases[id=2].model_errors.minimal.alpha_offset_deg[2]', factor: -1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[0]', factor: 1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[1]', factor: 1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[2]', factor: -1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[3]', factor: -1}
    - key: cases[id=2].normal_error_deg
      range: {start: -40, stop: 40, count: 33}
