# neoDavid's grasp sequence (Table D.10), over controllers/sequence.yaml: its 5 active arm
# joints' pouring and placing postures and gain, and the confirmation's joint count.
joints_min: 6                              # n_c of its 20 finger joints
pour_posture_deg: [25, 40, -10, 70, -60]   # q_{a,p}
place_posture_deg: [25, 40, -10, 70, 40]   # q_{a,e}
posture_gain: [1, 1, 1, 1, 1]              # A_c = I_5 [1/s]
# A break in the torque condition this short does not restart the confirmation timer (ours; the
# paper's 0): MuJoCo's contact torques, sampled every millisecond, flicker below τ_min for a few
# ticks while the fingers settle and as the tracker's noise moves ε; on the same 12 roly-poly
# starts (seed 0) 0.1 s confirmed 7 grasps, 0 s none (docs/results.md).
break_time: 0.1                            # [s]
lift_speed: 0.1                            # [m/s] the hand lifts as the pour begins (ours; paper 0):
                                           # the posture motion from the grasp posture swings a bottle held
                                           # tilted into the pedestal (docs/results.md, "The closing hold")
