#!/usr/bin/env python3
"""Seed-001 demo: the pile driver's 2-DOF luffing mechanism erected with the three retraction
strategies through the two FMUs.

Co-simulates dist/PileLuffingMechanics.fmu and dist/PileLuffingDrive.fmu with the Python master
(python/cranemaster.py: Gauss-Seidel, 5 ms communication step; the mechanics' calculated
holding forces initialise the drive's pressures) and writes

* results/seed001.csv            all outputs of both FMUs every 0.1 s, one block per strategy
* docs/seed001_hinge_forces.png  hinge forces A, B, C, D versus mast angle per strategy (seed Fig. 7)
* docs/seed001_time.png          mast angle, cylinder lengths and rod pressures versus time
* docs/seed001_results.md        the Section 5.3 table next to the seed's values (also printed)

The docs/ files go to results/ unless --write-docs is given. Build the FMUs first:
cargo run --release --bin package.
"""

from __future__ import annotations

import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# plots and the results page: results/ (not committed); docs/ with --write-docs
DOCS_OUT = os.path.join(ROOT, "results")
sys.path.insert(0, os.path.join(ROOT, "python"))

import cranemaster  # noqa: E402

MECH = "PileLuffingMechanics"
DRIVE = "PileLuffingDrive"

# Seed 001, Section 5.3 (planar values; kN, deg, s).
SEED = {
    "start": {"D": 301.6, "B": 360.7, "A": 363.8, "C": -239.4},
    "end": {"D": -30.1, "B": 75.6, "A": 7.54, "C": -32.7},
    1: {"time": 133, "switch": 35, "c_sign": 32, "D_peak": (311.3, "rear starts"), "A_peak": (297.2, "front starts"),
        "C_pos": (97.4, 52), "D_max": (369.3, 52)},
    2: {"time": 133, "switch": 58, "c_sign": 49, "A_peak": (375.4, "front starts"), "D_peak": (119.9, "rear starts"),
        "C_pos": (22.3, 66)},
    3: {"time": 82, "switch": 71, "c_sign": 4, "C_pos": (94.2, 72)},
}


END_DELAY = 5.0  # s: the seed's end forces "5 s after luffing"


def run_strategy(strategy: int, step: float = 5e-3, stop_time: float = 160.0, record_every: float = 0.1,
                 drive_params: dict | None = None, scheme: str = "gauss-seidel"):
    mech = cranemaster.Slave(cranemaster.fmu_path(MECH))
    drive = cranemaster.Slave(cranemaster.fmu_path(DRIVE))
    dp = {"strategy": strategy}
    dp.update(drive_params or {})
    state = {"rows": 0, "last": None}

    def stop_when(r):
        # Keep recording until 5 s after luffing completed (settling on the locked oil). The
        # master calls this after every communication step with the last *recorded* row, so
        # count rows (one per record_every from t = 0), not calls.
        if r is not state["last"]:
            state["last"] = r
            state["rows"] += 1
        fin = r["luffing.finish_time"]
        return fin > 0 and (state["rows"] - 1) * record_every >= fin + END_DELAY + record_every - 1e-9

    try:
        res = cranemaster.cosimulate(mech, drive, stop_time, step, scheme=scheme, drive_params=dp,
                                     record_every=record_every, stop_when=stop_when)
    finally:
        mech.free()
        drive.free()
    return res


def quasi_static(x1: float, x2: float) -> dict:
    """Hinge forces of the mechanics FMU alone at rest in a posture under its holding forces."""
    m = cranemaster.Slave(cranemaster.fmu_path(MECH))
    try:
        m.fmu.setupExperiment(startTime=0.0)
        m.set_by_name({"front.initial_retraction": x1, "rear.initial_retraction": x2})
        m.fmu.enterInitializationMode()
        hold = m.get(["front.holding_force", "rear.holding_force"])
        m.set_by_name({"front.force": hold["front.holding_force"], "rear.force": hold["rear.holding_force"]})
        out = m.get(["mast.angle", "hingeA.signed_force", "hingeB.force", "hingeC.signed_force", "hingeD.signed_force",
                     "check.ground_force_y", "check.mast_moment_residual", "check.frame_moment_residual"])
        out.update(hold)
        m.fmu.exitInitializationMode()
    finally:
        m.free()
    return out


def sign_changes(alpha, f, below=86.0):
    idx = np.where(np.sign(f[:-1]) != np.sign(f[1:]))[0]
    return [float(np.degrees(alpha[i + 1])) for i in idx if np.degrees(alpha[i + 1]) < below]


def summary(res, strategy):
    fin = float(res["luffing.finish_time"][-1])
    n = int(np.searchsorted(res.time, fin)) + 1  # peaks over the luffing only
    whole = res
    res = cranemaster.Result(whole.time[:n], {k: v[:n] for k, v in whole.data.items()})
    a = res["mast.angle"]
    deg = np.degrees(a)
    s = {"time": float(res["luffing.finish_time"][-1]), "alpha_end": float(deg[-1])}
    for h, name in (("A", "hingeA.signed_force"), ("B", "hingeB.force"), ("C", "hingeC.signed_force"), ("D", "hingeD.signed_force")):
        f = res[name] / 1e3
        s["start_" + h] = float(f[0])
        # at exactly 5 s after the finish (linear between the 0.1 s records)
        s["end_" + h] = float(np.interp(fin + END_DELAY, whole.time, whole[name]) / 1e3)
        k = int(np.argmax(np.abs(f)))
        s["peak_" + h] = (float(f[k]), float(deg[k]))
        kp = int(np.argmax(f))
        s["max_" + h] = (float(f[kp]), float(deg[kp]))
        below = np.where(deg < 86.0, f, -np.inf)  # without the end-of-luffing load reversal
        kb = int(np.argmax(below))
        s["max86_" + h] = (float(f[kb]), float(deg[kb]))
    for ch in ("front", "rear"):
        f = res[ch + ".driving_force"] / 1e3
        k = int(np.argmax(f))
        s["drive_" + ch] = (float(f[k]), float(deg[k]))
        s["p_" + ch] = float(np.max(res[ch + ".rod_pressure"]) / 1e6)
    # switch angle: the first pair fully retracted
    first = {1: "rear.retracted", 2: "front.retracted", 3: "rear.retracted"}[strategy]
    done = res[first] if first in res.data else None
    # booleans are not recorded; use the position instead
    pos = res[first.split(".")[0] + ".position"]
    k = int(np.argmax(pos < 1e-3))
    s["switch"] = float(deg[k])
    s["c_sign"] = sign_changes(a, res["hingeC.signed_force"])
    s["supply_max"] = float(np.max(res["supply.flow"]) * 60000)
    return s


def table(sums):
    L = []
    L.append("| quantity | S1 model | S1 seed | S2 model | S2 seed | S3 model | S3 seed |")
    L.append("|---|---|---|---|---|---|---|")
    def row(label, f, seed):
        L.append("| " + label + " | " + " | ".join(f"{f(sums[s])} | {seed(s)}" for s in (1, 2, 3)) + " |")
    row("luffing time [s]", lambda x: f"{x['time']:.1f}", lambda s: SEED[s]["time"])
    row("first pair in at alpha [deg]", lambda x: f"{x['switch']:.1f}", lambda s: SEED[s]["switch"])
    row("final alpha [deg]", lambda x: f"{x['alpha_end']:.1f}", lambda s: 90)
    row("hinge C sign change at alpha [deg] (< 86 deg)", lambda x: ", ".join(f"{v:.0f}" for v in x["c_sign"]) or "none", lambda s: SEED[s]["c_sign"])
    for h in "ABCD":
        row(f"start {h} [kN]", lambda x, h=h: f"{x['start_' + h]:.1f}", lambda s, h=h: SEED["start"][h])
    for h in "ABCD":
        row(f"{h} 5 s after luffing (dynamic, see text) [kN]", lambda x, h=h: f"{x['end_' + h]:.1f}", lambda s, h=h: SEED["end"][h])
    def seedpeak(s, key):
        v = SEED[s].get(key)
        return "-" if v is None else (f"{v[0]} ({v[1]})" if isinstance(v[1], str) else f"{v[0]} @ {v[1]}")
    row("peak A (= F1) [kN] @ alpha", lambda x: f"{x['max_A'][0]:.1f} @ {x['max_A'][1]:.0f}", lambda s: seedpeak(s, "A_peak"))
    row("peak D (= F2) [kN] @ alpha", lambda x: f"{x['max_D'][0]:.1f} @ {x['max_D'][1]:.0f}", lambda s: seedpeak(s, "D_max") if s == 1 else seedpeak(s, "D_peak"))
    row("peak B [kN] @ alpha", lambda x: f"{x['max_B'][0]:.1f} @ {x['max_B'][1]:.0f}", lambda s: "-")
    row("max positive C, alpha < 86 deg [kN] @ alpha", lambda x: f"{x['max86_C'][0]:.1f} @ {x['max86_C'][1]:.0f}", lambda s: seedpeak(s, "C_pos"))
    row("max C incl. end transient [kN] @ alpha", lambda x: f"{x['max_C'][0]:.1f} @ {x['max_C'][1]:.1f}", lambda s: "impact at 90")
    row("peak per-cylinder force front [kN] @ alpha", lambda x: f"{x['drive_front'][0]:.1f} @ {x['drive_front'][1]:.0f}", lambda s: "-")
    row("peak per-cylinder force rear [kN] @ alpha", lambda x: f"{x['drive_rear'][0]:.1f} @ {x['drive_rear'][1]:.0f}", lambda s: "-")
    row("peak rod pressure front / rear [MPa]", lambda x: f"{x['p_front']:.1f} / {x['p_rear']:.1f}", lambda s: "<= 30 rated")
    row("peak supply flow [L/min]", lambda x: f"{x['supply_max']:.1f}", lambda s: "<= 90 rated")
    return "\n".join(L)


def main():
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write-docs", action="store_true",
                    help="write the plots and the results page to docs/ (committed files) instead of results/")
    args = ap.parse_args()
    global DOCS_OUT
    DOCS_OUT = os.path.join(ROOT, "docs" if args.write_docs else "results")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = {s: run_strategy(s) for s in (1, 2, 3)}
    sums = {s: summary(results[s], s) for s in (1, 2, 3)}
    # CSV: one block per strategy
    os.makedirs(os.path.join(ROOT, "results"), exist_ok=True)
    names = list(results[1].data)
    with open(os.path.join(ROOT, "results", "seed001.csv"), "w") as fh:
        fh.write(",".join(["strategy", "time"] + names) + "\n")
        for s, r in results.items():
            for k in range(len(r.time)):
                fh.write(",".join([str(s), f"{r.time[k]:.4f}"] + [f"{float(r.data[n][k]):.6g}" for n in names]) + "\n")
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.5), sharey=True)
    for ax, s in zip(axs, (1, 2, 3)):
        r = results[s]
        n = int(np.searchsorted(r.time, sums[s]["time"])) + 1  # the luffing itself, as Fig. 7
        deg = np.degrees(r["mast.angle"][:n])
        for name, lab in (("hingeA.signed_force", "A"), ("hingeB.force", "B"), ("hingeC.signed_force", "C"), ("hingeD.signed_force", "D")):
            ax.plot(deg, r[name][:n] / 1e3, label=lab)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylim(-500, 600)  # the end-of-stroke transient at 90 deg is clipped (see table)
        ax.set_title(f"strategy {s} (t = {sums[s]['time']:.0f} s)")
        ax.set_xlabel("mast angle alpha [deg]")
        ax.grid(True, alpha=0.3)
    axs[0].set_ylabel("hinge force [kN] (A, D, C signed: tension +)")
    axs[0].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS_OUT, "seed001_hinge_forces.png"), dpi=110)
    fig, axs = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for s in (1, 2, 3):
        r = results[s]
        axs[0].plot(r.time, np.degrees(r["mast.angle"]), label=f"S{s}")
        axs[1].plot(r.time, r["front.length"], label=f"S{s} d1")
        axs[1].plot(r.time, r["rear.length"], "--", label=f"S{s} d2")
        axs[2].plot(r.time, r["front.rod_pressure"] / 1e6, label=f"S{s} front")
        axs[2].plot(r.time, r["rear.rod_pressure"] / 1e6, "--", label=f"S{s} rear")
    axs[0].set_ylabel("alpha [deg]")
    axs[1].set_ylabel("planar length [m]")
    axs[2].set_ylabel("rod pressure [MPa]")
    axs[2].set_xlabel("time [s]")
    for ax in axs:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS_OUT, "seed001_time.png"), dpi=110)
    t = table(sums)
    qs = {"start": quasi_static(0.0, 0.0), "end": quasi_static(3.84, 2.17)}
    q = ["", "Quasi-static hinge forces (mechanics FMU at rest under its holding forces) [kN]:", "",
         "| posture | alpha [deg] | A model | A seed | B model | B seed | C model | C seed | D model | D seed |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for k, v in qs.items():
        q.append(f"| {k} | {np.degrees(v['mast.angle']):.2f} | " + " | ".join(
            f"{v[n] / 1e3:.1f} | {SEED[k][h]}" for h, n in (("A", "hingeA.signed_force"), ("B", "hingeB.force"),
                                                          ("C", "hingeC.signed_force"), ("D", "hingeD.signed_force"))) + " |")
    t = t + "\n" + "\n".join(q)
    print(t)
    with open(os.path.join(DOCS_OUT, "seed001_results.md"), "w") as fh:
        fh.write("# Seed 001 results (generated by scripts/demo_seed001.py)\n\n")
        fh.write("Planar forces, signed as in the seed's text: A, D along the cylinder (tension +), C along the frame C-E "
                 "(compression -), B magnitude. Gauss-Seidel co-simulation, 5 ms communication step.\n\n")
        fh.write(t + "\n")


if __name__ == "__main__":
    main()
