"""Third-party controller FMUs in the loop: controllers written in Python and exported as FMI 2.0
co-simulation FMUs by pythonfmu (built at test time into a temp dir), co-simulated with our
mechanics and drive FMUs (built-in controller / latch switched off) by the N-FMU name-matching
master cranemaster.cosimulate_system, against the run with the drive's built-in controller."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import cranemaster
from cranemaster import Slave, cosimulate, cosimulate_system
from seed000 import trapezoid
from thirdparty import build_pythonfmu, start_values

G = 9.81


@pytest.fixture(scope="module")
def pi_fmu(tmp_path_factory):
    return build_pythonfmu("pi_angle_controller.py", tmp_path_factory.mktemp("pi"))


@pytest.fixture(scope="module")
def sequencer_fmu(tmp_path_factory):
    return build_pythonfmu("valve_sequencer.py", tmp_path_factory.mktemp("seq"))


def _free(*slaves):
    for s in slaves:
        s.free()


def test_controller_fmus_are_valid_fmi2_cs(pi_fmu, sequencer_fmu):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu
    for p in (pi_fmu, sequencer_fmu):
        assert not validate_fmu(str(p)), p
        md = read_model_description(str(p))
        assert md.fmiVersion == "2.0" and md.coSimulation is not None
        assert "PythonFMU" in md.generationTool  # really exported by the third-party tool
        assert "valve.command" in [v.name for v in md.modelVariables if v.causality == "output"]


# ---------------------------------------------------------------------------------------------
# Seed 000: PI angle-position controller outside the drive

TH0, TH1 = math.radians(10.0), math.radians(20.0)
STEP = 1e-3
# Both runs leak-free (the seed's assumption 3): with internal leakage the built-in PI starts in
# the valve bridge's rest state with its integrator preset to the spool opening that feeds the
# leak, a state an external controller cannot know; this comparison is about the controller in
# the loop, and 10-20 deg is inside the range where the leak-free loop is stable (docs/seed000.md).
LEAK_FREE = {"cylinder.leakage_coefficient": 0.0}


@pytest.fixture(scope="module")
def seed000_runs(pi_fmu):
    w = trapezoid(TH0, TH1, math.radians(0.8), 1.0, 1.0)
    stop = w.end_time + 4.0
    fn = lambda t: {"boom.desired_angle": w(t)}  # noqa: E731
    drive_fmu = cranemaster.fmu_path("CraneLuffingDrive")
    gains = start_values(drive_fmu, ["controller.gain", "controller.reset_time", "valve.max_opening"])

    t0 = time.time()
    m, d = Slave(cranemaster.fmu_path("CraneLuffingMechanics"), "mechanics"), Slave(drive_fmu, "drive")
    try:
        builtin = cosimulate(m, d, stop, STEP, scheme="gauss-seidel", drive_params=LEAK_FREE, drive_input_fn=fn,
                             record_every=0.01)
    finally:
        _free(m, d)
    t1 = time.time()

    def third_party(ctrl_params):
        m = Slave(cranemaster.fmu_path("CraneLuffingMechanics"), "mechanics")
        d = Slave(drive_fmu, "drive")
        c = Slave(str(pi_fmu), "controller")
        try:
            return cosimulate_system({"mechanics": m, "controller": c, "drive": d}, stop, STEP, scheme="gauss-seidel",
                                     params={"drive": {"controller.enabled": False, **LEAK_FREE}, "controller": ctrl_params},
                                     input_fn=fn, record_every=0.01)
        finally:
            _free(m, c, d)

    ext = third_party(gains)
    t2 = time.time()
    print(f"\n[seed 000] built-in PI run {t1 - t0:.1f} s wall, third-party PI run {t2 - t1:.1f} s wall; gains {gains}")
    return {"builtin": builtin, "ext": ext, "gains": gains, "w": w, "third_party": third_party}


def _metrics(a, b):
    """Differences of run b to the reference run a (both sampled at the same instants)."""
    th_a, th_b = a["boom.angle"], b["boom.angle"]
    rng = np.ptp(th_a)
    fa, fb = a["rope.force"], b["rope.force"]
    static = fa[0]
    return {
        "max_dtheta_rel_range": float(np.max(np.abs(th_b - th_a)) / rng),
        "max_dtheta_deg": float(np.degrees(np.max(np.abs(th_b - th_a)))),
        "peak_rope_rel": float(fb.max() / fa.max() - 1.0),
        "peak_dyn_rope_rel": float((fb.max() - static) / (fa.max() - static) - 1.0),
        "final_angle_rel": float(th_b[-1] / th_a[-1] - 1.0),
    }


def test_seed000_connections_are_matched_by_name(seed000_runs):
    con = {(s, d, n) for (s, d, n) in seed000_runs["ext"].connections}
    assert ("controller", "drive", "valve.command") in con
    assert ("mechanics", "controller", "boom.angle") in con
    assert ("mechanics", "drive", "boom.angle") in con
    assert ("drive", "mechanics", "cylinder.force") in con
    assert ("mechanics", "drive", "cylinder.velocity") in con
    # the desired angle comes from the master, not from another FMU
    assert not any(n == "boom.desired_angle" for (_s, _d, n) in con)


def test_seed000_third_party_pi_matches_builtin(seed000_runs):
    a, b = seed000_runs["builtin"], seed000_runs["ext"]
    assert np.array_equal(a.time, b.time)
    # the drive really ran on the external command (its own PI is off), and it moved the boom
    assert np.max(np.abs(b["drive.controller.command"] / 5e-3 - b["controller.valve.command"])) < 1e-12
    assert np.max(np.abs(b["valve.command"])) > 0.05
    assert np.max(b["boom.angle"]) > TH1 - math.radians(0.5)  # the boom followed the 10 deg move
    assert np.max(a["rope.force"]) > a["rope.force"][0] + 200.0  # a real dynamic rope load
    m = _metrics(a, b)
    print(f"\n[seed 000] third-party PI vs built-in PI (GS {STEP * 1e3:g} ms): "
          f"max |dtheta| = {m['max_dtheta_deg']:.3e} deg = {m['max_dtheta_rel_range'] * 100:.4f} % of the 10 deg move; "
          f"peak rope force {m['peak_rope_rel'] * 100:+.5f} % (dynamic part {m['peak_dyn_rope_rel'] * 100:+.4f} %); "
          f"final angle {m['final_angle_rel'] * 100:+.6f} %")
    assert m["max_dtheta_rel_range"] < 0.01
    assert abs(m["peak_rope_rel"]) < 0.01
    assert abs(m["peak_dyn_rope_rel"]) < 0.01
    assert abs(m["final_angle_rel"]) < 0.01


def test_seed000_comparison_detects_a_wrong_gain(seed000_runs):
    """The 1 % criterion can fail: the same controller FMU with half the gain does not match."""
    g = dict(seed000_runs["gains"])
    g["controller.gain"] *= 0.5
    b = seed000_runs["third_party"](g)
    m = _metrics(seed000_runs["builtin"], b)
    print(f"\n[seed 000] half gain: max |dtheta| {m['max_dtheta_rel_range'] * 100:.2f} % of the move, "
          f"dynamic rope peak {m['peak_dyn_rope_rel'] * 100:+.1f} %")
    assert m["max_dtheta_rel_range"] > 0.01 or abs(m["peak_dyn_rope_rel"]) > 0.01


# ---------------------------------------------------------------------------------------------
# Seed 003: valve sequencer outside the drive (the drive's own latch switched off)

STEP3 = 5e-3  # Gauss-Seidel, mechanics first: within 0.03 % of the 1 ms run (docs/coupling_study.md)
STOP3 = 270.0


def test_seed003_third_party_valve_sequencer_matches_the_drive_latch(sequencer_fmu):
    drive_fmu = cranemaster.fmu_path("AugerLuffingDrive")
    latch = start_values(drive_fmu, ["valve.close_angle", "valve.close_time"])
    t0 = time.time()
    m, d = Slave(cranemaster.fmu_path("AugerLuffingMechanics"), "mechanics"), Slave(drive_fmu, "drive")
    try:
        a = cosimulate(m, d, STOP3, STEP3, scheme="gauss-seidel", record_every=0.05)
    finally:
        _free(m, d)
    t1 = time.time()
    m, d, c = (Slave(cranemaster.fmu_path("AugerLuffingMechanics"), "mechanics"), Slave(drive_fmu, "drive"),
               Slave(str(sequencer_fmu), "sequencer"))
    try:
        b = cosimulate_system({"mechanics": m, "sequencer": c, "drive": d}, STOP3, STEP3, scheme="gauss-seidel",
                              params={"drive": {"valve.auto_close": False}, "sequencer": latch}, record_every=0.05)
    finally:
        _free(m, c, d)
    t2 = time.time()
    assert ("sequencer", "drive", "valve.command") in {tuple(x) for x in b.connections}

    def t90(r):
        th, t = r["boom.angle"], r.time
        k = int(np.argmax(th >= latch["valve.close_angle"]))
        assert th[k] >= latch["valve.close_angle"], "the boom never reached the vertical"
        return t[k - 1] + (latch["valve.close_angle"] - th[k - 1]) / (th[k] - th[k - 1]) * (t[k] - t[k - 1])

    ta, tb = t90(a), t90(b)
    pa, pb = a["cylinder.cap_pressure"].max(), b["cylinder.cap_pressure"].max()
    ra, rb = a["cylinder.rod_pressure"][-1], b["cylinder.rod_pressure"][-1]
    print(f"\n[seed 003] GS {STEP3 * 1e3:g} ms; built-in latch run {t1 - t0:.1f} s wall, sequencer run {t2 - t1:.1f} s wall\n"
          f"  time to vertical {ta:.4f} s vs {tb:.4f} s ({(tb / ta - 1) * 100:+.5f} %); "
          f"peak cap pressure {pa / 1e6:.4f} vs {pb / 1e6:.4f} MPa ({(pb / pa - 1) * 100:+.5f} %); "
          f"rod pressure at {STOP3:g} s {ra / 1e6:.4f} vs {rb / 1e6:.4f} MPa ({(rb / ra - 1) * 100:+.4f} %); "
          f"max |dtheta| {np.degrees(np.max(np.abs(a['boom.angle'] - b['boom.angle']))):.2e} deg")
    # the drive's latch was really off, and the external command closed the valve
    assert b["sequencer.valve.command"][-1] == 0.0 and b["valve.opening"][-1] == 0.0
    assert a["valve.opening"][-1] == 0.0
    assert 200.0 < ta < 260.0
    assert abs(tb / ta - 1.0) < 0.01
    assert abs(pb / pa - 1.0) < 0.01
    assert abs(rb / ra - 1.0) < 0.01 and ra > 1e6  # the boom is held by the rod side after closing
    assert np.max(np.abs(np.degrees(a["boom.angle"] - b["boom.angle"]))) < 0.9  # 1 % of the 90 deg move


# ---------------------------------------------------------------------------------------------
# Seed 002: PID slewing-speed controller outside the drive (the drive's own PID switched off)

RPM = math.pi / 30.0
W002 = 0.5 * RPM  # seed eq. 51: 0.5 rpm for 0 <= t < 10 s, then 0
STEP2, STOP2 = 2e-3, 14.0  # the drive's default step; the stop after 10 s is over by ~12.6 s
PID_PARAMS = ["controller.kp", "controller.tp", "controller.tv", "controller.error_gain", "controller.filter_time",
              "gear.ratio", "pump.max_stroke", "controller.derivative_on_error", "controller.anti_windup",
              "pump.clamp_displacement"]


@pytest.fixture(scope="module")
def pid_fmu(tmp_path_factory):
    return build_pythonfmu("pid_speed_controller.py", tmp_path_factory.mktemp("pid"))


def _seed002_command(t):
    return {"controller.setpoint": W002 if t < 10.0 else 0.0}


def _seed002_builtin(drive_params, stop=STOP2):
    m = Slave(cranemaster.fmu_path("SlewingCraneMechanics"), "mechanics")
    d = Slave(cranemaster.fmu_path("SlewingCraneDrive"), "drive")
    try:
        return cosimulate(m, d, stop, STEP2, scheme="gauss-seidel", drive_params=drive_params,
                          inputs_at=_seed002_command, record_every=0.02)
    finally:
        _free(m, d)


def _seed002_third_party(pid_fmu, drive_params, ctrl_params, stop=STOP2):
    m = Slave(cranemaster.fmu_path("SlewingCraneMechanics"), "mechanics")
    c = Slave(str(pid_fmu), "controller")
    d = Slave(cranemaster.fmu_path("SlewingCraneDrive"), "drive")
    try:
        return cosimulate_system({"mechanics": m, "controller": c, "drive": d}, stop, STEP2, scheme="gauss-seidel",
                                 params={"drive": dict(drive_params, **{"controller.enabled": False}), "controller": ctrl_params},
                                 input_fn=_seed002_command, record_every=0.02)
    finally:
        _free(m, c, d)


def _metrics002(a, b):
    ta, tb = a["motor.torque"], b["motor.torque"]
    return {
        "max_dspeed_rel_w": float(np.max(np.abs(b["slewing.speed"] - a["slewing.speed"])) / W002),
        "peak_torque_rel": float(tb.max() / ta.max() - 1.0),
        "min_torque_rel": float(tb.min() / ta.min() - 1.0),
        "peak_tip_rel": float(np.max(np.abs(b["boom.tip_displacement"])) / np.max(np.abs(a["boom.tip_displacement"])) - 1.0),
        "max_dsetting_rel": float(np.max(np.abs(b["pump.setting"] - a["pump.setting"])) / np.max(np.abs(a["pump.setting"]))),
    }


def _first(t, cond):
    k = np.flatnonzero(cond)
    assert k.size, "condition never met"
    return float(t[k[0]])


@pytest.mark.parametrize("case", ["rotary1_seed_preset", "rotary1_clamped_anti_windup"])
def test_seed002_third_party_pid_matches_builtin(pid_fmu, case):
    drive_fmu = cranemaster.fmu_path("SlewingCraneDrive")
    extra = {"pump.clamp_displacement": True} if case.endswith("anti_windup") else {}
    gains = start_values(drive_fmu, PID_PARAMS)  # the drive's defaults = rotary 1, k = 180/pi s/rad
    gains.update(extra)
    assert (gains["controller.kp"], gains["controller.tp"], gains["controller.tv"]) == (5.0, 0.1, 0.4)
    t0 = time.time()
    a = _seed002_builtin(extra)
    t1 = time.time()
    b = _seed002_third_party(pid_fmu, extra, gains)
    t2 = time.time()
    con = set(map(tuple, b.connections))
    assert {("controller", "drive", "controller.external_force"), ("mechanics", "controller", "motor.speed"),
            ("mechanics", "drive", "motor.speed"), ("drive", "mechanics", "motor.torque"),
            ("drive", "controller", "pump.setting")} <= con
    # the drive ran on the external force (its PID is off), and the crane followed the command
    # (from the first step on: the drive's t = 0 output was evaluated before the exchange)
    assert np.array_equal(b["drive.controller.force"][1:], b["controller.controller.external_force"][1:])
    t, s = b.time, b["slewing.speed"]
    rise, rest = _first(t, s >= 0.95 * W002 * (0.75 if extra else 1.0)), _first(t, (t > 10.0) & (np.abs(s) <= 0.05 * W002))
    assert 1.0 < rise < 6.0 and 10.0 < rest < 14.0
    if extra:
        # pump at its stop: the speed tops out near the kinematic limit 0.379 rpm, the gate holds
        # the integral; the drive's own (switched-off) integrator runs the same gated law
        assert np.max(b["pump.setting"]) < 1.001 * gains["pump.max_stroke"]
        assert 0.37 * RPM < np.max(s) < 0.39 * RPM
    xi_ext, xi_in = b["controller.pid.integral"], b["drive.controller.integral"]
    m = _metrics002(a, b)
    e_xi = float(np.max(np.abs(xi_ext - xi_in)) / np.max(np.abs(xi_in)))
    print(f"\n[seed 002 {case}] GS {STEP2 * 1e3:g} ms, 0-{STOP2:g} s; built-in PID run {t1 - t0:.1f} s wall, "
          f"third-party PID run {t2 - t1:.1f} s wall\n"
          f"  max |d speed| = {m['max_dspeed_rel_w'] * 100:.4f} % of 0.5 rpm; peak motor torque {m['peak_torque_rel'] * 100:+.4f} %, "
          f"braking torque {m['min_torque_rel'] * 100:+.4f} %; peak tip displacement {m['peak_tip_rel'] * 100:+.4f} %; "
          f"max |d pump setting| {m['max_dsetting_rel'] * 100:.4f} % of its peak; integral ext vs drive {e_xi * 100:.4f} %")
    for k, v in m.items():
        assert abs(v) < 0.01, (case, k, v)
    assert e_xi < 0.01


def test_seed002_comparison_detects_wrong_gains(pid_fmu):
    """The 1 % criterion can fail: the controller FMU with the rotary-3 gains (25, 0.128 s) does
    not reproduce the built-in rotary-1 run (rise window 0-6 s)."""
    gains = start_values(cranemaster.fmu_path("SlewingCraneDrive"), PID_PARAMS)
    a = _seed002_builtin({}, stop=6.0)
    b = _seed002_third_party(pid_fmu, {}, dict(gains, **{"controller.kp": 25.0, "controller.tp": 0.128}), stop=6.0)
    d = float(np.max(np.abs(b["slewing.speed"] - a["slewing.speed"])) / W002)
    print(f"\n[seed 002] rotary-3 gains in the controller FMU vs built-in rotary 1: max |d speed| {d * 100:.1f} % of 0.5 rpm")
    assert d > 0.01


# ---------------------------------------------------------------------------------------------
# Seed 001: retraction sequencer outside the drive (drive strategy 0: external valve commands)

STEP1, STOP1 = 5e-3, 8.0  # the recommended 5 ms; the start delay, the 2 s smooth start, uniform retraction
SEQ_PARAMS = ["start_delay", "ramp_time", "front.speed", "rear.speed", "done_tolerance"]


@pytest.fixture(scope="module")
def retraction_fmu(tmp_path_factory):
    return build_pythonfmu("retraction_sequencer.py", tmp_path_factory.mktemp("retract"))


def test_seed001_third_party_sequencer_matches_the_builtin_strategy(retraction_fmu):
    """Strategy 3 (both pairs at once) by the drive vs the same law in a pythonfmu FMU driving the
    drive's front.command / rear.command (strategy 0); window 0-8 s (the valve start at 1 s and
    2 s ramp, the start impact, then uniform retraction; the stop of a pair comes only after
    50-80 s, too long for a fast test)."""
    drive_fmu = cranemaster.fmu_path("PileLuffingDrive")
    seq = start_values(drive_fmu, SEQ_PARAMS)
    t0 = time.time()
    m, d = Slave(cranemaster.fmu_path("PileLuffingMechanics"), "mechanics"), Slave(drive_fmu, "drive")
    try:
        a = cosimulate_system({"mechanics": m, "drive": d}, STOP1, STEP1, params={"drive": {"strategy": 3}}, record_every=0.05)
    finally:
        _free(m, d)
    t1 = time.time()
    m, c, d = (Slave(cranemaster.fmu_path("PileLuffingMechanics"), "mechanics"), Slave(str(retraction_fmu), "sequencer"),
               Slave(drive_fmu, "drive"))
    try:
        b = cosimulate_system({"mechanics": m, "sequencer": c, "drive": d}, STOP1, STEP1,
                              params={"drive": {"strategy": 0}, "sequencer": dict(seq, **{"sequencer.strategy": 3})},
                              record_every=0.05)
    finally:
        _free(m, c, d)
    t2 = time.time()
    con = set(map(tuple, b.connections))
    assert {("sequencer", "drive", "front.command"), ("sequencer", "drive", "rear.command"),
            ("mechanics", "sequencer", "front.position"), ("mechanics", "drive", "front.position")} <= con
    # the drive ran on the external commands; both pairs retract at their uniform speeds, and the
    # supply delivers the sum of the two nominal rod-side flows, 2 A_ann cos(gamma) v per pair
    # (about 81 L/min, under the rated 90 L/min)
    assert np.array_equal(b["drive.front.opening"][1:], b["sequencer.front.command"][1:])
    assert np.max(b["drive.rear.opening"]) > 0.99
    g = start_values(drive_fmu, ["front.piston_diameter", "front.rod_diameter", "rear.piston_diameter",
                                 "rear.rod_diameter", "front.angle_to_plane"])
    ann = {p: math.pi / 4 * (g[f"{p}.piston_diameter"] ** 2 - g[f"{p}.rod_diameter"] ** 2) for p in ("front", "rear")}
    q_nominal = (2 * ann["front"] * math.cos(g["front.angle_to_plane"]) * seq["front.speed"]
                 + 2 * ann["rear"] * seq["rear.speed"])
    assert q_nominal < 1.5e-3
    assert b["supply.flow"][-1] == pytest.approx(q_nominal, rel=0.01)
    for p, v in (("front", seq["front.speed"]), ("rear", seq["rear.speed"])):
        assert b[f"mechanics.{p}.velocity"][-1] == pytest.approx(-v, rel=0.02)
    f0 = a["front.force"][0]
    diffs = {}
    for n, scale in (("front.force", abs(f0)), ("rear.force", abs(a["rear.force"][0])), ("mast.angle", np.ptp(a["mast.angle"])),
                     ("front.position", np.ptp(a["front.position"])), ("rear.position", np.ptp(a["rear.position"]))):
        diffs[n] = float(np.max(np.abs(b[f"{'drive' if 'force' in n else 'mechanics'}.{n}"] - a[n])) / scale)
    peak = {p: float(np.max(np.abs(b[f"drive.{p}.force"])) / np.max(np.abs(a[f"{p}.force"])) - 1) for p in ("front", "rear")}
    print(f"\n[seed 001 strategy 3] GS {STEP1 * 1e3:g} ms, 0-{STOP1:g} s; built-in run {t1 - t0:.1f} s wall, sequencer run {t2 - t1:.1f} s wall\n"
          "  max differences: " + ", ".join(f"{k} {v * 100:.4f} %" for k, v in diffs.items())
          + "  (forces of the holding force, positions and angle of their range)\n"
          f"  peak |force| front {peak['front'] * 100:+.4f} %, rear {peak['rear'] * 100:+.4f} %")
    for k, v in diffs.items():
        assert v < 0.01, (k, v)
    assert all(abs(v) < 0.01 for v in peak.values())
