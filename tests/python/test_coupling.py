"""Coupling error of the two-FMU co-simulation against the monolithic reference.

The reference is ``cargo run --release --bin reference`` (src/reference.rs: both FMUs'
equations in one 8-state ODE at rtol 1e-9). On the lift-off window 0-20 s (boom lifts off its
rest within the first second, cap-pressure peak just after, then the quasi-static lift) the zero-order-hold
co-simulation must converge to it at first order in the communication step, and at 1 ms
(Gauss-Seidel, the master's default) be within 0.1 % in boom angle and 0.5 % in peak cap
pressure. ~30 s wall (about 70 k fmpy steps, recorded at every step).
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

import coupling_study as cs  # scripts/ is on sys.path (conftest)

WINDOW = 20.0
GS_STEPS = (4e-3, 2e-3, 1e-3)
# Jacobi (both FMUs on the values at t_k) loses stability at a few ms in this scenario (see
# docs/coupling_study.md), so it is checked at smaller steps on the first 5 s (lift-off incl.).
JACOBI_STEPS = (1e-3, 5e-4, 2e-4)
JACOBI_WINDOW = 5.0


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    # The default target dir (cargo test --release has built the binary already).
    env = dict(os.environ)
    env.pop("CARGO_TARGET_DIR", None)
    out = tmp_path_factory.mktemp("reference") / "seed003_reference_20s.csv"
    return cs.run_reference(WINDOW, cs.WINDOW_DT, out, env=env)


@pytest.fixture(scope="module")
def errors(fmus, reference):
    fmu_dir = fmus["mech"].parent
    out = {}
    for scheme, steps, stop in (("gauss-seidel", GS_STEPS, WINDOW), ("jacobi", JACOBI_STEPS, JACOBI_WINDOW)):
        for step in steps:
            res, params, diverged, message, _wall = cs.cosim(fmu_dir, stop, step, scheme)
            assert not diverged, f"{scheme} at {step * 1e3:g} ms: {message}"
            out[(scheme, step)] = cs.metrics(res, params, reference, scheme, step)
    return out


def test_reference_window(reference):
    t = reference.t
    assert t[-1] == pytest.approx(WINDOW)
    ang = np.degrees(reference.cols["boom.angle"])
    # Lifted off and luffing at ~0.29 deg/s at 20 s; no valve closure in the window.
    assert 4.0 < ang[-1] < 8.0
    assert reference.latch_time is None
    # The boom rests at a slightly negative angle on its rest until the cylinder lifts it; the
    # cap-pressure peak is the lift-off transient, within the first seconds.
    lift_off = t[int(np.argmax(reference.cols["boom.angle"] > 0.0))]
    k = int(np.argmax(reference.cols["cylinder.cap_pressure"]))
    assert 0.0 < lift_off < 5.0
    assert lift_off - 0.05 < t[k] < lift_off + 1.0, f"cap-pressure peak at {t[k]} s, lift-off at {lift_off} s"


@pytest.mark.parametrize("scheme,steps", [("gauss-seidel", GS_STEPS), ("jacobi", JACOBI_STEPS)])
def test_error_shrinks_with_the_step(errors, scheme, steps):
    ang = [errors[(scheme, h)]["angle_err_deg"] for h in steps]
    energy = [errors[(scheme, h)]["energy_rel"] for h in steps]
    for e in (ang, energy):
        assert e[0] > e[1] > e[2], f"{scheme}: errors do not shrink with the step: {e}"
    # Zero-order hold is a first-order method: halving the step roughly halves the error.
    orders = [math.log(ang[i] / ang[i + 1]) / math.log(steps[i] / steps[i + 1]) for i in range(2)]
    if scheme == "gauss-seidel":
        assert all(0.7 < p < 1.3 for p in orders), f"observed orders of the angle error {orders}"
    else:
        # Jacobi's error grows faster than linearly as it approaches its stability limit.
        assert all(0.7 < p < 2.0 for p in orders), f"observed orders of the angle error {orders}"
    p3 = [abs(errors[(scheme, h)]["p3_peak_rel"]) for h in steps]
    assert p3[2] < p3[0], f"{scheme}: peak cap-pressure error does not shrink: {p3}"


def test_one_millisecond_gauss_seidel_is_accurate(errors):
    m = errors[("gauss-seidel", 1e-3)]
    # Boom angle within 0.1 % (of the angle reached in the window, and at its end).
    assert m["angle_err_deg"] < 1e-3 * m["angle_ref_max_deg"], m
    assert m["final_angle_rel"] < 1e-3, m
    # Peak cap pressure and peak joint-A force within 0.5 %.
    assert abs(m["p3_peak_rel"]) < 5e-3, m
    assert abs(m["ja_peak_rel"]) < 5e-3, m
    # Interface energy balanced to 0.1 % of the work done.
    assert m["energy_rel"] < 1e-3, m
    # Work done on the boom matches the reference.
    assert abs(m["work_rel"]) < 1e-3, m


def test_one_millisecond_jacobi_is_within_one_percent(errors):
    # Jacobi is several times less accurate than Gauss-Seidel at the same step (the drive
    # force read at t_k lags the piston motion by one step).
    m = errors[("jacobi", 1e-3)]
    assert m["angle_err_deg"] < 5e-3 * m["angle_ref_max_deg"], m
    assert abs(m["p3_peak_rel"]) < 1e-2, m
    assert abs(m["ja_peak_rel"]) < 1e-2, m
    assert math.isfinite(m["energy_rel"]) and m["energy_rel"] < 1e-3, m
    gs = errors[("gauss-seidel", 1e-3)]
    assert abs(gs["p3_peak_rel"]) < abs(m["p3_peak_rel"])


@pytest.fixture(scope="module")
def derivative_errors(fmus, reference):
    """Max boom-angle error over 0-20 s for the masters that use the FMUs' input/output
    derivatives (fmi2SetRealInputDerivatives / fmi2GetRealOutputDerivatives)."""
    fmu_dir = fmus["mech"].parent
    out = {}
    for scheme in ("jacobi-extrapolated", "gauss-seidel-interpolated"):
        for step in GS_STEPS:
            res, params, diverged, message, _wall = cs.cosim(fmu_dir, WINDOW, step, scheme)
            assert not diverged, f"{scheme} at {step * 1e3:g} ms: {message}"
            out[(scheme, step)] = cs.metrics(res, params, reference, scheme, step)["angle_err_deg"]
    return out


def test_extrapolated_jacobi_converges_at_second_order(derivative_errors):
    e = [derivative_errors[("jacobi-extrapolated", h)] for h in GS_STEPS]
    orders = [math.log(e[i] / e[i + 1], 2) for i in range(len(e) - 1)]
    assert all(o > 1.7 for o in orders), f"orders {orders} (errors {e})"


def test_interpolated_gauss_seidel_beats_zero_order_hold(errors, derivative_errors):
    for h in GS_STEPS:
        zoh = errors[("gauss-seidel", h)]["angle_err_deg"]
        interp = derivative_errors[("gauss-seidel-interpolated", h)]
        assert interp < 0.2 * zoh, f"{h * 1e3:g} ms: interpolated {interp} vs zero-order hold {zoh}"
