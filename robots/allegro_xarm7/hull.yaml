# Hull of the Allegro right hand (four fingers), fitted here to its example-robot-data
# collision boxes (see README.md for the coverage). Finger-joint vector (16): thumb
# (Allegro joints 12-15), index (0-3), middle (4-7), ring (8-11). Knot angles are those of
# the fingers seen from the hull's axis (5.7 cm behind the middle finger's root); index
# and ring roots lie 1.4 cm farther out than the middle's, added to their first length.
# The thumb's joints are not planar flexions about its root: its knot takes offsets.
n_finger_joints: 16
thickness: 0.04         # l_w0 [m]: the Allegro palm is 4.1 cm thick, its fingers 2.0 cm
inflation: 0.5
joint_min: 0.01
joint_max: 1.2
palm:
  radius: 0.057
  height: -0.021         # between the fingers' line (-0.016) and the palm's centre (-0.025)
knots:
  - {name: middle, alpha_deg: 0,   joints: [9, 10, 11],    lengths: [0.054, 0.0384, 0.039]}
  - {name: ring,   alpha_deg: 27,  joints: [13, 14, 15], lengths: [0.060, 0.0384, 0.039]}
  - {name: aux1,   alpha_deg: 90,  joints: null,         lengths: [0.004, 0.004, 0.004]}
  - {name: bottom, alpha_deg: 180, joints: null,         lengths: [0.012, 0.012, 0.010]}
  - {name: thumb,  alpha_deg: 250, joints: [1, 2, 3],    lengths: [0.016, 0.051, 0.054], offsets: [0.46, -0.15, -0.05]}
  - {name: index,  alpha_deg: 333, joints: [5, 6, 7],    lengths: [0.060, 0.0384, 0.039]}
