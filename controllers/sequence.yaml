# Grasp confirmation and the pouring and placing motion: the paper's Table D.10 for neoDavid.
torque_min: 0.1                            # τ_min [N m]
joints_min: 6                              # n_c finger joints
hold_time: 1.0                             # [s] above threshold without a break (Sec. 6)
pour_posture_deg: [25, 40, -10, 70, -60]   # q_{a,p}, the 5 active arm joints
place_posture_deg: [25, 40, -10, 70, 40]   # q_{a,e}
posture_gain: [1, 1, 1, 1, 1]              # A_c = I_5 [1/s]
blend_time: 2.0                            # k(τ) over 2 s (App. D.2)
pour_time: 4.0                             # [s] in the pouring posture before placing (ours)
place_time: 4.0                            # [s] toward the placing posture before reopening (ours)
