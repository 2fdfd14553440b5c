# neoDavid (DLR), as modelled here: the URDF, its hull, and what the stack needs to know.
name: neodavid
urdf: neodavid.urdf
finger_flow: finger_flow.yaml    # Finger Flow parameters for this hand (the paper's, with hull.yaml)
sequence: sequence.yaml          # grasp confirmation and pour/place postures (over controllers/sequence.yaml)
ik: ik.yaml                      # the differential IK's parameters (over controllers/ik.yaml)
frames:
  hand: hand                     # {H}
  camera: camera                 # {C}
  palm: hand                     # the link carrying the palm: it and its subtree are the hand
  tips: {thumb: thumb_tip, index: index_tip, middle: middle_tip, ring: ring_tip, little: little_tip}
  # body: [base, head]           # optional: links the IK keeps the arm's links clear of (controllers/body_clearance.py);
  #                              # not listed: measured neutral on the grasps (docs/results.md, version 0.7.0)
joints:
  arm_active: [shoulder_1, shoulder_2, shoulder_3, elbow, forearm]
  arm_locked: {wrist_1: 0.0, wrist_2: -0.35}  # fixed in the paper (footnote 6) [rad]; see README (grasp pose)
  fingers:                       # per finger [ab/adduction, metacarpal, proximal, distal]
    thumb:  [thumb_abduction, thumb_mcp, thumb_pip, thumb_dip]
    index:  [index_abduction, index_mcp, index_pip, index_dip]
    middle: [middle_abduction, middle_mcp, middle_pip, middle_dip]
    ring:   [ring_abduction, ring_mcp, ring_pip, ring_dip]
    little: [little_abduction, little_mcp, little_pip, little_dip]
# The power grasp by the object's radius: finger_flow.yaml's power_grasp (fitted on a 6 cm
# cylinder) with depth [rad] added to the four fingers' metacarpal flexion, linear in between,
# held beyond the ends. Each depth is the power grasp's depth rule's pick (robots/grip.py) on
# the objects of that radius the scenarios grasp: the first 0.1 rad step at which n_c + 2 joints
# feel it in all four gravity directions, held in all four. Engaged at 0 / 0.1 / 0.2 rad: the
# experiments' 5 cm bottle 6/7/12 (`fingerflow grip tabletop --choose`), Table 3's 5 cm
# roly-poly 6/8 (`fingerflow grip roly_poly --choose --radius 0.025`: 0.1), the 6 cm roly-poly
# 8 (`fingerflow grip roly_poly --choose`), Table 3's 7 cm roly-poly 15 (`... --radius 0.035`).
# One depth per radius, the deeper of two picks: 0.2 at 2.5 cm.
grasp_depth: {radius: [0.025, 0.03, 0.035], depth: [0.2, 0.0, 0.0]}
home:                            # arm [rad]: hand forward at ~1.15 m, palm facing left
  arm: [0.3, 0.15, 0.0, 1.4, 0.0]
  fingers: hand_cage             # hand_cage | power_grasp (from finger_flow), or 20 values
plant:                           # MuJoCo plant (estimates, see README)
  timestep: 0.001                # [s]
  arm_servo: {kp: 3000.0, dampratio: 1.0}     # integrated-velocity servo [N m/rad]
  finger_servo: {kp: 10.0, dampratio: 1.0}     # position servo [N m/rad], force-limited by effort
  pads:                          # silicone cover on the palm and every phalanx
    friction: [1.2, 0.02, 0.001]
    solref: [0.004, 1.0]
    solimp: [0.9, 0.95, 0.001, 0.5, 2.0]
