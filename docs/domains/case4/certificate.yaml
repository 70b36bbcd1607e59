# Certified domains of attraction (vpprox_domain): V = e^T P e < c, dV/dt < 0 proven by interval
# arithmetic over every plane of the region with V < c (and every model of the error box).
version: 0.1.0
configuration: config/paper.yaml
domain_file: config/domains/case4.yaml
case: 4
region: {distance_m: [0.10000000000000001, 0.69999999999999996], rx_deg: [-35, 35], rz_deg: [-35, 35]}
certificates:
  - array: minimal
    law: classical
    outcome: certified
    message: "V = e^T P e < 0.0032633 certified (84816 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [27, 27], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 1
    P: [[2.7754732756217657, -0.67272778595773808, 0.31144663924395383], [-0.67272778595773808, 0.92561112954441049, -0.37633808826188397], [0.31144663924395383, -0.37633808826188397, 1.2596161836824999]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.0032633048137972707  # m^2
    rate_per_s: 2.1895967566347498e-06
    min_re_eig_desired: 0.51687340126194281
    boxes_proven: 84816
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.082000000000000003
  - array: minimal
    law: new
    outcome: certified
    message: "V = e^T P e < 0.00411231 certified (67184 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [27, 27], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 1
    P: [[1.227674881469192, -1.7999689853163292e-34, -7.4490444942959783e-17], [-1.7999689853163292e-34, 0.84356002435489452, -8.4080475951349467e-17], [-7.4490444942959783e-17, -8.4080475951349467e-17, 1]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.0041123074492718159  # m^2
    rate_per_s: 1.627708456375938e-05
    min_re_eig_desired: 0.81454790278292
    boxes_proven: 67184
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.095000000000000001
  - array: redundant
    law: classical
    outcome: certified
    message: "V = e^T P e < 0.00921152 certified (75282 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [27, 27], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 4
    P: [[1.2168157715984673, 1.8141108840734339e-17, 0.17226645736384907], [1.8141108840734339e-17, 1.3044805037920582, 4.8183487047919158e-18], [0.17226645736384907, 4.8183487047919158e-18, 0.094447175798282421]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.0092115155228057709  # m^2
    rate_per_s: 1.3313170025767783e-07
    min_re_eig_desired: 0.51687340126194248
    boxes_proven: 75282
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.21199999999999999
  - array: redundant
    law: new
    outcome: certified
    message: "V = e^T P e < 0.0102479 certified (76306 boxes proven of 200000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [27, 27], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 4
    P: [[1.0189217718595245, -2.4741458327462394e-18, 0.10203050892099147], [-2.4741458327462394e-18, 1.035617452912043, 5.2258785876402562e-18], [0.10203050892099147, 5.2258785876402562e-18, 0.081421771859523831]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.010247851427693975  # m^2
    rate_per_s: 3.0343173996295263e-06
    min_re_eig_desired: 0.81454790278292011
    boxes_proven: 76306
    boxes_evaluated: 200000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.23300000000000001
