# Finger Flow on the neoDavid model: the paper's parameters (fingerflow/data/finger_flow.yaml,
# Table D.9), with the hull fitted to this model's hand and two choices of ours for the
# closed loop in MuJoCo (robots/neodavid/README.md, "Closed loop"):
hull: hull.yaml
# Table D.9's q_{f,d} leaves this model's fingers 14-22 mm off a 5 cm bottle at x*, and the
# object is held 2.4 cm off the hand axis, so Finger Flow drags a grasped object at |A e| =
# 0.1 m/s. Fitted in the plant so a 6 cm cylinder is squeezed on the axis (0.0 / -0.001 m).
# A scenario's power grasp is this one closed deeper by the object's radius (robot.yaml,
# grasp_depth: the power grasp's depth rule per object, 0.13.0):
power_grasp:
  thumb:  [0.45, 1.2, 1.0, 0.8]
  index:  [0.0, 1.0, 1.0, 0.8]
  middle: [0.0, 1.0, 1.0, 0.8]
  ring:   [0.0, 1.0, 1.0, 0.8]
  little: [0.0, 1.2, 0.8, 0.6]
# The grasp pose's rule and the closing rule, applied to this hand (docs/results.md, "The
# floating hand's rules"; the paper's values stay selectable: fingerflow/data/finger_flow.yaml
# is Table D.9, `--params` its default). Each is chosen by its rule, not fitted to trials:
# - ᴴR_d of Eq. (20): Table D.9's R_x(π/2) puts the 20 cm roly-poly's end into this model's
#   thumb at every stage of the closing (`fingerflow cage --params FILE --object-height 0.2
#   --choose`, FILE = this file with Table D.9's R_d: clearance 0.065 < 1); the rule's spin about
#   the palm normal R_z(40°) R_x(π/2) clears it (1.25). Floating hand: 25 -> 56 grasped of 100.
#   Written as its axis and angle (`{axis: [1, 0, 0], angle_deg: 90, spin_deg: 40}` is the same
#   rotation to 2.5e-16). The experiments' 30 cm bottle, below the shoulder, is grasped at 25°
#   (scenarios/tabletop.yaml: the arm's rule, `fingerflow pose tabletop`).
desired_rotation: {axis: [0.8891264907159884, 0.3236155771181846, 0.32361557711818467], angle_deg: 96.7177134641804}
# - Q_f of Eq. (33): the rule of Sec. 5 ("the object enters the hand cage before the fingers
#   close") with this hand's real fingers (`fingerflow robot closing neodavid --params FILE
#   --object-height 0.2 --starts 30 --choose`, FILE with Table D.9's Q_f) picks
#   diag(2560, 2560, 1040) over Table D.9's diag(80, 1, 260) (0.3.0). At 0.6.0 the same command
#   picks diag(5120, 5120, 16640): the shipped gain's check fails at its first start (the
#   closing hull reaches the capsule before it is caged). The shipped gain is kept, the one every
#   closed-loop figure since 0.3.0 was measured with; when the check moved is not traced (issue
#   13; docs/results.md: the rule's own gains need exact perception).
finger_gain: [2560.0, 2560.0, 1040.0]
# - τ_ε of the low-pass on ε (ours, `closing_time_constant`; the core's default 0, the paper's
#   law, is kept). Measured on the arm with the shipped tracker (docs/results.md, "The closing
#   ratio the fingers follow"): 0.1 s grasps the roly-poly 90 of 100 against 71 (p = 1.6e-4)
#   but holds the tabletop's bottle 4 of 50 against 17 and the swinging bottle 0 against 11;
#   33 ms grasps the roly-poly 86, the tabletop's 9 and the swinging bottle 1 of 32. A lag on
#   the closing helps where the fingers close too early and costs where the object passes
#   through the cage fast.
# - ε_h and ρ of the closing hold (ours, `closing_hold`, `closing_hold_rate`; the core's default
#   null is the paper's law): once the fingers' ε has reached 0.5 (the middle of the closing;
#   the one value run) and the thumb and a finger feel the object, it does not fall, and rises
#   toward the power grasp at 2 /s, the rate at which the paper's law closes these fingers in the
#   grasps it holds (ε from 0.1 to 0.5 before the confirmation: median 2.1 /s on the arm, 2.0 on
#   the floating hand; docs/results.md), while they feel it. The tracker's 30 Hz steps and the
#   closing's own push then do not reopen fingers that hold the object. 0.8.0 only kept ε (ρ = 0),
#   which freezes fingertip pinches the law reopens (the floating hand with perfect perception:
#   89 of 100 grasped, the law 98); a step to the power grasp squeezed Table 3's large slippery
#   bottle out (21 of 60 against 49). docs/results.md, "The hold closes the fingers".
closing_hold: 0.5
closing_hold_rate: 2.0
# - ρ_o, the fingers' opening rate bound (ours, `closing_open_rate`; the core's default null, the
#   paper's law, is kept): ε falls at most at 2 /s, the hold's ρ, so the fingers open no faster
#   than the paper's law closes them in the grasps it holds (the one value run). On the standing
#   bottle the thumb touches first in every trial and tips it away from x*; the law's ε then falls
#   0.51 -> 0.07 in 0.3 s and the fingers reopen before the others reach it, unless the tracker's
#   stale estimate hides the push (docs/results.md, "The tabletop's ladder"):
#   the tabletop held 44 -> 48 (seed 0) and 40 -> 45 (seed 1) of 50, 0 lost.
closing_open_rate: 2.0
# - x* of Eq. (3): with the hull inflated by r_o (hull.yaml) the extended palm's top lies r_o
#   above the palm (at -0.005 m), where Table D.9's x*3 = 0.02 m lies for the paper's 5 cm
#   bottle; x*3 = 0.03 m lies outside the hull in the cage and in the power grasp for objects
#   of r_o 0.025-0.03 m (Γ 1.27-1.65 and 1.10-1.44; thicker objects set their own: Table 3).
attractor: [0.0, 0.0, 0.03]
# - the object's length in the flow (fingerflow/extent.py; the scenario gives the half-length).
object_extent: capsule
# - a cylinder's spin about its own axis is free (Assumption 1): the regulator turns only its
#   axis, and the arm's IK leaves the spin to the 5 joints (controllers/ik.py).
object_symmetry: axis
# - K of Eq. (20) (not in the paper) is the core's 20 /s, chosen by Sec. 4.3.2's rule: the
#   orientation converges "significantly faster" than the translation (rate k/2 = 10 /s,
#   twice A's fastest a_1 = 5 /s; `fingerflow robot check neodavid`: orientation_speed_up).
#   0.3.0 to 0.16.0 shipped 5 /s (rate 2.5 /s, slower than the translation), chosen on the arm
#   when the regulator chased the roly-poly's rocking; the floating hand then reached a still
#   roly-poly with its axis up to 60 deg off, and the index knocked the bottle's end (issue 13:
#   still object 95 grasped at 5 /s, 100 at 20 /s, same 100 starts; docs/results.md, 0.17.0).
# Where lag or a push puts the object's centre inside the hull, slide along it instead of
# stopping (the paper's law stops there, Sec. 6.4.3).
inside: slide
