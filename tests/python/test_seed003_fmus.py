"""Each seed-003 FMU on its own: fmpy validation, fmpy.simulate_fmu with the default experiment,
and hand checks of the two stand-alone steady states (drive against a closed cylinder,
boom resting on its transport rest)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import DRIVE, MECH, fmu_path


def start_values(name: str) -> dict[str, float]:
    """Start values of all Real variables from the FMU's own modelDescription.xml."""
    md = read_model_description(str(fmu_path(name)))
    return {v.name: float(v.start) for v in md.modelVariables if v.type == "Real" and v.start is not None}


@pytest.fixture(scope="module")
def sim():
    """Each FMU alone through fmpy.simulate_fmu with its default experiment."""
    out = {}
    for n in (MECH, DRIVE):
        md = read_model_description(str(fmu_path(n)))
        outputs = [v.name for v in md.modelVariables if v.causality == "output"]
        out[n] = (md, simulate_fmu(str(fmu_path(n)), output=outputs))
    return out


@pytest.mark.parametrize("name", [MECH, DRIVE])
def test_validate_fmu_reports_no_problems(name):
    problems = validate_fmu(str(fmu_path(name)))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("name", [MECH, DRIVE])
def test_simulate_alone_default_experiment_all_outputs_finite(sim, name):
    md, r = sim[name]
    de = md.defaultExperiment
    assert r["time"][0] == pytest.approx(float(de.startTime))
    assert r["time"][-1] == pytest.approx(float(de.stopTime))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert set(outputs) <= set(r.dtype.names)
    bad = [n for n in outputs if not np.all(np.isfinite(r[n].astype(float)))]
    assert not bad, f"non-finite outputs: {bad}"


def test_drive_alone_cap_pressure_rises_to_unloading_setting(sim):
    """Default inputs: valve.command = 1, piston at rest. The cap chamber is a dead end, so the
    pump flow all goes over the unloading valve and the cap fills up to the pump pressure minus
    the check valve's cracking pressure."""
    _md, r = sim[DRIVE]
    s = start_values(DRIVE)
    p_set = s["unloading_valve.set_pressure"]
    q_pump = s["pump.speed"] * s["pump.displacement"]
    r_rl, r_lk = s["unloading_valve.resistance"], s["pump.leakage_resistance"]
    # Hand calculation: p1 = p_set + R_rl (Q_pump - p1/R_lk)  ->  p1 = (p_set + R_rl Q)/(1 + R_rl/R_lk)
    p1 = (p_set + r_rl * q_pump) / (1.0 + r_rl / r_lk)
    p3 = p1 - s["check_valve.cracking_pressure"]
    cap = r["cylinder.cap_pressure"][-1]
    # The brief's criterion: about the unloading setting (within 2 %).
    assert abs(cap - p_set) < 0.02 * p_set, f"cap pressure {cap / 1e6:.3f} MPa vs setting {p_set / 1e6} MPa"
    # Tighter hand check: pump pressure and cap pressure against the formulas above
    # (0.05 %: the valve characteristics are rounded within 1 kPa of their corners).
    assert r["pump.pressure"][-1] == pytest.approx(p1, rel=5e-4)
    assert cap == pytest.approx(p3, rel=5e-4)
    # The cap can never exceed the supply (the check valve only lets oil in).
    assert np.all(r["cylinder.cap_pressure"] <= r["pump.pressure"] + 1.0)
    # All the pump flow (minus leakage) returns over the unloading valve at the end.
    assert r["unloading_valve.flow"][-1] == pytest.approx(q_pump - p1 / r_lk, rel=1e-4)
    # Force of the blocked cylinder (eq. 19 with v = 0): p3 A_cap - p4 A_ann.
    a_cap = math.pi / 4 * s["cylinder.piston_diameter"] ** 2
    a_ann = math.pi / 4 * (s["cylinder.piston_diameter"] ** 2 - s["cylinder.rod_diameter"] ** 2)
    f = cap * a_cap - r["cylinder.rod_pressure"][-1] * a_ann
    assert r["cylinder.force"][-1] == pytest.approx(f, rel=1e-9)


def _mech_hand_gravity_moment(s, theta):
    m, g = s["boom.mass"], s["gravity"]
    x_world = math.cos(theta) * s["boom.cg_x"] - math.sin(theta) * s["boom.cg_y"]
    return -m * g * x_world


def test_mechanics_alone_zero_force_boom_stays_on_its_rest(sim):
    """cylinder.force = 0: the boom stays on the transport rest, which carries the gravity
    moment (after the first 0.2 s; the initial instant is checked separately below)."""
    _md, r = sim[MECH]
    s = start_values(MECH)
    t = r["time"]
    assert np.all(np.abs(r["boom.angle"]) < 1e-3), f"max |angle| = {np.abs(r['boom.angle']).max()} rad"
    late = t >= 0.2
    mg = r["boom.gravity_moment"][late]
    assert np.all(mg < 0), "gravity must lower the horizontal boom"
    # Hand value of the gravity moment at the (tiny) rest deflection.
    hand = np.array([_mech_hand_gravity_moment(s, th) for th in r["boom.angle"][late]])
    assert np.allclose(mg, hand, rtol=1e-9)
    np.testing.assert_allclose(r["boom.stop_moment"][late], -mg, rtol=0.01)
    # No cylinder force: joint A carries the whole weight, straight up.
    w = s["boom.mass"] * s["gravity"]
    np.testing.assert_allclose(r["jointA.force_y"][late], w, rtol=1e-3)
    assert np.all(np.abs(r["jointA.force_x"][late]) < 1e-3 * w)


def test_mechanics_alone_initial_state_is_static_equilibrium_on_the_rest(sim):
    _md, r = sim[MECH]
    s = start_values(MECH)
    assert r["time"][0] == 0.0
    assert r["boom.stop_moment"][0] == pytest.approx(-r["boom.gravity_moment"][0], rel=0.01)
    assert abs(r["boom.angular_acceleration"][0]) < 1e-3
    assert r["jointA.force_y"][0] == pytest.approx(s["boom.mass"] * s["gravity"], rel=1e-3)
