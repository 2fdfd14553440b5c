# Every shipped robot on the simulation study's roly-poly (issue 18): the paper claims Finger
# Flow fits any multi-fingered hand. Each robot draws its starts for its own arm (seed 0).
title: "Robots: neoDavid and the Allegro hand on an xArm7 on the roly-poly"
scenario: roly_poly
trials: 50
cells:
  neodavid: {}
  allegro_xarm7:
    overrides: {robot: allegro_xarm7}
