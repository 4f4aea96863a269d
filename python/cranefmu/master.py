"""Co-simulation master for the crane FMU pairs, on fmpy.fmi2.FMU2Slave (``cranefmu.master``;
the old module name ``cranemaster`` still imports it).

Couples a mechanics FMU and a drive FMU by connecting variables of the same name
(output of one = input of the other), with Jacobi or Gauss-Seidel ordering and zero-order
hold of the exchanged values. Used by the demo, the tests and the coupling study.
"""

from __future__ import annotations

import os
import shutil
import sys
import weakref
from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from .paths import DIST, ROOT, fmu_path  # noqa: F401  (re-exported: cranemaster.fmu_path)


class Slave:
    """One FMU instance with name-based access.

    Use it as a context manager, ``with Slave(fmu_path("AugerLuffingDrive")) as d: ...``, or call
    ``free()``: either frees the FMU instance and deletes the folder the FMU was unpacked into
    (a temporary directory). A Slave that is garbage-collected (or left at interpreter exit)
    without either is freed the same way.
    """

    def __init__(self, path: str, instance_name: str | None = None, logger=None):
        self.path = path
        self.fmu = None
        self.md = read_model_description(path)
        self.unzipdir = extract(path)
        # the unpacked folder goes with the object, whatever happens to the instance
        self._rmtree = weakref.finalize(self, shutil.rmtree, self.unzipdir, ignore_errors=True)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        kwargs = {}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name or self.md.modelName,
            **kwargs,
        )
        self.messages: list[tuple[int, str]] = []
        self._closing = False  # free(): fmi2Terminate of a never-initialised instance is refused quietly

        def log(_env, _name, status, _cat, message):
            text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
            self.messages.append((status, text))
            if status >= 2 and not self._closing:  # discard, error, fatal: show them
                print(f"[{self.md.modelName}] {['OK', 'WARNING', 'DISCARD', 'ERROR', 'FATAL'][min(status, 4)]}: {text}")

        # fmpy's native proxy formats the "%s" + message varargs before calling back into Python.
        from ctypes import byref
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, calloc, free
        from fmpy.logging import addLoggerProxy
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(log)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        self._callbacks = cb
        self.fmu.instantiate(loggingOn=False, callbacks=cb)

    @property
    def inputs(self):
        return [v.name for v in self.md.modelVariables if v.causality == "input"]

    @property
    def outputs(self):
        return [v.name for v in self.md.modelVariables if v.causality == "output"]

    @property
    def calculated_parameters(self):
        return [v.name for v in self.md.modelVariables if v.causality == "calculatedParameter"]

    @property
    def parameters(self):
        return [v.name for v in self.md.modelVariables if v.causality == "parameter"]

    def set(self, **values):
        reals, bools, ints = {}, {}, {}
        for k, x in values.items():
            name = k.replace("__", ".")
            t = self.vars[name].type
            if t == "Boolean":
                bools[self.vr[name]] = bool(x)
            elif t == "Integer":
                ints[self.vr[name]] = int(x)
            else:
                reals[self.vr[name]] = float(x)
        if reals:
            self.fmu.setReal(list(reals), list(reals.values()))
        if bools:
            self.fmu.setBoolean(list(bools), list(bools.values()))
        if ints:
            self.fmu.setInteger(list(ints), list(ints.values()))

    def set_by_name(self, values: dict):
        self.set(**{k.replace(".", "__"): v for k, v in values.items()})

    def get(self, names):
        real = [n for n in names if self.vars[n].type == "Real"]
        out = dict(zip(real, self.fmu.getReal([self.vr[n] for n in real]))) if real else {}
        for n in names:
            if self.vars[n].type == "Boolean":
                out[n] = self.fmu.getBoolean([self.vr[n]])[0]
        return out

    def free(self):
        """fmi2Terminate (if the instance allows it), fmi2FreeInstance, unload the library and
        delete the unpacked folder. Safe to call more than once."""
        fmu, self.fmu = self.fmu, None
        if fmu is not None:
            self._closing = True
            try:
                fmu.terminate()
            except Exception:
                pass
            try:
                fmu.freeInstance()
            except Exception:
                pass
        self._rmtree()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.free()
        return False

    def __del__(self):
        try:
            self.free()
        except Exception:
            pass


@dataclass
class Result:
    time: np.ndarray
    data: dict = field(default_factory=dict)

    def __getitem__(self, k):
        return self.data[k]

    def to_csv(self, path, fmt="%.10g"):
        """Write time and every recorded variable as CSV; the header names each column with its
        SI unit, ``name [unit]`` (``time [s]``; ``[1]`` for dimensionless values and where the
        unit is not known)."""
        names = list(self.data)
        arr = np.column_stack([self.time] + [self.data[n] for n in names])
        units = getattr(self, "units", {}) or {}
        header = ["time [s]"] + [f"{n} [{units.get(n) or '1'}]" for n in names]
        d = os.path.dirname(os.fspath(path))
        if d:
            os.makedirs(d, exist_ok=True)
        np.savetxt(path, arr, delimiter=",", header=",".join(header), comments="", fmt=fmt)


# --------------------------------------------------------------------------------------------
# Progress bar (tqdm) for the masters
# --------------------------------------------------------------------------------------------

def progress_enabled(progress=None) -> bool:
    """Whether a master shows its progress bar: `progress` True/False decides; None (the
    default) means the environment variable CRANEFMU_PROGRESS (1/0) if set, else only when
    standard error is a terminal (not in pytest logs or pipes)."""
    if progress is not None:
        return bool(progress)
    env = os.environ.get("CRANEFMU_PROGRESS")
    if env is not None:
        return env.strip().lower() not in ("", "0", "false", "no", "off")
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class _Progress:
    """A tqdm bar over simulated time, updated when the master records a sample (at most a few
    times per second). With progress=None it appears only for runs that last longer than 2 s
    of wall time; progress=True shows it at once, False never."""

    def __init__(self, stop_time: float, progress=None, desc: str = "co-simulation"):
        self.bar = None
        self.done = 0.0
        if not progress_enabled(progress):
            return
        from tqdm import tqdm
        self.bar = tqdm(total=float(stop_time), desc=desc, unit="s sim", unit_scale=False,
                        delay=0.0 if progress else 2.0, mininterval=0.5, leave=True,
                        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated "
                                   "[{elapsed}<{remaining}]")

    def __call__(self, t: float):
        if self.bar is not None and t > self.done:
            self.bar.update(t - self.done)
            self.done = t

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


TLM_PORT_PREFIX = "tlm."  # src/components/tlm_interface.rs, PORT_PREFIX


def is_tlm_port(name: str) -> bool:
    """TLM wave ports are connected through a delay-line master (cosimulate_tlm), never by
    direct name matching; every name-matching wiring here leaves them out through this test."""
    return name.startswith(TLM_PORT_PREFIX)


def _matched(a: Slave, b: Slave, source: str, target: str):
    """(src, dst, name) for every name in `source` of one FMU that is in `target` of the other
    (attribute names of Slave, e.g. "outputs" and "inputs"); TLM ports are never matched."""
    return [(x, y, n) for x, y in ((a, b), (b, a)) for n in getattr(x, source)
            if n in getattr(y, target) and not is_tlm_port(n)]


def connections(a: Slave, b: Slave):
    """Name-matched connections: (src, dst, name) for outputs of one that are inputs of the other."""
    return _matched(a, b, "outputs", "inputs")


def initial_value_connections(a: Slave, b: Slave):
    """Calculated parameters of one FMU that are (fixed) parameters of the other, by name.

    Used for start values that one FMU computes and the other needs, e.g. the static holding
    force `cylinder.initial_force` of the seed-000 mechanics for the drive's initial pressures.
    """
    return _matched(a, b, "calculated_parameters", "parameters")


def cosimulate(mech: Slave, drive: Slave, stop_time: float, step: float, scheme: str = "gauss-seidel",
               mech_params: dict | None = None, drive_params: dict | None = None, drive_inputs: dict | None = None,
               record_every: float | None = None, stop_when=None, drive_input_fn=None, inputs_at=None,
               record_names=None, progress=None):
    """Run the pair from 0 to stop_time with communication step `step`.

    scheme:
      "jacobi"        both step on the values of the last communication point (zero-order hold);
      "gauss-seidel"  mechanics first; the drive then sees the new piston motion (held);
      "jacobi-extrapolated"  Jacobi, and each FMU also gets the partner's output derivatives
                      (fmi2GetRealOutputDerivatives -> fmi2SetRealInputDerivatives) and
                      extrapolates its inputs linearly over the step;
      "gauss-seidel-interpolated"  the mechanics extrapolates the force with its derivative, then
                      the drive gets v(t) with dv/dt = (v(t+h) - v(t))/h: exact linear
                      interpolation of the piston motion over the step.
      "iterative" / "iterative-implicit"  repeat the step with rollback until the interface
                      force converges (fixed point / linearly implicit correction with
                      directional derivatives): cosimulate_iterative (seed-003 pair);
      "tlm"           bilateral delay line (interface.mode = 1): cosimulate_tlm (seed-003 pair).
    drive_input_fn: optional t -> dict of drive inputs (e.g. a desired-angle profile), applied at
    t = 0 and before every drive step with the values at the start of the step
    (`inputs_at` is the same, e.g. the seed-002 speed command that drops to 0 at t = 10 s).
    record_names: optional collection of output names to record (default: all outputs).
    progress: True/False shows/hides a tqdm bar over simulated time; None (default): shown when
    standard error is a terminal and the run lasts longer than 2 s (see `progress_enabled`).
    Calculated parameters of one FMU that are parameters of the other (same name) are copied
    during initialisation mode, before the outputs are exchanged.
    """
    if drive_input_fn is None:
        drive_input_fn = inputs_at
    if scheme in ITERATIVE_SCHEMES or scheme == "tlm":
        kw = dict(mech_params=mech_params, drive_params=drive_params, drive_inputs=drive_inputs,
                  record_every=record_every, stop_when=stop_when, drive_input_fn=drive_input_fn,
                  record_names=record_names, progress=progress)
        if scheme == "tlm":
            return cosimulate_tlm(mech, drive, stop_time, step, **kw)
        return cosimulate_iterative(mech, drive, stop_time, step, implicit=(scheme == "iterative-implicit"), **kw)
    con = connections(mech, drive)
    m2d = [n for (s, d, n) in con if s is mech]
    d2m = [n for (s, d, n) in con if s is drive]

    def exchange():
        mech.set_by_name(drive.get(d2m))
        drive.set_by_name(mech.get(m2d))

    # Initial exchange: a few sweeps in initialisation (the drive force depends on the piston
    # velocity), one more after it.
    _start_pair(mech, drive, stop_time, step, mech_params, drive_params, drive_inputs, drive_input_fn, exchange)

    prog = _Progress(stop_time, progress, scheme)
    times, rows, record = _recorder(mech, drive, record_names, prog)
    n_steps = int(round(stop_time / step))
    every = max(1, int(round((record_every or step) / step)))
    record(0.0)
    t = 0.0
    # piston velocities the drive interpolates (seed 001 has two channels)
    vel_names = [n for n in ("cylinder.velocity", "front.velocity", "rear.velocity") if n in m2d]

    def set_derivs(dst, names, src):
        # first derivatives of the coupling outputs that have them
        names = [n for n in names if n in ("cylinder.force", "cylinder.velocity", "cylinder.position", "boom.angle",
                                           "front.force", "rear.force", "front.velocity", "rear.velocity")]
        if not names:
            return
        d = src.fmu.getRealOutputDerivatives([src.vr[n] for n in names], [1] * len(names))
        dst.fmu.setRealInputDerivatives([dst.vr[n] for n in names], [1] * len(names), list(d))

    for k in range(n_steps):
        if drive_input_fn is not None:
            drive.set_by_name(drive_input_fn(t))
        if scheme == "jacobi-extrapolated":
            um = drive.get(d2m)
            ud = mech.get(m2d)
            mech.set_by_name(um)
            set_derivs(mech, d2m, drive)
            drive.set_by_name(ud)
            set_derivs(drive, vel_names, mech)
            mech.fmu.doStep(t, step)
            drive.fmu.doStep(t, step)
        elif scheme == "gauss-seidel-interpolated":
            ud0 = mech.get(m2d)
            mech.set_by_name(drive.get(d2m))
            set_derivs(mech, d2m, drive)
            mech.fmu.doStep(t, step)
            ud1 = mech.get(m2d)
            drive.set_by_name(ud0)
            if vel_names:
                drive.fmu.setRealInputDerivatives([drive.vr[n] for n in vel_names], [1] * len(vel_names),
                                                  [(ud1[n] - ud0[n]) / step for n in vel_names])
            drive.fmu.doStep(t, step)
            # the drive's force output at t+h used the interpolated velocity at t+h
            drive.set_by_name(ud1)
        elif scheme == "jacobi":
            um = drive.get(d2m)
            ud = mech.get(m2d)
            mech.set_by_name(um)
            drive.set_by_name(ud)
            mech.fmu.doStep(t, step)
            drive.fmu.doStep(t, step)
        else:
            mech.set_by_name(drive.get(d2m))
            mech.fmu.doStep(t, step)
            drive.set_by_name(mech.get(m2d))
            drive.fmu.doStep(t, step)
        t = (k + 1) * step
        if (k + 1) % every == 0 or k == n_steps - 1:
            record(t)
        if stop_when is not None and stop_when(rows[-1]):
            break
    return _result(times, rows, progress=prog, units=_units(mech, drive))


def simulate_single(slave: Slave, stop_time: float, step: float, params: dict | None = None,
                    inputs: dict | None = None, record_every: float | None = None, progress=None):
    """Run one FMU alone (e.g. the seed-002 mechanics under kinematic forcing)."""
    slave.fmu.setupExperiment(startTime=0.0, stopTime=stop_time * (1 + 1e-9) + step)
    if params:
        slave.set_by_name(params)
    if inputs:
        slave.set_by_name(inputs)
    slave.fmu.enterInitializationMode()
    slave.fmu.exitInitializationMode()
    names = [n for n in slave.outputs if slave.vars[n].type == "Real"]
    n_steps = int(round(stop_time / step))
    every = max(1, int(round((record_every or step) / step)))
    times, rows = [0.0], [slave.get(names)]
    prog = _Progress(stop_time, progress, slave.md.modelName)
    t = 0.0
    for k in range(n_steps):
        slave.fmu.doStep(t, step)
        t = (k + 1) * step
        if (k + 1) % every == 0 or k == n_steps - 1:
            times.append(t)
            rows.append(slave.get(names))
            prog(t)
    prog.close()
    data = {n: np.array([r[n] for r in rows]) for n in rows[0]}
    res = Result(np.array(times), data)
    res.units = {n: _unit_of(slave.vars[n]) for n in names}
    return res


# --------------------------------------------------------------------------------------------
# N-FMU master: any number of FMUs (e.g. mechanics + drive + a third-party controller FMU)
# --------------------------------------------------------------------------------------------

def system_connections(slaves: dict):
    """Name-matched connections of a system of FMUs: [(src_name, dst_name, variable)].

    Every input of an FMU is connected to the output of the same name of another FMU. An input
    that no other FMU outputs stays unconnected (it keeps its start value or what the master
    sets); an input that two other FMUs output is an error (ambiguous). The TLM wave ports
    (`tlm.*`) are not matched: they belong to a delay-line master (`cosimulate_tlm`)."""
    con = []
    for dn, d in slaves.items():
        for n in d.inputs:
            if is_tlm_port(n):
                continue
            src = [sn for sn, s in slaves.items() if s is not d and n in s.outputs]
            if len(src) > 1:
                raise ValueError(f"input {dn}.{n} is an output of several FMUs: {src}")
            if src:
                con.append((src[0], dn, n))
    return con


def cosimulate_system(slaves: dict, stop_time: float, step: float, scheme: str = "gauss-seidel",
                      order=None, params: dict | None = None, inputs: dict | None = None,
                      input_fn=None, record_every: float | None = None, stop_when=None,
                      start: str = "exchange", progress=None):
    """Co-simulate a system of FMUs coupled by variable name (see `system_connections`).

    slaves: {instance name: Slave}; order: instance names in Gauss-Seidel order (default: the
    dict order), e.g. ["mechanics", "controller", "drive"]: each FMU gets its inputs from the
    newest outputs (of this sweep for FMUs earlier in the order) and then steps.
    scheme "jacobi": every FMU steps on the outputs of the last communication point.
    params / inputs: {instance: {variable: value}} set before initialisation.
    input_fn: t -> {variable: value} for unconnected inputs of any FMU that has them (e.g. a
    desired-angle profile), applied before every step with the value at the start of the step.
    start: "exchange" (default): calculated parameters are copied to same-named parameters of
    the other FMUs and the coupled outputs are exchanged (a few sweeps) in initialisation mode;
    "zero": nothing is exchanged and every connected input starts at 0 (the convention of
    fmpy.ssp.simulate_ssp's fixed-step Jacobi master, to compare with it exactly).
    progress: as in `cosimulate` (a tqdm bar over simulated time).
    Returns a Result whose data are keyed "instance.variable" (outputs of every FMU), and also
    by the bare variable name where only one FMU has that output.
    """
    names = list(order or slaves)
    if sorted(names) != sorted(slaves):
        raise ValueError(f"order {names} must list every FMU of {list(slaves)}")
    con = system_connections(slaves)
    into = {n: [(s, v) for (s, d, v) in con if d == n] for n in names}
    connected = {(d, v) for (_s, d, v) in con}

    def pull(dn):
        d = slaves[dn]
        vals = {}
        for sn, v in into[dn]:
            vals[v] = slaves[sn].get([v])[v]
        if vals:
            d.set_by_name(vals)

    def apply_inputs(t):
        if input_fn is None:
            return
        u = input_fn(t)
        for dn in names:
            mine = {k: x for k, x in u.items() if k in slaves[dn].inputs and (dn, k) not in connected}
            if mine:
                slaves[dn].set_by_name(mine)

    for n in names:
        s = slaves[n]
        s.fmu.setupExperiment(startTime=0.0, stopTime=stop_time * (1 + 1e-9) + step)
        if params and params.get(n):
            s.set_by_name(params[n])
        if inputs and inputs.get(n):
            s.set_by_name(inputs[n])
    apply_inputs(0.0)
    for n in names:
        slaves[n].fmu.enterInitializationMode()
    if start == "exchange":
        for an in names:
            for bn in names:
                a, b = slaves[an], slaves[bn]
                if a is b:
                    continue
                shared = [v for v in a.calculated_parameters if v in b.parameters]
                if shared:
                    b.set_by_name(a.get(shared))
        for _ in range(3):
            for n in names:
                pull(n)
    elif start != "zero":
        raise ValueError(f"unknown start {start!r}")
    for n in names:
        slaves[n].fmu.exitInitializationMode()
    if start == "exchange":
        for n in names:
            pull(n)
    else:
        for (sn, dn, v) in con:
            slaves[dn].set_by_name({v: 0.0})

    rec = {n: [v for v in slaves[n].outputs if slaves[n].vars[v].type == "Real"] for n in names}
    count = {}
    for n in names:
        for v in rec[n]:
            count[v] = count.get(v, 0) + 1
    n_steps = int(round(stop_time / step))
    every = max(1, int(round((record_every or step) / step)))
    times, rows = [], []
    prog = _Progress(stop_time, progress, scheme)

    def record(t):
        row = {}
        for n in names:
            for v, x in slaves[n].get(rec[n]).items():
                row[n + "." + v] = x
                if count[v] == 1:
                    row[v] = x
        times.append(t)
        rows.append(row)
        prog(t)

    record(0.0)
    t = 0.0
    for k in range(n_steps):
        apply_inputs(t)
        if start == "zero" and k == 0:
            # fmpy.ssp convention: the first step runs on the zero-initialised connectors
            for n in names:
                slaves[n].fmu.doStep(t, step)
        elif scheme == "jacobi":
            snap = {n: {v: slaves[sn].get([v])[v] for sn, v in into[n]} for n in names}
            for n in names:
                if snap[n]:
                    slaves[n].set_by_name(snap[n])
            for n in names:
                slaves[n].fmu.doStep(t, step)
        elif scheme == "gauss-seidel":
            for n in names:
                pull(n)
                slaves[n].fmu.doStep(t, step)
        else:
            raise ValueError(f"unknown scheme {scheme!r}")
        t = (k + 1) * step
        if (k + 1) % every == 0 or k == n_steps - 1:
            record(t)
        if stop_when is not None and stop_when(rows[-1]):
            break
    prog.close()
    data = {n: np.array([r[n] for r in rows]) for n in rows[0]}
    res = Result(np.array(times), data)
    res.connections = con
    res.units = {}
    for n in names:
        for v in rec[n]:
            res.units[n + "." + v] = res.units[v] = _unit_of(slaves[n].vars[v])
    return res


# --------------------------------------------------------------------------------------------
# Iterative master step with rollback, and the TLM (bilateral delay line) master (seed-003 pair)
# --------------------------------------------------------------------------------------------

ITERATIVE_SCHEMES = ("iterative", "iterative-implicit")


class _Rollback:
    """One reusable FMU state per slave: fmi2GetFMUstate into the same state (the FMU updates
    it in place), fmi2SetFMUstate to roll back, fmi2FreeFMUstate at the end."""

    def __init__(self, slave: Slave):
        from fmpy.fmi2 import fmi2FMUstate
        self.slave = slave
        self.state = fmi2FMUstate()

    def save(self):
        from ctypes import byref
        f = self.slave.fmu
        f.fmi2GetFMUstate(f.component, byref(self.state))

    def restore(self):
        self.slave.fmu.setFMUstate(self.state)

    def free(self):
        if self.state:
            self.slave.fmu.freeFMUstate(self.state)


def check_interface(mech: Slave, drive: Slave, tlm: bool = False):
    """Both FMUs of a pair must use the same coupling ports: interface.mode 0 (force/velocity)
    for the force/velocity masters, 1 (TLM waves) with equal tlm.impedance for the TLM master.
    A mismatch would make one FMU ignore the signal the other sends, silently; raise instead.
    Call in initialisation mode (FMI 2.0 allows no get before it). Pairs without the parameter (seeds 000, 001, 002) have force/velocity ports only."""
    have = [s for s in (mech, drive) if "interface.mode" in s.vars]
    if not have:
        if tlm:
            raise ValueError("the TLM master needs interface.mode = 1 ports; these FMUs have none")
        return
    if len(have) != 2:
        raise ValueError("only one FMU of the pair has interface.mode: they do not belong together")
    modes = [s.fmu.getInteger([s.vr["interface.mode"]])[0] for s in (mech, drive)]
    want = 1 if tlm else 0
    if modes != [want, want]:
        raise ValueError(f"interface.mode is {modes[0]} in the mechanics and {modes[1]} in the drive; "
                         f"this master ({'TLM' if tlm else 'force/velocity'}) needs {want} in both")
    if tlm:
        zc = [s.fmu.getReal([s.vr["tlm.impedance"]])[0] for s in (mech, drive)]
        if abs(zc[0] - zc[1]) > 1e-12 * max(abs(zc[0]), abs(zc[1])):
            raise ValueError(f"tlm.impedance differs: {zc[0]:g} N.s/m in the mechanics, {zc[1]:g} N.s/m in the "
                             f"drive; the two ends of one line need the same characteristic impedance")


def _start_pair(mech: Slave, drive: Slave, stop_time, step, mech_params, drive_params, drive_inputs,
                drive_input_fn, exchange, tlm: bool = False):
    """setupExperiment, parameters, check of the coupling ports (check_interface),
    initialisation with a few sweeps of `exchange` (a function that passes the coupled values
    both ways), exit initialisation, one more exchange."""
    for s, params in ((mech, mech_params), (drive, drive_params)):
        s.fmu.setupExperiment(startTime=0.0, stopTime=stop_time * (1 + 1e-9) + step)
        if params:
            s.set_by_name(params)
    if drive_inputs:
        drive.set_by_name(drive_inputs)
    if drive_input_fn is not None:
        drive.set_by_name(drive_input_fn(0.0))
    mech.fmu.enterInitializationMode()
    drive.fmu.enterInitializationMode()
    check_interface(mech, drive, tlm)
    for src, dst, n in initial_value_connections(mech, drive):
        dst.set_by_name(src.get([n]))
    for _ in range(3):
        exchange()
    mech.fmu.exitInitializationMode()
    drive.fmu.exitInitializationMode()
    exchange()


def _units(mech: Slave, drive: Slave) -> dict:
    """SI unit of every variable a pair master records (keys as in _recorder: a drive output
    whose name the mechanics also records is "drive.<name>")."""
    out = {n: _unit_of(v) for n, v in mech.vars.items()}
    for n, v in drive.vars.items():
        out.setdefault(n, _unit_of(v))
        out["drive." + n] = _unit_of(v)
    return out


def _unit_of(v) -> str:
    """The SI unit of an fmpy ModelVariable (its own unit, else its type's), "" if none."""
    u = getattr(v, "unit", None)
    if not u and getattr(v, "declaredType", None) is not None:
        u = getattr(v.declaredType, "unit", None)
    return u or ""


def _recorder(mech: Slave, drive: Slave, record_names=None, progress=None):
    rec_names_m = [n for n in mech.outputs if record_names is None or n in record_names]
    rec_names_d = [n for n in drive.outputs if drive.vars[n].type == "Real" and (record_names is None or n in record_names)]
    times, rows = [], []

    def record(t):
        row = mech.get(rec_names_m)
        row.update({("drive." + n if n in row else n): x for n, x in drive.get(rec_names_d).items()})
        times.append(t)
        rows.append(row)
        if progress is not None:
            progress(t)

    return times, rows, record


def _result(times, rows, progress=None, **extra):
    if progress is not None:
        progress.close()
    data = {n: np.array([r[n] for r in rows]) for n in rows[0]}
    res = Result(np.array(times), data)
    for k, v in extra.items():
        setattr(res, k, v)
    return res


def cosimulate_iterative(mech: Slave, drive: Slave, stop_time: float, step: float, implicit: bool = False,
                         tol: float = 1e-5, max_iter: int = 8, mech_params: dict | None = None,
                         drive_params: dict | None = None, drive_inputs: dict | None = None,
                         record_every: float | None = None, stop_when=None, drive_input_fn=None,
                         record_names=None, progress=None):
    """Iterative (repeat-until-converged) master step with rollback (fmi2GetFMUstate /
    fmi2SetFMUstate) for the seed-003 pair.

    Over each step both exchanged signals are linear in time: the mechanics gets the force ramp
    F_k -> F_k+1 (fmi2SetRealInputDerivatives), the drive the velocity ramp v_k -> v_k+1 (the
    piston position follows it exactly). The unknown is the force at the end of the step:
      guess F^0 = F_k + h*dF/dt (fmi2GetRealOutputDerivatives of the drive);
      sweep i: mechanics on the ramp to F^i -> v_k+1(F^i); drive on the ramp to that velocity
               -> F^(i+1) = Phi(F^i); residual r = F^(i+1) - F^i;
      |r| <= tol * max(|F|, 100 kN) -> accept; else roll both FMUs back to t_k and repeat with
               F^(i+1) (fixed point, `implicit=False`), or with the linearly implicit (Newton)
               correction F^i + r / (1 - dPhi/dF) (`implicit=True`).
    dPhi/dF = S_d * S_m from fmi2GetDirectionalDerivative at t_k:
      S_m = dv_k+1/dF_k+1 = h/2 * h_arm * d(boom.angular_acceleration)/d(cylinder.force)
            (the end value of a ramp moves its integral by h/2);
      S_d = dF_k+1/dv_k+1 = d(cylinder.force)/d(cylinder.velocity)  (direct friction term -r_f)
            + h/2 * d(cylinder.force_rate)/d(cylinder.velocity)     (minus the hydraulic stiffness).
    This free-boom estimate is only a seed: on the transport rest (and at the end stop) the
    boom's own stiffness and damping make the true dPhi/dF several times smaller, which no FMI
    2.0 derivative of the outputs can show (they are instantaneous; the rest acts through the
    states). So the slope is refined by secants between the sweeps of a step (quasi-Newton,
    Broyden in one dimension), and the last secant slope is carried to the next step.
    A step that is not converged after `max_iter` sweeps is accepted as it is (counted).
    The result has .iterations (sweeps per step), .unconverged (steps) and .slope (the last
    dPhi/dF used).
    """
    con = connections(mech, drive)
    m2d = [n for (s, d, n) in con if s is mech]
    d2m = [n for (s, d, n) in con if s is drive and n != "cylinder.force"]
    f_m, f_d = mech.vr["cylinder.force"], drive.vr["cylinder.force"]
    v_m, v_d = mech.vr["cylinder.velocity"], drive.vr["cylinder.velocity"]
    acc_m, arm_m = mech.vr["boom.angular_acceleration"], mech.vr["cylinder.lever_arm"]
    rate_d = drive.vr["cylinder.force_rate"]

    def exchange():
        mech.set_by_name(drive.get(["cylinder.force"] + d2m))
        drive.set_by_name(mech.get(m2d))

    _start_pair(mech, drive, stop_time, step, mech_params, drive_params, drive_inputs, drive_input_fn, exchange)
    prog = _Progress(stop_time, progress, "implicit" if implicit else "iterative")
    times, rows, record = _recorder(mech, drive, record_names, prog)
    record(0.0)
    rb_m, rb_d = _Rollback(mech), _Rollback(drive)
    n_steps = int(round(stop_time / step))
    every = max(1, int(round((record_every or step) / step)))
    iterations, unconverged = [], 0
    slope = None
    t = 0.0
    h = step
    try:
        for k in range(n_steps):
            if drive_input_fn is not None:
                drive.set_by_name(drive_input_fn(t))
            u0 = mech.get(m2d)            # piston motion and angle at t_k
            fk = drive.fmu.getReal([f_d])[0]
            vk = u0["cylinder.velocity"]
            dfdt = drive.fmu.getRealOutputDerivatives([f_d], [1])[0]
            guess = fk + h * dfdt
            if implicit and slope is None:
                s_m = 0.5 * h * mech.fmu.getReal([arm_m])[0] * mech.fmu.getDirectionalDerivative([acc_m], [f_m], [1.0])[0]
                dfv, drv = drive.fmu.getDirectionalDerivative([f_d, rate_d], [v_d], [1.0])
                s_d = dfv + 0.5 * h * drv
                slope = s_d * s_m
            prev = None
            rb_m.save()
            rb_d.save()
            # floor 100 kN: the drive's force is only as exact as its integrator (rtol 1e-6 of
            # the chamber pressures, i.e. about 0.03 N per Pa-scale tolerance on 0.025 m2)
            scale = max(abs(fk), 1e5)
            for it in range(1, max_iter + 1):
                if it > 1:
                    rb_m.restore()
                    rb_d.restore()
                mech.fmu.setReal([f_m], [fk])
                mech.fmu.setRealInputDerivatives([f_m], [1], [(guess - fk) / h])
                mech.fmu.doStep(t, h)
                v1 = mech.fmu.getReal([v_m])[0]
                drive.set_by_name(u0)
                drive.fmu.setRealInputDerivatives([v_d], [1], [(v1 - vk) / h])
                drive.fmu.doStep(t, h)
                f1 = drive.fmu.getReal([f_d])[0]
                r = f1 - guess
                if abs(r) <= tol * scale:
                    break
                if not implicit:
                    guess = f1
                    continue
                if prev is not None and abs(guess - prev[0]) > 10 * tol * scale:
                    # secant of Phi between the last two sweeps
                    slope = min(max((f1 - prev[1]) / (guess - prev[0]), -20.0), 0.5)
                prev = (guess, f1)
                guess = guess + r / (1.0 - slope)
            else:
                unconverged += 1
            iterations.append(it)
            # state at t_k+1: the drive's inputs at the end of the ramp (its force output used v_k+1)
            drive.set_by_name(mech.get(m2d))
            t = (k + 1) * h
            if (k + 1) % every == 0 or k == n_steps - 1:
                record(t)
            if stop_when is not None and stop_when(rows[-1]):
                break
    finally:
        rb_m.free()
        rb_d.free()
    return _result(times, rows, progress=prog, units=_units(mech, drive), iterations=np.array(iterations),
                   unconverged=unconverged, slope=slope)


def cosimulate_tlm(mech: Slave, drive: Slave, stop_time: float, step: float, impedance: float = 3e6,
                   mech_params: dict | None = None, drive_params: dict | None = None, drive_inputs: dict | None = None,
                   record_every: float | None = None, stop_when=None, drive_input_fn=None,
                   record_names=None, progress=None):
    """TLM (bilateral delay line) coupling of the seed-003 pair, Hopsan MechanicInterfaceTLM style
    (equations and signs: src/components/tlm_interface.rs).

    Both FMUs run with interface.mode = 1 and tlm.impedance = Zc; force and velocity are not
    exchanged (and ignored by the FMUs), only the waves a = F_d + Zc*v_d (drive -> mechanics)
    and b = F_m - Zc*v_m (mechanics -> drive), plus the piston position and boom angle (held).
    The line delay is one communication step, T = h: over [t_k, t_k+1] each FMU receives the
    partner's wave at t - h, i.e. the linear interpolation from its value at t_k-1 to t_k
    (input value + fmi2SetRealInputDerivatives). Both FMUs step in parallel (Jacobi), no
    iteration, no rollback: each one solves its side of the line (F = c + Zc*v) implicitly
    inside its own step.
    """
    mode = {"interface.mode": 1, "tlm.impedance": impedance}
    mech_params = {**(mech_params or {}), **mode}
    drive_params = {**(drive_params or {}), **mode}
    a_out, a_in = drive.vr["tlm.wave_to_mechanics"], mech.vr["tlm.wave_to_mechanics"]
    b_out, b_in = mech.vr["tlm.wave_to_drive"], drive.vr["tlm.wave_to_drive"]
    motion = [n for n in ("cylinder.position", "boom.angle") if n in mech.outputs and n in drive.inputs]

    def exchange():
        mech.fmu.setReal([a_in], drive.fmu.getReal([a_out]))
        drive.fmu.setReal([b_in], mech.fmu.getReal([b_out]))
        drive.set_by_name(mech.get(motion))

    _start_pair(mech, drive, stop_time, step, mech_params, drive_params, drive_inputs, drive_input_fn, exchange, tlm=True)
    prog = _Progress(stop_time, progress, "tlm")
    times, rows, record = _recorder(mech, drive, record_names, prog)
    record(0.0)
    n_steps = int(round(stop_time / step))
    every = max(1, int(round((record_every or step) / step)))
    h = step
    a_prev = drive.fmu.getReal([a_out])[0]
    b_prev = mech.fmu.getReal([b_out])[0]
    t = 0.0
    for k in range(n_steps):
        if drive_input_fn is not None:
            drive.set_by_name(drive_input_fn(t))
        a_k = drive.fmu.getReal([a_out])[0]
        b_k = mech.fmu.getReal([b_out])[0]
        drive.set_by_name(mech.get(motion))
        # delayed by T = h: value at t_k is the wave sent at t_k-1, ramping to the one of t_k
        mech.fmu.setReal([a_in], [a_prev])
        mech.fmu.setRealInputDerivatives([a_in], [1], [(a_k - a_prev) / h])
        drive.fmu.setReal([b_in], [b_prev])
        drive.fmu.setRealInputDerivatives([b_in], [1], [(b_k - b_prev) / h])
        mech.fmu.doStep(t, h)
        drive.fmu.doStep(t, h)
        # continue the inputs at their end values (the FMUs' outputs at t_k+1 used them)
        mech.fmu.setReal([a_in], [a_k])
        drive.fmu.setReal([b_in], [b_k])
        a_prev, b_prev = a_k, b_k
        t = (k + 1) * h
        if (k + 1) % every == 0 or k == n_steps - 1:
            record(t)
        if stop_when is not None and stop_when(rows[-1]):
            break
    return _result(times, rows, progress=prog, units=_units(mech, drive), impedance=impedance)
