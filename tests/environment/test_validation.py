"""Bad input raises InvalidInput with one message naming the value and the limit."""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca
import numpy as np
import pytest

from auvopt import InvalidInput
from auvopt.environment import (
    Cylinder,
    DepthProfileCurrent,
    DoubleGyre,
    FlatSeabed,
    GriddedCurrent,
    GriddedSeabed,
    RankineVortex,
    Seamount,
    ShearCurrent,
    Sphere,
    UniformCurrent,
)

X, Y, Z = np.linspace(0, 1, 4), np.linspace(0, 1, 3), np.linspace(0, 1, 2)
G = np.zeros((4, 3, 2))

CASES: list[tuple[Callable[[], object], str]] = [
    (lambda: UniformCurrent(math.nan, 0.0), r"UniformCurrent.u must be finite, got nan"),
    (lambda: UniformCurrent(0.0, "1"), r"UniformCurrent.v must be a real number"),  # type: ignore[arg-type]
    (lambda: UniformCurrent(0.0, 0.0, True), r"UniformCurrent.w must be a real number"),
    (lambda: ShearCurrent(0.0, 0.0, dudz=math.inf), r"ShearCurrent.dudz must be finite"),
    (lambda: RankineVortex(0, 0, 0.0, 1.0), r"RankineVortex.radius must be > 0, got 0"),
    (lambda: RankineVortex(0, 0, -2.0, 1.0), r"RankineVortex.radius must be > 0, got -2"),
    (lambda: RankineVortex(0, 0, 2.0, -1.0), r"max_speed must be >= 0 \(use clockwise"),
    (lambda: RankineVortex(0, 0, 2.0, 1.0, clockwise=1), r"clockwise must be a bool"),  # type: ignore[arg-type]
    (lambda: DoubleGyre(Lx=0.0), r"DoubleGyre.Lx must be > 0, got 0"),
    (lambda: DoubleGyre(eps=-0.1), r"DoubleGyre.eps must be >= 0, got -0.1"),
    (lambda: DepthProfileCurrent([0.0], [1.0], [1.0]), r"z must be a 1-D axis of >= 2 points"),
    (lambda: DepthProfileCurrent([0, 5, 5], [1, 1, 1], [1, 1, 1]),
     r"DepthProfileCurrent.z must be strictly increasing: .*z\[2\]=5 <= .*z\[1\]=5"),
    (lambda: DepthProfileCurrent([0, 5, 9], [1, 1], [1, 1, 1]),
     r"DepthProfileCurrent.u must have shape \(3,\) \(the grid axes\), got \(2,\)"),
    (lambda: DepthProfileCurrent([0, 5, 9], [1, 1, 1], [1, 1, 1], [0, math.nan, 0]),
     r"DepthProfileCurrent.w must be finite: 1 non-finite entries, first at index \(1,\)"),
    (lambda: GriddedCurrent(X[::-1], Y, Z, G, G), r"GriddedCurrent.x must be strictly increasing"),
    (lambda: GriddedCurrent(X, Y, [0, math.inf], G, G), r"GriddedCurrent.z must be finite"),
    (lambda: GriddedCurrent(X, Y, Z, G[:, :, :1], G),
     r"GriddedCurrent.u must have shape \(4, 3, 2\) \(the grid axes\), got \(4, 3, 1\)"),
    (lambda: GriddedCurrent(X, Y, Z, G, G, t=[0, 10]),
     r"GriddedCurrent.u must have shape \(4, 3, 2, 2\)"),
    (lambda: GriddedCurrent(X, Y, Z, G, "v"), r"GriddedCurrent.v must be an array of real"),
    (lambda: FlatSeabed(0.0), r"FlatSeabed.depth must be > 0, got 0"),
    (lambda: Seamount(100, -1, 0, 0, 10), r"Seamount.height must be >= 0, got -1"),
    (lambda: Seamount(100, 10, 0, 0, 0), r"Seamount.radius must be > 0, got 0"),
    (lambda: GriddedSeabed(X, Y, np.zeros((3, 4))),
     r"GriddedSeabed.depth must have shape \(4, 3\)"),
    (lambda: Cylinder(0, 0, -1.0), r"Cylinder.radius must be > 0, got -1"),
    (lambda: Cylinder(0, 0, 1.0, margin=-0.5), r"Cylinder.margin must be >= 0, got -0.5"),
    (lambda: Cylinder(0, 0, 1.0, z_min=20, z_max=10),
     r"Cylinder.z_min=20 must be <= z_max=10"),
    (lambda: Cylinder(0, 0, 1.0, z_min=math.nan), r"Cylinder.z_min must be finite"),
    (lambda: Cylinder(0, 0, 1.0, name=3), r"Cylinder.name must be a str"),  # type: ignore[arg-type]
    (lambda: Cylinder(0, 0, 1.0, sharpness=0), r"Cylinder.sharpness must be > 0"),
    (lambda: Sphere(0, 0, math.inf, 1.0), r"Sphere.z must be finite"),
    (lambda: Sphere(0, 0, 0, 1.0, margin=-1), r"Sphere.margin must be >= 0"),
]


@pytest.mark.parametrize(("build", "match"), CASES)
def test_constructor_rejects(build: Callable[[], object], match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        build()


@pytest.mark.parametrize(("points", "match"), [
    (np.zeros(3), r"points must have shape \(n, 3\), got \(3,\)"),
    (np.zeros((4, 2)), r"points must have shape \(n, 3\), got \(4, 2\)"),
    ([[0, 0, math.nan]], r"points must be finite"),
])
def test_velocity_rejects_bad_points(points: object, match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        UniformCurrent(0, 0).velocity(points)  # type: ignore[arg-type]


def test_bad_times_and_xy() -> None:
    with pytest.raises(InvalidInput, match=r"t must be a scalar or have shape \(2,\), got \(3,\)"):
        DoubleGyre().velocity(np.zeros((2, 3)), [0, 1, 2])
    with pytest.raises(InvalidInput, match=r"t must be finite"):
        DoubleGyre().velocity(np.zeros((1, 3)), math.nan)
    with pytest.raises(InvalidInput, match=r"xy must have shape \(n, 2\)"):
        FlatSeabed(10).depth(np.zeros((2, 3)))
    with pytest.raises(InvalidInput, match=r"points must have shape \(n, 3\)"):
        Sphere(0, 0, 0, 1).clearance(np.zeros((2, 2)))


def test_symbolic_shapes_checked() -> None:
    with pytest.raises(InvalidInput, match=r"p must be a CasADi column of shape \(3, 1\)"):
        UniformCurrent(0, 0).symbolic(ca.SX.sym("p", 2), ca.SX.sym("t"))
    with pytest.raises(InvalidInput, match=r"t must be a CasADi column of shape \(1, 1\)"):
        UniformCurrent(0, 0).symbolic(ca.SX.sym("p", 3), ca.SX.sym("t", 2))
    with pytest.raises(InvalidInput, match=r"p must be a CasADi column"):
        Sphere(0, 0, 0, 1).symbolic_clearance(ca.SX.sym("p", 1, 3))
    with pytest.raises(InvalidInput, match=r"x must be a CasADi column"):
        FlatSeabed(10).symbolic(ca.SX.sym("x", 2), ca.SX.sym("y"))
