"""Seed-001 FMUs through fmpy and python/cranemaster.py: validation, quasi-static hinge-force
balance, the start posture held by the coupled pair, and strategy 3 against strategy 2 (the
seed: 82 s against 133 s; mast to 90 deg; rear pair in at alpha = 71 deg)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
for p in (ROOT / "python", ROOT / "scripts"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

import cranemaster  # noqa: E402
import demo_seed001 as demo  # noqa: E402

MECH, DRIVE = demo.MECH, demo.DRIVE
def _mast_mass():
    from fmpy import read_model_description
    md = read_model_description(cranemaster.fmu_path(MECH))
    return float(next(v.start for v in md.modelVariables if v.name == "mast.mass"))


WEIGHT = (_mast_mass() + 1200 + 600 + 1500 + 600 + 1200) * 9.81


@pytest.mark.parametrize("name", [MECH, DRIVE])
def test_fmus_validate(name):
    assert validate_fmu(cranemaster.fmu_path(name)) == []


def test_quasi_static_hinge_forces_balance_gravity_and_match_the_seeds_end_state():
    start = demo.quasi_static(0.0, 0.0)
    end = demo.quasi_static(3.84, 2.17)
    for q in (start, end, demo.quasi_static(2.0, 0.5)):
        assert abs(q["check.ground_force_y"] - WEIGHT) < 1e-6 * WEIGHT
        assert abs(q["check.mast_moment_residual"]) < 1e-3 and abs(q["check.frame_moment_residual"]) < 1e-3
    assert abs(math.degrees(start["mast.angle"])) < 0.01 and abs(math.degrees(end["mast.angle"]) - 90) < 1.0
    # Oracle: the independent numpy statics of scripts/fit_seed001_geometry.py (cosine-theorem
    # kinematics, J^T F = grad V, hinge forces at rest) at the FMU's default geometry FIT_NO_S3,
    # to 0.1 kN (the rounding of the stored geometry). (The seed's end state D -30.1, B 75.6,
    # A 7.54 kN was a fit target: a calibration check, not a validation, docs/seed001.md.)
    import fit_seed001_geometry as fit
    oracle = fit.evaluate(fit.FIT_NO_S3)
    for pose, q in (("start_forces", start), ("end_forces", end)):
        for h, name in (("A", "hingeA.signed_force"), ("B", "hingeB.force"), ("C", "hingeC.signed_force"),
                        ("D", "hingeD.signed_force")):
            assert abs(q[name] / 1e3 - oracle[pose][h]) < 0.1, \
                f"independent statics (fit_seed001_geometry.py): {pose} {h} {q[name] / 1e3:.3f} vs {oracle[pose][h]:.3f} kN"
    # the start: both pairs in tension, the frame in compression
    assert start["hingeA.signed_force"] > 0 and start["hingeD.signed_force"] > 0 and start["hingeC.signed_force"] < 0


@pytest.fixture(scope="module")
def runs():
    # 5 ms communication step as the demo: the explicit (Gauss-Seidel, zero-order hold) coupling
    # of the 28-30 Hz frame-on-oil mode is not stable at 10 ms (<= 8 ms, see the last test).
    return {s: demo.run_strategy(s, step=5e-3, record_every=0.2) for s in (2, 3)}


def test_strategy_3_luffs_much_sooner_and_both_reach_vertical(runs):
    t2 = runs[2]["luffing.finish_time"][-1]
    t3 = runs[3]["luffing.finish_time"][-1]
    assert 0 < t3 < 0.75 * t2
    # strategy 2: 1 s delay + 82 s + 51 s + 2 x 1.5 tau (tau = 2 s)
    assert abs(t2 - (1 + 3.84 / 0.0468 + 2.17 / 0.0426 + 6)) < 4
    for r in runs.values():
        n = int(np.searchsorted(r.time, r["luffing.finish_time"][-1]))
        assert abs(math.degrees(r["mast.angle"][n]) - 90) < 1.5


def test_strategy_3_fits_in_the_rated_supply_flow(runs):
    # both nominal flows 2 A_ann (cos(gamma) v1 + v2) = 42.3 + 38.5 = 80.8 L/min <= 90 L/min
    a_ann = math.pi / 4 * (0.14 ** 2 - 0.10 ** 2)
    q_both = 2 * a_ann * (math.cos(0.0873) * 0.0468 + 0.0426) * 60000
    q = runs[3]["supply.flow"] * 60000
    assert q.max() == pytest.approx(q_both, rel=0.03) and q.max() < 90.0
    assert runs[2]["supply.flow"].max() * 60000 < 45  # one pair at a time: 42.3 or 38.5 L/min
    # not flow-limited: 1 s delay + 82 s + 1.5 tau
    assert runs[3]["luffing.finish_time"][-1] == pytest.approx(1 + 3.84 / 0.0468 + 3, abs=1.5)


def test_strategy_2_switches_at_the_seeds_58_deg_and_loads_hinge_c_gently(runs):
    r = runs[2]
    s = demo.summary(r, 2)
    assert abs(s["switch"] - 58) < 3
    # The frame (hinge C) stays below 30 kN positive, as the seed's 22.3 kN
    assert s["max_C"][0] < 30
    # The start impact stays within a few per cent of the quasi-static start (seed: +3 %)
    a = r["hingeA.signed_force"]
    assert a.max() < 1.05 * a[0]


def test_gauss_seidel_interpolated_at_10_ms_is_within_1_percent_over_the_start():
    """Capabilities COUPLING: the interpolated scheme (force derivatives into the mechanics, the
    exact linear velocity into the drive) at 10 ms against plain Gauss-Seidel at 1 ms over the
    start of strategy 3 (both pairs start: the largest transient); several times closer than
    plain Gauss-Seidel at the same 10 ms step. Not the whole luffing: once the front pair's
    chambers stiffen near the end of its stroke the explicit coupling needs <= 8 ms
    (docs/seed001.md, "Coupling step limit"; the last test)."""
    ref = demo.run_strategy(3, step=1e-3, stop_time=5.0, record_every=0.1)
    gsi = demo.run_strategy(3, step=10e-3, stop_time=5.0, record_every=0.1, scheme="gauss-seidel-interpolated")
    gs = demo.run_strategy(3, step=10e-3, stop_time=5.0, record_every=0.1)
    n = min(len(ref.time), len(gsi.time), len(gs.time))
    assert ref.time[n - 1] == pytest.approx(5.0)
    err = {}
    for scheme, r in (("gsi", gsi), ("gs", gs)):
        err[scheme] = max(float(np.max(np.abs(r[k][:n] - ref[k][:n])) / np.max(np.abs(ref[k][:n])))
                          for k in ("mast.angle", "front.force", "rear.force", "hingeA.signed_force",
                                    "hingeC.signed_force", "hingeD.signed_force"))
    assert err["gsi"] < 0.01
    assert err["gsi"] < 0.5 * err["gs"]


def test_whole_luffing_at_7_5_ms_and_the_frame_on_oil_mode_that_limits_10_ms(runs):
    """Step limit of the explicit coupling (docs/seed001.md, "Coupling step limit").

    7.5 ms, gauss-seidel-interpolated: strategies 2 and 3 finish the whole luffing and match the
    5 ms Gauss-Seidel runs (finish time, switch angle, peak forces, max positive C).
    10 ms: strategy 3 grows a step-to-step (period-2) oscillation once the front pair has
    retracted to within about 1 m with the rear pair locked; at that posture the light
    frame-on-oil mode (G = J M^-1 J^T from the mechanics, closed-chamber stiffnesses of both
    pairs) has omega*h between 1.7 and 2 at 10 ms (the sequential explicit exchange keeps
    |lambda| <= 1 only up to omega*h ~ 2, less with the lagged friction feedthrough) and
    below 1.45 at 7.5 ms. G must be symmetric (reciprocity) and positive definite.
    """
    import seed001_coupling_stability as stab
    for s in (2, 3):
        ref = demo.summary(runs[s], s)
        r = demo.run_strategy(s, step=7.5e-3, record_every=0.15, scheme="gauss-seidel-interpolated")
        got = demo.summary(r, s)
        assert got["time"] == pytest.approx(ref["time"], abs=0.05)
        assert got["alpha_end"] == pytest.approx(ref["alpha_end"], abs=0.05)
        assert got["switch"] == pytest.approx(ref["switch"], abs=0.3)
        for k in ("max_A", "max_D", "max_B"):
            assert got[k][0] == pytest.approx(ref[k][0], rel=5e-3)
        assert got["max86_C"][0] == pytest.approx(ref["max86_C"][0], rel=2e-2)
    fin, onset = stab.run(3, 10e-3, "gauss-seidel-interpolated")
    assert fin is None and onset is not None, "10 ms now finishes S3: update docs/seed001.md"
    # The window comes from the stable 5 ms run, not from a 10 ms run: the mode can only go
    # unstable once the rear pair has locked in (rear position < 2 mm) and before the luffing ends.
    r3 = runs[3]
    t_rear_in = float(r3.time[np.argmax(r3["rear.position"] < 2e-3)])
    t_end = float(r3["luffing.finish_time"][-1])
    assert t_rear_in < onset["t"] < t_end, ("onset outside the rear-locked phase of the 5 ms run", onset["t"], t_rear_in, t_end)
    assert onset["growth_per_step"] > 1.05
    assert onset["rear_pos"] < 2e-3 and onset["front_pos"] < 1.1  # rear locked in, front cap nearly empty
    m = stab.mode_analysis(onset["front_pos"], max(onset["rear_pos"], 1e-4))
    g = m["G"]
    assert abs(g[0, 1] - g[1, 0]) < 1e-6 * abs(g[0, 1])
    assert np.all(np.linalg.eigvalsh(0.5 * (g + g.T)) > 0)
    assert 1.7 < m["omega_high"] * 10e-3 < 2.0
    assert m["omega_high"] * 7.5e-3 < 1.45
