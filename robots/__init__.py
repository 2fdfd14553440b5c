"""Robot models for Finger Flow (installed as ``fingerflow.robots``).

Planned (issue "Robot models"): the neoDavid URDF for Pinocchio, MuJoCo and meshcat, and a
second public robot. Nothing here yet; the core method lives in ``fingerflow``.
"""
