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
