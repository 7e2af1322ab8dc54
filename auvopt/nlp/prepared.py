"""A mission made ready for the NLP: the output of the pipeline's first step
(:meth:`auvopt.nlp.planner.Planner.prepare`), the input of the tries and solves."""

from __future__ import annotations

from dataclasses import dataclass

from auvopt.nlp.guess import BaselinePlan, Phase
from auvopt.nlp.transcription import Structure
from auvopt.waypoint import Waypoint

__all__ = ["Prepared"]


@dataclass(frozen=True)
class Prepared:
    """A mission made ready for the NLP (:meth:`~auvopt.Planner.prepare`).

    Attributes
    ----------
    waypoints : list of Waypoint
        The validated mission.
    baseline : BaselinePlan
        The timed rule-based plan: initial guess, and fallback where it is valid.
    structure : Structure
        The NLP's shape (the cache key of the built NLP).
    phases : list of Phase
        The phases of every leg, in baseline time.
    """

    waypoints: list[Waypoint]
    baseline: BaselinePlan
    structure: Structure
    phases: list[Phase]
