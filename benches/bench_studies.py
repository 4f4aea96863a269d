#!/usr/bin/env python3
"""Throughput of the design-study runner (issue 14), all in ONE run (on a shared machine only
the medians and ratios within one run mean something):

(a) seed-003 nominal cases (300 s, Gauss-Seidel 10 ms, the case dicts of
    studies/seed003_joint_positions.toml) per minute on the native path
    (cranefmu.native.NativeWorker, one study_worker process per worker) on 1 and 2 workers,
    with the worker's CPU time per case (from /proc: what an idle machine would allow);
(b) the same through fmpy (cranefmu.fmpy_path.FmpyRunner) on 1 and 2 worker processes;
(c) the Dask overhead: cranefmu.studies.run_study (one Dask task per case, each case saved,
    results.parquet) on a LocalCluster of 1 and of 2 workers against the same cases through
    cranefmu.studies.run_case in one plain loop (path + metrics + traces), and against that
    loop saving the cases as run_study does (which isolates Dask), and a variant with 10 cases
    per Dask task (how much of the overhead is per task); cluster start-up timed apart. Walls and the CPU time of the whole process tree (psutil) are both given: on a
    shared machine the CPU time is the steadier of the two.

    python3 benches/bench_studies.py [--cases 60] [--fmpy-cases 4] [--repeats 3] [--md FILE]

Targets of the issue (2-core machine): >= 2,000 native cases per minute, Dask overhead <= 15 %.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import datetime
import multiprocessing as mp
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "python"))

BATCH = 10  # cases per Dask task in the batched variant
STUDY = os.path.join(ROOT, "studies", "seed003_joint_positions.toml")


def build():
    env = {**os.environ}
    subprocess.run(["cargo", "build", "--release", "--bin", "study_worker"], cwd=ROOT, check=True, env=env)
    for name, binary in (("AugerLuffingMechanics.fmu", "package"), ("AugerLuffingSystem.ssp", "ssp")):
        if not os.path.exists(os.path.join(ROOT, "dist", name)):
            subprocess.run(["cargo", "run", "--release", "--bin", binary], cwd=ROOT, check=True, env=env)


def nominal_study_file(n: int, tmp: str) -> str:
    """studies/seed003_joint_positions.toml with n explicit copies of its nominal case."""
    text = open(STUDY).read()
    head = text[: text.index("[variations]")]
    head = re.sub(r'(?m)^name = "seed003_joint_positions"', 'name = "bench_seed003_nominal"', head)
    body = '[variations]\ntype = "cases"\n\n' + "".join(f'[[cases]]\nname = "nominal_{i}"\n\n' for i in range(n))
    path = os.path.join(tmp, f"bench_nominal_{n}.toml")
    with open(path, "w") as f:
        f.write(head + body)
    return path


def tree_cpu() -> float:
    """CPU time [s] of this process and all its descendants (Dask nannies, workers and their
    study_worker processes included; ended children through their parents' children times)."""
    import psutil
    me = psutil.Process()
    total = 0.0
    for p in [me] + me.children(recursive=True):
        try:
            t = p.cpu_times()
            total += t.user + t.system + t.children_user + t.children_system
        except psutil.Error:
            pass
    return total


def timed(fn, *a):
    """(result, CPU seconds of the process tree) of fn(*a)."""
    c0 = tree_cpu()
    r = fn(*a)
    return r, tree_cpu() - c0


def proc_cpu(pid: int) -> float:
    """utime + stime of a process [s]."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


# ------------------------------------------------------------------------------ run paths

def native_serial(cases):
    from cranefmu.native import NativeWorker
    with NativeWorker(cases[0]["mechanics_fmu"], cases[0]["drive_fmu"]) as w:
        w.run(cases[0])  # start the process, unpack and load the FMUs
        c0 = proc_cpu(w.proc.pid)
        t0 = time.perf_counter()
        walls = []
        for c in cases:
            t = time.perf_counter()
            r = w.run(c)
            walls.append(time.perf_counter() - t)
            assert r["status"] == "ok", r["message"]
        wall = time.perf_counter() - t0
        cpu = proc_cpu(w.proc.pid) - c0
    return wall, statistics.median(walls), cpu / len(cases)


def native_parallel(cases, n_workers: int):
    from cranefmu.native import NativeWorker
    workers = [NativeWorker(cases[0]["mechanics_fmu"], cases[0]["drive_fmu"]) for _ in range(n_workers)]
    try:
        for w in workers:
            w.run(cases[0])
        chunks = [cases[i::n_workers] for i in range(n_workers)]

        def run(i):
            for c in chunks[i]:
                assert workers[i].run(c)["status"] == "ok"
        c0, t0 = tree_cpu(), time.perf_counter()
        with cf.ThreadPoolExecutor(n_workers) as ex:   # the threads only wait on the pipes
            list(ex.map(run, range(n_workers)))
        return time.perf_counter() - t0, tree_cpu() - c0
    finally:
        for w in workers:
            w.close()


_FMPY = None


def _fmpy_init():
    global _FMPY
    from cranefmu.fmpy_path import FmpyRunner
    _FMPY = FmpyRunner()


def _fmpy_run(case):
    t = time.perf_counter()
    r = _FMPY.run(case)
    assert r["status"] == "ok", r["message"]
    return time.perf_counter() - t


def fmpy_serial(cases):
    _fmpy_init()
    _fmpy_run(cases[0])  # unpack and load once
    t0 = time.perf_counter()
    walls = [_fmpy_run(c) for c in cases]
    return time.perf_counter() - t0, statistics.median(walls)


def fmpy_parallel(cases, n_workers: int):
    with mp.get_context("spawn").Pool(n_workers, initializer=_fmpy_init) as pool:
        pool.map(_fmpy_run, cases[:n_workers], chunksize=1)   # warm: one case per worker
        t0 = time.perf_counter()
        pool.map(_fmpy_run, cases, chunksize=1)
        return time.perf_counter() - t0


# ------------------------------------------------------------------------------ Dask

def dask_run(study, client, out_root: str, tag: str):
    """(wall, CPU of the process tree) of run_study on a loaded study: one task per case, each
    case saved, results.parquet written."""
    from cranefmu.studies import run_study
    out = os.path.join(out_root, tag)
    c0, t0 = tree_cpu(), time.perf_counter()
    run_study(study, out, client=client, progress=False)
    r = time.perf_counter() - t0, tree_cpu() - c0
    shutil.rmtree(out, ignore_errors=True)
    return r


def plain_loop(study):
    """(wall, CPU of the process tree) of the same cases through run_case in one loop."""
    from cranefmu.studies import run_case
    run_case(study.cases[0])  # the study_worker of this process
    c0, t0 = tree_cpu(), time.perf_counter()
    for c in study.cases:
        assert run_case(c)["status"] == "ok"
    return time.perf_counter() - t0, tree_cpu() - c0


def _run_batch(cases):
    from cranefmu.studies import run_case
    return [run_case(c) for c in cases]


def dask_batched(study, client, out_root: str, tag: str, size: int):
    """(wall, CPU) of run_study's work with `size` cases per Dask task instead of one (each
    record still saved as its task finishes): how much of the overhead is per task."""
    from dask.distributed import as_completed
    from cranefmu.studies import _copy_study, _save_case, write_results
    out = os.path.join(out_root, tag)
    c0, t0 = tree_cpu(), time.perf_counter()
    os.makedirs(out, exist_ok=True)
    _copy_study(study, out)
    chunks = [study.cases[i:i + size] for i in range(0, len(study.cases), size)]
    done = {}
    for fut in as_completed(client.map(_run_batch, chunks, pure=False)):
        for rec in fut.result():
            _save_case(out, rec)
            done[rec["case"]] = rec
    write_results(study, out, done)
    r = time.perf_counter() - t0, tree_cpu() - c0
    shutil.rmtree(out, ignore_errors=True)
    return r


def plain_saving_loop(study, out_root: str, tag: str):
    """(wall, CPU) of run_study's work without Dask: run_case, each case saved as it finishes
    (record + trace), results.parquet at the end; the baseline that isolates Dask itself."""
    from cranefmu.studies import _copy_study, _save_case, run_case, write_results
    out = os.path.join(out_root, tag)
    run_case(study.cases[0])
    c0, t0 = tree_cpu(), time.perf_counter()
    os.makedirs(out, exist_ok=True)
    _copy_study(study, out)
    done = {}
    for c in study.cases:
        rec = run_case(c)
        assert rec["status"] == "ok"
        _save_case(out, rec)
        done[rec["case"]] = rec
    write_results(study, out, done)
    r = time.perf_counter() - t0, tree_cpu() - c0
    shutil.rmtree(out, ignore_errors=True)
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=60, help="native cases per measurement")
    ap.add_argument("--fmpy-cases", type=int, default=4, help="fmpy cases per measurement")
    ap.add_argument("--repeats", type=int, default=3, help="repetitions of every measurement (medians reported)")
    ap.add_argument("--md", help="also write the tables as markdown to this file")
    args = ap.parse_args()
    build()
    from cranefmu.studies import load_study, make_client
    tmp = tempfile.mkdtemp(prefix="bench_studies_")
    load0 = os.getloadavg()
    study_file = nominal_study_file(args.cases, tmp)
    warm_file = nominal_study_file(2, tmp)
    study, warm = load_study(study_file), load_study(warm_file)
    cases = study.cases
    fcases = cases[: args.fmpy_cases]

    res = {k: [] for k in ("n1", "n1_case", "n1_cpu", "n2", "f1", "f1_case", "f2", "plain", "d1", "d2", "start1", "start2",
                           "n2_cpu", "plain_cpu", "d1_cpu", "d2_cpu", "f1_cpu", "saved", "saved_cpu", "idle1", "idle2", "b1", "b1_cpu", "b2", "b2_cpu")}
    try:
        for rep in range(args.repeats):
            # interleaved, so that the load of the other users of the machine hits all alike
            w, med, cpu = native_serial(cases)
            res["n1"].append(w); res["n1_case"].append(med); res["n1_cpu"].append(cpu)
            for key, fn, a in (("n2", native_parallel, (cases, 2)), ("plain", plain_loop, (study,)),
                               ("saved", plain_saving_loop, (study, tmp, f"saved_{rep}"))):
                wall, cpu = fn(*a)
                res[key].append(wall)
                res[key + "_cpu"].append(cpu / len(cases))
            for n in (1, 2):
                # a cluster only while it is measured: the CPU of the process tree is then its own
                t0 = time.perf_counter()
                client = make_client(n_workers=n)
                res[f"start{n}"].append(time.perf_counter() - t0)
                try:
                    dask_run(warm, client, tmp, f"warm{n}")  # every worker starts its study_worker
                    c0, t0 = tree_cpu(), time.perf_counter()
                    time.sleep(5.0)   # the cluster's own background: event loops, heartbeats
                    res[f"idle{n}"].append((tree_cpu() - c0) / (time.perf_counter() - t0))
                    wall, cpu = dask_run(study, client, tmp, f"d{n}_{rep}")
                    res[f"d{n}"].append(wall)
                    res[f"d{n}_cpu"].append(cpu / len(cases))
                    wall, cpu = dask_batched(study, client, tmp, f"b{n}_{rep}", BATCH)
                    res[f"b{n}"].append(wall)
                    res[f"b{n}_cpu"].append(cpu / len(cases))
                finally:
                    cluster = getattr(client, "cluster", None)
                    client.close()
                    if cluster is not None:
                        cluster.close()
            (w, med), cpu = timed(fmpy_serial, fcases)
            res["f1"].append(w); res["f1_case"].append(med); res["f1_cpu"].append(cpu / (len(fcases) + 1))
            res["f2"].append(fmpy_parallel(fcases, 2))
            print(f"repeat {rep + 1}/{args.repeats} done", file=sys.stderr)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    load1 = os.getloadavg()
    med = {k: statistics.median(v) for k, v in res.items() if v}
    N, M = args.cases, args.fmpy_cases
    per_min = lambda n, wall: 60.0 * n / wall  # noqa: E731
    lines = [
        f"# Design-study throughput (benches/bench_studies.py)",
        "",
        f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, {platform.node()}, {os.cpu_count()} CPUs, "
        f"load average {load0[0]:.1f} at the start, {load1[0]:.1f} at the end (shared machine); "
        f"medians of {args.repeats} interleaved repeats; seed-003 nominal case: 300 s, Gauss-Seidel 10 ms, "
        f"recorded every 10 ms ({len(cases[0]['record'])} channels).",
        "",
        "| path | workers | cases | wall [s] | cases per minute | per case |",
        "|---|---:|---:|---:|---:|---|",
        f"| native | 1 | {N} | {med['n1']:.2f} | {per_min(N, med['n1']):.0f} | wall {med['n1_case'] * 1e3:.1f} ms (median), "
        f"worker CPU {med['n1_cpu'] * 1e3:.1f} ms |",
        f"| native | 2 | {N} | {med['n2']:.2f} | {per_min(N, med['n2']):.0f} | speed-up {med['n1'] / med['n2']:.2f} x |",
        f"| fmpy | 1 | {M} | {med['f1']:.2f} | {per_min(M, med['f1']):.1f} | wall {med['f1_case']:.2f} s (median) |",
        f"| fmpy | 2 | {M} | {med['f2']:.2f} | {per_min(M, med['f2']):.1f} | speed-up {med['f1'] / med['f2']:.2f} x |",
        "",
        f"Native path on an idle machine, from the worker's CPU time: {120.0 / med['n1_cpu']:.0f} cases per minute on 2 cores "
        f"({60.0 / med['n1_cpu']:.0f} per core); native / fmpy per case (1 worker): {med['f1_case'] / med['n1_case']:.0f} x.",
        "",
        "| runner | workers | cases | wall [s] | cases per minute | wall overhead vs. the plain loop | CPU per case (all processes) | CPU overhead |",
        "|---|---:|---:|---:|---:|---|---:|---:|",
        f"| plain loop of run_case (native) | 1 | {N} | {med['plain']:.2f} | {per_min(N, med['plain']):.0f} | — | {med['plain_cpu'] * 1e3:.1f} ms | — |",
        f"| the same loop, saving as run_study does | 1 | {N} | {med['saved']:.2f} | {per_min(N, med['saved']):.0f} | "
        f"{100 * (med['saved'] / med['plain'] - 1):+.1f} % | {med['saved_cpu'] * 1e3:.1f} ms | {100 * (med['saved_cpu'] / med['plain_cpu'] - 1):+.1f} % |",
        f"| run_study on Dask | 1 | {N} | {med['d1']:.2f} | {per_min(N, med['d1']):.0f} | {100 * (med['d1'] / med['plain'] - 1):+.1f} % | "
        f"{med['d1_cpu'] * 1e3:.1f} ms | {100 * (med['d1_cpu'] / med['plain_cpu'] - 1):+.1f} % |",
        f"| run_study on Dask | 2 | {N} | {med['d2']:.2f} | {per_min(N, med['d2']):.0f} | "
        f"{100 * (2 * med['d2'] / med['plain'] - 1):+.1f} % against half the plain loop (speed-up {med['plain'] / med['d2']:.2f} x) | "
        f"{med['d2_cpu'] * 1e3:.1f} ms | {100 * (med['d2_cpu'] / med['plain_cpu'] - 1):+.1f} % |",
        f"| Dask, {BATCH} cases per task (bench variant of run_study) | 1 | {N} | {med['b1']:.2f} | {per_min(N, med['b1']):.0f} | "
        f"{100 * (med['b1'] / med['plain'] - 1):+.1f} % | {med['b1_cpu'] * 1e3:.1f} ms | {100 * (med['b1_cpu'] / med['plain_cpu'] - 1):+.1f} % |",
        f"| Dask, {BATCH} cases per task (bench variant of run_study) | 2 | {N} | {med['b2']:.2f} | {per_min(N, med['b2']):.0f} | "
        f"{100 * (2 * med['b2'] / med['plain'] - 1):+.1f} % against half the plain loop (speed-up {med['plain'] / med['b2']:.2f} x) | "
        f"{med['b2_cpu'] * 1e3:.1f} ms | {100 * (med['b2_cpu'] / med['plain_cpu'] - 1):+.1f} % |",
        "",
        f"Dask itself (run_study against the saving loop): {100 * (med['d1'] / med['saved'] - 1):+.1f} % wall, "
        f"{100 * (med['d1_cpu'] / med['saved_cpu'] - 1):+.1f} % CPU on 1 worker; 2 workers against half the saving loop: "
        f"{100 * (2 * med['d2'] / med['saved'] - 1):+.1f} % wall.",
        "",
        f"An idle cluster of 1 / 2 workers burns {med['idle1']:.3f} / {med['idle2']:.3f} CPU-s per second (event loops, "
        f"heartbeats): {med['idle1'] * med['d1'] / N * 1e3:.1f} / {med['idle2'] * med['d2'] / N * 1e3:.1f} ms per case at these walls, "
        f"so the per-task CPU of Dask (beyond the saving loop and that background) is "
        f"{(med['d1_cpu'] - med['saved_cpu']) * 1e3 - med['idle1'] * med['d1'] / N * 1e3:.1f} / "
        f"{(med['d2_cpu'] - med['saved_cpu']) * 1e3 - med['idle2'] * med['d2'] / N * 1e3:.1f} ms per case.",
        "",
        f"Cluster start-up (LocalCluster, not in the walls above): {med['start1']:.1f} s with 1 worker, {med['start2']:.1f} s with 2. "
        f"Plain loop per case: {med['plain'] / N * 1e3:.1f} ms (native run + metrics + trace); "
        f"bare NativeWorker.run: {med['n1'] / N * 1e3:.1f} ms. CPU per case of all processes: native 2 workers "
        f"{med['n2_cpu'] * 1e3:.1f} ms, fmpy 1 worker {med['f1_cpu']:.2f} s.",
        "",
        "Raw walls [s]: " + "; ".join(f"{k} {', '.join(f'{x:.2f}' for x in v)}" for k, v in res.items() if v and not k.endswith(("_case", "_cpu"))),
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.md:
        with open(args.md, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
