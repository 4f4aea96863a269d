"""Running our FMUs in libcosim (the Open Simulation Platform's co-simulation engine, C++, with its
own FMI importer, FMI Library) through libcosimpy. libcosim's fixed-step algorithm steps every
FMU from the values of the last communication point (Jacobi)."""

from __future__ import annotations

import os

import numpy as np
import pytest

import cranemaster


def under_ci() -> bool:
    """CI=true (GitHub Actions, GitLab CI and most others set it)."""
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def import_libcosim():
    """The libcosimpy modules. Without them: pytest.skip with the reason (printed in the summary
    with -rs) on a developer machine, but a failure under CI=true, where a missing third-party tool
    must not leave the run green."""
    try:
        from libcosimpy.CosimEnums import CosimVariableType
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except Exception as e:  # ImportError, or its bundled libcosimc failing to load on this platform
        msg = f"libcosimpy (libcosim co-simulation engine) cannot be imported here: {type(e).__name__}: {e}"
        if under_ci():
            pytest.fail(msg + " (CI=true: a missing third-party tool fails the run; scripts/setup.sh installs it)")
        print("SKIP: " + msg)
        pytest.skip(msg)
    log_output_level(CosimLogLevel.ERROR)
    return dict(CosimVariableType=CosimVariableType, CosimExecution=CosimExecution, CosimObserver=CosimObserver,
                CosimLocalSlave=CosimLocalSlave)


NS = 1_000_000_000


def ns(t: float) -> int:
    return int(round(t * NS))


class LibcosimRun:
    """An execution with name-matched connections, time-series observers on chosen variables."""

    def __init__(self, ex, lc, slaves: dict):
        self.ex, self.lc = ex, lc
        self.idx = slaves  # instance -> slave index
        self.vars = {n: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for n, i in slaves.items()}
        self.obs = lc["CosimObserver"].create_time_series(buffer_size=400_000)
        ex.add_observer(self.obs)
        self.watched = []

    @classmethod
    def from_fmus(cls, fmus: dict, step: float):
        """fmus: {instance: path}. Connects every input to the same-named output of another FMU."""
        from fmpy import read_model_description
        lc = import_libcosim()
        ex = lc["CosimExecution"].from_step_size(step_size=ns(step))
        idx, mds = {}, {}
        for n, p in fmus.items():
            idx[n] = ex.add_local_slave(lc["CosimLocalSlave"](fmu_path=str(p), instance_name=n))
            assert idx[n] >= 0, f"libcosim refused {p}"
            mds[n] = read_model_description(str(p))
        run = cls(ex, lc, idx)
        run.connections = []
        for dn, md in mds.items():
            for v in md.modelVariables:
                if v.causality != "input" or cranemaster.is_tlm_port(v.name):
                    continue  # TLM wave ports need a delay-line master (not used here)
                for sn, smd in mds.items():
                    if sn != dn and any(o.name == v.name and o.causality == "output" for o in smd.modelVariables):
                        ok = ex.connect_real_variables(idx[sn], run.vars[sn][v.name], idx[dn], run.vars[dn][v.name])
                        assert ok is not False
                        run.connections.append((sn, dn, v.name))
        return run

    @classmethod
    def from_ssp(cls, ssp: str, step: float):
        lc = import_libcosim()
        ex = lc["CosimExecution"].from_ssp_file(ssp_path=str(ssp), step_size=ns(step))
        idx = {s.name.decode(): s.index for s in ex.slave_infos()}
        return cls(ex, lc, idx)

    def initial(self, inst: str, name: str, value):
        i, vr = self.idx[inst], self.vars[inst][name]
        if isinstance(value, bool):
            assert self.ex.boolean_initial_value(i, vr, value)
        elif isinstance(value, int) and not isinstance(value, bool):
            assert self.ex.integer_initial_value(i, vr, value)
        else:
            assert self.ex.real_initial_value(i, vr, float(value))

    def watch(self, inst: str, name: str):
        self.obs.start_time_series(self.idx[inst], self.vars[inst][name], self.lc["CosimVariableType"].REAL)
        self.watched.append((inst, name))

    def run(self, stop: float):
        assert self.ex.simulate_until(ns(stop)), "libcosim simulation failed"

    def series(self, inst: str, name: str, n: int):
        t, _steps, v = self.obs.time_series_real_samples(self.idx[inst], self.vars[inst][name], 0, n)
        return np.asarray(t, dtype=float) / NS, np.asarray(v, dtype=float)


def use_libcosim_clock(slave, step: float):
    """Make a cranemaster Slave receive libcosim's communication times: t = k step in integer ns
    converted to a double, h = the difference of two such doubles (5e-4 only to a few ulp)."""
    do_step, h_ns = slave.fmu.doStep, ns(step)

    def doStep(t, h, *args, **kw):
        k = int(round(t / step))
        t0, t1 = (k * h_ns) / NS, ((k + 1) * h_ns) / NS
        return do_step(t0, t1 - t0, *args, **kw)

    slave.fmu.doStep = doStep
