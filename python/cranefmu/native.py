"""The native run path of the design studies (issue 14): ``NativeWorker`` drives one
``study_worker`` process (src/bin/study_worker.rs, the crate's native master on the ``fmi``
crate's import API), which unpacks and loads each FMU once and runs many cases, each on fresh
instances, in the call sequence of ``cranefmu.master.cosimulate``.

The case dict and the result dict are those of the fmpy path (``cranefmu.fmpy_path``, which
documents them); both paths give the same numbers (tests/python/test_run_paths.py).

Protocol with the worker: one JSON case per line on its stdin; per case one JSON header line
``{"id", "status", "message", "n", "names"}`` on its stdout, then ``n * (1 + len(names))``
little-endian float64 (time first, row-major).
"""

from __future__ import annotations

import json
import os
import subprocess

import numpy as np

from .paths import ROOT


def worker_path() -> str:
    """``$CRANEFMU_STUDY_WORKER``, else the checkout's ``target/release/study_worker``
    (``cargo build --release --bin study_worker``)."""
    return os.environ.get("CRANEFMU_STUDY_WORKER") or os.path.join(ROOT, "target", "release", "study_worker")


def _jsonable(x):
    if isinstance(x, np.generic):   # numpy scalars from samplers (SALib, pandas)
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"{type(x).__name__} is not a number, a boolean or a list")


def _failure(status: str, message: str) -> dict:
    return {"status": status, "message": message, "time": np.zeros(0), "data": {}}


class NativeWorker:
    """One ``study_worker`` process for a pair of FMUs. Context manager; ``run(case) -> dict``.

    Cases may name other FMU files (``mechanics_fmu`` / ``drive_fmu``); the worker loads each
    file once. If the process dies (it should not), the case fails with status "error" and the
    next ``run`` starts a new process."""

    def __init__(self, mechanics_fmu: str | None = None, drive_fmu: str | None = None, exe: str | None = None):
        self.exe = exe or worker_path()
        if not os.path.isfile(self.exe):
            raise FileNotFoundError(f"{self.exe} does not exist: build it with `cargo build --release --bin study_worker` "
                                    "or point $CRANEFMU_STUDY_WORKER at it")
        self.fmus = [os.path.abspath(p) for p in (mechanics_fmu, drive_fmu) if p]
        if len(self.fmus) == 1:
            raise ValueError("give both FMUs of the pair or none")
        self.proc: subprocess.Popen | None = None

    def _start(self):
        self.proc = subprocess.Popen([self.exe, *self.fmus], stdin=subprocess.PIPE, stdout=subprocess.PIPE)

    def _died(self) -> dict:
        code = self.proc.wait() if self.proc else None
        self.proc = None
        return _failure("error", f"study_worker exited (code {code}) while running the case")

    def run(self, case: dict) -> dict:
        try:
            line = json.dumps(case, default=_jsonable, allow_nan=False)
        except (TypeError, ValueError) as e:
            return _failure("error", f"case is not JSON: {e}")
        if self.proc is None or self.proc.poll() is not None:
            self._start()
        try:
            self.proc.stdin.write(line.encode() + b"\n")
            self.proc.stdin.flush()
            head = self.proc.stdout.readline()
            if not head:
                return self._died()
            h = json.loads(head)
            names = h["names"]
            shape = (h["n"], 1 + len(names))
            nbytes = shape[0] * shape[1] * 8
            raw = self.proc.stdout.read(nbytes) if nbytes else b""
        except (BrokenPipeError, OSError):
            return self._died()
        if len(raw) != nbytes:
            return self._died()
        rows = np.frombuffer(raw, dtype="<f8").reshape(shape)
        return {"status": h["status"], "message": h["message"], "time": rows[:, 0].copy(),
                "data": {n: rows[:, i + 1].copy() for i, n in enumerate(names)}}

    def close(self):
        if self.proc is not None:
            try:
                self.proc.stdin.close()
                self.proc.wait(timeout=10)
            except Exception:
                self.proc.kill()
                self.proc.wait()
            self.proc = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass
