"""Content keys: equality, hashing, pickling to worker processes, immutability."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

from auvopt.environment import (
    Cylinder,
    DepthProfileCurrent,
    DoubleGyre,
    Environment,
    FlatSeabed,
    GriddedCurrent,
    GriddedSeabed,
    RankineVortex,
    Seamount,
    ShearCurrent,
    Sphere,
    UniformCurrent,
)

RNG = np.random.default_rng(3)
AX = (np.linspace(0, 10, 4), np.linspace(0, 5, 3), np.linspace(0, 2, 2), np.linspace(0, 60, 2))
U4, V4 = RNG.normal(size=(4, 3, 2, 2)), RNG.normal(size=(4, 3, 2, 2))


def make_all() -> list[object]:
    """One of every environment object, built fresh (equal content on every call)."""
    h = np.arange(12.0).reshape(4, 3) + 50
    return [
        UniformCurrent(0.1, 0.2), ShearCurrent(0.1, 0.0, dudz=0.01), RankineVortex(1, 2, 3, 0.4),
        DoubleGyre(Lx=100.0, Ly=50.0),
        DepthProfileCurrent([0.0, 5.0, 9.0], [0.1, 0.2, 0.3], [0.0, 0.0, 0.1]),
        GriddedCurrent(*AX[:3], U4[..., 0], V4[..., 0]),
        GriddedCurrent(*AX[:3], U4, V4, w=0.1 * U4, t=AX[3]),
        FlatSeabed(40.0), Seamount(100.0, 50.0, 0.0, 0.0, 20.0), GriddedSeabed(*AX[:2], h),
        Cylinder(0, 0, 5, z_min=1, margin=1, name="c"), Sphere(1, 2, 3, 4),
        Environment(current=GriddedCurrent(*AX[:3], U4, V4, t=AX[3]),
                    seabed=GriddedSeabed(*AX[:2], h), min_altitude=2.0,
                    zones=(Sphere(1, 2, 3, 4), Cylinder(0, 0, 5))),
    ]


@pytest.mark.parametrize("i", range(len(make_all())))
def test_equal_content_equal_key_and_hash(i: int) -> None:
    a, b = make_all()[i], make_all()[i]
    assert a is not b and a == b and hash(a) == hash(b)
    assert a.key == b.key  # type: ignore[attr-defined]
    assert {a: 1}[b] == 1


@pytest.mark.parametrize("i", range(len(make_all())))
def test_pickle_round_trip(i: int) -> None:
    obj = make_all()[i]
    back = pickle.loads(pickle.dumps(obj))
    assert back == obj and hash(back) == hash(obj) and type(back) is type(obj)


def test_unpickled_fields_evaluate_identically() -> None:
    c = GriddedCurrent(*AX[:3], U4, V4, w=0.1 * U4, t=AX[3])
    back = pickle.loads(pickle.dumps(c))
    pts, t = RNG.uniform(-1, 11, size=(50, 3)), RNG.uniform(0, 60, 50)
    np.testing.assert_array_equal(back.velocity(pts, t), c.velocity(pts, t))


def test_different_content_differs() -> None:
    u2 = U4[..., 0].copy()
    u2[1, 1, 1] += 1e-12
    assert GriddedCurrent(*AX[:3], u2, V4[..., 0]) != GriddedCurrent(*AX[:3], U4[..., 0],
                                                                      V4[..., 0])
    assert UniformCurrent(0.1, 0.2) != ShearCurrent(0.1, 0.2)
    assert Sphere(1, 2, 3, 4) != Sphere(1, 2, 3, 4, name="x")
    assert GriddedCurrent(*AX[:3], U4[..., 0], V4[..., 0]) != GriddedCurrent(
        *AX[:3], U4[..., 0], V4[..., 0], w=np.zeros((4, 3, 2)))
    assert Environment() != Environment(min_altitude=1.0)
    assert UniformCurrent(0.0, 0.0) != 0


def test_arrays_are_read_only_float64_copies() -> None:
    x = [0, 1, 2, 3]  # ints
    u = np.zeros((4, 3, 2))
    c = GriddedCurrent(x, AX[1], AX[2], u, u)
    u[0, 0, 0] = 5.0  # the caller's array is not shared
    assert c.u[0, 0, 0] == 0.0
    for a in (c.x, c.y, c.z, c.u, c.v):
        assert a.dtype == np.float64 and not a.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        c.u[0, 0, 0] = 1.0


def test_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        UniformCurrent(0.1, 0.2).u = 0.3  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        Environment().min_altitude = 3.0  # type: ignore[misc]
