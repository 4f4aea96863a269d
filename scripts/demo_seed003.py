#!/usr/bin/env python3
"""Seed-003 demo: the auger driller's luffing from horizontal to vertical through the two FMUs.

Co-simulates dist/AugerLuffingMechanics.fmu and dist/AugerLuffingDrive.fmu with the Python
master (cranefmu.master: Gauss-Seidel, 1 ms, 300 s) and writes, into results/ (not committed):

* results/seed003.csv          every output of both FMUs every 0.01 s, headers "name [SI unit]"
* results/seed003_luffing.png  boom angle; cap and rod pressures; joint-A force
* results/seed003_results.md   key results next to the paper's values (also printed)

With --write-docs the plot and the table go to docs/ instead (the committed
docs/seed003_luffing.png and docs/seed003_results.md). Build the FMUs first:
cargo run --release --bin package (run-demo.sh does both).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))

from cranefmu import master as cranemaster  # noqa: E402

MECH_PARAMS = ["boom.mass", "boom.cg_x", "boom.cg_y", "gravity", "geometry.r1", "geometry.r3", "geometry.r4", "geometry.r2"]
DRIVE_PARAMS = ["valve.open_time", "unloading_valve.set_pressure", "cylinder.piston_diameter", "cylinder.rod_diameter", "valve.close_angle",
                "valve.inlet_area", "valve.outlet_area"]

# Paper (seed 003, Sec. 5-6, Figs. 13-17): nominal values and the span of the +-10 % studies.
PAPER = {
    "t_vertical": (232.0, (222.5, 243.0)),
    "p_cap_peak": (12.4e6, (11.8e6, 13.0e6)),
    "p_rod_hold": (2.0e6, None),
    "f_joint_a0": (465e3, (424.5e3, 597.5e3)),
}


def run(stop_time=300.0, step=1e-3, record_every=0.01, progress=None):
    """One coupled run; returns (Result, mechanics parameters, drive parameters)."""
    with cranemaster.Slave(cranemaster.fmu_path("AugerLuffingMechanics")) as mech, \
            cranemaster.Slave(cranemaster.fmu_path("AugerLuffingDrive")) as drive:
        res = cranemaster.cosimulate(mech, drive, stop_time, step, scheme="gauss-seidel", record_every=record_every,
                                     progress=progress)
        mp, dp = mech.get(MECH_PARAMS), drive.get(DRIVE_PARAMS)
    return res, mp, dp


def lift_off(res) -> dict:
    """First recorded sample after the boom left its transport rest (rest moment zero again
    after having carried the boom)."""
    sm = res["boom.stop_moment"]
    loaded = np.nonzero(sm > 0)[0]
    if not loaded.size:
        return {}
    free = np.nonzero((sm == 0) & (np.arange(sm.size) > loaded[0]))[0]
    if not free.size:
        return {}
    k = int(free[0])
    return {"time": float(res.time[k]), "jointA.force": float(res["jointA.force"][k]),
            "cylinder.force": float(res["cylinder.force"][k]), "boom.angle": float(res["boom.angle"][k])}


def static_joint_a(mp: dict, theta: float = 0.0) -> float:
    """Hand calculation: R_A = -F e_CP + (0, M g) with F = -M_g/h (quasi-static, ideal joints)."""
    c = np.array([mp["geometry.r1"], -mp["geometry.r4"]])
    p = mp["geometry.r3"] * np.array([math.cos(theta), math.sin(theta)])
    e = (p - c) / np.hypot(*(p - c))
    h = p[0] * e[1] - p[1] * e[0]
    w = mp["boom.mass"] * mp["gravity"]
    mg = -w * (math.cos(theta) * mp["boom.cg_x"] - math.sin(theta) * mp["boom.cg_y"])
    return float(np.hypot(*(-(-mg / h) * e + np.array([0.0, w]))))


def summarize(res, mp: dict, dp: dict, startup=None) -> dict:
    t = res.time
    ang = res["boom.angle"]
    pc, pr = res["cylinder.cap_pressure"], res["cylinder.rod_pressure"]
    fa = res["jointA.force"]
    iv = np.nonzero(ang >= dp["valve.close_angle"])[0]
    t90 = float(t[iv[0]]) if iv.size else float("nan")
    op = res["valve.opening"]
    opened = int(np.argmax(op >= op.max()))  # the valve starts closed and opens over valve.open_time
    ic = np.nonzero((op <= 0) & (np.arange(op.size) > opened))[0]
    t_closed = float(t[ic[0]]) if ic.size else float("nan")
    last = t >= t[-1] - 20.0
    luff = (t > 2.0) & (t < (t90 if iv.size else t[-1]))
    early = t <= 2.0
    lo = lift_off(startup if startup is not None else res)
    return {
        "open_time": float(dp.get("valve.open_time", 0.0)),
        "t_vertical": t90,
        "t_closed": t_closed,
        "final_angle_deg": float(np.degrees(ang[-1])),
        "p_cap_peak": float(pc.max()),
        "t_p_cap_peak": float(t[pc.argmax()]),
        "p_cap_peak_luffing": float(pc[luff].max()) if luff.any() else float("nan"),
        "p_rod_hold": float(pr[last].mean()),
        "p_rod_hold_ripple": float(np.ptp(pr[last])),
        "p_cap_hold": float(pc[last].mean()),
        "p_rod_peak_closing": float(pr[t >= t_closed].max()) if ic.size else float("nan"),
        "f_joint_a0": lo.get("jointA.force", float("nan")),
        "t_lift_off": lo.get("time", float("nan")),
        "f_joint_a0_static": static_joint_a(mp, 0.0),
        "f_joint_a_startup_peak": float(fa[early].max()),
        "f_joint_a_hold": float(fa[last].mean()),
        "pump_pressure_max": float(res["pump.pressure"].max()),
        "weight": mp["boom.mass"] * mp["gravity"],
        "area_ratio": dp["cylinder.piston_diameter"] ** 2 / (dp["cylinder.piston_diameter"] ** 2 - dp["cylinder.rod_diameter"] ** 2),
    }


def _dev(x, ref):
    return f"{100 * (x / ref - 1):+.0f} %"


def table(s: dict) -> str:
    def span(key, scale, fmt):
        sp = PAPER[key][1]
        return "–" if sp is None else f"{fmt.format(sp[0] * scale)}–{fmt.format(sp[1] * scale)}"

    rows = [
        ("Time to reach vertical [s] (calibration target: valve.inlet_area)", f"{s['t_vertical']:.1f}", f"≈{PAPER['t_vertical'][0]:.0f}", span("t_vertical", 1, "{:.1f}"),
         _dev(s["t_vertical"], PAPER["t_vertical"][0])),
        ("Peak cap pressure [MPa] (whole run; start-up transient at "
         f"{s['t_p_cap_peak']:.2f} s)", f"{s['p_cap_peak'] / 1e6:.2f}", f"≈{PAPER['p_cap_peak'][0] / 1e6:.1f}",
         span("p_cap_peak", 1e-6, "{:.1f}"), _dev(s["p_cap_peak"], PAPER["p_cap_peak"][0])),
        ("Peak cap pressure while luffing [MPa] (t > 2 s; calibration target: boom.cg_x)", f"{s['p_cap_peak_luffing'] / 1e6:.2f}", f"≈{PAPER['p_cap_peak'][0] / 1e6:.1f}",
         span("p_cap_peak", 1e-6, "{:.1f}"), _dev(s["p_cap_peak_luffing"], PAPER["p_cap_peak"][0])),
        ("Steady rod pressure after closing [MPa] (last 20 s; calibration target: boom.cg_y)", f"{s['p_rod_hold'] / 1e6:.2f}", f"≈{PAPER['p_rod_hold'][0] / 1e6:.0f}",
         "– (test: ≈2)", _dev(s["p_rod_hold"], PAPER["p_rod_hold"][0])),
        (f"Initial joint-A force [kN] (at lift-off, t = {s['t_lift_off']:.3f} s; prediction)", f"{s['f_joint_a0'] / 1e3:.0f}",
         f"≈{PAPER['f_joint_a0'][0] / 1e3:.0f}", span("f_joint_a0", 1e-3, "{:.0f}"), _dev(s["f_joint_a0"], PAPER["f_joint_a0"][0])),
        ("Joint-A force, start-up peak [kN] (t ≤ 2 s; prediction)", f"{s['f_joint_a_startup_peak'] / 1e3:.0f}",
         f"≈{PAPER['f_joint_a0'][0] / 1e3:.0f}", span("f_joint_a0", 1e-3, "{:.0f}"), _dev(s["f_joint_a_startup_peak"], PAPER["f_joint_a0"][0])),
    ]
    out = ["| Quantity | This model | Paper (nominal) | Paper ±10 % studies | Model vs paper |", "|---|---|---|---|---|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def markdown(s: dict, wall: float | None = None, step: float = 1e-3, stop: float = 300.0) -> str:
    lines = [
        "# Seed 003: auger-driller luffing through the two FMUs",
        "",
        f"`scripts/demo_seed003.py`: AugerLuffingMechanics.fmu + AugerLuffingDrive.fmu, Gauss-Seidel, "
        f"{step * 1e3:g} ms communication step, {stop:g} s.",
        "Paper values: seed 003, Sec. 5-6 and Figs. 13-17 (nominal read from the figures; the ±10 % column is the range of "
        "the r1, r3, r4 variation studies). Which figures are calibration targets and which are predictions, "
        "and the ±10 % studies recomputed: [seed003.md](seed003.md).",
        "",
        table(s),
        "",
        "Other results:",
        "",
        f"* Valve fully closed at t = {s['t_closed']:.2f} s; final boom angle {s['final_angle_deg']:.3f}°.",
        f"* After closing: cap pressure {s['p_cap_hold'] / 1e6:.2f} MPa (trapped behind the check valve and cavitating: "
        "the cavitation limit, −1 bar gauge; paper: ≈0), "
        f"rod-pressure ripple over the last 20 s {s['p_rod_hold_ripple'] / 1e3:.1f} kPa, "
        f"rod-pressure peak at closing {s['p_rod_peak_closing'] / 1e6:.2f} MPa.",
        f"* Static hand value of the joint-A force on the rest (θ = 0): {s['f_joint_a0_static'] / 1e3:.1f} kN; "
        f"steady joint-A force after closing {s['f_joint_a_hold'] / 1e3:.1f} kN (weight {s['weight'] / 1e3:.1f} kN plus the "
        "pull of the cylinder that holds the over-centre boom).",
        f"* Highest pump pressure {s['pump_pressure_max'] / 1e6:.3f} MPa (unloading valve setting 25 MPa + override).",
        "",
        "Notes:",
        "",
        "* The whole-run peak cap pressure is the lift-off transient: the oil column against the boom (≈8 Hz) "
        "overshoots the static 12.3 MPa a little while the directional valve opens over valve.open_time "
        f"({s['open_time']:.1f} s, assumed: the measured curves show no start-up spike; with an instant opening the "
        "overshoot reaches ≈14 MPa). While luffing the cap pressure follows the static value plus the rod-side "
        "back-pressure of the counterbalance and directional valves.",
        "* The joint-A force at lift-off is the static value: the model's joints are ideal and its centre of gravity "
        "was calibrated to the cap pressure; the paper's 425–598 kN are not reached with M = 9.5 t at that CG (the "
        "static estimate by hand is 282 kN). The paper's values must include "
        "start-up dynamics of its compliant joints, or a mass and CG that its Table 1 does not give.",
        "* After closing, the over-centre boom hangs on the rod side, held by the counterbalance valve (piloted from "
        "pipe 2); the cap chamber, trapped behind the check valve, expands into a cavity (mass-conserving cavitation) "
        "and sits at the cavitation limit. The headline figures are calibration targets, not results: the meter-in "
        "area was set for the ≈232 s time to vertical, boom.cg_x for the cap pressure, boom.cg_y for the ≈2 MPa rod "
        "pressure, valve.open_time against a start-up spike and cylinder.friction for the 30 s settling. The "
        "predictions (joint-A force, the ±10 % geometry studies) are in [seed003.md](seed003.md).",
        "",
        "![seed-003 luffing](seed003_luffing.png)",
        "",
    ]
    return "\n".join(lines)


def write_csv(res, path: str):
    """Every recorded output, the header naming each column with its SI unit: "boom.angle [rad]"."""
    res.to_csv(path, fmt="%.10g")


def plot(res, s: dict, path: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = res.time
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    ax[0].plot(t, np.degrees(res["boom.angle"]), color="C0")
    ax[0].set_ylabel("boom angle [deg]")
    ax[0].set_ylim(-5, 100)
    ax[1].plot(t, res["cylinder.cap_pressure"] / 1e6, label="cap (piston) chamber", color="C3")
    ax[1].plot(t, res["cylinder.rod_pressure"] / 1e6, label="rod chamber", color="C2")
    ax[1].set_ylabel("pressure [MPa]")
    ax[1].legend(loc="upper right")
    ax[2].plot(t, res["jointA.force"] / 1e3, color="C1")
    ax[2].set_ylabel("joint-A force [kN]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        if math.isfinite(s["t_closed"]):
            a.axvline(s["t_closed"], color="k", lw=0.8, ls="--")
    ax[0].annotate(f"vertical at {s['t_vertical']:.1f} s, valve closed", xy=(s["t_closed"], 90), xytext=(120, 60),
                   arrowprops=dict(arrowstyle="->"), fontsize=9)
    fig.suptitle("Seed 003 auger driller: luffing 0 → 90° (mechanics FMU + drive FMU, Gauss-Seidel, 1 ms)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_all(res, s: dict, results_dir: str, docs_dir: str, wall=None, step=1e-3, stop=300.0) -> dict:
    paths = {"csv": os.path.join(results_dir, "seed003.csv"), "png": os.path.join(docs_dir, "seed003_luffing.png"),
             "md": os.path.join(docs_dir, "seed003_results.md")}
    write_csv(res, paths["csv"])
    plot(res, s, paths["png"])
    os.makedirs(docs_dir, exist_ok=True)
    with open(paths["md"], "w") as f:
        f.write(markdown(s, wall, step, stop))
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stop-time", type=float, default=300.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--record-every", type=float, default=0.01)
    ap.add_argument("--results-dir", default=os.path.join(ROOT, "results"), help="CSV (and, by default, plot and table)")
    ap.add_argument("--write-docs", action="store_true",
                    help="write the plot and the table to docs/ (the committed docs/seed003_luffing.png and docs/seed003_results.md)")
    ap.add_argument("--docs-dir", default=None, help="where the plot and the table go (default: --results-dir, or docs/ with --write-docs)")
    ap.add_argument("--progress", dest="progress", action="store_true", default=None, help="always show the progress bar")
    ap.add_argument("--no-progress", dest="progress", action="store_false", help="never show it (default: on a terminal)")
    a = ap.parse_args(argv)
    if a.docs_dir is None:
        a.docs_dir = os.path.join(ROOT, "docs") if a.write_docs else a.results_dir
    for n in ("AugerLuffingMechanics", "AugerLuffingDrive"):
        if not os.path.exists(cranemaster.fmu_path(n)):
            sys.exit(f"{cranemaster.fmu_path(n)} missing: run `cargo run --release --bin package` first")
    print(f"co-simulating {a.stop_time:g} s of luffing at a {a.step * 1e3:g} ms step (Gauss-Seidel) ...", flush=True)
    t0 = time.time()
    res, mp, dp = run(a.stop_time, a.step, a.record_every, progress=a.progress)
    wall = time.time() - t0
    print(f"  done in {wall:.0f} s wall time; the first second again at every step (lift-off) ...", flush=True)
    # The lift-off lies between two 0.01 s samples: the first second again, at every step.
    startup, _, _ = run(min(1.0, a.stop_time), a.step, None, progress=a.progress)
    s = summarize(res, mp, dp, startup)
    paths = write_all(res, s, a.results_dir, a.docs_dir, wall, a.step, a.stop_time)
    print(table(s))
    print()
    for k, p in paths.items():
        print(f"wrote {os.path.relpath(p, ROOT)}")


if __name__ == "__main__":
    main()
