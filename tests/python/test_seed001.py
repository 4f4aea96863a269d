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
WEIGHT = (8000 + 1200 + 600 + 1500 + 600 + 1200) * 9.81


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
    # The seed's end state: D -30.1, B 75.6, A 7.5 kN (A = F1, D = F2 at rest)
    assert abs(end["hingeD.signed_force"] / 1e3 + 30.1) < 5
    assert abs(end["hingeB.force"] / 1e3 - 75.6) < 15
    assert abs(end["hingeA.signed_force"] / 1e3 - 7.5) < 5
    # the start: both pairs in tension, the frame in compression
    assert start["hingeA.signed_force"] > 0 and start["hingeD.signed_force"] > 0 and start["hingeC.signed_force"] < 0


@pytest.fixture(scope="module")
def runs():
    # 5 ms communication step as the demo: the explicit (Gauss-Seidel, zero-order hold) coupling
    # of the 2.3 Hz mast-on-oil mode with the stiff chambers is not stable at 10 ms.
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


def test_strategy_3_shares_the_rated_supply_flow(runs):
    q = runs[3]["supply.flow"] * 60000
    assert q.max() == pytest.approx(90.0, abs=0.5)  # flow-limited at the rated 90 L/min
    assert runs[2]["supply.flow"].max() * 60000 < 70  # one pair at a time: 42 or 63 L/min


def test_strategy_2_switches_at_the_seeds_58_deg_and_loads_hinge_c_gently(runs):
    r = runs[2]
    s = demo.summary(r, 2)
    assert abs(s["switch"] - 58) < 3
    # The frame (hinge C) stays below 30 kN positive, as the seed's 22.3 kN
    assert s["max_C"][0] < 30
    # The start impact stays within a few per cent of the quasi-static start (seed: +3 %)
    a = r["hingeA.signed_force"]
    assert a.max() < 1.05 * a[0]
