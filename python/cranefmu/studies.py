"""Design studies: one TOML file per study, run as independent cases on Dask.

A study file (``studies/*.toml``, read with :mod:`tomllib`) names the FMU pair and its SSP
scenario, the variations, the master settings and the metrics (see ``docs/studies.md``)::

    [study]      name, title, seed, description
    [system]     mechanics, drive (dist/<name>.fmu), ssp + scenario (base values from its .ssv)
    [system.parameters]     base values on top of the scenario
    [system.inputs]         constant drive inputs
    [system.input_tables]   drive inputs as [[t, value], ...], linear in between
    [master]     scheme (gauss-seidel | jacobi), step, stop_time, record_every, path (native | fmpy),
                 trace (channels kept per case), trace_every
    [variations] type = cases | one_at_a_time | grid | lhs | sobol, and its settings
    [[cases]]    explicit cases: name and parameter values (a number, or {factor = x}); a case's
                 own inputs = {...}, input_tables = {...} and stop_time replace the study's for that case
    An input table is [[t, value], ...] or {trapezoid = {from, to, rate, ramp, start, dt}}: a move
    with a trapezoidal rate profile, sampled into a table (:func:`trapezoid_table`).
    metrics = [...]   names from cranefmu.metrics
    [report]     figures and the paper's values (cranefmu.report)

A parameter name without a prefix is set on each FMU of the pair that has it as a parameter;
``mechanics:NAME`` or ``drive:NAME`` sets it on one. Every name, value and metric is checked
against the FMUs' modelDescription.xml before any case runs (:class:`StudyError`).

:func:`run_study` sends every case as one task to a Dask cluster (a local one sized to the
machine, or ``scheduler="tcp://HOST:8786"``), saves each finished case at once under
``OUT/cases/``, and writes ``OUT/results.parquet`` (one row per case, provenance in the schema
metadata). ``resume=True`` skips every case already saved.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import time
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from itertools import product

import numpy as np

from . import metrics as M
from .paths import DIST, ROOT

SCHEMES = ("gauss-seidel", "jacobi")
PATHS = ("native", "fmpy")
VARIATION_TYPES = ("cases", "one_at_a_time", "grid", "lhs", "sobol")
TOP_KEYS = {"study", "system", "master", "variations", "cases", "metrics", "report"}
MASTER_KEYS = {"scheme", "step", "stop_time", "record_every", "path", "trace", "trace_every", "limits"}
SYSTEM_KEYS = {"mechanics", "drive", "ssp", "scenario", "parameters", "inputs", "input_tables"}
ROLES = ("mechanics", "drive")


class StudyError(ValueError):
    """A study file that cannot run; the message names the file, the line and the variable."""


# ---------------------------------------------------------------------------------------------
# the FMUs' variables


@dataclass(frozen=True)
class VarInfo:
    name: str
    causality: str
    type: str
    unit: str
    start: object
    min: float | None
    max: float | None


def fmu_variables(path: str) -> tuple[str, dict[str, VarInfo]]:
    """(GUID, {name: VarInfo}) from the FMU's modelDescription.xml."""
    if not os.path.isfile(path):
        raise StudyError(f"{path} does not exist: build the FMUs first (cargo run --release --bin package)")
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for sv in root.iter("ScalarVariable"):
        el = next(iter(sv))
        def num(key):
            x = el.get(key)
            return None if x is None else float(x.replace("INF", "inf"))
        start = el.get("start")
        out[sv.get("name")] = VarInfo(sv.get("name"), sv.get("causality", "local"), el.tag, el.get("unit", ""), start,
                                      num("min"), num("max"))
    return root.get("guid"), out


def ssv_values(ssp: str, scenario: str) -> dict[str, dict[str, object]]:
    """{role: {name: value}} of ``resources/<scenario>.ssv`` in ``dist/<ssp>.ssp``."""
    path = os.path.join(DIST, ssp + ".ssp")
    if not os.path.isfile(path):
        raise StudyError(f"{path} does not exist: build the SSPs first (cargo run --release --bin ssp)")
    with zipfile.ZipFile(path) as z:
        name = f"resources/{scenario}.ssv"
        if name not in z.namelist():
            have = sorted(n[len("resources/"):-4] for n in z.namelist() if n.endswith(".ssv"))
            raise StudyError(f"{ssp}.ssp has no scenario {scenario!r} (it has {', '.join(have)})")
        root = ET.fromstring(z.read(name))
    out: dict[str, dict[str, object]] = {r: {} for r in ROLES}
    for p in root.findall(".//{*}Parameter"):  # (Element.iter takes no {*} wildcard: it found none)
        role, _, var = p.get("name").partition(".")
        el = next(iter(p))
        tag = el.tag.split("}")[-1]
        v = el.get("value")
        out.setdefault(role, {})[var] = float(v) if tag == "Real" else int(v) if tag == "Integer" else v.lower() == "true"
    return out


# ---------------------------------------------------------------------------------------------
# the study


@dataclass
class Study:
    file: str
    text: str
    raw: dict
    name: str
    title: str
    seed: str
    mechanics: str
    drive: str
    guids: dict
    vars: dict            # role -> {name: VarInfo}
    base: dict            # role -> {name: value}: scenario + [system.parameters]
    inputs: dict
    input_tables: dict
    master: dict
    metrics: list
    varied: list          # the varied parameter names, as written (column names)
    cases: list = field(default_factory=list)
    sobol_problem: dict | None = None

    @property
    def report(self) -> dict:
        return self.raw.get("report", {})


def _line_of(text: str, needle: str) -> int | None:
    for i, line in enumerate(text.splitlines(), 1):
        if needle in line:
            return i
    return None


def _where(study_file: str, text: str, needle: str) -> str:
    n = _line_of(text, needle)
    return f"{study_file}:{n}" if n else study_file


def _targets(name: str, vars: dict) -> list[tuple[str, str]]:
    """[(role, variable)] a study parameter name sets; [] if none."""
    if ":" in name:
        role, _, var = name.partition(":")
        return [(role, var)] if role in vars and var in vars[role] else []
    return [(r, name) for r in ROLES if name in vars[r]]


def load_study(path: str) -> Study:
    """Read and check a study file; every case is generated, nothing runs."""
    path = os.path.abspath(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise StudyError(f"{path}: {e.strerror}") from None
    text = data.decode("utf-8", "replace")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"{path}: malformed TOML: {e}") from None
    where = lambda needle: _where(path, text, needle)  # noqa: E731

    for k in raw:
        if k not in TOP_KEYS:
            raise StudyError(f"{where(k)}: unknown section or key {k!r} (known: {', '.join(sorted(TOP_KEYS))})")
    st = raw.get("study", {})
    if "name" not in st:
        raise StudyError(f"{path}: [study] needs a name")
    sysd = raw.get("system")
    if not isinstance(sysd, dict) or "mechanics" not in sysd or "drive" not in sysd:
        raise StudyError(f"{path}: [system] needs mechanics = \"<FMU name>\" and drive = \"<FMU name>\"")
    for k in sysd:
        if k not in SYSTEM_KEYS:
            raise StudyError(f"{where(k)}: unknown key {k!r} in [system] (known: {', '.join(sorted(SYSTEM_KEYS))})")

    guids, vars = {}, {}
    for role in ROLES:
        guids[role], vars[role] = fmu_variables(os.path.join(DIST, sysd[role] + ".fmu"))

    def check_value(name: str, value, what: str) -> list[tuple[str, str]]:
        targets = _targets(name, vars)
        if not targets:
            raise StudyError(f"{where(name)}: unknown parameter {name!r} in {what}: neither {sysd['mechanics']} nor "
                             f"{sysd['drive']} has a variable of that name")
        for role, var in targets:
            vi = vars[role][var]
            if vi.causality != "parameter":
                raise StudyError(f"{where(name)}: {name!r} in {what} is a {vi.causality} of {sysd[role]}, not a parameter")
            if isinstance(value, bool) or vi.type == "Boolean":
                if vi.type != "Boolean" or not isinstance(value, bool):
                    raise StudyError(f"{where(name)}: {name!r} in {what}: {vi.type} expected, got {value!r}")
                continue
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise StudyError(f"{where(name)}: {name!r} in {what}: a finite number expected, got {value!r}")
            if (vi.min is not None and value < vi.min) or (vi.max is not None and value > vi.max):
                raise StudyError(f"{where(name)}: {name!r} = {value!r} in {what} is outside the variable's range "
                                 f"[{vi.min}, {vi.max}] {vi.unit}")
        return targets

    base = {r: {} for r in ROLES}
    if "ssp" in sysd:
        for role, values in ssv_values(sysd["ssp"], sysd.get("scenario", "nominal")).items():
            if role in base:
                base[role].update(values)
    for name, value in sysd.get("parameters", {}).items():
        for role, var in check_value(name, value, "[system.parameters]"):
            base[role][var] = value
    inputs = dict(sysd.get("inputs", {}))
    for name in list(inputs) + list(sysd.get("input_tables", {})):
        vi = vars["drive"].get(name)
        if vi is None or vi.causality != "input":
            raise StudyError(f"{where(name)}: {name!r} is not an input of {sysd['drive']}")
    tables = {}
    for name, tab in sysd.get("input_tables", {}).items():
        arr = np.asarray(expand_table(tab, where(name)), dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1 or np.any(np.diff(arr[:, 0]) < 0):
            raise StudyError(f"{where(name)}: input table {name!r} must be [[t, value], ...] with increasing t")
        tables[name] = _jumps(arr).tolist()

    ms = raw.get("master", {})
    for k in ms:
        if k not in MASTER_KEYS:
            raise StudyError(f"{where(k)}: unknown key {k!r} in [master] (known: {', '.join(sorted(MASTER_KEYS))})")
    master = {"scheme": ms.get("scheme", "gauss-seidel"), "step": float(ms.get("step", 0.01)),
              "stop_time": float(ms.get("stop_time", 300.0)), "path": ms.get("path", "native")}
    master["record_every"] = float(ms.get("record_every", master["step"]))
    master["trace"] = list(ms.get("trace", []))
    master["trace_every"] = float(ms.get("trace_every", 0.5))
    # physical limits of recorded outputs: a case that leaves them has diverged (a coupling
    # step too large gives oscillating pressures far above every valve setting)
    master["limits"] = {}
    for c, lim in ms.get("limits", {}).items():
        if not (isinstance(lim, list) and len(lim) == 2 and all(isinstance(x, (int, float)) for x in lim) and lim[0] < lim[1]):
            raise StudyError(f"{where(c)}: limits of {c!r} must be [min, max] with min < max")
        master["limits"][c] = [float(lim[0]), float(lim[1])]
    if master["scheme"] not in SCHEMES:
        raise StudyError(f"{where('scheme')}: scheme {master['scheme']!r} is not one of {', '.join(SCHEMES)}")
    if master["path"] not in PATHS:
        raise StudyError(f"{where('path')}: path {master['path']!r} is not one of {', '.join(PATHS)}")
    if not (master["step"] > 0 and master["stop_time"] > 0 and master["record_every"] >= master["step"]):
        raise StudyError(f"{where('step')}: [master] needs step > 0, stop_time > 0 and record_every >= step")

    names = raw.get("metrics", [])
    if not isinstance(names, list) or not names:
        raise StudyError(f"{path}: metrics = [...] is missing or empty (known: {', '.join(sorted(M.REGISTRY))})")
    for n in names:
        if n not in M.REGISTRY:
            raise StudyError(f"{where(n)}: unknown metric {n!r} (known: {', '.join(sorted(M.REGISTRY))})")
    outputs = {n for r in ROLES for n, v in vars[r].items() if v.causality == "output"}
    for c in M.channels(names) + master["trace"] + list(master["limits"]):
        if c not in outputs:
            raise StudyError(f"{where(c)}: {c!r} (needed by a metric or the trace) is not an output of the pair")

    study = Study(file=path, text=text, raw=raw, name=st["name"], title=st.get("title", st["name"]), seed=str(st.get("seed", "")),
                  mechanics=sysd["mechanics"], drive=sysd["drive"], guids=guids, vars=vars, base=base, inputs=inputs,
                  input_tables=tables, master=master, metrics=list(names), varied=[])
    _generate(study, raw, check_value, where)
    return study


def _base_value(study: Study, name: str) -> float:
    role, var = _targets(name, study.vars)[0]
    if var in study.base[role]:
        return study.base[role][var]
    start = study.vars[role][var].start
    if start is None:
        raise StudyError(f"{study.file}: {name!r} has no start value to vary from")
    return {"true": True, "false": False}.get(start, None) if study.vars[role][var].type == "Boolean" else float(start)


def _short(name: str) -> str:
    return name.split(":")[-1].split(".")[-1]


def _pct(x: float) -> str:
    return f"{abs(x) * 100:.10g}".replace(".", "p")


def _generate(study: Study, raw: dict, check_value, where):
    var = raw.get("variations", {"type": "cases"})
    kind = var.get("type", "cases")
    allowed = {"type", "parameters", "relative", "include_nominal", "n", "seed"}
    for k in var:
        if k not in allowed:
            raise StudyError(f"{where(k)}: unknown key {k!r} in [variations] (known: {', '.join(sorted(allowed))}; "
                             "top-level keys such as metrics must come before the first [table])")
    if kind not in VARIATION_TYPES:
        raise StudyError(f"{where('type')}: variations type {kind!r} is not one of {', '.join(VARIATION_TYPES)}")
    def known(p):
        if not _targets(p, study.vars):
            raise StudyError(f"{where(p)}: unknown parameter {p!r} in [variations]: neither {study.mechanics} nor "
                             f"{study.drive} has a variable of that name")
        return p

    cases: list[tuple[str, dict]] = []   # (name, {param: value})
    overrides: dict[str, dict] = {}      # case name -> its own master scheme/step
    case_inputs: dict[str, tuple[dict, dict]] = {}   # explicit cases' own drive inputs and tables
    if kind == "cases":
        specs = raw.get("cases", [])
        if not specs:
            raise StudyError(f"{study.file}: variations type 'cases' needs at least one [[cases]] table")
        for i, c in enumerate(specs):
            c = dict(c)
            name = str(c.pop("name", f"case{i}"))
            mo = c.pop("master", {})
            bad = set(mo) - {"scheme", "step"}
            if bad or (mo.get("scheme", "gauss-seidel") not in SCHEMES) or float(mo.get("step", 1.0)) <= 0:
                raise StudyError(f"{where('master')}: case {name!r}: a case's master table may set scheme "
                                 f"({', '.join(SCHEMES)}) and step > 0 only")
            if mo:
                overrides[name] = mo
            case_inputs[name] = _case_drive_inputs(study, name, c.pop("inputs", {}), c.pop("input_tables", {}), where)
            if "stop_time" in c:  # a case's own stop time (e.g. a fixed settling time after its move)
                stop = c.pop("stop_time")
                if isinstance(stop, bool) or not isinstance(stop, (int, float)) or not stop >= study.master["step"]:
                    raise StudyError(f"{where('stop_time')}: stop_time in case {name!r} must be a number >= the step")
                case_inputs[name] += (float(stop),)
            values = {}
            for p, v in c.items():
                known(p)
                if isinstance(v, dict):
                    if set(v) != {"factor"}:
                        raise StudyError(f"{where(p)}: {p!r} in case {name!r}: a number or {{factor = x}} expected")
                    v = _base_value(study, p) * float(v["factor"])
                values[p] = v
            cases.append((name, values))
    elif kind == "one_at_a_time":
        params = var.get("parameters", [])
        rel = var.get("relative", [-0.1, 0.1])
        if var.get("include_nominal", True):
            cases.append(("nominal", {}))
        for p in params:
            x0 = _base_value(study, known(p))
            for d in rel:
                cases.append((f"{_short(p)}_{'plus' if d > 0 else 'minus'}{_pct(d)}", {p: x0 * (1 + d)}))
    elif kind == "grid":
        grid = var.get("parameters", {})
        keys = [known(k) for k in grid]
        for combo in product(*(grid[k] for k in keys)):
            cases.append(("_".join(f"{_short(k)}={v:g}" for k, v in zip(keys, combo)), dict(zip(keys, combo))))
    else:
        specs = var.get("parameters", {})
        if not specs:
            raise StudyError(f"{study.file}: variations type {kind!r} needs [variations.parameters]")
        keys = [known(k) for k in specs]
        n = int(var.get("n", 64))
        seed = int(var.get("seed", 1))
        if kind == "lhs":
            from scipy.stats import qmc
            u = qmc.LatinHypercube(d=len(keys), seed=seed).random(n)
            x = np.column_stack([_ppf(specs[k], u[:, j], k, where) for j, k in enumerate(keys)])
        else:
            from SALib.sample import sobol as sobol_sample
            problem = {"num_vars": len(keys), "names": keys, "bounds": [], "dists": []}
            for k in keys:
                b, d = _salib_dist(specs[k], k, where)
                problem["bounds"].append(b)
                problem["dists"].append(d)
            x = sobol_sample.sample(problem, n, calc_second_order=False, seed=seed)
            study.sobol_problem = problem
        for i, row in enumerate(x):
            cases.append((f"s{i:05d}", {k: float(v) for k, v in zip(keys, row)}))
    varied: list[str] = []
    for _, values in cases:
        for p in values:
            if p not in varied:
                varied.append(p)
    for name, values in cases:
        for p, v in values.items():
            check_value(p, v, f"case {name!r}")
    study.varied = varied
    study.cases = [_case(study, i, name, values, overrides.get(name, {})) for i, (name, values) in enumerate(cases)]
    _with_drive_inputs(study.cases, case_inputs)
    if len({c["name"] for c in study.cases}) != len(study.cases):
        raise StudyError(f"{study.file}: case names are not unique")


def _ppf(spec: dict, u: np.ndarray, name: str, where):
    from scipy import stats
    d = spec.get("dist", "uniform")
    try:
        if d == "uniform":
            return spec["min"] + u * (spec["max"] - spec["min"])
        if d == "normal":
            return stats.norm.ppf(u, loc=spec["mean"], scale=spec["sd"])
        if d == "triangular":
            lo, hi, mode = spec["min"], spec["max"], spec["mode"]
            return stats.triang.ppf(u, (mode - lo) / (hi - lo), loc=lo, scale=hi - lo)
        if d == "lognormal":
            return stats.lognorm.ppf(u, spec["sigma"], scale=math.exp(spec["mu"]))
    except KeyError as e:
        raise StudyError(f"{where(name)}: {name!r}: distribution {d!r} needs {e.args[0]!r}") from None
    raise StudyError(f"{where(name)}: {name!r}: unknown distribution {d!r} (uniform, normal, triangular, lognormal)")


def _salib_dist(spec: dict, name: str, where):
    d = spec.get("dist", "uniform")
    try:
        if d == "uniform":
            return [spec["min"], spec["max"]], "unif"
        if d == "normal":
            return [spec["mean"], spec["sd"]], "norm"
        if d == "triangular":
            lo, hi, mode = spec["min"], spec["max"], spec["mode"]
            return [lo, hi, (mode - lo) / (hi - lo)], "triang"
        if d == "lognormal":
            return [spec["mu"], spec["sigma"]], "lognorm"
    except KeyError as e:
        raise StudyError(f"{where(name)}: {name!r}: distribution {d!r} needs {e.args[0]!r}") from None
    raise StudyError(f"{where(name)}: {name!r}: unknown distribution {d!r} (uniform, normal, triangular, lognormal)")


def _case(study: Study, i: int, name: str, values: dict, master: dict | None = None) -> dict:
    per_role = {r: dict(study.base[r]) for r in ROLES}
    for p, v in values.items():
        for role, var in _targets(p, study.vars):
            per_role[role][var] = v
    params = {**per_role["drive"], **per_role["mechanics"]}
    m = {**study.master, **(master or {})}
    case = {
        "id": i, "name": name, "varied": values,
        "mechanics_fmu": os.path.join(DIST, study.mechanics + ".fmu"), "drive_fmu": os.path.join(DIST, study.drive + ".fmu"),
        "mechanics": per_role["mechanics"], "drive": per_role["drive"],
        "drive_inputs": study.inputs, "input_tables": study.input_tables,
        "scheme": m["scheme"], "step": m["step"], "stop_time": m["stop_time"], "record_every": m["record_every"],
        "record": sorted(set(M.channels(study.metrics)) | set(m["trace"]) | set(m["limits"])),
        "limits": m["limits"],
        "metrics": study.metrics, "trace": m["trace"], "trace_every": m["trace_every"], "path": m["path"],
        "params": {k: v for k, v in params.items() if isinstance(v, (int, float))},
    }
    case["key"] = case_key(case)
    return case


def trapezoid_table(spec: dict, where: str = "") -> list[list[float]]:
    """[[t, x], ...] of a move from ``from`` to ``to`` with a trapezoidal rate profile (constant
    acceleration rate/ramp for ``ramp`` seconds, constant ``rate``, symmetric braking; triangular
    when the peak rate is not reached), starting at ``start``; the quadratic parts sampled every
    ``dt`` (default 0.01 s; the linear interpolation is then within acc*dt^2/8 of the parabola)."""
    try:
        x0, x1, rate, ta = (float(spec[k]) for k in ("from", "to", "rate", "ramp"))
    except KeyError as e:
        raise StudyError(f"{where}: trapezoid needs {e.args[0]!r} (from, to, rate, ramp; start, dt optional)") from None
    t0, dt = float(spec.get("start", 0.0)), float(spec.get("dt", 0.01))
    if not (rate > 0 and ta > 0 and dt > 0 and t0 >= 0) or set(spec) - {"from", "to", "rate", "ramp", "start", "dt"}:
        raise StudyError(f"{where}: trapezoid needs rate > 0, ramp > 0, dt > 0, start >= 0 and no other keys")
    from .profiles import trapezoid
    w = trapezoid(x0, x1, rate, ta, t0)
    n = max(1, int(math.ceil(w.ramp / dt)))
    s = np.linspace(0.0, w.ramp, n + 1)
    knots = ([0.0] if t0 > 0 else []) + [t0 + si for si in s] + [w.end_time - w.ramp + si for si in s]
    rows = [[t, w(t)] for t in knots]
    return [r for k, r in enumerate(rows) if k == 0 or r[0] > rows[k - 1][0]]


def expand_table(tab, where: str = ""):
    """An input table as written: [[t, v], ...], or {trapezoid = {...}} (:func:`trapezoid_table`)."""
    if isinstance(tab, dict):
        if set(tab) != {"trapezoid"} or not isinstance(tab["trapezoid"], dict):
            raise StudyError(f"{where}: an input table is [[t, value], ...] or {{trapezoid = {{from, to, rate, ramp, start}}}}")
        return trapezoid_table(tab["trapezoid"], where)
    return tab


def _case_drive_inputs(study: Study, name: str, inputs: dict, tables: dict, where) -> tuple[dict, dict]:
    """An explicit case's own constant drive inputs and input tables (they replace the study's)."""
    out_tables = {}
    for k in list(inputs) + list(tables):
        vi = study.vars["drive"].get(k)
        if vi is None or vi.causality != "input":
            raise StudyError(f"{where(k)}: {k!r} in case {name!r} is not an input of {study.drive}")
    for k, v in inputs.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise StudyError(f"{where(k)}: input {k!r} in case {name!r}: a finite number expected, got {v!r}")
    for k, tab in tables.items():
        arr = np.asarray(expand_table(tab, where(k)), dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1 or np.any(np.diff(arr[:, 0]) < 0) or not np.all(np.isfinite(arr)):
            raise StudyError(f"{where(k)}: input table {k!r} in case {name!r} must be [[t, value], ...] with increasing t")
        out_tables[k] = _jumps(arr).tolist()
    return dict(inputs), out_tables


JUMP = 1e-9  # s


def _jumps(arr: np.ndarray) -> np.ndarray:
    """A repeated time in an input table is a jump: from that time on the later value holds. Both
    run paths interpolate linearly between strictly increasing times, so the earlier point of a
    jump moves JUMP seconds back (no communication point falls between the two)."""
    arr = np.array(arr, dtype=float)
    for i in range(arr.shape[0] - 1, 0, -1):
        if arr[i, 0] == arr[i - 1, 0]:
            arr[i - 1, 0] = arr[i, 0] - JUMP
            if i >= 2 and arr[i - 1, 0] <= arr[i - 2, 0]:
                raise StudyError(f"input table: points closer than {JUMP} s around t = {arr[i, 0]} s")
    return arr


def _with_drive_inputs(cases: list, case_inputs: dict):
    """Each case's own drive inputs (and stop time) on top of the study's. The metrics see every drive input's
    value at t = 0 in ``params`` under its name (e.g. the commanded slewing speed), and for an
    input table the time its final value starts, under ``NAME:last_change`` (the stop command)."""
    for c in cases:
        inputs, tables, *stop = case_inputs.get(c["name"], ({}, {}))
        if inputs or tables or stop:
            c["drive_inputs"] = {**c["drive_inputs"], **inputs}
            c["input_tables"] = {**c["input_tables"], **tables}
            if stop:
                c["stop_time"] = stop[0]
            c["key"] = case_key(c)
        c["params"].update({k: float(v) for k, v in c["drive_inputs"].items()})
        for k, a in c["input_tables"].items():
            arr = np.asarray(a, dtype=float)
            c["params"][k] = float(np.interp(0.0, arr[:, 0], arr[:, 1]))
            changed = np.nonzero(arr[:, 1] != arr[-1, 1])[0]
            if changed.size:  # when the input last changed (e.g. the stop command): its final value holds from here
                c["params"][k + ":last_change"] = float(arr[changed[-1] + 1, 0])


def case_key(case: dict) -> str:
    """Hash of everything that decides a case's result (resume refuses a changed case)."""
    keep = {k: case[k] for k in ("name", "mechanics", "drive", "drive_inputs", "input_tables", "scheme", "step", "stop_time",
                                  "record_every", "record", "metrics", "trace", "trace_every", "path", "limits")}
    return hashlib.sha256(json.dumps(keep, sort_keys=True, default=str).encode()).hexdigest()[:16]


# ---------------------------------------------------------------------------------------------
# one case, in a worker


_WORKER_CACHE: dict = {}


def _native_worker(case):
    from .native import NativeWorker
    key = ("native", case["mechanics_fmu"], case["drive_fmu"], os.path.getmtime(case["mechanics_fmu"]), os.path.getmtime(case["drive_fmu"]))
    w = _WORKER_CACHE.get(key)
    if w is None:
        w = NativeWorker(case["mechanics_fmu"], case["drive_fmu"])
        _WORKER_CACHE[key] = w
    return w


def close_worker_cache():
    """Close this process's cached run paths (the native worker subprocesses, fmpy instances)."""
    for key, obj in list(_WORKER_CACHE.items()):
        try:
            obj.close()
        except Exception:
            pass
        _WORKER_CACHE.pop(key, None)


def _fmpy_runner(case):
    """One FmpyRunner per worker process: each FMU unpacked once, fresh instances per case."""
    from .fmpy_path import FmpyRunner
    key = ("fmpy", case["mechanics_fmu"], case["drive_fmu"], os.path.getmtime(case["mechanics_fmu"]), os.path.getmtime(case["drive_fmu"]))
    r = _WORKER_CACHE.get(key)
    if r is None:
        r = _WORKER_CACHE[key] = FmpyRunner(case["mechanics_fmu"], case["drive_fmu"])
    return r


def run_cases(cases: list[dict]) -> list[dict]:
    """Several cases in one Dask task (fewer, longer tasks: the scheduler's cost per task is
    spread over them); each is still saved on its own when the task returns."""
    return [run_case(c) for c in cases]


def run_case(case: dict) -> dict:
    """Run one case (in a Dask worker or a plain loop) and extract its metrics; never raises."""
    t0 = time.perf_counter()
    try:
        if case["path"] == "native":
            r = _native_worker(case).run(case)
        else:
            r = _fmpy_runner(case).run(case)
    except Exception as e:  # a broken run path is one failed case, not a lost study
        r = {"status": "error", "message": f"{type(e).__name__}: {e}", "time": np.array([]), "data": {}}
    status, message = r["status"], r.get("message", "")
    t, data = np.asarray(r.get("time", [])), r.get("data", {})
    values = {n: math.nan for n in case["metrics"]}
    if status == "ok" and t.size:
        finite = all(np.all(np.isfinite(np.asarray(data[c]))) for c in case["record"])
        beyond = [(c, lo, hi) for c, (lo, hi) in case.get("limits", {}).items()
                  if np.any(np.asarray(data[c]) < lo) or np.any(np.asarray(data[c]) > hi)]
        if not finite:
            status, message = "diverged", "non-finite outputs"
        elif beyond:
            c, lo, hi = beyond[0]
            x = np.asarray(data[c])
            k = int(np.argmax((x < lo) | (x > hi)))
            status, message = "diverged", f"{c} = {x[k]:.6g} at t = {t[k]:g} s is outside its physical limits [{lo:g}, {hi:g}]"
        else:
            values = M.evaluate(case["metrics"], t, data, case["params"])
            missing = [n for n in case["metrics"] if M.REGISTRY[n].required and not math.isfinite(values[n])]
            if missing:
                status = "stalled"
                message = f"{', '.join(missing)} not reached by t = {t[-1]:g} s"
                if "boom.angle" in data:
                    message += f" (boom angle {math.degrees(float(data['boom.angle'][-1])):.2f} deg at the end)"
    trace = None
    if case.get("trace") and t.size:
        every = max(1, int(round(case["trace_every"] / case["record_every"])))
        idx = np.arange(0, t.size, every)
        # numpy arrays (not lists): Dask moves them to the client as buffers
        trace = {"time": np.ascontiguousarray(t[idx]), **{c: np.ascontiguousarray(np.asarray(data[c])[idx]) for c in case["trace"] if c in data}}
    return {"case": case["id"], "case_name": case["name"], "key": case["key"], "varied": case["varied"], "status": status,
            "message": message, "metrics": values, "wall_time": time.perf_counter() - t0, "path": case["path"], "trace": trace}


# ---------------------------------------------------------------------------------------------
# the whole study


def _git_commit() -> str:
    try:
        out = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True, timeout=10)
        return out.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "") if out.returncode == 0 else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(study: Study) -> dict:
    import dask
    import fmpy
    return {"study": study.name, "title": study.title, "seed": study.seed, "study_file": os.path.relpath(study.file, ROOT),
            "git_commit": _git_commit(), "fmu_guids": {study.mechanics: study.guids["mechanics"], study.drive: study.guids["drive"]},
            "master": {k: v for k, v in study.master.items()}, "metrics": {n: M.REGISTRY[n].unit for n in study.metrics},
            "varied": study.varied, "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "python": platform.python_version(),
            "versions": {"fmpy": getattr(fmpy, "__version__", "?"), "dask": dask.__version__}, "n_cases": len(study.cases)}


def _save_case(out_dir: str, rec: dict):
    d = os.path.join(out_dir, "cases")
    os.makedirs(d, exist_ok=True)
    trace = rec.pop("trace", None)
    if trace:
        import pyarrow as pa
        import pyarrow.parquet as pq
        os.makedirs(os.path.join(out_dir, "traces"), exist_ok=True)
        pq.write_table(pa.table(trace), os.path.join(out_dir, "traces", f"{rec['case_name']}.parquet"))
    tmp = os.path.join(d, f".{rec['case']:06d}.json.tmp")
    with open(tmp, "w") as f:
        json.dump(rec, f, allow_nan=True)
    os.replace(tmp, os.path.join(d, f"{rec['case']:06d}.json"))  # atomic: a killed run leaves whole records only


def saved_cases(out_dir: str) -> dict[int, dict]:
    d = os.path.join(out_dir, "cases")
    out = {}
    if os.path.isdir(d):
        for fn in sorted(os.listdir(d)):
            if fn.endswith(".json") and not fn.startswith("."):
                with open(os.path.join(d, fn)) as f:
                    rec = json.load(f)
                out[rec["case"]] = rec
    return out


def write_results(study: Study, out_dir: str, records: dict[int, dict]) -> str:
    """OUT/results.parquet: one row per case, provenance in the schema metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    rows = [records[c["id"]] for c in study.cases if c["id"] in records]
    cols = {"case": pa.array([r["case"] for r in rows], pa.int64()), "case_name": pa.array([r["case_name"] for r in rows], pa.string())}
    for p in study.varied:
        cols[p] = pa.array([float(r["varied"].get(p, _base_value(study, p))) for r in rows], pa.float64())
    cols["status"] = pa.array([r["status"] for r in rows], pa.string())
    cols["message"] = pa.array([r["message"] for r in rows], pa.string())
    for n in study.metrics:
        cols[n] = pa.array([float(r["metrics"].get(n, math.nan)) for r in rows], pa.float64())
    cols["wall_time"] = pa.array([float(r["wall_time"]) for r in rows], pa.float64())
    cols["path"] = pa.array([r["path"] for r in rows], pa.string())
    table = pa.table(cols).replace_schema_metadata({b"cranefmu": json.dumps(provenance(study)).encode()})
    path = os.path.join(out_dir, "results.parquet")
    pq.write_table(table, path)
    if study.sobol_problem is not None:
        write_sobol(study, out_dir, rows)
    return path


def write_sobol(study: Study, out_dir: str, rows: list[dict]):
    """OUT/sobol.parquet: first-order and total Sobol indices (SALib) of every metric."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    from SALib.analyze import sobol
    problem = study.sobol_problem
    out = {k: [] for k in ("metric", "parameter", "S1", "S1_conf", "ST", "ST_conf", "n_failed")}
    for n in study.metrics:
        y = np.array([r["metrics"].get(n, math.nan) for r in rows], dtype=float)
        failed = int(np.sum(~np.isfinite(y)))
        if failed == y.size or len(rows) != len(study.cases):
            continue
        if failed:  # a failed sample would poison the estimator: use the mean of the others (counted)
            y[~np.isfinite(y)] = np.nanmean(y)
        si = sobol.analyze(problem, y, calc_second_order=False, seed=1)
        for j, p in enumerate(problem["names"]):
            for k in ("S1", "S1_conf", "ST", "ST_conf"):
                out[k].append(float(si[k][j]))
            out["metric"].append(n)
            out["parameter"].append(p)
            out["n_failed"].append(failed)
    pq.write_table(pa.table(out), os.path.join(out_dir, "sobol.parquet"))


def _copy_study(study: Study, out_dir: str):
    dst = os.path.join(out_dir, "study.toml")
    if os.path.exists(dst):
        with open(dst) as f:
            if f.read() != study.text:
                raise StudyError(f"{out_dir} holds the results of a different study file; use another --out")
    with open(dst, "w") as f:
        f.write(study.text)


def clear_results(out_dir: str):
    """Delete what ``run_study`` wrote into ``out_dir`` (and nothing else: a folder with other
    files is refused)."""
    import shutil
    if not os.path.isdir(out_dir):
        return
    ours = {"cases", "traces", "results.parquet", "sobol.parquet", "study.toml"}
    other = [n for n in os.listdir(out_dir) if n not in ours]
    if other:
        raise StudyError(f"{out_dir} holds files that are not study results ({', '.join(sorted(other)[:5])}): not deleted")
    shutil.rmtree(out_dir)


def make_client(scheduler: str | None = None, n_workers: int | None = None):
    """A Dask client: to ``scheduler`` (tcp://HOST:PORT), or a local cluster of one
    single-threaded worker process per core."""
    import logging

    from dask.distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler, timeout="30s")
    n = n_workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=logging.CRITICAL)  # shutdown races of heartbeats are not results
    return Client(cluster)


def run_study(study: Study | str, out_dir: str, scheduler: str | None = None, n_workers: int | None = None,
              resume: bool = False, progress: bool = True, client=None, path: str | None = None,
              batch: int | None = None) -> str:
    """Run every case of a study on Dask; returns the path of results.parquet.

    Each finished case is saved at once (OUT/cases/<id>.json); with ``resume`` the saved ones are
    not run again. ``batch`` cases go into one Dask task (default: about eight tasks per worker,
    at most 16 cases each). A case that fails is a row with its status and message; the others go on.
    """
    if isinstance(study, str):
        study = load_study(study)
    if path:
        if path not in PATHS:
            raise StudyError(f"path {path!r} is not one of {', '.join(PATHS)}")
        study.master["path"] = path
        for c in study.cases:
            c["path"] = path
            c["key"] = case_key(c)
    os.makedirs(out_dir, exist_ok=True)
    _copy_study(study, out_dir)
    done = saved_cases(out_dir)
    if done and not resume:
        raise StudyError(f"{out_dir} already holds {len(done)} saved cases: pass --resume to continue, or use another --out")
    by_id = {c["id"]: c for c in study.cases}
    for cid, rec in list(done.items()):
        if cid not in by_id or rec.get("key") != by_id[cid]["key"]:
            raise StudyError(f"{out_dir}: saved case {cid} ({rec.get('case_name')}) does not match the study any more; use another --out")
    todo = [c for c in study.cases if c["id"] not in done]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(study.cases), initial=len(done), unit="case", desc=study.name, file=sys.stderr,
                   bar_format="{desc}: {n_fmt}/{total_fmt} cases |{bar}| {elapsed} elapsed, {remaining} left")
    own = client is None and bool(todo)
    try:
        if todo:
            from dask.distributed import as_completed
            if own:
                client = make_client(scheduler, n_workers)
            if batch is None:  # about 8 tasks per worker, at most 16 cases per task
                workers = max(1, len(client.scheduler_info().get("workers", {})))
                batch = max(1, min(16, len(todo) // (8 * workers)))
            groups = [todo[i:i + batch] for i in range(0, len(todo), batch)]
            futures = client.map(run_cases, groups, key=[f"{study.name}-{g[0]['key']}-{len(g)}" for g in groups], pure=False, retries=2)
            for fut in as_completed(futures):
                for rec in fut.result():
                    _save_case(out_dir, rec)
                    done[rec["case"]] = rec
                    if bar:
                        bar.update(1)
    except KeyboardInterrupt:
        if bar:
            bar.close()
        print(f"\ninterrupted: {len(done)} of {len(study.cases)} cases saved in {out_dir}; continue with --resume", file=sys.stderr)
        raise
    finally:
        if own and client is not None:
            cluster = getattr(client, "cluster", None)
            try:
                client.run(close_worker_cache)  # end the native worker subprocesses cleanly
            except Exception:
                pass
            if cluster is not None:
                cluster.close()
            client.close()
        if bar:
            bar.close()
    return write_results(study, out_dir, done)
