# Finger Flow on the neoDavid model: the paper's parameters (fingerflow/data/finger_flow.yaml,
# Table D.9), with the hull fitted to this model's hand and two choices of ours for the
# closed loop in MuJoCo (robots/neodavid/README.md, "Closed loop"):
hull: hull.yaml
# Table D.9's q_{f,d} leaves this model's fingers 14-22 mm off a 5 cm bottle at x*, and the
# object is held 2.4 cm off the hand axis, so Finger Flow drags a grasped object at |A e| =
# 0.1 m/s. Fitted in the plant so a 6 cm cylinder is squeezed on the axis (0.0 / -0.001 m):
power_grasp:
  thumb:  [0.45, 1.2, 1.0, 0.8]
  index:  [0.0, 1.0, 1.0, 0.8]
  middle: [0.0, 1.0, 1.0, 0.8]
  ring:   [0.0, 1.0, 1.0, 0.8]
  little: [0.0, 1.2, 0.8, 0.6]
# Q_f of Eq. (33) is still Table D.9's diag(80, 1, 260), which breaks the paper's own rule on
# this hand (`fingerflow robot check neodavid`: the closing hull reaches the object's centre
# before it is caged from 53 of 100 sweep starts). For the 20 cm roly-poly held at the grasp
# pose below, with the hull inflated by r_o and the capsule object, the rule with this hand's
# real fingers (`fingerflow robot closing neodavid --params FILE --object-height 0.2 --starts 30
# --choose`) picks diag(2560, 2560, 1040); on the floating hand it holds 98 of 100 against 65
# (docs/results.md). It becomes the default once the studies of docs/results.md are
# re-measured with it (select it in a scenario: controller.finger_flow.finger_gain).
# ᴴR_d of Eq. (20) is still Table D.9's R_x(π/2) (the object's axis along -x2), which puts the
# 20 cm bottle of the simulation study into this model's thumb at every stage of the closing
# (`fingerflow cage --params robots/neodavid/finger_flow.yaml --object-height 0.2 --choose`:
# clearance 0.009 < 1; a 30 cm bottle 0.0001). The grasp pose's rule (fingerflow/cage.py: the
# object held at x* fits the cage while the fingers close) picks R_z(40°) R_x(π/2), clearance
# 2.39 for both. On the same 100 roly-poly starts: floating hand 25 -> 56 grasped (McNemar
# p = 9e-6), the arm 15 -> 19 (p = 0.52) (docs/results.md). It becomes the default with Q_f;
# select it in a scenario with controller.finger_flow.desired_rotation: {axis:
# [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}.
# Where lag or a push puts the object's centre inside the hull, slide along it instead of
# stopping (the paper's law stops there, Sec. 6.4.3).
inside: slide
