"""Helpers for the tests that run our FMUs with software nobody on this team wrote:
controller FMUs exported by pythonfmu at test time, and start values read from our XML."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import read_model_description

HERE = Path(__file__).resolve().parent
CONTROLLERS = HERE / "controllers"


def build_pythonfmu(script: str, dest: Path) -> Path:
    """Export tests/python/controllers/<script> as an FMI 2.0 CS FMU with pythonfmu into dest."""
    try:
        import pythonfmu  # noqa: F401
    except ImportError as e:  # a missing exporter is a failure, not a skip: it is in requirements.txt
        pytest.fail(f"pythonfmu is not installed ({e}); pip install -r requirements.txt")
    dest.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(CONTROLLERS / script), "-d", str(dest)],
                       capture_output=True, text=True)
    assert r.returncode == 0, f"pythonfmu build {script} failed:\n{r.stdout}\n{r.stderr}"
    fmus = sorted(dest.glob("*.fmu"), key=lambda p: p.stat().st_mtime)
    assert fmus, f"pythonfmu wrote no FMU into {dest}"
    return fmus[-1]


def start_values(fmu: Path, names) -> dict:
    """Start values of variables of one of our FMUs, from its modelDescription.xml (generated
    from the Rust variable table), so that a third-party controller gets the very same gains."""
    md = read_model_description(str(fmu))
    by = {v.name: v for v in md.modelVariables}
    out = {}
    for n in names:
        s = by[n].start
        t = by[n].type
        out[n] = float(s) if t == "Real" else (s.strip().lower() in ("true", "1") if t == "Boolean" else (int(s) if t in ("Integer", "Enumeration") else s))
    return out
