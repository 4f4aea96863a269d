"""Design studies (issue 14): study files, the Dask runner, results, resume, failures.

The seed-003 joint-position study is checked against the trends the seed reports for its
Figs. 15-17 (the signs only: the seed's absolute values include data its Table 1 does not give,
see docs/seed003_results.md). The runner is checked on real Dask clusters: a LocalCluster of 1
and of 2 worker processes, and a `dask scheduler` with two `dask worker` processes started here
the way a user starts them.
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "studies"
SEED003 = STUDIES / "seed003_joint_positions.toml"

from cranefmu import studies as S  # noqa: E402

ENV = {**os.environ, "PYTHONPATH": str(ROOT / "python") + os.pathsep + os.environ.get("PYTHONPATH", "")}


def variant(tmp_path: Path, name: str, replace: dict[str, str], base: Path = SEED003) -> Path:
    """A copy of a study file with some lines replaced (exact text -> new text)."""
    text = base.read_text()
    for old, new in replace.items():
        assert old in text, f"{old!r} not in {base.name}"
        text = text.replace(old, new)
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p


SHORT = {  # 20 s of the luffing: lift-off and the start of the climb; no time-to-vertical
    'stop_time = 300.0': 'stop_time = 20.0',
    'step = 0.01': 'step = 0.02',
    'record_every = 0.01': 'record_every = 0.02',
}


def short_study(tmp_path: Path, name="short", extra=None) -> Path:
    text = SEED003.read_text()
    start = text.index("metrics = [")
    end = text.index("]", start) + 1
    rep = {text[start:end]: 'metrics = ["cap_pressure_peak", "joint_a_force_liftoff", "angular_velocity_max"]', **SHORT, **(extra or {})}
    # angular_velocity_max needs the luffing window, which ends at the stop time here
    return variant(tmp_path, name, rep)


def slow_study(tmp_path: Path, name: str) -> Path:
    """19 whole luffings (300 s, Gauss-Seidel 20 ms) through fmpy, about a second each: long
    enough that a worker can be killed, or the run interrupted, while cases are still pending."""
    text = SEED003.read_text()
    start = text.index("metrics = [")
    end = text.index("]", start) + 1
    return variant(tmp_path, name, {text[start:end]: 'metrics = ["cap_pressure_peak", "joint_a_force_liftoff"]',
                                    'path = "native"': 'path = "fmpy"', 'step = 0.01': 'step = 0.02',
                                    'record_every = 0.01': 'record_every = 0.02',
                                    'relative = [-0.1, 0.1]': 'relative = [-0.1, -0.05, -0.02, 0.02, 0.05, 0.1]'})


def table(path) -> list[dict]:
    t = pq.read_table(path).to_pylist()
    for r in t:
        r.pop("wall_time")
    return t


# --------------------------------------------------------------------------------------------
# the seed's own study


# Seed 003, Sec. 6: the trends of Figs. 15-17 when each distance grows from -10 % to +10 %.
# +1 rises, -1 falls, 0 "basically the same". The seed says "the same" in contrast with other
# changes, and the test takes that contrast as the bound: the maximum cap pressure with r3 changes
# less than with r1 and r4 (whose changes are clear); the steady joint-A force changes less than
# the initial joint-A force of the same distance (the contrast of the seed's own sentences).
TRENDS = {
    # metric:                     r1   r3   r4
    "time_to_vertical":          (+1, +1, +1),   # 222.5 -> 243 s, 229 -> 235.5 s, 226.5 -> 239 s
    "angular_velocity_mean":     (-1, -1, -1),   # "decreases", "small declines", "decreases"
    "cap_pressure_peak":         (-1, 0, -1),    # 12.6 -> 12.1 MPa, "basically the same", 13 -> 11.8 MPa
    "joint_a_force_liftoff":     (-1, +1, -1),   # 476.5 -> 446.5 kN, 455.5 -> 474.5 kN, 597.5 -> 424.5 kN
    "joint_a_force_after_stop":  (0, 0, 0),      # "the steady state value is basically the same" (all three)
}


@pytest.fixture(scope="module")
def seed003_study(tmp_path_factory):
    """The joint-position study at Gauss-Seidel 20 ms (within 1 % of the monolithic reference,
    docs/coupling_study.md), on a local cluster of two workers."""
    tmp = tmp_path_factory.mktemp("seed003")
    p = variant(tmp, "seed003_20ms", {'step = 0.01': 'step = 0.02', 'record_every = 0.01': 'record_every = 0.02'})
    out = tmp / "out"
    path = S.run_study(str(p), str(out), n_workers=2, progress=False)
    return {r["case_name"]: r for r in pq.read_table(path).to_pylist()}, out


def test_seed003_every_variant_reaches_vertical(seed003_study):
    rows, _ = seed003_study
    assert sorted(rows) == sorted(["nominal"] + [f"r{i}_{s}10" for i in (1, 3, 4) for s in ("plus", "minus")])
    # Oracle: the monolithic reference (docs/seed003.md, checked against src/reference.rs by
    # `cargo test --test reference calibrated_versus_predicted`), within the table's 0.005 s
    # resolution plus the Gauss-Seidel coupling error on this time (a few ms at 10-20 ms,
    # docs/coupling_study.md): 0.05 s. A 2 % change of the meter-in area moves it by about 4.5 s.
    from test_seed003_scenario import seed003_table
    for name, r in rows.items():
        assert r["status"] == "ok", f"{name}: {r['status']} {r['message']}"
        row = "t_vertical" if name == "nominal" else name.replace("_plus", ".plus").replace("_minus", ".minus") + ".t_vertical"
        ref = seed003_table(row)
        assert abs(r["time_to_vertical"] - ref) < 0.05, f"monolithic reference: {name} reaches vertical at {r['time_to_vertical']:.3f} s, reference {ref:.2f} s"


def test_seed003_trend_signs_of_figs_15_to_17(seed003_study):
    rows, _ = seed003_study
    change = {m: [rows[f"{p}_plus10"][m] - rows[f"{p}_minus10"][m] for p in ("r1", "r3", "r4")] for m in TRENDS}
    for m, signs in TRENDS.items():
        clear = [abs(c) for c, s in zip(change[m], signs) if s != 0]
        for j, (p, c, s) in enumerate(zip(("r1", "r3", "r4"), change[m], signs)):
            if s == 0:
                bound = min(clear) if clear else abs(change["joint_a_force_liftoff"][j])
                assert abs(c) < bound, f"{m}: {p} +10 % vs -10 % changes it by {c:.4g}, seed 003: basically the same (bound {bound:.3g})"
            else:
                assert math.copysign(1, c) == s, f"{m}: {p} +10 % vs -10 % changes it by {c:.4g}; seed 003 Figs. 15-17: sign {s:+d}"


def test_seed003_results_table_columns_and_provenance(seed003_study):
    _, out = seed003_study
    t = pq.read_table(out / "results.parquet")
    for col in ("geometry.r1", "geometry.r3", "geometry.r4", "status", "time_to_vertical", "cap_pressure_plateau",
                "cap_pressure_peak", "rod_pressure_after_stop", "joint_a_force_liftoff"):
        assert col in t.column_names, col
    meta = json.loads(t.schema.metadata[b"cranefmu"])
    assert meta["study"] == "seed003_joint_positions"
    assert set(meta["fmu_guids"]) == {"AugerLuffingMechanics", "AugerLuffingDrive"}
    assert meta["master"]["scheme"] == "gauss-seidel" and meta["master"]["step"] == 0.02
    assert len(meta["git_commit"]) >= 7
    rows = {r["case_name"]: r for r in t.to_pylist()}
    assert rows["r1_plus10"]["geometry.r1"] == pytest.approx(1.155) and rows["r1_plus10"]["geometry.r4"] == pytest.approx(1.4)
    # the traces of every case are kept, downsampled
    tr = pq.read_table(out / "traces" / "r4_minus10.parquet")
    assert {"time", "boom.angle", "cylinder.cap_pressure", "jointA.force"} <= set(tr.column_names)


def test_native_and_fmpy_paths_give_the_same_study_table(seed003_study, tmp_path):
    """The native worker (src/bin/study_worker.rs) and fmpy (cranefmu.master) run the same
    FMU binaries in the same call sequence: the same metrics within 1e-9 relative."""
    rows, out = seed003_study
    fm = {r["case_name"]: r for r in table(S.run_study(str(out / "study.toml"), str(tmp_path / "fmpy"), n_workers=2,
                                                        progress=False, path="fmpy"))}
    assert {r["path"] for r in rows.values()} == {"native"} and {r["path"] for r in fm.values()} == {"fmpy"}
    for name, r in rows.items():
        for m in TRENDS:
            assert fm[name][m] == pytest.approx(r[m], rel=1e-9, abs=0), f"{name} {m}: native {r[m]!r}, fmpy {fm[name][m]!r}"


# --------------------------------------------------------------------------------------------
# the runner


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster():
    """`dask scheduler` and two `dask worker` processes on localhost, as a user starts them."""
    port = free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    workers = []
    try:
        from dask.distributed import Client
        deadline = time.time() + 60
        while True:
            try:
                Client(addr, timeout="2s").close()
                break
            except OSError:
                if time.time() > deadline:
                    raise
                time.sleep(0.5)
        for _ in range(2):
            w = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", addr, "--nthreads", "1", "--nworkers", "1",
                                  "--no-nanny", "--no-dashboard"], env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            workers.append(w)
        procs += workers
        with Client(addr, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        yield addr, workers
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_same_table_on_1_and_2_workers_and_a_dask_cli_cluster(tmp_path, dask_cluster):
    addr, _ = dask_cluster
    p = short_study(tmp_path)
    one = table(S.run_study(str(p), str(tmp_path / "one"), n_workers=1, progress=False))
    two = table(S.run_study(str(p), str(tmp_path / "two"), n_workers=2, progress=False))
    cli = table(S.run_study(str(p), str(tmp_path / "cli"), scheduler=addr, progress=False))
    assert len(one) == 7 and all(r["status"] == "ok" for r in one), one
    assert one == two == cli


def test_killing_a_worker_loses_no_case(tmp_path, dask_cluster):
    addr, workers = dask_cluster
    p = slow_study(tmp_path, "kill")
    out = tmp_path / "out"
    result = {}

    def run():  # one case per task, so that the killed worker holds pending ones
        result["path"] = S.run_study(str(p), str(out), scheduler=addr, progress=False, batch=1)

    th = threading.Thread(target=run)
    th.start()
    deadline = time.time() + 300
    while len(S.saved_cases(str(out))) < 2 and time.time() < deadline:
        time.sleep(0.02)
    n_saved = len(S.saved_cases(str(out)))
    workers[0].send_signal(signal.SIGKILL)
    th.join(timeout=600)
    assert not th.is_alive()
    rows = table(result["path"])
    assert n_saved < len(rows), "the worker was killed after the study had finished: nothing was tested"
    assert len(rows) == 19 and all(r["status"] == "ok" for r in rows), [(r["case_name"], r["status"], r["message"]) for r in rows]


def test_resume_after_ctrl_c_recomputes_nothing_saved(tmp_path):
    p = slow_study(tmp_path, "resume")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "cranefmu", "run", str(p), "--out", str(out), "--workers", "1", "--no-progress"]
    proc = subprocess.Popen(cmd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while len(S.saved_cases(str(out))) < 2 and time.time() < deadline and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)  # Ctrl-C
    _, err = proc.communicate(timeout=120)
    saved = {f.name: (f.stat().st_mtime_ns, f.read_bytes()) for f in (out / "cases").glob("*.json")}
    assert 2 <= len(saved) < 19, f"{len(saved)} cases saved when interrupted; stderr: {err[-2000:]}"
    assert not (out / "results.parquet").exists()
    # without --resume the folder is not overwritten
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "--resume" in r.stderr
    r = subprocess.run(cmd + ["--resume"], env=ENV, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    after = {f.name: (f.stat().st_mtime_ns, f.read_bytes()) for f in (out / "cases").glob("*.json")}
    assert len(after) == 19
    for name, v in saved.items():
        assert after[name] == v, f"{name} was recomputed by --resume"
    assert len(table(out / "results.parquet")) == 19


def test_a_diverging_case_is_recorded_and_the_others_complete(tmp_path):
    p = tmp_path / "diverge.toml"
    base = SEED003.read_text()
    p.write_text(base.split("[variations]")[0].replace("stop_time = 300.0", "stop_time = 20.0")
                 .replace('record_every = 0.01', 'record_every = 0.02').replace('step = 0.01', 'step = 0.02')
                 .replace(SEED003.read_text()[SEED003.read_text().index("metrics = ["):SEED003.read_text().index("]", SEED003.read_text().index("metrics = [")) + 1],
                          'metrics = ["cap_pressure_peak"]')
                 + '[variations]\ntype = "cases"\n\n[[cases]]\nname = "gauss_seidel_20ms"\n\n'
                   '[[cases]]\nname = "jacobi_20ms"\nmaster = { scheme = "jacobi", step = 0.02 }\n\n'
                   '[[cases]]\nname = "gauss_seidel_20ms_r4"\n"geometry.r4" = 1.3\n')
    rows = {r["case_name"]: r for r in table(S.run_study(str(p), str(tmp_path / "out"), n_workers=2, progress=False))}
    assert rows["gauss_seidel_20ms"]["status"] == "ok" and rows["gauss_seidel_20ms_r4"]["status"] == "ok"
    bad = rows["jacobi_20ms"]
    assert bad["status"] in ("discard", "error", "diverged"), bad
    assert bad["message"], "a failed case carries its reason"
    assert math.isnan(bad["cap_pressure_peak"])


# --------------------------------------------------------------------------------------------
# bad study files: refused before any case runs, naming the line or the variable


def refused(tmp_path, text: str, *expect: str):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(S.StudyError) as e:
        S.load_study(str(p))
    for x in expect:
        assert x in str(e.value), f"{x!r} not in {e.value}"
    # and through the command line: exit status 2, the message on stderr, no results folder
    r = subprocess.run([sys.executable, "-m", "cranefmu", "run", str(p), "--out", str(tmp_path / "never")], env=ENV,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and expect[0] in r.stderr
    assert not (tmp_path / "never").exists()


def test_unknown_parameter_is_refused(tmp_path):
    text = SEED003.read_text().replace('parameters = ["geometry.r1"', 'parameters = ["geometry.r11"')
    n = next(i for i, l in enumerate(text.splitlines(), 1) if "geometry.r11" in l)
    refused(tmp_path, text, "geometry.r11", f"bad.toml:{n}", "unknown parameter")


def test_unknown_metric_is_refused(tmp_path):
    text = SEED003.read_text().replace('"time_to_vertical",', '"time_to_verticle",')
    refused(tmp_path, text, "time_to_verticle", "unknown metric")


def test_value_outside_the_variables_range_is_refused(tmp_path):
    text = SEED003.read_text().split("[variations]")[0] + '[variations]\ntype = "cases"\n[[cases]]\nname = "x"\n"boom.mass" = -5.0\n'
    refused(tmp_path, text, "boom.mass", "outside the variable's range")


def test_malformed_toml_is_refused_with_its_line(tmp_path):
    text = SEED003.read_text().replace('scheme = "gauss-seidel"', 'scheme = "gauss-seidel')
    n = next(i for i, l in enumerate(text.splitlines(), 1) if 'scheme = "gauss-seidel' in l)
    refused(tmp_path, text, "malformed TOML", f"line {n}")


def test_every_shipped_study_file_loads():
    files = sorted(STUDIES.glob("*.toml"))
    assert SEED003 in files
    for f in files:
        s = S.load_study(str(f))
        assert s.cases, f.name


def test_overwrite_replaces_an_earlier_run_and_nothing_else(tmp_path):
    p = short_study(tmp_path, "over")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "cranefmu", "run", str(p), "--out", str(out), "--workers", "1", "--no-progress"]
    assert subprocess.run(cmd, env=ENV, capture_output=True, timeout=300).returncode == 0
    first = (out / "results.parquet").stat().st_mtime_ns
    r = subprocess.run(cmd + ["--overwrite"], env=ENV, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (out / "results.parquet").stat().st_mtime_ns != first and len(table(out / "results.parquet")) == 7
    (out / "notes.txt").write_text("mine")
    r = subprocess.run(cmd + ["--overwrite"], env=ENV, capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "notes.txt" in r.stderr and (out / "notes.txt").exists()
