# The arm with the floating hand's rules (ladder_rules' shipped cell), and the same with the
# orientation regulator taking the cylinder up to a spin about its own axis (object_symmetry:
# axis): does the arm's orientation error (5 joints) cost the grasps the floating hand makes?
title: "Arm with the rules: the cylinder's spin left free"
scenario: roly_poly
trials: 100
overrides:
  controller:
    finger_flow:
      desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
      finger_gain: [2560.0, 2560.0, 1040.0]
      object_extent: capsule
cells:
  shipped:
    hull: {inflation: 1.0}
  spin_free:
    overrides: {controller: {finger_flow: {object_symmetry: axis}}}
    hull: {inflation: 1.0}
