"""Arm controllers fed by Finger Flow (installed as ``fingerflow.controllers``).

Planned (issue "Controllers"): QP differential IK on Pinocchio, the paper's pseudo-inverse,
baselines, grasp confirmation and pouring. Nothing here yet.
"""
