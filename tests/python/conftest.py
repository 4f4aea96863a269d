"""Shared fixtures for the fmpy/ctypes tests of the seed-003 FMUs.

* ``fmus`` (session, autouse): makes sure dist/*.fmu exist and are newer than every source
  file; otherwise runs ``cargo run --release --bin package`` from the repository root.
* ``nominal`` (session): the nominal coupled seed-003 scenario (300 s, 1 ms communication
  step, Gauss-Seidel, recorded every 0.01 s), run ONCE and shared by all scenario tests.
* ``startup`` (session): the first second of the same scenario recorded at every 1 ms step,
  for the lift-off instant, which lies between two 0.01 s samples.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for p in (ROOT / "python", HERE, ROOT / "scripts"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

import cranemaster  # noqa: E402

MECH = "AugerLuffingMechanics"
DRIVE = "AugerLuffingDrive"
FMU_NAMES = (MECH, DRIVE)

# Everything the FMUs are built from.
SOURCE_PATHS = [ROOT / "src", ROOT / "Cargo.toml", ROOT / "Cargo.lock", ROOT / "build.rs"]

MECH_PARAMS = ["boom.mass", "boom.inertia", "boom.cg_x", "boom.cg_y", "gravity", "geometry.r1", "geometry.r3",
               "geometry.r4", "geometry.r2", "cylinder.stroke"]
DRIVE_PARAMS = ["unloading_valve.set_pressure", "unloading_valve.resistance", "pump.speed", "pump.displacement",
                "pump.leakage_resistance", "cylinder.piston_diameter", "cylinder.rod_diameter", "oil.bulk_modulus",
                "cylinder.cap_dead_volume", "cylinder.rod_dead_volume", "cylinder.stroke", "cylinder.friction",
                "check_valve.cracking_pressure", "valve.close_angle", "valve.close_time", "valve.open_time"]


def fmu_path(name: str) -> Path:
    return ROOT / "dist" / (name + ".fmu")


def _newest_source_mtime() -> float:
    newest = 0.0
    for p in SOURCE_PATHS:
        if p.is_file():
            newest = max(newest, p.stat().st_mtime)
        elif p.is_dir():
            for dirpath, _dirs, files in os.walk(p):
                for f in files:
                    newest = max(newest, os.stat(os.path.join(dirpath, f)).st_mtime)
    return newest


def _stale() -> list[str]:
    newest = _newest_source_mtime()
    out = []
    for n in FMU_NAMES:
        p = fmu_path(n)
        if not p.exists():
            out.append(f"{p.name} missing")
        elif p.stat().st_mtime < newest:
            out.append(f"{p.name} older than the sources")
    return out


@pytest.fixture(scope="session", autouse=True)
def fmus() -> dict[str, Path]:
    """Paths of the two FMUs, (re)built if missing or older than any source file."""
    why = _stale()
    if why:
        print(f"\n[conftest] packaging the FMUs ({'; '.join(why)}): cargo run --release --bin package", flush=True)
        r = subprocess.run(["cargo", "run", "--release", "--bin", "package"], cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            pytest.exit(f"cargo run --release --bin package failed:\n{r.stdout[-3000:]}\n{r.stderr[-6000:]}", returncode=2)
        why = _stale()
        if why:
            pytest.exit(f"FMUs still stale after packaging: {why}", returncode=2)
    return {"mech": fmu_path(MECH), "drive": fmu_path(DRIVE)}


@dataclass
class Scenario:
    """One coupled run: the recorded outputs plus the parameters read back from the instances."""

    result: cranemaster.Result
    mech_params: dict = field(default_factory=dict)
    drive_params: dict = field(default_factory=dict)
    valve_closed_at_end: bool = False
    step: float = 1e-3

    @property
    def t(self) -> np.ndarray:
        return self.result.time

    def __getitem__(self, k):
        return self.result[k]

    # Derived quantities used by several tests -------------------------------------------
    @property
    def cap_area(self) -> float:
        return math.pi / 4 * self.drive_params["cylinder.piston_diameter"] ** 2

    @property
    def annulus_area(self) -> float:
        d, r = self.drive_params["cylinder.piston_diameter"], self.drive_params["cylinder.rod_diameter"]
        return math.pi / 4 * (d * d - r * r)

    @property
    def angle_deg(self) -> np.ndarray:
        return np.degrees(self["boom.angle"])

    def index_vertical(self) -> int:
        """First sample at which the boom reached the valve's closing angle (vertical)."""
        hit = np.nonzero(self["boom.angle"] >= self.drive_params["valve.close_angle"])[0]
        assert hit.size, "the boom never reached the vertical"
        return int(hit[0])

    def index_closed(self) -> int:
        """First sample at which the directional valve is fully closed again (opening 0) after
        it had opened (it starts closed and opens over valve.open_time)."""
        op = self["valve.opening"]
        opened = int(np.argmax(op >= op.max()))
        hit = np.nonzero((op <= 0.0) & (np.arange(op.size) > opened))[0]
        assert hit.size, "the directional valve never closed"
        return int(hit[0])


def run_scenario(stop_time: float, step: float = 1e-3, record_every: float | None = None) -> Scenario:
    mech = cranemaster.Slave(str(fmu_path(MECH)))
    drive = cranemaster.Slave(str(fmu_path(DRIVE)))
    try:
        res = cranemaster.cosimulate(mech, drive, stop_time, step, scheme="gauss-seidel", record_every=record_every)
        mp = mech.get(MECH_PARAMS)
        dp = drive.get(DRIVE_PARAMS)
        closed = bool(drive.get(["valve.closed"])["valve.closed"])
    finally:
        mech.free()
        drive.free()
    return Scenario(res, mp, dp, closed, step)


@pytest.fixture(scope="session")
def nominal(fmus) -> Scenario:
    """Nominal seed-003 scenario: 300 s at 1 ms, Gauss-Seidel, recorded every 0.01 s (~15 s wall)."""
    return run_scenario(300.0, 1e-3, record_every=0.01)


@pytest.fixture(scope="session")
def startup(fmus) -> Scenario:
    """First second of the nominal scenario, recorded at every 1 ms communication point."""
    return run_scenario(1.0, 1e-3, record_every=None)
