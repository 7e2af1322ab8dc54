"""The bridging plan (:mod:`auvopt.scenarios.bridge`) against a real ns-3 UAN simulation.

Marker ``ns3``; skipped when ``from ns import ns`` fails (``pip install 'auvopt[ns3]'``).

:func:`~auvopt.scenarios.bridge.run_bridge` plans the Remus so that it holds the links to
the modems ``A = (0, 0, 10)`` and ``B = (4000, 0, 10)`` m during ``[1500, 2500]`` s:
Thorp's budget ``SL - TL(r) - NL >= SNR_min`` (25 kHz, 165 dB re 1 uPa, 85 dB, 10 dB,
spreading 1.5) closes at ``R = 2943.2 m``. Here ns-3 flies that plan and lets the modems
talk, with nothing of auvopt inside the simulation but the waypoints:

- three nodes: A and B on ``ConstantPositionMobilityModel``, the AUV on a
  ``WaypointMobilityModel`` filled by :func:`auvopt.output.ns3.install`;
- one ``UanChannel`` with ``UanPropModelThorp`` (``SpreadCoef`` 1.5: its path loss is
  the budget's ``TL``, its delay ``r / 1500 m/s``) and ns-3's ``UanNoiseModelDefault``
  (Wenz's curves) at the wind speed (about 13.2 m/s, found by bisection on ns-3's own
  ``GetNoiseDbHz``) at which the noise in the mode's band,
  ``GetNoiseDbHz(25 kHz) + 10 log10(4000 Hz)``, is the budget's ``NL = 85 dB``: the
  noise ``UanPhyGen`` puts into ``UanPhyCalcSinrDefault``;
- every node a ``UanNetDevice`` (``UanMacAloha``, ``UanTransducerHd``, ``UanPhyGen``)
  with one FSK mode at 25 kHz (1 kbit/s, 4 kHz band) and ``TxPower`` = SL = 165 dB: the
  channel subtracts the path loss from ``TxPower`` and the transducer adds no gain, so
  the received level is ``SL - TL(r)`` dB re 1 uPa;
- decoding by ``UanPhyPerGenDefault`` alone: its ``Threshold`` is ``SNR_min`` less the
  link's verification tolerance (1e-6 dB, ``AcousticLink.tolerance``), and the PHY's
  acquisition threshold ``RxThreshold`` is lowered to -100 dB so that every arriving
  packet ends in a ``RxOk`` or a ``RxError`` trace with its SINR. The tolerance matters:
  the least-travel plan sits on the edge of B's range, and at t = 1500 s its margin to B
  is -9e-8 dB (verified, since within 1e-6 dB), so a strict 10 dB threshold would lose
  B's packet sent then. The PER is 0 or 1, so the run is deterministic.

A sends a 20-byte packet (23 with the MAC header) every 40 s from 0 s to 4000 s, B
20 s after each of A's up to 3980 s (so B sends at both ends of the window, where its
margin is about 0 dB, and no two packets overlap at a receiver). The simulation is
stepped from send to send; a small C++ recorder (``cppyy.cppdef``) counts the PHYs'
``RxOk`` / ``RxError`` traces by packet uid. Checked:

- ns-3's SINR of every packet at every receiver is ``SL - TL(r) - NL`` (``r`` the
  distance at the send time, from ``Trajectory.positions``) to 1e-9 dB, and it is
  decoded at ``t + r / 1500 + 8 * 23 / 1000`` s; the AUV's ns-3 position at each send
  is ``Trajectory.positions`` to 1 um;
- the AUV receives every packet A and B send during ``[1500, 2500]`` s (the window's B
  distances are at most ``R`` within the range tolerance ``1e-6 R``);
- a packet is received iff its budget holds (margin >= -1e-6 dB), so none sent from
  farther than ``R`` arrives (B's packets before and after the window, from up to
  3997 m), and the AUV hears B exactly during the window it was planned for;
- A and B, 4000 m apart (``TL = 78.45 dB``, SINR 1.55 dB), never receive each other's
  packets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from auvopt.constraints import AcousticLink, transmission_loss
from auvopt.output.ns3 import install
from auvopt.scenarios.bridge import NODE_A, NODE_B, WINDOW, run_bridge
from auvopt.trajectory import Trajectory

pytestmark = [pytest.mark.ns3, pytest.mark.timeout(300)]

NAMES = ("A", "B", "AUV")
SENDERS = (0, 1)  # A, B
PERIOD = 40.0  # [s] between two packets of one modem
OFFSET = 20.0  # [s] B sends this long after A
PAYLOAD = 20  # [bytes] before UanMacAloha's header
DATA_RATE = 1000  # [bit/s] of the mode
BANDWIDTH = 4000  # [Hz] of the mode
SOUND_SPEED = 1500.0  # [m/s]: UanPropModelThorp's delay
ACQUISITION_DB = -100.0  # UanPhyGen RxThreshold: acquire every packet, let the PER decide
END_MARGIN = 10.0  # [s] simulated after the last send (the longest delay is < 3 s)

RECORDER = """
namespace auvopt_test_bridge {
using namespace ns3;
// The RxOk / RxError traces of one UanPhyGen: time [s], SINR [dB], packet uid, decoded
struct Recorder {
    std::vector<double> time, sinr;
    std::vector<uint64_t> uid;
    std::vector<int> ok;
    void Add(Ptr<const Packet> p, double sinrDb, int good) {
        time.push_back(Simulator::Now().GetSeconds());
        sinr.push_back(sinrDb);
        uid.push_back(p->GetUid());
        ok.push_back(good);
    }
    void Ok(Ptr<const Packet> p, double sinrDb, UanTxMode) { Add(p, sinrDb, 1); }
    void Error(Ptr<const Packet> p, double sinrDb, UanTxMode) { Add(p, sinrDb, 0); }
};
bool Connect(Ptr<UanPhyGen> phy, Recorder* r) {
    bool ok = phy->TraceConnectWithoutContext("RxOk", MakeCallback(&Recorder::Ok, r));
    bool err = phy->TraceConnectWithoutContext("RxError", MakeCallback(&Recorder::Error, r));
    return ok && err;
}
}
"""


@dataclass(frozen=True)
class Send:
    """A packet one modem sent: time [s], sender index, ns-3 uid, size [bytes] on the air,
    and the AUV's ns-3 position then [m]."""

    time: float
    sender: int
    uid: int
    size: int
    auv: tuple[float, float, float]


@dataclass(frozen=True)
class Reception:
    """A PHY's verdict on one packet: decode time [s], SINR [dB], decoded or not."""

    time: float
    sinr: float
    ok: bool


@dataclass(frozen=True)
class Bridge:
    """The plan, its links and what ns-3 made of it."""

    trajectory: Trajectory
    links: tuple[AcousticLink, AcousticLink]
    wind: float  # [m/s] of UanNoiseModelDefault
    band_noise: float  # [dB re 1 uPa] in the mode's band
    sends: list[Send]
    heard: list[dict[int, Reception]]  # per node: uid -> its verdict

    def node(self, index: int) -> np.ndarray:
        """The fixed position of A (0) or B (1) [m]."""
        return np.array((NODE_A, NODE_B)[index], dtype=float)

    def distance(self, send: Send, receiver: int) -> float:
        """Receiver to sender at the send time [m], from the trajectory."""
        def where(i: int) -> np.ndarray:
            if i < 2:
                return self.node(i)
            p: np.ndarray = self.trajectory.positions(np.array([send.time]))[0]
            return p

        return float(np.linalg.norm(where(receiver) - where(send.sender)))

    def snr(self, distance: float) -> float:
        """The budget's ``SL - TL(r) - NL`` [dB]."""
        link = self.links[0]
        loss = transmission_loss(distance, link.frequency, link.spreading)
        return link.source_level - loss - link.noise_level


@pytest.fixture(scope="module")
def ns() -> Any:
    """The ns-3 bindings' namespace (about 10 s to import), or skip."""
    pytest.importorskip("ns", reason="ns-3 Python bindings not installed (auvopt[ns3])")
    from ns import ns as bindings

    return bindings


def band_noise_wind(ns: Any, mode: Any, level: float) -> tuple[Any, float]:
    """A ``UanNoiseModelDefault`` whose noise in ``mode``'s band is ``level`` [dB], and
    its wind speed [m/s] (the noise grows strictly with the wind: bisection)."""
    noise = ns.CreateObject[ns.UanNoiseModelDefault]()
    f_khz = mode.GetCenterFreqHz() / 1000.0
    band = 10.0 * math.log10(mode.GetBandwidthHz())

    def in_band(wind: float) -> float:
        noise.SetAttribute("Wind", ns.DoubleValue(wind))
        return float(noise.GetNoiseDbHz(f_khz)) + band

    lo, hi = 0.0, 100.0
    assert in_band(lo) < level < in_band(hi)
    while hi - lo > 1e-13 * hi:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        lo, hi = (mid, hi) if in_band(mid) < level else (lo, mid)
    wind = 0.5 * (lo + hi)
    in_band(wind)
    return noise, wind


def modem(ns: Any, node: Any, channel: Any, modes: Any, address: int, threshold: float,
          source_level: float) -> tuple[Any, Any]:
    """A ``UanNetDevice`` on ``node`` (Aloha MAC, half-duplex transducer, ``UanPhyGen``):
    the device and its PHY."""
    per = ns.CreateObject[ns.UanPhyPerGenDefault]()
    per.SetAttribute("Threshold", ns.DoubleValue(threshold))
    phy = ns.CreateObject[ns.UanPhyGen]()
    phy.SetAttribute("SupportedModes", ns.UanModesListValue(modes))
    phy.SetAttribute("PerModel", ns.PointerValue(per))
    phy.SetAttribute("SinrModel", ns.PointerValue(ns.CreateObject[ns.UanPhyCalcSinrDefault]()))
    phy.SetAttribute("TxPower", ns.DoubleValue(source_level))
    phy.SetAttribute("RxThreshold", ns.DoubleValue(ACQUISITION_DB))
    mac = ns.CreateObject[ns.UanMacAloha]()
    mac.SetAddress(ns.Mac8Address(address))
    device = ns.CreateObject[ns.UanNetDevice]()
    device.SetMac(mac)
    device.SetPhy(phy)
    device.SetTransducer(ns.CreateObject[ns.UanTransducerHd]())
    device.SetChannel(channel)
    node.AddDevice(device)
    return device, phy


def send_schedule(end: float) -> list[tuple[float, int]]:
    """``(time [s], sender)``: A every PERIOD from 0, B OFFSET after each, up to ``end``."""
    a = [(float(t), 0) for t in np.arange(0.0, end + 1e-9, PERIOD)]
    b = [(float(t), 1) for t in np.arange(OFFSET, end + 1e-9, PERIOD)]
    return sorted(a + b)


def simulate(ns: Any, trajectory: Trajectory,
             links: tuple[AcousticLink, AcousticLink]) -> Bridge:
    """Run the UAN simulation of the module docstring; the global simulator is destroyed
    before and after."""
    link = links[0]
    cppyy = ns.cppyy
    if not hasattr(cppyy.gbl, "auvopt_test_bridge"):
        assert cppyy.cppdef(RECORDER)
    recorders_ns = cppyy.gbl.auvopt_test_bridge
    ns.Simulator.Destroy()
    mode = ns.UanTxModeFactory.CreateMode(ns.UanTxMode.FSK, DATA_RATE, DATA_RATE,
                                          round(link.frequency), BANDWIDTH, 2, "bridge-fsk")
    assert mode.GetCenterFreqHz() == link.frequency
    modes = ns.UanModesList()
    modes.AppendMode(mode)
    noise, wind = band_noise_wind(ns, mode, link.noise_level)
    # CreateObject, not the bare constructor: only it sets the attributes' defaults
    prop = ns.CreateObject[ns.UanPropModelThorp]()
    prop.SetAttribute("SpreadCoef", ns.DoubleValue(link.spreading))
    channel = ns.CreateObject[ns.UanChannel]()
    channel.SetPropagationModel(prop)
    channel.SetNoiseModel(noise)
    band_noise = (float(channel.GetNoiseDbHz(mode.GetCenterFreqHz() / 1000.0))
                  + 10.0 * math.log10(mode.GetBandwidthHz()))

    devices, recorders, mobilities = [], [], []
    for index in range(3):
        node = ns.CreateObject[ns.Node]()
        if index < 2:
            mobility = ns.CreateObject[ns.ConstantPositionMobilityModel]()
            mobility.SetPosition(ns.Vector(*(NODE_A, NODE_B)[index]))
            node.AggregateObject(mobility)
        else:
            mobility = ns.CreateObject[ns.WaypointMobilityModel]()
            node.AggregateObject(mobility)
            assert install(trajectory, mobility) == len(trajectory.waypoints)
        device, phy = modem(ns, node, channel, modes, index + 1,
                            link.min_snr - link.tolerance, link.source_level)
        recorder = recorders_ns.Recorder()
        assert recorders_ns.Connect(phy, recorder)
        devices.append(device)
        recorders.append(recorder)
        mobilities.append(mobility)

    sends = []
    for t, sender in send_schedule(trajectory.end_time):
        delay = t - ns.Simulator.Now().GetSeconds()
        if delay > 0.0:
            ns.Simulator.Stop(ns.Seconds(delay))  # relative to now
            ns.Simulator.Run()
        assert ns.Simulator.Now().GetSeconds() == pytest.approx(t, abs=1e-9)
        packet = ns.Create[ns.Packet](PAYLOAD)
        uid = int(packet.GetUid())
        device = devices[sender]
        assert device.Send(packet, device.GetBroadcast(), 0), f"{NAMES[sender]} at {t} s"
        p = mobilities[2].GetPosition()
        sends.append(Send(t, sender, uid, int(packet.GetSize()), (p.x, p.y, p.z)))
    ns.Simulator.Stop(ns.Seconds(END_MARGIN))
    ns.Simulator.Run()

    heard: list[dict[int, Reception]] = []
    for recorder in recorders:
        verdicts = {int(u): Reception(float(t), float(s), bool(ok)) for t, s, u, ok
                    in zip(recorder.time, recorder.sinr, recorder.uid, recorder.ok)}
        assert len(verdicts) == len(recorder.uid), "a packet traced twice"
        heard.append(verdicts)
    ns.Simulator.Destroy()
    return Bridge(trajectory, links, wind, band_noise, sends, heard)


@pytest.fixture(scope="module")
def bridge(ns: Any) -> Bridge:
    """The planned bridge, simulated once."""
    result = run_bridge("remus")
    assert result.verified
    link_a, link_b = result.constraints
    assert isinstance(link_a, AcousticLink) and isinstance(link_b, AcousticLink)
    return simulate(ns, result.trajectory, (link_a, link_b))


def in_window(send: Send) -> bool:
    """The packet was sent during the relay window (ends included)."""
    return WINDOW[0] <= send.time <= WINDOW[1]


def test_ns3_link_is_the_budget(bridge: Bridge) -> None:
    """ns-3's noise, SINR, delay and AUV position are the budget's and the plan's."""
    link = bridge.links[0]
    assert link.max_range == pytest.approx(2943.2, abs=0.05)
    assert bridge.band_noise == pytest.approx(link.noise_level, abs=1e-9)
    assert 5.0 < bridge.wind < 30.0
    auv = np.array([s.auv for s in bridge.sends])
    times = np.array([s.time for s in bridge.sends])
    np.testing.assert_allclose(auv, bridge.trajectory.positions(times), rtol=0, atol=1e-6)
    for send in bridge.sends:
        assert send.size == PAYLOAD + 3  # UanMacAloha's UanHeaderCommon: 3 bytes
        for receiver in range(3):
            if receiver == send.sender:
                assert send.uid not in bridge.heard[receiver]
                continue
            r = bridge.distance(send, receiver)
            verdict = bridge.heard[receiver][send.uid]  # every packet reaches every PHY
            assert verdict.sinr == pytest.approx(bridge.snr(r), abs=1e-9)
            decoded = send.time + r / SOUND_SPEED + 8.0 * send.size / DATA_RATE
            assert verdict.time == pytest.approx(decoded, abs=1e-6)
    assert all(len(h) == sum(s.sender != i for s in bridge.sends)
               for i, h in enumerate(bridge.heard))


def test_every_window_packet_reaches_the_auv(bridge: Bridge) -> None:
    """During [1500, 2500] s the AUV decodes every packet of A and of B."""
    R = bridge.links[0].max_range
    window = [s for s in bridge.sends if in_window(s)]
    for sender in SENDERS:
        sent = [s for s in window if s.sender == sender]
        assert len(sent) >= 20
        lost = [s.time for s in sent if not bridge.heard[2][s.uid].ok]
        assert not lost, f"{NAMES[sender]}'s packets sent at {lost} s were lost"
        assert max(bridge.distance(s, 2) for s in sent) <= R * (1.0 + 1e-6)
    assert {s.time for s in window if s.sender == 1} >= set(WINDOW)  # both ends


def test_received_iff_the_budget_holds(bridge: Bridge) -> None:
    """Decoded iff SL - TL(r) - NL >= SNR_min (to 1e-6 dB): none from beyond R."""
    link = bridge.links[0]
    beyond = 0
    for send in bridge.sends:
        r = bridge.distance(send, 2)
        holds = bridge.snr(r) - link.min_snr >= -link.tolerance
        assert bridge.heard[2][send.uid].ok == holds, (send, r)
        if r > link.max_range * (1.0 + 1e-6):
            beyond += 1
            assert not bridge.heard[2][send.uid].ok
    first_b = next(s for s in bridge.sends if s.sender == 1)
    assert bridge.distance(first_b, 2) > 3900.0  # the AUV near its start
    assert not bridge.heard[2][first_b.uid].ok
    assert beyond >= 50  # B's packets before and after the window
    # the AUV hears B exactly during the planned window, and A all the time
    heard_b = [s.time for s in bridge.sends if s.sender == 1 and bridge.heard[2][s.uid].ok]
    assert heard_b == [s.time for s in bridge.sends if s.sender == 1 and in_window(s)]
    assert all(bridge.heard[2][s.uid].ok for s in bridge.sends if s.sender == 0)


def test_a_and_b_never_hear_each_other(bridge: Bridge) -> None:
    """4000 m apart, A and B are out of each other's range: nothing gets through."""
    link = bridge.links[0]
    apart = float(np.linalg.norm(bridge.node(0) - bridge.node(1)))
    assert apart > link.max_range
    assert bridge.snr(apart) < link.min_snr
    for receiver, sender in ((0, 1), (1, 0)):
        sent = [s for s in bridge.sends if s.sender == sender]
        verdicts = [bridge.heard[receiver][s.uid] for s in sent]
        assert len(verdicts) == len(sent) >= 100
        assert not any(v.ok for v in verdicts)
        assert max(v.sinr for v in verdicts) == pytest.approx(bridge.snr(apart), abs=1e-9)
