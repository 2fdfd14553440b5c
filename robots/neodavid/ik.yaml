# neoDavid's differential IK, over controllers/ik.yaml (ours; the paper maps the twist with the
# Jacobian's inverse, Eq. (22), on a 7-joint arm).
#
# w_s of the translation's speed share s (controllers/ik.py: s² - w_s s pulls s toward w_s/2):
# 2 instead of the core's 10⁴, by the rule s₀ = w_s/2 = 1: where no limit binds the hand follows
# the flow at the flow's own speed (Eq. (18)), and where the joints' limits bind the speed is
# traded against the turn (w_r below) instead of the translation taking the joints first. 0.10.0
# chose 1 (half the flow's speed) when the orientation regulator's K was 5 /s, slower than the
# translation (rate 2.5 /s against a_1 = 5 /s): the halved approach gave the turn its time. Since
# 0.17.0 K follows the paper's rule itself (rate 10 /s, twice the translation's), so the IK no
# longer halves the flow. The value is the rule's, the one tried (0.20.0, seeds 0 and 1, the same
# starts): the experiments hold 247 of 300 against 232 (16 lost, 31 won, p = 0.04; the handover
# 90 against 77 of 100, p = 0.004), Table 2's FF 283 of 294 against 292 (9 lost, p = 0.004: the
# shipped tracker's; with perfect perception the ladder's arm grasps 100 of 100 against 99).
# docs/results.md, "The IK follows the flow's speed".
scale_weight: 2.0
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
