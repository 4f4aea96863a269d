"""Coupling error of the two-FMU co-simulation against the monolithic reference.

The reference is ``cargo run --release --bin reference`` (src/reference.rs: both FMUs'
equations in one 8-state ODE at rtol 1e-9). On the lift-off window 0-20 s (boom lifts off its
rest within the first second, cap-pressure peak just after, then the quasi-static lift) the zero-order-hold
co-simulation must converge to it at first order in the communication step, and at 1 ms
(Gauss-Seidel, the master's default) be within 0.1 % in boom angle and 0.5 % in peak cap
pressure. ~30 s wall (about 70 k fmpy steps, recorded at every step). The iterative master
with rollback (second order, converged, better than Gauss-Seidel at 10 ms, within 1 % at 10 ms)
and the TLM delay line (energy balance of the line, stable at 10 and 20 ms): ~15 s more.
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
    # Pointwise (max over the communication points) within 1 % of each reference peak for the cap
    # and rod pressures and the joint-A force: the README's criterion for a recommended step.
    for k in ("p3", "p4", "ja"):
        assert m[f"{k}_max_err"] < 0.01, (k, m[f"{k}_max_err"], m[f"{k}_max_err_t"])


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
    # Pointwise it is not within 1 % (0-5 s: the cap pressure and joint-A force at lift-off lag by
    # about one step), which is why the README no longer recommends Jacobi at 1 ms for 1 %.
    assert max(m["p3_max_err"], m["ja_max_err"]) > 0.01, m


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


# ------------------------------------------------------------------------------------------
# Iterative master with rollback, and the TLM delay line (cranemaster.cosimulate_iterative /
# cosimulate_tlm); 0-20 s window at 10 and 20 ms, 5 ms for the order (~15 s wall in all).

LARGE = 1e-2


@pytest.fixture(scope="module")
def large_step(fmus, reference):
    fmu_dir = fmus["mech"].parent
    out = {}
    for scheme, step in (("gauss-seidel", LARGE), ("iterative", LARGE), ("iterative", LARGE / 2),
                         ("iterative", 2 * LARGE), ("iterative-implicit", LARGE), ("iterative-implicit", 2 * LARGE),
                         ("tlm", LARGE), ("tlm", 2 * LARGE)):
        res, params, diverged, message, _wall = cs.cosim(fmu_dir, WINDOW, step, scheme)
        assert not diverged, f"{scheme} at {step * 1e3:g} ms: {message}"
        out[(scheme, step)] = (res, cs.metrics(res, params, reference, scheme, step))
    return out


def test_iterative_master_converges_and_beats_gauss_seidel_at_10_ms(large_step):
    gs = large_step[("gauss-seidel", LARGE)][1]
    for scheme in ("iterative", "iterative-implicit"):
        res, m = large_step[(scheme, LARGE)]
        # every step converged (interface force residual below 1e-5 of the force), in few sweeps
        assert res.unconverged == 0, f"{scheme}: {res.unconverged} steps did not converge"
        assert 1.0 <= res.iterations.mean() < 2.0 and res.iterations.max() <= 4, res.iterations
        # converged interface: both sides see the same force and velocity ramps, so the
        # interface work balances far better than with the zero-order hold
        assert m["energy_rel"] < 0.01 * gs["energy_rel"], (m["energy_rel"], gs["energy_rel"])
        assert m["angle_err_deg"] < 0.5 * gs["angle_err_deg"], (m, gs)
        assert abs(m["p3_peak_rel"]) < 0.5 * abs(gs["p3_peak_rel"]), (m, gs)
        assert abs(m["ja_peak_rel"]) < 0.5 * abs(gs["ja_peak_rel"]), (m, gs)


def test_iterative_master_is_second_order(large_step):
    # linear force and velocity over the step, iterated to consistency: a trapezoidal-like
    # coupling, so halving the step quarters the error (zero-order hold only halves it)
    e10 = large_step[("iterative", LARGE)][1]["angle_err_deg"]
    e5 = large_step[("iterative", LARGE / 2)][1]["angle_err_deg"]
    order = math.log(e10 / e5, 2)
    assert order > 1.7, f"order {order} (errors {e10}, {e5})"


def test_implicit_correction_converges_where_the_fixed_point_is_slow(large_step):
    # 20 ms: on the transport rest (lift-off) the plain fixed point needs up to 8 sweeps; the
    # linearly implicit (quasi-Newton) correction converges everywhere in at most 4
    res, m = large_step[("iterative-implicit", 2 * LARGE)]
    fixed, mf = large_step[("iterative", 2 * LARGE)]
    assert res.unconverged == 0 and res.iterations.max() <= 4, res.iterations.max()
    assert res.iterations.mean() < 1.5
    assert fixed.iterations.max() > res.iterations.max() and fixed.iterations.mean() > 1.15 * res.iterations.mean(), \
        (fixed.iterations.mean(), res.iterations.mean())
    # same converged coupling, same answer
    assert abs(m["angle_err_deg"] - mf["angle_err_deg"]) < 0.05 * mf["angle_err_deg"], (m, mf)
    # its slope estimate is negative (more force -> more velocity -> less drive force), |.| < 1
    assert -1.0 < res.slope < 0.0, res.slope


def test_best_coupling_at_10_ms_is_within_one_percent(large_step):
    _res, m = large_step[("iterative-implicit", LARGE)]
    assert m["angle_err_deg"] < 0.01 * m["angle_ref_max_deg"], m
    assert m["final_angle_rel"] < 0.01, m
    assert abs(m["p3_peak_rel"]) < 0.01, m
    assert abs(m["ja_peak_rel"]) < 0.01, m
    # in fact ten times better than that (second order at 10 ms)
    assert abs(m["p3_peak_rel"]) < 1e-3 and m["angle_err_deg"] < 1e-3 * m["angle_ref_max_deg"], m


def _line_energy(res, step):
    """Energy in flight in the TLM line at each communication point, T (a^2 + b^2) / (4 Zc)."""
    a, b = res["tlm.wave_to_mechanics"], res["tlm.wave_to_drive"]
    return step * (a * a + b * b) / (4.0 * res.impedance)


@pytest.mark.parametrize("step", [LARGE, 2 * LARGE])
def test_tlm_line_passes_energy_without_gain(large_step, step):
    res, m = large_step[("tlm", step)]
    w_d, w_m = m["w_drive"], m["w_mech"]
    e_line = _line_energy(res, step)
    # drive delivers, mechanics receives; the difference is what is travelling in the line
    assert w_d > 0 and w_m > 0
    assert abs((w_d - w_m) - (e_line[-1] - e_line[0])) < 1e-4 * w_d, (w_d, w_m, e_line[-1])
    assert w_m <= w_d + e_line[0] + 1e-6 * w_d, "the line created energy"
    # and what arrives is the work of the reference within 2 %
    assert abs(w_m - m["w_ref"]) < 0.02 * m["w_ref"], m


@pytest.mark.parametrize("step", [LARGE, 2 * LARGE])
def test_tlm_is_stable_at_large_steps(large_step, reference, step):
    res, m = large_step[("tlm", step)]
    t = res.time
    f = res["cylinder.force"]
    f_ref = reference.at("cylinder.force", t)
    err = np.abs(f - f_ref)
    # bounded and decaying: the lift-off transient error dies out, no growing oscillation
    late, early = err[t > 10.0].max(), err[t < 5.0].max()
    assert late < 0.05 * early and late < 2e-3 * np.abs(f_ref).max(), (early, late)
    assert err[t > 15.0].max() <= 1.5 * err[(t > 10.0) & (t <= 15.0)].max()
    # accuracy of the delay line at this step: boom angle within 0.2 deg, peaks within 3 %
    assert m["angle_err_deg"] < 0.2, m
    assert abs(m["p3_peak_rel"]) < 0.03 and abs(m["ja_peak_rel"]) < 0.03, m
