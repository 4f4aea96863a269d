#!/usr/bin/env python3
"""Seed-003 auger-driller luffing system as a monolithic Python/SciPy model.

This is what a user would write instead of coupling the two FMUs (AugerLuffingMechanics +
AugerLuffingDrive): one 8-state ODE y = [theta, omega, psi1..psi6] in plain Python, solved with
``scipy.integrate.solve_ivp`` (Radau by default, LSODA optional). It implements the same
equations and default parameters as the Rust crate (the FMUs' start values,
modelDescription/AugerLuffingMechanics.xml and AugerLuffingDrive.xml):

* src/models/auger_mechanics.rs, src/components/luffing_boom.rs, end_stop.rs (mechanics);
* src/models/auger_drive.rs, src/components/{pump, relief_valve, directional_valve, orifice,
  check_valve, counterbalance_valve, volume, cylinder}.rs and the smoothing functions of
  src/components/mod.rs (drive);
* src/reference.rs (assembly into one ODE, initial state, valve latch).

Two points where the drive is more than the seed's eq. 16-23 as printed:

* mass-conserving cavitation (src/components/volume.rs, ``Volume::state_rate``): each of the six
  volumes integrates an oil state psi, which is its gauge pressure while the oil is liquid;
  below the cavitation pressure p_cav = -1 bar gauge (absolute zero) the pressure stays at
  p_cav and psi records the cavity volume, V_c = V_ref (p_cav - psi) / beta with
  V_ref = 1 L, so inflow fills the cavity before the pressure rises again. Continuity holds in
  both regimes (liquid d psi/dt = beta/V (sum Q - dV/dt), cavity dV_c/dt = -(sum Q - dV/dt)); the
  two are blended over +-10 kPa of psi - p_cav with the same parabolic rounding as the valves;
* the cylinder stroke is the mechanics' calculated ``cylinder.stroke``: l(90 deg) - l(0) from
  r1, r3, r4 plus ``cylinder.stroke_margin``, handed to the drive as a master copies it.

Initial state as in src/reference.rs: oil states at ``initial_pressure``, the boom settled on its
transport rest under the initial cylinder force (static equilibrium, Newton refined), valve
opening ramp ``valve.open_time`` from t = 0. The directional-valve latch (boom angle reaches
``valve.close_angle``) is located with a solve_ivp terminal event; integration then continues
with the closing ramp, with the end of the ramp as a breakpoint (as are the end of the opening
ramp and the latch itself).

Usage:
    python3 benches/seed003_scipy.py [--method Radau|LSODA] [--rtol 1e-6] [--stop 300]
                                     [--dt 0.01] [--out /tmp/scipy.csv] [--compare /tmp/ref.csv]

``--compare`` reads a CSV of ``cargo run --release --bin reference`` (same column names) and
prints the agreement (latch time, peak cap pressure, max angle / cap / rod pressure difference,
and the post-closure figures the cavitation decides: rod-pressure peak after closing, trapped
cap pressure and rod pressure over the last 20 s).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

# ---------------------------------------------------------------------------------------------
# Default parameters (FMU start values, src/models/auger_mechanics.rs and auger_drive.rs)
# ---------------------------------------------------------------------------------------------
MECH = dict(
    r1=1.05, r3=3.7, r4=1.4,            # geometry [m]
    mass=9.5e3, inertia=2.74e4,         # boom mass [kg], inertia about G [kg m2]
    cg_x=5.8, cg_y=0.196,               # centre of gravity in the boom frame [m]
    gravity=9.81,
    stroke_margin=0.04011542681620739,  # stroke beyond the vertical boom [m] (2.25 m stroke)
    stop_k=1e9, stop_d=1e6,             # cylinder end stop [N/m], [N s/m]
    rest_k=1e10, rest_d=6e7,            # transport rest [N m/rad], [N m s/rad]
    angle0=0.0,
)
DRIVE = dict(
    pump_speed=151.8436449235068, pump_disp=1.7029588e-5, pump_rlk=1e12,
    pset=2.5e7, rrl=1e8,
    beta=7e8, rho=870.0, cd=0.7,
    a_in=1.86e-6, a_out=8e-6,
    close_angle=math.pi / 2, close_time=0.5, auto_close=True, open_time=2.0,
    cv_crack=1e5, cv_r=3e8,
    cbv_crack=3.5e6, cbv_ratio=5.0, cbv_band=1e6, cbv_r=2.4e9,
    r_filter=2e8,
    v1=2e-3, v2=1e-3, v5=1e-3, v6=1e-3, v_cap=0.5e-3, v_rod=0.5e-3,
    d_pis=0.18, d_rod=0.125, friction=1.5e5,   # stroke: the mechanics' calculated one
    p_init=0.0,
    command=1.0,
)
LAMINAR_PRESSURE = 1e4      # orifice regularisation [Pa]
CAVITATION_PRESSURE = -1e5  # gauge [Pa]
CAVITY_REF_VOLUME = 1e-3    # scale of the stored cavity in psi [m3]
CAVITY_BAND = 1e4           # rounding of the liquid/cavity switch in psi [Pa]

CSV_COLUMNS = ["time", "boom.angle", "boom.angular_velocity", "cylinder.force", "cylinder.velocity",
               "cylinder.position", "pump.pressure", "pipe2.pressure", "cylinder.cap_pressure",
               "cylinder.rod_pressure", "pipe5.pressure", "pipe6.pressure", "jointA.force"]


def smooth_ramp(x, w):
    if x <= -w:
        return 0.0
    if x >= w:
        return x
    return (x + w) * (x + w) / (4.0 * w)


def smooth_ramp_slope(x, w):
    if x <= -w:
        return 0.0
    if x >= w:
        return 1.0
    return (x + w) / (2.0 * w)


def smooth_unit(x, w):
    return smooth_ramp(x, w) - smooth_ramp(x - 1.0, w)


class Seed003:
    """The assembled system. ``close_start`` is NaN until the valve latches."""

    def __init__(self, mech=None, drive=None):
        m = dict(MECH, **(mech or {}))
        d = dict(DRIVE, **(drive or {}))
        self.m, self.d = m, d
        # mechanics
        self.r1, self.r3, self.r4 = m["r1"], m["r3"], m["r4"]
        self.mass, self.g = m["mass"], m["gravity"]
        self.cgx, self.cgy = m["cg_x"], m["cg_y"]
        self.inertia_a = m["inertia"] + m["mass"] * (m["cg_x"] ** 2 + m["cg_y"] ** 2)
        self.l_min = self.cylinder(0.0)[0]
        # calculated cylinder.stroke: horizontal -> vertical boom, plus the margin to the stop
        self.stroke = self.cylinder(math.pi / 2)[0] - self.l_min + m["stroke_margin"]
        self.l_max = self.l_min + self.stroke
        # drive
        self.a_cap = math.pi / 4 * d["d_pis"] ** 2
        self.a_ann = math.pi / 4 * (d["d_pis"] ** 2 - d["d_rod"] ** 2)
        self.k_orif = d["cd"] * math.sqrt(2.0 / d["rho"])
        self.q_pump = d["pump_speed"] * d["pump_disp"]
        self.command = min(max(d["command"], -1.0), 1.0)
        self.close_start = math.nan
        self.start_time = 0.0

    # --- mechanics (luffing_boom.rs, end_stop.rs, auger_mechanics.rs) -----------------------
    def cylinder(self, theta):
        """(length, axis_x, axis_y, lever_arm) of the cylinder C-P."""
        px, py = self.r3 * math.cos(theta), self.r3 * math.sin(theta)
        dx, dy = px - self.r1, py + self.r4
        length = math.hypot(dx, dy)
        ax, ay = dx / length, dy / length
        return length, ax, ay, px * ay - py * ax

    @staticmethod
    def end_stop(k, c, depth, rate):
        if depth <= 0.0:
            return 0.0
        return max(k * depth + c * rate, 0.0)

    def mechanics(self, theta, omega, force):
        """Angular acceleration and joint-A force vector (eq. 6, 11)."""
        m = self.m
        length, ax, ay, h = self.cylinder(theta)
        vel = h * omega
        s, c = math.sin(theta), math.cos(theta)
        gx, gy = c * self.cgx - s * self.cgy, s * self.cgx + c * self.cgy
        m_grav = -self.mass * self.g * gx
        m_rest = self.end_stop(m["rest_k"], m["rest_d"], -theta, -omega)
        f_stop = -self.end_stop(m["stop_k"], m["stop_d"], length - self.l_max, vel)
        cyl = force + f_stop
        alpha = (cyl * h + m_grav + m_rest) / self.inertia_a
        fpx, fpy = ax * cyl, ay * cyl
        agx = -alpha * gy - gx * omega * omega
        agy = alpha * gx - gy * omega * omega
        ja = (self.mass * agx - fpx, self.mass * agy - fpy + self.mass * self.g)
        return alpha, ja

    # --- drive (auger_drive.rs and components) ----------------------------------------------
    def orifice(self, area, dp):
        return self.k_orif * area * dp / math.sqrt(math.sqrt(dp * dp + LAMINAR_PRESSURE * LAMINAR_PRESSURE))

    def check(self, p_in, p_out):
        d = self.d
        return smooth_ramp(p_in - p_out - d["cv_crack"], 1e3) / d["cv_r"]

    # --- oil states (volume.rs, Volume::pressure / state_rate) ------------------------------
    @staticmethod
    def pressure(psi):
        """Gauge pressure of oil state psi: psi while liquid, p_cav while a cavity is stored."""
        return CAVITATION_PRESSURE + smooth_ramp(psi - CAVITATION_PRESSURE, CAVITY_BAND)

    def oil_rate(self, psi, v, q_net, dv_dt):
        """d psi/dt of a volume v with net inflow q_net and volume rate dv_dt. w = dp/dpsi is
        the liquid share: liquid, psi is the pressure (beta/V); cavity, psi - p_cav =
        -beta V_c / V_ref, so d psi/dt = beta/V_ref (q_net - dv_dt) is continuity for V_c."""
        w = smooth_ramp_slope(psi - CAVITATION_PRESSURE, CAVITY_BAND)
        return self.d["beta"] * (w / v + (1.0 - w) / CAVITY_REF_VOLUME) * (q_net - dv_dt)

    def close_factor(self, t):
        d = self.d
        ot = d["open_time"]
        op = min(max((t - self.start_time) / ot, 0.0), 1.0) if ot > 0.0 else 1.0
        if math.isnan(self.close_start):
            return op
        return op * (1.0 - min(max((t - self.close_start) / d["close_time"], 0.0), 1.0))

    def force(self, p3, p4, v):
        return p3 * self.a_cap - p4 * self.a_ann - self.d["friction"] * v   # eq. 19

    def drive_rhs(self, t, psi, p, v, x):
        """Oil-state rates at oil states psi with their pressures p (eq. 16-22)."""
        d = self.d
        p1, p2, p3, p4, p5, p6 = p
        u = self.command
        opening = u * self.close_factor(t) if u > 0.0 else u
        up, un = max(opening, 0.0), max(-opening, 0.0)
        q_in = self.orifice(d["a_in"] * up, p1 - p2)    # P -> A
        q_out = self.orifice(d["a_out"] * up, p5 - p6)  # B -> T
        q_pb = self.orifice(d["a_in"] * un, p1 - p5)    # P -> B
        q_at = self.orifice(d["a_out"] * un, p2 - p6)   # A -> T
        q_leak = p1 / d["pump_rlk"]
        q_relief = smooth_ramp(p1 - d["pset"], 1e3) / d["rrl"]
        q_cv = self.check(p2, p3)
        x_cbv = smooth_unit((p4 + d["cbv_ratio"] * p2 - d["cbv_crack"]) / d["cbv_band"], 0.02)
        q_cbv = x_cbv * (p4 - p5) / d["cbv_r"] - self.check(p5, p4)
        q_fil = p6 / d["r_filter"]
        xc = min(max(x, 0.0), self.stroke)
        v_cap = d["v_cap"] + self.a_cap * xc
        v_rod = d["v_rod"] + self.a_ann * (self.stroke - xc)
        r = self.oil_rate
        return (
            r(psi[0], d["v1"], self.q_pump - q_leak - q_relief - q_in - q_pb, 0.0),   # eq. 16
            r(psi[1], d["v2"], q_in - q_cv - q_at, 0.0),                              # eq. 17
            r(psi[2], v_cap, q_cv, self.a_cap * v),                                   # eq. 18
            r(psi[3], v_rod, -q_cbv, -self.a_ann * v),                                # eq. 20
            r(psi[4], d["v5"], q_cbv - q_out + q_pb, 0.0),                            # eq. 21
            r(psi[5], d["v6"], q_out + q_at - q_fil, 0.0),                            # eq. 22
        )

    # --- assembled ODE (reference.rs) -------------------------------------------------------
    def rhs(self, t, y):
        y = y.tolist()  # Python floats: scalar arithmetic on NumPy scalars is several times slower
        theta, omega = y[0], y[1]
        length, _, _, h = self.cylinder(theta)
        v = h * omega
        p = [self.pressure(s) for s in y[2:8]]
        f = self.force(p[2], p[3], v)
        alpha, _ = self.mechanics(theta, omega, f)
        dpsi = self.drive_rhs(t, y[2:8], p, v, length - self.l_min)
        return [omega, alpha, *dpsi]

    def outputs(self, y):
        """Row of CSV_COLUMNS[1:] at state y (pressures, not oil states)."""
        theta, omega = y[0], y[1]
        length, _, _, h = self.cylinder(theta)
        v = h * omega
        p = [self.pressure(s) for s in y[2:8]]
        f = self.force(p[2], p[3], v)
        _, ja = self.mechanics(theta, omega, f)
        return [theta, omega, f, v, length - self.l_min, *p, math.hypot(*ja)]

    def initial_state(self):
        """Boom settled on its rest under the force at the initial pressures (mechanics
        `settle_on_rest`), oil states at initial_pressure (liquid: initial_pressure >= -1 bar)."""
        p0 = self.d["p_init"]
        f0 = self.force(self.pressure(p0), self.pressure(p0), 0.0)
        th = self.m["angle0"]
        if th == 0.0:
            m0 = f0 * self.cylinder(0.0)[3] - self.mass * self.g * self.cgx
            if m0 < 0.0:
                th = m0 / self.m["rest_k"]
                net = lambda t_: self.mechanics(t_, 0.0, f0)[0]
                for _ in range(10):
                    fv = net(th)
                    e = abs(th) * 1e-6
                    df = (net(th + e) - net(th - e)) / (2 * e)
                    if df == 0.0 or not math.isfinite(df):
                        break
                    nxt = th - fv / df
                    if not nxt < 0.0:
                        break
                    th = nxt
        return np.array([th, 0.0] + [p0] * 6)


def simulate(rtol=1e-6, method="Radau", stop=300.0, dt=0.01, mech=None, drive=None, atol_nominal=None):
    """Integrate 0..stop; returns (t_grid, rows[n, 12], latch_time, stats).

    atol = rtol * nominal with nominal [1 rad, 0.01 rad/s, 1 MPa x 6] (as the Rust reference).
    The output grid t = k*dt is filled from the dense output (it does not limit the step)."""
    sys = Seed003(mech, drive)
    y0 = sys.initial_state()
    nominal = np.array(atol_nominal or [1.0, 0.01] + [1e6] * 6)
    atol = rtol * nominal
    close_angle, close_time = sys.d["close_angle"], sys.d["close_time"]
    t_grid = np.linspace(0.0, stop, int(round(stop / dt)) + 1)
    stats = dict(nfev=0, njev=0, nlu=0, nsteps=0)

    def ev(t, y):
        return y[0] - close_angle
    ev.terminal = True
    ev.direction = 1

    segments = []   # (t0, t1, use_event)
    latch = None
    if sys.d["auto_close"] and y0[0] >= close_angle:
        sys.close_start = 0.0
        latch = 0.0
    ot = sys.d["open_time"]
    bps = [b for b in [ot] if 0.0 < b < stop]
    t0, y = 0.0, y0
    sols = []

    def run(ta, tb, ya, events):
        sol = solve_ivp(sys.rhs, (ta, tb), ya, method=method, rtol=rtol, atol=atol,
                        dense_output=True, events=events)
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed at t={sol.t[-1]}: {sol.message}")
        stats["nfev"] += sol.nfev
        stats["njev"] += sol.njev
        stats["nlu"] += sol.nlu
        stats["nsteps"] += len(sol.t) - 1
        sols.append((ta, sol.t[-1], sol.sol))
        return sol

    # before the latch: breakpoints at the end of the opening ramp; event on the angle
    pending = bps + [stop]
    while pending:
        tb = pending.pop(0)
        events = ev if latch is None and sys.d["auto_close"] else None
        sol = run(t0, tb, y, events)
        t0, y = sol.t[-1], sol.y[:, -1]
        if events is not None and sol.status == 1:
            latch = float(sol.t_events[0][0])
            y = sol.y_events[0][0]
            t0 = latch
            sys.close_start = latch
            pending = sorted(set([b for b in pending + [latch + close_time] if latch < b < stop] + [stop]))
    # fill the output grid from the dense outputs; the latch changes the equations, so
    # segment boundaries are respected (each grid point taken from the segment holding it)
    rows = np.empty((len(t_grid), len(CSV_COLUMNS) - 1))
    k = 0
    for i, (ta, tb, dense) in enumerate(sols):
        last = i == len(sols) - 1
        sel = []
        while k < len(t_grid) and (t_grid[k] <= tb or last):
            sel.append(k)
            k += 1
        if not sel:
            continue
        ys = dense(t_grid[sel])
        # outputs(): the closing state does not enter them, so one Seed003 instance serves
        for idx, yk in zip(sel, ys.T.tolist()):
            rows[idx] = sys.outputs(yk)
    return t_grid, rows, latch, stats


def write_csv(path, t, rows):
    np.savetxt(path, np.column_stack([t, rows]), delimiter=",", header=",".join(CSV_COLUMNS),
               comments="", fmt="%.12e")


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {n: data[:, i] for i, n in enumerate(header)}


def time_to_vertical(t, angle, target=math.pi / 2):
    """First time the angle reaches target, linear interpolation on the grid."""
    i = int(np.argmax(angle >= target))
    if angle[i] < target:
        return math.nan
    if i == 0:
        return t[0]
    return t[i - 1] + (target - angle[i - 1]) / (angle[i] - angle[i - 1]) * (t[i] - t[i - 1])


def post_closure(t, p3, p4, t_latch, close_time=DRIVE["close_time"], hold=20.0):
    """(rod-pressure peak once the valve has closed, t >= latch + close_time; mean cap and rod
    pressure over the last `hold` seconds) [Pa], the figures the cavitation law decides
    (definitions as docs/seed003.md's p_rod_peak_closed, p_cap_hold, p_rod_hold)."""
    if t_latch is None or not math.isfinite(t_latch):
        return math.nan, math.nan, math.nan
    closed = t >= t_latch + close_time
    last = t >= t[-1] - hold
    return float(np.max(p4[closed])), float(np.mean(p3[last])), float(np.mean(p4[last]))


def compare(t, rows, latch, ref):
    """Agreement with a reference CSV on the same grid: dict of figures (the reference's latch
    is its grid crossing of 90 deg, which the CSV carries)."""
    n = min(len(t), len(ref["time"]))
    assert np.allclose(t[:n], ref["time"][:n], atol=1e-9), "different output grids"
    ang, p3, p4 = rows[:n, 0], rows[:n, 7], rows[:n, 8]
    ra, rp3, rp4 = ref["boom.angle"][:n], ref["cylinder.cap_pressure"][:n], ref["cylinder.rod_pressure"][:n]
    t_vert_ref = time_to_vertical(ref["time"][:n], ra)
    rod_peak, cap_hold, rod_hold = post_closure(t[:n], p3, p4, latch)
    rod_peak_ref, cap_hold_ref, rod_hold_ref = post_closure(t[:n], rp3, rp4, t_vert_ref)
    return dict(
        rod_peak=rod_peak, rod_peak_ref=rod_peak_ref, cap_hold=cap_hold, cap_hold_ref=cap_hold_ref,
        rod_hold=rod_hold, rod_hold_ref=rod_hold_ref,
        max_dp4=float(np.max(np.abs(p4 - rp4))),
        latch=latch,
        t_vert=time_to_vertical(t[:n], ang),
        t_vert_ref=t_vert_ref,
        peak_p3=float(np.max(p3)), peak_p3_ref=float(np.max(rp3)),
        max_dangle=float(np.max(np.abs(ang - ra))),
        max_dp3=float(np.max(np.abs(p3 - rp3))),
        final_angle=float(ang[-1]), final_angle_ref=float(ra[-1]),
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--method", default="Radau")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--stop", type=float, default=300.0)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--out")
    ap.add_argument("--compare", help="reference CSV (cargo run --release --bin reference)")
    a = ap.parse_args()
    t0 = time.perf_counter()
    t, rows, latch, st = simulate(a.rtol, a.method, a.stop, a.dt)
    wall = time.perf_counter() - t0
    print(f"method {a.method} rtol {a.rtol:g}: wall {wall:.3f} s, steps {st['nsteps']}, "
          f"nfev {st['nfev']}, njev {st['njev']}, nlu {st['nlu']}")
    print(f"latch_time {latch:.9f} s" if latch is not None else "latch_time none")
    print(f"peak_cap_pressure {rows[:, 7].max() / 1e6:.6f} MPa")
    print(f"peak_joint_a {rows[:, 11].max() / 1e3:.6f} kN")
    print(f"final_angle {math.degrees(rows[-1, 0]):.6f} deg")
    if a.out:
        write_csv(a.out, t, rows)
    if a.compare:
        c = compare(t, rows, latch, read_csv(a.compare))
        print(f"time to vertical: {c['t_vert']:.6f} s (reference {c['t_vert_ref']:.6f} s, "
              f"diff {c['t_vert'] - c['t_vert_ref']:+.2e} s)")
        print(f"peak cap pressure: {c['peak_p3'] / 1e6:.6f} MPa (reference {c['peak_p3_ref'] / 1e6:.6f} MPa)")
        print(f"max |angle difference|: {c['max_dangle']:.3e} rad ({math.degrees(c['max_dangle']):.3e} deg)")
        print(f"max |cap pressure difference|: {c['max_dp3'] / 1e6:.3e} MPa")
        print(f"max |rod pressure difference|: {c['max_dp4'] / 1e6:.3e} MPa")
        print(f"rod-pressure peak after closing: {c['rod_peak'] / 1e6:.6f} MPa (reference "
              f"{c['rod_peak_ref'] / 1e6:.6f} MPa, diff {(c['rod_peak'] - c['rod_peak_ref']) / 1e6:+.2e} MPa)")
        print(f"trapped cap pressure, last 20 s: {c['cap_hold'] / 1e6:.6f} MPa (reference "
              f"{c['cap_hold_ref'] / 1e6:.6f} MPa, diff {(c['cap_hold'] - c['cap_hold_ref']) / 1e6:+.2e} MPa)")
        print(f"rod pressure, last 20 s: {c['rod_hold'] / 1e6:.6f} MPa (reference "
              f"{c['rod_hold_ref'] / 1e6:.6f} MPa, diff {(c['rod_hold'] - c['rod_hold_ref']) / 1e6:+.2e} MPa)")


if __name__ == "__main__":
    main()
