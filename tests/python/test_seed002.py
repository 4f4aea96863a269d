"""Seed 002 (Sun & Kleeberger 2003): slewing mobile crane, mechanics + drive FMUs through fmpy.

Physics checks through python/cranemaster.py: loop continuity and torque balance in steady
slewing, relief inactive below 300 bar, pendulum and boom frequencies against hand formulas,
the seed's speed command tracked and the crane returned to rest, regulator pressures mirrored
about 50 bar, and the kinematic-forcing comparison.
"""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
import cranemaster as cm  # noqa: E402

RPM = math.pi / 30.0
W = 0.5 * RPM
MECH = "SlewingCraneMechanics"
DRIVE = "SlewingCraneDrive"


@pytest.fixture(scope="module", autouse=True)
def fmus():
    if not all(os.path.exists(cm.fmu_path(n)) for n in (MECH, DRIVE)):
        subprocess.run(["cargo", "run", "--release", "--bin", "package"], cwd=ROOT, check=True)


def command(t):
    return {"controller.setpoint": W if t < 10.0 else 0.0}


def run_pair(stop=25.0, step=2e-3, drive_params=None, mech_params=None, record_every=0.02):
    m = cm.Slave(cm.fmu_path(MECH))
    d = cm.Slave(cm.fmu_path(DRIVE))
    try:
        return cm.cosimulate(m, d, stop, step, mech_params=mech_params, drive_params=drive_params,
                             inputs_at=command, record_every=record_every)
    finally:
        m.free()
        d.free()


@pytest.fixture(scope="module")
def rotary1():
    return run_pair()


def first_time(t, cond):
    idx = np.flatnonzero(cond)
    assert idx.size, "condition never met"
    return t[idx[0]]


def test_ports_match_by_name_unit_and_direction():
    m = cm.Slave(cm.fmu_path(MECH))
    d = cm.Slave(cm.fmu_path(DRIVE))
    try:
        con = cm.connections(m, d)
        names = sorted(n for _, _, n in con)
        assert names == ["motor.speed", "motor.torque"]
        for n in names:
            assert m.vars[n].unit == d.vars[n].unit
        assert "motor.speed" in m.outputs and "motor.torque" in d.outputs
    finally:
        m.free()
        d.free()


def test_speed_follows_the_seed_command_and_returns_to_rest(rotary1):
    r = rotary1
    t, s = r.time, r["slewing.speed"]
    rise = first_time(t, s >= 0.95 * W)
    stop = first_time(t, (t > 10.0) & (s <= 0.05 * W))
    # feasibility study: ~4.4 s with the deg/s reading of the error (seed: 4.0 s, 14.0 s)
    assert 3.5 < rise < 5.5, rise
    assert 11.5 < stop < 15.0, stop
    band = (t > 8.0) & (t <= 10.0)
    assert np.all(np.abs(s[band] / W - 1.0) < 0.02), "speed within 2 % of 0.5 rpm before braking"
    assert np.max(np.abs(s[t > 20.0])) < 0.02 * W, "at rest after braking"


def test_steady_slewing_continuity_torque_balance_and_no_relief(rotary1):
    r = rotary1
    t = r.time
    band = (t > 8.0) & (t <= 10.0)
    qp, qm = r["pump.flow"][band].mean(), r["motor.flow"][band].mean()
    assert abs(qm * 60000.0 - 157.5) < 0.02 * 157.5  # 0.5 rpm x 3500 x 90 cm3
    assert abs(qp / qm - 1.0) < 0.01, (qp, qm)
    # torque balance: the mean motor torque at constant speed is what the superstructure's
    # angular momentum change needs, i*M2 = dH/dt (here ~0: no friction)
    h = r["mechanics.angular_momentum"]
    k = np.flatnonzero(band)
    dh = h[k[-1]] - h[k[0]]
    impulse = 3500.0 * np.trapezoid(r["motor.torque"][band], t[band])
    assert abs(dh - impulse) < 0.01 * 3500.0 * 401.0 * (t[k[-1]] - t[k[0]]), (dh, impulse)
    tq = r["motor.torque"][band]
    assert abs(tq.mean()) < 0.1 * 401.0
    p = np.maximum(r["loop.pressure_a"], r["loop.pressure_b"])
    below = p < 3e7
    assert np.all(r["relief.flow"][below] == 0.0), "no relief flow below 300 bar"


def test_regulator_pressures_mirror_about_50_bar_and_torque_is_relief_capped(rotary1):
    r = rotary1
    pa, pb = r["regulator.pressure_a"], r["regulator.pressure_b"]
    assert np.max(np.abs(pa + pb - 1e7)) < 2e5
    assert np.max(pa - pb) > 50e5
    assert np.max(np.abs(r["motor.torque"])) < 1.05 * 401.07
    # largest tip displacement after the brake command (seed Fig. 8)
    k = np.argmax(np.abs(r["boom.tip_displacement"]))
    assert r.time[k] > 10.0


def test_radial_pendulum_and_first_boom_mode_frequencies():
    # Radial swing: 2 pi sqrt(l/g) with the stretched rope length.
    m = cm.Slave(cm.fmu_path(MECH))
    try:
        r = cm.simulate_single(m, 40.0, 0.02, params={"load.initial_offset_radial": 0.5})
        l = m.get(["load.pendulum_length"])["load.pendulum_length"]
    finally:
        m.free()
    assert abs(l - (71.51 + 60526.0 * 9.81 / (1.08e11 * 4e-4 / 71.51))) < 1e-6
    x = r["load.swing_radial"] - r["load.swing_radial"].mean()
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = r.time[up] + (r.time[up + 1] - r.time[up]) * (-x[up]) / (x[up + 1] - x[up])
    period = (tc[-1] - tc[0]) / (len(tc) - 1)
    assert abs(period / (2 * math.pi * math.sqrt(l / 9.81)) - 1.0) < 0.02
    # Boom: massless load, clamped superstructure, shear-rigid: Euler-Bernoulli cantilever.
    m = cm.Slave(cm.fmu_path(MECH))
    try:
        params = {"load.mass": 1.0, "hook.mass": 0.0, "superstructure.radius_of_gyration": 1e5,
                  "boom.shear_area": 1e3}
        m.fmu.setupExperiment(startTime=0.0, stopTime=25.0)
        m.set_by_name(params)
        m.set_by_name({"boom.tip_force": 1e4})
        m.fmu.enterInitializationMode()
        m.fmu.exitInitializationMode()
        w0 = m.get(["boom.tip_displacement"])["boom.tip_displacement"]
        assert abs(w0 / (1e4 * 96.0**3 / (3 * 1.08e11 * 0.0665)) - 1.0) < 0.01
        m.set_by_name({"boom.tip_force": 0.0})
        ts, ws, t = [], [], 0.0
        for k in range(2000):
            m.fmu.doStep(t, 0.01)
            t = (k + 1) * 0.01
            ts.append(t)
            ws.append(m.get(["boom.tip_displacement"])["boom.tip_displacement"])
    finally:
        m.free()
    ts, ws = np.array(ts), np.array(ws)
    up = np.flatnonzero((ws[:-1] < 0) & (ws[1:] >= 0))
    tc = ts[up] + (ts[up + 1] - ts[up]) * (-ws[up]) / (ws[up + 1] - ws[up])
    f = (len(tc) - 1) / (tc[-1] - tc[0])
    hand = 1.8751041**2 / (2 * math.pi) * math.sqrt(1.08e11 * 0.0665 / (550.0 * 96.0**4))
    assert abs(f / hand - 1.0) < 0.02, (f, hand)


def test_kinematic_forcing_profile_and_under_prediction(rotary1):
    # Trapezoid with 4 s ramps (seed Fig. 7) imposed on the mechanics alone.
    m = cm.Slave(cm.fmu_path(MECH))
    try:
        r = cm.simulate_single(m, 25.0, 2e-3, params={"forcing.enabled": True, "forcing.ramp_time": 4.0}, record_every=0.02)
        jt = m.get(["slewing.total_inertia"])["slewing.total_inertia"]
    finally:
        m.free()
    s = r["slewing.speed"]
    assert abs(s[np.argmin(np.abs(r.time - 2.0))] / (0.5 * W) - 1.0) < 1e-3
    assert abs(s[np.argmin(np.abs(r.time - 8.0))] / W - 1.0) < 1e-6
    assert np.max(np.abs(s[r.time > 14.0])) < 1e-9
    # the torque the imposed ramp needs lies between the crane without its load (the 17 s
    # pendulum lags the 4 s ramp) and the crane carrying the load rigidly: J a / i
    ramp = (r.time > 0.5) & (r.time < 3.5)
    req = r["slewing.required_torque"][ramp].mean()
    a = W / 4.0
    j_no_load = jt - 60526.0 * 12.0**2
    assert j_no_load * a / 3500.0 < req < jt * a / 3500.0, req
    # the seed finds the forced profiles under-predict the closed-loop response (same ramp
    # time as rotary 1's ~4 s rise): compare peak tip displacements
    forced = np.max(np.abs(r["boom.tip_displacement"]))
    closed = np.max(np.abs(rotary1["boom.tip_displacement"]))
    assert forced < closed, (forced, closed)


def test_static_in_plane_state_is_exposed_and_balances_the_moment_about_the_foot():
    """Calculated parameters of the in-plane static state through fmpy: the tie force balances
    the moment of boom weight and load about the foot pin (defaults: foot (1.5, 2.5) m, mast head
    (-10, 30) m), the deflected tip sits at the 12 m load radius, and the geometric stiffness
    lowers the lateral frequency (compression softens more than the tie's string stiffens)."""
    def static(extra=None):
        s = cm.Slave(cm.fmu_path(MECH))
        try:
            s.fmu.setupExperiment(startTime=0.0)
            if extra:
                s.set_by_name(extra)
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()
            return s.get(["boom.angle", "ties.force", "boom.inplane_tip_deflection", "boom.tip_radius_unloaded",
                          "boom.lateral_frequency", "boom.inplane_frequency"])
        finally:
            s.free()

    st = static()
    b, L = st["boom.angle"], 96.0
    e = np.array([math.cos(b), math.sin(b)])
    tip = np.array([1.5, 2.5]) + L * e
    t = np.array([-10.0, 30.0]) - tip
    t /= np.linalg.norm(t)
    w, mu_g = (55e3 + 5526.0) * 9.81, 550.0 * 9.81
    hand = (w + mu_g * L / 2) * math.cos(b) / (e[0] * t[1] - e[1] * t[0])
    assert st["ties.force"] == pytest.approx(hand, rel=1e-9)
    # Oracle: the hand calculation of the in-plane cantilever under the tie and the weights
    # (tests/seed002_models.rs, in_plane_static_deflection_..., agreement 1e-6): 301.82 mm, to the
    # 0.01 mm it is printed with in docs/seed002_results.md. A 1 % change of the tie area moves it
    # by 1.7 mm, of the load mass by 1.9 mm (the tie's stretch dominates the in-plane deflection).
    assert st["boom.inplane_tip_deflection"] == pytest.approx(0.30182, abs=1e-5), \
        f"hand calculation (in-plane cantilever): {st['boom.inplane_tip_deflection'] * 1e3:.3f} mm vs 301.82 mm"
    assert st["boom.tip_radius_unloaded"] == pytest.approx(1.5 + L * math.cos(b), abs=1e-9)
    assert st["boom.tip_radius_unloaded"] < 12.0
    geo = static({"boom.geometric_stiffness": True})
    assert geo["ties.force"] == pytest.approx(st["ties.force"], rel=1e-12)
    assert geo["boom.lateral_frequency"] < 0.9 * st["boom.lateral_frequency"]
    assert geo["boom.inplane_frequency"] == pytest.approx(st["boom.inplane_frequency"], rel=1e-12)
