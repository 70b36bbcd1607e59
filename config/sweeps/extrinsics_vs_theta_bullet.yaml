# Sweep `extrinsics_vs_theta_bullet`: the `extrinsics_vs_theta` map (case II, ring alpha offset a
# against theta) on the BULLET plant (the simulated Panda), coarser: 7.5 deg steps in a, 10 deg in
# theta, 9 x 9 = 81 points x 4 = 324 point-runs.
sweep:
  case: 2
  arrays: [minimal, redundant]
  laws: [classical, new]
  plant: bullet
  design: grid
  seed: 1
  axes:
    - key: cases[id=2].model_errors.minimal.alpha_offset_deg[0]
      range: {start: -30, stop: 30, count: 9}
      linked:
        - {key: 'cases[id=2].model_errors.minimal.alpha_offset_deg[1]', factor: 1}
        - {key: 'cases[id=2].model_errors.minimal.alpha_offset_deg[2]', factor: -1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[0]', factor: 1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[1]', factor: 1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[2]', factor: -1}
        - {key: 'cases[id=2].model_errors.redundant.alpha_offset_deg[3]', factor: -1}
    - key: cases[id=2].normal_error_deg
      range: {start: -40, stop: 40, count: 9}
