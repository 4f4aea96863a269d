"""Metrics a study extracts from one co-simulated case, by name.

Each metric is a function of the recorded outputs (``time`` and ``data[name]`` at every
``record_every``) and the case's parameter values, returns one float in SI units, and names the
output channels it needs; the runner records the union of the channels of a study's metrics.
A metric whose event does not happen (the boom never reaches vertical) is NaN; a metric marked
``required`` then makes the case fail with status ``stalled``.

Definitions follow the seeds' own quantities (seed 003, Sec. 5–6, Figs. 13–17):

* ``time_to_vertical``: first crossing of ``valve.close_angle`` (90°) by ``boom.angle``, linearly
  interpolated between two samples;
* ``cap_pressure_peak``: the whole run's maximum cap pressure (the paper's "maximum pressure in
  the piston chamber"); ``cap_pressure_peak_luffing``: the same after the 2 s start-up;
* ``cap_pressure_plateau``: the median cap pressure while luffing (2 s after the start to the
  time to vertical), the level the pressure curves of Figs. 15–17 sit at;
* ``rod_pressure_after_stop``, ``cap_pressure_after_stop``: mean over the last 20 s (the boom
  held by the counterbalance valve after the directional valve closed);
* ``joint_a_force_liftoff``: the joint-A force at the first sample after the boom left its
  transport rest (the paper's "initial constraint force of joint A");
* ``joint_a_force_after_stop``: mean joint-A force over the last 20 s (the paper's "steady state
  constraint force");
* ``angular_velocity_mean``: mean boom angular velocity while luffing, (90° − θ0)/time to vertical;
* ``angular_velocity_max``: the largest boom angular velocity while luffing.

Seed 000 (truck-crane luffing, flexible boom, PI angle control; the acceleration-versus-velocity
study of scripts/demo_seed000.py):

* ``boom_top_speed``: the largest boom angular velocity [rad/s];
* ``boom_peak_acceleration``: the largest |dω/dt| of the boom angular velocity smoothed over a
  centred 0.5 s window (the bending vibration filtered out), 0.5 s kept clear of both ends [rad/s²];
* ``rope_force_dynamic_peak``: max |rope force − payload.mass·gravity| [N];
* ``rope_force_factor``: max rope force / (payload.mass·gravity) [1];
* ``tip_deflection_peak``: max |boom.tip_deflection| [m];
* ``tip_deflection_dynamic_peak``: max |w(L) − w_static(θ)| [m], w_static the mechanics FMU's
  own static equilibrium tip deflection at 2.5° steps over the angles passed, linear in between;
* ``payload_swing_peak``: max |payload.swing_angle| [rad];
* ``pressure_a_peak``: the largest piston-side pressure [Pa]; ``foot_force_peak``: the largest
  boom-foot force [N].

Seed 001 (pile-driver luffing by two cylinder pairs, retraction strategies 1–3, Sec. 5.3);
"during luffing" is 0 ≤ t ≤ luffing.finish_time, angles are mast angles α:

* ``luffing_end_time``: the drive's luffing.finish_time (the last pair fully retracted) [s];
* ``mast_angle_end``: α at the luffing end time [rad];
* ``switch_angle``: α when the first pair is fully in (position < 1 mm; the rear pair for
  strategies 1 and 3, the front pair for strategy 2) [rad];
* ``hinge_X_force_start`` (X = a, b, c, d): the hinge force at t = 0 (A, C, D signed as in the
  seed, tension +; B magnitude) [N]; ``hinge_X_force_after``: the same 5 s after the luffing end
  (interpolated) [N];
* ``hinge_X_force_max`` (X = a … e): the largest (signed) hinge force during luffing [N], with
  ``hinge_X_force_max_angle`` the α where it occurs (X = a, b, d) [rad];
* ``hinge_c_force_max_below_86deg`` / ``_angle``: the largest C force with α < 86° (without the
  load reversal at the end of luffing) and its α;
* ``hinge_c_sign_change_angle``: α of the first sign change of the C force during luffing with
  α < 86° [rad] (NaN if none);
* ``front_rod_pressure_peak``, ``rear_rod_pressure_peak`` [Pa], ``front_driving_force_peak``,
  ``rear_driving_force_peak`` (per cylinder) [N], ``supply_flow_peak`` [m³/s]: maxima during luffing.

Seed 002 (slewing of a mobile crane, Sec. 6; the speed command w = controller.setpoint at t = 0,
dropped to 0 at controller.setpoint:last_change, the seed's 10 s; 10 s when it is constant):

* ``slewing_speed_max``: the largest slewing speed [rad/s];
* ``slewing_rise_time_95``: first time the slewing speed reaches 95 % of w [s];
* ``slewing_stop_time_5``: first time after the stop command that the speed is at or below
  5 % of w [s];
* ``tip_displacement_peak``: max |lateral boom-tip displacement| [m], ``tip_displacement_peak_time``
  when [s]; ``tip_displacement_peak_slewing`` / ``_braking``: the same before / after the stop command;
* ``load_swing_peak``: max |tangential load swing| [m]; ``load_swing_residual``: the same after
  the slewing stopped (t ≥ slewing_stop_time_5) [m];
* ``motor_torque_max``, ``motor_torque_min`` [N m]; ``relief_flow_peak``: max |relief flow| [m³/s];
* ``pump_displacement_fraction_max``: the largest pump setting x_s/x₁max [1];
* ``regulator_mean_pressure_deviation``: max |(p_a + p_b)/2 − p_s/2| of the regulator [Pa];
* ``slewing_required_torque_peak``: max |required torque| (kinematic forcing) [N m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Metric:
    name: str
    unit: str
    channels: tuple[str, ...]
    fn: Callable[[np.ndarray, dict, dict], float]
    description: str
    required: bool = False


REGISTRY: dict[str, Metric] = {}


def metric(name, unit, channels, description, required=False):
    def deco(fn):
        REGISTRY[name] = Metric(name, unit, tuple(channels), fn, description, required)
        return fn
    return deco


def _close_angle(params: dict) -> float:
    return float(params.get("valve.close_angle", math.pi / 2))


def first_crossing(t: np.ndarray, x: np.ndarray, level: float) -> float:
    """Time of the first upward crossing of ``level`` by ``x``, linear between samples; NaN if none."""
    i = np.nonzero(x >= level)[0]
    if not i.size:
        return math.nan
    k = int(i[0])
    if k == 0:
        return float(t[0])
    x0, x1 = x[k - 1], x[k]
    return float(t[k - 1] + (level - x0) / (x1 - x0) * (t[k] - t[k - 1]))


def _tail(t, seconds=20.0):
    return t >= t[-1] - seconds


def _luffing(t, data, params):
    tv = time_to_vertical(t, data, params)
    end = tv if math.isfinite(tv) else t[-1]
    return (t > 2.0) & (t < end)


@metric("time_to_vertical", "s", ["boom.angle"], "first time boom.angle reaches valve.close_angle (90°), interpolated", required=True)
def time_to_vertical(t, data, params):
    return first_crossing(t, data["boom.angle"], _close_angle(params))


@metric("cap_pressure_peak", "Pa", ["cylinder.cap_pressure"], "maximum cap (piston-chamber) pressure over the whole run")
def cap_pressure_peak(t, data, params):
    return float(np.max(data["cylinder.cap_pressure"]))


@metric("cap_pressure_peak_luffing", "Pa", ["cylinder.cap_pressure", "boom.angle"], "maximum cap pressure while luffing (t > 2 s, before vertical)")
def cap_pressure_peak_luffing(t, data, params):
    m = _luffing(t, data, params)
    return float(np.max(data["cylinder.cap_pressure"][m])) if m.any() else math.nan


@metric("cap_pressure_plateau", "Pa", ["cylinder.cap_pressure", "boom.angle"], "median cap pressure while luffing (t > 2 s, before vertical)")
def cap_pressure_plateau(t, data, params):
    m = _luffing(t, data, params)
    return float(np.median(data["cylinder.cap_pressure"][m])) if m.any() else math.nan


@metric("rod_pressure_after_stop", "Pa", ["cylinder.rod_pressure"], "mean rod pressure over the last 20 s (boom held after the valve closed)")
def rod_pressure_after_stop(t, data, params):
    return float(np.mean(data["cylinder.rod_pressure"][_tail(t)]))


@metric("cap_pressure_after_stop", "Pa", ["cylinder.cap_pressure"], "mean cap pressure over the last 20 s")
def cap_pressure_after_stop(t, data, params):
    return float(np.mean(data["cylinder.cap_pressure"][_tail(t)]))


@metric("joint_a_force_liftoff", "N", ["jointA.force", "boom.stop_moment"], "joint-A force at the first sample after the boom left its transport rest")
def joint_a_force_liftoff(t, data, params):
    sm = data["boom.stop_moment"]
    loaded = np.nonzero(sm > 0)[0]
    if not loaded.size:
        return math.nan
    free = np.nonzero((sm == 0) & (np.arange(sm.size) > loaded[0]))[0]
    return float(data["jointA.force"][free[0]]) if free.size else math.nan


@metric("joint_a_force_after_stop", "N", ["jointA.force"], "mean joint-A force over the last 20 s")
def joint_a_force_after_stop(t, data, params):
    return float(np.mean(data["jointA.force"][_tail(t)]))


@metric("angular_velocity_mean", "rad/s", ["boom.angle"], "mean boom angular velocity from the start to vertical")
def angular_velocity_mean(t, data, params):
    tv = time_to_vertical(t, data, params)
    return float((_close_angle(params) - data["boom.angle"][0]) / tv) if math.isfinite(tv) and tv > 0 else math.nan


@metric("angular_velocity_max", "rad/s", ["boom.angular_velocity", "boom.angle"], "largest boom angular velocity while luffing (t > 2 s, before vertical)")
def angular_velocity_max(t, data, params):
    m = _luffing(t, data, params)
    return float(np.max(data["boom.angular_velocity"][m])) if m.any() else math.nan


# ---------------------------------------------------------------------------------------------
# seed 000: acceleration versus velocity (scripts/demo_seed000.py)


def _g(params):
    return float(params.get("gravity", 9.81))


def _payload_weight(params):
    return float(params.get("payload.mass", 5300.0)) * _g(params)


@metric("boom_top_speed", "rad/s", ["boom.angular_velocity"], "largest boom angular velocity")
def boom_top_speed(t, data, params):
    return float(np.max(data["boom.angular_velocity"]))


@metric("boom_peak_acceleration", "rad/s2", ["boom.angular_velocity"],
        "largest |d omega/dt| of the boom angular velocity smoothed over a centred 0.5 s window")
def boom_peak_acceleration(t, data, params):
    om = data["boom.angular_velocity"]
    k = max(1, int(round(0.5 / (t[1] - t[0]))))
    om_s = np.convolve(om, np.ones(k) / k, mode="same")
    acc = np.gradient(om_s, t)[k:-k]
    return float(np.max(np.abs(acc))) if acc.size else math.nan


@metric("rope_force_dynamic_peak", "N", ["rope.force"], "max |rope force - payload weight|")
def rope_force_dynamic_peak(t, data, params):
    return float(np.max(np.abs(data["rope.force"] - _payload_weight(params))))


@metric("rope_force_factor", "1", ["rope.force"], "max rope force / payload weight")
def rope_force_factor(t, data, params):
    return float(np.max(data["rope.force"]) / _payload_weight(params))


@metric("tip_deflection_peak", "m", ["boom.tip_deflection"], "max |boom-tip deflection|")
def tip_deflection_peak(t, data, params):
    return float(np.max(np.abs(data["boom.tip_deflection"])))


_STATIC_TIPS: dict = {}


def seed000_static_tip(params: dict, angles_deg) -> np.ndarray:
    """Static tip deflection [m] of CraneLuffingMechanics (its initial equilibrium, with the
    case's mechanics parameters) at each angle [deg]; cached per process."""
    from .master import Slave
    from .paths import fmu_path
    path = fmu_path("CraneLuffingMechanics")
    out = []
    for a in angles_deg:
        key = (path, float(a), tuple(sorted((k, v) for k, v in params.items() if isinstance(v, (int, float)))))
        if key not in _STATIC_TIPS:
            s = Slave(path, "static")
            try:
                own = {k: v for k, v in params.items() if k in s.parameters and k != "boom.initial_angle"}
                s.fmu.setupExperiment(startTime=0.0)
                s.set_by_name(dict(own, **{"boom.initial_angle": math.radians(a)}))
                s.fmu.enterInitializationMode()
                _STATIC_TIPS[key] = s.get(["boom.tip_deflection"])["boom.tip_deflection"]
                s.fmu.exitInitializationMode()
            except Exception as e:  # e.g. an angle outside boom.initial_angle's range: the metric is NaN
                raise ValueError(f"static tip deflection at {a:g} deg: {e}") from e
            finally:
                s.free()
        out.append(_STATIC_TIPS[key])
    return np.array(out)


@metric("tip_deflection_dynamic_peak", "m", ["boom.tip_deflection", "boom.angle"],
        "max |tip deflection - static tip deflection at the same angle| (the FMU's own static solutions, 2.5 deg apart)")
def tip_deflection_dynamic_peak(t, data, params):
    deg = np.degrees(data["boom.angle"])
    grid = np.arange(np.min(deg) - 2.0, np.max(deg) + 3.0, 2.5)
    w_qs = np.interp(deg, grid, seed000_static_tip(params, grid))
    return float(np.max(np.abs(data["boom.tip_deflection"] - w_qs)))


@metric("payload_swing_peak", "rad", ["payload.swing_angle"], "max |payload swing angle|")
def payload_swing_peak(t, data, params):
    return float(np.max(np.abs(data["payload.swing_angle"])))


@metric("pressure_a_peak", "Pa", ["cylinder.pressure_a"], "largest piston-side (a) pressure")
def pressure_a_peak(t, data, params):
    return float(np.max(data["cylinder.pressure_a"]))


@metric("foot_force_peak", "N", ["foot.force"], "largest boom-foot force")
def foot_force_peak(t, data, params):
    return float(np.max(data["foot.force"]))


# ---------------------------------------------------------------------------------------------
# seed 001: retraction strategies (scripts/demo_seed001.py, seed Sec. 5.3)

_HINGES = {"a": "hingeA.signed_force", "b": "hingeB.force", "c": "hingeC.signed_force", "d": "hingeD.signed_force",
           "e": "hingeE.force"}


def _finish(data) -> float:
    fin = float(data["luffing.finish_time"][-1])
    return fin if fin > 0 else math.nan


def _during_luffing(t, data):
    """Samples from the start to the first one at or after the luffing end (as the demo)."""
    fin = _finish(data)
    n = int(np.searchsorted(t, fin)) + 1 if math.isfinite(fin) else t.size
    return slice(0, min(n, t.size))


@metric("luffing_end_time", "s", ["luffing.finish_time"], "time the last cylinder pair is fully retracted (luffing.finish_time)", required=True)
def luffing_end_time(t, data, params):
    return _finish(data)


@metric("mast_angle_end", "rad", ["mast.angle", "luffing.finish_time"], "mast angle at the luffing end time")
def mast_angle_end(t, data, params):
    return float(data["mast.angle"][_during_luffing(t, data)][-1])


@metric("switch_angle", "rad", ["mast.angle", "front.position", "rear.position", "luffing.finish_time"],
        "mast angle when the first pair is fully in (rear for strategies 1 and 3, front for 2)")
def switch_angle(t, data, params):
    first = "front" if int(params.get("strategy", 2)) == 2 else "rear"
    sl = _during_luffing(t, data)
    pos = data[first + ".position"][sl]
    done = np.nonzero(pos < 1e-3)[0]
    return float(data["mast.angle"][sl][done[0]]) if done.size else math.nan


def _hinge_start(x):
    name = _HINGES[x]
    metric(f"hinge_{x}_force_start", "N", [name], f"hinge {x.upper()} force at t = 0")(lambda t, data, params: float(data[name][0]))


def _hinge_after(x):
    name = _HINGES[x]

    def fn(t, data, params):
        te = _finish(data) + 5.0
        return float(np.interp(te, t, data[name])) if te <= t[-1] else math.nan
    metric(f"hinge_{x}_force_after", "N", [name, "luffing.finish_time"], f"hinge {x.upper()} force 5 s after the luffing end")(fn)


def _hinge_max(x, angle: bool):
    name = _HINGES[x]

    def fn(t, data, params):
        return float(np.max(data[name][_during_luffing(t, data)]))
    metric(f"hinge_{x}_force_max", "N", [name, "luffing.finish_time"], f"largest hinge {x.upper()} force during luffing")(fn)
    if angle:
        def at(t, data, params):
            sl = _during_luffing(t, data)
            return float(data["mast.angle"][sl][int(np.argmax(data[name][sl]))])
        metric(f"hinge_{x}_force_max_angle", "rad", [name, "mast.angle", "luffing.finish_time"],
               f"mast angle of the largest hinge {x.upper()} force during luffing")(at)


for _x in "abcd":
    _hinge_start(_x)
    _hinge_after(_x)
for _x in "abcde":
    _hinge_max(_x, _x in "abd")


def _c_below_86(t, data):
    sl = _during_luffing(t, data)
    deg = np.degrees(data["mast.angle"][sl])
    return deg, data["hingeC.signed_force"][sl]


@metric("hinge_c_force_max_below_86deg", "N", ["hingeC.signed_force", "mast.angle", "luffing.finish_time"],
        "largest hinge C force during luffing with the mast below 86 deg")
def hinge_c_force_max_below_86deg(t, data, params):
    deg, f = _c_below_86(t, data)
    m = deg < 86.0
    return float(np.max(f[m])) if m.any() else math.nan


@metric("hinge_c_force_max_below_86deg_angle", "rad", ["hingeC.signed_force", "mast.angle", "luffing.finish_time"],
        "mast angle of the largest hinge C force below 86 deg")
def hinge_c_force_max_below_86deg_angle(t, data, params):
    deg, f = _c_below_86(t, data)
    return math.radians(float(deg[int(np.argmax(np.where(deg < 86.0, f, -np.inf)))]))


@metric("hinge_c_sign_change_angle", "rad", ["hingeC.signed_force", "mast.angle", "luffing.finish_time"],
        "mast angle of the first sign change of the hinge C force during luffing below 86 deg")
def hinge_c_sign_change_angle(t, data, params):
    deg, f = _c_below_86(t, data)
    idx = [i + 1 for i in np.nonzero(np.sign(f[:-1]) != np.sign(f[1:]))[0] if deg[i + 1] < 86.0]
    return math.radians(float(deg[idx[0]])) if idx else math.nan


def _luffing_peak(metric_name, channel, unit, what):
    def fn(t, data, params):
        return float(np.max(data[channel][_during_luffing(t, data)]))
    metric(metric_name, unit, [channel, "luffing.finish_time"], f"largest {what} during luffing")(fn)


_luffing_peak("front_rod_pressure_peak", "front.rod_pressure", "Pa", "front rod-side pressure")
_luffing_peak("rear_rod_pressure_peak", "rear.rod_pressure", "Pa", "rear rod-side pressure")
_luffing_peak("front_driving_force_peak", "front.driving_force", "N", "front per-cylinder driving force")
_luffing_peak("rear_driving_force_peak", "rear.driving_force", "N", "rear per-cylinder driving force")
_luffing_peak("supply_flow_peak", "supply.flow", "m3/s", "supply (pump) flow")


# ---------------------------------------------------------------------------------------------
# seed 002: slewing, rotary cases 1-3 and Fig. 10 (scripts/demo_seed002.py, seed Sec. 6)


def _command(params) -> float:
    return float(params.get("controller.setpoint", math.pi / 30 * 0.5))


def _stop_command(params) -> float:
    return float(params.get("controller.setpoint:last_change", 10.0))


def _first(t, cond) -> float:
    i = np.flatnonzero(cond)
    return float(t[i[0]]) if i.size else math.nan


@metric("slewing_speed_max", "rad/s", ["slewing.speed"], "largest slewing speed")
def slewing_speed_max(t, data, params):
    return float(np.max(data["slewing.speed"]))


@metric("slewing_rise_time_95", "s", ["slewing.speed"], "first time the slewing speed reaches 95 % of the command")
def slewing_rise_time_95(t, data, params):
    return _first(t, data["slewing.speed"] >= 0.95 * _command(params))


@metric("slewing_stop_time_5", "s", ["slewing.speed"], "first time after the stop command the slewing speed is at or below 5 % of the command")
def slewing_stop_time_5(t, data, params):
    return _first(t, (t > _stop_command(params)) & (data["slewing.speed"] <= 0.05 * _command(params)))


@metric("tip_displacement_peak", "m", ["boom.tip_displacement"], "max |lateral boom-tip displacement|")
def tip_displacement_peak(t, data, params):
    return float(np.max(np.abs(data["boom.tip_displacement"])))


@metric("tip_displacement_peak_time", "s", ["boom.tip_displacement"], "time of the max |lateral boom-tip displacement|")
def tip_displacement_peak_time(t, data, params):
    return float(t[int(np.argmax(np.abs(data["boom.tip_displacement"])))])


@metric("tip_displacement_peak_slewing", "m", ["boom.tip_displacement"], "max |tip displacement| up to the stop command")
def tip_displacement_peak_slewing(t, data, params):
    m = t <= _stop_command(params)
    return float(np.max(np.abs(data["boom.tip_displacement"][m]))) if m.any() else math.nan


@metric("tip_displacement_peak_braking", "m", ["boom.tip_displacement"], "max |tip displacement| after the stop command")
def tip_displacement_peak_braking(t, data, params):
    m = t > _stop_command(params)
    return float(np.max(np.abs(data["boom.tip_displacement"][m]))) if m.any() else math.nan


@metric("load_swing_peak", "m", ["load.swing_tangential"], "max |tangential load swing|")
def load_swing_peak(t, data, params):
    return float(np.max(np.abs(data["load.swing_tangential"])))


@metric("load_swing_residual", "m", ["load.swing_tangential", "slewing.speed"], "max |tangential load swing| after the slewing stopped")
def load_swing_residual(t, data, params):
    ts = slewing_stop_time_5(t, data, params)
    m = t >= ts
    return float(np.max(np.abs(data["load.swing_tangential"][m]))) if math.isfinite(ts) and m.any() else math.nan


@metric("motor_torque_max", "N.m", ["motor.torque"], "largest hydraulic-motor torque")
def motor_torque_max(t, data, params):
    return float(np.max(data["motor.torque"]))


@metric("motor_torque_min", "N.m", ["motor.torque"], "smallest (most negative, braking) hydraulic-motor torque")
def motor_torque_min(t, data, params):
    return float(np.min(data["motor.torque"]))


@metric("relief_flow_peak", "m3/s", ["relief.flow"], "max |relief-valve flow|")
def relief_flow_peak(t, data, params):
    return float(np.max(np.abs(data["relief.flow"])))


@metric("pump_displacement_fraction_max", "1", ["pump.displacement_fraction"], "largest pump setting x_s/x1max")
def pump_displacement_fraction_max(t, data, params):
    return float(np.max(data["pump.displacement_fraction"]))


@metric("regulator_mean_pressure_deviation", "Pa", ["regulator.pressure_a", "regulator.pressure_b"],
        "max |(pa + pb)/2 - supply/2| of the pump regulator")
def regulator_mean_pressure_deviation(t, data, params):
    half = 0.5 * float(params.get("regulator.supply_pressure", 100e5))
    return float(np.max(np.abs(0.5 * (data["regulator.pressure_a"] + data["regulator.pressure_b"]) - half)))


@metric("slewing_required_torque_peak", "N.m", ["slewing.required_torque"], "max |torque the imposed slewing motion needs|")
def slewing_required_torque_peak(t, data, params):
    return float(np.max(np.abs(data["slewing.required_torque"])))


def channels(names) -> list[str]:
    out: list[str] = []
    for n in names:
        for c in REGISTRY[n].channels:
            if c not in out:
                out.append(c)
    return out


def evaluate(names, t: np.ndarray, data: dict, params: dict) -> dict:
    """Every metric of ``names``; a metric that raises is NaN (its message is not lost: the
    runner records the case's message)."""
    out = {}
    for n in names:
        try:
            out[n] = float(REGISTRY[n].fn(t, data, params))
        except (ValueError, IndexError, ZeroDivisionError, FloatingPointError):
            out[n] = math.nan
    return out
