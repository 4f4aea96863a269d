"""``cranefmu``: run design studies on Dask and write their reports.

    cranefmu run STUDY.toml [--out DIR] [--scheduler tcp://HOST:8786] [--workers N] [--resume]
                            [--path native|fmpy] [--no-progress]
    cranefmu check STUDY.toml          read and check a study file, list its cases; runs nothing
    cranefmu report DIR [--out DOCDIR] one static HTML page for the study results in DIR
"""

from __future__ import annotations

import argparse
import os
import sys


def _parser():
    ap = argparse.ArgumentParser(prog="cranefmu", description="Design studies of the crane FMU pairs on Dask, and their reports.")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run every case of a study file (a local Dask cluster, or --scheduler)")
    r.add_argument("study", help="study file, e.g. studies/seed003_joint_positions.toml")
    r.add_argument("--out", help="results folder (default: results/studies/<study name>)")
    r.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://HOST:8786 (default: a local cluster)")
    r.add_argument("--workers", type=int, help="worker processes of the local cluster (default: one per core)")
    r.add_argument("--resume", action="store_true", help="continue an interrupted study: skip the cases already saved in --out")
    r.add_argument("--overwrite", action="store_true", help="delete the results of an earlier run in --out first")
    r.add_argument("--path", choices=["native", "fmpy"], help="run path (default: the study file's [master] path)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    c = sub.add_parser("check", help="read and check a study file and list its cases; runs nothing")
    c.add_argument("study")
    p = sub.add_parser("report", help="write the HTML page of a results folder")
    p.add_argument("results", help="results folder written by `cranefmu run`")
    p.add_argument("--out", default=None, help="folder for the page (default: docs/studies)")
    return ap


def main(argv=None) -> int:
    a = _parser().parse_args(argv)
    from .studies import StudyError, load_study, run_study
    try:
        if a.cmd == "check":
            s = load_study(a.study)
            print(f"{s.name}: {len(s.cases)} cases, {s.master['scheme']} {s.master['step']:g} s, path {s.master['path']}, "
                  f"metrics {', '.join(s.metrics)}")
            for c in s.cases:
                print(f"  {c['id']:4d} {c['name']}: " + ", ".join(f"{k} = {v:.6g}" for k, v in c["varied"].items()))
            return 0
        if a.cmd == "run":
            s = load_study(a.study)
            out = a.out or os.path.join("results", "studies", s.name)
            if a.overwrite and a.resume:
                raise StudyError("--overwrite and --resume exclude each other")
            if a.overwrite:
                from .studies import clear_results
                clear_results(out)
            path = run_study(s, out, scheduler=a.scheduler, n_workers=a.workers, resume=a.resume, progress=not a.no_progress, path=a.path)
            import pyarrow.parquet as pq
            t = pq.read_table(path)
            st = t.column("status").to_pylist()
            print(f"wrote {path}: {t.num_rows} cases, {st.count('ok')} ok, {t.num_rows - st.count('ok')} failed")
            return 0 if st.count("ok") == t.num_rows else 3
        if a.cmd == "report":
            from .report import write_report
            page = write_report(a.results, a.out or os.path.join("docs", "studies"))
            print(f"wrote {page}")
            return 0
    except StudyError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    return 1


if __name__ == "__main__":
    sys.exit(main())
