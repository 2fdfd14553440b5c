"""Closed-loop scenarios on the MuJoCo plant (installed as ``fingerflow.scenarios``).

In progress (issue "Scenarios"): scenario files (``spec``), the simulated 30 Hz tracker
(``tracker``), the append-only results file (``results``) and a first cut of the trial
runner (``trial``). The ``fingerflow run`` command, the shipped scenario files, plots and
the measured results are still to come.
"""
