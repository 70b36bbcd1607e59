# SPDX-License-Identifier: GPL-2.0-or-later
# The speed target of vpprox_domain (scripts/bench.sh): a 64 x 64 x 64 sampled domain and one
# certificate (one array, one law, one shape) within 60 s on a 2-core machine.
domain:
  case: 4
  arrays: [minimal]
  laws: [new]
  region:
    distance_m: [0.10, 0.70]
    rx_deg: [-35, 35]
    rz_deg: [-35, 35]
  samples: [64, 64, 64]
  certificate:
    elongations: [1]
    max_boxes: 200000
