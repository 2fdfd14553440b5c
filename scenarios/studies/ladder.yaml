# The ladder (issue 13): where are the grasps lost? Each rung removes one layer from the one
# before it, on the same starts (trial k has the seed [seed, k] in every cell, and every start
# is judged on the arm, so a floating hand starts where the arm's start puts it):
# perception, then the arm's servo tracking, then the arm itself, then the object's motion.
# Compare the rungs' paired outcomes (McNemar, in study.json) to locate a loss. Every rung runs
# the shipped parameters (robots/neodavid/finger_flow.yaml: the grasp pose's, closing and
# clearance rules, the capsule object, the cylinder's spin free, K = 20 /s).
title: "Ladder: the layers between Finger Flow and a grasp, removed one at a time"
scenario: roly_poly
trials: 100
cells:
  shipped: {}
  perfect_perception:
    overrides: {tracker: {perfect: true}}
  exact_arm:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, arm_tracking: exact}}
  floating_hand:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, mount: floating}}
  floating_still_object:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, mount: floating}, setup: {initial_speed: [0.0, 0.0]}}
