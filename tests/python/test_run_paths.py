"""The two run paths of the design studies agree (issue 14, "Two paths agree"): the native
worker (src/bin/study_worker.rs through cranefmu.native.NativeWorker) and the fmpy reference
path (cranefmu.fmpy_path, i.e. cranefmu.master.cosimulate) run the same case dict in the same
call sequence, so every recorded channel must agree to 1e-9 relative (the issue's bound; in
practice they are bit-identical). Failures (a blow-up caught by plausibility limits, an
fmi2Discard of a doStep, bad input) must come back as the same status, message and rows.
"""

from __future__ import annotations

import json
import math
import os
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description

from cranefmu.fmpy_path import FmpyRunner
from cranefmu.native import NativeWorker, worker_path
from conftest import ROOT, fmu_path, MECH, DRIVE

REL = 1e-9  # issue 14: both paths give the same metrics within 1e-9 relative


@pytest.fixture(scope="module")
def worker_exe():
    if not os.environ.get("CRANEFMU_STUDY_WORKER"):
        subprocess.run(["cargo", "build", "--release", "--bin", "study_worker"], cwd=ROOT, check=True,
                       stdout=subprocess.DEVNULL)
    return worker_path()


@pytest.fixture(scope="module")
def paths(worker_exe):
    with NativeWorker(str(fmu_path(MECH)), str(fmu_path(DRIVE)), exe=worker_exe) as w, FmpyRunner() as f:
        yield w, f


@pytest.fixture(scope="module")
def start():
    """Start values of both FMUs' variables (the nominal seed-003 data, Table 1)."""
    out = {}
    for name in (MECH, DRIVE):
        for v in read_model_description(str(fmu_path(name))).modelVariables:
            out[(name, v.name)] = v
    return out


def real_outputs(name):
    return [v.name for v in read_model_description(str(fmu_path(name))).modelVariables
            if v.causality == "output" and v.type == "Real"]


def relief_limit(start) -> float:
    # the cap side cannot exceed the unloading (relief) valve setting by much: 1.6 x it is a
    # blow-up (the criterion of scripts/coupling_study.py, 40 MPa at the 25 MPa setting)
    return 1.6 * float(start[(DRIVE, "unloading_valve.set_pressure")].start)


def case(**kw):
    c = {"id": 0, "name": "nominal", "mechanics_fmu": str(fmu_path(MECH)), "drive_fmu": str(fmu_path(DRIVE)),
         "mechanics": {}, "drive": {}, "drive_inputs": {}, "input_tables": {},
         "scheme": "gauss-seidel", "step": 0.01, "stop_time": 300.0, "record_every": 0.01,
         "record": sorted(set(real_outputs(MECH)) | set(real_outputs(DRIVE)))}
    c.update(kw)
    return c


def rel_diff(a, b):
    a, b = np.asarray(a), np.asarray(b)
    scale = np.maximum(np.abs(a), np.abs(b))
    d = np.abs(a - b)
    return float(np.max(np.where(d == 0, 0.0, d / np.where(scale == 0, 1.0, scale)), initial=0.0))


def assert_same(a, b, expect_status="ok"):
    assert a["status"] == b["status"] == expect_status, (a["status"], a["message"], b["status"], b["message"])
    assert a["message"] == b["message"]
    assert list(a["data"]) == list(b["data"])
    assert a["time"].shape == b["time"].shape
    assert np.array_equal(a["time"], b["time"])
    worst = {n: rel_diff(a["data"][n], b["data"][n]) for n in a["data"]}
    bad = {n: w for n, w in worst.items() if w > REL}
    assert not bad, f"channels differ by more than {REL} relative: {bad}"
    return sum(np.array_equal(a["data"][n], b["data"][n]) for n in a["data"])


def test_worker_help(worker_exe):
    p = subprocess.run([worker_exe, "--help"], capture_output=True, text=True, timeout=30)
    assert p.returncode == 0
    assert p.stdout.startswith("usage: study_worker")
    for word in ('"status"', '"names"', "little-endian", '"input_tables"', '"limits"'):
        assert word in p.stdout


def test_nominal_gauss_seidel_10ms(paths, start):
    w, f = paths
    c = case(limits={"cylinder.cap_pressure": [None, relief_limit(start)]})
    a, b = w.run(c), f.run(c)
    same = assert_same(a, b)
    assert len(a["time"]) == 30001 and a["time"][-1] == 300.0
    assert same == len(c["record"])  # bit-identical, every channel
    # not a vacuous agreement: the boom luffs from the transport rest to vertical (seed 003)
    ang = a["data"]["boom.angle"]
    assert abs(ang[0]) < math.radians(0.01) and ang.max() >= math.radians(90.0)


def test_jacobi_1ms_short(paths):
    w, f = paths
    c = case(scheme="jacobi", step=0.001, stop_time=20.0, record_every=0.01)
    a, b = w.run(c), f.run(c)
    assert assert_same(a, b) == len(c["record"])
    assert len(a["time"]) == 2001 and a["data"]["boom.angle"][-1] > math.radians(1.0)


def test_typed_parameters_and_input_table(paths, start):
    """Real, Integer and Boolean parameters on both FMUs and a piecewise-linear drive input."""
    w, f = paths
    r1 = float(start[(MECH, "geometry.r1")].start)
    table = {"valve.command": [[0.0, 1.0], [3.0, 1.0], [4.0, 0.25], [6.5, 0.25], [7.0, 1.0]]}
    common = dict(stop_time=10.0, record_every=0.05,
                  mechanics={"geometry.r1": r1 * 1.1, "interface.mode": 0},
                  drive={"valve.open_time": 1.5, "valve.auto_close": False, "interface.mode": 0})
    c = case(input_tables=table, **common)
    a, b = w.run(c), f.run(c)
    assert assert_same(a, b) == len(c["record"])
    # the table acts (same case with the command held at 1): the valve closes partly in 4-6.5 s
    held = w.run(case(drive_inputs={"valve.command": 1}, **common))
    t = a["time"]
    sel = (t > 4.5) & (t < 6.5)
    assert np.max(np.abs(a["data"]["valve.opening"][sel] - held["data"]["valve.opening"][sel])) > 0.1


def test_diverging_jacobi_20ms(paths, start):
    """Jacobi at 20 ms blows up (scripts/coupling_study.py: at 0.96 s) while both FMUs answer
    fmi2OK; the plausibility limit ends the case as "diverged" in both paths."""
    w, f = paths
    lim = relief_limit(start)
    c = case(scheme="jacobi", step=0.02, record_every=0.02, limits={"cylinder.cap_pressure": [None, lim]})
    a, b = w.run(c), f.run(c)
    assert_same(a, b, "diverged")
    assert a["message"].startswith("cylinder.cap_pressure = ") and "at t = " in a["message"]
    assert a["data"]["cylinder.cap_pressure"][-1] > lim >= a["data"]["cylinder.cap_pressure"][:-1].max()
    assert 0.0 < a["time"][-1] < 2.0
    # without the limit the FMUs only warn (outputs outside their declared range) until the
    # mechanics refuses a force beyond its input range: far later, at an absurd pressure
    free = w.run(case(scheme="jacobi", step=0.02, stop_time=3.0, record_every=0.02, record=["cylinder.cap_pressure"]))
    assert free["status"] == "error" and "outside its physical range" in free["message"], free["message"]
    assert free["data"]["cylinder.cap_pressure"].max() > 2 * lim


def test_discard_keeps_rows_up_to_the_failing_step(paths):
    """An oil 1e6 x stiffer than oil (the top of the declared range) makes the drive's integrator
    give up: fmi2Discard."""
    w, f = paths
    c = case(stop_time=1.0, drive={"oil.bulk_modulus": 1e15})
    a, b = w.run(c), f.run(c)
    assert_same(a, b, "discard")
    assert a["message"].startswith("drive: fmi2DoStep returned discard at t = ")
    assert "integrator" in a["message"]  # the FMU's own message
    t_fail = float(a["message"].split("at t = ")[1].split(" s")[0])
    assert a["time"].size >= 1 and a["time"][-1] <= t_fail + 1e-12
    # the worker goes on, on fresh instances: the next case is the same as on a new worker
    short = case(stop_time=2.0)
    again = w.run(short)
    with NativeWorker(str(fmu_path(MECH)), str(fmu_path(DRIVE)), exe=w.exe) as fresh:
        first = fresh.run(short)
    assert assert_same(again, first) == len(short["record"])


@pytest.mark.parametrize("bad, words", [
    ({"mechanics": {"geometry.r9": 1.0}}, ["mechanics", "geometry.r9", MECH]),
    ({"drive": {"boom.angle": 1.0}}, ["drive", "boom.angle", "not a parameter"]),
    ({"drive": {"valve.open_time": "2 s"}}, ["valve.open_time", "number or a boolean"]),
    ({"drive": {"interface.mode": 2**40}}, ["interface.mode", "32-bit integer"]),
    ({"input_tables": {"valve.command": [[1.0, 1.0], [0.5, 0.0]]}}, ["valve.command", "strictly increasing"]),
    ({"record": ["boom.angle", "valve.closed"]}, ["valve.closed", "Real output"]),
    ({"scheme": "tlm"}, ["tlm"]),
    ({"step": -0.01}, ["step"]),
])
def test_bad_case_is_a_clear_error(paths, bad, words):
    w, f = paths
    c = case(stop_time=1.0, **bad)
    a, b = w.run(c), f.run(c)
    assert a["status"] == b["status"] == "error"
    assert a["message"] == b["message"]
    for word in words:
        assert word in a["message"]
    assert a["time"].size == 0
    # the worker is still there
    assert w.run(case(stop_time=0.1))["status"] == "ok"


def test_protocol_bad_lines(worker_exe):
    """Raw protocol: malformed lines get an error header each, blank lines none, and a good
    case after them its rows; n * (1 + len(names)) float64 follow each header."""
    good = json.dumps(case(id="g", stop_time=0.05, record=["boom.angle"]))
    lines = ["{not json", "", "[1, 2]", json.dumps({"id": 7, "step": 0.01}), good]
    p = subprocess.run([worker_exe, str(fmu_path(MECH)), str(fmu_path(DRIVE))], input=("\n".join(lines) + "\n").encode(),
                       capture_output=True, timeout=60)
    assert p.returncode == 0
    out = p.stdout
    heads = []
    while out:
        line, out = out.split(b"\n", 1)
        h = json.loads(line)
        nbytes = 8 * h["n"] * (1 + len(h["names"]))
        heads.append((h, np.frombuffer(out[:nbytes], "<f8").reshape(h["n"], 1 + len(h["names"]))))
        out = out[nbytes:]
    assert [h["status"] for h, _ in heads] == ["error", "error", "error", "ok"]
    assert "bad case JSON" in heads[0][0]["message"] and "JSON object" in heads[1][0]["message"]
    assert heads[2][0]["id"] == 7 and "stop_time" in heads[2][0]["message"]
    h, rows = heads[3]
    assert h["id"] == "g" and h["names"] == ["boom.angle"] and h["n"] == 6
    assert np.allclose(rows[:, 0], np.arange(6) * 0.01, rtol=0, atol=1e-15)
