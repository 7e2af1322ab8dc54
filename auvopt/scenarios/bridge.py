"""The bridging node: an AUV relays between two acoustic nodes that cannot hear each other
(``docs/constraints.md`` §4; the use case of Franchi et al., WNS3 2018).

Two modems ``A = (0, 0, 10)`` and ``B = (4000, 0, 10)`` [m] talk at 25 kHz with a source
level of 165 dB re 1 uPa, noise 85 dB and a required SNR of 10 dB: Thorp's budget closes
at ``R = 2943.2 m`` (:class:`~auvopt.constraints.AcousticLink`), so ``A`` and ``B``
(4 km apart: ``TL = 78.4 dB > 70 dB``) are out of range of each other. The vehicle starts
and ends at ``(0, 300, 10)`` and must hold both links during the relay window
``[1500, 2500] s``; :func:`run_bridge` plans the least-energy way to do it and verifies
it. The relay point lies where B's range begins, on the side of the start: the least
travel that keeps both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvopt.constraints import AcousticLink, Constraint
from auvopt.nlp.planner import plan
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle, load_vehicle
from auvopt.verify import verify
from auvopt.waypoint import Waypoint

__all__ = ["NODE_A", "NODE_B", "WINDOW", "BridgeResult", "bridge_links", "run_bridge"]

NODE_A = (0.0, 0.0, 10.0)
NODE_B = (4000.0, 0.0, 10.0)
WINDOW = (1500.0, 2500.0)
#: the link budget: frequency [Hz], source level, noise level [dB re 1 uPa], SNR [dB]
LINK = {"frequency": 25e3, "source_level": 165.0, "noise_level": 85.0, "min_snr": 10.0}
MISSION = [Waypoint(0.0, 0.0, 300.0, 10.0), Waypoint(4000.0, 0.0, 300.0, 10.0)]


def bridge_links(window: tuple[float, float] = WINDOW) -> tuple[AcousticLink, AcousticLink]:
    """The links to ``A`` and ``B``, both held during ``window`` [s]."""
    return (AcousticLink(NODE_A, **LINK, during=window, name="link A"),
            AcousticLink(NODE_B, **LINK, during=window, name="link B"))


@dataclass(frozen=True)
class BridgeResult:
    """A verified bridging plan.

    Attributes
    ----------
    vehicle : Vehicle
    trajectory : Trajectory
    constraints : tuple of Constraint
        The two links.
    margins : ndarray, shape (2,)
        The least link margin [dB] of each link over the window (>= 0: the link holds).
    verified : bool
        ``verify`` passed with the links.
    """

    vehicle: Vehicle
    trajectory: Trajectory
    constraints: tuple[Constraint, ...]
    margins: np.ndarray
    verified: bool

    def format(self) -> str:
        """A short table: energy, the relay point, the least margin of each link."""
        t = np.linspace(*WINDOW, 101)
        relay = self.trajectory.positions(t).mean(axis=0)
        return "\n".join([
            f"{self.vehicle.name}: {self.trajectory.status}, energy "
            f"{self.trajectory.energy:.6g} J, verified {self.verified}",
            f"relay point (mean over {WINDOW[0]:g}-{WINDOW[1]:g} s): "
            f"({relay[0]:.1f}, {relay[1]:.1f}, {relay[2]:.1f}) m",
            *(f"{c.label}: range {getattr(c, 'max_range', float('nan')):.1f} m, least margin "
              f"{m:.4f} dB" for c, m in zip(self.constraints, self.margins))])


def run_bridge(vehicle: Vehicle | str = "remus", **options: object) -> BridgeResult:
    """Plan and verify the bridging mission (module docstring) for ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle or a bundled name; default the Remus.
    **options
        :func:`auvopt.plan` options (``grid``, ``solver``, ...).

    Returns
    -------
    BridgeResult
    """
    veh = load_vehicle(vehicle) if isinstance(vehicle, str) else vehicle
    links = bridge_links()
    traj = plan(veh, MISSION, constraints=list(links), **options)  # type: ignore[arg-type]
    report = verify(veh, traj, MISSION, constraints=list(links))
    t = np.linspace(*WINDOW, 201)
    p = traj.positions(t)
    margins = np.array([float(np.min(c.clearance(p, t))) for c in links])
    return BridgeResult(veh, traj, links, margins, report.passed)
