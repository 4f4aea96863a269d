#!/usr/bin/env python3
"""Coupling-error study of the seed-003 two-FMU co-simulation against the monolithic reference.

    python3 scripts/coupling_study.py [--fmu-dir dist] [--build] [--out-md docs/coupling_study.md]
                                      [--out-png docs/coupling_study.png] [--jobs 3] [--quick]
                                      [--report-only] [--zc-sweep]

The mechanics FMU and the drive FMU are coupled by python/cranemaster.py ``cosimulate`` with
every scheme (jacobi, gauss-seidel, jacobi-extrapolated, gauss-seidel-interpolated, iterative,
iterative-implicit, tlm) for communication steps 0.1 ... 20 ms (40 ms: stability probe) and compared
with ``cargo run --release --bin reference`` (both FMUs' equations in one 8-state ODE,
Rosenbrock 2(3) at rtol 1e-9, valve latch located in continuous time).

Two windows:
* ``window``: 0-20 s (lift-off transient and the start of the lift), every step and scheme;
  this is where the convergence orders are measured.
* ``full``: 0-300 s (lift, valve closure at 90 deg, settling), steps >= 1 ms only (the
  sub-millisecond runs would take minutes each through fmpy).

Metrics of one run (all against the reference sampled at the same communication points):
* max |boom angle error| [deg];
* relative error of the peak cap pressure and of the peak joint-A force (peak over the
  communication points of the co-simulation vs the reference at the same instants);
* time to vertical (first crossing of valve.close_angle, linear between communication points)
  and its error against the reference latch time (full window only);
* interface energy residual |W_drive - W_mech| / |W_ref|: W_mech = sum F_held * dx (exact
  for the mechanics, whose force input is held over the step), W_drive = sum v_held *
  integral F_drive dt (trapezoidal in the drive's chamber force between communication points,
  friction with the held velocity), W_ref = integral F v dt of the reference;
* pointwise and RMS errors of the cap pressure p3, the rod pressure p4 and the joint-A force F_A:
  max over the communication points of |x - x_ref| and sqrt(mean((x - x_ref)^2)), each divided by
  the reference's peak |x_ref| in the window (a peak can agree while the curve is shifted in time);
* CPU time per simulated second (cost), from separate runs without per-step recording (0-2 s).

A run counts as "within 1 %" when the angle error (1 % of the angle range), the peak cap pressure
and peak joint-A force, the energy residual and the pointwise errors of p3, p4 and F_A are all
within 1 %.

The report goes to results/coupling/ unless --write-docs is given (then docs/coupling_study.md
and docs/coupling_study.png are rewritten).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
import cranemaster  # noqa: E402

MECH = "AugerLuffingMechanics"
DRIVE = "AugerLuffingDrive"
SCHEMES = ("jacobi", "gauss-seidel", "jacobi-extrapolated", "gauss-seidel-interpolated", "iterative",
           "iterative-implicit", "tlm")
# Input ramps over a step: start value of the velocity the drive gets (Gauss-Seidel holds the
# new velocity v_k+1; every other force/velocity scheme starts its ramp at v_k).
VELOCITY_HELD_NEW = ("gauss-seidel",)
STEPS = (1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2)
# Beyond the study's range: only to locate the Gauss-Seidel stability limit (cheap).
PROBE_STEPS = (4e-2,)
WINDOW = 20.0
FULL = 300.0
# Reference output grids: every communication point of every run is a grid point.
WINDOW_DT = 1e-4
FULL_DT = 1e-3
DIVERGED_ANGLE = 2.5  # rad: a boom angle beyond this (143 deg) is a blown-up co-simulation
# A run that strays this far from the reference has lost stability (growing oscillation),
# it is not merely inaccurate: boom angle off by more than 1 deg, or a peak off by more than 50 %.
DIVERGED_ERROR = 1.0  # deg
DIVERGED_PEAK = 0.5


# ------------------------------------------------------------------------------------------
# Reference


@dataclass
class Reference:
    t: np.ndarray
    cols: dict
    latch_time: float | None
    dt: float
    wall: float

    def at(self, name: str, times: np.ndarray) -> np.ndarray:
        idx = np.rint(times / self.dt).astype(int)
        if np.any(np.abs(idx * self.dt - times) > 1e-9 * max(1.0, times[-1])):
            raise ValueError("communication points are not on the reference grid")
        return self.cols[name][idx]

    def work(self) -> float:
        """Integral of F v dt [J] (trapezoidal on the reference grid)."""
        p = self.cols["cylinder.force"] * self.cols["cylinder.velocity"]
        return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(self.t)))


def load_reference(path: Path, latch_time: float | None, dt: float, wall: float = float("nan")) -> Reference:
    with open(path) as f:
        names = f.readline().strip().split(",")
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    cols = {n: a[:, i] for i, n in enumerate(names)}
    return Reference(cols["time"], cols, latch_time, dt, wall)


def run_reference(stop: float, dt: float, out: Path, rtol: float = 1e-9, env: dict | None = None) -> Reference:
    """Run `cargo run --release --bin reference` and load its CSV."""
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = ["cargo", "run", "--release", "--quiet", "--bin", "reference", "--", "--stop", repr(stop), "--dt", repr(dt),
           "--rtol", repr(rtol), "--out", str(out)]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr[-4000:]}")
    latch = None
    for line in r.stdout.splitlines():
        if line.startswith("latch_time") and "none" not in line:
            latch = float(line.split()[1])
        if line.startswith("wall_time"):
            wall = float(line.split()[1])
    return load_reference(out, latch, dt, wall)


# ------------------------------------------------------------------------------------------
# Co-simulation


@dataclass
class Run:
    step: float
    scheme: str
    stop: float
    diverged: bool = False
    message: str = ""
    wall: float = float("nan")
    wall_per_sim_s: float = float("nan")
    metrics: dict = field(default_factory=dict)


# What the metrics need (recording every output at every step would cost as much as the steps).
RECORD = ("boom.angle", "cylinder.cap_pressure", "cylinder.rod_pressure", "jointA.force", "cylinder.force",
          "cylinder.position", "cylinder.velocity", "interface.force", "interface.velocity",
          "tlm.wave_to_mechanics", "tlm.wave_to_drive")
BLOWN_UP_PRESSURE = 4e7  # Pa: a cap pressure beyond 40 MPa (1.6 x the relief setting) is a blow-up


def cosim(fmu_dir: Path, stop: float, step: float, scheme: str, record_every_step: bool = True, cpu: list | None = None):
    """One coupled run; returns (result, drive parameters, diverged, message, wall). The CPU time
    of this process for the run (FMUs included: they run in-process) is appended to `cpu`."""
    mech = cranemaster.Slave(str(fmu_dir / (MECH + ".fmu")))
    drive = cranemaster.Slave(str(fmu_dir / (DRIVE + ".fmu")))
    params = {}
    diverged, message, res = False, "", None
    try:
        t0 = time.perf_counter()
        c0 = time.process_time()
        res = cranemaster.cosimulate(
            mech, drive, stop, step, scheme=scheme, record_every=step if record_every_step else stop,
            record_names=RECORD,
            stop_when=lambda row: not (abs(row["boom.angle"]) < DIVERGED_ANGLE and math.isfinite(row["cylinder.force"])
                                       and row["cylinder.cap_pressure"] < BLOWN_UP_PRESSURE))
        wall = time.perf_counter() - t0
        if cpu is not None:
            cpu.append(time.process_time() - c0)
        params = drive.get(["cylinder.friction", "cylinder.piston_diameter", "cylinder.rod_diameter", "valve.close_angle"])
        if res.time[-1] < stop * (1 - 1e-9):
            diverged, message = True, f"blew up at t = {res.time[-1]:.3f} s"
    except Exception as e:  # an FMU that gives up (step discarded / error) ends the run
        wall = time.perf_counter() - t0
        diverged, message = True, f"FMU failed: {e}"
    finally:
        mech.free()
        drive.free()
    return res, params, diverged, message, wall


def crossing_time(t: np.ndarray, y: np.ndarray, level: float) -> float:
    hit = np.nonzero(y >= level)[0]
    if hit.size == 0:
        return float("nan")
    k = int(hit[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]))


def metrics(res: cranemaster.Result, params: dict, ref: Reference, scheme: str, step: float) -> dict:
    t = res.time
    ang, ang_ref = res["boom.angle"], ref.at("boom.angle", t)
    p3, p3_ref = res["cylinder.cap_pressure"], ref.at("cylinder.cap_pressure", t)
    ja, ja_ref = res["jointA.force"], ref.at("jointA.force", t)
    m = {
        "angle_err_deg": float(np.degrees(np.max(np.abs(ang - ang_ref)))),
        "angle_ref_max_deg": float(np.degrees(np.max(np.abs(ang_ref)))),
        "final_angle_rel": float(abs(ang[-1] - ang_ref[-1]) / abs(ang_ref[-1])),
        "p3_peak": float(p3.max()),
        "p3_peak_ref": float(p3_ref.max()),
        "ja_peak": float(ja.max()),
        "ja_peak_ref": float(ja_ref.max()),
    }
    m["p3_peak_rel"] = (m["p3_peak"] - m["p3_peak_ref"]) / m["p3_peak_ref"]
    m["ja_peak_rel"] = (m["ja_peak"] - m["ja_peak_ref"]) / m["ja_peak_ref"]
    close = params["valve.close_angle"]
    m["t90"] = crossing_time(t, ang, close)
    m["t90_err"] = m["t90"] - ref.latch_time if (ref.latch_time is not None and math.isfinite(m["t90"])) else float("nan")
    w_mech, w_drive = interface_work(res, params, scheme)
    n_ref = int(round(t[-1] / ref.dt))
    pr = ref.cols["cylinder.force"][: n_ref + 1] * ref.cols["cylinder.velocity"][: n_ref + 1]
    w_ref = float(np.sum(0.5 * (pr[1:] + pr[:-1]) * np.diff(ref.t[: n_ref + 1])))
    m.update(w_mech=w_mech, w_drive=w_drive, w_ref=w_ref, energy_rel=abs(w_drive - w_mech) / abs(w_ref))
    m["work_rel"] = (w_mech - w_ref) / w_ref
    # Pointwise (max over time) and RMS errors, relative to the reference's peak in the window.
    for key, name in POINTWISE.items():
        x, xr = res[name], ref.at(name, t)
        scale = float(np.max(np.abs(xr)))
        m[f"{key}_max_err"] = float(np.max(np.abs(x - xr))) / scale
        m[f"{key}_rms_err"] = float(np.sqrt(np.mean((x - xr) ** 2))) / scale
        m[f"{key}_max_err_t"] = float(t[np.argmax(np.abs(x - xr))])
    return m


# Signals whose pointwise and RMS errors are measured (metric key prefix -> recorded name).
POINTWISE = {"p3": "cylinder.cap_pressure", "p4": "cylinder.rod_pressure", "ja": "jointA.force"}


def pointwise_worst(m: dict) -> float:
    """Largest pointwise error of p3, p4, F_A (relative to each reference peak); nan for runs
    saved before these metrics existed."""
    return max(m.get(f"{k}_max_err", float("nan")) for k in POINTWISE)


def _lin_product(a0, a1, b0, b1, h):
    """Integral over a step of h of the product of two linear signals a0->a1, b0->b1."""
    da, db = a1 - a0, b1 - b0
    return h * (a0 * b0 + 0.5 * (a0 * db + da * b0) + da * db / 3.0)


def interface_work(res, params: dict, scheme: str):
    """(W_mech, W_drive) [J]: the work the mechanics receives and the drive delivers through the
    interface, each from what that FMU actually used over every step (t_k -> t_k+1).

    Force/velocity schemes: the mechanics is driven with a force that is linear over the step,
    from the drive force read at t_k (cylinder.force[k]) to its own interface.force at t_k+1 (equal
    for zero-order hold, the extrapolated/iterated end value otherwise): W_mech = F_s*dx +
    dF/h * integral(tau*v) (v linear between communication points; exact dx for zero-order hold).
    The drive gets a velocity ramp from v_s (v_k, or v_k+1 for Gauss-Seidel) to its own
    interface.velocity at t_k+1: W_drive = integral((F_chamber - r_f*v_in)*v_in), the chamber force
    linear between communication points.
    TLM: each side from its own force and velocity (interface.force * cylinder.velocity of the
    mechanics, cylinder.force * interface.velocity of the drive), linear over the step; their
    difference contains the energy in flight in the line (bounded, T*(a^2 + b^2)/(4 Zc)).
    """
    t = res.time
    h = np.diff(t)
    v = res["cylinder.velocity"]
    x = res["cylinder.position"]
    f_mech = res["interface.force"]
    v_drive = res["interface.velocity"]
    f_drive = res["cylinder.force"]
    if scheme == "tlm":
        w_mech = float(np.sum(_lin_product(f_mech[:-1], f_mech[1:], v[:-1], v[1:], h)))
        w_drive = float(np.sum(_lin_product(f_drive[:-1], f_drive[1:], v_drive[:-1], v_drive[1:], h)))
        return w_mech, w_drive
    a_cap = math.pi / 4 * params["cylinder.piston_diameter"] ** 2
    a_ann = a_cap - math.pi / 4 * params["cylinder.rod_diameter"] ** 2
    rf = params["cylinder.friction"]
    f_s, f_e = f_drive[:-1], f_mech[1:]
    tau_v = h * h * (v[:-1] / 6.0 + v[1:] / 3.0)
    w_mech = float(np.sum(f_s * np.diff(x) + (f_e - f_s) / h * tau_v))
    v_s = v[1:] if scheme in VELOCITY_HELD_NEW else v[:-1]
    v_e = v_drive[1:]
    chamber = a_cap * res["cylinder.cap_pressure"] - a_ann * res["cylinder.rod_pressure"]
    w_drive = float(np.sum(_lin_product(chamber[:-1], chamber[1:], v_s, v_e, h) - rf * _lin_product(v_s, v_e, v_s, v_e, h)))
    return w_mech, w_drive


def one_run(fmu_dir: Path, ref: Reference, wname: str, stop: float, step: float, scheme: str) -> Run:
    """One co-simulation of the study against the reference of its window."""
    res, params, diverged, message, wall = cosim(fmu_dir, stop, step, scheme)
    run = Run(step, scheme, stop, diverged, message, wall)
    run.metrics["window"] = wname
    if res is not None and hasattr(res, "iterations") and len(res.iterations):
        run.metrics["sweeps"] = float(np.mean(res.iterations))
        run.metrics["unconverged"] = int(res.unconverged)
    if not diverged:
        run.metrics.update(metrics(res, params, ref, scheme, step))
        mm = run.metrics
        if not (mm["angle_err_deg"] < DIVERGED_ERROR and abs(mm["p3_peak_rel"]) < DIVERGED_PEAK):
            run.diverged = True
            run.message = (f"unstable: boom angle off by up to {mm['angle_err_deg']:.3g} deg, "
                           f"peak cap pressure off by {100 * mm['p3_peak_rel']:+.0f} % within 0-{stop:g} s")
    return run


_WORKER_REFS: dict = {}


def _worker_init(ref_paths: dict):
    os.nice(10)
    for k, (path, latch, dt) in ref_paths.items():
        _WORKER_REFS[k] = load_reference(Path(path), latch, dt)


def _worker(args):
    fmu_dir, wname, stop, step, scheme = args
    if wname == "cost":
        return cost_run(Path(fmu_dir), stop, step, scheme)
    return one_run(Path(fmu_dir), _WORKER_REFS[wname], wname, stop, step, scheme)


def cost_stop(step: float, stop: float = 2.0) -> float:
    return min(stop, 0.5) if step < 2e-4 else stop


def cost_run(fmu_dir: Path, stop: float, step: float, scheme: str):
    """CPU seconds per simulated second (and steps of both FMUs per simulated second) of a run
    without per-step recording. CPU time of the process, not wall time: the machine is shared,
    and the FMUs run in-process."""
    cpu = []
    res, _p, diverged, _m, wall = cosim(fmu_dir, stop, step, scheme, record_every_step=False, cpu=cpu)
    sweeps = float(np.mean(res.iterations)) if (res is not None and hasattr(res, "iterations") and len(res.iterations)) else 1.0
    return ("cost", step, scheme, cpu[0] / stop if cpu else float("nan"), diverged, 2 * sweeps / step)


def task_priority(a) -> tuple:
    """Order of the runs: the lift-off window at steps >= 0.5 ms, the cost runs, the full
    scenario from the large steps down, then the 0.1 ms window runs, then the full scenario at
    2 and 1 ms (the most expensive). With --partial every finished run is saved at once, so a
    study cut short still reports everything that ran."""
    _d, wname, stop, step, scheme = a
    if wname == "window" and step >= 5e-4:
        return (0, -step)
    if wname == "cost":
        return (1, -step)
    if wname == "full" and step >= 5e-3:
        return (2, -step)
    if wname == "window":
        return (3, -step)
    return (4, -step)


def _save_partial(path: Path | None, item):
    if path is None:
        return
    with open(path, "a") as f:
        if isinstance(item, tuple):
            f.write(json.dumps({"cost": list(item[1:])}) + "\n")
        else:
            f.write(json.dumps({"run": dataclasses.asdict(item)}) + "\n")


def study(fmu_dir: Path, refs: dict, windows: dict, log=print, jobs: int = 1, ref_paths: dict | None = None,
          cost_steps=(), costs: dict | None = None, partial: Path | None = None) -> list[Run]:
    """All runs of the study (in `jobs` niced worker processes); the cost runs (`cost_steps`)
    go into `costs` {(step, scheme): (cpu s per sim. s, diverged, FMU steps per sim. s)}."""
    tasks = [(str(fmu_dir), wname, stop, step, scheme)
             for wname, (stop, steps) in windows.items() for step in steps for scheme in SCHEMES]
    if cost_steps:
        tasks += [(str(fmu_dir), "cost", cost_stop(step), step, scheme) for step in cost_steps for scheme in SCHEMES]
    tasks.sort(key=task_priority)

    def show(run):
        if isinstance(run, tuple):
            _c, step, scheme, c, div, n = run
            costs[(step, scheme)] = (c, div, n)
            log(f"  cost   {step * 1e3:5.1f} ms {scheme:26s} {c:.3g} CPU s per simulated s{' (diverged)' if div else ''}")
            return False
        if run.diverged:
            log(f"  {run.metrics['window']:6s} {run.step * 1e3:5.1f} ms {run.scheme:26s} DIVERGED ({run.message})  [{run.wall:.1f} s]")
        else:
            mm = run.metrics
            log(f"  {mm['window']:6s} {run.step * 1e3:5.1f} ms {run.scheme:26s} dtheta {mm['angle_err_deg']:.2e} deg  p3 {mm['p3_peak_rel']:+.2e}  "
                f"FA {mm['ja_peak_rel']:+.2e}  t90 {mm['t90']:.3f}  E {mm['energy_rel']:.2e}  [{run.wall:.1f} s]")

    runs = []
    if jobs > 1 and ref_paths:
        from concurrent.futures import ProcessPoolExecutor
        from concurrent.futures import as_completed
        with ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init, initargs=(ref_paths,)) as ex:
            futures = [ex.submit(_worker, t) for t in tasks]
            for fut in as_completed(futures):
                run = fut.result()
                _save_partial(partial, run)
                if show(run) is not False:
                    runs.append(run)
    else:
        for (_d, wname, stop, step, scheme) in tasks:
            run = cost_run(fmu_dir, stop, step, scheme) if wname == "cost" else one_run(fmu_dir, refs[wname], wname, stop, step, scheme)
            _save_partial(partial, run)
            if show(run) is not False:
                runs.append(run)
    return runs


# ------------------------------------------------------------------------------------------
# Analysis and report

METRICS = [("angle_err_deg", "max Δθ [deg]"), ("p3_peak_rel", "peak cap pressure"),
           ("ja_peak_rel", "peak joint-A force"), ("energy_rel", "energy residual")]


def orders(runs: list[Run], window: str, scheme: str, key: str):
    """[(h_small, h_large, ratio, order)] for successive stable steps, and the LS slope."""
    pts = [(r.step, abs(r.metrics[key])) for r in runs
           if r.metrics.get("window") == window and r.scheme == scheme and not r.diverged]
    pts.sort()
    pairs = []
    for (h1, e1), (h2, e2) in zip(pts, pts[1:]):
        if e1 > 0 and e2 > 0:
            pairs.append((h1, h2, e2 / e1, math.log(e2 / e1) / math.log(h2 / h1)))
    if len(pts) >= 2 and all(e > 0 for _, e in pts):
        slope = float(np.polyfit(np.log([h for h, _ in pts]), np.log([e for _, e in pts]), 1)[0])
    else:
        slope = float("nan")
    return pairs, slope


def step_for(runs: list[Run], window: str, scheme: str, key: str, target: float):
    """Largest tested step with |metric| <= target, and a power-law estimate of the step
    that gives exactly `target` (interpolated between the two tested steps around it, or
    extrapolated from the two largest stable steps when all of them are accurate enough).
    Returns (largest, estimate, extrapolated)."""
    pts = sorted((r.step, abs(r.metrics[key])) for r in runs
                 if r.metrics.get("window") == window and r.scheme == scheme and not r.diverged)
    ok = [h for h, e in pts if e <= target]
    largest = max(ok) if ok else float("nan")
    est, extrapolated = float("nan"), False
    for (h1, e1), (h2, e2) in zip(pts, pts[1:]):
        if e1 <= target < e2 and e1 > 0:
            p = math.log(e2 / e1) / math.log(h2 / h1)
            est = h1 * (target / e1) ** (1 / p)
    if len(pts) >= 2 and all(e <= target for _, e in pts):
        (h1, e1), (h2, e2) = pts[-2], pts[-1]
        if e1 > 0 and e2 > e1:
            p = math.log(e2 / e1) / math.log(h2 / h1)
            est, extrapolated = h2 * (target / e2) ** (1 / p), True
    return largest, est, extrapolated


def first_unstable(runs: list[Run], window: str, scheme: str) -> float:
    bad = [r.step for r in runs if r.metrics.get("window") == window and r.scheme == scheme and r.diverged]
    return min(bad) if bad else float("nan")


def fmt_e(x, pct=False):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if pct:
        return f"{100 * x:+.3g} %" if x != 0 else "0"
    return f"{x:.2e}"


def write_markdown(path: Path, runs: list[Run], refs: dict, walls: dict, windows: dict, total_wall: float,
                   tol_check: dict, revision: str):
    lines = []
    rw, rf = refs["window"], refs["full"]
    lines += [
        "# Coupling-error study: seed-003 mechanics FMU + drive FMU",
        "",
        "Generated by `python3 scripts/coupling_study.py` (do not edit by hand). "
        f"Sources: `{revision}`. Whole study: {total_wall / 60:.1f} min wall on this machine.",
        "",
        "**Reference**: `cargo run --release --bin reference` (`src/reference.rs`): the same component "
        "equations (AugerMechanics, AugerDrive) in one 8-state ODE y = [θ, ω, p1..p6], Rosenbrock 2(3) at "
        "rtol 1e-9, force F = drive.force(p, h(θ)ω) and position l(θ) − l_min exact at every instant, "
        "valve latch at the continuous-time crossing of valve.close_angle (bisected to 1e-8 s). "
        + (f"Latch (time to vertical): **{rf.latch_time:.6f} s**; " if rf.latch_time is not None else "The boom does not reach vertical in this window; ")
        + f"peak cap pressure "
        f"{rw.cols['cylinder.cap_pressure'].max() / 1e6:.4f} MPa at t = {rw.t[np.argmax(rw.cols['cylinder.cap_pressure'])]:.4f} s "
        f"(lift-off transient), peak joint-A force {rw.cols['jointA.force'].max() / 1e3:.2f} kN; "
        f"work done by the cylinder over 0–300 s {rf.work() / 1e3:.1f} kJ. "
        f"Converged: the same reference at rtol 1e-7 differs from it by at most {tol_check['angle_rad']:.1e} rad in "
        f"boom angle, {tol_check['cap_pressure_pa']:.0f} Pa in cap pressure, {tol_check['joint_a_rel']:.1e} (relative) "
        f"in joint-A force"
        + (f" and {tol_check['latch_s']:.1e} s in latch time" if tol_check.get("latch_s") is not None else "")
        + " over 0–300 s, far below every co-simulation error below.",
        "",
        "**Co-simulation**: `python/cranemaster.py cosimulate`, zero-order hold of the exchanged values "
        "(cylinder.force drive → mechanics; cylinder.velocity, cylinder.position, boom.angle mechanics → drive), "
        "FMUs at their default internal tolerance (rtol 1e-6). Jacobi: both FMUs step from the values at t_k. "
        "Gauss-Seidel: mechanics first with F(t_k), then the drive with the piston motion at t_k+1. "
        "The mechanics has no direct feedthrough; the drive force depends directly on the piston velocity "
        "(friction r_f·v) and is re-evaluated when the velocity input changes: in Gauss-Seidel the force the "
        "mechanics gets at t_k uses v(t_k), in Jacobi (force read before the new velocity is set) v(t_k−1).",
        "",
        "Schemes beyond the zero-order hold (all in `python/cranemaster.py`):",
        "",
        "* **jacobi-extrapolated**: Jacobi, and each FMU extrapolates its inputs linearly over the step with the "
        "partner's output derivatives (fmi2GetRealOutputDerivatives → fmi2SetRealInputDerivatives).",
        "* **gauss-seidel-interpolated**: the mechanics extrapolates the force with dF/dt; the drive then gets the "
        "exact linear interpolation of the piston velocity between t_k and t_k+1.",
        "* **iterative**: repeat-until-converged step with rollback (fmi2GetFMUstate / fmi2SetFMUstate): force "
        "and velocity linear over the step, the end force iterated as a fixed point until the interface residual "
        "is below 1e-5 of the force (floor 100 kN, i.e. 1 N), at most 8 sweeps (`cosimulate_iterative`).",
        "* **iterative-implicit**: the same with a linearly implicit (quasi-Newton) correction F ← F + r/(1 − dΦ/dF); "
        "dΦ/dF is seeded from fmi2GetDirectionalDerivative (∂F/∂v and ∂(cylinder.force_rate)/∂v of the drive, "
        "∂(boom.angular_acceleration)/∂F of the mechanics) and refined by secants between sweeps, because on the "
        "transport rest the boom's own stiffness and damping (states, invisible to FMI 2.0 output derivatives) make "
        "the free-boom estimate several times too large.",
        "* **tlm**: bilateral delay line (interface.mode = 1, `src/components/tlm_interface.rs`), Zc = "
        "tlm.impedance = 3e6 N·s/m, delay = one communication step with linear interpolation of the waves, Jacobi "
        "(parallel) stepping, no iteration (`cosimulate_tlm`).",
        "",
        "**Metrics** (against the reference at the same communication points): max |Δθ| over the window; "
        "relative error of the peak (over the communication points) cap pressure p3 and joint-A force; "
        "time to vertical t90 = first crossing of 90° (linear between communication points) and its error "
        "against the reference latch time; interface energy residual |W_drive − W_mech| / W_ref with "
        "W_mech = ∫F_in·v dt with the force ramp the mechanics actually used (Σ F_held·Δx for zero-order hold), "
        "W_drive = ∫(F_chamber − r_f·v_in)·v_in dt with the velocity ramp the drive used (chamber force linear "
        "between communication points); for TLM each side's own force × velocity, so the residual there "
        "includes the energy in flight in the line, T·(a² + b²)/(4·Zc), which is bounded. W_ref = ∫F·v dt of the "
        "reference. Cost: CPU time of the master process (the FMUs run in it) per simulated second, from "
        "separate runs without per-step recording (0–2 s; 0–0.5 s at 0.1 ms; fmpy, Python master). CPU time, "
        "not wall time, because the machine was shared with other agents' builds; the Python master's own "
        "overhead (ctypes calls) is included, so the ratios between schemes are indicative of a Python master.",
        "",
    ]
    done = {(r.metrics.get("window"), round(r.step * 1e6), r.scheme) for r in runs}
    missing = [(w, h, sc) for w, (_stop, hs) in windows.items() for h in hs for sc in SCHEMES
               if (w, round(h * 1e6), sc) not in done]
    if missing:
        lines += ["**Not run** (the study was cut short by its time budget on the shared machine; "
                  "`--from-partial` report): " + ", ".join(f"{sc} {h * 1e3:g} ms ({'0–300 s' if w == 'full' else '0–20 s'})"
                                                          for w, h, sc in sorted(missing, key=lambda x: (x[0], x[1], x[2]))) + ".", ""]
    lines += ["## Summary", ""]
    for scheme in SCHEMES:
        unstable = first_unstable(runs, "window", scheme)
        stable = [r.step for r in runs if r.metrics.get("window") == "window" and r.scheme == scheme and not r.diverged]
        _pairs, slope = orders(runs, "window", scheme, "angle_err_deg")
        _pe, slope_e = orders(runs, "window", scheme, "energy_rel")
        worst = float("nan")
        ests = []
        for key, _label in METRICS:
            target = 0.01
            if key == "angle_err_deg":
                rr = [r for r in runs if r.metrics.get("window") == "full" and not r.diverged]
                target = 0.01 * max(r.metrics["angle_ref_max_deg"] for r in rr) if rr else float("nan")
            largest, est, _x = step_for(runs, "full", scheme, key, target)
            worst = largest if not math.isfinite(worst) else min(worst, largest)
            if math.isfinite(est):
                ests.append(est)
        one = [r for r in runs if r.metrics.get("window") == "full" and r.scheme == scheme and abs(r.step - 1e-3) < 1e-12 and not r.diverged]
        txt = (f"* **{scheme}**: stable up to {max(stable) * 1e3:g} ms" if stable else f"* **{scheme}**: no stable step")
        txt += (f", diverges at {unstable * 1e3:g} ms" if math.isfinite(unstable) else " (all tested steps)")
        txt += f"; observed order of the boom-angle error {slope:.2f}, of the energy residual {slope_e:.2f} (0–{windows['window'][0]:g} s)"
        if math.isfinite(worst):
            txt += f"; all four metrics within 1 % over 0–300 s up to the largest tested step {worst * 1e3:g} ms"
        if ests:
            txt += f" (power law: the first metric reaches 1 % at ≈ {min(ests) * 1e3:.3g} ms"
            txt += f", beyond the stability limit)" if math.isfinite(unstable) and min(ests) >= unstable else ")"
        if one:
            m = one[0].metrics
            txt += (f"; at 1 ms: max |Δθ| {m['angle_err_deg']:.2e}°, peak p3 {100 * m['p3_peak_rel']:+.3f} %, "
                    f"peak F_A {100 * m['ja_peak_rel']:+.3f} %, t90 error {m['t90_err'] * 1e3:+.2f} ms")
        lines.append(txt + ".")
    lines += [
        "",
        "Notes on reading the tables:",
        "",
        "* Max |Δθ| over 0–300 s is dominated by the valve closure at 90°, which the drive FMU latches only at "
        "communication points (Gauss-Seidel: up to one step early, the drive sees the angle at t_k+1; Jacobi: up "
        "to one step late), so its local order is irregular there; the 0–20 s window has no such event.",
        "* The t90 error is a time shift of the whole lift, set at lift-off (where the held force and piston "
        "motion matter most) and carried through the quasi-static lift unchanged: the angle error at 20 s is "
        "the angular rate times the same shift. Its sign depends on the scheme.",
        "* The energy residual is the net (signed) mismatch of the interface work. It mostly comes from the "
        "lift-off transient and largely cancels over the full run (the piston is at rest at both ends), so the "
        "0–20 s value is the telling one.",
        "* Peak errors are taken at the communication points of each run and compared with the reference at the "
        "same instants, so they measure the coupling error, not the sampling of the peak.",
        "",
    ]

    for wname, title in (("full", "Full scenario, 0–300 s (lift, closure at 90°, settling); steps ≥ 1 ms (40 ms: stability probe)"),
                         ("window", f"Lift-off window, 0–{windows['window'][0]:g} s (all steps; orders are measured here)")):
        lines += [f"## {title}", "",
                  "| step [ms] | scheme | max \\|Δθ\\| [deg] | peak p3 error | peak F_A error | t90 [s] | t90 error [s] | energy residual | CPU [s per sim. s] |",
                  "|---:|---|---:|---:|---:|---:|---:|---:|---:|"]
        for r in sorted((r for r in runs if r.metrics.get("window") == wname), key=lambda r: (r.step, r.scheme)):
            w = walls.get((r.step, r.scheme), (float("nan"), False))[0]
            if r.diverged:
                lines.append(f"| {r.step * 1e3:g} | {r.scheme} | diverged | | | | | | {w:.3g} |")
                continue
            m = r.metrics
            t90 = f"{m['t90']:.4f}" if math.isfinite(m["t90"]) else "–"
            t90e = f"{m['t90_err']:+.2e}" if math.isfinite(m["t90_err"]) else "–"
            lines.append(f"| {r.step * 1e3:g} | {r.scheme} | {m['angle_err_deg']:.2e} | {fmt_e(m['p3_peak_rel'], True)} | "
                         f"{fmt_e(m['ja_peak_rel'], True)} | {t90} | {t90e} | {100 * m['energy_rel']:.3g} % | {w:.3g} |")
        lines.append("")
        div = [r for r in runs if r.metrics.get("window") == wname and r.diverged]
        for r in div:
            lines.append(f"* {r.step * 1e3:g} ms {r.scheme}: {r.message}.")
        if div:
            lines.append("")

    lines += ["## Observed convergence order (lift-off window)", "",
              "Local order p = log(e2/e1)/log(h2/h1) between successive stable steps (for a halving of the "
              "step, the error ratio is 2^p: first order = ratio 2), and the least-squares slope of log|e| vs "
              "log h over all stable steps. A local order far from 1 next to a tiny error means the error "
              "changes sign there or has reached the FMUs' own integration error (rtol 1e-6).", ""]
    wsteps = sorted({r.step for r in runs if r.metrics.get("window") == "window"})
    heads = [f"{h1 * 1e3:g}→{h2 * 1e3:g} ms" for h1, h2 in zip(wsteps, wsteps[1:])]
    lines += ["| scheme | metric | " + " | ".join(heads) + " | LS order |",
              "|---|---|" + "---:|" * (len(heads) + 1)]
    for scheme in SCHEMES:
        for key, label in METRICS:
            pairs, slope = orders(runs, "window", scheme, key)
            d = {(round(h1 * 1e5), round(h2 * 1e5)): order for h1, h2, _ratio, order in pairs}
            cells = [f"{d[(round(h1 * 1e5), round(h2 * 1e5))]:.2f}" if (round(h1 * 1e5), round(h2 * 1e5)) in d else "–"
                     for h1, h2 in zip(wsteps, wsteps[1:])]
            lines.append(f"| {scheme} | {label} | " + " | ".join(cells) + f" | {slope:.2f} |")
    lines.append("")

    lines += ["## Step needed for 1 % accuracy", "",
              "Largest tested stable step with the metric within 1 % (angle: 1 % of the reference angle range "
              "in the window, i.e. 0.9° over 0–300 s), and in brackets the power-law estimate of the step at "
              "which the metric reaches exactly 1 % (interpolated between the tested steps around it, or "
              "extrapolated from the two largest stable steps), flagged when the co-simulation already "
              "diverges at that step.", "",
              "| scheme | window | max \\|Δθ\\| | peak p3 | peak F_A | energy residual | all four |",
              "|---|---|---:|---:|---:|---:|---:|"]
    for scheme in SCHEMES:
        for wname in ("full", "window"):
            cells, largest_all = [], []
            for key, _label in METRICS:
                target = 0.01
                if key == "angle_err_deg":
                    rr = [r for r in runs if r.metrics.get("window") == wname and not r.diverged]
                    target = 0.01 * max(r.metrics["angle_ref_max_deg"] for r in rr) if rr else float("nan")
                largest, est, extrapolated = step_for(runs, wname, scheme, key, target)
                largest_all.append(largest)
                unstable = first_unstable(runs, wname, scheme)
                e = f"≈ {est * 1e3:.3g} ms" if math.isfinite(est) else "–"
                if extrapolated:
                    h_top = max(r.step for r in runs if r.metrics.get("window") == wname and r.scheme == scheme and not r.diverged)
                    e = f"≈ {est * 1e3:.3g} ms extrapolated" if est <= 4 * h_top else f"> {4 * h_top * 1e3:g} ms extrapolated"
                if math.isfinite(est) and math.isfinite(unstable) and est >= unstable:
                    e += f"; but {unstable * 1e3:g} ms diverges"
                cells.append(f"{largest * 1e3:g} ms ({e})" if math.isfinite(largest) else f"none ({e})")
            la = min(largest_all) if all(math.isfinite(x) for x in largest_all) else float("nan")
            cells.append(f"{la * 1e3:g} ms" if math.isfinite(la) else "none")
            lines.append(f"| {scheme} | {wname} | " + " | ".join(cells) + " |")
    lines.append("")
    lines += cost_and_recommendation(runs, walls)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return lines


def accurate(run: Run, target_angle_deg: float) -> bool:
    """All metrics within 1 % (angle: 1 % of the reference angle range of the window; pointwise
    errors of p3, p4, F_A: 1 % of each reference peak)."""
    if run.diverged:
        return False
    m = run.metrics
    return (m["angle_err_deg"] <= target_angle_deg and abs(m["p3_peak_rel"]) <= 0.01
            and abs(m["ja_peak_rel"]) <= 0.01 and m["energy_rel"] <= 0.01 and pointwise_worst(m) <= 0.01)


def cost_and_recommendation(runs: list[Run], walls: dict) -> list[str]:
    steps = sorted({r.step for r in runs if r.metrics.get("window") == "window"})
    lines = ["## Pointwise and RMS errors of p3, p4, F_A", "",
             "max over the communication points of |x − x_ref| and the RMS of x − x_ref, each relative to the "
             "reference's peak |x_ref| in that window (p3 cap pressure, p4 rod pressure, F_A joint-A force); "
             "in brackets the time of the largest error. A peak can agree while the curve is off pointwise.", "",
             "| window | step [ms] | scheme | p3 max | p3 RMS | p4 max | p4 RMS | F_A max | F_A RMS |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(runs, key=lambda r: (r.metrics.get("window", ""), r.scheme, r.step)):
        m = r.metrics
        if r.diverged or "p3_max_err" not in m or r.step < 1e-3:
            continue
        cells = []
        for k in POINTWISE:
            cells += [f"{100 * m[k + '_max_err']:.3g} % ({m[k + '_max_err_t']:.3g} s)", f"{100 * m[k + '_rms_err']:.2g} %"]
        lines.append(f"| {m['window']} | {r.step * 1e3:g} | {r.scheme} | " + " | ".join(cells) + " |")
    lines.append("")
    lines += ["## Coupling error at a glance (0–20 s window, all steps)", "",
             "Worst of the metrics as a fraction of its 1 % target (max |Δθ| / 1 % of the angle range, "
             "|peak p3 error|, |peak F_A error|, energy residual, pointwise errors of p3, p4, F_A, each / 1 %): "
             "below 1 means within 1 % on all of them; 'div' = unstable.", "",
             "| step [ms] | " + " | ".join(SCHEMES) + " |", "|---:|" + "---:|" * len(SCHEMES)]
    rw = [r for r in runs if r.metrics.get("window") == "window" and not r.diverged]
    tgt_w = 0.01 * max(r.metrics["angle_ref_max_deg"] for r in rw) if rw else float("nan")
    rf = [r for r in runs if r.metrics.get("window") == "full" and not r.diverged]
    tgt_f = 0.01 * max(r.metrics["angle_ref_max_deg"] for r in rf) if rf else float("nan")

    def worst(r, tgt):
        m = r.metrics
        return max(m["angle_err_deg"] / tgt, abs(m["p3_peak_rel"]) / 0.01, abs(m["ja_peak_rel"]) / 0.01, m["energy_rel"] / 0.01,
                   pointwise_worst(m) / 0.01)

    by = {(r.metrics.get("window"), r.step, r.scheme): r for r in runs}
    for h in steps:
        cells = []
        for sc in SCHEMES:
            r = by.get(("window", h, sc))
            cells.append("–" if r is None else "div" if r.diverged else f"{worst(r, tgt_w):.2g}")
        lines.append(f"| {h * 1e3:g} | " + " | ".join(cells) + " |")
    lines.append("")

    lines += ["## Cost per simulated second", "",
              "CPU time [s] per simulated second of the Python master on fmpy (both FMUs, runs without "
              "recording), and for the iterative masters the mean number of sweeps (mechanics + drive step pairs) "
              "per communication step.", "",
              "| scheme | " + " | ".join(f"{h * 1e3:g} ms" for h in steps) + " | sweeps per step (0–20 s) |",
              "|---|" + "---:|" * (len(steps) + 1)]
    for sc in SCHEMES:
        cells = []
        for h in steps:
            w = walls.get((h, sc))
            cells.append("–" if w is None else (f"{w[0]:.3g}" + (" (div)" if w[1] else "")))
        sw = [f"{r.metrics['sweeps']:.2f} @ {r.step * 1e3:g} ms" for h in steps
              for r in [by.get(("window", h, sc))] if r is not None and "sweeps" in r.metrics and h >= 1e-3]
        lines.append(f"| {sc} | " + " | ".join(cells) + f" | {', '.join(sw) if sw else '1'} |")
    lines.append("")

    lines += ["## Step for 1 % and its cost", "",
              "Largest tested step at which the run is within 1 % on all four metrics over the whole scenario "
              "(0–300 s, steps ≥ 1 ms) and also over the lift-off window, and the CPU time per simulated second "
              "at that step.", "",
              "| scheme | largest step within 1 % (0–300 s and 0–20 s) | CPU [s per sim. s] at that step | first unstable step |",
              "|---|---:|---:|---:|"]
    best = {}
    for sc in SCHEMES:
        ok = [h for h in steps if h >= 1e-3 and by.get(("full", h, sc)) is not None and by.get(("window", h, sc)) is not None
              and accurate(by[("full", h, sc)], tgt_f) and accurate(by[("window", h, sc)], tgt_w)]
        # the step must be accurate and every smaller tested step too (no lucky isolated step)
        ran = [h2 for h2 in steps if h2 >= 1e-3 and by.get(("full", h2, sc)) is not None and by.get(("window", h2, sc)) is not None]
        ok = [h for h in ok if all(h2 in ok for h2 in ran if h2 <= h)]
        hmax = max(ok) if ok else float("nan")
        w = walls.get((hmax, sc), (float("nan"),))[0] if ok else float("nan")
        best[sc] = (hmax, w)
        unst = [r.step for r in runs if r.scheme == sc and r.diverged]
        top = max(r.step for r in runs)
        u = f"{min(unst) * 1e3:g} ms" if unst else f"none up to {top * 1e3:g} ms"
        lines.append(f"| {sc} | {hmax * 1e3:g} ms | {w:.3g} | {u} |" if ok else f"| {sc} | none | – | {u} |")
    lines.append("")

    lines += ["## Recommendation", "",
              "Which scheme to pick at a given communication step (the step a tool imposes), from the runs above: "
              "among the schemes within 1 % on all four metrics over 0–300 s at that step, the cheapest, and the "
              "most accurate (smallest worst-metric fraction).", "",
              "| step [ms] | within 1 % | cheapest of them | most accurate |", "|---:|---|---|---|"]
    for h in [x for x in steps if x >= 1e-3]:
        good = [sc for sc in SCHEMES if by.get(("full", h, sc)) is not None and accurate(by[("full", h, sc)], tgt_f)
                and by.get(("window", h, sc)) is not None and accurate(by[("window", h, sc)], tgt_w)]
        if not good:
            lines.append(f"| {h * 1e3:g} | none | – | – |")
            continue
        cheap = min(good, key=lambda sc: walls.get((h, sc), (float("inf"),))[0])
        acc = min(good, key=lambda sc: worst(by[("full", h, sc)], tgt_f))
        lines.append(f"| {h * 1e3:g} | {', '.join(good)} | {cheap} | {acc} ({worst(by[('full', h, acc)], tgt_f):.2g} × the 1 % target) |")
    lines.append("")

    # By what the user's master can do: the schemes it can run, and the best of them.
    classes = [
        ("a fixed-step parallel (Jacobi) master without derivatives or rollback, e.g. fmpy.ssp, distributed or real-time runs",
         ("jacobi", "tlm")),
        ("a master that steps the FMUs in sequence (mechanics first), no other FMI options", ("gauss-seidel",)),
        ("a master that also sets input derivatives / reads output derivatives", ("gauss-seidel", "gauss-seidel-interpolated", "jacobi-extrapolated")),
        ("a master with rollback (fmi2Get/SetFMUstate) and directional derivatives", ("gauss-seidel", "gauss-seidel-interpolated", "iterative", "iterative-implicit")),
    ]
    lines += ["**By what the master can do** (largest step within 1 % on all four metrics over 0–300 s and "
              "0–20 s; accuracy and CPU cost at 10 ms):", ""]
    for label, schemes in classes:
        cand = [sc for sc in schemes if sc in best and math.isfinite(best[sc][0])]
        if not cand:
            lines.append(f"* {label}: none of {', '.join(schemes)} is within 1 % at 1 ms or above.")
            continue
        top = max(cand, key=lambda sc: (best[sc][0], -worst(by[("full", best[sc][0], sc)], tgt_f)))
        r10 = by.get(("full", 1e-2, top))
        at10 = (f"; at 10 ms worst metric {worst(r10, tgt_f):.2g} × its 1 % target, {walls.get((1e-2, top), (float('nan'),))[0]:.3g} CPU s per simulated s"
                if r10 is not None and not r10.diverged else "; unstable at 10 ms" if r10 is not None else "")
        unst = [r.step for r in runs if r.scheme == top and r.diverged]
        lines.append(f"* {label}: **{top}**, within 1 % up to {best[top][0] * 1e3:g} ms"
                     + (f" (diverges at {min(unst) * 1e3:g} ms)" if unst else " (stable at every tested step)") + at10 + ".")
    lines.append("")
    return lines


COLORS = {"jacobi": "tab:red", "gauss-seidel": "tab:blue", "jacobi-extrapolated": "tab:orange",
          "gauss-seidel-interpolated": "tab:cyan", "iterative": "tab:green", "iterative-implicit": "tab:olive",
          "tlm": "tab:purple"}


def plot(path: Path, runs: list[Run], walls: dict | None = None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    panels = [("angle_err_deg", "max |Δθ| [deg]"), ("p3_peak_rel", "|error of peak cap pressure|"),
              ("ja_peak_rel", "|error of peak joint-A force|"), ("t90_err", "|error of time to vertical| [s] (0–300 s)"),
              ("energy_rel", "interface energy residual |W_drive − W_mech| / W_ref")]
    for ax, (key, label) in zip(axes.flat, panels):
        for scheme in SCHEMES:
            for wname, style, mk in (("window", "-", "o"), ("full", "--", "s")):
                if key == "t90_err" and wname == "window":
                    continue
                pts = sorted((r.step, abs(r.metrics[key])) for r in runs
                             if r.scheme == scheme and r.metrics.get("window") == wname and not r.diverged
                             and math.isfinite(r.metrics.get(key, float("nan"))))
                pts = [(h, e) for h, e in pts if e > 0]
                if pts:
                    h, e = zip(*pts)
                    ax.loglog(np.array(h) * 1e3, e, style, marker=mk, color=COLORS[scheme], ms=4,
                              label=f"{scheme}" if (wname == "window" or key == "t90_err") else None)
        h = np.array([0.1, 20.0])
        ys = [abs(r.metrics[key]) for r in runs if not r.diverged and math.isfinite(r.metrics.get(key, float("nan"))) and r.metrics.get(key)]
        if ys:
            y0 = np.median(ys)
            ax.loglog(h, y0 * h / 2.0, ":", color="gray", label="slope 1")
            ax.loglog(h, y0 * (h / 2.0) ** 2, "-.", color="gray", label="slope 2")
        if key in ("p3_peak_rel", "ja_peak_rel", "energy_rel"):
            ax.axhline(0.01, color="k", lw=0.8, alpha=0.5)
        ax.set_xlabel("communication step [ms]")
        ax.set_title(label, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].legend(fontsize=7, title="solid 0–20 s, dashed 0–300 s", title_fontsize=7)
    ax = axes.flat[5]
    for scheme in SCHEMES:
        pts = []
        for r in runs:
            if r.scheme == scheme and r.metrics.get("window") == "window" and not r.diverged and walls and (r.step, scheme) in walls:
                pts.append((walls[(r.step, scheme)][0], r.metrics["angle_err_deg"], r.step))
        pts.sort()
        if pts:
            w, e, _h = zip(*pts)
            ax.loglog(w, e, "-o", color=COLORS[scheme], ms=4, label=scheme)
    ax.set_xlabel("CPU time per simulated second [s]")
    ax.set_title("cost vs accuracy (max |Δθ| over 0–20 s)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("Seed-003 co-simulation vs monolithic reference, all coupling schemes; diverged runs omitted")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def zc_sweep(fmu_dir: Path, res_dir: Path, step: float = 1e-2, impedances=(3e5, 1e6, 3e6, 1e7, 3e7)):
    """TLM error against the reference vs the characteristic impedance (0-20 s, one step)."""
    ensure_fmus(fmu_dir, False)
    ref = run_reference(WINDOW, WINDOW_DT, res_dir / "reference_window.csv")
    print(f"TLM at {step * 1e3:g} ms, 0-{WINDOW:g} s: Zc [N.s/m] | max dtheta [deg] | peak p3 error | peak F_A error | energy residual")
    for zc in impedances:
        mech = cranemaster.Slave(str(fmu_dir / (MECH + ".fmu")))
        drive = cranemaster.Slave(str(fmu_dir / (DRIVE + ".fmu")))
        try:
            res = cranemaster.cosimulate_tlm(mech, drive, WINDOW, step, impedance=zc)
            params = drive.get(["cylinder.friction", "cylinder.piston_diameter", "cylinder.rod_diameter", "valve.close_angle"])
        finally:
            mech.free()
            drive.free()
        m = metrics(res, params, ref, "tlm", step)
        print(f"| {zc:.0e} | {m['angle_err_deg']:.3g} | {100 * m['p3_peak_rel']:+.3g} % | {100 * m['ja_peak_rel']:+.3g} % | {100 * m['energy_rel']:.3g} % |", flush=True)


def _newest_source_mtime() -> float:
    newest = 0.0
    for p in (ROOT / "src", ROOT / "Cargo.toml", ROOT / "Cargo.lock", ROOT / "build.rs"):
        if p.is_file():
            newest = max(newest, p.stat().st_mtime)
        elif p.is_dir():
            for dirpath, _dirs, files in os.walk(p):
                for f in files:
                    newest = max(newest, os.stat(os.path.join(dirpath, f)).st_mtime)
    return newest


def ensure_fmus(fmu_dir: Path, build: bool):
    """Package the FMUs into fmu_dir when asked, missing, or older than any source file (the
    reference is built from the same sources by cargo run, so both must match)."""
    paths = [fmu_dir / (n + ".fmu") for n in (MECH, DRIVE)]
    stale = any(not p.exists() or p.stat().st_mtime < _newest_source_mtime() for p in paths)
    if build or stale:
        print(f"== packaging the FMUs into {fmu_dir} (cargo run --release --bin package)", flush=True)
        subprocess.run(["cargo", "run", "--release", "--quiet", "--bin", "package", "--", "--out", str(fmu_dir)], cwd=ROOT, check=True)


def source_revision() -> str:
    try:
        r = subprocess.run(["git", "describe", "--always", "--dirty"], cwd=ROOT, capture_output=True, text=True)
        return r.stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def main(argv=None):
    global SCHEMES
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu-dir", default=str(ROOT / "dist"))
    ap.add_argument("--build", action="store_true", help="(re)package the FMUs first (cargo run --release --bin package)")
    ap.add_argument("--write-docs", action="store_true",
                    help="write the report to docs/coupling_study.md and docs/coupling_study.png (default: results/coupling/)")
    ap.add_argument("--out-md", default=None, help="report path (overrides --write-docs)")
    ap.add_argument("--out-png", default=None, help="plot path (overrides --write-docs)")
    ap.add_argument("--schemes", default=",".join(SCHEMES),
                    help="comma-separated subset of the schemes to run (default: all)")
    ap.add_argument("--results", default=str(ROOT / "results" / "coupling"), help="directory for the reference CSVs")
    ap.add_argument("--jobs", type=int, default=3, help="parallel worker processes (niced) for the co-simulations")
    ap.add_argument("--from-partial", action="store_true",
                    help="rewrite the report from the runs saved so far (results/coupling/partial.jsonl), e.g. of a study cut short")
    ap.add_argument("--zc-sweep", action="store_true",
                    help="only print the TLM error vs tlm.impedance at 10 ms over 0-20 s (no report)")
    ap.add_argument("--quick", action="store_true", help="smoke run: 0-2 s window, 0-30 s 'full', few steps")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite the report from the saved results (results/coupling/study.json and the reference CSVs)")
    a = ap.parse_args(argv)
    t_start = time.perf_counter()
    res_dir = Path(a.results)
    out_dir = ROOT / "docs" if a.write_docs else res_dir
    a.out_md = a.out_md or str(out_dir / "coupling_study.md")
    a.out_png = a.out_png or str(out_dir / "coupling_study.png")
    chosen = tuple(x for x in a.schemes.split(",") if x)
    unknown = [x for x in chosen if x not in SCHEMES]
    if unknown:
        ap.error(f"unknown scheme(s) {', '.join(unknown)}; known: {', '.join(SCHEMES)}")
    SCHEMES = chosen
    if a.zc_sweep:
        zc_sweep(Path(a.fmu_dir), res_dir)
        return
    saved = res_dir / "study.json"
    if a.from_partial:
        d = json.loads((res_dir / "partial_header.json").read_text())
        windows = {k: (v[0], tuple(v[1])) for k, v in d["windows"].items()}
        refs = {k: load_reference(res_dir / f"reference_{k}.csv", **d["refs"][k]) for k in ("window", "full")}
        runs, walls = [], {}
        for line in (res_dir / "partial.jsonl").read_text().splitlines():
            item = json.loads(line)
            if "run" in item:
                runs.append(Run(**item["run"]))
            else:
                step, scheme, c, div, n = item["cost"]
                walls[(step, scheme)] = (c, div, n)
        tol_check, revision = d["tol_check"], d["revision"]
        total = (res_dir / "partial.jsonl").stat().st_mtime - d["start_epoch"]
    elif a.report_only:
        d = json.loads(saved.read_text())
        windows = {k: (v[0], tuple(v[1])) for k, v in d["windows"].items()}
        refs = {k: load_reference(res_dir / f"reference_{k}.csv", **d["refs"][k]) for k in ("window", "full")}
        runs = [Run(**r) for r in d["runs"]]
        walls = {(w[0], w[1]): tuple(w[2:]) for w in d["walls"]}
        tol_check, total, revision = d["tol_check"], d["total_wall"], d["revision"]
    else:
        revision = source_revision()
        fmu_dir = Path(a.fmu_dir)
        ensure_fmus(fmu_dir, a.build)
        window_stop, full_stop = (2.0, 30.0) if a.quick else (WINDOW, FULL)
        windows = {
            "window": (window_stop, STEPS + PROBE_STEPS if not a.quick else (5e-4, 1e-3, 2e-3, 1e-2)),
            "full": (full_stop, tuple(s for s in STEPS + PROBE_STEPS if s >= 1e-3) if not a.quick else (1e-3, 1e-2)),
        }
        print("== reference (cargo run --release --bin reference)", flush=True)
        refs = {
            "window": run_reference(window_stop, WINDOW_DT, res_dir / "reference_window.csv"),
            "full": run_reference(full_stop, FULL_DT, res_dir / "reference_full.csv"),
        }
        for k, r in refs.items():
            print(f"  {k}: 0-{r.t[-1]:g} s every {r.dt:g} s, latch {r.latch_time}, {r.wall:.2f} s wall", flush=True)
        # Is the reference converged? Same run at rtol 1e-7.
        r7 = run_reference(full_stop, FULL_DT, res_dir / "reference_full_rtol1e-7.csv", rtol=1e-7)
        rf = refs["full"]
        tol_check = {
            "angle_rad": float(np.max(np.abs(r7.cols["boom.angle"] - rf.cols["boom.angle"]))),
            "cap_pressure_pa": float(np.max(np.abs(r7.cols["cylinder.cap_pressure"] - rf.cols["cylinder.cap_pressure"]))),
            "joint_a_rel": float(np.max(np.abs(r7.cols["jointA.force"] - rf.cols["jointA.force"])) / np.max(rf.cols["jointA.force"])),
            "latch_s": (abs(r7.latch_time - rf.latch_time) if (r7.latch_time is not None and rf.latch_time is not None) else None),
        }
        print("== co-simulations", flush=True)
        ref_paths = {k: (str(res_dir / f"reference_{k}.csv"), r.latch_time, r.dt) for k, r in refs.items()}
        walls = {}
        partial = res_dir / "partial.jsonl"
        partial.write_text("")
        (res_dir / "partial_header.json").write_text(json.dumps({
            "revision": revision, "tol_check": tol_check, "start_epoch": time.time() - (time.perf_counter() - t_start),
            "windows": {k: [v[0], list(v[1])] for k, v in windows.items()},
            "refs": {k: {"latch_time": r.latch_time, "dt": r.dt, "wall": r.wall} for k, r in refs.items()}}, indent=1))
        runs = study(fmu_dir, refs, windows, log=lambda s: print(s, flush=True), jobs=a.jobs, ref_paths=ref_paths,
                     cost_steps=windows["window"][1], costs=walls, partial=partial)
        total = time.perf_counter() - t_start
        res_dir.mkdir(parents=True, exist_ok=True)
        saved.write_text(json.dumps({
            "revision": revision, "total_wall": total, "tol_check": tol_check,
            "windows": {k: [v[0], list(v[1])] for k, v in windows.items()},
            "refs": {k: {"latch_time": r.latch_time, "dt": r.dt, "wall": r.wall} for k, r in refs.items()},
            "runs": [dataclasses.asdict(r) for r in runs],
            "walls": [[k[0], k[1], *v] for k, v in walls.items()],
        }, indent=1))
    lines = write_markdown(Path(a.out_md), runs, refs, walls, windows, total, tol_check, revision)
    plot(Path(a.out_png), runs, walls)
    print("\n".join(lines))
    print(f"== wrote {a.out_md} and {a.out_png} ({total:.0f} s)")


if __name__ == "__main__":
    main()
