# Table 2 (Sec. 6.4.1): the swinging roly-poly grasped by PBVS, open-loop FF and FF from the
# same 294 random hand starts (trial k has the same seed, so the same start, in every cell),
# first attempt only, split by the object's start side (dorsal x3 < 0, palmar x3 >= 0).
title: "Table 2: grasp success of PBVS, open-loop FF and FF on the roly-poly"
scenario: roly_poly
trials: 294
cells:
  pbvs:
    overrides: {controller: {kind: pbvs}}
    paper: {dorsal: [0, 134], palmar: [62, 160], total: [62, 294]}
  open_loop_ff:
    overrides: {controller: {kind: open_loop_ff}}
    paper: {dorsal: [30, 134], palmar: [49, 160], total: [79, 294]}
  ff:
    overrides: {controller: {kind: ff}}
    paper: {dorsal: [134, 134], palmar: [159, 160], total: [293, 294]}
  # Ours, on the same starts: FF with the arm of the paper's simulation (Sec. 6.4: a 7-DoF
  # neoDavid; the hardware and our scenarios lock the wrist, footnote 6). (The cylinder taken
  # up to a spin about its own axis, once a cell of its own, is neoDavid's default since 0.3.0.)
  ff_7dof:
    overrides: {robot: {name: neodavid, unlock: [wrist_1, wrist_2]}, controller: {kind: ff}}
