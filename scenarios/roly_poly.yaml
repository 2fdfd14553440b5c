# The simulation study (Sec. 6.4, Table 2): a cylinder with its centre of mass near its base
# rocks on a table after a random horizontal push; the hand starts around it, palmar or dorsal.
kind: roly_poly
robot: neodavid
trials: 50
seed: 0
duration: 8.0
output: results/roly_poly
controller:
  kind: ff
  rate_hz: 1000
  # the 6 cm cylinder rests on the palm (its surface 5 mm below {H}) with its centre at 2.5 cm
  finger_flow: {attractor: [0.0, 0.0, 0.03]}
object: {radius: 0.03, height: 0.2, mass: 0.4, com_offset: -0.085, round_base: true}
tracker: {rate_hz: 30, latency: 0.033}
setup: {side: both, initial_speed: [0.1, 0.4]}
