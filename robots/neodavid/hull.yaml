# Hand hull of DLR's neoDavid right hand (paper App. A, Tables A.6 and A.7).
#
# Finger-joint vector (20): thumb, index, middle, ring, little; each finger
# [ab/adduction, metacarpal flexion, proximal flexion, distal flexion]. A knot's `joints`
# are the three flexion joints that feed q̂_1..3 (Eq. (A.8)); `null` holds them at q_min.
#
# From the paper: knot angles and which finger feeds them (Table A.6), segment lengths and
# l_w0 (Table A.7, its second `l^middle` row is the index finger, see NOTES), the inflation
# rule of Eq. (A.12)-(A.13).
# Not in the paper, estimated here: the palm (`p_0` radius and the height of the palm's
# centre line in {H}) and the joint bounds q_min, q_max. The palm puts the attractor
# x* = (0, 0, 0.02) m outside the extended palm (top at -0.015 + 0.0225 = 0.0075 m).
n_finger_joints: 20
thickness: 0.02        # l_w0 [m], full thickness of a segment
inflation: 1.0         # share of r_o added per side: 0.5 = Eq. (A.13); 1.0 = Minkowski sum (ours: at Γ = 1 the
                       # paper's padding leaves the object overlapping the fingers, docs/results.md)
joint_min: 0.01        # q_min [rad]
joint_max: 1.0         # q_max [rad]
palm:
  radius: 0.045        # |p_0| [m]
  height: -0.015       # x3 of the palm's centre line [m]
knots:
  - {name: middle, alpha_deg: 0,   joints: [9, 10, 11],  lengths: [0.041, 0.041, 0.039]}
  - {name: ring,   alpha_deg: 20,  joints: [13, 14, 15], lengths: [0.032, 0.032, 0.025]}
  - {name: little, alpha_deg: 40,  joints: [17, 18, 19], lengths: [0.028, 0.028, 0.022]}
  - {name: aux1,   alpha_deg: 100, joints: null,         lengths: [0.002, 0.002, 0.002]}
  - {name: bottom, alpha_deg: 180, joints: null,         lengths: [0.012, 0.012, 0.010]}
  - {name: thumb,  alpha_deg: 240, joints: [1, 2, 3],    lengths: [0.050, 0.050, 0.040]}
  - {name: aux2,   alpha_deg: 310, joints: null,         lengths: [0.004, 0.004, 0.003]}
  - {name: index,  alpha_deg: 340, joints: [5, 6, 7],    lengths: [0.036, 0.036, 0.028]}
