#!/usr/bin/env python3
"""Python-side benchmarks, all in ONE run (ratios within the run are what is meaningful):

(a) the monolithic SciPy model of seed 003 (benches/seed003_scipy.py, solve_ivp Radau and
    LSODA) against the crate's monolithic reference (``reference`` binary, Rust Rosenbrock23) at
    EQUAL accuracy: both are compared with the tight reference (Rust, rtol 1e-9) on the
    0.01 s output grid, the Rust reference is run at its default benchmark tolerance 1e-6, and
    SciPy's rtol is the loosest of a scan whose errors (max |angle diff| and max |cap pressure
    diff|) are both no larger than the Rust reference's;
(b) the fmpy ``FMU2Slave`` cost per ``doStep`` at 1 ms of each FMU in dist/, next to
    dist/PassThrough.fmu (the floor of the FMI layer + ctypes);
(c) the real-time factor of the seed-003 two-FMU co-simulation through
    python/cranemaster.py ``cosimulate`` (Gauss-Seidel) at 1 ms and 10 ms, 0-30 s.

Writes results/benchmarks_python.md (docs/benchmarks_python.md with --write-docs) and prints
the tables.

    python3 benches/bench_python.py [--quick] [--write-docs]
"""

from __future__ import annotations

import argparse
import datetime
import glob
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "python"))

import seed003_scipy as sp  # noqa: E402
import cranemaster as cm  # noqa: E402

DIST = os.path.join(ROOT, "dist")
REF_BIN = os.path.join(ROOT, "target", "release", "reference")
TMP = tempfile.mkdtemp(prefix="bench_python_")


# ---------------------------------------------------------------------------------------------
# (a) SciPy model vs the crate's reference
# ---------------------------------------------------------------------------------------------
def ensure_reference_binary():
    if not os.path.exists(REF_BIN):
        subprocess.run(["cargo", "build", "--release", "--bin", "reference"], cwd=ROOT, check=True)


def run_reference(rtol, out, dt=0.01, stop=300.0):
    """Run the reference binary; returns (perf_counter wall of the subprocess, printed wall, stdout)."""
    cmd = [REF_BIN, "--stop", str(stop), "--dt", str(dt), "--rtol", repr(rtol), "--out", out]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    printed = float(re.search(r"wall_time ([0-9.eE+-]+) s", r.stdout).group(1))
    return wall, printed, r.stdout


def trivial_subprocess_baseline(n=5):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run(["/bin/true"], check=True)
        ts.append(time.perf_counter() - t0)
    return min(ts)


def errors_vs(ref, t, angle, p3, latch):
    n = len(t)
    assert np.allclose(t, ref["time"][:n], atol=1e-9)
    return dict(
        angle=float(np.max(np.abs(angle - ref["boom.angle"][:n]))),
        p3=float(np.max(np.abs(p3 - ref["cylinder.cap_pressure"][:n]))),
        latch=abs(latch - ref["_latch"]) if latch is not None else math.nan,
        peak=float(np.max(p3)),
    )


def part_a(quick):
    ensure_reference_binary()
    tight_csv = os.path.join(TMP, "ref_1e-9.csv")
    _, _, out = run_reference(1e-9, tight_csv)
    ref = sp.read_csv(tight_csv)
    ref["_latch"] = float(re.search(r"latch_time ([0-9.]+)", out).group(1))
    t_vert_ref = sp.time_to_vertical(ref["time"], ref["boom.angle"])

    # Rust reference at its default benchmark tolerance 1e-6
    base = trivial_subprocess_baseline()
    rust_csv = os.path.join(TMP, "ref_1e-6.csv")
    reps = 3 if quick else 5
    walls, printed = [], []
    for _ in range(reps):
        w, p, out6 = run_reference(1e-6, rust_csv)
        walls.append(w - base)
        printed.append(p)
    r6 = sp.read_csv(rust_csv)
    rust_err = errors_vs(ref, r6["time"], r6["boom.angle"], r6["cylinder.cap_pressure"],
                         float(re.search(r"latch_time ([0-9.]+)", out6).group(1)))
    rust = dict(rtol=1e-6, wall_sub=min(walls), wall_printed=min(printed), err=rust_err,
                steps=re.search(r"steps (\d+) rejected (\d+)", out6).groups())

    # SciPy: rtol scan, pick the loosest at least as accurate as the Rust reference
    scans = {
        "Radau": [1e-4, 5e-5, 3e-5, 2e-5, 1e-5, 5e-6, 3e-6, 2e-6, 1e-6],
        "LSODA": [1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9],
    }
    scipy_rows, chosen, chosen_strict = [], {}, {}
    for method, rtols in scans.items():
        for rtol in rtols:
            t0 = time.perf_counter()
            try:
                t, rows, latch, st = sp.simulate(rtol, method)
            except Exception as e:  # noqa: BLE001
                print(f"  {method} rtol {rtol:g}: failed ({e})")
                continue
            wall = time.perf_counter() - t0
            e = errors_vs(ref, t, rows[:, 0], rows[:, 7], latch)
            ok = e["angle"] <= rust_err["angle"] and e["p3"] <= rust_err["p3"]
            scipy_rows.append(dict(method=method, rtol=rtol, wall=wall, err=e, st=st, ok=ok,
                                   t_vert=sp.time_to_vertical(t, rows[:, 0])))
            print(f"  {method} rtol {rtol:g}: {wall:.2f} s, err angle {e['angle']:.2e} rad, "
                  f"p3 {e['p3'] / 1e6:.2e} MPa {'(<= Rust 1e-6)' if ok else ''}")
            strict = ok and e["latch"] <= rust_err["latch"]
            scipy_rows[-1]["strict"] = strict
            if ok and method not in chosen:
                chosen[method] = scipy_rows[-1]
            if strict:
                chosen_strict[method] = scipy_rows[-1]
            if method in chosen and (strict or method == "LSODA"):
                break
    # time the chosen settings again (best of a few)
    for method, row in chosen.items():
        ws = [row["wall"]]
        for _ in range(1 if quick else 2):
            t0 = time.perf_counter()
            sp.simulate(row["rtol"], method)
            ws.append(time.perf_counter() - t0)
        row["wall_best"] = min(ws)
    # agreement of the SciPy model with the tight Rust reference, both tight
    t, rows, latch, st = sp.simulate(1e-8, "Radau")
    agree = sp.compare(t, rows, latch, ref)
    agree["latch_ref"] = ref["_latch"]
    return dict(ref=ref, t_vert_ref=t_vert_ref, rust=rust, scipy_rows=scipy_rows, chosen=chosen,
                chosen_strict=chosen_strict, baseline=base, agree=agree)


# ---------------------------------------------------------------------------------------------
# (b) fmpy doStep cost per FMU
# ---------------------------------------------------------------------------------------------
N_STEPS = {"CraneLuffingMechanics": 300, "SlewingCraneMechanics": 1000}
N_DEFAULT = 5000


# The native benchmark's plausible constant inputs (src/bin/bench.rs, Stepper::new): the static
# holding force where the FMU computes one, else typical values.
PLAUSIBLE = {"cylinder.velocity": 0.005, "motor.speed": 10.0, "motor.torque": 50.0, "u": 1.0}


def time_do_step(path, n, step=1e-3):
    s = cm.Slave(path, "bench")
    try:
        f = s.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        inputs = dict(PLAUSIBLE)
        hold = "cylinder.initial_force"
        inputs["cylinder.force"] = s.get([hold])[hold] if hold in s.vars else 3.0e5
        s.set_by_name({k: x for k, x in inputs.items() if k in s.inputs})
        t = 0.0
        for _ in range(max(10, n // 10)):  # warm-up steps outside the timing
            f.doStep(t, step)
            t += step
        t0 = time.perf_counter()
        for _ in range(n):
            f.doStep(t, step)
            t += step
        return (time.perf_counter() - t0) / n
    finally:
        s.free()


def part_b(quick):
    paths = sorted(glob.glob(os.path.join(DIST, "*.fmu")))
    pt = os.path.join(DIST, "PassThrough.fmu")
    scale = 0.4 if quick else 1.0
    pass_runs = [time_do_step(pt, int(N_DEFAULT * scale))]
    rows = []
    for p in paths:
        name = os.path.splitext(os.path.basename(p))[0]
        if name == "PassThrough":
            continue
        n = max(50, int(N_STEPS.get(name, N_DEFAULT) * scale))
        rows.append(dict(name=name, n=n, us=time_do_step(p, n) * 1e6))
        pass_runs.append(time_do_step(pt, int(N_DEFAULT * scale)))  # interleaved floor
    pt_us = statistics.median(pass_runs) * 1e6
    return dict(rows=rows, pass_us=pt_us, pass_runs=[x * 1e6 for x in pass_runs],
                pass_n=int(N_DEFAULT * scale))


# ---------------------------------------------------------------------------------------------
# (c) co-simulation real-time factor
# ---------------------------------------------------------------------------------------------
# every seed system: (mechanics, drive, simulated span [s]); spans shorter than the native
# benchmark's where fmpy is slow, the real-time factor is per simulated second anyway
PAIRS = [("AugerLuffingMechanics", "AugerLuffingDrive", 30.0),
         ("CraneLuffingMechanics", "CraneLuffingDrive", 2.0),
         ("SlewingCraneMechanics", "SlewingCraneDrive", 2.0),
         ("PileLuffingMechanics", "PileLuffingDrive", 10.0)]


def part_c(quick):
    out = []
    for mname, dname, stop in PAIRS:
        if not (os.path.exists(cm.fmu_path(mname)) and os.path.exists(cm.fmu_path(dname))):
            continue
        stop = stop * (0.2 if quick else 1.0)
        for step in (1e-3, 1e-2):
            mech = cm.Slave(cm.fmu_path(mname), "mechanics")
            drive = cm.Slave(cm.fmu_path(dname), "drive")
            try:
                t0 = time.perf_counter()
                try:
                    cm.cosimulate(mech, drive, stop, step, scheme="gauss-seidel", record_every=0.1)
                    ok = True
                except Exception as e:  # noqa: BLE001
                    print(f"  {mname} + {dname} at {step:g} s failed: {e}")
                    ok = False
                wall = time.perf_counter() - t0
            finally:
                mech.free()
                drive.free()
            n = int(round(stop / step))
            out.append(dict(pair=f"{mname} + {dname}", stop=stop, step=step, wall=wall, ok=ok,
                            rtf=stop / wall if ok else math.nan, us_per_step=wall / n * 1e6, n=n))
    return out


def write_summary(path, a, b, c):
    """Key/value lines read by `cargo run --release --bin bench` (merged into docs/benchmarks.md)."""
    L = [f"pass_us {b['pass_us']:.6g}"]
    for r in b["rows"]:
        L.append(f"fmpy_step {r['name']} {r['us']:.6g}")
    for r in c:
        L.append(f"fmpy_rtf {r['pair'].replace(' + ', '+')} {r['step']:g} {r['rtf']:.6g} {r['stop']:g}")
    rust = a["rust"]
    L.append(f"rust_ref {rust['wall_printed']:.6g} {rust['rtol']:g} {rust['err']['angle']:.3g} {rust['err']['p3']:.3g}")
    for m, r in a["chosen"].items():
        e = r["err"]
        L.append(f"scipy {m} {r['rtol']:g} {r['wall_best']:.6g} {e['angle']:.3g} {e['p3']:.3g}")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


# ---------------------------------------------------------------------------------------------
def fmt_tables(a, b, c):
    L = []
    rust, ch = a["rust"], a["chosen"]
    g = a["agree"]
    L.append("### Agreement of the SciPy model with the crate's monolithic reference (both tight)\n")
    L.append("SciPy Radau rtol 1e-8 vs `cargo run --release --bin reference -- --stop 300 --dt 0.01 --rtol 1e-9`, 0.01 s grid. "
             "The post-closure rows (valve closed: t ≥ latch + valve.close_time) are decided by the drive's "
             "mass-conserving cavitation: the trapped cap chamber holds a cavity at the cavitation limit.\n")
    L.append("| quantity | SciPy (Radau 1e-8) | Rust reference (1e-9) | difference |")
    L.append("|---|---|---|---|")
    L.append(f"| valve latch (boom reaches 90°) [s] | {g['latch']:.9f} | {g['latch_ref']:.9f} | {g['latch'] - g['latch_ref']:+.1e} |")
    L.append(f"| time to vertical on the grid (interpolated) [s] | {g['t_vert']:.6f} | {g['t_vert_ref']:.6f} | {g['t_vert'] - g['t_vert_ref']:+.1e} |")
    L.append(f"| peak cap pressure [MPa] | {g['peak_p3'] / 1e6:.6f} | {g['peak_p3_ref'] / 1e6:.6f} | {(g['peak_p3'] - g['peak_p3_ref']) / 1e6:+.1e} |")
    L.append(f"| final angle at 300 s [deg] | {math.degrees(g['final_angle']):.6f} | {math.degrees(g['final_angle_ref']):.6f} | {math.degrees(g['final_angle'] - g['final_angle_ref']):+.1e} |")
    L.append(f"| max \\|angle difference\\| over 0-300 s | | | {g['max_dangle']:.1e} rad ({math.degrees(g['max_dangle']):.1e}°) |")
    L.append(f"| max \\|cap pressure difference\\| over 0-300 s | | | {g['max_dp3'] / 1e6:.1e} MPa |")
    L.append(f"| max \\|rod pressure difference\\| over 0-300 s | | | {g['max_dp4'] / 1e6:.1e} MPa |")
    L.append(f"| rod-pressure peak after closing [MPa] | {g['rod_peak'] / 1e6:.6f} | {g['rod_peak_ref'] / 1e6:.6f} | {(g['rod_peak'] - g['rod_peak_ref']) / 1e6:+.1e} |")
    L.append(f"| trapped cap pressure, last 20 s [MPa] | {g['cap_hold'] / 1e6:.6f} | {g['cap_hold_ref'] / 1e6:.6f} | {(g['cap_hold'] - g['cap_hold_ref']) / 1e6:+.1e} |")
    L.append(f"| rod pressure, last 20 s [MPa] | {g['rod_hold'] / 1e6:.6f} | {g['rod_hold_ref'] / 1e6:.6f} | {(g['rod_hold'] - g['rod_hold_ref']) / 1e6:+.1e} |")
    L.append("")
    L.append("### (a) Monolithic seed-003 model, 0-300 s: SciPy vs the crate's reference at equal accuracy\n")
    L.append("Errors against the crate's tight reference (Rust Rosenbrock23, rtol 1e-9) on the 0.01 s "
             "output grid; SciPy rtol = loosest of the scan whose max angle error and max cap-pressure "
             "error are both at most those of the Rust reference at rtol 1e-6. SciPy figures include "
             "filling the 30001-point grid from the dense output.\n")
    L.append("| solver | rtol | wall [s] | max \\|Δθ\\| [rad] | max \\|Δp_cap\\| [MPa] | \\|Δt_latch\\| [s] | peak p_cap [MPa] | steps | wall / Rust |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    rw = rust["wall_printed"]
    e = rust["err"]
    L.append(f"| Rust `reference` (Rosenbrock23) | 1e-6 | {rw:.3f} (subprocess − baseline: {rust['wall_sub']:.3f}) "
             f"| {e['angle']:.2e} | {e['p3'] / 1e6:.2e} | {e['latch']:.1e} | {e['peak'] / 1e6:.4f} | {rust['steps'][0]} | 1 |")
    for m in ("Radau", "LSODA"):
        if m not in ch:
            L.append(f"| SciPy solve_ivp {m} | — | no rtol of the scan reached the Rust accuracy | | | | | | |")
            continue
        r = ch[m]
        e = r["err"]
        L.append(f"| SciPy solve_ivp {m} | {r['rtol']:g} | {r['wall_best']:.3f} | {e['angle']:.2e} | {e['p3'] / 1e6:.2e} "
                 f"| {e['latch']:.1e} | {e['peak'] / 1e6:.4f} | {r['st']['nsteps']} | {r['wall_best'] / rw:.0f}× |")
    for m in ("Radau", "LSODA"):
        r = a["chosen_strict"].get(m)
        if r is not None and r is not ch.get(m):
            e = r["err"]
            L.append(f"| SciPy {m}, also latch-time error ≤ Rust's | {r['rtol']:g} | {r['wall']:.3f} (single run) | {e['angle']:.2e} | {e['p3'] / 1e6:.2e} "
                     f"| {e['latch']:.1e} | {e['peak'] / 1e6:.4f} | {r['st']['nsteps']} | {r['wall'] / rw:.0f}× |")
    L.append(f"\nTight reference: latch (time to vertical) {a['ref']['_latch']:.6f} s, peak cap pressure "
             f"{a['ref']['cylinder.cap_pressure'].max() / 1e6:.6f} MPa. The Rust wall time is the one the binary "
             f"prints (integration only, best of several runs); the subprocess time minus a trivial-subprocess "
             f"baseline ({a['baseline'] * 1e3:.1f} ms) also includes writing the CSV. Both fill the 0.01 s output "
             f"grid from their integrator's dense output (Rust: the ode23s interpolant).\n")
    L.append("SciPy rtol scan (single runs):\n")
    L.append("| method | rtol | wall [s] | max \\|Δθ\\| [rad] | max \\|Δp_cap\\| [MPa] | \\|Δt_latch\\| [s] | steps | nfev | as accurate as Rust 1e-6 |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for r in a["scipy_rows"]:
        e = r["err"]
        L.append(f"| {r['method']} | {r['rtol']:g} | {r['wall']:.2f} | {e['angle']:.2e} | {e['p3'] / 1e6:.2e} | {e['latch']:.1e} "
                 f"| {r['st']['nsteps']} | {r['st']['nfev']} | {('yes, incl. latch' if r.get('strict') else 'yes') if r['ok'] else 'no'} |")
    L.append("\n### (b) fmpy `FMU2Slave.doStep` at 1 ms, standalone FMUs (the native benchmark's plausible constant inputs)\n")
    L.append(f"PassThrough (y = u) measured {len(b['pass_runs'])} times interleaved with the others, "
             f"{b['pass_n']} steps each: " + ", ".join(f"{x:.2f}" for x in b["pass_runs"]) + " µs; median used. The FMUs run alone (no partner) with the same constant inputs as the native benchmark (holding force, piston velocity 5 mm/s, motor speed 10 rad/s, motor torque 50 N·m, u = 1, where the FMU has that input), after warm-up steps; in a coupled run the cost differs (see (c)).\n")
    L.append("| FMU | steps | µs / doStep | ratio to PassThrough | above PassThrough [µs] |")
    L.append("|---|---|---|---|---|")
    L.append(f"| PassThrough | {b['pass_n']} | {b['pass_us']:.2f} | 1.0 | 0 |")
    for r in b["rows"]:
        L.append(f"| {r['name']} | {r['n']} | {r['us']:.2f} | {r['us'] / b['pass_us']:.1f} | {r['us'] - b['pass_us']:.2f} |")
    L.append("\n### (c) Two-FMU co-simulations through `python/cranemaster.py cosimulate` (Gauss-Seidel)\n")
    L.append("Every seed system from t = 0, all outputs recorded every 0.1 s; real-time factor "
             "= simulated time / wall time (> 1: faster than real time).\n")
    L.append("| system | communication step | simulated [s] | steps | wall [s] | real-time factor | µs per communication step |")
    L.append("|---|---|---|---|---|---|---|")
    for r in c:
        rtf = f"{r['rtf']:.1f}" if r["ok"] else "failed"
        L.append(f"| {r['pair']} | {r['step'] * 1e3:g} ms | {r['stop']:g} | {r['n']} | {r['wall']:.2f} | {rtf} | {r['us_per_step']:.1f} |")
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer repeats and steps")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "benchmarks_python.md"),
                    help="where the details go (default results/; docs/benchmarks_python.md with --write-docs)")
    ap.add_argument("--write-docs", action="store_true", help="write docs/benchmarks_python.md (a committed file)")
    ap.add_argument("--summary", help="also write key/value lines for the Rust bench (bin bench)")
    args = ap.parse_args()
    if args.write_docs:
        args.out = os.path.join(ROOT, "docs", "benchmarks_python.md")
    t_start = time.perf_counter()
    print("(a) SciPy vs reference ...", flush=True)
    a = part_a(args.quick)
    print("(b) fmpy doStep ...", flush=True)
    b = part_b(args.quick)
    print("(c) co-simulation ...", flush=True)
    c = part_c(args.quick)
    tables = fmt_tables(a, b, c)
    if args.summary:
        write_summary(args.summary, a, b, c)
    import fmpy
    import scipy
    head = [
        "# Python-side benchmarks",
        "",
        f"Date: {datetime.date.today().isoformat()}. Generated by `python3 benches/bench_python.py` "
        f"({time.perf_counter() - t_start:.0f} s) on {platform.machine()}, Python {platform.python_version()}, "
        f"NumPy {np.__version__}, SciPy {scipy.__version__}, fmpy {fmpy.__version__}.",
        "",
        "**Note:** the machine has 2 cores shared with other developers, so absolute times vary "
        "from run to run; the figures that carry over are the ratios within this one run "
        "(SciPy vs Rust at equal accuracy, each FMU vs PassThrough). The seed-003 SciPy model is "
        "`benches/seed003_scipy.py` (same equations, parameters, initial state and valve latch as "
        "`src/reference.rs`, including the drive's mass-conserving cavitation and the mechanics' "
        "calculated stroke; the latch is a solve_ivp terminal event).",
        "",
        "",
    ]
    text = "\n".join(head) + tables
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write(text)
    print()
    print(tables)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
