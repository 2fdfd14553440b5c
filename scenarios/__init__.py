"""Closed-loop scenarios on the MuJoCo plant (installed as ``fingerflow.scenarios``).

Planned (issue "Scenarios"). Nothing here yet.
"""
