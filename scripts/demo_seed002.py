#!/usr/bin/env python3
"""Seed 002 (Sun & Kleeberger 2003): slewing of a hydraulic mobile crane, mechanics FMU +
drive FMU co-simulated through fmpy (python/cranemaster.py).

Runs the seed's Section 6 scenarios and writes
  results/seed002.csv            time series of rotary 1/2/3 (seed preset)
  results/seed002_summary.csv    the key numbers of every run
  docs/seed002_results.md        the side-by-side table (numbers next to the seed's)
  docs/seed002_fig7_speed.png, _fig8_tip.png, _fig10_speed_sweep.png, _fig11_torque.png,
  docs/seed002_fig12_pressures.png, _convergence.png, _presets.png

The docs/ files go to results/ unless --write-docs is given.

Usage: python3 scripts/demo_seed002.py [--quick] [--write-docs]   (--quick: fewer sweep points and elements)
"""

import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# plots and the results page: results/ (not committed); docs/ with --write-docs
DOCS_OUT = os.path.join(ROOT, "results")
sys.path.insert(0, os.path.join(ROOT, "python"))
import cranemaster as cm  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RPM = math.pi / 30.0
MECH, DRIVE = "SlewingCraneMechanics", "SlewingCraneDrive"
STEP = 2e-3
T_END = 30.0
ROTARY = {"rotary 1": (5.0, 0.10, 0.4), "rotary 2": (10.0, 0.12, 0.4), "rotary 3": (25.0, 0.128, 0.4)}
SEED = {"rotary 1": (4.0, 14.0), "rotary 2": (2.0, 12.0), "rotary 3": (2.0, 12.0)}


def pair(w, drive_params=None, mech_params=None, t_end=T_END):
    m, d = cm.Slave(cm.fmu_path(MECH)), cm.Slave(cm.fmu_path(DRIVE))
    try:
        return cm.cosimulate(m, d, t_end, STEP, mech_params=mech_params, drive_params=drive_params,
                             inputs_at=lambda t: {"controller.setpoint": w if t < 10.0 else 0.0}, record_every=0.01)
    finally:
        m.free()
        d.free()


def forced(ramp, speed=0.5 * RPM, mech_params=None):
    m = cm.Slave(cm.fmu_path(MECH))
    try:
        p = {"forcing.enabled": True, "forcing.ramp_time": ramp, "forcing.speed": speed}
        p.update(mech_params or {})
        return cm.simulate_single(m, T_END, STEP, params=p, record_every=0.01)
    finally:
        m.free()


STATIC_KEYS = ["boom.angle", "ties.force", "ties.length", "boom.inplane_tip_deflection", "boom.tip_radius_unloaded",
               "boom.tip_height", "boom.inplane_frequency", "boom.lateral_frequency", "boom.slew_inertia",
               "boom.axial_force_foot"]


def static(n, extra=None):
    """Static in-plane state and first frequencies of the mechanics FMU with n elements."""
    s = cm.Slave(cm.fmu_path(MECH))
    try:
        s.fmu.setupExperiment(startTime=0.0)
        s.set_by_name(dict({"boom.elements": n}, **(extra or {})))
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
        return s.get(STATIC_KEYS)
    finally:
        s.free()


def crossing(t, cond):
    idx = np.flatnonzero(cond)
    return float(t[idx[0]]) if idx.size else float("nan")


def summary(name, r, w):
    t, s = r.time, r["slewing.speed"]
    tip = r["boom.tip_displacement"]
    k = int(np.argmax(np.abs(tip)))
    out = {
        "run": name,
        "t95_s": crossing(t, s >= 0.95 * w) if w > 0 else float("nan"),
        "t_stop5_s": crossing(t, (t > 10.0) & (s <= 0.05 * w)) if w > 0 else float("nan"),
        "max_speed_rpm": float(np.max(s) / RPM),
        "max_tip_mm": float(np.max(np.abs(tip)) * 1e3),
        "t_max_tip_s": float(t[k]),
        "max_tip_accel_mm": float(np.max(np.abs(tip[t <= 10.0])) * 1e3),
        "max_tip_brake_mm": float(np.max(np.abs(tip[t > 10.0])) * 1e3),
        "max_swing_mm": float(np.max(np.abs(r["load.swing_tangential"])) * 1e3),
    }
    if "motor.torque" in r.data:
        tq = r["motor.torque"]
        pa, pb = r["regulator.pressure_a"], r["regulator.pressure_b"]
        out.update({
            "max_torque_Nm": float(np.max(tq)),
            "min_torque_Nm": float(np.min(tq)),
            "t_min_torque_s": float(t[int(np.argmin(tq))]),
            "max_relief_Lmin": float(np.max(np.abs(r["relief.flow"])) * 6e4),
            "max_pump_fraction": float(np.max(r["pump.displacement_fraction"])),
            "pa_pb_mean_dev_bar": float(np.max(np.abs(0.5 * (pa + pb) - 50e5)) / 1e5),
            "pa_max_bar": float(np.max(pa) / 1e5),
            "pb_min_bar": float(np.min(pb) / 1e5),
        })
    else:
        out["max_required_torque_Nm"] = float(np.max(np.abs(r["slewing.required_torque"])))
    return out


def main():
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer sweep points and elements")
    ap.add_argument("--write-docs", action="store_true",
                    help="write the plots and the results page to docs/ (committed files) instead of results/")
    args = ap.parse_args()
    global DOCS_OUT
    DOCS_OUT = os.path.join(ROOT, "docs" if args.write_docs else "results")
    quick = args.quick
    os.makedirs(os.path.join(ROOT, "results"), exist_ok=True)
    os.makedirs(os.path.join(DOCS_OUT), exist_ok=True)
    if not all(os.path.exists(cm.fmu_path(n)) for n in (MECH, DRIVE)):
        sys.exit("build the FMUs first: cargo run --release --bin package")
    w = 0.5 * RPM
    runs, rows = {}, []
    for name, (kp, tp, tv) in ROTARY.items():
        print("==", name)
        runs[name] = pair(w, {"controller.kp": kp, "controller.tp": tp, "controller.tv": tv})
        rows.append(summary(name, runs[name], w))
    for ramp in (2.0, 4.0):
        name = "forced %.0f s ramp" % ramp
        print("==", name)
        runs[name] = forced(ramp)
        rows.append(summary(name, runs[name], w))
    # presets and readings
    variants = {
        "rotary 1, error in rpm (k = 9.549)": ({"controller.error_gain": 30.0 / math.pi}, w),
        "rotary 3, literal eq. 28": ({"controller.kp": 25.0, "controller.tp": 0.128, "loop.literal_eq28": True}, w),
        "rotary 1, clamped at x1max, 0.5 rpm": ({"pump.clamp_displacement": True}, w),
        "rotary 1, physical preset (clamp + anti-windup, 0.36 rpm)": ({"pump.clamp_displacement": True}, 0.36 * RPM),
        "rotary 1, clamped at x1max, 0.5 rpm, no anti-windup": ({"pump.clamp_displacement": True, "controller.anti_windup": False}, w),
    }
    for name, (p, ww) in variants.items():
        print("==", name)
        runs[name] = pair(ww, p)
        s = summary(name, runs[name], ww)
        rows.append(s)
    # Fig. 10: peak tip displacement vs slewing speed, rotary 1 gains
    speeds = [0.1, 0.3, 0.5] if quick else [0.1, 0.2, 0.3, 0.4, 0.5]
    sweep = []
    for sp in speeds:
        print("== speed %.1f rpm" % sp)
        r = runs["rotary 1"] if sp == 0.5 else pair(sp * RPM)
        sweep.append((sp, float(np.max(np.abs(r["boom.tip_displacement"]))) * 1e3))
    # element-count convergence of the peak tip displacement (rotary 1)
    counts = [2, 4, 8] if quick else [2, 4, 8, 16, 32]
    statics = [(n, static(n)) for n in [1, 2, 4, 8, 16, 32]]
    geo = {"boom.geometric_stiffness": True}
    static_geo = static(8, geo)
    print("== rotary 1 with geometric stiffness")
    run_geo = pair(w, mech_params=geo)
    sum_geo = summary("rotary 1, geometric stiffness", run_geo, w)
    conv = []
    for n in counts:
        print("== %d elements" % n)
        r = runs["rotary 1"] if n == 8 else pair(w, mech_params={"boom.elements": n})
        conv.append((n, float(np.max(np.abs(r["boom.tip_displacement"]))) * 1e3))

    # ---- files
    cols = ["time"]
    series = {}
    for name in ROTARY:
        r = runs[name]
        for k in ("slewing.speed", "motor.torque", "boom.tip_displacement", "load.swing_tangential", "rope.force",
                  "regulator.pressure_a", "regulator.pressure_b", "loop.pressure_a", "loop.pressure_b", "pump.setting",
                  "pump.flow", "motor.flow", "relief.flow", "controller.force"):
            series["%s|%s" % (name.replace(" ", ""), k)] = r[k]
    t = runs["rotary 1"].time
    cols += list(series)
    np.savetxt(os.path.join(ROOT, "results", "seed002.csv"), np.column_stack([t] + list(series.values())), delimiter=",",
               header=",".join(cols), comments="")
    keys = sorted({k for r in rows for k in r if k != "run"})
    with open(os.path.join(ROOT, "results", "seed002_summary.csv"), "w") as f:
        f.write("run," + ",".join(keys) + "\n")
        for r in rows:
            f.write('"%s",' % r["run"] + ",".join("%.6g" % r.get(k, float("nan")) for k in keys) + "\n")
        f.write("\n# speed sweep rpm,max tip mm\n")
        for sp, x in sweep:
            f.write("%.2f,%.3f\n" % (sp, x))
        f.write("\n# elements,max tip mm\n")
        for n, x in conv:
            f.write("%d,%.3f\n" % (n, x))

    fit = np.polyfit([s for s, _ in sweep], [x for _, x in sweep], 1)
    pred = np.polyval(fit, [s for s, _ in sweep])
    ss = 1 - np.sum((np.array([x for _, x in sweep]) - pred) ** 2) / np.sum((np.array([x for _, x in sweep]) - np.mean([x for _, x in sweep])) ** 2)
    by = {r["run"]: r for r in rows}
    md = ["# Seed 002 results (generated by scripts/demo_seed002.py)", "",
          "Seed preset: error gain k = 180/pi s/rad (error in deg/s), unclamped regulator, two-line loop, "
          "derivative on the measured speed; communication step %.0f ms, Gauss-Seidel." % (STEP * 1e3), "",
          "| run | 95 % of 0.5 rpm [s] (seed) | back to 5 % [s] (seed) | stop time after 10 s [s] | peak tip [mm] (at s) | "
          "peak tip accel./brake [mm] | max/min torque [N m] | max relief [L/min] | pump max xs/x1max | max |(pa+pb)/2 - 50| [bar] |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for name in ROTARY:
        r = by[name]
        rise, stop = SEED[name]
        md.append("| %s | %.2f (%.1f) | %.2f (%.1f) | %.2f | %.0f (%.1f) | %.0f / %.0f | %.0f / %.0f | %.1f | %.3f | %.2f |" % (
            name, r["t95_s"], rise, r["t_stop5_s"], stop, r["t_stop5_s"] - 10.0, r["max_tip_mm"], r["t_max_tip_s"],
            r["max_tip_accel_mm"], r["max_tip_brake_mm"], r["max_torque_Nm"], r["min_torque_Nm"], r["max_relief_Lmin"],
            r["max_pump_fraction"], r["pa_pb_mean_dev_bar"]))
    md += ["", "Kinematic forcing (trapezoid, mechanics FMU alone):", "",
           "| profile | peak tip [mm] (at s) | accel./brake [mm] | max required torque [N m] |", "|---|---|---|---|"]
    for ramp in (2.0, 4.0):
        r = by["forced %.0f s ramp" % ramp]
        md.append("| %.0f s ramps | %.0f (%.1f) | %.0f / %.0f | %.0f |" % (ramp, r["max_tip_mm"], r["t_max_tip_s"], r["max_tip_accel_mm"],
                                                                         r["max_tip_brake_mm"], r["max_required_torque_Nm"]))
    md += ["", "Presets and readings:", "", "| run | max speed [rpm] | 95 % [s] | stop 5 % [s] | peak tip [mm] | max/min torque [N m] | pump max xs/x1max |",
           "|---|---|---|---|---|---|---|"]
    for name in variants:
        r = by[name]
        md.append("| %s | %.4f | %.2f | %.2f | %.0f | %.0f / %.0f | %.3f |" % (name, r["max_speed_rpm"], r["t95_s"], r["t_stop5_s"], r["max_tip_mm"],
                                                                           r["max_torque_Nm"], r["min_torque_Nm"], r["max_pump_fraction"]))
    md += ["", "Fig. 10 (rotary 1 gains): peak tip displacement vs commanded speed; linear fit %.0f mm/rpm %+.0f mm, R^2 = %.4f" % (fit[0], fit[1], ss), "",
           "| speed [rpm] | " + " | ".join("%.1f" % s for s, _ in sweep) + " |", "|---|" + "---|" * len(sweep),
           "| peak tip [mm] | " + " | ".join("%.0f" % x for _, x in sweep) + " |", "",
           "Element-count convergence (rotary 1, peak tip displacement):", "",
           "| elements | " + " | ".join(str(n) for n, _ in conv) + " |", "|---|" + "---|" * len(conv),
           "| peak tip [mm] | " + " | ".join("%.1f" % x for _, x in conv) + " |", "",
           "Static state before the run (in plane: pinned foot, one tie truss to the mast head; boom angle iterated so "
           "that the deflected tip is at the 12 m load radius) and first natural frequencies of the unloaded boom:", "",
           "| elements | boom angle [deg] | tie force [kN] | in-plane tip deflection [mm] | unloaded tip radius [m] | tip height [m] | "
           "in-plane f1 [Hz] | lateral f1 [Hz] | boom slew inertia [kg m2] |", "|---|---|---|---|---|---|---|---|---|"]
    for n, st in statics:
        md.append("| %d | %.4f | %.2f | %.2f | %.4f | %.4f | %.5f | %.5f | %.6g |" % (
            n, math.degrees(st["boom.angle"]), st["ties.force"] / 1e3, st["boom.inplane_tip_deflection"] * 1e3,
            st["boom.tip_radius_unloaded"], st["boom.tip_height"], st["boom.inplane_frequency"], st["boom.lateral_frequency"],
            st["boom.slew_inertia"]))
    md += ["", "Geometric stiffness (`boom.geometric_stiffness = true`, off by default): axial compression at the foot "
           "%.0f kN (P-Delta, softening) and tie string stiffness T/l at the tip; lateral f1 %.5f Hz instead of %.5f Hz (8 elements). "
           "Rotary 1: peak tip %.0f mm at %.1f s (linear theory: %.0f mm), accel./brake %.0f / %.0f mm, rise %.2f s, stop %.2f s."
           % (static_geo["boom.axial_force_foot"] / 1e3, static_geo["boom.lateral_frequency"], dict(statics)[8]["boom.lateral_frequency"],
              sum_geo["max_tip_mm"], sum_geo["t_max_tip_s"], by["rotary 1"]["max_tip_mm"], sum_geo["max_tip_accel_mm"],
              sum_geo["max_tip_brake_mm"], sum_geo["t95_s"], sum_geo["t_stop5_s"]), ""]
    with open(os.path.join(DOCS_OUT, "seed002_results.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))

    # ---- plots
    def fig(name, title, ylabel, curves, forced_curves=(), scale=1.0):
        plt.figure(figsize=(8, 4.5))
        for label, r, key in curves:
            plt.plot(r.time, r[key] * scale, label=label)
        for label, r, key in forced_curves:
            plt.plot(r.time, r[key] * scale, "--", label=label)
        plt.xlabel("time [s]")
        plt.ylabel(ylabel)
        plt.title(title)
        plt.grid(True, alpha=0.3)
        plt.legend(fontsize=8)
        plt.tight_layout()
        plt.savefig(os.path.join(DOCS_OUT, "seed002_%s.png" % name), dpi=110)
        plt.close()

    rot = [(n, runs[n], None) for n in ROTARY]
    frc = [("forced %.0f s ramp" % a, runs["forced %.0f s ramp" % a], None) for a in (2.0, 4.0)]
    fig("fig7_speed", "Slewing speed (seed Fig. 7)", "speed [rpm]", [(a, b, "slewing.speed") for a, b, _ in rot],
        [(a, b, "slewing.speed") for a, b, _ in frc], 1 / RPM)
    fig("fig8_tip", "Lateral boom-tip displacement in body yy (seed Fig. 8)", "tip displacement [mm]",
        [(a, b, "boom.tip_displacement") for a, b, _ in rot] + [("rotary 1, geometric stiffness", run_geo, "boom.tip_displacement")],
        [(a, b, "boom.tip_displacement") for a, b, _ in frc], 1e3)
    fig("fig11_torque", "Motor output torque (seed Fig. 11)", "torque [N m]", [(a, b, "motor.torque") for a, b, _ in rot])
    plt.figure(figsize=(8, 4.5))
    for a, b, _ in rot:
        l, = plt.plot(b.time, b["regulator.pressure_a"] / 1e5, label=a + " pa")
        plt.plot(b.time, b["regulator.pressure_b"] / 1e5, "--", color=l.get_color(), label=a + " pb")
    plt.axhline(50, color="k", lw=0.5)
    plt.xlabel("time [s]"); plt.ylabel("pressure [bar]"); plt.title("Regulator chamber pressures pa, pb (seed Fig. 12)")
    plt.grid(True, alpha=0.3); plt.legend(fontsize=8); plt.tight_layout()
    plt.savefig(os.path.join(DOCS_OUT, "seed002_fig12_pressures.png"), dpi=110); plt.close()
    plt.figure(figsize=(6, 4))
    plt.plot([s for s, _ in sweep], [x for _, x in sweep], "o-", label="rotary 1 gains")
    plt.plot([0, 0.5], np.polyval(fit, [0, 0.5]), ":", label="linear fit")
    plt.xlabel("commanded slewing speed [rpm]"); plt.ylabel("peak tip displacement [mm]")
    plt.title("Peak tip displacement vs speed (seed Fig. 10)"); plt.grid(True, alpha=0.3); plt.legend(); plt.tight_layout()
    plt.savefig(os.path.join(DOCS_OUT, "seed002_fig10_speed_sweep.png"), dpi=110); plt.close()
    plt.figure(figsize=(6, 4))
    plt.plot([n for n, _ in conv], [x for _, x in conv], "o-")
    plt.xscale("log", base=2); plt.xlabel("boom elements"); plt.ylabel("peak tip displacement [mm]")
    plt.title("Element-count convergence (rotary 1)"); plt.grid(True, alpha=0.3); plt.tight_layout()
    plt.savefig(os.path.join(DOCS_OUT, "seed002_convergence.png"), dpi=110); plt.close()
    fig("presets", "Slewing speed: presets and readings", "speed [rpm]", [(n, runs[n], "slewing.speed") for n in variants], scale=1 / RPM)


if __name__ == "__main__":
    main()
