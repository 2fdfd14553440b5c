# Exp. 2 (Sec. 6.2): the bottle hanging on a rope, pushed at random so it keeps moving at up
# to 0.8 m/s.
kind: swinging_bottle
robot: neodavid
trials: 50
seed: 0
duration: 10.0
output: results/swinging_bottle
controller: {kind: ff, rate_hz: 1000}
tracker: {rate_hz: 30, latency: 0.033}
setup: {rope_length: 0.5, max_speed: 0.8, push_interval: [0.5, 1.5]}
