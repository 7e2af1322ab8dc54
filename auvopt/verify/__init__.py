"""The independent checker: every trajectory a planner returns passes :func:`verify`.

It reads only the :class:`~auvopt.Trajectory`, the :class:`~auvopt.Vehicle`, the user's
mission and the :class:`~auvopt.Environment`, and imports nothing of the planners
(``auvopt.baseline``, ``auvopt.nlp``), so a modelling bug in a planner cannot hide
itself (``docs/models.md`` §6).

- :mod:`auvopt.verify.core`: violations, tolerances, segments;
- :mod:`auvopt.verify.checks`: the vehicle and mission checks and :func:`verify`;
- :mod:`auvopt.verify.kinds`: each vehicle kind's own checks and power, one record per
  kind (:mod:`auvopt.verify.hover`, :mod:`auvopt.verify.torpedo`,
  :mod:`auvopt.verify.glider`);
- :mod:`auvopt.verify.environment`: currents, acceleration limits, yaw power, seabed and
  no-go zones.
"""

from auvopt.verify.checks import verify
from auvopt.verify.core import DEFAULT_TOLERANCES, Tolerances, Violation
from auvopt.verify.glider import steady_glide_buoyancy
from auvopt.verify.report import VerificationReport

__all__ = [
    "DEFAULT_TOLERANCES",
    "Tolerances",
    "VerificationReport",
    "Violation",
    "steady_glide_buoyancy",
    "verify",
]
