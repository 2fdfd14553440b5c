# Exp. 3 (Sec. 6.3): a simulated human hand brings the bottle (cooperative) or evades
# (adversarial), and lets go once the robot's grasp is confirmed.
kind: handover
robot: neodavid
trials: 50
seed: 0
duration: 10.0
output: results/handover
# The grasp pose at 25° about the palm normal (the robot's 40°): the arm's rule for this 30 cm
# bottle's places, as on the tabletop (`fingerflow pose handover`).
controller: {kind: ff, rate_hz: 1000, finger_flow: {desired_rotation: {axis: [1.0, 0.0, 0.0], angle_deg: 90.0, spin_deg: 25.0}}}
tracker: {rate_hz: 30, latency: 0.033}
setup: {mode: cooperative}  # the human lets go as the grasp is confirmed (setup.release_delay 0)
