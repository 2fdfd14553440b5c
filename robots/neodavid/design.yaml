# The one parameter source of the neoDavid model: `build.py` turns it into `neodavid.urdf`.
#
# Units: m, kg, rad, N m, rad/s. World frame W: x forward, y left, z up, origin on the floor
# below the torso. From the paper: 7-DoF right arm whose two wrist joints are fixed
# (Sec. 6, footnote 6), 20-DoF hand with four joints per finger in the order
# [ab/adduction, metacarpal flexion, proximal flexion, distal flexion] (Table D.9),
# phalanx lengths of Table A.7 (its second `l^middle` row is the index, see NOTES), 2 cm
# finger thickness (l_w0), an eye-to-hand camera in the head (Fig. 16).
# Everything else is an estimate from human proportions: see README.md.

torso:
  size: [0.22, 0.28, 0.55]       # box [m]
  centre: [-0.06, 0.0, 1.12]     # [m] in W
  mass: 25.0
head:
  centre: [0.0, 0.0, 1.60]       # sphere centre [m] in W
  radius: 0.10
  mass: 3.5
camera:                          # frame C: z optical axis, x image right, y image down
  position: [0.105, 0.0, 1.62]   # [m] in W, just outside the head sphere
  pitch_deg: 40.0                # optical axis below the horizontal

shoulder: [0.0, -0.20, 1.38]     # centre of the three shoulder axes [m] in W
upper_arm: {length: 0.30, radius: 0.045, mass: 2.2}
forearm:   {length: 0.27, radius: 0.035, mass: 1.4}
wrist:     {radius: 0.022, mass: 0.3}
shoulder_links_mass: 0.6         # each of the two links between the shoulder axes

# Arm joints, base to tip. `axis` is in W at the zero configuration (arm hanging, palm
# facing +y). Positive: shoulder_1 raises the arm forward, shoulder_2 raises it sideways,
# elbow bends it, wrist_1 bends the palm toward its normal.
arm_joints:
  - {name: shoulder_1, axis: [0, -1, 0], lower: -1.0,  upper: 3.0,  velocity: 2.0, effort: 150.0}
  - {name: shoulder_2, axis: [-1, 0, 0], lower: 0.0,   upper: 1.8,  velocity: 2.0, effort: 150.0}  # >= 0 keeps the elbow off the torso
  - {name: shoulder_3, axis: [0, 0, 1],  lower: -1.5,  upper: 1.5,  velocity: 2.5, effort: 80.0}
  - {name: elbow,      axis: [0, -1, 0], lower: 0.0,   upper: 2.4,  velocity: 2.5, effort: 80.0}
  - {name: forearm,    axis: [0, 0, 1],  lower: -1.8,  upper: 1.8,  velocity: 3.0, effort: 20.0}
  - {name: wrist_1,    axis: [1, 0, 0],  lower: -0.6,  upper: 0.6,  velocity: 3.0, effort: 10.0}
  - {name: wrist_2,    axis: [0, 1, 0],  lower: -0.35, upper: 0.35, velocity: 3.0, effort: 10.0}

hand:
  # {H} sits on the hand axis: x3 out of the palm, x1 toward the middle fingertip, the
  # origin 1.5 cm above the palm's centre line (0.5 cm above the palm), so a 5 cm bottle
  # lying on the palm has its centre at x* = (0, 0, 0.02).
  wrist_offset: 0.075            # wrist centre to the hand axis, along x1 [m]
  palm: {radius: 0.045, thickness: 0.02, height: -0.015, mass: 0.45}
  finger_radius: 0.01            # half of l_w0: the fingers are 2 cm thick
  phalanx_density: 1100.0        # [kg/m^3], bone plus silicone
  # Finger bases sit on the palm's rim at the hull knots' angles alpha (Table A.6). At
  # `on_knot` (its abduction in the hand cage) a finger's flexion plane is the knot's
  # half-plane. `abduction_axis` is in the base frame on the knot (x radial, z = x3): the
  # fingers abduct about x3; the thumb opposes by turning its flexion plane about its own
  # root direction, so that in the power grasp it closes toward the fingers' side.
  fingers:
    thumb:  {alpha_deg: 240.0, lengths: [0.050, 0.050, 0.040], abduction: [-0.80, 0.80], on_knot: -0.524, abduction_axis: [-1, 0, 0]}
    index:  {alpha_deg: 340.0, lengths: [0.036, 0.036, 0.028], abduction: [-0.30, 0.30], on_knot: 0.0, abduction_axis: [0, 0, 1]}
    middle: {alpha_deg: 0.0,   lengths: [0.041, 0.041, 0.039], abduction: [-0.30, 0.30], on_knot: 0.0, abduction_axis: [0, 0, 1]}
    ring:   {alpha_deg: 20.0,  lengths: [0.032, 0.032, 0.025], abduction: [-0.30, 0.30], on_knot: 0.0, abduction_axis: [0, 0, 1]}
    little: {alpha_deg: 40.0,  lengths: [0.028, 0.028, 0.022], abduction: [-0.35, 0.35], on_knot: 0.0, abduction_axis: [0, 0, 1]}
  flexion:                       # [lower, upper] of the three flexion joints
    mcp: [-0.20, 1.60]
    pip: [0.0, 1.75]
    dip: [0.0, 1.50]
  finger_velocity: 6.0
  finger_effort: {abduction: 1.0, flexion: 2.0}
