"""valgrind memcheck on a native-master co-simulation of the seed-003 pair (no Python in the
process): no invalid reads/writes and no definite leaks from our library."""

import os
import re
import shutil
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_memcheck_clean_on_native_master_run():
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is not installed (Debian package valgrind); .ci/run installs it")
    exe = os.path.join(ROOT, "target", "release", "native_master")
    if not os.path.exists(exe):
        subprocess.run(["cargo", "build", "--release", "--bin", "native_master"], cwd=ROOT, check=True)
    fmus = [os.path.join(ROOT, "dist", n + ".fmu") for n in ("AugerLuffingMechanics", "AugerLuffingDrive")]
    p = subprocess.run(
        ["valgrind", "--error-exitcode=9", "--leak-check=full", "--errors-for-leak-kinds=definite", exe, *fmus, "--stop", "0.3"],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-3000:]
    assert re.search(r"ERROR SUMMARY: 0 errors", out), out[-3000:]
    assert re.search(r"definitely lost: 0 bytes", out) or "All heap blocks were freed" in out, out[-3000:]
    assert "boom angle" in out  # the run itself completed


def test_memcheck_clean_on_call_sequence_fuzzing_of_every_fmu():
    """valgrind on the deterministic C-API call-sequence fuzzer (tests/capi_sequence.rs), a few
    sequences per FMU of crane_fmu::models::ALL: the error paths (NULL arrays, huge nvr, stale
    instances and states, truncated/foreign state buffers) read and write no invalid memory and
    leak nothing definite."""
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is not installed (Debian package valgrind); .ci/run installs it")
    import json
    build = subprocess.run(["cargo", "test", "--release", "--test", "capi_sequence", "--no-run", "--message-format=json"],
                           cwd=ROOT, capture_output=True, text=True, check=True)
    exes = [j["executable"] for j in map(json.loads, build.stdout.splitlines())
            if j.get("executable") and "capi_sequence-" in j["executable"]]
    assert exes, build.stderr[-2000:]
    p = subprocess.run(
        ["valgrind", "--error-exitcode=9", "--leak-check=full", "--errors-for-leak-kinds=definite", exes[0],
         "--test-threads=1", "--nocapture", "--exact", "byte_driven_call_sequences_follow_the_state_machine_on_every_fmu"],
        cwd=ROOT, capture_output=True, text=True, timeout=900, env={**os.environ, "CRANE_SEQ_FUZZ_SEEDS": "2"},
    )
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-3000:]
    assert re.search(r"ERROR SUMMARY: 0 errors", out), out[-3000:]
    assert re.search(r"definitely lost: 0 bytes", out) or "All heap blocks were freed" in out, out[-3000:]
    m = re.search(r"all FMUs: (\d+) sequences, (\d+) calls", out)
    assert m and int(m.group(1)) >= 9 * 3, out[-3000:]  # the fuzzing itself ran, on every FMU
