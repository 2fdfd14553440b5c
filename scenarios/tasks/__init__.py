"""The shipped scenario kinds, one file each (see ``fingerflow.scenarios.task``)."""

from fingerflow.scenarios.tasks import handover, roly_poly, swinging_bottle, tabletop

__all__ = ["handover", "roly_poly", "swinging_bottle", "tabletop"]
