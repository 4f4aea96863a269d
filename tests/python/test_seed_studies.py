"""The study files of seeds 000, 001 and 002 (studies/seed00[0-2]_*.toml): every file loads and
generates its cases, and one short case of each, run through cranefmu.studies.run_case (the
runner's own path, fmpy), gives metrics that agree with an independent value: a hand calculation
or the oracle the seed's own test asserts (named in each message).

Needs dist/*.fmu and dist/*.ssp (`cargo run --release --bin package`, `--bin ssp`)."""

import math
import os

import numpy as np
import pytest

from cranefmu import studies as S
from cranefmu.seed000 import G, cantilever_tip_deflection, trapezoid

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
RPM = math.pi / 30.0
FILES = {  # study file -> number of cases
    "seed000_acceleration_velocity": 5,
    "seed001_retraction_strategies": 3,
    "seed002_rotary_cases": 10,
    "seed002_fig10_speed_sweep": 5,
    "seed002_sensitivity": 32 * (7 + 2),  # Saltelli, no second order: n (d + 2)
}


def study(name):
    return S.load_study(os.path.join(ROOT, "studies", name + ".toml"))


def case(st, name, **master):
    c = next(c for c in st.cases if c["name"] == name)
    c = dict(c, path="fmpy", **master)
    return c


def value(st, c, role, name):
    """A parameter of the case: its value set by the study, else the FMU's start value."""
    v = c[role].get(name, st.vars[role][name].start)
    return float(v)


def run(c):
    r = S.run_case(c)
    assert r["status"] == "ok", (c["name"], r["status"], r["message"])
    return r["metrics"]


@pytest.mark.parametrize("name", sorted(FILES))
def test_study_file_loads_and_generates_its_cases(name):
    st = study(name)
    assert st.name == name and st.seed == name[4:7]
    assert len(st.cases) == FILES[name]
    assert len({c["key"] for c in st.cases}) == len(st.cases), "every case differs"
    for c in st.cases:
        assert os.path.isfile(c["mechanics_fmu"]) and os.path.isfile(c["drive_fmu"])
        assert round(c["record_every"] / c["step"]) * c["step"] == pytest.approx(c["record_every"], rel=1e-12)


def test_seed000_profiles_are_the_demos_trapezoids_and_each_case_stops_8_s_after_its_move():
    st = study("seed000_acceleration_velocity")
    want = {"rate0p8_ramp1": (0.8, 1.0), "rate0p8_ramp2": (0.8, 2.0), "rate0p8_ramp4": (0.8, 4.0),
            "rate0p4_ramp1": (0.4, 1.0), "rate0p6_ramp1p5": (0.6, 1.5)}
    for c in st.cases:
        rate, ta = want[c["name"]]
        w = trapezoid(math.radians(10), math.radians(30), math.radians(rate), ta, 1.0)  # the demo's closed form
        tab = np.asarray(c["input_tables"]["boom.desired_angle"])
        t = np.arange(0.0, c["stop_time"], 1e-3)
        err = np.max(np.abs(np.interp(t, tab[:, 0], tab[:, 1]) - np.array([w(x) for x in t])))
        # linear interpolation of a parabola sampled every dt: at most acc dt^2 / 8
        assert err <= math.radians(rate) / ta * 0.01**2 / 8 * (1 + 1e-6), (c["name"], err)
        assert c["stop_time"] == pytest.approx(w.end_time + 8.0, abs=1e-9)
        assert c["drive"]["controller.gain"] == 0.25


def test_seed002_command_drops_to_zero_at_10_s_in_every_case():
    for name in ("seed002_rotary_cases", "seed002_fig10_speed_sweep"):
        for c in study(name).cases:
            tab = np.asarray(c["input_tables"]["controller.setpoint"])
            w = tab[0, 1]
            # the demo's command: w if t < 10 else 0 at each step start
            for t in (0.0, 9.998, 10.0, 10.002, 29.0):
                assert np.interp(t, tab[:, 0], tab[:, 1]) == (w if t < 10.0 else 0.0)
            assert c["params"]["controller.setpoint"] == w
            assert c["params"]["controller.setpoint:last_change"] == 10.0
    speeds = [c["params"]["controller.setpoint"] / RPM for c in study("seed002_fig10_speed_sweep").cases]
    assert speeds == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5], rel=1e-12)


def test_seed000_at_rest_the_metrics_read_the_static_equilibrium():
    st = study("seed000_acceleration_velocity")
    c = case(st, "rate0p8_ramp1", stop_time=0.9)  # the move starts at 1 s
    m = run(c)
    mg = value(st, c, "mechanics", "payload.mass") * G
    # oracle (test_seed000): at rest the rope carries the payload weight
    assert m["rope_force_dynamic_peak"] < 1e-6 * mg
    assert m["rope_force_factor"] == pytest.approx(1.0, abs=1e-6)
    # oracle: beam theory of the boom clamped in its floating frame (seed000.cantilever_tip_deflection),
    # within the 2 % of test_seed000
    w = cantilever_tip_deflection(math.radians(10.0), c["drive"]["cylinder.initial_force"])
    assert m["tip_deflection_peak"] == pytest.approx(abs(w), rel=0.02)
    # the static curve the dynamic deflection is measured from passes through the rest state,
    # within the linear interpolation between 2.5 deg nodes (w'' h^2 / 8 < 0.2 mm here)
    assert m["tip_deflection_dynamic_peak"] < 2e-4
    assert m["boom_top_speed"] < math.radians(0.001)


def test_seed000_type_2_loop_realises_the_commanded_luffing_rate():
    # 0.8 deg/s from 2 s on: the PI (a type-2 loop) has no steady-state lag on a ramp, so the boom
    # must exceed the commanded rate to catch up (demo: 8 % overshoot); oracle: the command
    st = study("seed000_acceleration_velocity")
    m = run(case(st, "rate0p8_ramp1", stop_time=12.0))
    ratio = m["boom_top_speed"] / math.radians(0.8)
    assert 1.0 < ratio < 1.15, ratio
    assert m["tip_deflection_dynamic_peak"] > 1e-3  # the move excites the boom (demo: 14 mm)


def test_seed001_strategy_3_time_flow_and_end_angle_against_hand_calculations():
    st = study("seed001_retraction_strategies")
    c = case(st, "strategy3", stop_time=92.0)
    m = run(c)
    d = {n: value(st, c, "drive", n) for n in ("start_delay", "front.stroke", "front.speed", "rear.speed", "ramp_time",
                                                "front.angle_to_plane", "front.piston_diameter", "front.rod_diameter")}
    # oracle (test_seed001): 1 s delay + front stroke / speed + 1.5 tau (tau = 2 s); not flow-limited
    hand = d["start_delay"] + d["front.stroke"] / d["front.speed"] + 1.5 * d["ramp_time"]
    assert m["luffing_end_time"] == pytest.approx(hand, abs=1.5)
    # oracle (test_seed001): both pairs' nominal flows 2 A_ann (cos(gamma) v1 + v2) = 80.8 L/min
    a_ann = math.pi / 4 * (d["front.piston_diameter"] ** 2 - d["front.rod_diameter"] ** 2)  # rear: the same 140/100 mm
    q = 2 * a_ann * (math.cos(d["front.angle_to_plane"]) * d["front.speed"] + d["rear.speed"])
    assert m["supply_flow_peak"] == pytest.approx(q, rel=0.03)
    assert math.degrees(m["mast_angle_end"]) == pytest.approx(90.0, abs=1.5)
    # the rear pair (shorter stroke, 2.17 / 0.0426 = 51 s) is in first, before vertical
    assert 0 < math.degrees(m["switch_angle"]) < 90
    # start posture (test_seed001): A, D in tension, C in compression; the forces 5 s after exist
    assert m["hinge_a_force_start"] > 0 and m["hinge_d_force_start"] > 0 and m["hinge_c_force_start"] < 0
    assert math.isfinite(m["hinge_b_force_after"])
    assert m["hinge_a_force_max"] >= m["hinge_a_force_start"]


def test_seed002_rotary1_speed_pressures_and_torque_against_hand_values():
    st = study("seed002_rotary_cases")
    m = run(case(st, "rotary1", stop_time=14.0))
    # oracle (test_seed002): the speed follows the 0.5 rpm command within 2 %
    assert m["slewing_speed_max"] == pytest.approx(0.5 * RPM, rel=0.02)
    assert m["slewing_rise_time_95"] < 10.0 < m["slewing_stop_time_5"] < 14.0
    # no relief flow below 300 bar; the regulator pressures mirror about p_s / 2 = 50 bar (2 bar band)
    assert m["relief_flow_peak"] == 0.0
    assert m["regulator_mean_pressure_deviation"] < 1e5
    # torque below the relief cap (test_seed002): (p_set - p_0) V2 / (2 pi) = 280 bar x 90 cm3 / (2 pi) = 401 N m
    assert m["motor_torque_max"] < 1.05 * 401.07


def test_seed002_fig10_tip_displacement_scales_with_the_command_at_low_speed():
    # Below saturation (no relief, pump within range) the loop and the linear mechanics are linear:
    # doubling the command doubles the response (the seed's "about linear" Fig. 10); oracle: 2x.
    st = study("seed002_fig10_speed_sweep")
    a = run(case(st, "w0p1rpm", stop_time=18.0))
    b = run(case(st, "w0p2rpm", stop_time=18.0))
    assert b["tip_displacement_peak"] / a["tip_displacement_peak"] == pytest.approx(2.0, rel=0.03)
    assert b["slewing_speed_max"] / a["slewing_speed_max"] == pytest.approx(2.0, rel=0.03)


def test_case_inputs_and_stop_time_are_checked(tmp_path):
    text = open(study("seed002_fig10_speed_sweep").file).read()
    first = 'input_tables = {"controller.setpoint" = [[0.0, 0.010471975511965976], [10.0, 0.010471975511965976], [10.0, 0.0]]}'
    assert first in text
    path = str(tmp_path / "bad.toml")
    for line, msg in (('input_tables = {"slewing.speed" = [[0.0, 1.0]]}', r"'slewing.speed' in case 'w0p1rpm' is not an input"),
                      (first + "\nstop_time = 0.0", "stop_time in case 'w0p1rpm'"),
                      ('input_tables = {"controller.setpoint" = {trapezoid = {from = 0.0, to = 1.0}}}', "trapezoid needs 'rate'"),
                      ('input_tables = {"controller.setpoint" = [[1.0, 0.0], [0.5, 1.0]]}', "increasing t")):
        with open(path, "w") as f:
            f.write(text.replace(first, line, 1))
        with pytest.raises(S.StudyError, match=msg):
            S.load_study(path)
