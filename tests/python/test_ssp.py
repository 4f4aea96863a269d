"""SSP 1.0 packages (dist/<System>.ssp, written by `cargo run --release --bin ssp`) loaded by
third-party SSP readers: fmpy.ssp (schema validation, read_ssd/read_ssv, simulate_ssp: a
fixed-step Jacobi master) and, where available, libcosim's SSP loader. Results are compared with
the hand-built master cranemaster.cosimulate_system (Jacobi, same step, started the way
simulate_ssp starts: connectors at 0), and the seed-003 geometry variants show the seed's trend."""

from __future__ import annotations

import math
import subprocess
import time
import zipfile

import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssd, read_ssv
from fmpy.ssp.simulation import simulate_ssp

import cranemaster
from conftest import ROOT, fmu_path

SYSTEMS = {"AugerLuffingSystem": ("AugerLuffingMechanics", "AugerLuffingDrive"),
           "CraneLuffingSystem": ("CraneLuffingMechanics", "CraneLuffingDrive")}
S003 = ["nominal", "r1_plus10", "r1_minus10", "r3_plus10", "r3_minus10", "r4_plus10", "r4_minus10"]


def ssp_path(name):
    return ROOT / "dist" / (name + ".ssp")


@pytest.fixture(scope="module", autouse=True)
def ssps(fmus):
    newest = max([fmu_path(n).stat().st_mtime for pair in SYSTEMS.values() for n in pair]
                 + [(ROOT / "src" / "ssp.rs").stat().st_mtime])
    if any(not ssp_path(s).exists() or ssp_path(s).stat().st_mtime < newest for s in SYSTEMS):
        r = subprocess.run(["cargo", "run", "--release", "--bin", "ssp"], cwd=ROOT, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
    return {s: ssp_path(s) for s in SYSTEMS}


def parameter_set(ssp, name):
    """A parameter set of the archive, with Boolean literals converted: fmpy.ssp's set_value
    turns any string into True ("TODO: convert literals" in fmpy), so "false" must become False."""
    ps = read_ssv(str(ssp), resource=f"resources/{name}.ssv")
    for p in ps.parameters:
        if p.type == "Boolean":
            p.value = p.value.strip().lower() in ("true", "1")
    return ps


def by_component(ps):
    out = {}
    for p in ps.parameters:
        comp, var = p.name.split(".", 1)
        v = p.value if p.type == "Boolean" else (int(p.value) if p.type == "Integer" else float(p.value))
        out.setdefault(comp, {})[var] = v
    return out


def test_archives_validate_and_carry_our_fmus(ssps):
    for s, (mech, drive) in SYSTEMS.items():
        ssd = read_ssd(str(ssps[s]))  # validates against the SSP 1.0 schema
        assert ssd.version == "1.0" and ssd.name == s
        comps = {c.name: c.source for c in ssd.system.elements}
        assert comps == {"mechanics": f"resources/{mech}.fmu", "drive": f"resources/{drive}.fmu"}
        with zipfile.ZipFile(ssps[s]) as z:
            for n in (mech, drive):
                assert z.read(f"resources/{n}.fmu") == fmu_path(n).read_bytes(), f"{s}: stale resources/{n}.fmu"
        con = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
        assert con == {("drive", "cylinder.force", "mechanics", "cylinder.force"),
                       ("mechanics", "cylinder.velocity", "drive", "cylinder.velocity"),
                       ("mechanics", "cylinder.position", "drive", "cylinder.position"),
                       ("mechanics", "boom.angle", "drive", "boom.angle")}
        assert [b.source for b in ssd.system.parameterBindings] == ["resources/nominal.ssv"]
    names = sorted(n for n in zipfile.ZipFile(ssps["AugerLuffingSystem"]).namelist() if n.endswith(".ssv"))
    assert names == sorted(f"resources/{n}.ssv" for n in S003)
    r4m = by_component(parameter_set(ssps["AugerLuffingSystem"], "r4_minus10"))
    assert r4m == {"mechanics": {"geometry.r4": pytest.approx(0.9 * 1.4, rel=1e-12)}}


def _hand_built(system, params, stop, step):
    mech, drive = SYSTEMS[system]
    m = cranemaster.Slave(str(fmu_path(mech)), "mechanics")
    d = cranemaster.Slave(str(fmu_path(drive)), "drive")
    try:
        return cranemaster.cosimulate_system({"mechanics": m, "drive": d}, stop, step, scheme="jacobi",
                                             params=params, start="zero")
    finally:
        m.free()
        d.free()


def _compare(ssp_res, ref, skip=()):
    """Max relative difference over every recorded connector (relative to its max |value|).
    simulate_ssp labels the values after a step with the step's start time: row k = ref k+1."""
    n = min(len(ssp_res), len(ref.time) - 1)
    assert np.allclose(ssp_res["time"][:n] + (ref.time[1] - ref.time[0]), ref.time[1:n + 1], atol=1e-9)
    worst, where, compared = 0.0, "all equal", 0
    for col in ssp_res.dtype.names[1:]:
        comp, var = col.split(".", 1)
        key = f"{comp}.{var}"
        if key not in ref.data or var in skip:
            continue  # inputs are recorded by simulate_ssp, outputs by both
        a, b = np.asarray(ssp_res[col][:n], dtype=float), ref[key][1:n + 1]
        scale = max(np.max(np.abs(b)), 1e-300)
        e = float(np.max(np.abs(a - b)) / scale)
        compared += 1
        if e > worst:
            worst, where = e, key
    assert compared >= 20, f"only {compared} connectors compared"
    return worst, f"{where}; {compared} outputs compared", n


WINDOW, STEP = 2.0, 1e-3  # the whole-run peak cap pressure (lift-off, 0.69 s) lies in the window


@pytest.fixture(scope="module")
def seed003_loads(ssps):
    out = {}
    for name in ("nominal", "r4_minus10", "r4_plus10"):
        ps = parameter_set(ssps["AugerLuffingSystem"], name)
        t0 = time.time()
        res = simulate_ssp(str(ssps["AugerLuffingSystem"]), stop_time=WINDOW, step_size=STEP, parameter_set=ps)
        t1 = time.time()
        ref = _hand_built("AugerLuffingSystem", by_component(ps), WINDOW, STEP)
        out[name] = (res, ref, t1 - t0)
    return out


def test_seed003_ssp_loads_agree_with_the_hand_built_master(seed003_loads):
    for name, (res, ref, wall) in seed003_loads.items():
        worst, where, n = _compare(res, ref)
        print(f"\n[fmpy.ssp AugerLuffingSystem/{name}, Jacobi {STEP * 1e3:g} ms, 0-{WINDOW:g} s, {wall:.1f} s wall] "
              f"{len(res.dtype.names) - 1} connectors x {n} steps: max relative difference to cranemaster {worst:.2e} ({where})")
        assert n >= int(WINDOW / STEP) - 1
        assert worst < 1e-6, (name, where, worst)
        assert np.max(res["drive.cylinder.cap_pressure"]) > 10e6  # the boom really lifted off


def test_seed003_r4_variant_trend(seed003_loads, ssps):
    """Seed 003: a shorter r4 (A-B) luffs faster and with a higher cap pressure. Peak pressure from
    the SSP loads; the time to vertical from full 300 s runs of the same parameter sets with the
    hand-built Gauss-Seidel master at 10 ms (within 0.08 % of 1 ms, docs/coupling_study.md)."""
    peak = {n: float(np.max(r[0]["drive.cylinder.cap_pressure"])) for n, r in seed003_loads.items()}
    t90 = {}
    # r1 +10 % and r4 +10 % need 2.33 m and 2.28 m of stroke to vertical, more than the assumed
    # 2.25 m cylinder stroke: those booms stop at the end stop short of 90 deg (a limit of the
    # stroke assumption, not of the SSP); r4 +10 % is checked to be slower and to stop there
    final = {}
    for name in ("nominal", "r4_minus10", "r4_plus10"):
        params = by_component(parameter_set(ssps["AugerLuffingSystem"], name))
        m = cranemaster.Slave(str(fmu_path("AugerLuffingMechanics")), "mechanics")
        d = cranemaster.Slave(str(fmu_path("AugerLuffingDrive")), "drive")
        try:
            r = cranemaster.cosimulate_system({"mechanics": m, "drive": d}, 260.0, 1e-2, scheme="gauss-seidel",
                                              params=params, stop_when=lambda row: row["boom.angle"] >= math.pi / 2)
        finally:
            m.free()
            d.free()
        th, t = r["boom.angle"], r.time
        final[name] = (t, th)
        if name == "r4_plus10":
            continue
        assert th[-1] >= math.pi / 2, f"{name}: the boom never reached the vertical"
        t90[name] = t[-2] + (math.pi / 2 - th[-2]) / (th[-1] - th[-2]) * (t[-1] - t[-2])
    print("\n[seed 003 parameter sets] time to vertical: " + ", ".join(f"{n} {x:.2f} s" for n, x in t90.items()))
    print("[seed 003 SSP loads] peak cap pressure: " + ", ".join(f"{n} {p / 1e6:.3f} MPa" for n, p in peak.items()))
    t, th = final["r4_plus10"]
    k = int(np.searchsorted(t, t90["nominal"]))
    print(f"[seed 003 r4_plus10] {math.degrees(th[k]):.2f} deg when nominal reaches 90 deg; stops at {math.degrees(th[-1]):.2f} deg (stroke end)")
    assert t90["r4_minus10"] < t90["nominal"]
    assert th[k] < math.pi / 2 and th[-1] < math.pi / 2 and t[-1] >= 259.9
    assert peak["r4_minus10"] > peak["nominal"] > peak["r4_plus10"]
    assert all(200.0 < x < 260.0 for x in t90.values())
    assert t90["nominal"] / t90["r4_minus10"] - 1 > 0.01  # a real difference, not round-off


def test_seed000_ssp_load_agrees_with_the_hand_built_master(ssps):
    ssp = ssps["CraneLuffingSystem"]
    window, step = 1.0, 5e-4  # Jacobi needs <= 0.5 ms for seed 000
    for name in ("nominal", "valve_closed_undamped"):
        ps = parameter_set(ssp, name)
        params = by_component(ps)
        assert params["drive"]["cylinder.initial_force"] > 1e6  # computed by the mechanics' initialisation
        t0 = time.time()
        res = simulate_ssp(str(ssp), stop_time=window, step_size=step, parameter_set=ps)
        wall = time.time() - t0
        ref = _hand_built("CraneLuffingSystem", params, window, step)
        worst, where, n = _compare(res, ref)
        print(f"\n[fmpy.ssp CraneLuffingSystem/{name}, Jacobi {step * 1e3:g} ms, 0-{window:g} s, {wall:.1f} s wall] "
              f"max relative difference to cranemaster {worst:.2e} ({where})")
        assert worst < 1e-6, (name, where, worst)
        if name == "valve_closed_undamped":
            # controller.enabled = false reached the drive (Boolean parameter through the .ssv)
            assert np.max(np.abs(res["drive.controller.command"])) == 0.0
            assert np.max(np.abs(res["drive.valve.flow_a"])) == 0.0
        else:
            assert np.max(np.abs(res["drive.controller.command"])) > 0.0  # the PI works


def test_libcosim_ssp_loader(ssps):
    """libcosim's own SSP loader on the seed-003 archive (nominal set bound in the .ssd)."""
    from libcosim_helpers import LibcosimRun
    run = LibcosimRun.from_ssp(ssps["AugerLuffingSystem"], STEP)
    assert sorted(run.idx) == ["drive", "mechanics"]
    run.watch("mechanics", "boom.angle")
    run.watch("drive", "cylinder.cap_pressure")
    run.run(WINDOW)
    m = cranemaster.Slave(str(fmu_path("AugerLuffingMechanics")), "mechanics")
    d = cranemaster.Slave(str(fmu_path("AugerLuffingDrive")), "drive")
    try:
        ref = cranemaster.cosimulate(m, d, WINDOW, STEP, scheme="jacobi")
    finally:
        m.free()
        d.free()
    n = int(round(WINDOW / STEP))
    for inst, name in (("mechanics", "boom.angle"), ("drive", "cylinder.cap_pressure")):
        t, x = run.series(inst, name, n + 1)
        k = min(len(t), len(ref.time))
        assert np.allclose(t[:k], ref.time[:k], atol=1e-9)
        e = np.max(np.abs(x[:k] - ref[name][:k])) / np.max(np.abs(ref[name]))
        print(f"\n[libcosim SSP loader AugerLuffingSystem, Jacobi 1 ms, 0-{WINDOW:g} s] {name}: max relative difference to cranemaster {e:.2e}")
        assert e < 1e-6
