# Certified domains of attraction (vpprox_domain): V = e^T P e < c, dV/dt < 0 proven by interval
# arithmetic over every plane of the region with V < c (and every model of the error box).
version: 0.1.0
configuration: config/paper.yaml
domain_file: config/domains/case2.yaml
case: 2
region: {distance_m: [0.10000000000000001, 0.69999999999999996], rx_deg: [-35, 35], rz_deg: [-35, 35]}
certificates:
  - array: minimal
    law: classical
    outcome: certified
    message: "V = e^T P e < 0.000383745 certified (79513 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [10, 10], alpha_offset_deg: [10, 10], r_scale: [1.2, 1.2], d_scale: [1.2, 1.2]}
    alpha_offset_pattern: [1, 1, -1]
    elongation: 4
    P: [[0.66041035756393796, -0.39943414515173614, -0.19334136326947129], [-0.39943414515173614, 0.97952117256086035, -0.58442963908050216], [-0.19334136326947129, -0.58442963908050216, 0.91558424254107063]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.00038374472481886621  # m^2
    rate_per_s: 3.7599993229349606e-09
    min_re_eig_desired: 0.79143707700322208
    boxes_proven: 79513
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.114
  - array: minimal
    law: new
    outcome: certified
    message: "V = e^T P e < 0.000430156 certified (79072 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [10, 10], alpha_offset_deg: [10, 10], r_scale: [1.2, 1.2], d_scale: [1.2, 1.2]}
    alpha_offset_pattern: [1, 1, -1]
    elongation: 4
    P: [[0.64098286880313016, -0.39848621905279913, -0.19805196016555135], [-0.39848621905279913, 0.99705280912379413, -0.57971904218442227], [-0.19805196016555135, -0.57971904218442227, 0.91558424254107063]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.00043015642992933579  # m^2
    rate_per_s: 4.3718228961683898e-07
    min_re_eig_desired: 0.79143707700322308
    boxes_proven: 79072
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.12
  - array: redundant
    law: classical
    outcome: certified
    message: "V = e^T P e < 0.0111598 certified (60298 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [10, 10], alpha_offset_deg: [10, 10], r_scale: [1.2, 1.2], d_scale: [1.2, 1.2]}
    alpha_offset_pattern: [1, 1, -1, -1]
    elongation: 4
    P: [[1.2692996432131161, -0.36070868896208674, 0.063833428372201378], [-0.36070868896208674, 1.249834392188482, -0.016575153893935064], [0.063833428372201378, -0.016575153893935064, 0.067749897110416873]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.01115980442436177  # m^2
    rate_per_s: 1.1878366689377494e-06
    min_re_eig_desired: 0.66082650903737794
    boxes_proven: 60298
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.26000000000000001
  - array: redundant
    law: new
    outcome: certified
    message: "V = e^T P e < 0.0114202 certified (58319 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [10, 10], alpha_offset_deg: [10, 10], r_scale: [1.2, 1.2], d_scale: [1.2, 1.2]}
    alpha_offset_pattern: [1, 1, -1, -1]
    elongation: 4
    P: [[1.2384014273922297, -0.35164426344307143, 0.046719492711520372], [-0.35164426344307143, 1.2108081666555435, -0.016541678479625337], [0.046719492711520372, -0.016541678479625337, 0.066666366809371019]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.011420201849325264  # m^2
    rate_per_s: 2.2562373713923955e-06
    min_re_eig_desired: 0.70174013281264846
    boxes_proven: 58319
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.26200000000000001
