"""The coupled seed-003 luffing scenario (mechanics FMU + drive FMU, Gauss-Seidel, 1 ms):
physics checks on the shared nominal run (conftest.nominal) against hand calculations."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest


def _geometry(sc, theta):
    """Hand geometry (seed 003, Table 1): A = (0,0), C = (r1, -r4), P = r3 (cos, sin)."""
    r1, r3, r4 = (sc.mech_params[k] for k in ("geometry.r1", "geometry.r3", "geometry.r4"))
    c = np.array([r1, -r4])
    p = r3 * np.array([math.cos(theta), math.sin(theta)])
    d = p - c
    length = float(np.hypot(*d))
    e = d / length
    lever = p[0] * e[1] - p[1] * e[0]  # moment arm of a force along e about A
    return length, e, lever


def _gravity_moment(sc, theta):
    m, g = sc.mech_params["boom.mass"], sc.mech_params["gravity"]
    xg, yg = sc.mech_params["boom.cg_x"], sc.mech_params["boom.cg_y"]
    return -m * g * (math.cos(theta) * xg - math.sin(theta) * yg)


# ---------------------------------------------------------------------------------------------
# Kinematics and timing


def test_boom_reaches_vertical_and_stays(nominal):
    sc = nominal
    ang = sc.angle_deg
    assert ang.max() >= 89.9
    assert sc.valve_closed_at_end, "valve.closed must be true after the boom reached vertical"
    ic = sc.index_closed()
    assert sc.index_vertical() <= ic
    assert np.all(sc["valve.opening"][ic:] == 0.0), "the valve re-opened after closing"
    later = sc.t >= sc.t[ic] + 10.0
    assert later.sum() > 100
    assert np.all(np.abs(ang[later] - ang[-1]) < 0.2), f"angle range after closure+10 s: {ang[later].min()}..{ang[later].max()}"
    # Still (no creep): the last 20 s move less than 0.01 deg.
    last = sc.t >= sc.t[-1] - 20.0
    assert np.ptp(ang[last]) < 0.01


def seed003_table(row_id: str) -> float:
    """Model value of a row of docs/seed003.md's calibrated-versus-predicted table; the Rust test
    `cargo test --test reference calibrated_versus_predicted` checks every row against the
    monolithic reference (src/reference.rs), so these are the reference's values."""
    from pathlib import Path
    for line in (Path(__file__).resolve().parents[2] / "docs" / "seed003.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] == f"`{row_id}`":
            return float(cells[3].replace("−", "-"))
    raise KeyError(row_id)


def test_time_to_vertical(nominal):
    # Oracle: the monolithic reference's latch time (docs/seed003.md, 0.005 s printed resolution).
    # Tolerance 0.02 s = the 0.01 s record grid of this run + the coupling error of Gauss-Seidel at
    # 1 ms (< 0.005 s: 0.003 s even at 10 ms, docs/coupling_study.md). A 2 % change of the meter-in
    # area moves the time by about 4.6 s; 0.02 s is 0.01 % of it.
    t90 = nominal.t[nominal.index_vertical()]
    ref = seed003_table("t_vertical")
    assert abs(t90 - ref) < 0.02, f"monolithic reference: time to vertical {t90:.3f} s vs {ref:.2f} s"


def test_position_and_velocity_are_consistent(nominal):
    """cylinder.position is the integral of cylinder.velocity, and position = l(theta) - l(0)."""
    sc = nominal
    x, v, t = sc["cylinder.position"], sc["cylinder.velocity"], sc.t
    dxdt = np.gradient(x, t)
    lift = (sc.angle_deg > 5) & (sc.angle_deg < 85)
    np.testing.assert_allclose(dxdt[lift], v[lift], rtol=2e-3)
    for k in np.nonzero(lift)[0][::2000]:
        length, _e, lever = _geometry(sc, sc["boom.angle"][k])
        assert x[k] == pytest.approx(length - sc.mech_params["geometry.r2"], abs=1e-9)
        assert sc["cylinder.lever_arm"][k] == pytest.approx(lever, rel=1e-9)


# ---------------------------------------------------------------------------------------------
# Statics


def test_early_lift_is_quasi_static(nominal):
    """Between 0.5 and 3 deg the boom moves slowly (inertia torque ~1e-4 of the gravity moment):
    the cylinder moment balances gravity, F h = -M_g, within 1 %."""
    sc = nominal
    sel = (sc.angle_deg > 0.5) & (sc.angle_deg < 3.0)
    assert sel.sum() > 100
    f, h, mg = sc["cylinder.force"][sel], sc["cylinder.lever_arm"][sel], sc["boom.gravity_moment"][sel]
    np.testing.assert_allclose(f * h, -mg, rtol=0.01)
    # and the reported gravity moment is the hand value for the assumed centre of gravity
    for k in np.nonzero(sel)[0][::50]:
        assert sc["boom.gravity_moment"][k] == pytest.approx(_gravity_moment(sc, sc["boom.angle"][k]), rel=1e-9)


def test_initial_joint_a_force_matches_static_hand_calculation(startup):
    """First 1 ms sample after lift-off (the transport rest carries nothing any more):
    R_A = -F e_CP + (0, M g) with the static F = -M_g/h (seed 003 geometry), within 3 %.

    The 0.01 s record of the nominal run is too coarse for this: the cap pressure overshoots
    after lift-off (start-up transient) and 10 ms after lift-off the joint
    force is already ~7 % above the static value."""
    sc = startup
    sm = sc["boom.stop_moment"]
    loaded = np.nonzero(sm > 0)[0]
    assert loaded.size, "the boom never rested on its rest"
    free = np.nonzero((sm == 0) & (np.arange(sm.size) > loaded[0]))[0]
    assert free.size, "the boom never lifted off"
    k = int(free[0])
    # lift-off happens while the directional valve is still opening (valve.open_time ramp)
    assert 0.0 < sc.t[k] < sc.drive_params["valve.open_time"], f"lift-off at {sc.t[k]} s"
    theta = sc["boom.angle"][k]
    _l, e, lever = _geometry(sc, theta)
    f_static = -_gravity_moment(sc, theta) / lever
    w = sc.mech_params["boom.mass"] * sc.mech_params["gravity"]
    ra = -f_static * e + np.array([0.0, w])
    model = np.array([sc["jointA.force_x"][k], sc["jointA.force_y"][k]])
    assert np.hypot(*ra) == pytest.approx(281.5e3, rel=0.005)  # the seed notes' 282 kN
    assert sc["jointA.force"][k] == pytest.approx(np.hypot(*ra), rel=0.03)
    assert np.hypot(*(model - ra)) < 0.03 * np.hypot(*ra)
    assert sc["cylinder.force"][k] == pytest.approx(f_static, rel=0.03)


def test_holding_pressure_after_closing(nominal):
    """After closing, the rod chamber holds the over-centre boom: steady over the last 20 s, and
    equal to the hand value from F h + M_g = 0 and F = p_cap A_cap - p_rod A_ann:
    p_rod = (p_cap A_cap + M_g/h)/A_ann  (M_g > 0 past 87.9 deg, i.e. gravity pulls the boom over).

    Note: the brief wrote ((-M_g/h) + p_cap A_cap)/A_ann; with M_g "positive raising" that sign
    is wrong (it would give a negative pressure, -1.6 MPa); the equilibrium gives +M_g/h."""
    sc = nominal
    last = sc.t >= sc.t[-1] - 20.0
    pr = sc["cylinder.rod_pressure"][last]
    assert np.ptp(pr) < 0.01 * pr.mean(), f"rod pressure range {np.ptp(pr) / 1e3:.1f} kPa"
    mg = sc["boom.gravity_moment"][last]
    assert np.all(mg > 0), "past vertical the weight must pull the boom over (M_g > 0)"
    h, pc = sc["cylinder.lever_arm"][last], sc["cylinder.cap_pressure"][last]
    hand = (pc * sc.cap_area + mg / h) / sc.annulus_area
    np.testing.assert_allclose(pr, hand, rtol=0.02)
    # The boom is held by the oil, not by the cylinder's end stop.
    assert np.all(sc["boom.stop_moment"][last] == 0.0)


# ---------------------------------------------------------------------------------------------
# Hydraulics


def _cap_flow_terms(sc):
    sel = (sc.angle_deg > 5) & (sc.angle_deg < 85)
    q = sc["check_valve.flow"]
    av = sc.cap_area * sc["cylinder.velocity"]
    v_cap = sc.drive_params["cylinder.cap_dead_volume"] + sc.cap_area * sc["cylinder.position"]
    dpdt = np.gradient(sc["cylinder.cap_pressure"], sc.t)
    comp = v_cap / sc.drive_params["oil.bulk_modulus"] * dpdt  # flow stored by compression
    return sel, q, av, comp


def test_piston_flow_equals_flow_into_cap(nominal):
    """A_cap v = Q_in within 1 % while luffing, wherever oil compressibility is negligible.

    It is NOT within 1 % over the whole 5..85 deg: as the boom rises the cap pressure falls
    (12.3 -> ~1 MPa) while the cap volume grows to ~57 L, so the oil decompresses and the piston
    displaces up to ~9 % more than flows in (A v = Q_in - V/beta dp/dt, checked exactly in the
    next test). Past ~50 deg the decompression term exceeds 1 % of Q_in, past ~39 deg 0.5 %."""
    sc = nominal
    sel, q, av, comp = _cap_flow_terms(sc)
    assert np.array_equal(sc["check_valve.flow"], sc["cylinder.cap_flow"])
    assert np.all(q[sel] > 0)
    dev = av[sel] / q[sel] - 1.0
    rel_comp = comp[sel] / q[sel]
    small = np.abs(rel_comp) < 0.005
    # The nearly incompressible region (decompression < 0.5 % of Q_in) covers 5 .. ~39 deg.
    assert sc.angle_deg[sel][small].max() > 35.0
    assert np.all(np.abs(dev[small]) < 0.01), f"max |A v/Q - 1| = {np.abs(dev[small]).max():.4f}"
    # Where the 1 % fails, decompression explains it (it alone is > 0.9 % of Q_in).
    big = np.abs(dev) >= 0.01
    assert np.all(-rel_comp[big] > 0.009)


def test_cap_continuity_with_compressibility(nominal):
    """Q_in - A v = V_cap/beta dp/dt with V_cap = V_dead + A x, over 5..85 deg.

    Tolerance 0.1 % of Q_in: dp/dt is a central difference over 0.01 s samples of a smooth
    signal (truncation error dt^2/6 p''' is ~1e-6 of Q here), the drive's integrator runs at
    rtol 1e-6, and the velocity is held for one 1 ms step (position error 1e-5 m out of > 0.1 m
    -> 1e-4 of the volume term). The compressibility term itself reaches ~9 % of Q_in, so the
    check tells a model with and without it apart by a factor of ~90."""
    sc = nominal
    sel, q, av, comp = _cap_flow_terms(sc)
    resid = (q - av - comp)[sel]
    assert np.all(np.abs(resid) < 1e-3 * q[sel]), f"max residual {np.abs(resid / q[sel]).max():.2e} of Q"
    assert np.abs(comp[sel] / q[sel]).max() > 0.05  # the term really matters here


def _pressure_names():
    return ["pump.pressure", "pipe2.pressure", "cylinder.cap_pressure", "cylinder.rod_pressure", "pipe5.pressure", "pipe6.pressure"]


def test_pressures_below_unloading_setting_plus_override(nominal):
    """No pressure exceeds p_set + R_rl * Q_pump (all the pump flow over the unloading valve:
    25 + 0.26 = 25.26 MPa)."""
    sc = nominal
    dp = sc.drive_params
    bound = dp["unloading_valve.set_pressure"] + dp["unloading_valve.resistance"] * dp["pump.speed"] * dp["pump.displacement"]
    assert bound == pytest.approx(25.26e6, rel=1e-3)
    for n in _pressure_names():
        assert sc[n].max() <= bound, f"{n} peaks at {sc[n].max() / 1e6:.4f} MPa > {bound / 1e6:.4f} MPa"
    # The pump does sit on the unloading valve while luffing (the DCV meters in).
    lift = (sc.angle_deg > 5) & (sc.angle_deg < 85)
    assert np.all(sc["pump.pressure"][lift] > dp["unloading_valve.set_pressure"])


@pytest.mark.parametrize("name", [n for n in _pressure_names() if n != "cylinder.rod_pressure"])
def test_pressures_above_minus_0p1_mpa(nominal, name):
    # Physical bound: absolute pressure >= 0, i.e. gauge >= the cavitation pressure -0.1 MPa (the
    # trapped cap chamber sits there after closing, with a cavity; 1 Pa for the rounding band).
    assert nominal[name].min() >= -0.1e6 - 1.0, f"absolute pressure >= 0: {name} min {nominal[name].min() / 1e6:.4f} MPa"


def test_rod_pressure_above_minus_0p1_mpa(nominal):
    assert nominal["cylinder.rod_pressure"].min() >= -0.1e6 - 1.0, "absolute pressure >= 0"


def test_rod_pressure_cavitation_floor_holds_approximately(nominal):
    """The cavitation floor stops the rod pressure at -1 bar gauge (hard for falling pressure)."""
    assert nominal["cylinder.rod_pressure"].min() > -0.11e6


def test_peak_cap_pressure_while_luffing_matches_statics(nominal):
    """After the start-up transient the cap pressure follows the static p_cap(theta) =
    (-M_g/h + p_rod A_ann + r_f v)/A_cap (seed notes table: 12.29 MPa at 0 deg, 11.46 at 20 deg)."""
    sc = nominal
    sel = (sc.t > 2.0) & (sc.angle_deg < 85)
    f_static = -sc["boom.gravity_moment"][sel] / sc["cylinder.lever_arm"][sel]
    p_static = (f_static + sc["cylinder.rod_pressure"][sel] * sc.annulus_area
                + sc.drive_params["cylinder.friction"] * sc["cylinder.velocity"][sel]) / sc.cap_area
    np.testing.assert_allclose(sc["cylinder.cap_pressure"][sel], p_static, rtol=0.01)


# ---------------------------------------------------------------------------------------------
# The demo's summary and files, from the shared run (no second simulation)


def test_demo_summary_and_outputs(nominal, startup, tmp_path):
    import demo_seed003 as demo

    sc = nominal
    s = demo.summarize(sc.result, sc.mech_params, sc.drive_params, startup.result)
    assert s["t_vertical"] == sc.t[sc.index_vertical()]
    assert s["t_closed"] == sc.t[sc.index_closed()]
    assert s["p_cap_peak"] == sc["cylinder.cap_pressure"].max()
    assert s["p_cap_peak_luffing"] <= s["p_cap_peak"]
    assert s["f_joint_a0"] == pytest.approx(s["f_joint_a0_static"], rel=0.03)
    assert s["f_joint_a0_static"] == pytest.approx(281.5e3, rel=0.005)
    paths = demo.write_all(sc.result, s, str(tmp_path / "results"), str(tmp_path / "docs"))
    with open(paths["csv"]) as f:
        header = f.readline().strip().split(",")
        n_rows = sum(1 for _ in f)
    # every column names its SI unit (the variable's unit in the XML)
    assert header[0] == "time [s]" and "cylinder.cap_pressure [Pa]" in header and "jointA.force [N]" in header
    assert "boom.angle [rad]" in header and "valve.opening [1]" in header
    assert n_rows == sc.t.size
    with open(paths["png"], "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(paths["png"]) > 20_000
    md = open(paths["md"]).read()
    assert "| Time to reach vertical [s] (calibration target: valve.inlet_area) | " + f"{s['t_vertical']:.1f}" in md
    assert "≈232" in md and "≈465" in md
