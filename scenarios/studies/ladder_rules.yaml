# The ladder (issue 13) with the floating hand's rules (scenarios/studies/grasp_pose.yaml's
# finger_rule cell: the grasp pose's R_d, Q_f by the closing rule with the real fingers, the
# hull inflated by r_o, the capsule object) on every rung, on the same starts as the ladder:
# what the arm, its tracking and perception cost once the method grasps on a floating hand.
# The floating rungs are grasp_pose's finger_rule and still cells (the same rows).
title: "Ladder with the floating hand's rules: the layers between Finger Flow and a grasp"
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
  perfect_perception:
    overrides: {tracker: {perfect: true}}
    hull: {inflation: 1.0}
  exact_arm:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, arm_tracking: exact}}
    hull: {inflation: 1.0}
  floating_hand:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, mount: floating}}
    hull: {inflation: 1.0}
