"""transmission_loss against ns-3's own UanPropModelThorp (marker ``ns3``, skipped when
``from ns import ns`` fails: ``pip install 'auvopt[ns3]'``)."""

from __future__ import annotations

from typing import Any

import pytest

from auvopt.constraints import transmission_loss


@pytest.fixture(scope="module")
def ns() -> Any:
    """The ns-3 bindings' namespace (about 10 s to import), or skip."""
    pytest.importorskip("ns", reason="ns-3 Python bindings not installed (auvopt[ns3])")
    from ns import ns as bindings

    return bindings


def ns3_path_loss(ns: Any, distance: float, frequency_hz: int,
                  spreading: float | None = None) -> float:
    """``UanPropModelThorp::GetPathLossDb`` between two nodes ``distance`` [m] apart."""
    a = ns.CreateObject[ns.ConstantPositionMobilityModel]()
    b = ns.CreateObject[ns.ConstantPositionMobilityModel]()
    a.SetPosition(ns.Vector(10.0, -20.0, 30.0))
    # along a diagonal, so all three coordinates enter the distance
    step = distance / 3**0.5
    b.SetPosition(ns.Vector(10.0 + step, -20.0 + step, 30.0 + step))
    assert a.GetDistanceFrom(b) == pytest.approx(distance, rel=1e-14)
    mode = ns.UanTxModeFactory.CreateMode(ns.UanTxMode.FSK, 1000, 1000, frequency_hz, 4000, 2,
                                          "fsk")
    assert mode.GetCenterFreqHz() == frequency_hz
    # CreateObject, not the bare constructor: only it sets the attributes' defaults
    # (SpreadCoef 1.5; the constructed object's is 0)
    prop = ns.CreateObject[ns.UanPropModelThorp]()
    if spreading is not None:
        prop.SetAttribute("SpreadCoef", ns.DoubleValue(spreading))
    return float(prop.GetPathLossDb(a, b, mode))


@pytest.mark.ns3
def test_ns3_thorp_at_1km_25khz(ns: Any) -> None:
    loss = ns3_path_loss(ns, 1000.0, 25000)
    assert loss == pytest.approx(transmission_loss(1000.0, 25e3), rel=1e-9)
    assert loss == pytest.approx(51.1048, abs=1e-4)


@pytest.mark.ns3
@pytest.mark.parametrize("distance", [1.0, 37.5, 250.0, 2500.0, 12000.0])
@pytest.mark.parametrize("frequency_hz", [300, 400, 1000, 9000, 25000, 70000])
def test_ns3_thorp_distances_and_frequencies(ns: Any, distance: float,
                                             frequency_hz: int) -> None:
    loss = ns3_path_loss(ns, distance, frequency_hz)
    assert loss == pytest.approx(transmission_loss(distance, float(frequency_hz)), rel=1e-9,
                                 abs=1e-12)


@pytest.mark.ns3
@pytest.mark.parametrize("spreading", [1.0, 2.0])
def test_ns3_thorp_spreading(ns: Any, spreading: float) -> None:
    loss = ns3_path_loss(ns, 800.0, 12000, spreading)
    assert loss == pytest.approx(transmission_loss(800.0, 12e3, spreading), rel=1e-9)


@pytest.mark.ns3
def test_ns3_thorp_at_zero_range(ns: Any) -> None:
    """ns-3 returns log10(0) = -inf for co-located nodes; transmission_loss returns 0."""
    assert ns3_path_loss(ns, 0.0, 25000) == float("-inf")
    assert transmission_loss(0.0, 25e3) == 0.0
