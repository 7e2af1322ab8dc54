"""``Trajectory ==`` (every field by value) and ``Trajectory.allclose`` (the numbers within a
tolerance): a trajectory equals itself read back from JSON and CSV, and differs when any
one field does."""

from __future__ import annotations

import dataclasses
import io
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from auvopt import InvalidInput, Trajectory, Waypoint
from auvopt.trajectory import GridData, SolverStats, Status

from ..problems import bundled, paper_trajectory

CASES = [("typhoon", "baseline"), ("remus", "baseline"), ("seaglider", "baseline"),
         ("typhoon", "nlp"), ("remus", "nlp")]


def _nlp() -> Trajectory:
    traj = paper_trajectory("remus", "nlp")
    assert traj.grid is not None and traj.solver is not None
    return traj


@pytest.mark.parametrize(("name", "planner"), CASES)
def test_a_trajectory_equals_itself_read_back_from_json(name: str, planner: str) -> None:
    traj = paper_trajectory(name, planner)
    back = Trajectory.from_json(traj.to_json(vehicle=bundled(name)))
    assert back == traj and traj == back
    assert back is not traj and back.allclose(traj, rtol=0.0, atol=0.0)


@pytest.mark.parametrize(("name", "planner"), CASES)
@pytest.mark.parametrize("with_vehicle", [False, True])
def test_a_trajectory_equals_itself_read_back_from_csv(name: str, planner: str,
                                                       with_vehicle: bool) -> None:
    """The CSV file keeps every field exactly too (floats as their repr; grid and solver
    in ``#`` lines), so ``==`` holds, not only ``allclose``."""
    traj = paper_trajectory(name, planner)
    text = traj.to_csv(vehicle=bundled(name) if with_vehicle else None)
    back = Trajectory.from_csv(io.StringIO(text))
    assert back == traj
    assert back.allclose(traj, rtol=0.0, atol=0.0)


def test_non_finite_numbers_are_equal_after_a_round_trip() -> None:
    """NaN equals NaN in ``==`` and ``allclose`` (as numpy's ``equal_nan``); infinities
    equal the same infinity."""
    base = _nlp()
    assert base.solver is not None
    traj = dataclasses.replace(base, energy=math.nan, solver=dataclasses.replace(
        base.solver, objective=math.nan, solve_seconds=math.inf))
    for back in (Trajectory.from_json(traj.to_json()),
                 Trajectory.from_csv(io.StringIO(traj.to_csv()))):
        assert back == traj and back.allclose(traj)
    assert traj != base and not traj.allclose(base)
    assert dataclasses.replace(traj, energy=math.inf) != dataclasses.replace(
        traj, energy=-math.inf)


def _largest(values: np.ndarray) -> tuple[int, ...]:
    """The index of the entry of ``values`` largest in magnitude (of order 1 to 1e2 in
    these trajectories, so that a nudge of 1e-10 is within the default tolerance)."""
    k = np.unravel_index(int(np.argmax(np.abs(values))), values.shape)
    assert 1.0 <= abs(values[k]) < 1e3, values[k]
    return tuple(int(i) for i in k)


def _moved(traj: Trajectory, dz: float) -> list[Waypoint]:
    """The waypoints with the deepest one moved ``dz`` [m] down."""
    w = list(traj.waypoints)
    (k,) = _largest(traj.points[:, 2])
    w[k] = dataclasses.replace(w[k], z=w[k].z + dz)
    return w


def _grid(traj: Trajectory, **changes: Any) -> GridData:
    assert traj.grid is not None
    return dataclasses.replace(traj.grid, **changes)


def _state_nudged(traj: Trajectory, by: float) -> GridData:
    assert traj.grid is not None
    states = traj.grid.states.copy()
    states[_largest(states)] += by
    return _grid(traj, states=states)


def _knots_nudged(traj: Trajectory, by: float) -> np.ndarray:
    knots = traj.attitude_knots.copy()
    knots[_largest(knots[:, 2])[0], 2] += by
    return knots


def _solver(traj: Trajectory, *, iterations: int = 0, objective: float = 0.0
            ) -> SolverStats:
    """The solver stats with ``iterations`` more iterations and ``objective`` added."""
    assert traj.solver is not None
    return dataclasses.replace(traj.solver, iterations=traj.solver.iterations + iterations,
                               objective=traj.solver.objective + objective)


CHANGES: dict[str, Callable[[Trajectory], dict[str, Any]]] = {
    "waypoint": lambda t: {"waypoints": _moved(t, 1e-9)},
    "action": lambda t: {"actions": [*t.actions[:-1], "hold"]},
    "energy": lambda t: {"energy": t.energy + 1e-6},
    "status": lambda t: {"status": Status.ACCEPTABLE},
    "vehicle": lambda t: {"vehicle": "Remus 600"},
    "planner": lambda t: {"planner": "baseline"},
    "attitude_knots": lambda t: {"attitude_knots": _knots_nudged(t, 1e-9)},
    "attitude_knots_shape": lambda t: {"attitude_knots": t.attitude_knots[:-1]},
    "message": lambda t: {"message": "another note"},
    "grid_state": lambda t: {"grid": _state_nudged(t, 1e-9)},
    "grid_names": lambda t: {"grid": _grid(t, state_names=tuple(
        f"{n}'" for n in t.grid.state_names))},  # type: ignore[union-attr]
    "grid_phases": lambda t: {"grid": _grid(
        t, phase_of_interval=t.grid.phase_of_interval + 1)},  # type: ignore[union-attr]
    "grid_none": lambda t: {"grid": None},
    "solver_iterations": lambda t: {"solver": _solver(t, iterations=1)},
    "solver_objective": lambda t: {"solver": _solver(t, objective=0.5)},
    "solver_none": lambda t: {"solver": None},
    "lumped_pitch_resets": lambda t: {"lumped_pitch_resets": (10.0,)},
}


@pytest.mark.parametrize("field", sorted(CHANGES))
def test_one_field_different_is_unequal(field: str) -> None:
    traj = _nlp()
    other = dataclasses.replace(traj, **CHANGES[field](traj))
    assert other != traj and traj != other and (other == traj) is False


@pytest.mark.parametrize("field", ["action", "status", "vehicle", "planner", "message",
                                   "grid_names", "grid_phases", "grid_none",
                                   "solver_iterations", "solver_none",
                                   "attitude_knots_shape", "lumped_pitch_resets"])
def test_allclose_needs_the_labels_shapes_and_counts_identical(field: str) -> None:
    traj = _nlp()
    other = dataclasses.replace(traj, **CHANGES[field](traj))
    assert not other.allclose(traj, rtol=1.0, atol=1.0)


@pytest.mark.parametrize(("nudge", "close"), [(1e-13, True), (1e-10, True), (1e-6, False)])
def test_allclose_takes_the_numbers_within_the_tolerance(nudge: float, close: bool) -> None:
    """A waypoint depth, an attitude knot's pitch, a grid state and the energy nudged by
    ``nudge``: within ``atol + rtol |b|`` (defaults 1e-12 and 1e-9, values of order 1 to
    1e2) or not."""
    traj = _nlp()
    for change in (
            {"waypoints": _moved(traj, nudge)},
            {"attitude_knots": _knots_nudged(traj, nudge)},
            {"grid": _state_nudged(traj, nudge)},
            {"energy": traj.energy * (1.0 + nudge)}):
        other = dataclasses.replace(traj, **change)
        assert other.allclose(traj) is close, change.keys()
        assert other != traj


def test_allclose_tolerances() -> None:
    traj = _nlp()
    other = dataclasses.replace(traj, energy=traj.energy + 1e-3)
    assert not other.allclose(traj)
    assert other.allclose(traj, atol=1e-3 * (1 + 1e-9))
    assert other.allclose(traj, rtol=2e-3 / traj.energy, atol=0.0)
    assert not other.allclose(traj, rtol=0.5e-3 / traj.energy, atol=0.0)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"rtol": -1e-9}, r"rtol must be a finite number >= 0, got -1e-09"),
    ({"atol": math.nan}, r"atol must be a finite number >= 0, got nan"),
    ({"atol": math.inf}, r"atol must be a finite number >= 0, got inf"),
    ({"rtol": "1e-9"}, r"rtol must be a finite number >= 0, got '1e-9'"),
    ({"rtol": True}, r"rtol must be a finite number >= 0, got True"),
])
def test_allclose_refuses_bad_tolerances(kwargs: dict[str, Any], message: str) -> None:
    traj = _nlp()
    with pytest.raises(InvalidInput, match=f"^{message}$"):
        traj.allclose(traj, **kwargs)


def test_allclose_refuses_another_type() -> None:
    with pytest.raises(InvalidInput, match=r"^allclose compares two trajectories, got dict$"):
        _nlp().allclose({})  # type: ignore[arg-type]


def test_other_types_are_not_equal() -> None:
    traj = _nlp()
    assert traj.__eq__(3) is NotImplemented and traj.__eq__(traj.grid) is NotImplemented
    assert traj != 3 and traj != "optimal" and traj != traj.grid and traj is not None
    assert traj.grid is not None and traj.grid.__eq__(traj.grid.times) is NotImplemented
    assert traj in [paper_trajectory("typhoon", "nlp"), Trajectory.from_json(traj.to_json())]


def test_trajectories_and_grids_are_not_hashable_solver_stats_are() -> None:
    traj = _nlp()
    with pytest.raises(TypeError, match="unhashable type: 'Trajectory'"):
        hash(traj)
    with pytest.raises(TypeError, match="unhashable type: 'GridData'"):
        hash(traj.grid)
    assert isinstance(traj.solver, SolverStats)
    assert hash(traj.solver) == hash(dataclasses.replace(traj.solver))


def test_grid_data_compares_by_value() -> None:
    grid = _nlp().grid
    assert grid is not None
    copy = GridData(grid.times.copy(), grid.states.copy(), grid.controls.copy(),
                    tuple(grid.state_names), tuple(grid.control_names),
                    grid.phase_of_interval.copy())
    assert copy == grid and copy is not grid
    assert _grid(_nlp(), times=grid.times[:-1]) != grid
    assert _grid(_nlp(), controls=grid.controls + 1e-12) != grid


def test_the_derived_arrays_are_not_compared_but_follow_the_waypoints() -> None:
    """``_times`` and ``_points`` come from the waypoints: equal waypoints, equal
    trajectories, whatever container holds them."""
    traj = _nlp()
    other = dataclasses.replace(traj, waypoints=tuple(traj.waypoints),  # type: ignore[arg-type]
                                lumped_pitch_resets=list(traj.lumped_pitch_resets))  # type: ignore[arg-type]
    assert other == traj
    np.testing.assert_array_equal(other.points, traj.points)
