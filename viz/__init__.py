"""Visualisation (installed as ``fingerflow.viz``): the robot, the hand hull and the flow in
meshcat, live during a run and in replay (also as a self-contained HTML page), and the
paper's figures of the flow as plots."""
