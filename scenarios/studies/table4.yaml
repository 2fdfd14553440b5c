# Table 4 (Sec. 6.4.3): FF with the hand hull's thickness doubled and halved and its thumb
# coverage partial and over, 102 trials each, against the original hull, on starts that risk
# a thumb collision: the object's centre outside D_0 within 45 deg of the hull's thumb knot
# (judged on the original hull, so every cell has the same starts), on the roly-poly.
#
# The paper changes "the distance between the orange contours" (l_w0, Table A.7: 0.02 m) and
# "the height of the hull near the thumb" (Fig. 30) without numbers. Ours: l_w0 x2 and x1/2;
# the thumb knot's segment lengths (Table A.7: 0.050/0.050/0.040 m) x0.6 (the hull ends short
# of the thumb's distal segment) and x1.4 (the hull reaches past the thumb's tip).
# `hull` fields replace those of the robot's hull file; `knots` entries are merged by name.
title: "Table 4: FF success by hand-hull thickness and thumb coverage"
scenario: roly_poly
trials: 102
overrides:
  setup: {start_region: thumb, thumb_sector: 45.0}
cells:
  original:
    paper: {rate: 0.98}
  thickness_double:
    # the thicker padded palm's top is at 0.035 m, above the roly-poly's x*: lift x* by as much
    overrides: {controller: {finger_flow: {attractor: [0.0, 0.0, 0.04]}}}
    hull: {thickness: 0.04}
    paper: {rate: 0.71, difference: -0.27}
  thickness_half:
    hull: {thickness: 0.01}
    paper: {rate: 0.89, difference: -0.09}
  thumb_partial:
    hull: {knots: {thumb: {lengths: [0.030, 0.030, 0.024]}}}
    paper: {rate: 0.64, difference: -0.34}
  thumb_over:
    hull: {knots: {thumb: {lengths: [0.070, 0.070, 0.056]}}}
    paper: {rate: 0.79, difference: -0.19}
