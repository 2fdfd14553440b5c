"""Robot models for Finger Flow (installed as ``fingerflow.robots``).

Each robot is a folder here with a URDF (the one source of its Pinocchio model, its MuJoCo
plant and its drawing), a ``robot.yaml`` and Finger Flow parameters with a hull fitted to
its hand: ``neodavid`` (built from the paper's data) and ``allegro_xarm7`` (public models).
Start from :func:`fingerflow.robots.load.load_spec`.
"""
