"""The fmpy run path of the design studies (issue 14): one case dict through ``cranefmu.master``
(``Slave`` + ``cosimulate``), the reference against which the native path
(``cranefmu.native.NativeWorker``) is checked.

A case is the plain dict of the study interface::

    {"id": 3, "name": "r1_plus10",
     "mechanics_fmu": "/abs/AugerLuffingMechanics.fmu", "drive_fmu": "/abs/AugerLuffingDrive.fmu",
     "mechanics": {"geometry.r1": 1.1}, "drive": {"valve.open_time": 2.0},   # parameters
     "drive_inputs": {"valve.command": 1.0},                                 # constant inputs
     "input_tables": {"controller.desired_angle": [[0, 0.1], [10, 0.5]]},    # piecewise linear
     "scheme": "gauss-seidel" | "jacobi", "step": 0.01, "stop_time": 300.0,
     "record_every": 0.01, "record": ["boom.angle", "cylinder.cap_pressure"],
     "limits": {"cylinder.cap_pressure": [None, 4e7]}}   # optional, see below

``limits`` ({recorded channel: [lower, upper]}, None = unbounded) catches a co-simulation that
blows up while both FMUs answer fmi2OK (seed 003 with Jacobi at 20 ms reaches 240 MPa): the
first recorded value outside its limits (or NaN) ends the case with status "diverged", the
offending row included, message "<name> = <value> outside [<lower>, <upper>] at t = ... s".

Both paths return ``{"status": "ok" | "diverged" | "discard" | "error" | "fatal", "message": str,
"time": ndarray, "data": {name: ndarray}}``; on a failure, the rows recorded before the failing
call, and the message "<role>: <fmi function> returned <status> [at t = ... s]: <FMU messages>".
A case that names an unknown variable, a value of the wrong kind or a bad table is refused
before any FMU call, with the same message in both paths (``check_case``).
"""

from __future__ import annotations

import json
import math

import numpy as np
from fmpy.fmi1 import FMICallException

from .master import Slave, cosimulate

STATUS = {2: "discard", 3: "error", 4: "fatal"}
SCHEMES = ("gauss-seidel", "jacobi")


def _failure(status: str, message: str, names=()) -> dict:
    return {"status": status, "message": message, "time": np.zeros(0),
            "data": {n: np.zeros(0) for n in names}}


def _is_value(x) -> bool:
    return isinstance(x, (bool, int, float)) and not isinstance(x, str)


def _causality(c: str) -> str:
    return c[0].upper() + c[1:]   # "calculatedParameter" -> "CalculatedParameter" (as the worker says)


def _resolve(slave: Slave, role: str, values: dict, want: str, what: str):
    for n, x in values.items():
        v = slave.vars.get(n)
        if v is None:
            return f"{role}: unknown {what} '{n}': {slave.md.modelName} has no variable of that name"
        if v.causality != want:
            return f"{role}: '{n}' is not a {what} of {slave.md.modelName} (its causality is {_causality(v.causality)})"
        if v.type not in ("Real", "Integer", "Boolean"):
            return f"{role}: '{n}' of {slave.md.modelName} is neither Real, Integer nor Boolean"
        if v.type == "Integer":
            ok = isinstance(x, bool) or (isinstance(x, int) and -2**31 <= x < 2**31) or (
                isinstance(x, float) and math.isfinite(x) and -2**31 <= math.trunc(x) < 2**31)
            if not ok:
                return f"{role}: '{n}': {x} is not a 32-bit integer"
    return None


def check_case(case: dict, mech: Slave, drive: Slave):
    """The message why `case` cannot run on this pair (None if it can): the checks of the
    native worker (src/bin/study_worker.rs, src/master.rs run_case), in its order."""
    scheme = case.get("scheme", "gauss-seidel")
    if scheme not in SCHEMES:
        return f"scheme '{scheme}': this path runs \"gauss-seidel\" or \"jacobi\""
    rec = case.get("record")
    if rec is not None and (not isinstance(rec, (list, tuple)) or not all(isinstance(n, str) for n in rec)):
        return "\"record\" must be a list of output names"
    for key in ("mechanics", "drive", "drive_inputs"):
        vals = case.get(key)
        if vals is None:
            continue
        if not isinstance(vals, dict):
            return f"\"{key}\" must be an object {{name: value}}"
        for n, x in vals.items():
            if not _is_value(x):
                return f"{key}: '{n}': value {json.dumps(x, default=str)} must be a number or a boolean"
    tabs = case.get("input_tables") or {}
    if not isinstance(tabs, dict):
        return "\"input_tables\" must be an object {name: [[t, value], ...]}"
    for n, tab in tabs.items():
        if not isinstance(tab, (list, tuple)) or not all(
                isinstance(p, (list, tuple)) and len(p) == 2 and all(_is_value(c) and not isinstance(c, bool) for c in p)
                for p in tab):
            return f"input_tables: '{n}' must be a list of [t, value] pairs of numbers"
    for key in ("step", "stop_time", "record_every"):
        x = case.get(key)
        if x is None:
            if key != "record_every":
                return f"\"{key}\" is missing"
        elif not _is_value(x) or isinstance(x, bool):
            return f"\"{key}\" must be a number, not {json.dumps(x, default=str)}"
    h, stop, every = float(case["step"]), float(case["stop_time"]), case.get("record_every")
    if not (math.isfinite(h) and h > 0):
        return f"step = {h} must be finite and > 0"
    if not (math.isfinite(stop) and stop >= 0):
        return f"stop_time = {stop} must be finite and >= 0"
    if every is not None and not (math.isfinite(every) and every > 0):
        return f"record_every = {every} must be finite and > 0"
    if round(stop / h) > 1e9:
        return f"stop_time / step = {round(stop / h)} steps is too many"
    for slave, role, key, want, what in ((mech, "mechanics", "mechanics", "parameter", "parameter"),
                                         (drive, "drive", "drive", "parameter", "parameter"),
                                         (drive, "drive", "drive_inputs", "input", "input")):
        msg = _resolve(slave, role, case.get(key) or {}, want, what)
        if msg:
            return msg
    for n, tab in tabs.items():
        msg = _resolve(drive, "drive", {n: 0.0}, "input", "input")
        if msg:
            return msg
        if drive.vars[n].type != "Real":
            return f"input_tables: '{n}' is not a Real input"
        ts = [float(p[0]) for p in tab]
        if not tab or not all(math.isfinite(float(c)) for p in tab for c in p) or any(b <= a for a, b in zip(ts, ts[1:])):
            return f"input_tables: '{n}' needs at least one [t, value] pair, finite, t strictly increasing"
    lim = case.get("limits") or {}
    if not isinstance(lim, dict):
        return "\"limits\" must be an object {name: [lower, upper]}"
    for n, b in lim.items():
        if not (isinstance(b, (list, tuple)) and len(b) == 2 and all(x is None or (_is_value(x) and not isinstance(x, bool)) for x in b)):
            return f"limits: '{n}' must be [lower, upper] (numbers or null)"
    for n in rec or ():
        if not any(n in s.vars and s.vars[n].causality == "output" and s.vars[n].type == "Real" for s in (mech, drive)):
            return f"record: '{n}' is not a Real output of {mech.md.modelName} or {drive.md.modelName}"
    names = _recorded_names(mech, drive, rec or ())
    for n, (lo, hi) in lim.items():
        if n not in names:
            return f"limits: '{n}' is not a recorded channel"
        lo, hi = _bounds(lo, hi)
        if math.isnan(lo) or math.isnan(hi) or lo > hi:
            return f"limits: '{n}' needs lower <= upper"
    return None


def _recorded_names(mech: Slave, drive: Slave, record) -> list[str]:
    """Channel names as cranefmu.master's recorder names them (drive "drive.NAME" on a clash)."""
    m = [n for n in mech.outputs if n in record]
    return m + [("drive." + n if n in m else n) for n in drive.outputs if n in record and drive.vars[n].type == "Real"]


def _bounds(lo, hi):
    return (-math.inf if lo is None else float(lo)), (math.inf if hi is None else float(hi))


def _e(x: float) -> str:
    """Rust's ``{:.6e}`` (the worker's number format): 2.386780e8, 1.000000e-5."""
    if not math.isfinite(x):
        return {math.inf: "inf", -math.inf: "-inf"}.get(x, "NaN")
    m, e = f"{x:.6e}".split("e")
    return f"{m}e{int(e)}"


def _fresh(slave: Slave):
    """A new instance in place of the used one (fmi2FreeInstance + fmi2Instantiate), without
    unloading the library or unpacking the FMU again."""
    f = slave.fmu
    f.fmi2FreeInstance(f.component)
    f.instantiate(loggingOn=False, callbacks=slave._callbacks)
    slave.messages.clear()


def _fmu_messages(slave: Slave) -> str:
    texts = [t for s, t in slave.messages if s >= 2]
    return "; ".join(texts) if texts else "(no message from the FMU)"


class FmpyRunner:
    """Runs cases through ``cranefmu.master.cosimulate``; each FMU is unpacked once per runner
    and every case runs on fresh instances. Context manager; ``run(case) -> dict``."""

    def __init__(self, mechanics_fmu: str | None = None, drive_fmu: str | None = None):
        self.default = (mechanics_fmu, drive_fmu)
        self._slaves: dict = {}   # (role, path) -> [Slave, used]

    def _slave(self, role: str, path: str) -> Slave:
        entry = self._slaves.get((role, path))
        if entry is None:
            entry = self._slaves[(role, path)] = [Slave(path), False]
        elif entry[1]:
            _fresh(entry[0])
        entry[1] = True
        return entry[0]

    def run(self, case: dict) -> dict:
        pm = case.get("mechanics_fmu") or self.default[0]
        pd = case.get("drive_fmu") or self.default[1]
        if not pm or not pd:
            return _failure("error", "\"mechanics_fmu\" / \"drive_fmu\" (path of the .fmu) is missing")
        try:
            mech, drive = self._slave("mechanics", pm), self._slave("drive", pd)
        except Exception as e:  # unreadable or missing FMU
            return _failure("error", f"{e}")
        msg = check_case(case, mech, drive)
        if msg:
            return _failure("error", msg)
        return _run(case, mech, drive)

    def close(self):
        for slave, _ in self._slaves.values():
            slave.free()
        self._slaves.clear()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def run_fmpy(case: dict) -> dict:
    """One case on its own (unpacks both FMUs for it); `FmpyRunner` for many."""
    with FmpyRunner() as r:
        return r.run(case)


def _run(case: dict, mech: Slave, drive: Slave) -> dict:
    tabs = [(n, np.array([float(p[0]) for p in tab]), np.array([float(p[1]) for p in tab]))
            for n, tab in (case.get("input_tables") or {}).items()]
    drive_input_fn = (lambda t: {n: float(np.interp(t, xp, fp)) for n, xp, fp in tabs}) if tabs else None
    # A failing fmi2DoStep ends the run through stop_when instead of an exception, so that
    # cosimulate returns the rows recorded so far; the partner's step is then skipped.
    failed: dict = {}

    def guard(slave: Slave, role: str):
        do_step = slave.fmu.doStep

        def checked(t, h, *args, **kw):
            if failed:
                return 0
            try:
                return do_step(t, h, *args, **kw)
            except FMICallException as e:
                failed.update(role=role, slave=slave, t=t, status=e.status)
                return e.status
        slave.fmu.doStep = checked

    names = _recorded_names(mech, drive, case.get("record") or ())
    guard(mech, "mechanics")
    guard(drive, "drive")
    limits = [(n, *_bounds(lo, hi)) for n, (lo, hi) in (case.get("limits") or {}).items()]
    beyond: dict = {}

    def stop_when(row):
        if failed:
            return True
        for n, lo, hi in limits:
            if not (lo <= row[n] <= hi):
                beyond.update(name=n, value=row[n], lo=lo, hi=hi)
                return True
        return False

    try:
        res = cosimulate(mech, drive, float(case["stop_time"]), float(case["step"]),
                         scheme=case.get("scheme", "gauss-seidel"),
                         mech_params=case.get("mechanics") or None, drive_params=case.get("drive") or None,
                         drive_inputs=case.get("drive_inputs") or None, drive_input_fn=drive_input_fn,
                         record_every=case.get("record_every"), record_names=list(case.get("record") or []),
                         stop_when=stop_when)
    except FMICallException as e:  # before the stepping: setup, parameters, initialisation
        who = [(r, s) for r, s in (("mechanics", mech), ("drive", drive)) if any(st >= 2 for st, _ in s.messages)]
        role, slave = who[0] if who else ("mechanics", mech)
        status = STATUS.get(e.status, "error")
        return _failure(status, f"{role}: {e.function} returned {status}: {_fmu_messages(slave)}", names)
    except Exception as e:  # check_interface and friends
        return _failure("error", str(e), names)
    finally:
        del mech.fmu.doStep, drive.fmu.doStep   # back to the class's method
    time, data = res.time, res.data
    if limits and data:
        # the worker checks the row at t = 0 as soon as it is recorded; stop_when first sees
        # rows[-1] after the first step, which is another row when every step is recorded
        for n, lo, hi in limits:
            x = data[n][0]
            if not (lo <= x <= hi):
                failed.clear()
                beyond.clear()
                beyond.update(name=n, value=x, lo=lo, hi=hi)
                time, data = time[:1], {k: v[:1] for k, v in data.items()}
                break
    if beyond:
        b = beyond
        return {"status": "diverged", "time": time, "data": data,
                "message": f"{b['name']} = {_e(b['value'])} outside [{_e(b['lo'])}, {_e(b['hi'])}] at t = {time[-1]:.6f} s"}
    if not failed:
        return {"status": "ok", "message": "", "time": time, "data": data}
    keep = time <= failed["t"]  # the row at the end of the failed step is not a result
    status = STATUS.get(failed["status"], "error")
    message = f"{failed['role']}: fmi2DoStep returned {status} at t = {failed['t']:.6f} s: {_fmu_messages(failed['slave'])}"
    return {"status": status, "message": message, "time": time[keep], "data": {n: v[keep] for n, v in data.items()}}
