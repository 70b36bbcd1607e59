# SPDX-License-Identifier: GPL-2.0-or-later
# Case IV (Section IV-D: the normal error theta = 27 deg alone): the sampled and certified
# convergence domains of both arrays and both laws over initial planes around the paper's
# initial pose, and the error budgets.
#   vpprox_domain -c config/paper.yaml -s config/domains/case4.yaml -o results/domains/case4
domain:
  case: 4
  region:
    distance_m: [0.10, 0.70]
    rx_deg: [-35, 35]
    rz_deg: [-35, 35]
  samples: [16, 15, 15]
  certificate:
    elongations: [1, 4]
    max_boxes: 200000
