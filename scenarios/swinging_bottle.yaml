# Exp. 2 (Sec. 6.2): the bottle hanging on a rope, pushed at random so it keeps moving at up
# to 0.8 m/s.
kind: swinging_bottle
robot: neodavid
trials: 50
seed: 0
duration: 10.0
output: results/swinging_bottle
# The grasp pose at 25° about the palm normal (the robot's 40°): the arm's rule for this 30 cm
# bottle's places, as on the tabletop (`fingerflow pose swinging_bottle`).
controller: {kind: ff, rate_hz: 1000, finger_flow: {desired_rotation: {axis: [1.0, 0.0, 0.0], angle_deg: 90.0, spin_deg: 25.0}}}
tracker: {rate_hz: 30, latency: 0.033}
setup: {rope_length: 0.5, max_speed: 0.8, push_interval: [0.5, 1.5]}
