# Table 4 (Sec. 6.4.3) with the paper's padding: every cell of table4.yaml, each hull padded by
# r_o/2 per side (Eq. (A.13), `inflation: 0.5`) instead of the shipped Minkowski sum (r_o per
# side, robots/neodavid/hull.yaml). One change on the same starts as table4.yaml's (the starts are
# judged on the robot's shipped hull): compare a cell here with its namesake there to see what the
# padding does to the hull's thickness and thumb coverage (docs/results.md, version 0.25.0).
title: "Table 4 with the paper's padding (Eq. (A.13), inflation 0.5)"
scenario: roly_poly
trials: 102
overrides:
  setup: {start_region: thumb, thumb_sector: 45.0}
cells:
  original:
    hull: {inflation: 0.5}
    paper: {rate: 0.98}
  thickness_double:
    # the thicker padded palm's top is at 0.035 m, above the roly-poly's x*: lift x* by as much
    overrides: {controller: {finger_flow: {attractor: [0.0, 0.0, 0.04]}}}
    hull: {thickness: 0.04, inflation: 0.5}
    paper: {rate: 0.71, difference: -0.27}
  thickness_half:
    hull: {thickness: 0.01, inflation: 0.5}
    paper: {rate: 0.89, difference: -0.09}
  thumb_partial:
    hull: {inflation: 0.5, knots: {thumb: {lengths: [0.030, 0.030, 0.024]}}}
    paper: {rate: 0.64, difference: -0.34}
  thumb_over:
    hull: {inflation: 0.5, knots: {thumb: {lengths: [0.070, 0.070, 0.056]}}}
    paper: {rate: 0.79, difference: -0.19}
