"""Seed 000 (crane luffing, flexible boom, elastic rope, zero-lapped valve, PI angle control)
through fmpy: the mechanics and drive FMUs co-simulated by python/cranemaster.py.

Needs dist/CraneLuffingMechanics.fmu and dist/CraneLuffingDrive.fmu
(`cargo run --release --bin package`)."""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from cranemaster import fmu_path  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from seed000 import G, calculated, cantilever_tip_deflection, run, trapezoid  # noqa: E402

TH0 = math.radians(10.0)
ML = 5300.0


def test_fmus_validate():
    for name in ("CraneLuffingMechanics", "CraneLuffingDrive"):
        assert not validate_fmu(fmu_path(name)), name


def test_static_equilibrium_before_the_move():
    r = run(2.0, record_every=0.1)
    f0 = r.calculated["cylinder.initial_force"]
    # rope force = payload weight, all the time (nothing moves)
    assert np.max(np.abs(r["rope.force"] / (ML * G) - 1.0)) < 1e-6
    assert np.max(np.abs(r["boom.angle"] - TH0)) < 1e-7
    assert np.max(np.abs(r["payload.swing_angle"])) < 1e-7
    # the drive started with pa*Aa - pb*Ab = the mechanics' holding force
    assert abs(r["cylinder.force"][0] / f0 - 1.0) < 1e-12
    # boom-tip deflection vs beam theory (cantilever in the floating frame, superposition)
    w_theory = cantilever_tip_deflection(TH0, f0)
    w = r["boom.tip_deflection"]
    assert abs(w[0] / w_theory - 1.0) < 0.02, (w[0], w_theory)
    assert np.ptp(w) < 1e-7


def test_pendulum_period_with_the_boom_held_still():
    # The PI controller holds the boom at its initial angle; the payload is released at 2 deg.
    r = run(26.0, mech_params={"payload.initial_swing_angle": math.radians(2.0)}, record_every=0.005)
    lp = r.calculated["payload.pendulum_length"]
    assert abs(lp - (10.0 + ML * G / 2e6)) < 1e-9  # rope stretch m*g/k with k = E*A/l0
    phi = r["payload.swing_angle"]
    t = r.time
    up = [t[k] - phi[k] * (t[k + 1] - t[k]) / (phi[k + 1] - phi[k]) for k in range(len(t) - 1) if phi[k] < 0 <= phi[k + 1]]
    period = (up[-1] - up[0]) / (len(up) - 1)
    expected = 2 * math.pi * math.sqrt(lp / G) * (1 + math.radians(2.0) ** 2 / 16)
    assert len(up) >= 4
    assert abs(period / expected - 1.0) < 0.01, (period, expected)
    # the boom was held: less than 0.01 deg of rotation
    assert np.max(np.abs(r["boom.angle"] - TH0)) < math.radians(0.01)


def test_first_bending_frequency_vs_analytic_cantilever_and_convergence():
    mu, L, ei = 8000.0 / 30.0, 30.0, 8.4e8
    f1 = 1.875104068711961 ** 2 / (2 * math.pi) * math.sqrt(ei / (mu * L**4))
    default = calculated({})
    assert abs(default["boom.frequency_1"] / f1 - 1.0) < 0.02
    errs, tips = [], []
    for n in (1, 2, 4, 8):
        c = calculated({"boom.elements": n})
        errs.append(c["boom.frequency_1"] / f1 - 1.0)
        if n >= 2:  # one element interpolates w(s_P) at the eye too coarsely (0.5 %)
            tips.append(c["boom.tip_deflection"])
    assert all(e >= -1e-12 for e in errs)
    assert errs[0] > errs[1] > errs[2] > errs[3]
    assert errs[3] < 1e-4
    assert max(tips) - min(tips) < 2e-3 * abs(tips[-1])


def test_pi_control_settles_at_the_desired_angle():
    th1 = math.radians(14.0)
    w = trapezoid(TH0, th1, math.radians(0.8), 2.0, 1.0)
    # Kp = 0.15 m/rad (limited by the gain margin at high angles) gives a slow loop here
    # (slowest closed-loop pole about -0.15 1/s at 14 deg, 16 % overshoot of the ramp): 25 s.
    r = run(w.end_time + 25.0, desired=w, record_every=0.05)
    e = r["boom.angle"] - th1
    assert abs(e[-1]) < math.radians(0.05), math.degrees(e[-1])
    # the error decays after the ramp (PI: type-2 loop, no steady-state error)
    k10 = np.searchsorted(r.time, r.time[-1] - 10.0)
    assert abs(e[-1]) < 0.5 * np.max(np.abs(e[k10:k10 + 20]))
    # the boom really moved and the payload swung during the move
    assert np.max(r["boom.angle"]) > th1 - math.radians(0.01)
    assert np.max(np.abs(r["payload.swing_angle"])) > math.radians(0.1)


def test_cross_port_relief_valve_caps_the_chamber_pressure():
    # Raising 10 -> 12 deg: pa - pb peaks during the start-up; s1 (a -> b) set below that peak.
    w = trapezoid(TH0, math.radians(12.0), math.radians(0.8), 1.0, 0.5)
    free = run(6.0, desired=w, record_every=0.01)
    dp_free = free["cylinder.pressure_a"] - free["cylinder.pressure_b"]
    pr, res = np.max(dp_free) - 1.5e6, 5.4e8
    capped = run(6.0, desired=w, drive_params={"relief_valve_1.set_pressure": pr}, record_every=0.01)
    dp = capped["cylinder.pressure_a"] - capped["cylinder.pressure_b"]
    q = capped["relief_valve_1.flow"]
    assert np.max(free["relief_valve_1.flow"]) == 0.0
    assert np.max(q) > 1e-5  # s1 opened
    assert np.max(dp) < pr + res * np.max(q) + 1e4  # caps the pressure difference it sees
    assert np.max(dp) < np.max(dp_free) - 5e5
    # its flow goes into chamber b: while s1 passes flow, pb is above the free run's pb
    k = int(np.argmax(q))
    assert capped["cylinder.pressure_b"][k] > free["cylinder.pressure_b"][k] + 1e4
    assert np.max(capped["relief_valve_2.flow"]) == 0.0


def _rope_oscillation_envelope(r, windows):
    """Peak of the ~1 Hz rope-force oscillation in each time window: the rope force minus its
    centred one-second moving average (removes the static load and the slow pendulum part)."""
    t, f = r.time, r["rope.force"]
    dt = t[1] - t[0]
    k = int(round(1.0 / dt))
    smooth = np.convolve(f, np.ones(k) / k, mode="same")  # (edges: keep windows 0.5 s inside)
    osc = f - smooth
    return [np.max(np.abs(osc[(t >= a) & (t < b)])) for a, b in windows]


def test_hold_at_60_deg_oscillation_decays():
    # Start at 60 deg in static equilibrium, a brisk 1 deg step of the desired angle excites the
    # coupled hydraulic-boom mode (1.06 Hz); then the PI holds. With the defaults (boom damping
    # 1.5 %, cross-piston leakage 1e-11 m3/(s Pa), Kp = 0.15 m/rad) the oscillation envelope
    # must decay; the old set (undamped, leak-free, Kp = 0.25) grows: the test can fail.
    th = math.radians(60.0)
    w = trapezoid(th, th + math.radians(1.0), math.radians(0.8), 0.5, 1.0)
    windows = [(4.0, 8.0), (8.0, 12.0), (14.0, 18.0)]
    new = run(19.0, desired=w, mech_params={"boom.initial_angle": th}, record_every=0.01)
    old = run(19.0, desired=w, mech_params={"boom.initial_angle": th, "boom.damping_ratio": 0.0},
              drive_params={"controller.gain": 0.25, "cylinder.leakage_coefficient": 0.0}, record_every=0.01)
    env_new = _rope_oscillation_envelope(new, windows)
    env_old = _rope_oscillation_envelope(old, windows)
    print("rope-force oscillation envelope [N]: defaults", env_new, "old", env_old)
    assert env_new[2] < 0.6 * env_new[0], env_new
    assert env_new[1] < env_new[0] and env_new[2] < env_new[1], env_new
    assert env_old[2] > 1.3 * env_old[0], env_old  # the old defect, reproduced
    # and the PI still holds the new angle
    assert abs(new["boom.angle"][-1] - (th + math.radians(1.0))) < math.radians(0.05)


def test_energy_is_conserved_with_the_valve_closed_and_damping_off():
    mech = {"rope.damping": 0.0, "boom.damping_ratio": 0.0, "payload.initial_swing_angle": math.radians(5.0)}
    drive = {"cylinder.damping": 0.0, "cylinder.leakage_coefficient": 0.0, "controller.enabled": False}
    drifts = []
    for h in (1e-3, 5e-4):
        r = run(20.0, step=h, mech_params=mech, drive_params=drive, drive_inputs={"valve.command": 0.0}, record_every=0.01)
        e = r["mechanics.energy"] + r["oil.energy"]
        drifts.append(np.max(np.abs(e - e[0])))
        # energy really flows between the oil columns and the mechanics
        assert np.ptp(r["oil.energy"]) > 50.0
        assert np.max(np.abs(r["valve.flow_a"])) == 0.0
    swing = ML * G * 10.026 * (1 - math.cos(math.radians(5.0)))
    # conserved to the co-simulation (zero-order-hold) coupling error, which falls with h
    assert drifts[0] < 5e-4 * swing, drifts
    assert drifts[1] < 0.5 * drifts[0], drifts


# The coarse acceleration-versus-velocity study (docs/seed000.md, "Calibrated versus predicted"):
# four commanded trapezoids, 10 -> 30 deg, at the default gain and at the study gain; the responses
# are fitted on the *realised* peak acceleration and top speed.
STUDY_CASES = ((0.8, 1.0), (0.8, 4.0), (0.4, 1.0), (0.6, 1.5))


def _seed000_rows():
    from pathlib import Path
    rows = {}
    for line in (Path(__file__).resolve().parents[2] / "docs" / "seed000.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 6 and cells[0].startswith("`") and cells[2] in ("prediction", "calibration"):
            rows[cells[0].strip("`")] = float(cells[3].replace("−", "-"))
    return rows


def test_acceleration_matters_more_than_velocity_at_the_study_gain_not_for_the_tip_at_the_default():
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
    import demo_seed000 as demo
    rows = _seed000_rows()
    short = {"peak_rope_dyn_kN": "rope", "peak_tip_dyn_mm": "tip", "peak_swing_deg": "swing"}
    fits = {}
    for gain in (0.15, 0.25):
        st = demo.acc_vel_study(gain, cases=STUDY_CASES, record_every=0.05)
        for key, name in short.items():
            for k, x in zip(("ea", "ev"), st["fits"][key]):
                fits[f"kp{gain:.2f}.{name}.{k}"] = x
        fits[f"kp{gain:.2f}.acc_spread"] = st["equal_acc_spread"]
    # every row of the doc's table is what the model gives (printed to 0.01)
    assert set(rows) == set(fits), f"docs/seed000.md rows {sorted(rows)} vs computed {sorted(fits)}"
    wrong = [f"`{k}`: the table says {rows[k]}, the model gives {x:.4f}" for k, x in fits.items()
             if abs(rows[k] - x) > 0.005 + 1e-9]
    assert not wrong, "docs/seed000.md disagrees with the model:\n" + "\n".join(wrong)
    # The paper's conclusion holds at the study gain for all three responses ...
    for name in short.values():
        assert fits[f"kp0.25.{name}.ea"] > fits[f"kp0.25.{name}.ev"] + 0.1, name
    # ... and at the default gain for the rope force and the swing, but not for the tip
    # deflection, which grows as much with the speed as with the acceleration.
    for name in ("rope", "swing"):
        assert fits[f"kp0.15.{name}.ea"] > fits[f"kp0.15.{name}.ev"] + 0.1, name
    assert abs(fits["kp0.15.tip.ea"] - fits["kp0.15.tip.ev"]) < 0.2
    # The commanded 'equal acceleration' is not realised equally: the loop filters the ramps.
    assert fits["kp0.15.acc_spread"] > 1.2 and fits["kp0.25.acc_spread"] > 1.2
