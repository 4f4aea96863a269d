"""One batch of the fmpy call-sequence fuzzer, run as its own process by test_fuzz_fmpy.py (a
crash of the FMU kills this process, not pytest).

    python3 fuzz_fmpy_worker.py FMU FOREIGN_FMU SEED SEQUENCES

Drives one FMU through SEQUENCES random call sequences through fmpy's FMU2Slave wrappers (which
raise FMICallException for fmi2Discard and worse) and, for what the wrappers cannot express
(NULL arrays, huge nvr, non-UTF-8 strings, stale instances), through the same ctypes function
objects fmpy loaded. Every answer is checked against the FMI 2.0 co-simulation state machine:
an illegal call or an argument invalid on its face must give fmi2Error, never fmi2Fatal; an
fmi2Error of a live instance is logged with a readable message naming the function; fmi2OK reads
are finite and every output lies inside its declared min/max (the physical-range oracle), after
every completed step and after fmi2Discard too. Extra cases (issue 17): serialized states whose
fields were edited and whose checksum was recomputed (must be refused), steps below the time
resolution (start time 1e17, h = 1e-300: refused), directional derivatives with extreme seeds
(fmi2OK only with finite values), unknown log categories (fmi2Warning, the instance stays
usable). Finally a valid 20-step run on
a new instance is printed (as hex of the float bits) so that the caller can compare it with a
fresh process. Prints one JSON line: {"sequences", "calls", "errors", "steps_ok", "final"}.
"""

from __future__ import annotations

import ctypes as C
import json
import math
import random
import sys

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE, calloc, free)
from fmpy.logging import addLoggerProxy

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
INST, INIT, STEPC, STEPF, TERM, ERR = "instantiated", "init", "stepComplete", "stepFailed", "terminated", "error"

# FMI 2.0 section 4.2.4: states in which each function may be called.
ALLOWED = {
    "setup": {INST}, "enter": {INST}, "exit": {INIT}, "terminate": {STEPC, STEPF},
    "reset": {INST, INIT, STEPC, STEPF, TERM, ERR}, "get": {INIT, STEPC, STEPF, TERM, ERR},
    "set": {INST, INIT, STEPC}, "state": {INST, INIT, STEPC, STEPF, TERM, ERR}, "step": {STEPC},
    "cancel": set(), "status": {STEPC, STEPF, TERM},
}
SPECIAL = [0.0, -0.0, 1.0, -1.0, math.nan, math.inf, -math.inf, 1e300, -1e300, 5e-324, 1e6, -2.0, 1.5, 1e-300]


def fnv128(data: bytes) -> bytes:
    """The FMU-state checksum (FNV-1a, 128 bit), to forge an edited state."""
    h, prime, mask = 0x6C62272E07BB014262B821756295C58D, 0x0000000001000000000000000000013B, (1 << 128) - 1
    for b in data:
        h = ((h ^ b) * prime) & mask
    return h.to_bytes(16, "little")


def edit_state(data: bytes, md, rng) -> tuple[bytes, str]:
    """Set one field of a serialized state (layout of Instance::serialize) to a value that a set
    would refuse, recompute the checksum."""
    import struct
    b = bytearray(data)
    guid_len = struct.unpack_from("<I", b, 8)[0]
    mode = 12 + guid_len
    time = mode + 2
    n = struct.unpack_from("<I", b, time + 33)[0]
    reals = time + 37
    ints = reals + 8 * n
    cands = [v for v in md.modelVariables if v.causality in ("parameter", "input")
             and (v.type == "Real" or (v.type == "Integer" and v.max is not None))]
    r = rng.randrange(6)
    if r == 0:
        b[mode] = 6
        what = "mode = Fatal"
    elif r == 1:
        x = rng.choice([math.nan, -1e300, 1e300])
        struct.pack_into("<d", b, time, x)
        what = f"time = {x}"
    else:
        v = rng.choice(cands)
        if v.type == "Integer":
            x = int(v.max) + 1 + rng.randrange(100)
            struct.pack_into("<i", b, ints + 4 * v.valueReference, x)
        else:
            lo = float(v.min) if v.min is not None else None
            hi = float(v.max) if v.max is not None else None
            x = rng.choice([math.nan] + ([(-1e4 if lo > 0 else lo - 1 - abs(lo))] if lo is not None else [])
                           + ([hi + 1 + abs(hi)] if hi is not None else []))
            struct.pack_into("<d", b, reals + 8 * v.valueReference, x)
        what = f"{v.name} = {x}"
    body = bytes(b[:-16])
    return body + fnv128(body), what


class Failure(Exception):
    pass


class Fuzzer:
    def __init__(self, path, foreign_path, seed):
        self.rng = random.Random(seed)
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzip,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="fuzz")
        self.vars = list(self.md.modelVariables)
        self.reals = [v for v in self.vars if v.type == "Real"]
        self.outputs = [v.valueReference for v in self.vars if v.type == "Real" and v.causality == "output"]
        self.inputs = [v.valueReference for v in self.vars if v.type == "Real" and v.causality == "input"]
        self.by_vr = {v.valueReference: v for v in self.reals}
        self.log: list[tuple[int, str]] = []

        def logger(_env, _name, status, _cat, message):
            self.log.append((status, (message or b"").decode("utf-8", "replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(C.byref(cb))
        self.cb = cb
        self.raw = self.fmu._functions  # the ctypes functions fmpy loaded (argtypes set)
        self.calls = self.errors = self.steps_ok = self.sequences = 0
        self.foreign = self.initial_state_bytes(foreign_path)
        self.trace: list[str] = []

    # ------------------------------------------------------------------ helpers
    def initial_state_bytes(self, path):
        md = read_model_description(path)
        f = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="foreign")
        f.instantiate(callbacks=self.cb)
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        st = f.getFMUstate()
        data = bytes(f.serializeFMUstate(st))
        f.freeFMUstate(st)
        f.fmi2FreeInstance(f.component)
        return data

    def new_instance(self):
        self.fmu.instantiate(callbacks=self.cb)
        self.c = self.fmu.component
        self.s = INST
        self.t = 0.0
        self.stop = None
        self.states = []  # (state, s, t, stop)
        self.blobs = []

    def call(self, name, kind, fn, must_error=False, live=True):
        """Run fn (an fmpy wrapper or raw call), return its status and check it."""
        n0 = len(self.log)
        try:
            r = fn()
            status = r if isinstance(r, int) else OK
        except FMICallException as e:
            status = e.status
        self.calls += 1
        self.trace.append(f"{name} -> {status} in {self.s if live else 'dead'} t={self.t}")
        if status == FATAL or status not in (OK, WARNING, DISCARD, ERROR):
            raise Failure(f"{name} answered {status}")
        if not live:
            if status != ERROR:
                raise Failure(f"{name} on a freed/null instance answered {status}")
            self.errors += 1
            return status
        if self.s not in ALLOWED[kind] and status != ERROR:
            raise Failure(f"{name} is illegal in state {self.s} but answered {status}")
        if must_error and status != ERROR:
            raise Failure(f"{name} with an invalid argument answered {status}")
        if status == DISCARD and kind not in ("step", "status"):
            raise Failure(f"{name} answered fmi2Discard")
        if status in (WARNING, ERROR) or (status == DISCARD and kind == "step"):
            msgs = [m for (s, m) in self.log[n0:] if s == status]
            if not msgs or not msgs[0].startswith("fmi2") or len(msgs[0]) < 12 or "\ufffd" in msgs[0]:
                raise Failure(f"{name} answered {status} without a readable logged message: {self.log[n0:]}")
        if status == ERROR:
            self.errors += 1
            self.s = ERR
        return status

    def oracle(self, vrs, y, context):
        """fmi2OK values: finite, and every output inside its declared physical range."""
        for vr, x in zip(vrs, y):
            v = self.by_vr.get(vr)
            if not math.isfinite(x):
                raise Failure(f"{context}: fmi2GetReal fmi2OK with {v.name if v else vr} = {x}")
            if v is not None and v.causality == "output":
                lo = float(v.min) if v.min is not None else -math.inf
                hi = float(v.max) if v.max is not None else math.inf
                if not lo <= x <= hi:
                    raise Failure(f"{context}: fmi2GetReal fmi2OK with {v.name} = {x} outside [{lo}, {hi}]")

    def check_outputs(self, context="after a completed step", may_refuse=False):
        """Read all outputs through the raw function (fmpy's wrapper hides fmi2Warning)."""
        n = len(self.outputs)
        vr, y = (C.c_uint * n)(*self.outputs), (C.c_double * n)()
        st = self.call("fmi2GetReal", "get", lambda: self.raw["fmi2GetReal"](self.c, vr, n, y))
        if st == OK:
            self.oracle(self.outputs, list(y), context)
        elif st != WARNING and not (may_refuse and st == ERROR):
            raise Failure(f"{context}: fmi2GetReal of all outputs answered {st}")

    def value(self, v):
        r = self.rng.random()
        if r < 0.15:
            return self.rng.choice(SPECIAL)
        start = float(v.start) if v is not None and v.start is not None else 1.0
        if r < 0.6:
            return start * self.rng.choice([1.0, 0.5, 2.0, 0.9, 1.1, 1e-3, 0.0, -1.0])
        lo = float(v.min) if v is not None and v.min is not None else -2 * max(abs(start), 1.0)
        hi = float(v.max) if v is not None and v.max is not None else 2 * max(abs(start), 1.0)
        return lo + (hi - lo) * (1.2 * self.rng.random() - 0.1)

    def verdict(self, v, x):
        """"refuse" = must be fmi2Error, "accept" = in range, "?" = the XML cannot tell (an exclusive
        minimum of 0, or an input outside its range: saturated with a warning or refused)."""
        if not math.isfinite(x):
            return "refuse"
        lo = float(v.min) if v.min is not None else -math.inf
        hi = float(v.max) if v.max is not None else math.inf
        if lo < x <= hi or (x == lo and lo != 0.0):
            return "accept"
        if x == lo or v.causality == "input":
            return "?"
        return "refuse"

    def settable(self, v):
        if v.causality == "input":
            return True
        if v.causality == "parameter":
            return v.variability == "tunable" or self.s in (INST, INIT)
        return False

    # ------------------------------------------------------------------ one random call
    def op(self):
        r = self.rng.random()
        f, raw, c = self.fmu, self.raw, self.c
        if r < 0.5:  # progress
            if self.s == INST:
                if self.call("fmi2EnterInitializationMode", "enter", f.enterInitializationMode) == OK:
                    self.s = INIT
            elif self.s == INIT:
                if self.call("fmi2ExitInitializationMode", "exit", f.exitInitializationMode) == OK:
                    self.s = STEPC
                    self.check_outputs()
            elif self.s == STEPC:
                self.step(self.t, 1e-3)
            else:
                if self.call("fmi2Reset", "reset", f.reset) == OK:
                    self.s, self.t, self.stop = INST, 0.0, None
            return
        k = self.rng.randrange(18)
        if k == 0:
            start = self.rng.choice([0.0, 0.0, 1.0, math.nan, -5.0, 1e17])
            stop = self.rng.choice([None, 10.0, start - 1.0, math.inf])
            tol = self.rng.choice([None, 1e-6, 0.0, -1.0, math.nan])
            bad = not math.isfinite(start) or (stop is not None and not (math.isfinite(stop) and stop >= start)) \
                or (tol is not None and not (math.isfinite(tol) and tol > 0))
            if self.call("fmi2SetupExperiment", "setup", lambda: f.setupExperiment(tol, start, stop), bad) == OK:
                self.t, self.stop = start, stop
        elif k == 1:
            h = self.rng.choice([1e-3, 1e-3, 2e-3, 0.0, -1e-3, math.nan, math.inf, 1e-2, 1e-300])
            t = self.rng.choice([self.t, self.t, self.t, self.t + 0.5, math.nan, self.t - 1e-3])
            self.step(t, h)
        elif k == 2:
            if self.call("fmi2Terminate", "terminate", f.terminate) == OK:
                self.s = TERM
        elif k == 3:  # set a real through fmpy
            v = self.rng.choice(self.reals) if self.rng.random() < 0.3 else self.rng.choice(
                [v for v in self.reals if v.causality in ("input", "parameter")] or self.reals)
            x = self.value(v)
            verdict = self.verdict(v, x)
            bad = verdict == "refuse" or not self.settable(v)
            vr, val = (C.c_uint * 1)(v.valueReference), (C.c_double * 1)(x)
            st = self.call("fmi2SetReal", "set", lambda: raw["fmi2SetReal"](c, vr, 1, val), bad)
            if st == WARNING and verdict != "?":
                raise Failure(f"{v.name} = {x} answered fmi2Warning")
        elif k == 4:  # unknown / wrong-type value references through fmpy
            vr = self.rng.choice([len(self.vars) + 3, 2**32 - 1])
            self.call("fmi2GetReal", "get", lambda: f.getReal([vr]), True)
        elif k == 5:  # raw: NULL arrays and huge nvr
            n = self.rng.choice([1, 3, 1 << 40, 2**64 - 1])
            vr = (C.c_uint * 3)(0, 1, 2)
            val = (C.c_double * 3)()
            args = self.rng.choice([(None, val), (vr, None), (vr, val) if n > 3 else (None, None)])
            which = self.rng.choice(["fmi2GetReal", "fmi2SetReal"])
            self.call(which, "get" if which == "fmi2GetReal" else "set", lambda: raw[which](c, args[0], n, args[1]), True)
        elif k == 6:  # raw: non-UTF-8 / NULL strings
            vr = (C.c_uint * 1)(self.rng.randrange(len(self.vars)))
            val = (C.c_char_p * 1)(self.rng.choice([b"\xff\xfe\xfd", None]))
            self.call("fmi2SetString", "set", lambda: raw["fmi2SetString"](c, vr, 1, val), True)
        elif k == 7:
            vr = [v.valueReference for v in self.vars if v.type == "Real"]
            y = []
            out = (C.c_double * len(vr))()
            st = self.call("fmi2GetReal", "get", lambda: raw["fmi2GetReal"](c, (C.c_uint * len(vr))(*vr), len(vr), out))
            if st == OK:
                self.oracle(vr, list(out), "random get")
        elif k == 8:
            box = []
            if self.call("fmi2GetFMUstate", "state", lambda: box.append(f.getFMUstate())) == OK:
                self.states.append((box[0], self.s, self.t, self.stop))
        elif k == 9 and self.states:
            st, s, t, stop = self.rng.choice(self.states)
            if self.call("fmi2SetFMUstate", "state", lambda: f.setFMUstate(st)) == OK:
                self.s, self.t, self.stop = s, t, stop
        elif k == 10 and self.states:
            st, s, t, stop = self.rng.choice(self.states)
            box = []
            if self.call("fmi2SerializeFMUstate", "state", lambda: box.append(bytes(f.serializeFMUstate(st)))) == OK:
                self.blobs.append((box[0], s, t, stop))
        elif k == 11:
            choice = self.rng.randrange(4) if self.blobs else 3
            if choice == 0:
                data, s, t, stop = self.rng.choice(self.blobs)
                box = []
                if self.call("fmi2DeSerializeFMUstate", "state", lambda: box.append(f.deSerializeFMUstate(data))) == OK:
                    self.states.append((box[0], s, t, stop))
                return
            if choice == 1:
                data = self.rng.choice(self.blobs)[0]
                data = data[: self.rng.randrange(len(data))]
            elif choice == 2:
                data = bytearray(self.rng.choice(self.blobs)[0])
                data[self.rng.randrange(len(data))] ^= 1 << self.rng.randrange(8)
                data = bytes(data)
            else:
                data = self.foreign
            self.call("fmi2DeSerializeFMUstate", "state", lambda: f.deSerializeFMUstate(data), True)
        elif k == 12:
            self.call("fmi2CancelStep", "cancel", f.cancelStep, True)
        elif k == 13:  # a freed instance: fmi2FreeInstance without unloading the library, then calls on it
            raw["fmi2FreeInstance"](c)
            self.calls += 1
            self.call("fmi2DoStep", "step", lambda: raw["fmi2DoStep"](c, 0.0, 1e-3, 1), True, live=False)
            self.call("fmi2GetReal", "get", lambda: raw["fmi2GetReal"](c, (C.c_uint * 1)(0), 1, (C.c_double * 1)()), True, live=False)
            self.new_instance()
        elif k == 14:
            if self.call("fmi2Reset", "reset", f.reset) == OK:
                self.s, self.t, self.stop = INST, 0.0, None
        elif k == 15:
            # raw, so that fmi2Warning is seen: an unknown category is ignored with a warning
            cats = self.rng.choice([[], ["logAll"], ["noSuchCategory"], ["logEvents", "logDynamicStateSelection"]])
            arr = (C.c_char_p * max(1, len(cats)))(*[x.encode() for x in cats])
            unknown = any(x not in ("logAll", "logEvents") for x in cats)
            s0 = self.s
            st = self.call("fmi2SetDebugLogging", "state", lambda: raw["fmi2SetDebugLogging"](c, int(self.rng.random() < 0.5), len(cats), arr))
            if s0 != ERR and st != (WARNING if unknown else OK):
                raise Failure(f"fmi2SetDebugLogging {cats} answered {st}")
        elif k == 16:
            # directional derivatives with extreme seeds: fmi2OK only with finite values
            if not self.inputs or not self.outputs:
                return
            known = self.rng.choice(self.inputs)
            seed = self.rng.choice([1e300, -1e300, 1.7976931348623157e308, 5e-324, 1e-300, 1.0])
            box = []
            provides = bool(self.md.coSimulation.providesDirectionalDerivative)
            st = self.call("fmi2GetDirectionalDerivative", "get",
                           lambda: box.extend(f.getDirectionalDerivative(self.outputs, [known], [seed])),
                           not provides)
            if st == OK and not all(math.isfinite(x) for x in box):
                raise Failure(f"directional derivative with seed {seed} answered fmi2OK with {box}")
        elif self.blobs:
            # an edited state with a recomputed checksum must be refused
            data, what = edit_state(self.rng.choice(self.blobs)[0], self.md, self.rng)
            self.trace.append(f"edited state: {what}")
            self.call("fmi2DeSerializeFMUstate", "state", lambda: f.deSerializeFMUstate(data), True)

    def step(self, t, h):
        bad = not (math.isfinite(h) and h > 0) or not math.isfinite(t) or abs(t - self.t) > 1e-6 * max(1.0, abs(self.t)) \
            or (self.stop is not None and self.t + h > self.stop + 1e-6) \
            or (math.isfinite(h) and h > 0 and self.t + h == self.t)  # below the time resolution
        s0, t0 = self.s, self.t
        st = self.call("fmi2DoStep", "step", lambda: self.fmu.doStep(t, h), bad)
        if s0 == STEPC and st in (OK, WARNING):
            self.t = t0 + h
            self.steps_ok += 1
            self.check_outputs()
        elif s0 == STEPC and st == DISCARD:
            self.s = STEPF
            lst = self.fmu.getRealStatus(2)
            if not (t0 <= lst <= t0 + h):
                raise Failure(f"fmi2LastSuccessfulTime {lst} outside the step {t0} + {h}")
            self.t = lst
            # GetReal after Discard: never fmi2OK with a non-finite or out-of-range value
            self.check_outputs("after fmi2Discard", may_refuse=True)

    def sequence(self, max_calls):
        self.new_instance()
        self.sequences += 1
        for _ in range(self.rng.randrange(1, max_calls)):
            self.op()
        self.raw["fmi2FreeInstance"](self.c)  # frees its FMU states too
        self.calls += 1

    def valid_run(self):
        self.new_instance()
        f = self.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        for i in range(20):
            f.doStep(i * 1e-3, 1e-3)
        y = f.getReal(self.outputs)
        self.raw["fmi2FreeInstance"](self.c)
        return [float(x).hex() for x in y]


def main():
    path, foreign, seed, n = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    fz = Fuzzer(path, foreign, seed)
    try:
        for _ in range(n):
            fz.trace.clear()
            fz.sequence(60)
    except Failure as e:
        print("FAILURE:", e, "\n  " + "\n  ".join(fz.trace[-30:]), file=sys.stderr)
        sys.exit(1)
    final = fz.valid_run()
    print(json.dumps({"sequences": fz.sequences, "calls": fz.calls, "errors": fz.errors, "steps_ok": fz.steps_ok,
                      "final": final}))


if __name__ == "__main__":
    main()
