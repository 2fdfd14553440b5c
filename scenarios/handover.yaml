# Exp. 3 (Sec. 6.3): a simulated human hand brings the bottle (cooperative) or evades
# (adversarial), and lets go once the robot's grasp is confirmed.
kind: handover
robot: neodavid
trials: 50
seed: 0
duration: 10.0
output: results/handover
controller: {kind: ff, rate_hz: 1000}
tracker: {rate_hz: 30, latency: 0.033}
setup: {mode: cooperative, release_delay: 0.2}
