# SPDX-License-Identifier: GPL-2.0-or-later
# Case II (Section IV-B, Table II: errors on all parameters): the sampled and certified
# convergence domains of both arrays and both laws over initial planes around the paper's
# initial pose, and the error budgets.
#   vpprox_domain -c config/paper.yaml -s config/domains/case2.yaml -o results/domains/case2
domain:
  case: 2
  region:
    distance_m: [0.10, 0.70]
    rx_deg: [-35, 35]
    rz_deg: [-35, 35]
  samples: [16, 15, 15]
  certificate:
    elongations: [1, 4]
    max_boxes: 200000
