"""Call-sequence fuzzing through fmpy (FMU2Slave and the ctypes functions it loads), over every
FMU the crate builds (one per modelDescription/*.xml, which `package --update-xml` writes from
`crane_fmu::models::ALL`). Each batch runs in its own process (fuzz_fmpy_worker.py), so a crash
of an FMU is a failed test with the batch's seed, not a dead pytest. The valid run after the
fuzzing must equal, bit for bit, the same run in a fresh process.

Short deterministic run here (CRANE_FMPY_FUZZ_SEQUENCES sequences per FMU, default 25, fixed
seeds); the long run is scripts/fuzz_long.sh (sets CRANE_FMPY_FUZZ_SEQUENCES)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
WORKER = HERE / "fuzz_fmpy_worker.py"
IDENTIFIERS = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))
SEQUENCES = int(os.environ.get("CRANE_FMPY_FUZZ_SEQUENCES", "25"))
BATCH = 500  # sequences per process


def run_worker(fmu: Path, foreign: Path, seed: int, n: int) -> dict:
    p = subprocess.run([sys.executable, str(WORKER), str(fmu), str(foreign), str(seed), str(n)],
                       capture_output=True, text=True, timeout=3600)
    assert p.returncode == 0, f"worker {fmu.name} seed {seed} exited with {p.returncode}:\n{p.stderr[-4000:]}"
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_every_fmu_is_fuzzed(fmus):
    assert len(IDENTIFIERS) >= 9, IDENTIFIERS
    for ident in IDENTIFIERS:
        assert (ROOT / "dist" / f"{ident}.fmu").exists(), f"dist/{ident}.fmu missing: cargo run --release --bin package"


@pytest.mark.parametrize("ident", IDENTIFIERS)
def test_random_call_sequences_through_fmpy(fmus, ident):
    fmu = ROOT / "dist" / f"{ident}.fmu"
    foreign = ROOT / "dist" / f"{IDENTIFIERS[(IDENTIFIERS.index(ident) + 1) % len(IDENTIFIERS)]}.fmu"
    fresh = run_worker(fmu, foreign, 0, 0)["final"]
    total = {"sequences": 0, "calls": 0, "errors": 0, "steps_ok": 0}
    seed, left = 1, SEQUENCES
    while left > 0:
        n = min(BATCH, left)
        r = run_worker(fmu, foreign, 1000 * IDENTIFIERS.index(ident) + seed, n)
        assert r["final"] == fresh, f"{ident}: valid run after fuzzing differs from a fresh process"
        for k in total:
            total[k] += r[k]
        seed, left = seed + 1, left - n
    assert total["errors"] > 0 and total["steps_ok"] > 0, total
    print(f"\n{ident}: {total['sequences']} sequences, {total['calls']} calls, {total['errors']} fmi2Error, "
          f"{total['steps_ok']} successful steps, 0 crashes")
