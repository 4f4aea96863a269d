"""An independent co-simulation engine: libcosim (Open Simulation Platform, C++; its own FMI
importer, FMI Library), through libcosimpy, drives our FMUs. Same physics checks as the fmpy
runs; the numbers are compared with the fmpy reference runs of conftest (Gauss-Seidel, 1 ms) and
with the hand-built Jacobi master (libcosim's fixed-step algorithm is Jacobi).

If libcosimpy cannot be installed or loaded, every test here is skipped with the reason
(pytest -rs prints it) on a developer machine, and fails under CI=true (libcosim_helpers); nothing
passes silently."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import cranemaster
from libcosim_helpers import LibcosimRun, import_libcosim, use_libcosim_clock

STEP = 1e-3


def _t90(t, th, target=math.pi / 2):
    k = int(np.argmax(th >= target))
    assert th[k] >= target, "the boom never reached the vertical"
    return t[k - 1] + (target - th[k - 1]) / (th[k] - th[k - 1]) * (t[k] - t[k - 1])


@pytest.fixture(scope="module")
def seed003_libcosim():
    import_libcosim()
    run = LibcosimRun.from_fmus({"mechanics": cranemaster.fmu_path("AugerLuffingMechanics"),
                                 "drive": cranemaster.fmu_path("AugerLuffingDrive")}, STEP)
    for inst, n in [("mechanics", "boom.angle"), ("drive", "cylinder.cap_pressure"), ("drive", "cylinder.rod_pressure"),
                    ("drive", "valve.opening")]:
        run.watch(inst, n)
    t0 = time.time()
    run.run(300.0)
    wall = time.time() - t0
    n = 300_001
    out = {n_: run.series(i, n_, n) for i, n_ in run.watched}
    out["wall"] = wall
    out["connections"] = run.connections
    return out


def test_libcosim_wires_the_pair_by_name(seed003_libcosim):
    con = set(seed003_libcosim["connections"])
    assert con == {("drive", "mechanics", "cylinder.force"), ("mechanics", "drive", "cylinder.velocity"),
                   ("mechanics", "drive", "cylinder.position"), ("mechanics", "drive", "boom.angle")}


def test_libcosim_seed003_physics_and_agreement_with_fmpy(seed003_libcosim, nominal, startup):
    t, th = seed003_libcosim["boom.angle"]
    assert t[0] == 0.0 and abs(t[1] - STEP) < 1e-12 and t[-1] > 299.0
    _, p3 = seed003_libcosim["cylinder.cap_pressure"]
    _, p4 = seed003_libcosim["cylinder.rod_pressure"]
    _, op = seed003_libcosim["valve.opening"]
    # physics: the boom reaches 90 deg, the valve closes, the boom stays, the rod side holds it
    assert np.degrees(th.max()) >= 89.9
    assert op[-1] == 0.0
    last = t >= t[-1] - 20.0
    # (the Jacobi coupling at 1 ms leaves a slowly decaying 0.01 deg wobble; Gauss-Seidel < 0.01 deg)
    assert np.ptp(np.degrees(th[last])) < 0.05
    assert 1.5e6 < p4[-1] < 2.5e6
    t90 = _t90(t, th)
    # Oracle: the monolithic reference's latch time (docs/seed003.md, checked against
    # src/reference.rs), within the coupling error of Jacobi at 1 ms on the time to vertical
    # (docs/coupling_study.md) + the table's 0.005 s resolution: 0.05 s. (A 2 % change of the
    # meter-in area moves it by about 4.6 s.)
    from test_seed003_scenario import seed003_table
    assert abs(t90 - seed003_table("t_vertical")) < 0.05, f"monolithic reference: time to vertical {t90:.3f} s"
    # against the fmpy reference (Gauss-Seidel, 1 ms): time to vertical and peak cap pressure
    t90_ref = _t90(nominal.t, nominal["boom.angle"])
    peak_ref = max(nominal["cylinder.cap_pressure"].max(), startup["cylinder.cap_pressure"].max())
    peak = p3.max()
    d_t90, d_peak, d_rod = t90 / t90_ref - 1, peak / peak_ref - 1, p4[-1] / nominal["cylinder.rod_pressure"][-1] - 1
    print(f"\n[libcosim, seed 003, fixed step (Jacobi) {STEP * 1e3:g} ms, {seed003_libcosim['wall']:.1f} s wall for 300 s]\n"
          f"  time to vertical {t90:.4f} s vs fmpy GS {t90_ref:.4f} s ({d_t90 * 100:+.4f} %)\n"
          f"  peak cap pressure {peak / 1e6:.4f} MPa vs {peak_ref / 1e6:.4f} MPa ({d_peak * 100:+.4f} %)\n"
          f"  rod pressure at 300 s {p4[-1] / 1e6:.4f} MPa vs {nominal['cylinder.rod_pressure'][-1] / 1e6:.4f} MPa ({d_rod * 100:+.4f} %)")
    assert abs(d_t90) < 0.01
    assert abs(d_peak) < 0.01
    # the holding pressure after closing is sensitive to the coupling scheme (Jacobi vs Gauss-Seidel:
    # about 1 %); it is checked against the physics (about 2 MPa) above, and printed


def test_libcosim_equals_the_hand_built_jacobi_master(seed003_libcosim):
    """Same scheme, same step: libcosim and cranemaster's Jacobi agree to round-off (first 5 s)."""
    m = cranemaster.Slave(cranemaster.fmu_path("AugerLuffingMechanics"), "mechanics")
    d = cranemaster.Slave(cranemaster.fmu_path("AugerLuffingDrive"), "drive")
    try:
        r = cranemaster.cosimulate(m, d, 5.0, STEP, scheme="jacobi")
    finally:
        m.free()
        d.free()
    n = len(r.time)
    for name in ("boom.angle", "cylinder.cap_pressure", "cylinder.rod_pressure"):
        t, x = seed003_libcosim[name]
        assert np.allclose(t[:n], r.time, atol=1e-9)
        err = np.max(np.abs(x[:n] - r[name])) / np.max(np.abs(r[name]))
        print(f"\n[libcosim vs cranemaster jacobi, 0-5 s] {name}: max relative difference {err:.2e}")
        assert err < 1e-6, name


def test_libcosim_seed000_pendulum_with_the_pi_holding_the_boom():
    """Seed 000 in libcosim: payload released at 2 deg, built-in PI holds the boom; the initial
    holding force is handed from the mechanics' calculated parameter (as cranemaster does).
    libcosim's fixed-step algorithm is Jacobi; seed 000 under Jacobi is within 1 % up to 2 ms
    (docs/tools.md); 0.5 ms keeps the comparison with cranemaster's Jacobi tight."""
    import_libcosim()
    mech_fmu, drive_fmu = cranemaster.fmu_path("CraneLuffingMechanics"), cranemaster.fmu_path("CraneLuffingDrive")
    swing = {"payload.initial_swing_angle": math.radians(2.0)}
    stop = 6.5
    step = 5e-4
    m = cranemaster.Slave(mech_fmu, "mechanics")
    d = cranemaster.Slave(drive_fmu, "drive")
    try:
        ref = cranemaster.cosimulate(m, d, stop, step, scheme="jacobi", mech_params=swing, record_every=0.01)
        f0 = m.get(["cylinder.initial_force"])["cylinder.initial_force"]
    finally:
        m.free()
        d.free()
    run = LibcosimRun.from_fmus({"mechanics": mech_fmu, "drive": drive_fmu}, step)
    run.initial("mechanics", "payload.initial_swing_angle", math.radians(2.0))
    run.initial("drive", "cylinder.initial_force", f0)
    for n in ("payload.swing_angle", "rope.force", "boom.angle"):
        run.watch("mechanics", n)
    run.run(stop)
    n_all = int(round(stop / step)) + 1
    out = {}
    for name in ("payload.swing_angle", "rope.force", "boom.angle"):
        t, x = run.series("mechanics", name, n_all)
        k = np.searchsorted(t, ref.time - 1e-9)
        ok = k < len(t)
        out[name] = (x[k[ok]], ref[name][ok])
    sw, sw_ref = out["payload.swing_angle"]
    assert np.max(np.abs(sw_ref)) > math.radians(1.9)  # it really swings
    e_sw = np.max(np.abs(sw - sw_ref)) / np.max(np.abs(sw_ref))
    rf, rf_ref = out["rope.force"]
    e_rf = np.max(np.abs(rf - rf_ref)) / np.ptp(rf_ref)
    th, th_ref = out["boom.angle"]
    print(f"\n[libcosim, seed 000 pendulum, Jacobi 0.5 ms, 0-{stop:g} s] swing angle max diff {e_sw:.2e} of its amplitude, "
          f"rope force max diff {e_rf:.2e} of its range, boom angle max diff {np.degrees(np.max(np.abs(th - th_ref))):.2e} deg")
    assert e_sw < 0.01 and e_rf < 0.01
    assert np.max(np.abs(th - math.radians(10.0))) < math.radians(0.01)  # the PI held the boom


def _jacobi_pair(mech, drive, stop, step, params=None):
    m = cranemaster.Slave(cranemaster.fmu_path(mech), "mechanics")
    d = cranemaster.Slave(cranemaster.fmu_path(drive), "drive")
    try:
        return cranemaster.cosimulate_system({"mechanics": m, "drive": d}, stop, step, scheme="jacobi", params=params)
    finally:
        m.free()
        d.free()


def _gs_pair(mech, drive, stop, step, params=None, inputs_at=None):
    m = cranemaster.Slave(cranemaster.fmu_path(mech), "mechanics")
    d = cranemaster.Slave(cranemaster.fmu_path(drive), "drive")
    try:
        return cranemaster.cosimulate(m, d, stop, step, scheme="gauss-seidel", drive_params=(params or {}).get("drive"),
                                      inputs_at=inputs_at)
    finally:
        m.free()
        d.free()


def _libcosim_pair(mech, drive, step, stop, watch, initial=()):
    import_libcosim()
    run = LibcosimRun.from_fmus({"mechanics": cranemaster.fmu_path(mech), "drive": cranemaster.fmu_path(drive)}, step)
    for inst, name, value in initial:
        run.initial(inst, name, value)
    for inst, name in watch:
        run.watch(inst, name)
    t0 = time.time()
    run.run(stop)
    wall = time.time() - t0
    n = int(round(stop / step)) + 1
    return run, {name: run.series(inst, name, n) for inst, name in watch}, wall


def _max_rel(t, x, ref_t, ref_x, scale):
    k = min(len(t), len(ref_t))
    assert np.allclose(t[:k], ref_t[:k], atol=1e-9)
    return float(np.max(np.abs(x[:k] - ref_x[:k])) / scale)


def test_libcosim_seed002_slewing_rotary1():
    """Seed 002 in libcosim (Jacobi, the drive's 2 ms step), constant command 0.5 rpm (the seed's
    0-10 s phase): the speed rises to the command (95 % after 3.5-5.5 s, as the fmpy runs) with
    torque and speed in the loop-continuity balance; equal to cranemaster's Jacobi to round-off and
    within 1 % of 0.5 rpm of the recommended Gauss-Seidel master."""
    mech, drive = "SlewingCraneMechanics", "SlewingCraneDrive"
    step, stop = 2e-3, 8.0
    watch = [("mechanics", "slewing.speed"), ("mechanics", "motor.speed"), ("drive", "motor.torque"), ("drive", "pump.flow"),
             ("drive", "motor.flow"), ("drive", "relief.flow"), ("drive", "loop.high_pressure")]
    run, s, wall = _libcosim_pair(mech, drive, step, stop, watch)
    assert set(run.connections) == {("drive", "mechanics", "motor.torque"), ("mechanics", "drive", "motor.speed")}
    w = 0.5 * math.pi / 30.0
    t, om = s["slewing.speed"]
    rise = float(t[np.argmax(om >= 0.95 * w)])
    assert om.max() >= 0.95 * w and 3.5 < rise < 5.5
    # steady slewing at the end: pump flow = motor flow (Ch p' -> 0), no relief flow, motor speed = i x slewing speed
    _, qp = s["pump.flow"]
    _, qm = s["motor.flow"]
    _, qr = s["relief.flow"]
    assert abs(qp[-1] - qm[-1]) < 0.01 * qm[-1] and np.max(np.abs(qr)) < 1e-9
    _, n2 = s["motor.speed"]
    assert np.allclose(n2, 3500.0 * om, rtol=1e-12)
    jac = _jacobi_pair(mech, drive, 3.0, step)
    e_j = max(_max_rel(*s[n], jac.time, jac[n], np.max(np.abs(jac[n]))) for n in ("slewing.speed", "motor.torque", "loop.high_pressure"))
    gs = _gs_pair(mech, drive, stop, step)
    e_gs = _max_rel(t, om, gs.time, gs["slewing.speed"], w)
    print(f"\n[libcosim, seed 002 rotary 1, Jacobi {step * 1e3:g} ms, 0-{stop:g} s, {wall:.1f} s wall] 95 % of 0.5 rpm at {rise:.3f} s; "
          f"vs cranemaster Jacobi (0-3 s) max rel. difference {e_j:.2e}; slewing speed vs fmpy Gauss-Seidel {e_gs * 100:.3f} % of 0.5 rpm")
    assert e_j < 1e-6
    assert e_gs < 0.01


def test_libcosim_seed001_luffing_start_strategy2():
    """Seed 001 in libcosim: the default strategy 2 (front pair first), 0-3 s (the valve opens at
    1 s over the 2 s ramp). Jacobi at 0.5 ms, the step a whole luffing needs (at 1 ms it diverges
    after about 87 s, docs/tools.md). The drive gets the mechanics' holding forces as initial values (as cranemaster
    copies them). The mast holds its posture for the first second, then the front pair retracts at
    the ramped speed; equal to cranemaster's Jacobi to round-off, within 1 % of the holding force of
    the recommended Gauss-Seidel 5 ms master."""
    mech, drive = "PileLuffingMechanics", "PileLuffingDrive"
    step, stop = 5e-4, 3.0
    m = cranemaster.Slave(cranemaster.fmu_path(mech), "mechanics")
    try:
        m.fmu.setupExperiment(startTime=0.0)
        m.fmu.enterInitializationMode()
        hold = m.get(["front.holding_force", "rear.holding_force"])
        m.fmu.exitInitializationMode()
    finally:
        m.free()
    watch = [("drive", "front.force"), ("drive", "rear.force"), ("mechanics", "front.velocity"), ("mechanics", "rear.velocity"),
             ("mechanics", "mast.angle"), ("drive", "front.opening"), ("drive", "rear.opening")]
    run, s, wall = _libcosim_pair(mech, drive, step, stop, watch, [("drive", k, v) for k, v in hold.items()])
    t, f1 = s["front.force"]
    _, op1 = s["front.opening"]
    _, op2 = s["rear.opening"]
    _, v1 = s["front.velocity"]
    _, v2 = s["rear.velocity"]
    h1 = hold["front.holding_force"]
    before = t < 1.0
    assert np.max(np.abs(f1[before] - h1)) < 0.01 * abs(h1)  # the posture is held before the valve opens
    assert op1[-1] > 0.99 and np.max(op2) == 0.0
    assert -0.0468 * 1.05 < v1[-1] < -0.0468 * 0.9 and np.max(np.abs(v2)) < 1e-3  # front retracts at ~v1
    jac = _jacobi_pair(mech, drive, stop, step, params={"drive": {}})
    ej = {n: _max_rel(*s[n], jac.time, jac[n], np.max(np.abs(jac[n]))) for n in ("front.force", "rear.force", "mast.angle")}
    ta, fa = s["front.force"]
    k0 = int(np.searchsorted(jac.time, 1.0))
    e_before = float(np.max(np.abs(fa[:k0] - jac["front.force"][:k0])) / abs(h1))
    e_j = max(ej.values())
    gs = _gs_pair(mech, drive, stop, 5e-3)
    k = np.arange(0, len(t), 10)
    e_gs = _max_rel(t[k], f1[k], gs.time, gs["front.force"], abs(h1))
    print(f"\n[libcosim, seed 001 strategy 2, Jacobi {step * 1e3:g} ms, 0-{stop:g} s, {wall:.1f} s wall] front velocity at 3 s "
          f"{v1[-1] * 1e3:.2f} mm/s; vs cranemaster Jacobi max rel. difference {e_before:.1e} before the valve opens, {e_j:.2e} after; front force vs fmpy Gauss-Seidel 5 ms "
          f"{e_gs * 100:.3f} % of the holding force")
    # Identical while the valves are shut; afterwards the drive's right-hand side depends on time
    # (valve ramp) and the step sizes differ in the last bits (a constant 5e-4 here, differences of
    # integer-ns times in libcosim), so the two agree to round-off only (measured 5e-13). Before the
    # drive latched its start with a tolerance, the summed time 1 - 5.5e-14 s missed the 1 s start
    # here and the valve opened one step later than in libcosim: 5e-4 of the mast angle by 3 s.
    assert e_before < 1e-12
    assert e_j < 1e-6
    # proof that the time arithmetic is the only difference: cranemaster given libcosim's clock
    # is bit-equal to libcosim
    m, d = cranemaster.Slave(cranemaster.fmu_path(mech), "mechanics"), cranemaster.Slave(cranemaster.fmu_path(drive), "drive")
    try:
        use_libcosim_clock(m, step)
        use_libcosim_clock(d, step)
        jns = cranemaster.cosimulate_system({"mechanics": m, "drive": d}, stop, step, scheme="jacobi", params={"drive": {}})
    finally:
        m.free()
        d.free()
    for n in ("front.force", "rear.force", "mast.angle", "front.velocity"):
        ta, xa = s[n]
        assert np.array_equal(xa, jns[n][:len(xa)]), n
    assert e_gs < 0.01
