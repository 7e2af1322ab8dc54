"""The rule-based planner of Franchi et al. (WNS3 2018), re-implemented correctly.

Entry point :func:`check_path`; per-kind rules in :mod:`.hover`, :mod:`.torpedo` and
:mod:`.glider`, registered in ``LEG_RULES`` (``auvopt.baseline.planner``); timing of the primitive
manoeuvres in :mod:`.schedule`.
"""

from auvopt.baseline.planner import check_path, initial_heading, leg_earliest_arrival

__all__ = ["check_path", "initial_heading", "leg_earliest_arrival"]
