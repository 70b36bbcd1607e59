# SPDX-License-Identifier: GPL-2.0-or-later
# Error budgets (the paper's "level of errors that is acceptable"): for each model error alone
# (the others exact), the largest one whose box the certificate covers from the initial set
# (a proof: sufficient), beside the largest for which the reduced dynamics from the same initial
# plane converges at every sampled value (necessary). Case I gives the reading of theta and the
# initial pose; its own (zero) errors are replaced by each box in turn.
#   vpprox_domain -c config/paper.yaml -s config/domains/budget.yaml -o results/domains/budget
domain:
  case: 1
  region:
    distance_m: [0.10, 0.70]
    rx_deg: [-35, 35]
    rz_deg: [-35, 35]
  samples: [4, 4, 4]
  certificate:
    elongations: [1]
    max_boxes: 40000
  budget:
    parameters: [theta_deg, alpha_offset_deg, r_scale, d_scale]
    max: [60, 30, 0.5, 0.5]
    steps: 5
    samples: 12
