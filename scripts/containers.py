#!/usr/bin/env python3
"""One-FMU containers of each mechanics/drive pair: dist/<System>Container.fmu.

Run after `cargo run --release --bin package` and `cargo run --release --bin ssp` (it reads the
FMUs and the nominal parameter set of dist/<System>.ssp):

    python3 scripts/containers.py [--dist DIR]

FMU Manipulation Toolbox's `fmucontainer` builds each container from a JSON description written
here: the two FMUs in sequential (Gauss-Seidel) mode, mechanics first, at the system's
recommended Gauss-Seidel step; explicit links only (output -> input of the same name, the TLM wave
ports `tlm.*` left out: its auto-link would connect them too); every output of both FMUs
except the TLM waves exposed under its own name; the nominal parameter set (including the
calculated holding forces) as start values. Inputs that no FMU drives keep their start values
inside (e.g. seed 003's `valve.command` = 1).
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssv

ROOT = Path(__file__).resolve().parents[1]
# system: (mechanics, drive, recommended Gauss-Seidel step [s], nominal set); the steps are the
# SSPs' (src/ssp.rs, docs/tools.md)
SYSTEMS = {
    "AugerLuffingSystem": ("AugerLuffingMechanics", "AugerLuffingDrive", 1e-3, "nominal"),
    "CraneLuffingSystem": ("CraneLuffingMechanics", "CraneLuffingDrive", 5e-4, "nominal"),
    "SlewingCraneSystem": ("SlewingCraneMechanics", "SlewingCraneDrive", 2e-3, "rotary1"),
    "PileLuffingSystem": ("PileLuffingMechanics", "PileLuffingDrive", 5e-3, "strategy2"),
}


def is_tlm_port(name: str) -> bool:
    return name.startswith("tlm.")


def real_ports(md, causality):
    return [v.name for v in md.modelVariables if v.causality == causality and v.type == "Real"]


def description(system: str, dist: Path) -> dict:
    mech, drive, step, nominal = SYSTEMS[system]
    fm, fd = f"{mech}.fmu", f"{drive}.fmu"
    mm, md = read_model_description(str(dist / fm)), read_model_description(str(dist / fd))
    links = []
    for (src, smd), (dst, dmd) in (((fm, mm), (fd, md)), ((fd, md), (fm, mm))):
        for v in real_ports(smd, "output"):
            if v in real_ports(dmd, "input") and not is_tlm_port(v):
                links.append([src, v, dst, v])
    outputs = [[f, v.name, v.name] for f, m in ((fm, mm), (fd, md)) for v in m.modelVariables
               if v.causality == "output" and not is_tlm_port(v.name)]
    names = [o[2] for o in outputs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise SystemExit(f"{system}: outputs of both FMUs named {dup}: cannot expose them under their own names")
    start = []
    ssp = dist / f"{system}.ssp"
    for p in read_ssv(str(ssp), resource=f"resources/{nominal}.ssv").parameters:
        comp, var = p.name.split(".", 1)
        value = p.value
        if p.type == "Boolean":
            value = "true" if str(value).strip().lower() in ("true", "1") else "false"
        start.append([fm if comp == "mechanics" else fd, var, str(value)])
    return {
        "name": f"{system}Container.fmu",
        "step_size": step,
        "sequential": True,  # Gauss-Seidel: the FMUs step in this order, mechanics first
        "auto_link": False, "auto_input": False, "auto_output": False, "auto_parameter": False, "auto_local": False,
        "fmu": [fm, fd],
        "link": links,
        "output": outputs,
        "start": start,
    }


def build(system: str, dist: Path) -> Path:
    d = description(system, dist)
    js = dist / f"{system}Container.json"
    js.write_text(json.dumps(d, indent=2) + "\n")
    exe = shutil.which("fmucontainer")
    cmd = [exe] if exe else [sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmucontainer"]
    r = subprocess.run(cmd + ["-container", js.name, "-fmu-directory", str(dist)], cwd=dist, capture_output=True, text=True)
    out = dist / d["name"]
    if r.returncode != 0 or not out.exists():
        raise SystemExit(f"fmucontainer failed for {system} ({r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    warnings = [ln for ln in (r.stdout + r.stderr).splitlines() if "WARN" in ln or "ERROR" in ln]
    with zipfile.ZipFile(out) as z:
        platforms = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2})
    print(f"{out}  ({len(d['link'])} links, {len(d['output'])} outputs, {len(d['start'])} start values, "
          f"sequential at {d['step_size'] * 1e3:g} ms, container binaries: {', '.join(platforms)})")
    for w in warnings:
        print("  " + w.strip())
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dist", default=str(ROOT / "dist"), help="folder of the FMUs and SSPs (default: dist)")
    ap.add_argument("systems", nargs="*", default=list(SYSTEMS), help="systems to build (default: all four)")
    a = ap.parse_args()
    dist = Path(a.dist).resolve()
    for s in a.systems:
        if s not in SYSTEMS:
            ap.error(f"unknown system {s!r}; choose from {', '.join(SYSTEMS)}")
        build(s, dist)
    return 0


if __name__ == "__main__":
    sys.exit(main())
