# The Allegro hand on the xArm7 (ours, not in the paper), over controllers/sequence.yaml.
# Pour: from home, joint4 +20 deg (lifts the hand ~16 cm) and the flange roll joint7 -60 deg
# (tilts the object, as neoDavid's forearm roll does in Table D.10); place: the lift held, the
# roll undone. n_c scales the paper's 6 of 20 finger joints to this hand's 16 (4.8, rounded up).
joints_min: 5
pour_posture_deg: [-82.3, -28.2, 61.7, 58.4, 152.1, 51.2, -285.1]
place_posture_deg: [-82.3, -28.2, 61.7, 58.4, 152.1, 51.2, -225.1]
posture_gain: [1, 1, 1, 1, 1, 1, 1]
