# The floating hand's rules, one added at a time (issue 13): the ladder's floating_hand rung
# (the hand alone on a free joint following Finger Flow exactly, perfect perception) on the
# same 100 roly-poly starts (seed 0), each cell the one above plus one change:
# - rule_pose: ᴴR_d by the grasp pose's rule (`fingerflow cage --params
#   robots/neodavid/finger_flow.yaml --object-height 0.2 --choose`): the paper's R_x(π/2) puts
#   the bottle's end into the thumb (clearance 0.009); R_z(40°) R_x(π/2) clears it (2.39);
# - closing_rule: Q_f by the closing rule on the bottle's axis (`fingerflow closing --params
#   FILE --object-height 0.2 --choose --starts 30`, FILE = the cell above's Finger Flow):
#   Table D.9's diag(80, 1, 260) lets the fingers close on it from 19 of 30 starts,
#   diag(5120, 5120, 260) from none;
# - clearance_rule: the hull inflated by r_o (a Minkowski sum: at Γ = 1 the object clears
#   the finger, `fingerflow robot check`'s clearance) instead of Eq. (A.13)'s r_o/2;
# - capsule: the object's extent (object_extent: capsule, fingerflow/extent.py);
# - finger_rule: Q_f by the closing rule with the hand's real fingers (`fingerflow robot
#   closing neodavid --params FILE --object-height 0.2 --starts 30 --choose`, FILE = the cell
#   above's Finger Flow with Table D.9's Q_f): until the bottle is caged (within r_o of x*)
#   the closing fingers' collision geometry does not touch it; diag(5120, 5120, 260) lets them
#   from the first start tried, diag(2560, 2560, 1040) from none of 30;
# - still: the roly-poly given no initial push (the ladder's "object not pushed").
title: "Floating hand: the grasp pose, closing, clearance and finger rules and the object's extent, one at a time"
scenario: roly_poly
trials: 100
overrides:
  tracker: {perfect: true}
  robot: {name: neodavid, mount: floating}
  controller:  # Table D.9's values where the shipped file has the rules' (the cells add them back)
    finger_flow:
      desired_rotation: {axis: [1.0, 0.0, 0.0], angle_deg: 90.0}
      finger_gain: [80.0, 1.0, 260.0]
      object_extent: point
      object_symmetry: none
      stiffness: [20.0, 20.0, 20.0]
cells:
  paper_pose:
    hull: {inflation: 0.5}
  rule_pose:
    overrides: &pose
      controller:
        finger_flow:
          desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
    hull: {inflation: 0.5}
  closing_rule:
    overrides: &closing
      controller:
        finger_flow:
          desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
          finger_gain: [5120.0, 5120.0, 260.0]
    hull: {inflation: 0.5}
  clearance_rule:
    overrides: *closing
    hull: {inflation: 1.0}
  capsule:
    overrides: &capsule
      controller:
        finger_flow:
          desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
          finger_gain: [5120.0, 5120.0, 260.0]
          object_extent: capsule
    hull: {inflation: 1.0}
  finger_rule:
    overrides: &fingers
      controller:
        finger_flow:
          desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
          finger_gain: [2560.0, 2560.0, 1040.0]
          object_extent: capsule
    hull: {inflation: 1.0}
  still:
    overrides:
      <<: *fingers
      setup: {initial_speed: [0.0, 0.0]}
    hull: {inflation: 1.0}
  shipped:  # finger_rule with the cylinder's spin free: the shipped parameters (K = 20 /s, above)
    overrides:
      controller:
        finger_flow:
          desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
          finger_gain: [2560.0, 2560.0, 1040.0]
          object_extent: capsule
          object_symmetry: axis
    hull: {inflation: 1.0}
