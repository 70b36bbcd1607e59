# SPDX-License-Identifier: GPL-2.0-or-later
# Calibrated arrays of config/paper.yaml (Table I) from case III's model: the arrays: of
#   vpprox_calibrate run -c config/paper.yaml -s config/calibration/case3_minimal.yaml -o <dir>
#   vpprox_calibrate run -c config/paper.yaml -s config/calibration/case3_redundant.yaml -o <dir>
# merged (docs/calibration.md). Used as: --set 'cases[id=3].estimated_array_file=config/calibration/case3_calibrated_arrays.yaml'
arrays:
  minimal:
    sensors:
      - {r: 0.069629273797383234, d: 0.058224473501903205, alpha_deg: 250.0841551539294, ring: 1}
      - {r: 0.071839774108003324, d: 0.055994429057847163, alpha_deg: 289.92468925292098, ring: 1}
      - {r: 0.071732499906991543, d: -0.052611885077988661, alpha_deg: 270.14242245357156, ring: 2}
    C:
      - [1, 0, 0]
      - [0, 1, 0]
      - [0, 0, 1]
  redundant:
    sensors:
      - {r: 0.072658219337623536, d: 0.055223329942092211, alpha_deg: 249.99806071224265, ring: 1}
      - {r: 0.072879100869201727, d: 0.05527701131178666, alpha_deg: 289.5213082569814, ring: 1}
      - {r: 0.073827001363300407, d: -0.054724426132438858, alpha_deg: 249.94914183180558, ring: 2}
      - {r: 0.072832564744536893, d: -0.053432162093686848, alpha_deg: 289.61777994253816, ring: 2}
    C:
      - [1, -1, 1, -1]
      - [1, 1, -1, -1]
      - [1, 1, 1, 1]
