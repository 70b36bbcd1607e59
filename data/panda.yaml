# Franka Emika Panda: kinematics, limits, dynamics and collision capsules for visp_proximity::sim.
# Sources (see shared reference panda-and-bullet.md):
#   [D]  Franka docs, control_parameters.rst / control-parameters-joint-panda.csv
#   [G]  Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic identification of the Franka
#        Emika Panda robot with retrieval of feasible parameters using penalty-based optimization",
#        IEEE RA-L 2019, supplementary Tables VIII-IX (also franka_ros inertial.yaml)
#   [FR] franka_ros franka_description, self-collision capsule model (Apache-2.0)
# Units: m, rad, kg, kg m^2, rad/s, Nm, m/s.
name: franka_panda

# Modified (Craig) DH, each link: Rx(alpha) Tx(a) Rz(q) Tz(d)  [D]
dh:
  - {a: 0.0,     d: 0.333, alpha: 0.0}
  - {a: 0.0,     d: 0.0,   alpha: -1.5707963267948966}
  - {a: 0.0,     d: 0.316, alpha: 1.5707963267948966}
  - {a: 0.0825,  d: 0.0,   alpha: 1.5707963267948966}
  - {a: -0.0825, d: 0.384, alpha: -1.5707963267948966}
  - {a: 0.0,     d: 0.0,   alpha: 1.5707963267948966}
  - {a: 0.088,   d: 0.0,   alpha: 1.5707963267948966}
# Flange: fixed transform after joint 7 (q = 0)  [D]
flange: {a: 0.0, d: 0.107, alpha: 0.0}

limits:
  q_min:    [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]  # [D]
  q_max:    [ 2.8973,  1.7628,  2.8973, -0.0698,  2.8973,  3.7525,  2.8973]  # [D]
  qdot_max: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]                     # [D]
  tau_max:  [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]                          # [D]
  qddot_max: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]                         # [D], rad/s^2
  v_max: 1.7   # m/s, Cartesian translation  [D]
  w_max: 2.5   # rad/s, Cartesian rotation   [D]

# Dynamics [G]: COM in the DH link frame, inertia tensor about the COM with axes parallel to the
# link frame (tensor entries: Ixx Iyy Izz Ixy Ixz Iyz). Link 1's COM z is not identifiable in [G];
# -0.04762 is franka_ros' value. The hand is not modelled (the proximity array replaces it).
links:
  - {mass: 4.970684, com: [0.003875, 0.002081, -0.04762],  inertia: [0.70337, 0.70661, 0.009117, -1.39e-4, 6.772e-3, 0.019169]}
  - {mass: 0.646926, com: [-0.003141, -0.02872, 0.003495], inertia: [7.962e-3, 0.02811, 0.025995, -3.925e-3, 0.010254, 7.04e-4]}
  - {mass: 3.228604, com: [0.027518, 0.039252, -0.066502], inertia: [0.037242, 0.036155, 0.01083, -4.761e-3, -0.011396, -0.012805]}
  - {mass: 3.587895, com: [-0.05317, 0.104419, 0.027454],  inertia: [0.025853, 0.019552, 0.028323, 7.796e-3, -1.332e-3, 8.641e-3]}
  - {mass: 1.225946, com: [-0.011953, 0.041065, -0.038437], inertia: [0.035549, 0.029474, 8.627e-3, -2.117e-3, -4.037e-3, 2.29e-4]}
  - {mass: 1.666555, com: [0.060149, -0.014117, -0.010517], inertia: [1.964e-3, 4.354e-3, 5.433e-3, 1.09e-4, -1.158e-3, 3.41e-4]}
  - {mass: 0.735522, com: [0.010517, -0.004252, 0.061597],  inertia: [0.012516, 0.010027, 4.815e-3, -4.28e-4, -1.196e-3, -7.41e-4]}

# Collision capsules [FR]: segment of length L between the sphere centres, centred at `center`,
# along `axis` (x, y or z of the link frame, after an optional rotation `frame_rz` (rad) about the
# link's z axis), radius r. Link 0 = base.
capsules:
  - {link: 0, center: [-0.075, 0.0, 0.06],  axis: x, radius: 0.06,  length: 0.03}
  - {link: 1, center: [0.0, 0.0, -0.1915],  axis: z, radius: 0.06,  length: 0.283}
  - {link: 2, center: [0.0, 0.0, 0.0],      axis: z, radius: 0.06,  length: 0.12}
  - {link: 3, center: [0.0, 0.0, -0.145],   axis: z, radius: 0.06,  length: 0.15}
  - {link: 4, center: [0.0, 0.0, 0.0],      axis: z, radius: 0.06,  length: 0.12}
  - {link: 5, center: [0.0, 0.0, -0.26],    axis: z, radius: 0.06,  length: 0.10}
  - {link: 5, center: [0.0, 0.08, -0.13],   axis: z, radius: 0.025, length: 0.14}
  - {link: 6, center: [0.0, 0.0, -0.03],    axis: z, radius: 0.05,  length: 0.08}
  - {link: 7, center: [0.0, 0.0, 0.01],     axis: z, radius: 0.04,  length: 0.14, frame_rz: 0.7853981633974483}
  - {link: 7, center: [0.06, 0.0, 0.082],   axis: x, radius: 0.03,  length: 0.01, frame_rz: 0.7853981633974483}
