"""Visualisation in meshcat and plots (installed as ``fingerflow.viz``).

Planned (issue "Visualisation"). Nothing here yet.
"""
