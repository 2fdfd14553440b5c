# Table 3 (Sec. 6.4.2): FF on a small and a large roly-poly with low and high surface friction,
# 60 trials per cell, the object's centre starting in D_0 (the cone above the palm, Fig. 29 (a))
# at least 40 cm from the attractor, a random initial velocity.
#
# The paper gives neither diameter nor friction values. Ours: the small bottle is the paper's
# ketchup bottle's 5 cm, the large 7 cm; "low" and "high" are half and twice the base
# friction, against the table (0.8) and against the hand's pads (1.2): in MuJoCo the pads'
# parameters win every hand contact, so only `hand_friction` changes the finger-bottle
# stiction the paper names as the large bottle's failure. The attractor is lifted to the
# bottle's radius so that the bottle rests on the palm at x* (as in roly_poly.yaml).
title: "Table 3: FF success by bottle diameter and surface friction"
scenario: roly_poly
trials: 60
overrides:
  duration: 10.0
  setup: {side: palmar, start_region: cone, start_distance: [0.4, 0.5]}  # D_0 lies above the palm
cells:
  small_low:
    overrides:
      object: {radius: 0.025, friction: 0.4, hand_friction: 0.6}
      controller: {finger_flow: {attractor: [0.0, 0.0, 0.025]}}
    paper: {rate: 0.98}
  small_high:
    overrides:
      object: {radius: 0.025, friction: 1.6, hand_friction: 2.4}
      controller: {finger_flow: {attractor: [0.0, 0.0, 0.025]}}
    paper: {rate: 0.97}
  large_low:
    overrides:
      object: {radius: 0.035, friction: 0.4, hand_friction: 0.6}
      controller: {finger_flow: {attractor: [0.0, 0.0, 0.035]}}
    paper: {rate: 0.89}
  large_high:
    overrides:
      object: {radius: 0.035, friction: 1.6, hand_friction: 2.4}
      controller: {finger_flow: {attractor: [0.0, 0.0, 0.035]}}
    paper: {rate: 0.80}
