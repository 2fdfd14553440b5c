# Allegro right hand (Wonik Robotics) on a UFactory xArm7, both from example-robot-data 5.0.
# The second robot: it shows the stack and the hull on a public four-fingered hand.
name: allegro_xarm7
urdf: compose.py                 # composed at load time from example-robot-data (see compose.py)
finger_flow: finger_flow.yaml
sequence: sequence.yaml          # grasp confirmation and pour/place postures (over controllers/sequence.yaml)
frames:
  hand: hand                     # {H}, added by compose.py
  camera: camera                 # {C}, a fixed camera on a mast
  palm: palm_link
  tips: {thumb: link_15.0_tip, index: link_3.0_tip, middle: link_7.0_tip, ring: link_11.0_tip}
joints:
  arm_active: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  arm_locked: {}
  fingers:                       # Allegro numbering: index 0-3, middle 4-7, ring 8-11, thumb 12-15
    thumb:  [joint_12.0, joint_13.0, joint_14.0, joint_15.0]
    index:  [joint_0.0, joint_1.0, joint_2.0, joint_3.0]
    middle: [joint_4.0, joint_5.0, joint_6.0, joint_7.0]
    ring:   [joint_8.0, joint_9.0, joint_10.0, joint_11.0]
home:
  arm: [-1.436, -0.492, 1.077, 0.67, 2.654, 0.894, -3.929]   # hand forward at 1.15 m, palm facing left
  fingers: hand_cage
plant:
  timestep: 0.001
  arm_servo: {kp: 3000.0, dampratio: 1.0}
  finger_servo: {kp: 10.0, dampratio: 1.0}
  finger_damping: 0.01           # the URDF's damping 3-8 and friction 5-10 would make the fingers crawl
  finger_friction: 0.0
  pads:
    friction: [1.2, 0.02, 0.001]
    solref: [0.004, 1.0]
    solimp: [0.9, 0.95, 0.001, 0.5, 2.0]
