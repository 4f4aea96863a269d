"""Seed 000 (crane luffing, flexible boom, elastic rope, zero-lapped valve, PI angle control)
through fmpy: the mechanics and drive FMUs co-simulated by python/cranemaster.py.

Needs dist/CraneLuffingMechanics.fmu and dist/CraneLuffingDrive.fmu
(`cargo run --release --bin package`)."""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from cranemaster import Slave, fmu_path  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from seed000 import G, cantilever_tip_deflection, run, trapezoid  # noqa: E402

TH0 = math.radians(10.0)
ML = 5300.0


def test_fmus_validate():
    for name in ("CraneLuffingMechanics", "CraneLuffingDrive"):
        assert not validate_fmu(fmu_path(name)), name


def test_static_equilibrium_before_the_move():
    r = run(2.0, record_every=0.1)
    f0 = r.calculated["cylinder.initial_force"]
    # rope force = payload weight, all the time (nothing moves)
    assert np.max(np.abs(r["rope.force"] / (ML * G) - 1.0)) < 1e-6
    assert np.max(np.abs(r["boom.angle"] - TH0)) < 1e-7
    assert np.max(np.abs(r["payload.swing_angle"])) < 1e-7
    # the drive started with pa*Aa - pb*Ab = the mechanics' holding force
    assert abs(r["cylinder.force"][0] / f0 - 1.0) < 1e-12
    # boom-tip deflection vs beam theory (cantilever in the floating frame, superposition)
    w_theory = cantilever_tip_deflection(TH0, f0)
    w = r["boom.tip_deflection"]
    assert abs(w[0] / w_theory - 1.0) < 0.02, (w[0], w_theory)
    assert np.ptp(w) < 1e-7


def test_pendulum_period_with_the_boom_held_still():
    # The PI controller holds the boom at its initial angle; the payload is released at 2 deg.
    r = run(26.0, mech_params={"payload.initial_swing_angle": math.radians(2.0)}, record_every=0.005)
    lp = r.calculated["payload.pendulum_length"]
    assert abs(lp - (10.0 + ML * G / 2e6)) < 1e-9  # rope stretch m*g/k with k = E*A/l0
    phi = r["payload.swing_angle"]
    t = r.time
    up = [t[k] - phi[k] * (t[k + 1] - t[k]) / (phi[k + 1] - phi[k]) for k in range(len(t) - 1) if phi[k] < 0 <= phi[k + 1]]
    period = (up[-1] - up[0]) / (len(up) - 1)
    expected = 2 * math.pi * math.sqrt(lp / G) * (1 + math.radians(2.0) ** 2 / 16)
    assert len(up) >= 4
    assert abs(period / expected - 1.0) < 0.01, (period, expected)
    # the boom was held: less than 0.01 deg of rotation
    assert np.max(np.abs(r["boom.angle"] - TH0)) < math.radians(0.01)


def _calculated(params):
    s = Slave(fmu_path("CraneLuffingMechanics"), "m")
    try:
        s.fmu.setupExperiment(startTime=0.0)
        s.set_by_name(params)
        s.fmu.enterInitializationMode()
        out = s.get(s.calculated_parameters + ["boom.tip_deflection"])
        s.fmu.exitInitializationMode()
    finally:
        s.free()
    return out


def test_first_bending_frequency_vs_analytic_cantilever_and_convergence():
    mu, L, ei = 8000.0 / 30.0, 30.0, 8.4e8
    f1 = 1.875104068711961 ** 2 / (2 * math.pi) * math.sqrt(ei / (mu * L**4))
    default = _calculated({})
    assert abs(default["boom.frequency_1"] / f1 - 1.0) < 0.02
    errs, tips = [], []
    for n in (1, 2, 4, 8):
        c = _calculated({"boom.elements": n})
        errs.append(c["boom.frequency_1"] / f1 - 1.0)
        if n >= 2:  # one element interpolates w(s_P) at the eye too coarsely (0.5 %)
            tips.append(c["boom.tip_deflection"])
    assert all(e >= -1e-12 for e in errs)
    assert errs[0] > errs[1] > errs[2] > errs[3]
    assert errs[3] < 1e-4
    assert max(tips) - min(tips) < 2e-3 * abs(tips[-1])


def test_pi_control_settles_at_the_desired_angle():
    th1 = math.radians(14.0)
    w = trapezoid(TH0, th1, math.radians(0.8), 2.0, 1.0)
    r = run(w.end_time + 15.0, desired=w, record_every=0.05)
    e = r["boom.angle"] - th1
    assert abs(e[-1]) < math.radians(0.05), math.degrees(e[-1])
    # the error decays after the ramp (PI: type-2 loop, no steady-state error)
    k10 = np.searchsorted(r.time, r.time[-1] - 10.0)
    assert abs(e[-1]) < 0.5 * np.max(np.abs(e[k10:k10 + 20]))
    # the boom really moved and the payload swung during the move
    assert np.max(r["boom.angle"]) > th1 - math.radians(0.01)
    assert np.max(np.abs(r["payload.swing_angle"])) > math.radians(0.1)


def test_relief_valve_caps_the_chamber_pressure():
    w = trapezoid(TH0, math.radians(12.0), math.radians(0.8), 1.0, 0.5)
    free = run(6.0, desired=w, record_every=0.01)
    pr, res = 14.8e6, 5.4e8
    capped = run(6.0, desired=w, drive_params={"relief_valve_1.set_pressure": pr}, record_every=0.01)
    assert np.max(free["cylinder.pressure_a"]) > pr + 3e5  # without the cap it goes higher
    q = capped["relief_valve_1.flow"]
    assert np.max(q) > 1e-5  # s1 opened
    assert np.max(capped["cylinder.pressure_a"]) < pr + res * np.max(q) + 1e4
    assert np.max(capped["cylinder.pressure_a"]) < np.max(free["cylinder.pressure_a"]) - 2e5


def test_energy_is_conserved_with_the_valve_closed_and_damping_off():
    mech = {"rope.damping": 0.0, "payload.initial_swing_angle": math.radians(5.0)}
    drive = {"cylinder.damping": 0.0, "controller.enabled": False}
    drifts = []
    for h in (1e-3, 5e-4):
        r = run(20.0, step=h, mech_params=mech, drive_params=drive, drive_inputs={"valve.command": 0.0}, record_every=0.01)
        e = r["mechanics.energy"] + r["oil.energy"]
        drifts.append(np.max(np.abs(e - e[0])))
        # energy really flows between the oil columns and the mechanics
        assert np.ptp(r["oil.energy"]) > 50.0
        assert np.max(np.abs(r["valve.flow_a"])) == 0.0
    swing = ML * G * 10.026 * (1 - math.cos(math.radians(5.0)))
    # conserved to the co-simulation (zero-order-hold) coupling error, which falls with h
    assert drifts[0] < 5e-4 * swing, drifts
    assert drifts[1] < 0.5 * drifts[0], drifts
