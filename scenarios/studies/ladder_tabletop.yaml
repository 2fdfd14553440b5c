# The ladder (issue 13's layers, scenarios/studies/ladder.yaml) on the tabletop experiment
# (Exp. 1: the 30 cm bottle standing on the table; 50 starts as the experiment's file): the
# perception, then the arm's servo tracking, then the arm itself removed, on the same starts.
# Run it on a seed the experiment's shipped file does not use, as docs/results.md does
# (`--seed 1`): there perfect perception loses grasps the shipped tracker makes (version 0.24.0).
title: "Ladder on the tabletop: the layers between Finger Flow and a grasp of a standing bottle"
scenario: tabletop
trials: 50
cells:
  shipped: {}
  perfect_perception:
    overrides: {tracker: {perfect: true}}
  exact_arm:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, arm_tracking: exact}}
  floating_hand:
    overrides: {tracker: {perfect: true}, robot: {name: neodavid, mount: floating}}
