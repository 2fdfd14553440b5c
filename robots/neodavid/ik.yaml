# neoDavid's differential IK, over controllers/ik.yaml (ours; the paper maps the twist with the
# Jacobian's inverse, Eq. (22), on a 7-joint arm).
#
# w_s of the translation's speed share s (controllers/ik.py: s² - w_s s pulls s toward w_s/2):
# 1 instead of the core's 10⁴. With 10⁴ the translation takes the 5 joints' speed first and the
# hand turns with what is left: from the study's starts the velocity limits bind in the first
# 0.2-0.4 s and the cylinder's axis turns away from ᴴR_d (86° -> 99° in trial 24) while the hand
# closes in, and the hand meets the bottle 50-70° off. With 1 the hand moves at most half the
# flow's speed, less while the orientation needs the joints (s 0.2-0.5 as it nears the object),
# and the bottle arrives turned. Ladder, exact joint tracking, perfect perception, seed 0: 98 of
# 100 grasped against 86 (1 lost, 13 won, p = 0.0018; the floating hand 99); the value 1 was the
# one tried, equal to the orientation's weight w_r. docs/results.md, "The arm gives the turn time".
scale_weight: 1.0
#
# w_r of the orientation's residual |J_ω q̇ - ω|² (controllers/ik.py, priority 2): 1/16 instead
# of the core's 1. The IK trades that residual against the translation's speed share; ω is the
# regulator's ½ K θ (Eq. (20) linearised, fingerflow/orientation.py), so the same orientation
# error θ costs the IK w_r (k/2)² θ²: the rule keeps that weight on the *orientation error* at
# 0.10.0's, when w_s = 1 was chosen with w_r = 1 and K = 5 /s (w_r (k/2)² = 6.25 s²), so that K
# sets how fast the hand turns and not how far the turn outweighs the translation. With 0.17.0's
# K = 20 /s and w_r = 1 the weight was 16 times 0.10.0's: the 5 joints slowed the translation until
# the turn was done and slid along a limit to turn (soft-mode ticks on Table 2, median 170 of
# 8000). The value is the rule's, the one tried (tests/controllers/test_params.py checks it
# against the robot's K); docs/results.md, "The IK weighs the orientation's error".
orientation_weight: 0.0625
