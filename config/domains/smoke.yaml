# SPDX-License-Identifier: GPL-2.0-or-later
# A small domain file for the test suite (ctest domain_smoke): every section of the file, in a
# few seconds.
domain:
  case: 4
  arrays: [minimal]
  laws: [new]
  region:
    distance_m: [0.12, 0.60]
    rx_deg: [-20, 20]
    rz_deg: [-20, 20]
  samples: [5, 4, 4]
  certificate:
    elongations: [1, 4]
    max_boxes: 20000
  errors:
    theta_deg: [25, 29]
  budget:
    parameters: [theta_deg]
    max: [40, 30, 0.5, 0.5]
    steps: 2
    samples: 4
