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
