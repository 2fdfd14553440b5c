# Grasp confirmation and the timing of the pouring and placing motion: the paper's Table D.10
# and App. D.2. What depends on the robot (the arm's postures and gains, how many finger joints
# must feel the grasp) is in each robot's folder: robots/<name>/sequence.yaml.
torque_min: 0.1                            # τ_min [N m]
torque_direction: closing                  # a joint feels τ_ext resisting its closing (Sec. 6: τ_ext ≥ τ_min) | any: |τ_ext| (0.22.0)
hold_time: 1.0                             # [s] above threshold without a break (Sec. 6)
break_time: 0.0                            # [s] a break this short does not restart it (ours; paper: 0)
blend_time: 2.0                            # k(τ) over 2 s (App. D.2)
pour_time: 4.0                             # [s] in the pouring posture before placing (ours)
place_time: 4.0                            # [s] toward the placing posture before reopening (ours)
lift_speed: 0.0                            # [m/s] the arm lifts the hand during the pour's blend (ours; paper: 0, FF's reference)
