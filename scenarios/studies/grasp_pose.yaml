# The grasp pose's rule (issue 13): the paper's ᴴR_d = R_x(π/2) puts the 20 cm roly-poly's end
# into this hand's thumb at every stage of the closing (`fingerflow cage --params
# robots/neodavid/finger_flow.yaml --object-height 0.2`: clearance 0.009 < 1); the rule's
# choice, a spin of 40° about the palm normal, clears it (2.39). Both on the floating hand
# with perfect perception (the ladder's floating_hand rung), on the same starts (seed 0).
title: "Grasp pose: the paper's R_d against the cage rule's, floating hand, perfect perception"
scenario: roly_poly
trials: 100
cells:
  paper_pose:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, mount: floating}}
  rule_pose:
    overrides:
      tracker: {perfect: true}
      robot: {name: neodavid, mount: floating}
      controller:
        finger_flow:
          desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
