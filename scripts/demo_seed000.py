#!/usr/bin/env python3
"""Seed 000 demo: luffing a truck-crane boom from 10 to 60 deg through the two FMUs
(CraneLuffingMechanics + CraneLuffingDrive, co-simulated by python/cranemaster.py), the
acceleration-versus-velocity study and the convergence with the element count.

Writes results/seed000.csv, docs/seed000_luffing.png, docs/seed000_study.png,
docs/seed000_convergence.png and docs/seed000_results.md. Needs dist/*.fmu
(`cargo run --release --bin package`). `--quick` shortens the baseline run. The docs/ files go to
results/ unless --write-docs is given.
"""

import math
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# plots and the results page: results/ (not committed); docs/ with --write-docs
DOCS_OUT = os.path.join(ROOT, "results")
sys.path.insert(0, os.path.join(ROOT, "python"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from seed000 import G, calculated, run, trapezoid  # noqa: E402

DEG = math.pi / 180
# The 10 -> 30 deg study runs with Kp = 0.25 m/rad: stable with margin below 30 deg (closed-loop
# damping >= 0.9 %, docs/seed000.md), and fast enough that the boom realises the reference ramps;
# the default 0.15 (sized for the gain margin at 55-60 deg) lags them, and the lag, not the ramp,
# then sets the acceleration.
STUDY_DRIVE = {"controller.gain": 0.25}
ML = 5300.0


def quasi_static_tip(angles_deg):
    """Static tip deflection at each angle (the mechanics FMU's initial equilibrium)."""
    return np.array([calculated({"boom.initial_angle": a * DEG})["boom.tip_deflection"] for a in angles_deg])


def metrics(r, qs_angles, qs_tip):
    w_qs = np.interp(np.degrees(r["boom.angle"]), qs_angles, qs_tip)
    dyn_tip = r["boom.tip_deflection"] - w_qs
    om = r["boom.angular_velocity"]
    k = max(1, int(round(0.5 / (r.time[1] - r.time[0]))))
    om_s = np.convolve(om, np.ones(k) / k, mode="same")
    acc = np.gradient(om_s, r.time)[k:-k]  # boom acceleration with the bending vibration filtered out
    return {
        "top_speed_deg_s": np.max(r["boom.angular_velocity"]) / DEG,
        "peak_acc_deg_s2": np.max(np.abs(acc)) / DEG,
        "peak_rope_dyn_kN": np.max(np.abs(r["rope.force"] - ML * G)) / 1e3,
        "rope_factor": np.max(r["rope.force"]) / (ML * G),
        "peak_tip_dyn_mm": np.max(np.abs(dyn_tip)) * 1e3,
        "peak_tip_mm": np.max(np.abs(r["boom.tip_deflection"])) * 1e3,
        "peak_swing_deg": np.max(np.abs(r["payload.swing_angle"])) / DEG,
        "peak_pa_MPa": np.max(r["cylinder.pressure_a"]) / 1e6,
        "peak_foot_kN": np.max(r["foot.force"]) / 1e3,
    }


# The acceleration-versus-velocity cases (peak rate [deg/s], ramp time [s]) of 10 -> 30 deg:
# equal commanded speed 0.8 deg/s with 1, 2, 4 s ramps, and equal commanded acceleration
# 0.4 deg/s2 at 0.4, 0.6, 0.8 deg/s (the 0.8/2.0 case is in both).
STUDY_CASES = ((0.8, 1.0), (0.8, 2.0), (0.8, 4.0), (0.4, 1.0), (0.6, 1.5))
STUDY_RESPONSES = ("peak_rope_dyn_kN", "peak_tip_dyn_mm", "peak_swing_deg")
DEFAULT_GAIN = 0.15


def acc_vel_study(gain: float, cases=STUDY_CASES, qs=None, record_every: float = 0.02) -> dict:
    """The acceleration-versus-velocity study on the *realised* motion: each commanded trapezoid
    is run at controller gain `gain`, and every response y (dynamic rope force, dynamic tip
    deflection, swing) is fitted by least squares as y = C * a^ea * v^ev with a the realised peak
    boom acceleration and v the realised top speed (not the commanded ones, which the PI loop
    does not follow exactly). ea > ev means the response grows faster with acceleration than
    with speed: the paper's "acceleration matters more than velocity"."""
    qs_angles, qs_tip = qs if qs is not None else (np.arange(8.0, 33.0, 2.5), None)
    if qs_tip is None:
        qs_tip = quasi_static_tip(qs_angles)
    rows, curves = [], {}
    for rate, ta in cases:
        wc = trapezoid(10 * DEG, 30 * DEG, rate * DEG, ta, 1.0)
        r = run(wc.end_time + 8.0, desired=wc, drive_params={"controller.gain": gain}, record_every=record_every)
        m = metrics(r, qs_angles, qs_tip)
        curves[(rate, ta)] = r
        rows.append({"rate": rate, "ta": ta, "acc_cmd": rate / ta, **m})
    a = np.log([r["peak_acc_deg_s2"] for r in rows])
    v = np.log([r["top_speed_deg_s"] for r in rows])
    x = np.column_stack([np.ones_like(a), a, v])
    fits = {}
    for key in STUDY_RESPONSES:
        coef, *_ = np.linalg.lstsq(x, np.log([r[key] for r in rows]), rcond=None)
        fits[key] = (float(coef[1]), float(coef[2]))
    same = [r["peak_acc_deg_s2"] for r in rows if math.isclose(r["rate"] / r["ta"], 0.4)]
    acc_spread = max(same) / min(same)
    return {"gain": gain, "rows": rows, "fits": fits, "equal_acc_spread": acc_spread, "curves": curves}


def study_markdown(studies: list[dict]) -> list[str]:
    md = ["## Acceleration versus velocity (10 -> 30 deg), on the realised motion", "",
          "Desired angle with a trapezoidal rate profile, followed by the PI loop at the FMU's default gain "
          f"(Kp = {DEFAULT_GAIN} m/rad) and at the study gain 0.25 m/rad. The PI loop does not realise the commanded "
          "ramps, so the study uses the realised motion: a = peak boom acceleration (0.5 s moving average of the "
          "angular velocity, bending vibration filtered out), v = top speed. Dynamic rope force = max |T - m g|; "
          "dynamic tip deflection = max |w(L) - w_static(theta)|.", "",
          "| Kp | commanded rate [deg/s] | ramp [s] | commanded acc. [deg/s2] | realised top speed [deg/s] | realised peak acc. [deg/s2] | dyn. rope force [kN] | dyn. tip deflection [mm] | swing [deg] |",
          "|---|---|---|---|---|---|---|---|---|"]
    for st in studies:
        for r in st["rows"]:
            md.append(f"| {st['gain']:.2f} | {r['rate']:.1f} | {r['ta']:.1f} | {r['acc_cmd']:.2f} | {r['top_speed_deg_s']:.3f} | "
                      f"{r['peak_acc_deg_s2']:.3f} | {r['peak_rope_dyn_kN']:.2f} | {r['peak_tip_dyn_mm']:.1f} | {r['peak_swing_deg']:.3f} |")
    md += ["", "Least-squares exponents of y = C a^ea v^ev over the five runs of each gain (ea > ev: acceleration "
           "matters more than velocity), and the spread of the realised acceleration within the "
           "'equal-acceleration' (0.4 deg/s2 commanded) series:", "",
           "| Kp | rope force ea / ev | tip deflection ea / ev | swing ea / ev | realised acc. spread of the 0.4 deg/s2 series |",
           "|---|---|---|---|---|"]
    for st in studies:
        f = st["fits"]
        md.append(f"| {st['gain']:.2f} | " + " | ".join(f"{f[k][0]:.2f} / {f[k][1]:.2f}" for k in STUDY_RESPONSES)
                  + f" | {st['equal_acc_spread']:.2f}x |")
    md.append("")
    return md


def main():
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="shorter baseline run (10 -> 30 deg)")
    ap.add_argument("--study-only", action="store_true", help="print the acceleration-versus-velocity study at both gains, nothing else")
    ap.add_argument("--write-docs", action="store_true",
                    help="write the plots and the results page to docs/ (committed files) instead of results/")
    args = ap.parse_args()
    if args.study_only:
        print("\n".join(study_markdown([acc_vel_study(DEFAULT_GAIN), acc_vel_study(0.25)])))
        return
    global DOCS_OUT
    DOCS_OUT = os.path.join(ROOT, "docs" if args.write_docs else "results")
    quick = args.quick
    os.makedirs(os.path.join(ROOT, "results"), exist_ok=True)
    os.makedirs(os.path.join(DOCS_OUT), exist_ok=True)
    t_start = time.time()
    md = ["# Seed 000 results (generated by scripts/demo_seed000.py)", ""]

    # ---- baseline: 10 -> 60 deg at 0.8 deg/s, 2 s acceleration ramps
    th1 = 30.0 if quick else 60.0
    w = trapezoid(10 * DEG, th1 * DEG, 0.8 * DEG, 2.0, 1.0)
    stop = w.end_time + 15.0
    base = run(stop, desired=w, record_every=0.02)
    base.data["boom.desired_angle"] = np.array([w(t) for t in base.time])
    base.to_csv(os.path.join(ROOT, "results", "seed000.csv"))
    e_end = (base["boom.angle"][-1] - th1 * DEG) / DEG
    md += [f"## Baseline luff 10 -> {th1:.0f} deg (0.8 deg/s, ta = 2 s, start at 1 s, {stop:.1f} s)", "",
           f"* initial holding force {base.calculated['cylinder.initial_force'] / 1e3:.1f} kN, "
           f"initial tip deflection {base['boom.tip_deflection'][0] * 1e3:.1f} mm, rope force {base['rope.force'][0] / 1e3:.2f} kN (= m g)",
           f"* angle error 15 s after the ramp: {e_end:.4f} deg",
           f"* peak chamber pressures: pa {np.max(base['cylinder.pressure_a']) / 1e6:.2f} MPa, pb {np.max(base['cylinder.pressure_b']) / 1e6:.2f} MPa",
           f"* peak swing {np.max(np.abs(base['payload.swing_angle'])) / DEG:.3f} deg, peak rope force {np.max(base['rope.force']) / 1e3:.2f} kN", ""]

    fig, ax = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    t = base.time
    ax[0].plot(t, np.degrees(base["boom.angle"]), label="boom angle")
    ax[0].plot(t, np.degrees(base["boom.desired_angle"]), "--", label="desired w(t)")
    ax[0].set_ylabel("angle [deg]")
    ax[0].legend()
    ax[1].plot(t, base["boom.tip_deflection"] * 1e3)
    ax[1].set_ylabel("tip deflection [mm]")
    ax[2].plot(t, base["rope.force"] / 1e3)
    ax[2].set_ylabel("rope force [kN]")
    ax[3].plot(t, np.degrees(base["payload.swing_angle"]))
    ax[3].set_ylabel("swing angle [deg]")
    ax[4].plot(t, base["cylinder.pressure_a"] / 1e6, label="pa")
    ax[4].plot(t, base["cylinder.pressure_b"] / 1e6, label="pb")
    ax[4].set_ylabel("pressure [MPa]")
    ax[4].legend()
    ax[4].set_xlabel("time [s]")
    fig.suptitle(f"Seed 000: luffing 10 -> {th1:.0f} deg through the mechanics and drive FMUs")
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS_OUT, "seed000_luffing.png"), dpi=110)
    plt.close(fig)

    # ---- hold at 60 deg after a 1 deg step: envelope of the ~1 Hz rope-force oscillation
    th = 60 * DEG
    wh = trapezoid(th, th + DEG, 0.8 * DEG, 0.5, 1.0)
    windows = [(4.0, 8.0), (8.0, 12.0), (14.0, 18.0)]
    sets = [("defaults (boom 1.5 %, leakage 1e-11 m3/(s Pa), Kp 0.15)", {}, {}),
            ("old set (undamped, leak-free, Kp 0.25)", {"boom.damping_ratio": 0.0}, {"controller.gain": 0.25, "cylinder.leakage_coefficient": 0.0}),
            ("defaults with Kp 0.25", {}, {"controller.gain": 0.25}),
            ("undamped, leak-free, Kp 0.15", {"boom.damping_ratio": 0.0}, {"cylinder.leakage_coefficient": 0.0})]
    md += ["## Hold at 60 deg (1 deg step at 1 s, ta = 0.5 s): ~1 Hz rope-force oscillation envelope", "",
           "Peak of rope force minus its 1 s moving average in each window [kN].", "",
           "| set | 4-8 s | 8-12 s | 14-18 s | ratio last/first |", "|---|---|---|---|---|"]
    for label, mp, dp in sets:
        mp = dict(mp, **{"boom.initial_angle": th})
        r = run(19.0, desired=wh, mech_params=mp, drive_params=dp, record_every=0.01)
        f = r["rope.force"]
        k = int(round(1.0 / (r.time[1] - r.time[0])))
        osc = f - np.convolve(f, np.ones(k) / k, mode="same")
        env = [np.max(np.abs(osc[(r.time >= a) & (r.time < b)])) / 1e3 for a, b in windows]
        md.append(f"| {label} | {env[0]:.3f} | {env[1]:.3f} | {env[2]:.3f} | {env[2] / env[0]:.2f} |")
    md.append("")

    # ---- acceleration vs velocity: 10 -> 30 deg
    qs_angles = np.arange(8.0, 33.0, 2.5)
    qs_tip = quasi_static_tip(qs_angles)
    cases = [("acc", 0.8, 1.0), ("acc", 0.8, 2.0), ("acc", 0.8, 4.0), ("vel", 0.4, 1.0), ("vel", 0.6, 1.5), ("vel", 0.8, 2.0)]
    rows, curves = [], {}
    for kind, rate, ta in cases:
        key = (rate, ta)
        if key not in curves:
            wc = trapezoid(10 * DEG, 30 * DEG, rate * DEG, ta, 1.0)
            r = run(wc.end_time + 8.0, desired=wc, drive_params=STUDY_DRIVE, record_every=0.02)
            curves[key] = (r, metrics(r, qs_angles, qs_tip))
        rows.append((kind, rate, ta, rate / ta, curves[key][1]))
    md += ["## Acceleration versus velocity (10 -> 30 deg)", "",
           "Desired angle with trapezoidal rate profile; the PI loop (Kp = 0.25 m/rad for this study, see the script) follows it. Dynamic rope force = max |T - m g|;",
           "dynamic tip deflection = max |w(L) - w_static(theta)|, with w_static from the static solution at each angle.", "",
           "| series | peak rate [deg/s] | ramp ta [s] | acceleration [deg/s2] | measured top speed [deg/s] | measured peak acc. [deg/s2] | peak dyn. rope force [kN] | max T/(m g) | peak dyn. tip deflection [mm] | peak swing [deg] | peak pa [MPa] |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for kind, rate, ta, acc, m in rows:
        label = "(i) equal speed" if kind == "acc" else "(ii) equal acceleration"
        md.append(f"| {label} | {rate:.1f} | {ta:.1f} | {acc:.2f} | {m['top_speed_deg_s']:.3f} | {m['peak_acc_deg_s2']:.2f} | {m['peak_rope_dyn_kN']:.2f} | {m['rope_factor']:.4f} | "
                  f"{m['peak_tip_dyn_mm']:.1f} | {m['peak_swing_deg']:.3f} | {m['peak_pa_MPa']:.2f} |")
    acc_rows = [r for r in rows if r[0] == "acc"]
    vel_rows = [r for r in rows if r[0] == "vel"]

    def spread(rs, k):
        v = [r[4][k] for r in rs]
        return max(v) / min(v)

    md += ["", f"Ratio max/min of the peak dynamic rope force: {spread(acc_rows, 'peak_rope_dyn_kN'):.2f} over the acceleration series "
           f"(4x acceleration), {spread(vel_rows, 'peak_rope_dyn_kN'):.2f} over the velocity series (2x speed).",
           f"Same for the dynamic tip deflection: {spread(acc_rows, 'peak_tip_dyn_mm'):.2f} vs {spread(vel_rows, 'peak_tip_dyn_mm'):.2f}; "
           f"swing angle: {spread(acc_rows, 'peak_swing_deg'):.2f} vs {spread(vel_rows, 'peak_swing_deg'):.2f}.", ""]

    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex="col")
    for col, rs, title in ((0, acc_rows, "(i) 0.8 deg/s, ta = 1, 2, 4 s"), (1, vel_rows, "(ii) 0.4 deg/s2: 0.4, 0.6, 0.8 deg/s")):
        for kind, rate, ta, acc, m in rs:
            r = curves[(rate, ta)][0]
            lab = f"{rate} deg/s, ta {ta} s"
            ax[0][col].plot(r.time, (r["rope.force"] - ML * G) / 1e3, label=lab)
            w_qs = np.interp(np.degrees(r["boom.angle"]), qs_angles, qs_tip)
            ax[1][col].plot(r.time, (r["boom.tip_deflection"] - w_qs) * 1e3, label=lab)
        ax[0][col].set_title(title)
        ax[0][col].set_ylabel("rope force - m g [kN]")
        ax[1][col].set_ylabel("dynamic tip deflection [mm]")
        ax[1][col].set_xlabel("time [s]")
        ax[0][col].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS_OUT, "seed000_study.png"), dpi=110)
    plt.close(fig)

    # ---- convergence with the element count
    mu, L, ei = 8000.0 / 30.0, 30.0, 8.4e8
    f1a = 1.875104068711961 ** 2 / (2 * math.pi) * math.sqrt(ei / (mu * L**4))
    f2a = 4.694091132974175 ** 2 / (2 * math.pi) * math.sqrt(ei / (mu * L**4))
    ns = [1, 2, 3, 4, 6, 8, 12]
    conv = [calculated({"boom.elements": n}) for n in ns]
    wdyn = {}
    wc = trapezoid(10 * DEG, 14 * DEG, 0.8 * DEG, 1.0, 1.0)
    for n in (2, 4, 6, 8, 16):
        qs = np.array([calculated({"boom.elements": n, "boom.initial_angle": a * DEG})["boom.tip_deflection"] for a in (8, 10, 12, 14, 16)])
        r = run(wc.end_time + 4.0, mech_params={"boom.elements": n}, desired=wc, record_every=0.01)
        wdyn[n] = np.max(np.abs(r["boom.tip_deflection"] - np.interp(np.degrees(r["boom.angle"]), [8, 10, 12, 14, 16], qs))) * 1e3
    md += ["## Convergence with the number of beam elements", "",
           f"Analytic clamped-free Euler-Bernoulli beam: f1 = {f1a:.5f} Hz, f2 = {f2a:.5f} Hz.", "",
           "| elements | f1 [Hz] | f1 error | f2 [Hz] | f2 error | static tip deflection at 10 deg [mm] | peak dyn. tip deflection, 10 -> 14 deg, ta = 1 s [mm] |",
           "|---|---|---|---|---|---|---|"]
    for n, c in zip(ns, conv):
        md.append(f"| {n} | {c['boom.frequency_1']:.5f} | {c['boom.frequency_1'] / f1a - 1:.2e} | {c['boom.frequency_2']:.5f} | "
                  f"{c['boom.frequency_2'] / f2a - 1:.2e} | {c['boom.tip_deflection'] * 1e3:.3f} | {wdyn[n]:.3f} |" if n in wdyn else
                  f"| {n} | {c['boom.frequency_1']:.5f} | {c['boom.frequency_1'] / f1a - 1:.2e} | {c['boom.frequency_2']:.5f} | "
                  f"{c['boom.frequency_2'] / f2a - 1:.2e} | {c['boom.tip_deflection'] * 1e3:.3f} | |")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].loglog(ns, [abs(c["boom.frequency_1"] / f1a - 1) for c in conv], "o-", label="f1")
    ax[0].loglog(ns, [abs(c["boom.frequency_2"] / f2a - 1) for c in conv], "s-", label="f2")
    ax[0].set_xlabel("elements")
    ax[0].set_ylabel("relative frequency error")
    ax[0].legend()
    ax[1].plot(ns, [c["boom.tip_deflection"] * 1e3 for c in conv], "o-", label="static (10 deg)")
    ax[1].set_xlabel("elements")
    ax[1].set_ylabel("tip deflection [mm]")
    ax2 = ax[1].twinx()
    ax2.plot(list(wdyn), list(wdyn.values()), "s--", color="C1", label="peak dynamic")
    ax2.set_ylabel("peak dynamic tip deflection [mm]")
    ax[1].legend(loc="upper left")
    ax2.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS_OUT, "seed000_convergence.png"), dpi=110)
    plt.close(fig)

    md += ["", f"Wall time of the demo: {time.time() - t_start:.0f} s.", ""]
    with open(os.path.join(DOCS_OUT, "seed000_results.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
