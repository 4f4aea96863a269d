#!/usr/bin/env python3
"""Seed 001: fit the lost Table 1 geometry of the 2-DOF luffing mechanism to the seed's numbers.

Kinematics and statics are computed exactly as in src/components/luffing_2dof.rs:
C = origin, E = CE(cos b, sin b), A = B + BA(cos a, sin a), d1 = |E - A|, d2 = |E - D|;
forward position by the cosine theorem (frame above the platform, mast forward);
holding forces from J^T F = grad V (virtual work), hinge forces from the Newton-Euler
balances of the six bodies at rest (cylinder block + rod, mast, pin E, frame).

Unknowns: B (2), D (2), CE, BA, d1_max, d2_max, mast mass m1 and centroid r1 (strokes fixed
at 3.84 m and 2.17 m, derived from the seed's times and speeds; other masses as in the FMU).

Targets (seed Sections 5.1-5.3): alpha = 0 at the start, 90 deg after both strokes; switch angles
35 (S1 rear in), 58 (S2 front in), 71 (S3 rear in, t = 51 s); hinge-C sign change (quasi-static,
with masses) at 32 (S1), 49 (S2), 4 (S3); start hinge forces D/B/A/C = 301.6/360.7/363.8/-239.4 kN,
end -30.1/75.6/7.54/-32.7 kN. Constraints (seed Section 2): driving angle at the start >= 10 deg,
0 <= alpha <= 90.x over the workspace, mast hinge A within a 30 m mast.

Runs two fits: 'all' (every target) and 'no-S3' (the 4 deg S3 angle dropped), prints both with
their residuals and the S3 incompatibility argument (force triangle at E).
Usage: python3 scripts/fit_seed001_geometry.py [--quick] [--restart] [--report]
  --quick    short differential evolution (about 3 min per fit), then least squares
  --restart  start from results/seed001_fit.npy;  --report  only print FIT_ALL and FIT_NO_S3
"""
import sys
import numpy as np
from scipy.optimize import differential_evolution, least_squares

G = 9.81
V1, V2 = 0.0468, 0.0426
S1, S2 = 3.84, 2.17
# bodies: 0 mast, 1 front block, 2 front rod, 3 frame, 4 rear rod, 5 rear block (as in the FMU)
M_OTHER = dict(m2=1200.0, m3=600.0, m4=1500.0, m5=600.0, m6=1200.0, r2=4.0, r3=4.0, r5=1.2, r6=1.2)
SEED_START = dict(D=301.6, B=360.7, A=363.8, C=-239.4)
SEED_END = dict(D=-30.1, B=75.6, A=7.54, C=-32.7)
NAMES = ["Bx", "By", "Dx", "Dy", "CE", "BA", "d1max", "d2max", "m1", "r1"]


def angles(p, d1, d2):
    bx, by, dx, dy, ce, ba = p[:6]
    dd = np.hypot(dx, dy)
    c = (ce * ce + dd * dd - d2 * d2) / (2 * ce * dd)
    beta = np.arctan2(dy, dx) - np.arccos(np.clip(c, -1, 1))
    ex, ey = ce * np.cos(beta), ce * np.sin(beta)
    ebx, eby = ex - bx, ey - by
    n = np.hypot(ebx, eby)
    c2 = (ba * ba + n * n - d1 * d1) / (2 * ba * n)
    alpha = np.arctan2(eby, ebx) - np.arccos(np.clip(c2, -1, 1))
    ok = (np.abs(c) <= 1) & (np.abs(c2) <= 1)
    return alpha, beta, ok


def points(p, a, b):
    bx, by, dx, dy, ce, ba = p[:6]
    A = np.stack([bx + ba * np.cos(a), by + ba * np.sin(a)])
    E = np.stack([ce * np.cos(b), ce * np.sin(b)])
    D = np.array([dx, dy])[:, None] * np.ones_like(a)
    return A, E, D


def potential(p, a, b):
    """V(q)/g = sum m y_G (the FMU's centroids)."""
    bx, by, dx, dy, ce, ba, _, _, m1, r1 = p
    o = M_OTHER
    A, E, D = points(p, a, b)
    u1 = (E - A) / np.hypot(*(E - A))
    u2 = (E - D) / np.hypot(*(E - D))
    y1 = by + r1 * np.sin(a)
    y4 = ce / 2 * np.sin(b)
    y2 = A[1] + o["r2"] * u1[1]
    y3 = E[1] - o["r3"] * u1[1]
    y5 = E[1] - o["r5"] * u2[1]
    y6 = D[1] + o["r6"] * u2[1]
    return m1 * y1 + o["m2"] * y2 + o["m3"] * y3 + o["m4"] * y4 + o["m5"] * y5 + o["m6"] * y6


def lengths(p, a, b):
    A, E, D = points(p, a, b)
    return np.hypot(*(E - A)), np.hypot(*(E - D))


def statics(p, a, b):
    """Holding forces F (planar, + pushing) and signed hinge forces [N] at rest (vectorised)."""
    h = 1e-6
    m1, r1 = p[8], p[9]
    o = M_OTHER
    dv_a = G * (potential(p, a + h, b) - potential(p, a - h, b)) / (2 * h)
    dv_b = G * (potential(p, a, b + h) - potential(p, a, b - h)) / (2 * h)
    l1p, l2p = lengths(p, a + h, b)
    l1m, l2m = lengths(p, a - h, b)
    j11, j21 = (l1p - l1m) / (2 * h), (l2p - l2m) / (2 * h)
    l1p, l2p = lengths(p, a, b + h)
    l1m, l2m = lengths(p, a, b - h)
    j12, j22 = (l1p - l1m) / (2 * h), (l2p - l2m) / (2 * h)
    # J^T F = grad V:  [j11 j21; j12 j22] [F1 F2] = [dv_a dv_b]
    det = j11 * j22 - j21 * j12
    f1 = (dv_a * j22 - j21 * dv_b) / det
    f2 = (j11 * dv_b - j12 * dv_a) / det
    A, E, D = points(p, a, b)
    d1, d2 = np.hypot(*(E - A)), np.hypot(*(E - D))
    u1, u2 = (E - A) / d1, (E - D) / d2

    def cyl(u, d, mb, mr, rb, rr, f):
        n = np.stack([-u[1], u[0]])
        lb = np.stack([0 * d, mb * G + 0 * d])
        lr = np.stack([0 * d, mr * G + 0 * d])
        cr = lambda x, y: x[0] * y[1] - x[1] * y[0]
        nn = (rb * cr(u, lb) - rr * cr(u, lr)) / d
        r1_ = lb + u * f - n * nn
        r2_ = lr - u * f + n * nn
        return r1_, r2_

    ra, ref = cyl(u1, d1, o["m2"], o["m3"], o["r2"], o["r3"], f1)
    rd, rer = cyl(u2, d2, o["m6"], o["m5"], o["r6"], o["r5"], f2)
    rb = ra + np.stack([0 * a, m1 * G + 0 * a])
    re = -(ref + rer)
    rc = np.stack([0 * a, o["m4"] * G + 0 * a]) - re
    ece = E / np.hypot(*E)
    return dict(F1=f1, F2=f2, A=-(ra * u1).sum(0), D=-(rd * u2).sum(0), C=-(rc * ece).sum(0), B=np.hypot(*rb),
                coll=((A - E)[0] * (D - E)[1] - (A - E)[1] * (D - E)[0]) / (d1 * d2))


def paths(p, n=241):
    """(d1, d2) along the three strategies' paths, as functions of time (uniform speeds)."""
    d1max, d2max = p[6], p[7]
    t1, t2 = S1 / V1, S2 / V2
    out = {}
    # S1: rear first, then front
    t = np.linspace(0, t1 + t2, n)
    out[1] = (np.where(t < t2, d1max, d1max - V1 * (t - t2)), np.maximum(d2max - V2 * t, d2max - S2))
    # S2: front first, then rear
    out[2] = (np.maximum(d1max - V1 * t, d1max - S1), np.where(t < t1, d2max, d2max - V2 * (t - t1)))
    t = np.linspace(0, t1, n)
    out[3] = (np.maximum(d1max - V1 * t, d1max - S1), np.maximum(d2max - V2 * t, d2max - S2))
    return out


def first_crossing(alpha, y, below=np.radians(86.0)):
    """alpha [deg] of the first sign change of y for alpha < 86 deg, or None."""
    m = alpha < below
    s = np.sign(y[m])
    idx = np.nonzero(s[1:] * s[:-1] < 0)[0]
    if len(idx) == 0:
        return None
    i = idx[0]
    a0, a1, y0, y1 = alpha[m][i], alpha[m][i + 1], y[m][i], y[m][i + 1]
    return np.degrees(a0 + (a1 - a0) * y0 / (y0 - y1))


def evaluate(p):
    d1max, d2max = p[6], p[7]
    out = {"ok": True}
    corners = [(d1max, d2max), (d1max - S1, d2max - S2), (d1max, d2max - S2), (d1max - S1, d2max),
               (d1max - 51 * V1, d2max - S2)]
    al = []
    for d1, d2 in corners:
        a, b, ok = angles(p, np.array([d1]), np.array([d2]))
        out["ok"] &= bool(ok[0])
        al.append(np.degrees(a[0]))
    out["start"], out["end"], out["s1_switch"], out["s2_switch"], out["s3_rear_in"] = al
    a, b, _ = angles(p, np.array([d1max]), np.array([d2max]))
    A, E, D = points(p, a, b)
    mast = A - np.array([[p[0]], [p[1]]])
    cyl = E - A
    cosang = (mast * cyl).sum(0) / np.hypot(*mast) / np.hypot(*cyl)
    out["driving_angle"] = 180.0 - np.degrees(np.arccos(cosang[0]))  # angle between A->E and A->B
    st = statics(p, a, b)
    out["start_forces"] = {k: st[k][0] / 1e3 for k in "DBAC"}
    a, b, _ = angles(p, np.array([d1max - S1]), np.array([d2max - S2]))
    st = statics(p, a, b)
    out["end_forces"] = {k: st[k][0] / 1e3 for k in "DBAC"}
    for s, (d1, d2) in paths(p).items():
        a, b, ok = angles(p, d1, d2)
        out["ok"] &= bool(ok.all())
        st = statics(p, a, b)
        out[f"c_sign_S{s}"] = first_crossing(a, st["C"])
        out[f"coll_S{s}"] = first_crossing(a, st["coll"])
        out[f"alpha_max_S{s}"] = np.degrees(a.max())
        out[f"peakA_S{s}"] = st["A"].max() / 1e3
        out[f"peakD_S{s}"] = st["D"].max() / 1e3
        m = a < np.radians(86.0)
        k = np.argmax(np.where(m, st["C"], -np.inf))
        out[f"maxC_S{s}"] = (st["C"][k] / 1e3, np.degrees(a[k]))
        k = np.argmax(np.where(m, st["D"], -np.inf))
        out[f"maxD_S{s}"] = (st["D"][k] / 1e3, np.degrees(a[k]))
    return out


TARGET_C = {1: 32.0, 2: 49.0, 3: 4.0}
# Seed 5.3: maximum positive C per strategy (kN @ deg), S1 maximum D (kN @ deg)
TARGET_MAXC = {1: (97.4, 52.0), 2: (22.3, 66.0), 3: (94.2, 72.0)}
TARGET_MAXD_S1 = (369.3, 52.0)


W_PEAK = 1.0


def residuals(p, use_s3=True, w_force=1.0, w_peak=None):
    w_peak = W_PEAK if w_peak is None else w_peak
    try:
        e = evaluate(p)
    except (FloatingPointError, ZeroDivisionError):
        return np.full(28, 1e3)
    if not e["ok"]:
        return np.full(28, 1e3)
    r = [e["start"] / 0.2, (e["end"] - 90.0) / 0.5, (e["s1_switch"] - 35) / 1.0, (e["s2_switch"] - 58) / 1.0,
         (e["s3_rear_in"] - 71) / 1.0]
    for s in (1, 2, 3):
        c = e[f"c_sign_S{s}"]
        w = 1.0 if (s != 3 or use_s3) else 0.0
        # a missing crossing costs as if it were at the path's end
        r.append(w * ((c if c is not None else 90.0 + 10) - TARGET_C[s]) / 2.0)
    for s in (1, 2, 3):
        c, ac = e[f"maxC_S{s}"]
        r.append(w_peak * (c - TARGET_MAXC[s][0]) / 15.0)
        r.append(w_peak * (ac - TARGET_MAXC[s][1]) / 5.0)
    dmax, ad = e["maxD_S1"]
    r.append(w_peak * (dmax - TARGET_MAXD_S1[0]) / 20.0)
    r.append(w_peak * (ad - TARGET_MAXD_S1[1]) / 5.0)
    for k, v in SEED_START.items():
        r.append(w_force * (e["start_forces"][k] - v) / (0.05 * abs(v) + 5))
    for k, v in SEED_END.items():
        r.append(w_force * (e["end_forces"][k] - v) / 10.0)
    # Section 2: driving angle >= 10 deg; A on a 30 m mast, centroid on the mast
    r.append(max(0.0, 10.0 - e["driving_angle"]) * 5)
    r.append(max(0.0, p[5] - 28.0) * 10)
    r.append(max(0.0, e["alpha_max_S1"] - 91.0) * 5)
    r.append(max(0.0, e["alpha_max_S2"] - 91.0) * 5)
    return np.array(r)


BOUNDS = [(-2, 3), (-1.0, 2.5), (-8, -0.5), (-1.0, 5.0), (2.5, 8.0), (12.0, 26.0), (14.0, 26.0), (3.0, 8.0),
          (5000.0, 16000.0), (10.0, 16.0)]
PLACEHOLDER = np.array([0.688, 0.735, -3.069, 1.661, 4.876, 18.951, 19.6212, 4.756, 8000.0, 14.0])
# Results of `--quick` (2026-12-14), kept so `--report` works without results/seed001_fit.npy:
# FIT_ALL with every target incl. the S3 4 deg angle; FIT_NO_S3 without it (the FMU's defaults).
FIT_ALL = np.array([-0.4897, 1.3744, -6.0, 4.0, 5.5063, 18.0038, 19.8901, 4.1385, 6989.632, 16.0])
FIT_NO_S3 = np.array([0.59, 0.0001, -6.0, 1.2326, 3.7817, 17.273, 19.7325, 4.9528, 6635.0943, 14.2256])


def fit(use_s3, quick, seed=1, x0=PLACEHOLDER):
    cost = lambda p: float(np.sum(residuals(p, use_s3) ** 2))
    np.seterr(all="ignore")
    de = differential_evolution(cost, BOUNDS, seed=seed, maxiter=60 if quick else 150, popsize=12 if quick else 15,
                                tol=1e-8, polish=False, x0=x0, updating="immediate")
    lo, hi = np.array(BOUNDS).T
    ls = least_squares(lambda p: residuals(p, use_s3), de.x, bounds=(lo, hi), x_scale=(hi - lo) / 10, diff_step=1e-6)
    return ls.x if cost(ls.x) < de.fun else de.x


def report(label, p, use_s3):
    e = evaluate(p)
    r = residuals(p, use_s3)
    print(f"\n== fit '{label}': cost {np.sum(r ** 2):.2f}")
    print("  params: " + ", ".join(f"{n}={v:.4f}" for n, v in zip(NAMES, p)))
    print(f"  d1 {p[6]:.4f} -> {p[6] - S1:.4f} m, d2 {p[7]:.4f} -> {p[7] - S2:.4f} m, driving angle {e['driving_angle']:.1f} deg")
    print(f"  alpha start {e['start']:.2f}, end {e['end']:.2f}; switches S1 {e['s1_switch']:.1f} (35) S2 {e['s2_switch']:.1f} (58) S3 {e['s3_rear_in']:.1f} (71)")
    for s in (1, 2, 3):
        print(f"  S{s}: max positive C {e[f'maxC_S{s}'][0]:.1f} kN @ {e[f'maxC_S{s}'][1]:.1f} deg (seed {TARGET_MAXC[s]}), max D {e[f'maxD_S{s}'][0]:.1f} @ {e[f'maxD_S{s}'][1]:.1f}")
        print(f"  S{s}: C sign change {e[f'c_sign_S{s}']}, D-E-A collinear {e[f'coll_S{s}']} (seed {TARGET_C[s]}); peak A {e[f'peakA_S{s}']:.1f} D {e[f'peakD_S{s}']:.1f} kN (quasi-static)")
    print("  start forces " + ", ".join(f"{k} {v:.1f} ({SEED_START[k]})" for k, v in e["start_forces"].items()))
    print("  end forces   " + ", ".join(f"{k} {v:.1f} ({SEED_END[k]})" for k, v in e["end_forces"].items()))
    return e


def triangle_argument():
    """Angle between E->A and E->D implied by the seed's start forces (massless frame: F1 u1 + F2 u2 = -C e)."""
    a, d, c = SEED_START["A"], SEED_START["D"], SEED_START["C"]
    cos_t = (c * c - a * a - d * d) / (2 * a * d)
    print(f"\nForce triangle at E from the seed's start forces: angle A-E-D = {np.degrees(np.arccos(cos_t)):.1f} deg "
          f"({180 - np.degrees(np.arccos(cos_t)):.1f} deg from collinear)")


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer optimiser iterations")
    ap.add_argument("--report", action="store_true", help="print the stored fits only (no fitting)")
    ap.add_argument("--restart", action="store_true", help="start from results/seed001_fit.npy")
    args = ap.parse_args()
    quick = args.quick
    triangle_argument()
    report("placeholder", PLACEHOLDER, True)
    if args.report:  # print the stored fits only
        p_all, p_no3 = FIT_ALL, FIT_NO_S3
    else:
        start = np.load("results/seed001_fit.npy") if args.restart else np.vstack([PLACEHOLDER, PLACEHOLDER])
        p_all = fit(True, quick, x0=np.clip(start[0], *np.array(BOUNDS).T))
        p_no3 = fit(False, quick, x0=np.clip(start[1], *np.array(BOUNDS).T))
        import os
        os.makedirs("results", exist_ok=True)
        np.save("results/seed001_fit.npy", np.vstack([p_all, p_no3]))
    report("all targets", p_all, True)
    report("without the S3 4-deg angle", p_no3, False)
