"""SSP 1.0 packages (dist/<System>.ssp, written by `cargo run --release --bin ssp`) loaded by
third-party SSP readers: fmpy.ssp (schema validation, read_ssd/read_ssv, simulate_ssp: a
fixed-step Jacobi master) and, where available, libcosim's SSP loader. Every parameter set is
bound at the component level only; choosing r4_minus10 changes geometry.r4 in both tools. Results are compared with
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
           "CraneLuffingSystem": ("CraneLuffingMechanics", "CraneLuffingDrive"),
           "SlewingCraneSystem": ("SlewingCraneMechanics", "SlewingCraneDrive"),
           "PileLuffingSystem": ("PileLuffingMechanics", "PileLuffingDrive")}
LUFFING = {("drive", "cylinder.force", "mechanics", "cylinder.force"),
           ("mechanics", "cylinder.velocity", "drive", "cylinder.velocity"),
           ("mechanics", "cylinder.position", "drive", "cylinder.position"),
           ("mechanics", "boom.angle", "drive", "boom.angle")}
CONNECTIONS = {"AugerLuffingSystem": LUFFING, "CraneLuffingSystem": LUFFING,
               "SlewingCraneSystem": {("drive", "motor.torque", "mechanics", "motor.torque"),
                                      ("mechanics", "motor.speed", "drive", "motor.speed")},
               "PileLuffingSystem": {("drive", f"{p}.force", "mechanics", f"{p}.force") for p in ("front", "rear")}
               | {("mechanics", f"{p}.{q}", "drive", f"{p}.{q}") for p in ("front", "rear") for q in ("velocity", "position")}}
SETS = {"AugerLuffingSystem": ["nominal", "r1_plus10", "r1_minus10", "r3_plus10", "r3_minus10", "r4_plus10", "r4_minus10"],
        "CraneLuffingSystem": ["nominal", "pendulum_2deg", "valve_closed_undamped"],
        "SlewingCraneSystem": ["rotary1", "rotary2", "rotary3"],
        "PileLuffingSystem": ["strategy2", "strategy1", "strategy3"]}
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
    return _booleans(read_ssv(str(ssp), resource=f"resources/{name}.ssv"))


def _booleans(ps):
    for p in ps.parameters:
        if p.type == "Boolean":
            p.value = p.value.strip().lower() in ("true", "1")
    return ps


def by_component(ps, prefix=None):
    """{component: {variable: value}}; prefix: the component of a component-level set."""
    out = {}
    for p in ps.parameters:
        comp, var = (prefix, p.name) if prefix else p.name.split(".", 1)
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
        assert con == CONNECTIONS[s], s
        # one level only: the nominal set bound at the components, nothing at the system level
        assert not ssd.system.parameterBindings
        bound = {c.name: [b.source for b in c.parameterBindings] for c in ssd.system.elements}
        nominal = by_component(parameter_set(ssps[s], SETS[s][0]))
        assert bound == {c: ([f"resources/{c}/{SETS[s][0]}.ssv"] if c in nominal else []) for c in ("mechanics", "drive")}, s
        names = zipfile.ZipFile(ssps[s]).namelist()
        whole = sorted(n for n in names if n.endswith(".ssv") and n.count("/") == 1)
        assert whole == sorted(f"resources/{n}.ssv" for n in SETS[s]), s
        # the SSP variants: one .ssd per other set, beside SystemStructure.ssd
        assert sorted(n for n in names if n.endswith(".ssd")) == sorted(["SystemStructure.ssd"] + [f"{n}.ssd" for n in SETS[s][1:]])
        for n in SETS[s]:
            per = {c: by_component(_booleans(read_ssv(str(ssps[s]), resource=f"resources/{c}/{n}.ssv")), prefix=c)[c]
                   for c in ("mechanics", "drive") if f"resources/{c}/{n}.ssv" in names}
            assert per == by_component(parameter_set(ssps[s], n)), (s, n)  # the same values, split by component
    names = sorted(n for n in zipfile.ZipFile(ssps["AugerLuffingSystem"]).namelist() if n.endswith(".ssv") and n.count("/") == 1)
    assert names == sorted(f"resources/{n}.ssv" for n in S003)
    r4m = by_component(parameter_set(ssps["AugerLuffingSystem"], "r4_minus10"))
    # the drive's stroke follows the geometry: by hand l(90°) − l(0) with C = (r1, −r4), P = r3(cos, sin),
    # plus the margin that gives 2.25 m with Table 1
    r1, r3 = 1.05, 3.7
    def to_vertical(r4):
        return math.hypot(r1, r3 + r4) - math.hypot(r3 - r1, r4)
    stroke = to_vertical(0.9 * 1.4) + (2.25 - to_vertical(1.4))
    assert r4m == {"mechanics": {"geometry.r4": pytest.approx(0.9 * 1.4, rel=1e-12)},
                   "drive": {"cylinder.stroke": pytest.approx(stroke, rel=1e-12)}}


def _hand_built(system, params, stop, step, scheme="jacobi", start="zero"):
    """cranemaster's N-FMU master on the pair; by default started as simulate_ssp starts."""
    mech, drive = SYSTEMS[system]
    m = cranemaster.Slave(str(fmu_path(mech)), "mechanics")
    d = cranemaster.Slave(str(fmu_path(drive)), "drive")
    try:
        return cranemaster.cosimulate_system({"mechanics": m, "drive": d}, stop, step, scheme=scheme,
                                             params=params, start=start)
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
        # every variant reaches vertical: its stroke follows its geometry (issue 14)
        assert th[-1] >= math.pi / 2, f"{name}: the boom never reached the vertical"
        t90[name] = t[-2] + (math.pi / 2 - th[-2]) / (th[-1] - th[-2]) * (t[-1] - t[-2])
    print("\n[seed 003 parameter sets] time to vertical: " + ", ".join(f"{n} {x:.2f} s" for n, x in t90.items()))
    print("[seed 003 SSP loads] peak cap pressure: " + ", ".join(f"{n} {p / 1e6:.3f} MPa" for n, p in peak.items()))
    # seed 003 Fig. 15: with r4 growing the time to vertical grows, the maximum cap pressure falls
    assert t90["r4_minus10"] < t90["nominal"] < t90["r4_plus10"]
    assert peak["r4_minus10"] > peak["nominal"] > peak["r4_plus10"]
    # Oracle: the monolithic reference (docs/seed003.md rows, checked against src/reference.rs by
    # `cargo test --test reference calibrated_versus_predicted`), within the coupling error of
    # Gauss-Seidel at 10 ms on the time to vertical (0.003 s, docs/coupling_study.md) + the table's
    # 0.005 s resolution + the stroke the table lets follow the geometry (rod-side volume): 0.05 s.
    # A 2 % change of the meter-in area moves these times by about 4.5 s.
    from test_seed003_scenario import seed003_table
    for name, row in (("nominal", "t_vertical"), ("r4_minus10", "r4.minus10.t_vertical"), ("r4_plus10", "r4.plus10.t_vertical")):
        ref = seed003_table(row)
        assert abs(t90[name] - ref) < 0.05, f"monolithic reference: {name} time to vertical {t90[name]:.3f} s vs {ref:.2f} s"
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


# ---------------------------------------------------------------------------------------------
# Seed 002 and seed 001 archives

RPM = math.pi / 30.0


def _gauss_seidel_reference(system, params, stop, step):
    """The recommended master (Gauss-Seidel, mechanics first, exchange at the start)."""
    return _hand_built(system, params, stop, step, scheme="gauss-seidel", start="exchange")


def test_seed002_ssp_loads_agree_with_the_hand_built_master(ssps):
    """Rotary 1 and 3 from their parameter sets, 0-2 s at the 2 ms step (setpoint: its start value
    0.5 rpm, not a connector). Against the hand-built Jacobi master to round-off, and against the
    recommended Gauss-Seidel master: rotary 1 within 1 % of the setpoint (docs/tools.md: Jacobi
    is fine for rotary 1 at 2 ms); rotary 3 (Kp = 25) more than 1 % apart, the reason docs/tools.md
    recommends Gauss-Seidel for rotary 2/3. Rotary 3 accelerates faster."""
    ssp = ssps["SlewingCraneSystem"]
    window, step = 2.0, 2e-3
    speed = {}
    for name in ("rotary1", "rotary3"):
        ps = parameter_set(ssp, name)
        params = by_component(ps)
        t0 = time.time()
        res = simulate_ssp(str(ssp), stop_time=window, step_size=step, parameter_set=ps)
        wall = time.time() - t0
        ref = _hand_built("SlewingCraneSystem", params, window, step)
        worst, where, n = _compare(res, ref)
        gs = _gauss_seidel_reference("SlewingCraneSystem", params, window, step)
        w = 0.5 * RPM
        k = min(n, len(gs.time) - 1)
        d_gs = float(np.max(np.abs(res["mechanics.slewing.speed"][:k] - gs["slewing.speed"][1:k + 1])) / w)
        print(f"\n[fmpy.ssp SlewingCraneSystem/{name}, Jacobi {step * 1e3:g} ms, 0-{window:g} s, {wall:.1f} s wall] "
              f"max relative difference to cranemaster {worst:.2e} ({where}); slewing speed vs Gauss-Seidel "
              f"{d_gs * 100:.3f} % of 0.5 rpm")
        assert worst < 1e-6, (name, where, worst)
        # Jacobi vs Gauss-Seidel: rotary 1 within 1 %; the stiff rotary 3 (Kp = 25) rings in the
        # torque under Jacobi (one extra step of delay in the speed loop): the documented reason
        # to prefer Gauss-Seidel, so it must show (no upper bound from our own run).
        if name == "rotary1":
            assert d_gs < 0.01, ("Jacobi vs Gauss-Seidel, rotary 1", d_gs)
        else:
            assert d_gs > 0.01, ("rotary 3: Jacobi no longer differs from Gauss-Seidel; update docs/tools.md", d_gs)
        assert params["drive"]["controller.kp"] == {"rotary1": 5.0, "rotary3": 25.0}[name]  # the set reached the drive
        speed[name] = res["mechanics.slewing.speed"]
        assert 2e6 < np.max(res["drive.loop.high_pressure"]) < 1.05 * 3e7  # capped by the 300 bar relief
    t = np.arange(len(speed["rotary1"])) * step + step
    k1 = int(np.searchsorted(t, 1.0))
    assert speed["rotary3"][k1] > speed["rotary1"][k1] > 0.0  # the stiffer controller accelerates faster
    assert speed["rotary1"][-1] > 0.75 * 0.5 * RPM


def test_seed001_ssp_loads_agree_with_the_hand_built_master(ssps):
    """Strategies 2 and 3 from their parameter sets, 0-2 s (the valves open at 1 s, half-way up
    their 2 s ramp at 2 s). simulate_ssp is a Jacobi master: a whole luffing needs 0.5 ms (docs/tools.md), so 0.5 ms.
    Against the hand-built Jacobi master to round-off, against the recommended Gauss-Seidel 5 ms
    master within 1 % of the holding force; strategy 2 moves the front pair only, 3 both."""
    ssp = ssps["PileLuffingSystem"]
    window, step = 2.0, 5e-4
    out = {}
    for name in ("strategy2", "strategy3"):
        ps = parameter_set(ssp, name)
        params = by_component(ps)
        assert params["drive"]["front.holding_force"] < -2.5e5  # computed by the mechanics' initialisation
        t0 = time.time()
        res = simulate_ssp(str(ssp), stop_time=window, step_size=step, parameter_set=ps)
        wall = time.time() - t0
        ref = _hand_built("PileLuffingSystem", params, window, step)
        worst, where, n = _compare(res, ref)
        gs = _gauss_seidel_reference("PileLuffingSystem", params, window, 5e-3)
        f_ssp = res["drive.front.force"][9::10]  # row k is the value at (k + 1) step
        f_gs = gs["front.force"][1:len(f_ssp) + 1]
        d_gs = float(np.max(np.abs(f_ssp - f_gs)) / abs(params["drive"]["front.holding_force"]))
        print(f"\n[fmpy.ssp PileLuffingSystem/{name}, Jacobi {step * 1e3:g} ms, 0-{window:g} s, {wall:.1f} s wall] "
              f"max relative difference to cranemaster {worst:.2e} ({where}); front force vs Gauss-Seidel 5 ms "
              f"{d_gs * 100:.3f} % of the holding force")
        assert worst < 1e-6, (name, where, worst)
        assert d_gs < 0.01
        out[name] = res
    s2, s3 = out["strategy2"], out["strategy3"]
    # smoothstep at half the ramp: opening 0.5 (the stop factor is 1 far from the stroke end)
    assert s2["drive.front.opening"][-1] == pytest.approx(0.5, abs=0.01) and np.max(s2["drive.rear.opening"]) == 0.0
    assert s3["drive.front.opening"][-1] == pytest.approx(0.5, abs=0.01) and s3["drive.rear.opening"][-1] == pytest.approx(0.5, abs=0.01)
    # retracting: both stroke positions fall in strategy 3, only the front in strategy 2
    assert s3["mechanics.rear.velocity"][-1] < -0.01 and abs(s2["mechanics.rear.velocity"][-1]) < 1e-3
    assert s2["mechanics.front.velocity"][-1] < -0.01


@pytest.mark.parametrize("system,step,window,names", [
    ("SlewingCraneSystem", 2e-3, 3.0, [("mechanics", "slewing.speed"), ("drive", "motor.torque")]),
    ("PileLuffingSystem", 5e-4, 3.0, [("mechanics", "mast.angle"), ("drive", "front.force"), ("drive", "rear.force")]),
    ("CraneLuffingSystem", 5e-4, 1.0, [("mechanics", "boom.angle"), ("mechanics", "rope.force"), ("drive", "cylinder.force")]),
])
def test_libcosim_ssp_loader_seed002_seed001_seed000(ssps, system, step, window, names):
    """libcosim's SSP loader on the seed-002, seed-001 and seed-000 archives, against cranemaster's
    Jacobi master with the bound set (rotary 1 = the table defaults; strategy 2 with the holding
    forces; libcosim applies it from the component-level binding of the .ssd, checked below). All to round-off
    (measured: seed 001 5e-13, seed 002 2e-12, seed 000 bit-equal). libcosim's step sizes are
    differences of integer-ns times (5e-4 to within a few ulp, summing to the exact time), ours a
    constant 5e-4 (summing to 1 - 5.5e-14 s after 1 s); seed 001 once differed by 5e-4 because its
    valve start latched one step late on the summed time (fixed in the drive; tests/seed001_models.rs)."""
    from libcosim_helpers import LibcosimRun
    run = LibcosimRun.from_ssp(ssps[system], step)
    assert sorted(run.idx) == ["drive", "mechanics"]
    for inst, n in names:
        run.watch(inst, n)
    run.run(window)
    bound = SETS[system][0]
    params = by_component(parameter_set(ssps[system], bound))
    mech, drive = SYSTEMS[system]
    m = cranemaster.Slave(str(fmu_path(mech)), "mechanics")
    d = cranemaster.Slave(str(fmu_path(drive)), "drive")
    try:
        ref = cranemaster.cosimulate_system({"mechanics": m, "drive": d}, window, step, scheme="jacobi", params=params)
    finally:
        m.free()
        d.free()
    n = int(round(window / step))
    worst = 0.0
    for inst, name in names:
        t, x = run.series(inst, name, n + 1)
        k = min(len(t), len(ref.time))
        assert k >= n and np.allclose(t[:k], ref.time[:k], atol=1e-9)
        e = float(np.max(np.abs(x[:k] - ref[name][:k])) / np.max(np.abs(ref[name])))
        worst = max(worst, e)
        print(f"\n[libcosim SSP loader {system}/{bound}, Jacobi {step * 1e3:g} ms, 0-{window:g} s] {name}: "
              f"max relative difference to cranemaster {e:.2e}")
    assert worst < 1e-6
    if system == "CraneLuffingSystem":
        # the holding force computed by the mechanics reached the drive through the component-level binding
        _, f = run.series("drive", "cylinder.force", n + 1)
        assert abs(f[0] / params["drive"]["cylinder.initial_force"] - 1) < 1e-3 and params["drive"]["cylinder.initial_force"] > 1e6
    elif system == "SlewingCraneSystem":
        _, om = run.series("mechanics", "slewing.speed", n + 1)
        assert om[-1] > 0.8 * 0.5 * RPM  # accelerating to the 0.5 rpm command
    else:
        # libcosim's loader reads only component-level bindings, not system-level ones; the .ssd
        # binds the set at the components (only there), so the drive starts from the set's holding forces (the mechanics' own values), not the table's values
        # rounded to 1 N: the pair whose rounding differs most proves the set was applied
        from fmpy import read_model_description
        mv = {v.name: v for v in read_model_description(str(fmu_path(drive))).modelVariables}
        gaps = []
        for pair in ("front", "rear"):
            start = float(mv[f"{pair}.holding_force"].start)
            _, f = run.series("drive", f"{pair}.force", n + 1)
            bound = params["drive"][f"{pair}.holding_force"]
            print(f"[libcosim SSP loader] drive {pair} force at the first sample {f[0]:.3f} N; bound set "
                  f"{bound:.3f} N; table start {start:.3f} N")
            assert abs(f[0] - bound) < 1e-6 * abs(f[0])
            gaps.append(abs(f[0] - start))
        assert max(gaps) > 0.1, "set and table agree to 0.1 N: this run cannot tell whether the set was applied"


# ---------------------------------------------------------------------------------------------
# Choosing a parameter set (issue 15): every set is bound at one level only, so the chosen one is
# the one applied. fmpy.ssp takes the whole-system set; libcosim loads the SSP variant .ssd that
# binds it (libcosim reads component-level bindings only, and the first one it finds).

R4 = 1.4  # seed 003 Table 1


def test_fmpy_applies_the_chosen_set_r4_minus10(ssps):
    """fmpy.ssp's own instantiation with parameter_set = resources/r4_minus10.ssv: the FMU's
    geometry.r4 reads 0.9 x 1.4 m; with the nominal set 1.4 m."""
    from fmpy import extract
    from fmpy.ssp.simulation import add_path, find_components, free_fmu, instantiate_fmu
    ssd = read_ssd(str(ssps["AugerLuffingSystem"]))
    add_path(ssd.system)
    unzipdir = extract(str(ssps["AugerLuffingSystem"]))
    got = {}
    for name in ("nominal", "r4_minus10"):
        comp = [c for c in find_components(ssd.system) if c.name == "mechanics"][0]
        instantiate_fmu(comp, unzipdir, 0.0, 1.0, parameter_set(ssps["AugerLuffingSystem"], name))
        try:
            got[name] = comp.fmu.getReal([comp.variables["geometry.r4"].valueReference])[0]
        finally:
            free_fmu(comp)
    print(f"\n[fmpy.ssp] geometry.r4: nominal {got['nominal']} m, r4_minus10 {got['r4_minus10']} m")
    assert got["nominal"] == R4 and got["r4_minus10"] == pytest.approx(0.9 * R4, rel=1e-15)


def test_libcosim_applies_the_chosen_set_r4_minus10(ssps, tmp_path):
    """libcosim on the variant r4_minus10.ssd of the extracted archive: geometry.r4 is 0.9 x 1.4 m
    from the first step on, and the boom rises faster than with SystemStructure.ssd (nominal)."""
    from libcosim_helpers import LibcosimRun
    with zipfile.ZipFile(ssps["AugerLuffingSystem"]) as z:
        z.extractall(tmp_path)
    out = {}
    for name, ssd in (("nominal", "SystemStructure.ssd"), ("r4_minus10", "r4_minus10.ssd")):
        run = LibcosimRun.from_ssp(tmp_path / ssd, STEP)
        run.watch("mechanics", "geometry.r4")
        run.watch("drive", "cylinder.cap_pressure")
        run.run(WINDOW)
        n = int(round(WINDOW / STEP))
        _, r4 = run.series("mechanics", "geometry.r4", n + 1)
        _, p = run.series("drive", "cylinder.cap_pressure", n + 1)
        out[name] = (float(r4[0]), float(r4[-1]), float(np.max(p)))
    print(f"\n[libcosim] geometry.r4 (first, last sample) and peak cap pressure: {out}")
    assert out["nominal"][:2] == (R4, R4)
    assert out["r4_minus10"][0] == out["r4_minus10"][1] == pytest.approx(0.9 * R4, rel=1e-15)
    assert out["r4_minus10"][2] > out["nominal"][2]  # seed 003: a shorter r4 needs more pressure
