"""Minimal FMI 2.0 co-simulation host on ctypes, for protocol tests that need what fmpy hides:
NULL pointers, wrong GUIDs, the raw status codes and every logged (status, category, message).

The logger is declared non-variadic, CFUNCTYPE(None, env, instanceName, status, category,
format, arg): the FMUs always call it with the format "%s" and the message as its one argument
(on x86-64 SysV a variadic call with 6 integer-class arguments is ABI-compatible with this)."""

from __future__ import annotations

import ctypes as C
import math
import os
import pathlib
from dataclasses import dataclass, field

from fmpy import extract, read_model_description

fmi2Component = C.c_void_p
fmi2Status = C.c_int
fmi2ModelExchange, fmi2CoSimulation = 0, 1

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)
ALLOCATE = C.CFUNCTYPE(C.c_void_p, C.c_size_t, C.c_size_t)
FREE = C.CFUNCTYPE(None, C.c_void_p)
STEP_FINISHED = C.CFUNCTYPE(None, C.c_void_p, C.c_int)


class CallbackFunctions(C.Structure):
    _fields_ = [
        ("logger", LOGGER),
        ("allocateMemory", ALLOCATE),
        ("freeMemory", FREE),
        ("stepFinished", STEP_FINISHED),
        ("componentEnvironment", C.c_void_p),
    ]


VR = C.c_uint
P_VR = C.POINTER(VR)
P_REAL = C.POINTER(C.c_double)
P_INT = C.POINTER(C.c_int)
P_STATE = C.POINTER(C.c_void_p)

PROTOTYPES = {
    "fmi2GetVersion": (C.c_char_p, []),
    "fmi2GetTypesPlatform": (C.c_char_p, []),
    "fmi2Instantiate": (fmi2Component, [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.POINTER(CallbackFunctions), C.c_int, C.c_int]),
    "fmi2FreeInstance": (None, [fmi2Component]),
    "fmi2SetDebugLogging": (fmi2Status, [fmi2Component, C.c_int, C.c_size_t, C.POINTER(C.c_char_p)]),
    "fmi2SetupExperiment": (fmi2Status, [fmi2Component, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]),
    "fmi2EnterInitializationMode": (fmi2Status, [fmi2Component]),
    "fmi2ExitInitializationMode": (fmi2Status, [fmi2Component]),
    "fmi2Terminate": (fmi2Status, [fmi2Component]),
    "fmi2Reset": (fmi2Status, [fmi2Component]),
    "fmi2GetReal": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_REAL]),
    "fmi2SetReal": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_REAL]),
    "fmi2GetInteger": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_INT]),
    "fmi2SetInteger": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_INT]),
    "fmi2GetBoolean": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_INT]),
    "fmi2SetBoolean": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_INT]),
    "fmi2GetFMUstate": (fmi2Status, [fmi2Component, P_STATE]),
    "fmi2SetFMUstate": (fmi2Status, [fmi2Component, C.c_void_p]),
    "fmi2FreeFMUstate": (fmi2Status, [fmi2Component, P_STATE]),
    "fmi2SerializedFMUstateSize": (fmi2Status, [fmi2Component, C.c_void_p, C.POINTER(C.c_size_t)]),
    "fmi2SerializeFMUstate": (fmi2Status, [fmi2Component, C.c_void_p, C.c_char_p, C.c_size_t]),
    "fmi2DeSerializeFMUstate": (fmi2Status, [fmi2Component, C.c_char_p, C.c_size_t, P_STATE]),
    "fmi2GetDirectionalDerivative": (fmi2Status, [fmi2Component, P_VR, C.c_size_t, P_VR, C.c_size_t, P_REAL, P_REAL]),
    "fmi2DoStep": (fmi2Status, [fmi2Component, C.c_double, C.c_double, C.c_int]),
    "fmi2CancelStep": (fmi2Status, [fmi2Component]),
    "fmi2GetStatus": (fmi2Status, [fmi2Component, C.c_int, P_INT]),
    "fmi2GetRealStatus": (fmi2Status, [fmi2Component, C.c_int, P_REAL]),
    "fmi2GetBooleanStatus": (fmi2Status, [fmi2Component, C.c_int, P_INT]),
}

# Callback objects must outlive every instance that holds their function pointer: never freed.
_KEEP_ALIVE: list = []


class Library:
    """The shared library of one FMU, loaded from its own unzip directory."""

    def __init__(self, fmu_path):
        self.md = read_model_description(str(fmu_path))
        self.guid = self.md.guid
        self.identifier = self.md.coSimulation.modelIdentifier
        self.unzipdir = extract(str(fmu_path))
        self.so = os.path.join(self.unzipdir, "binaries", "linux64", self.identifier + ".so")
        self.dll = C.CDLL(self.so)
        for name, (res, args) in PROTOTYPES.items():
            f = getattr(self.dll, name)
            f.restype = res
            f.argtypes = args
        self.resources = pathlib.Path(self.unzipdir, "resources").as_uri().encode()
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}

    def __getattr__(self, name):
        if name.startswith("fmi2"):
            return getattr(self.dll, name)
        raise AttributeError(name)


@dataclass
class LogRecord:
    instance: bytes
    status: int
    category: str
    fmt: bytes
    message: str


@dataclass
class Recorder:
    records: list = field(default_factory=list)

    def messages(self, min_status: int = 0) -> list[str]:
        return [r.message for r in self.records if r.status >= min_status]

    def text(self) -> str:
        return "\n".join(r.message for r in self.records)

    def clear(self):
        self.records.clear()


def make_callbacks(rec: Recorder, with_logger: bool = True) -> CallbackFunctions:
    def log(_env, instance, status, category, fmt, arg):
        rec.records.append(LogRecord(instance or b"", status, (category or b"").decode("utf-8", "replace"), fmt or b"",
                                     (arg or b"").decode("utf-8", "replace")))

    cb = CallbackFunctions()
    if with_logger:
        f = LOGGER(log)
        cb.logger = f
        _KEEP_ALIVE.append(f)
    _KEEP_ALIVE.append(cb)
    return cb


class Instance:
    """One fmi2Component with status-returning wrappers (no exceptions: tests check codes)."""

    def __init__(self, lib: Library, name: bytes = b"instance", guid: bytes | None = None,
                 fmu_type: int = fmi2CoSimulation, with_logger: bool = True, logging_on: bool = False):
        self.lib = lib
        self.log = Recorder()
        self.callbacks = make_callbacks(self.log, with_logger)
        g = lib.guid.encode() if guid is None else guid
        self.c = lib.fmi2Instantiate(name, fmu_type, g, lib.resources, C.byref(self.callbacks), 0, int(logging_on))

    @property
    def ok(self) -> bool:
        return self.c is not None

    # life cycle
    def setup(self, start=0.0, stop=None):
        return self.lib.fmi2SetupExperiment(self.c, 0, 0.0, start, int(stop is not None), 0.0 if stop is None else stop)

    def enter(self):
        return self.lib.fmi2EnterInitializationMode(self.c)

    def exit(self):
        return self.lib.fmi2ExitInitializationMode(self.c)

    def init(self, start=0.0, stop=None, params: dict | None = None):
        s = [self.setup(start, stop)]
        if params:
            s.append(self.set_real(params))
        s += [self.enter(), self.exit()]
        return max(s)

    def step(self, t, h):
        return self.lib.fmi2DoStep(self.c, t, h, 1)

    def reset(self):
        return self.lib.fmi2Reset(self.c)

    def terminate(self):
        return self.lib.fmi2Terminate(self.c)

    def free(self):
        if self.c is not None:
            self.lib.fmi2FreeInstance(self.c)
            self.c = None

    # values
    def _vrs(self, names):
        return [self.lib.vr[n] if isinstance(n, str) else int(n) for n in names]

    def set_real(self, values: dict):
        vrs = self._vrs(values)
        return self.lib.fmi2SetReal(self.c, (VR * len(vrs))(*vrs), len(vrs), (C.c_double * len(vrs))(*[float(x) for x in values.values()]))

    def get_real(self, names):
        vrs = self._vrs(names)
        out = (C.c_double * len(vrs))()
        s = self.lib.fmi2GetReal(self.c, (VR * len(vrs))(*vrs), len(vrs), out)
        return s, list(out)

    def get_bool(self, names):
        vrs = self._vrs(names)
        out = (C.c_int * len(vrs))()
        s = self.lib.fmi2GetBoolean(self.c, (VR * len(vrs))(*vrs), len(vrs), out)
        return s, [bool(x) for x in out]

    # FMU state
    def get_state(self):
        st = C.c_void_p()
        s = self.lib.fmi2GetFMUstate(self.c, C.byref(st))
        return s, st

    def serialize(self, st) -> tuple[int, bytes]:
        n = C.c_size_t()
        s = self.lib.fmi2SerializedFMUstateSize(self.c, st, C.byref(n))
        if s != 0:
            return s, b""
        buf = C.create_string_buffer(n.value)
        s = self.lib.fmi2SerializeFMUstate(self.c, st, buf, n.value)
        return s, buf.raw

    def deserialize(self, data: bytes):
        st = C.c_void_p()
        buf = C.create_string_buffer(data, len(data))
        s = self.lib.fmi2DeSerializeFMUstate(self.c, buf, len(data), C.byref(st))
        return s, st

    def set_state(self, st):
        return self.lib.fmi2SetFMUstate(self.c, st)

    def free_state(self, st):
        return self.lib.fmi2FreeFMUstate(self.c, C.byref(st))

