# Certified domains of attraction (vpprox_domain): V = e^T P e < c, dV/dt < 0 proven by interval
# arithmetic over every plane of the region with V < c (and every model of the error box).
version: 0.1.0
configuration: config/paper.yaml
domain_file: config/domains/budget.yaml
case: 1
region: {distance_m: [0.10000000000000001, 0.69999999999999996], rx_deg: [-35, 35], rz_deg: [-35, 35]}
certificates:
  - array: minimal
    law: classical
    outcome: certified
    message: "V = e^T P e < 0.00378185 certified (16754 boxes proven of 40000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [0, 0], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 1
    P: [[1, -3.2322444896994299e-34, -7.5442160209208086e-18], [-3.2322444896994299e-34, 1, 2.1422003828735265e-17], [-7.5442160209208086e-18, 2.1422003828735265e-17, 1]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.0037818480530349423  # m^2
    rate_per_s: 8.771535640733192e-05
    min_re_eig_desired: 1
    boxes_proven: 16754
    boxes_evaluated: 40000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.091999999999999998
  - array: minimal
    law: new
    outcome: certified
    message: "V = e^T P e < 0.00394091 certified (16096 boxes proven of 40000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [0, 0], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 1
    P: [[1, -3.2322444896994299e-34, -7.5442160209208086e-18], [-3.2322444896994299e-34, 1, 2.1422003828735265e-17], [-7.5442160209208086e-18, 2.1422003828735265e-17, 1]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.0039409135090185165  # m^2
    rate_per_s: 0.00023212152932457704
    min_re_eig_desired: 1
    boxes_proven: 16096
    boxes_evaluated: 40000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.094
  - array: redundant
    law: classical
    outcome: certified
    message: "V = e^T P e < 0.0234983 certified (14656 boxes proven of 40000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [0, 0], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 1
    P: [[0.99999999999999978, -1.0947644252537629e-47, 6.1629758220391534e-33], [-1.0947644252537629e-47, 0.99999999999999978, -3.0814879110195767e-33], [6.1629758220391534e-33, -3.0814879110195767e-33, 1]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.023498319072743551  # m^2
    rate_per_s: 0.00010133463632834486
    min_re_eig_desired: 1
    boxes_proven: 14656
    boxes_evaluated: 40000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.097000000000000003
  - array: redundant
    law: new
    outcome: certified
    message: "V = e^T P e < 0.0254876 certified (13976 boxes proven of 40000 evaluated); c limited by: box budget exhausted (Options::maxBoxes)"
    normal_reading: rotated_true
    interaction: current
    errors: {theta_deg: [0, 0], alpha_offset_deg: [0, 0], r_scale: [1, 1], d_scale: [1, 1]}
    alpha_offset_pattern: []
    elongation: 1
    P: [[0.99999999999999978, -1.0947644252537629e-47, 6.1629758220391534e-33], [-1.0947644252537629e-47, 0.99999999999999978, -3.0814879110195767e-33], [6.1629758220391534e-33, -3.0814879110195767e-33, 1]]  # dimensionless: V = e^T P e (m^2), e in m
    c: 0.025487553628959863  # m^2
    rate_per_s: 6.1185573419584145e-05
    min_re_eig_desired: 1
    boxes_proven: 13976
    boxes_evaluated: 40000
    budget_exhausted: true
    limited_by: "box budget exhausted (Options::maxBoxes)"
    initial_pose_certified: false
    initial_reach: 0.10100000000000001
