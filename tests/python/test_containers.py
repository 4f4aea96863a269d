"""One-FMU containers of each pair (dist/<System>Container.fmu, scripts/containers.py with FMU
Manipulation Toolbox's fmucontainer): fmpy validates each container and simulates it, and its
outputs equal cranemaster's Gauss-Seidel run (mechanics first, same step, the same nominal
parameter set) up to round-off. What a container keeps and loses is checked too: the coupling
ports and the other outputs are there, the TLM wave ports are not linked, units are gone."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import cranemaster
from conftest import ROOT, fmu_path

sys.path.insert(0, str(ROOT / "scripts"))
from containers import SYSTEMS  # noqa: E402

WINDOW = {"AugerLuffingSystem": 2.0, "CraneLuffingSystem": 1.0, "SlewingCraneSystem": 2.0, "PileLuffingSystem": 3.0}


def container_path(system):
    return ROOT / "dist" / f"{system}Container.fmu"


@pytest.fixture(scope="module")
def containers(fmus):
    try:
        import fmu_manipulation_toolbox  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            pytest.fail("CI must build the containers: pip install fmu-manipulation-toolbox (requirements.txt)")
        pytest.skip("fmu-manipulation-toolbox is not installed (pip install -r requirements.txt)")
    sources = [fmu_path(n) for s in SYSTEMS.values() for n in s[:2]] + [ROOT / "scripts" / "containers.py", ROOT / "src" / "ssp.rs"]
    newest = max(p.stat().st_mtime for p in sources)
    ssps = [ROOT / "dist" / f"{s}.ssp" for s in SYSTEMS]
    if any(not p.exists() or p.stat().st_mtime < newest for p in ssps):
        r = subprocess.run(["cargo", "run", "--release", "--bin", "ssp"], cwd=ROOT, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
    if any(not container_path(s).exists() or container_path(s).stat().st_mtime < newest for s in SYSTEMS):
        r = subprocess.run([sys.executable, str(ROOT / "scripts" / "containers.py")], cwd=ROOT, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        print("\n" + r.stdout)
    return {s: container_path(s) for s in SYSTEMS}


def _nominal_params(system):
    from fmpy.ssp.ssd import read_ssv
    ps = read_ssv(str(ROOT / "dist" / f"{system}.ssp"), resource=f"resources/{SYSTEMS[system][3]}.ssv")
    out = {}
    for p in ps.parameters:
        comp, var = p.name.split(".", 1)
        v = (str(p.value).strip().lower() in ("true", "1")) if p.type == "Boolean" else (int(p.value) if p.type == "Integer" else float(p.value))
        out.setdefault(comp, {})[var] = v
    return out


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_container_validates_keeps_the_ports_and_equals_cranemaster_gauss_seidel(containers, system, tmp_path):
    mech, drive, step, _ = SYSTEMS[system]
    path = containers[system]
    problems = validate_fmu(str(path))
    assert not problems, problems
    md = read_model_description(str(path))
    assert md.coSimulation is not None
    outs = {v.name for v in md.modelVariables if v.causality == "output"}
    pair_outs = {v.name for n in (mech, drive) for v in read_model_description(str(fmu_path(n))).modelVariables
                 if v.causality == "output"}
    assert outs == {n for n in pair_outs if not n.startswith("tlm.")}, "every output but the TLM waves is kept"
    assert not any(v.unit or (v.declaredType and v.declaredType.unit) for v in md.modelVariables if v.causality == "output"), \
        "this fmucontainer version keeps units: update docs/tools.md"
    assert not md.coSimulation.canGetAndSetFMUstate, "this fmucontainer version keeps FMU state: update docs/tools.md"
    with zipfile.ZipFile(path) as z:
        platforms = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2})
        embedded = [n for n in z.namelist() if n.endswith(".fmu") or "/binaries/" in n]
    assert {"linux64", "win64"} <= set(platforms), platforms
    assert any("win64" in n for n in embedded) and any("linux64" in n for n in embedded), "embedded FMUs keep both binaries"

    window = WINDOW[system]
    # each container in its own process: every container library of fmucontainer 2.0 has the
    # SONAME container.so, so a second container loaded into the same process gets the first
    # one's code and state (glibc reuses a loaded SONAME) and crashes
    npy = tmp_path / "container.npy"
    code = ("import numpy, sys; from fmpy import simulate_fmu; "
            f"r = simulate_fmu({str(path)!r}, stop_time={window!r}, step_size={step!r}, output_interval={step!r}, "
            f"output={sorted(outs)!r}); numpy.save({str(npy)!r}, r)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-3000:]
    res = np.load(npy)
    params = _nominal_params(system)
    m = cranemaster.Slave(str(fmu_path(mech)), "mechanics")
    d = cranemaster.Slave(str(fmu_path(drive)), "drive")
    try:
        ref = cranemaster.cosimulate_system({"mechanics": m, "drive": d}, window, step, scheme="gauss-seidel",
                                            params=params, start="exchange")
    finally:
        m.free()
        d.free()
    n = min(len(res), len(ref.time))
    assert n >= int(round(window / step)), (len(res), len(ref.time))
    assert np.allclose(res["time"][:n], ref.time[:n], atol=1e-9)
    worst, where = 0.0, "all equal"
    reals = sorted(v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real")
    for name in reals:
        a, b = np.asarray(res[name][1:n], dtype=float), np.asarray(ref[name][1:n], dtype=float)
        scale = max(float(np.max(np.abs(b))), 1e-300)
        e = float(np.max(np.abs(a - b))) / scale
        if e > worst:
            worst, where = e, name
    print(f"\n[container {system}, sequential {step * 1e3:g} ms, 0-{window:g} s] {len(outs)} outputs x {n - 1} steps: "
          f"max relative difference to cranemaster Gauss-Seidel {worst:.2e} ({where})")
    assert worst < 1e-9, (system, where, worst)
