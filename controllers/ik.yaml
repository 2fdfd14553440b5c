# Differential IK of the hand twist (ours; the paper maps with Eq. (22)). Units: s, m, rad.
solver: active_set         # active_set (ours, compiled) | daqp | osqp (their own APIs) | qpsolvers:<name> (see qp.py)
orientation_weight: 1.0    # w_r on |J_ω q̇ - ω|^2 [1/(rad/s)^2]
scale_weight: 1.0e4        # w_s: s^2 - w_s s pulls s, the share of the translation's speed (its direction is exact), toward w_s/2 [1]
free_axis_weight: 0.0      # w_a: share of w_r on the rotation about a free axis (a cylinder's) [1]
posture_weight: 1.0e-3     # w_p on |q̇ - K_p (q_pref - q)|^2 [1/(rad/s)^2]
posture_gain: 1.0          # K_p [1/s]
damping: 1.0e-8            # λ on |q̇|^2 [1/(rad/s)^2]
limit_margin: 0.02         # stay this far inside the position limits [rad]
velocity_scale: 1.0        # share of the URDF velocity limits the IK may use
scale_min: 0.05           # below this share of the flow's translation (a limit blocks it), also try the soft QP
# The arm's links kept off the robot's own body, where robot.yaml names it (frames.body; controllers/body_clearance.py):
body_clearance: 0.01       # d_s: the distance kept [m]
body_influence: 0.06       # d_i: pairs closer than this constrain the arm [m]
body_approach_speed: 0.3   # xi: the approach speed allowed at d_i, falling to 0 at d_s [m/s]
