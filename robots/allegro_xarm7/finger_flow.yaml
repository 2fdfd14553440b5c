# Finger Flow on the Allegro hand: the paper's flow parameters, this hand's hull and grasps.
hull: hull.yaml
hand_cage:                       # q_{f,o} [rad], per finger [rotation/abduction, flexion x3]
  thumb:  [0.6, 0.2, 0.2, 0.0]
  index:  [0.0, 0.5, 0.0, 0.0]
  middle: [0.0, 0.5, 0.0, 0.0]
  ring:   [0.0, 0.5, 0.0, 0.0]
power_grasp:                     # q_{f,d} [rad]
  thumb:  [1.3, 0.4, 0.6, 0.6]
  index:  [0.0, 0.9, 1.0, 0.8]
  middle: [0.0, 0.9, 1.0, 0.8]
  ring:   [0.0, 0.9, 1.0, 0.8]
