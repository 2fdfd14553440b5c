# Exp. 1 (Sec. 6.1): the ketchup bottle standing on a round table, on a 9 x 9 grid, table at
# 0.9 / 1.0 / 1.1 m, the arm started at random above the table with the bottle in view.
kind: tabletop
robot: neodavid
trials: 50
seed: 0
duration: 8.0
output: results/tabletop
# The grasp pose turned to 25° about the palm normal (the robot's: 40°, set on the roly-poly at
# the shoulder's height): of the spins the cage rule admits for this 30 cm bottle (21-50°), the
# one the arm holds best over the table's places below the shoulder (`fingerflow pose tabletop`).
controller: {kind: ff, rate_hz: 1000, finger_flow: {desired_rotation: {axis: [1.0, 0.0, 0.0], angle_deg: 90.0, spin_deg: 25.0}}}
object: {radius: 0.025, height: 0.3, mass: 0.5, friction: 0.8}
tracker: {rate_hz: 30, latency: 0.033, position_noise: 0.002, orientation_noise_deg: 1.0}
setup: {table_heights: [0.9, 1.0, 1.1], grid: 9, grid_span: 0.3}
