# Finger Flow parameters: the paper's Table D.9 unless marked.
hull: neodavid_hull.yaml         # path relative to this file, or an inline mapping
object_radius: 0.025             # r_o [m]: the 5 cm ketchup bottle (Sec. 6)
object_extent: point             # point (the paper: the centre's circle, Assumption 1) | capsule (ours: fingerflow/extent.py)
object_half_length: 0.0          # L [m] of the capsule's axis segment (a cylinder of height h: h/2 - r_o)
attractor: [0.0, 0.0, 0.02]      # x* [m]
gain: [5.0, 5.0, 3.0]            # A = diag(a1, a1, a3) [1/s], Eq. (10)
sigma1: 0.01                     # σ1 of Eq. (B.14)
gamma0: 150.0                    # Γ0 of Eq. (B.14)
eta_form: renormalised           # renormalised (η = 1 on the boundary) | paper
s1_continuity: blend              # blend (ours) | virtual_ellipse (App. B.3, the paper's)
s1_blend: 1.0                    # κ of the blend β at s_1 (ours)
desired_rotation:                # ᴴR_d = R_z(spin) R(axis, angle) = R_x(π/2)
  axis: [1.0, 0.0, 0.0]
  angle_deg: 90.0
  spin_deg: 0.0                  # a turn about the palm normal x3 after it (ours: the grasp pose's rules, fingerflow/cage.py)
stiffness: [20.0, 20.0, 20.0]    # K of Eq. (20) [1/s] (not in the paper: ours)
object_symmetry: none            # none (the paper: Eq. (20) to R_d exactly) | axis (ours: a cylinder, any spin about its axis)
finger_gain: [80.0, 1.0, 260.0]  # Q_f of Eq. (33) [1/m^2]
closing_time_constant: 0.0       # τ_ε [s] of the low-pass on ε (ours; the paper: 0, Eq. (33) as it is)
closing_hold: null               # ε_h: once ε reached it, ε does not fall while the thumb and a finger feel the object (ours; the paper: null)
closing_hold_rate: 0.0           # ρ [1/s]: and rises at this rate toward the power grasp (ours)
closing_hold_touch: opposition   # what the hold needs felt: opposition (the thumb and a finger) | any (a joint of any finger) (ours)
closing_open_rate: null          # ρ_o [1/s]: ε falls at most this fast, the fingers reopen no faster (ours; the paper: null, no bound)
hand_cage:                       # q_{f,o} [rad]
  thumb:  [-0.524, 0.524, 0.0, 0.0]
  index:  [0.0, 0.524, 0.0, 0.0]
  middle: [0.0, 0.524, 0.0, 0.0]
  ring:   [0.0, 0.524, 0.0, 0.0]
  little: [0.0, 0.524, 0.0, 0.0]
power_grasp:                     # q_{f,d} [rad]
  thumb:  [0.45, 0.5, 0.5, 0.5]
  index:  [0.0, 0.5, 1.0, 1.0]
  middle: [0.0, 0.5, 1.0, 1.0]
  ring:   [0.0, 0.5, 1.0, 1.0]
  little: [0.0, 0.7, 0.5, 0.5]
max_linear_speed: 3.0            # [m/s] safety bound on |v| (ours)
max_angular_speed: 6.0           # [rad/s] safety bound on |ω| (ours)
compensate_rotation: true        # v = -f_t - ω × x, so the object moves by f_t in {H} (ours; paper: false)
barrier: 0.001                   # [m] skin outside the hull where inward flow is removed (ours)
inside: stop                     # flow inside the hull: stop (the paper: zero) | slide (ours)
