"""Closed-loop scenarios on the MuJoCo plant (installed as ``fingerflow.scenarios``).

Scenario files (``spec``, one shipped per kind), the simulated 30 Hz tracker (``tracker``),
the trial runner (``trial``), resumable parallel runs (``run``, ``fingerflow run``), the
results file (``results``) and plots (``plots``). In progress: the loop runs, grasps do not
succeed yet.
"""
