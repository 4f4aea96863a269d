"""``cranefmu report DIR``: one static HTML page per study, written under ``docs/studies/``.

``write_report(results_dir, out_dir="docs/studies")`` reads a results directory (``results.parquet`` with its
``b"cranefmu"`` provenance metadata, ``study.toml``, optional ``traces/<case>.parquet`` and ``sobol.parquet``)
and writes ``OUT/<study name>.html`` with its PNG figures in ``OUT/<study name>_files/``. The page is plain HTML and
CSS: no script, no external resource. It returns the path of the page. ``python -m cranefmu.report DIR
[--out OUT] [--screenshot PNG]``.

Every page has the provenance (git commit, FMU GUIDs, master settings, ...), the results table (varied
parameters, status, every metric in display units with its % change against the nominal case) and the failed
cases with their messages. The figures come from the study file's ``[report]`` table::

    [report]
    figures = ["seed003_fig15_17", "sobol"]   # figure kinds, drawn in this order
    nominal = "nominal"                        # case_name of the reference case of the % changes
                                               # (default "nominal"; none: no % changes)
    units = {time_to_vertical = "s"}           # units of metrics (default: cranefmu.metrics, then the name)
    [report.<kind>]                            # options of one figure kind (all optional)
    [report.paper.<kind>]                      # the seed's reported values for that kind, SI units

Figure kinds and their keys (SI units everywhere in the study file; the page converts to display units):

``seed003_fig15_17``   Seed 003, Figs. 15-17: per varied parameter one 2x2 figure (boom angle, angular
    velocity, cap pressure, joint-A force versus time) with the nominal and the -x %/+x % variants from the
    traces, the seed's values marked, and a table model vs seed with the % change from -x % to +x %.
    Options: ``parameters`` (default: varied ones among geometry.r4, geometry.r3, geometry.r1, in the seed's
    figure order), ``channels = {angle, angular_velocity, cap_pressure, joint_a_force}`` (trace names; defaults
    boom.angle, boom.angular_velocity, cylinder.cap_pressure, jointA.force).
    Paper: ``[report.paper.seed003_fig15_17."geometry.r4"]`` with ``figure = "Fig. 15"`` and per metric
    ``[value at -x %, value at +x %]``, e.g. ``time_to_vertical = [226.5, 239.0]``; a metric the seed only
    describes takes a trend word instead: ``cap_pressure_peak = "same"`` ("increases", "decreases", "same").
    Marks: time to vertical as a triangle on 90 deg, peak cap pressure as a dotted level, initial joint-A
    force as a diamond at t = 0, each in its variant's colour.
``seed001_strategies`` and ``seed002_rotary``   a table of cases (strategies 1-3, rotary cases 1-3): every
    metric of the model beside the seed's value per case, a bar chart per metric with a seed value, and
    trace panels per case. Options: ``cases`` (case_names, default all in table order), ``metrics`` (default:
    the study's), ``channels`` (trace names, one panel each; defaults seed001: hingeA.signed_force,
    hingeB.force, hingeC.signed_force, hingeD.signed_force against ``x = "mast.angle"`` as in the seed's
    Fig. 7; seed002: slewing.speed, boom.tip_displacement, motor.torque against time, Figs. 7, 8, 11),
    ``x`` (trace used as abscissa), ``scale`` (display factor per channel, e.g.
    ``{"slewing.speed" = 9.549}`` for rpm; default from the unit: rad -> deg, N -> kN, Pa -> MPa),
    ``labels`` (axis label per channel), ``panels = "case"`` (one panel per case with a line per channel, as
    the seed-001 Fig. 7 (a)-(c); the seed001 default) or ``"channel"`` (one panel per channel with a line per
    case; the seed002 default). A channel missing from the traces is left out with a note.
    Paper: ``[report.paper.seed001_strategies.cases.<case_name>]`` ``metric = value`` (SI) and optional
    ``label = "strategy 1"``; ``[report.paper.<kind>.points.<case_name>]`` ``"channel" = [[x, y], ...]`` (SI,
    x in the unit of ``x``) marks the seed's values on the trace panels as diamonds in the case's colour.
``seed002_fig10``      Seed 002, Fig. 10: a metric versus one parameter as a line with its least-squares fit
    (slope, intercept, R^2). Options: ``x`` (parameter column; default the only varied one), ``metric``
    (default the first metric with "tip" in its name; without a varied parameter, x defaults to
    ``"input:NAME"``, the commanded plateau of each case's first input table), ``x_scale``, ``x_label``,
    ``y_scale``, ``y_label``
    (display factors/labels). Paper: ``points = [[x, y], ...]`` (SI, optional), ``statement`` (text shown
    under the figure, e.g. the seed's "approximately linear").
``seed000_acc_vs_vel`` Seed 000: the sensitivity to luffing acceleration against the sensitivity to
    luffing velocity. Options: ``acceleration`` and ``velocity`` (columns; ``"a/b"`` divides two columns,
    e.g. ``"profile.peak_rate/profile.ramp_time"``, or ``"input:NAME.field"`` read from each case's input
    table in [[cases]]: for a ``{trapezoid = {rate, ramp}}`` table the fields ``rate``, ``ramp`` and
    ``acceleration`` = rate/ramp; default ``input:<first table>.acceleration`` and ``.rate``), ``metrics``
    (default the study's). The cases at the
    most common velocity form the acceleration series, those at the most common acceleration the velocity
    series; per metric, metric/metric(reference) is drawn against parameter/parameter(reference) for both,
    and a table gives max/min of each series and its ratio to the parameter's own max/min. Paper:
    ``statement`` (the seed's claim); ``more_sensitive_to = "acceleration"`` is checked against the table.
``sobol``              Sobol indices from ``sobol.parquet`` (columns metric, parameter, S1, S1_conf, ST,
    ST_conf): one bar chart per metric (S1 and ST with their confidence half-widths), parameters ranked by
    ST, and the ranking table. Added automatically when ``sobol.parquet`` exists.
``scatter``            one figure per metric, one scatter per varied parameter (ok cases). Added
    automatically for sampled studies (variations type lhs, sobol, grid).

Aliases (the names the seed-000..002 study files use): ``seed001_strategy_table`` = ``seed001_strategies``,
``seed002_rotary_cases`` = ``seed002_rotary``, ``seed000_acceleration_velocity`` = ``seed000_acc_vs_vel``; the
options and seed values are then read from ``[report.<alias>]`` and ``[report.paper.<alias>]``.

A figure that cannot be drawn (missing traces, missing column) is replaced by a visible note naming the
reason; ``write_report`` also returns nothing else, the notes are collected in ``Report.notes``.
"""

from __future__ import annotations

import argparse
import html
import json
import math
import re
import shutil
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

KNOWN_COLUMNS = {"case", "case_name", "status", "message", "wall_time", "path"}
SEED003_PARAMS = ["geometry.r4", "geometry.r3", "geometry.r1"]
SEED003_FIGS = {"geometry.r4": "Fig. 15", "geometry.r3": "Fig. 16", "geometry.r1": "Fig. 17"}
SEED003_CHANNELS = {"angle": "boom.angle", "angular_velocity": "boom.angular_velocity",
                    "cap_pressure": "cylinder.cap_pressure", "joint_a_force": "jointA.force"}
AUTO_SCATTER_TYPES = {"lhs", "sobol", "grid"}
TRANSPOSE_MAX_CASES = 12    # results table with one column per case up to this many cases

# SI unit -> (display unit, factor)
DISPLAY = {"Pa": ("MPa", 1e-6), "N": ("kN", 1e-3), "N.m": ("kN.m", 1e-3), "rad": ("deg", 180.0 / math.pi),
           "rad/s": ("deg/s", 180.0 / math.pi), "rad/s2": ("deg/s2", 180.0 / math.pi), "m3/s": ("L/min", 6e4)}

CSS = """
body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222;line-height:1.35}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.86em}
th,td{border:1px solid #bbb;padding:.2em .45em;text-align:right;vertical-align:top}
th{background:#eef}td.l,th.l{text-align:left}
.pct{color:#555;font-size:.9em;white-space:nowrap}.fail{background:#fdd}.note{background:#ffd;border:1px solid #cc9;padding:.4em}
.agree{color:#070}.disagree{color:#b00;font-weight:bold}
figure{margin:1em 0}img{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}
code{background:#f4f4f4;padding:0 .2em}.scroll{overflow-x:auto}
.row{display:flex;flex-wrap:wrap;gap:1.2em;align-items:flex-start}.row h3{margin:.3em 0 0}
"""


def _esc(x) -> str:
    return html.escape(str(x), quote=True)


def _safe_name(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s).strip("_") or "study"


# ----------------------------------------------------------------------------------------------- loading
@dataclass
class Results:
    dir: Path
    df: "object"                 # pandas.DataFrame, one row per case
    provenance: dict
    study: dict                  # the parsed study.toml ({} if absent)
    params: list[str]
    metrics: list[str]
    sobol: "object | None" = None
    _traces: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return str(self.study.get("study", {}).get("name") or self.provenance.get("study") or self.dir.name)

    @property
    def report_cfg(self) -> dict:
        return self.study.get("report", {}) or {}

    def trace(self, case_row) -> "object | None":
        """Trace table (pandas) of one case, from traces/<case>.parquet or traces/<case_name>.parquet."""
        key = int(case_row["case"])
        if key not in self._traces:
            import pyarrow.parquet as pq
            t = None
            for stem in (str(key), str(case_row.get("case_name", ""))):
                p = self.dir / "traces" / f"{stem}.parquet"
                if stem and p.exists():
                    t = pq.read_table(p).to_pandas()
                    break
            self._traces[key] = t
        return self._traces[key]


def _study_metrics(study: dict) -> list[str] | None:
    for where in (study, study.get("study", {}), study.get("variations", {}), study.get("master", {})):
        m = where.get("metrics") if isinstance(where, dict) else None
        if isinstance(m, list):
            return [str(x) for x in m]
    cases = study.get("cases")
    if isinstance(cases, list) and cases and isinstance(cases[-1].get("metrics"), list):
        return [str(x) for x in cases[-1]["metrics"]]
    return None


def load_results(results_dir: str | Path) -> Results:
    import pyarrow.parquet as pq
    d = Path(results_dir)
    table = pq.read_table(d / "results.parquet")
    meta = table.schema.metadata or {}
    prov = json.loads(meta[b"cranefmu"].decode()) if b"cranefmu" in meta else {}
    df = table.to_pandas()
    study = {}
    if (d / "study.toml").exists():
        with open(d / "study.toml", "rb") as f:
            study = tomllib.load(f)
    numeric = [c for c in df.columns if c not in KNOWN_COLUMNS and df[c].dtype.kind in "fiub"]
    metrics = _study_metrics(study)
    if metrics is None:
        metrics = [c for c in numeric if "." not in c and ":" not in c]
    metrics = [m for m in metrics if m in df.columns]
    params = [c for c in numeric if c not in metrics]
    if isinstance(prov.get("varied"), list):           # the runner names the varied parameters
        params = [c for c in prov["varied"] if c in df.columns]
    sobol = pq.read_table(d / "sobol.parquet").to_pandas() if (d / "sobol.parquet").exists() else None
    return Results(d, df, prov, study, params, metrics, sobol)


# ----------------------------------------------------------------------------------------------- units
def metric_unit(name: str, overrides: dict | None = None) -> str:
    """SI unit of a metric: ``overrides`` ([report] units, the provenance), then cranefmu.metrics, then the name."""
    if overrides and name in overrides:
        return str(overrides[name])
    try:
        from . import metrics as _m  # the lead's module; optional here
        reg = getattr(_m, "REGISTRY", None)
        if isinstance(reg, dict) and name in reg and getattr(reg[name], "unit", None) is not None:
            return str(reg[name].unit)
        for attr in ("UNITS", "METRIC_UNITS"):
            u = getattr(_m, attr, None)
            if isinstance(u, dict) and name in u:
                return str(u[name])
        reg = getattr(_m, "METRICS", None)
        if isinstance(reg, dict) and name in reg:
            u = getattr(reg[name], "unit", None) or (reg[name].get("unit") if isinstance(reg[name], dict) else None)
            if u is not None:
                return str(u)
    except Exception:  # noqa: BLE001 - a missing or different metrics module only loses the unit source
        pass
    n = name.lower()
    if "pressure" in n:
        return "Pa"
    if "torque" in n or "moment" in n:
        return "N.m"
    if "force" in n:
        return "N"
    if "flow" in n:
        return "m3/s"
    if "angle" in n:
        return "rad"
    if n.startswith("time") or n.endswith("_time") or "time_" in n or n.startswith(("rise", "stop")):
        return "s"
    if any(k in n for k in ("displacement", "deflection", "length", "position")):
        return "m"
    return ""


def display(unit: str) -> tuple[str, float]:
    return DISPLAY.get(unit, (unit, 1.0))


def _fmt(v, digits: int = 4) -> str:
    if v is None:
        return "–"
    try:
        v = float(v)
    except (TypeError, ValueError):
        return _esc(v)
    if not math.isfinite(v):
        return "–" if math.isnan(v) else ("∞" if v > 0 else "−∞")
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e6:
        return f"{v:.{max(0, digits - 1 - int(math.floor(math.log10(a))))}f}"
    return f"{v:.{digits - 1}e}"


def _pct(v, ref) -> float:
    try:
        v, ref = float(v), float(ref)
    except (TypeError, ValueError):
        return float("nan")
    if not (math.isfinite(v) and math.isfinite(ref)) or ref == 0:
        return float("nan")
    return (v - ref) / abs(ref) * 100.0


def _fmt_pct(p: float) -> str:
    return "" if not math.isfinite(p) else f"{p:+.2f} %".replace("-", "−")


# ----------------------------------------------------------------------------------------------- cases
def nominal_row(res: Results):
    """Row of the reference case: the case named by [report] nominal (default "nominal"), else None."""
    df = res.df
    name = str(res.report_cfg.get("nominal", "nominal"))
    hit = df[df["case_name"].astype(str) == name] if "case_name" in df.columns else df.iloc[0:0]
    return hit.iloc[0] if len(hit) else None


def variants(res: Results, param: str, nom) -> tuple[object | None, object | None]:
    """(minus, plus) rows where only ``param`` differs from the nominal case (lowest and highest value)."""
    df = res.df
    others = [p for p in res.params if p != param]
    mask = ~np.isclose(df[param].to_numpy(float), float(nom[param]), rtol=1e-9, atol=0)
    for p in others:
        mask &= np.isclose(df[p].to_numpy(float), float(nom[p]), rtol=1e-9, atol=0)
    sel = df[mask]
    lo = sel[sel[param] < float(nom[param])]
    hi = sel[sel[param] > float(nom[param])]
    minus = lo.loc[lo[param].idxmin()] if len(lo) else None
    plus = hi.loc[hi[param].idxmax()] if len(hi) else None
    return minus, plus


def _ok(row) -> bool:
    return row is not None and str(row["status"]) == "ok"


# ----------------------------------------------------------------------------------------------- page
class Report:
    def __init__(self, res: Results, out_dir: Path):
        self.res = res
        self.out_dir = out_dir
        self.name = _safe_name(res.name)
        # OUT/<name>_files: never the results folder itself (cranefmu run --out OUT/<name>)
        self.fig_dir = out_dir / f"{self.name}_files"
        self.parts: list[str] = []
        self.notes: list[str] = []
        self.figures: list[Path] = []
        self.tail: list[str] = []       # sections placed after the provenance (long tables)

    # -- helpers
    def units(self) -> dict:
        """[report] units over the units the runner recorded in the provenance ("metrics": {name: unit})."""
        pm = self.res.provenance.get("metrics")
        return {**(pm if isinstance(pm, dict) else {}), **(self.res.report_cfg.get("units", {}) or {})}

    def munit(self, m: str) -> tuple[str, str, float]:
        si = metric_unit(m, self.units())
        du, f = display(si)
        return si, du, f

    def note(self, text: str):
        self.notes.append(text)
        self.parts.append(f'<p class="note">{_esc(text)}</p>')

    def savefig(self, fig, stem: str, caption: str):
        import matplotlib.pyplot as plt
        self.fig_dir.mkdir(parents=True, exist_ok=True)
        path = self.fig_dir / f"{_safe_name(stem)}.png"
        fig.savefig(path, dpi=90, bbox_inches="tight")
        plt.close(fig)
        self.figures.append(path)
        rel = f"{self.fig_dir.name}/{path.name}"
        self.parts.append(f'<figure><img src="{_esc(rel)}" alt="{_esc(caption)}">'
                          f'<figcaption>{_esc(caption)}</figcaption></figure>')

    def table(self, header: list[str], rows: list[list[str]], left: int = 1, raw: bool = True, cls_rows=None) -> str:
        h = "".join(f'<th class="l">{c}</th>' if i < left else f"<th>{c}</th>" for i, c in enumerate(header))
        body = []
        for k, r in enumerate(rows):
            cls = f' class="{cls_rows[k]}"' if cls_rows and cls_rows[k] else ""
            body.append(f"<tr{cls}>" + "".join(f'<td class="l">{c}</td>' if i < left else f"<td>{c}</td>"
                                               for i, c in enumerate(r)) + "</tr>")
        return f"<table><thead><tr>{h}</tr></thead><tbody>{''.join(body)}</tbody></table>"

    # -- sections
    def provenance(self):
        p = self.res.provenance
        s = self.res.study.get("study", {})
        rows = []
        for k in ("study", "study_file", "git_commit", "created", "python"):
            if k in p:
                rows.append([_esc(k), f"<code>{_esc(p[k])}</code>"])
        for k, v in p.items():
            if k in ("study", "study_file", "git_commit", "created", "python", "fmu_guids", "master", "versions",
                     "metrics"):
                continue
            rows.append([_esc(k), f"<code>{_esc(json.dumps(v) if isinstance(v, (dict, list)) else v)}</code>"])
        self.parts.append("<h2>Provenance</h2>")
        if s.get("description"):
            self.parts.append(f"<p>{_esc(s['description'])}</p>")
        if not p:
            self.note("results.parquet carries no cranefmu provenance metadata")
        blocks = ["<div><h3>Study</h3>" + self.table(["item", "value"], rows, left=2) + "</div>"]
        if p.get("fmu_guids"):
            g = p["fmu_guids"]
            items = g.items() if isinstance(g, dict) else enumerate(g)
            blocks.append("<div><h3>FMU GUIDs</h3>" + self.table(
                ["FMU", "GUID"], [[_esc(k), f"<code>{_esc(v)}</code>"] for k, v in items], left=2) + "</div>")
        for key, title in (("master", "Master settings"), ("versions", "Versions")):
            if isinstance(p.get(key), dict) and p[key]:
                blocks.append(f"<div><h3>{title}</h3>" + self.table(
                    ["setting", "value"],
                    [[_esc(k), f"<code>{_esc(json.dumps(v) if isinstance(v, (dict, list)) else v)}</code>"]
                     for k, v in p[key].items()], left=2) + "</div>")
        self.parts.append('<div class="row">' + "".join(blocks) + "</div>")

    def summary(self):
        p, df = self.res.provenance, self.res.df
        n_ok = int((df["status"].astype(str) == "ok").sum())
        m = p.get("master", {}) if isinstance(p.get("master"), dict) else {}
        bits = [f"{len(df)} cases ({n_ok} ok, {len(df) - n_ok} failed)"]
        if m:
            bits.append(f"{_esc(m.get('scheme', ''))}, step {_esc(m.get('step', ''))} s, stop {_esc(m.get('stop_time', ''))} s, "
                        f"path {_esc(m.get('path', ''))}")
        if p.get("git_commit"):
            bits.append(f"commit <code>{_esc(str(p['git_commit'])[:12])}</code>")
        if p.get("created"):
            bits.append(f"run {_esc(p['created'])}")
        self.parts.append(f"<p>{'; '.join(bits)}. Provenance in full at the end of the page.</p>")

    def results_table(self):
        res, df = self.res, self.res.df
        nom = nominal_row(res)
        self.parts.append("<h2>Results</h2>")
        pct = (f"below each value its % change against the nominal case <code>{_esc(nom['case_name'])}</code>"
               if nom is not None else "no nominal case, so no % change")
        if len(df) > TRANSPOSE_MAX_CASES:
            self.parts.append("<p>Statistics of each metric over the ok cases, in display units. The table of every "
                              f"case is at the end of the page ({pct}; failed cases shaded).</p>")
        else:
            self.parts.append(f"<p>Metrics in display units; {pct}.</p>")
        header = ["case", "name", *[f"<code>{_esc(p)}</code>" for p in res.params], "status"]
        for m in res.metrics:
            _, du, _ = self.munit(m)
            header.append(f"{_esc(m)}" + (f" [{_esc(du)}]" if du else ""))
        if "wall_time" in df.columns:
            header.append("wall time [s]")
        rows, cls = [], []
        for _, r in df.iterrows():
            row = [_esc(int(r["case"])), _esc(r.get("case_name", "")), *[_fmt(r[p], 6) for p in res.params],
                   _esc(r["status"])]
            for m in res.metrics:
                _, _, f = self.munit(m)
                cell = _fmt(r[m] * f if r[m] is not None else None)
                if nom is not None and int(r["case"]) != int(nom["case"]) and _ok(r) and _ok(nom):
                    cell += f'<br><span class="pct">{_fmt_pct(_pct(r[m], nom[m]))}</span>'
                row.append(cell)
            if "wall_time" in df.columns:
                row.append(_fmt(r["wall_time"], 3))
            rows.append(row)
            cls.append("" if str(r["status"]) == "ok" else "fail")
        if len(df) > TRANSPOSE_MAX_CASES:
            ok = df[df["status"].astype(str) == "ok"]
            st_rows = []
            for m in res.metrics:
                _, du, f = self.munit(m)
                v = ok[m].to_numpy(float) * f
                v = v[np.isfinite(v)]
                nv = float(nom[m]) * f if (nom is not None and _ok(nom)) else float("nan")
                st_rows.append([_esc(m) + (f" [{_esc(du)}]" if du else ""), _fmt(nv),
                                *([_fmt(q) for q in (v.min(), np.percentile(v, 5), np.median(v), np.percentile(v, 95), v.max())]
                                  if len(v) else ["–"] * 5), str(len(v))])
            self.parts.append(self.table(["metric", "nominal", "min", "5 %", "median", "95 %", "max", "cases"], st_rows))
            self.parts.append("<p>Every case is listed at the end of the page.</p>")
            self.tail.append("<h2>All cases</h2>" + '<div class="scroll">'
                             + self.table(header, rows, left=2, cls_rows=cls) + "</div>")
            return
        if len(df) <= TRANSPOSE_MAX_CASES:
            # few cases: one column per case, one row per parameter, status and metric
            tr = [[header[0], *[r[0] for r in rows]]]
            tr += [[header[k], *[r[k] for r in rows]] for k in range(1, len(header))]
            table = self.table(tr[0], tr[1:], left=1)
        else:
            table = self.table(header, rows, left=2, cls_rows=cls)
        self.parts.append('<div class="scroll">' + table + "</div>")

    def metric_legend(self):
        """Name, unit and definition of every metric (cranefmu.metrics)."""
        try:
            from .metrics import REGISTRY
        except Exception:  # noqa: BLE001 - the page only loses the definitions
            REGISTRY = {}
        rows = []
        for m in self.res.metrics:
            si, du, _ = self.munit(m)
            d = getattr(REGISTRY.get(m), "description", "")
            rows.append([_esc(m), _esc(du), _esc(si), _esc(d)])
        if rows:
            self.parts.append("<h3>Metrics</h3>" + self.table(["metric", "shown in", "SI unit", "definition"], rows, left=4))

    def failures(self):
        df = self.res.df
        bad = df[df["status"].astype(str) != "ok"]
        self.parts.append("<h2>Failed cases</h2>")
        if not len(bad):
            self.parts.append("<p>None: every case finished.</p>")
            return
        self.parts.append(self.table(["case", "name", "status", "message"],
                                     [[_esc(int(r["case"])), _esc(r.get("case_name", "")), _esc(r["status"]),
                                       f'<span style="white-space:pre-wrap">{_esc(r.get("message", ""))}</span>']
                                      for _, r in bad.iterrows()], left=4))

    # -- figures
    def figure_kinds(self) -> list[str]:
        kinds = [str(k) for k in self.res.report_cfg.get("figures", [])]
        vtype = str(self.res.study.get("variations", {}).get("type", ""))
        if vtype in AUTO_SCATTER_TYPES and "scatter" not in kinds and self.res.params:
            kinds.append("scatter")
        if self.res.sobol is not None and "sobol" not in kinds:
            kinds.append("sobol")
        return kinds

    def figures_section(self):
        kinds = self.figure_kinds()
        if not kinds:
            return
        self.parts.append("<h2>Figures</h2>")
        for k in kinds:
            fn = FIGURES.get(k)
            if fn is None:
                self.note(f"unknown figure kind {k!r} in [report] figures (known: {', '.join(sorted(FIGURES))})")
                continue
            try:
                fn(self, self.res.report_cfg.get(k, {}) or {}, (self.res.report_cfg.get("paper", {}) or {}).get(k, {}) or {})
            except _Skip as e:
                self.note(f"{k}: {e}")

    def render(self) -> str:
        s = self.res.study.get("study", {})
        title = s.get("title") or self.res.name
        self.parts.insert(0, f"<h1>{_esc(title)}</h1><p>Study <code>{_esc(self.res.name)}</code>"
                             + (f", seed {_esc(s['seed'])}" if s.get("seed") else "") + "</p>")
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                f"<title>{_esc(title)}</title><style>{CSS}</style></head><body>\n"
                + "\n".join(self.parts) + "\n</body></html>\n")


class _Skip(Exception):
    """Aliases (the names the seed-000..002 study files use): ``seed001_strategy_table`` = ``seed001_strategies``,
``seed002_rotary_cases`` = ``seed002_rotary``, ``seed000_acceleration_velocity`` = ``seed000_acc_vs_vel``; the
options and seed values are then read from ``[report.<alias>]`` and ``[report.paper.<alias>]``.

A figure that cannot be drawn from these results (named in a note on the page)."""


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


# ---- seed 003, Figs. 15-17
def fig_seed003(rep: Report, cfg: dict, paper: dict):
    res = rep.res
    plt = _plt()
    nom = nominal_row(res)
    if nom is None:
        raise _Skip("no nominal case")
    params = [p for p in cfg.get("parameters", SEED003_PARAMS) if p in res.params]
    if not params:
        raise _Skip(f"none of the parameters {cfg.get('parameters', SEED003_PARAMS)} is varied")
    ch = {**SEED003_CHANNELS, **(cfg.get("channels", {}) or {})}
    panels = [("angle", "a) Angle of the boom", "deg", 180 / math.pi),
              ("angular_velocity", "b) Angle velocity of the boom", "deg/s", 180 / math.pi),
              ("cap_pressure", "c) The pressure in piston chamber", "MPa", 1e-6),
              ("joint_a_force", "d) The constraint force of joint A", "kN", 1e-3)]
    colors = {"minus": "C0", "nominal": "k", "plus": "C3"}
    comp_rows = []
    rep.parts.append("<h3>Seed 003, Figs. 15–17: model against the seed</h3>")
    at_table = len(rep.parts)
    for p in params:
        minus, plus = variants(res, p, nom)
        pp = paper.get(p, {}) or {}
        fig_label = pp.get("figure", SEED003_FIGS.get(p, ""))
        pct = {k: (_pct(r[p], nom[p]) if r is not None else float("nan")) for k, r in (("minus", minus), ("plus", plus))}
        rows = [("nominal", nom, "nominal")]
        for k, r in (("minus", minus), ("plus", plus)):
            if r is not None:
                rows.append((k, r, f"{p.split('.')[-1]} {_fmt_pct(pct[k]).replace(' ', '')}"))
        traces = {k: (res.trace(r) if _ok(r) else None) for k, r, _ in rows}
        fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))
        have = False
        for ax, (key, title, unit, f) in zip(axs.flat, panels):
            for k, r, lab in rows:
                t = traces[k]
                if t is None or ch[key] not in t.columns:
                    continue
                have = True
                ax.plot(t["time"], t[ch[key]] * f, color=colors[k], lw=1.1, ls="-" if k == "nominal" else "--",
                        label=f"{lab} (case {int(r['case'])})")
            ax.set_title(title, fontsize=10)
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"{ch[key]} [{unit}]")
            ax.grid(alpha=0.3)
        # the seed's values, marked in the variant's colour
        for k, idx in (("minus", 0), ("plus", 1)):
            lab = f"seed {fig_label} {'−' if k == 'minus' else '+'}{abs(pct[k]):.0f} %" if math.isfinite(pct[k]) else f"seed {k}"
            v = pp.get("time_to_vertical")
            if isinstance(v, list):
                axs[0, 0].plot([v[idx]], [90.0], marker="v", ms=10, color=colors[k], ls="none", mec="k",
                               label=f"{lab}: {v[idx]:g} s to vertical")
            v = pp.get("cap_pressure_peak")
            if isinstance(v, list):
                axs[1, 0].axhline(v[idx] * 1e-6, color=colors[k], ls=":", lw=1.5,
                                  label=f"{lab}: peak {v[idx] * 1e-6:g} MPa")
            v = pp.get("joint_a_force_liftoff")
            if isinstance(v, list):
                axs[1, 1].plot([0.0], [v[idx] * 1e-3], marker="D", ms=8, color=colors[k], ls="none", mec="k",
                               label=f"{lab}: initial {v[idx] * 1e-3:g} kN")
        for ax in axs.flat:
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7, loc="best")
        fig.suptitle(f"{fig_label}: the effect of {p} on the system response (model lines, seed marks)", fontsize=11)
        fig.tight_layout()
        if not have:
            plt.close(fig)
            rep.note(f"seed003_fig15_17 {p}: no traces with {sorted(set(ch.values()))} (traces/<case>.parquet); "
                     "the table below still compares the metrics")
        else:
            rep.savefig(fig, f"seed003_{p}", f"{fig_label} form: boom angle, angular velocity, cap pressure and "
                                             f"joint-A force versus time for {p} at nominal and ±; seed values marked")
        # comparison rows
        for m in [k for k in pp if k != "figure"]:      # the metrics the seed reports, in its order
            si, du, f = rep.munit(m)
            vals = [float(r[m]) if (r is not None and _ok(r) and m in res.df.columns) else float("nan")
                    for r in (minus, nom, plus)]
            model_span = _pct(vals[2], vals[0])
            pv = pp.get(m)
            if isinstance(pv, list):
                paper_span = _pct(pv[1], pv[0])
                ptxt = [_fmt(pv[0] * f), _fmt(pv[1] * f), _fmt_pct(paper_span)]
                sign_p = np.sign(paper_span)
            elif isinstance(pv, str):
                ptxt = ["", "", _esc(pv)]
                sign_p = {"increases": 1, "decreases": -1, "same": 0}.get(pv, None)
            else:
                ptxt, sign_p = ["", "", ""], None
            if sign_p is None or not math.isfinite(model_span):
                agree = ""
            elif sign_p == 0:
                agree = ('<span class="agree">≈ same</span>' if abs(model_span) < 2.0
                         else f'<span class="disagree">changes {_fmt_pct(model_span)}</span>')
            elif np.sign(model_span) == sign_p:
                agree = '<span class="agree">same sign</span>'
            else:
                agree = '<span class="disagree">opposite sign</span>'
            comp_rows.append([f"<code>{_esc(p)}</code> ({_esc(fig_label)})", _esc(m) + (f" [{_esc(du)}]" if du else ""),
                              *[_fmt(v * f) for v in vals], _fmt_pct(model_span), *ptxt, agree])
    tables = ["<p>Change from −x % to +x % relative to the −x % value, for the model and the seed "
              "(the seed gives the values at the two ends of each variation).</p>",
              rep.table(["parameter", "metric", "model −", "model nominal", "model +", "model change",
                         "seed −", "seed +", "seed change", "trend"], comp_rows, left=2)]
    # ranges over all variants against the seed's ranges
    rng = []
    for m in res.metrics:
        pvals = [v for p in params for v in ((paper.get(p, {}) or {}).get(m) or []) if isinstance(v, (int, float))]
        if not pvals:
            continue
        _, du, f = rep.munit(m)
        ok = res.df[res.df["status"].astype(str) == "ok"][m].to_numpy(float)
        ok = ok[np.isfinite(ok)]
        rng.append([_esc(m) + (f" [{_esc(du)}]" if du else ""),
                    f"{_fmt(ok.min() * f)} – {_fmt(ok.max() * f)}" if len(ok) else "–",
                    f"{_fmt(min(pvals) * f)} – {_fmt(max(pvals) * f)}"])
    if rng:
        tables.append("<h4>Ranges over all variants</h4>" + rep.table(["metric", "model", "seed"], rng))
    rep.parts[at_table:at_table] = tables


# ---- seed 001 strategies / seed 002 rotary cases
def _trace_display(name: str, scale: dict, labels: dict, units: dict) -> tuple[float, str]:
    """Display factor and axis label of a trace channel: [report.<kind>] scale/labels, else from its unit
    ([report] units or the name: rad -> deg, N -> kN, Pa -> MPa, ...)."""
    si = str(units.get(name)) if name in units else ("s" if name == "time" else metric_unit(name))
    if name.endswith((".speed", ".angular_velocity")) and not si:
        si = "rad/s"
    du, f = display(si)
    f = float(scale.get(name, f))
    return f, str(labels.get(name, f"{name} [{du}]" if du and name not in scale else name))


def _case_comparison(rep: Report, cfg: dict, paper: dict, title: str, default_channels: list[str], kind: str,
                     default_x: str = "time", default_panels: str = "channel"):
    res, df = rep.res, rep.res.df
    plt = _plt()
    pcases = paper.get("cases", {}) or {}
    names = [str(n) for n in cfg.get("cases", list(df["case_name"].astype(str)))]
    rows_by = {str(r["case_name"]): r for _, r in df.iterrows()}
    missing = [n for n in names if n not in rows_by]
    if missing:
        rep.note(f"{kind}: cases {missing} are not in the results")
    names = [n for n in names if n in rows_by]
    if not names:
        raise _Skip("no case to compare")
    # the metrics with a seed value (all of the study's when the seed gives none), in the study's order
    pmetrics = list(dict.fromkeys(m for c in pcases.values() for m in c if m != "label"))
    if "metrics" in cfg:
        metrics = [str(m) for m in cfg["metrics"]]
    elif pmetrics:
        metrics = [m for m in res.metrics if m in pmetrics] + [m for m in pmetrics if m not in res.metrics]
    else:
        metrics = list(res.metrics)
    label = {n: str((pcases.get(n, {}) or {}).get("label", n)) for n in names}
    header = ["metric"]
    for n in names:
        header += [f"{_esc(label[n])} model", f"{_esc(label[n])} seed", "Δ"]
    rows = []
    for m in metrics:
        _, du, f = rep.munit(m)
        row = [_esc(m) + (f" [{_esc(du)}]" if du else "")]
        for n in names:
            r = rows_by[n]
            mv = float(r[m]) if (m in df.columns and _ok(r)) else float("nan")
            pv = (pcases.get(n, {}) or {}).get(m)
            row += [_fmt(mv * f), _fmt(pv * f) if isinstance(pv, (int, float)) else "–",
                    _fmt_pct(_pct(mv, pv)) if isinstance(pv, (int, float)) else ""]
        rows.append(row)
    rep.parts.append(f"<h3>{_esc(title)}</h3>")
    rep.parts.append(rep.table(header, rows))
    # bars for every metric with a seed value
    bm = [m for m in metrics if any(isinstance((pcases.get(n, {}) or {}).get(m), (int, float)) for n in names)]
    if bm:
        ncol = min(3, len(bm))
        nrow = math.ceil(len(bm) / ncol)
        fig, axs = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
        x = np.arange(len(names))
        for ax, m in zip(axs.flat, bm):
            _, du, f = rep.munit(m)
            mv = [float(rows_by[n][m]) * f if (m in df.columns and _ok(rows_by[n])) else np.nan for n in names]
            pv = [float((pcases.get(n, {}) or {}).get(m, np.nan)) * f for n in names]
            ax.bar(x - 0.2, mv, 0.4, label="model", color="C0")
            ax.bar(x + 0.2, pv, 0.4, label="seed", color="C1", hatch="//", edgecolor="k")
            ax.set_xticks(x, [label[n] for n in names], fontsize=8)
            ax.set_title(f"{m}" + (f" [{du}]" if du else ""), fontsize=9)
            ax.grid(axis="y", alpha=0.3)
            ax.legend(fontsize=7)
        for ax in list(axs.flat)[len(bm):]:
            ax.set_visible(False)
        fig.tight_layout()
        rep.savefig(fig, f"{kind}_bars", f"{title}: model (solid) beside the seed's values (hatched)")
    # trace panels
    channels = list(cfg.get("channels", default_channels))
    traces = [res.trace(rows_by[n]) if _ok(rows_by[n]) else None for n in names]
    absent = [c for c in channels if not any(t is not None and c in t.columns for t in traces)]
    if channels and absent:
        rep.note(f"{kind}: no case has the trace channels {absent}")
        channels = [c for c in channels if c not in absent]
    if channels:
        xname = str(cfg.get("x", default_x))
        scale = cfg.get("scale", {}) or {}
        labels = cfg.get("labels", {}) or {}
        units = rep.res.report_cfg.get("units", {}) or {}
        xf, xl = _trace_display(xname, scale, labels, units)
        by_case = str(cfg.get("panels", default_panels)) == "case"
        outer = names if by_case else channels
        fig, axs = plt.subplots(len(outer), 1, figsize=(10, (3.4 if by_case else 2.8) * len(outer)), squeeze=False)
        have = False
        pts_all = paper.get("points", {}) or {}
        for ax, o in zip(axs[:, 0], outer):
            # one panel per channel with a line per case, or (the seed-001 Fig. 7 form) one per case
            pairs = ([(o, c, f"C{k}", cl_) for k, c in enumerate(channels) for cl_ in [c]] if by_case else
                     [(n, o, f"C{k}", label[n]) for k, n in enumerate(names)])
            for n, c, colour, lab in pairs:
                cf, _ = _trace_display(c, scale, labels, units)
                t = res.trace(rows_by[n]) if _ok(rows_by[n]) else None
                if t is not None and c in t.columns and xname in t.columns:
                    have = True
                    ax.plot(t[xname] * xf, t[c] * cf, color=colour, lw=1.1, label=lab)
                pts = (pts_all.get(n, {}) or {}).get(c)      # the seed's values read at given abscissae
                if pts:
                    P = np.asarray(pts, float).reshape(-1, 2)
                    ax.plot(P[:, 0] * xf, P[:, 1] * cf, "D", ms=7, color=colour, mec="k", ls="none",
                            label=f"seed: {lab}")
            if by_case:
                du = {display(metric_unit(c))[0] for c in channels}
                ax.set_title(label[o], fontsize=10)
                ax.set_ylabel(f"[{du.pop()}]" if len(du) == 1 else "value", fontsize=8)
            else:
                ax.set_ylabel(_trace_display(o, scale, labels, units)[1], fontsize=8)
            ax.set_xlabel(xl)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7)
        fig.tight_layout()
        if have:
            rep.savefig(fig, f"{kind}_traces", f"{title}: {', '.join(channels)} versus {xname} per case")
        else:
            plt.close(fig)
            rep.note(f"{kind}: no traces with {channels} and {xname!r}")


def fig_seed001(rep: Report, cfg: dict, paper: dict):
    _case_comparison(rep, cfg, paper, "Seed 001: retraction strategies 1–3 (hinge forces versus mast angle, Fig. 7)",
                     ["hingeA.signed_force", "hingeB.force", "hingeC.signed_force", "hingeD.signed_force"],
                     "seed001_strategies", default_x="mast.angle", default_panels="case")


def fig_seed002_rotary(rep: Report, cfg: dict, paper: dict):
    _case_comparison(rep, cfg, paper, "Seed 002: rotary cases 1–3 (Figs. 7–8)",
                     ["slewing.speed", "boom.tip_displacement", "motor.torque"], "seed002_rotary")


# ---- seed 002, Fig. 10
def fig_seed002_fig10(rep: Report, cfg: dict, paper: dict):
    res, df = rep.res, rep.res.df
    plt = _plt()
    x = cfg.get("x") or (res.params[0] if len(res.params) == 1 else None)
    if x is None and _first_input(res):
        x = f"input:{_first_input(res)}"            # the commanded value of each case's input table
    if x is None:
        raise _Skip("no x (set [report.seed002_fig10] x)")
    metric = cfg.get("metric") or next((m for m in res.metrics if "tip" in m), None)
    if metric is None or metric not in df.columns:
        raise _Skip(f"metric {metric!r} not found (set [report.seed002_fig10] metric)")
    xs, ys = float(cfg.get("x_scale", 1.0)), float(cfg.get("y_scale", 1.0))
    ok = df[df["status"].astype(str) == "ok"]
    X, Y = _column(ok, x, res), ok[metric].to_numpy(float)
    o = np.argsort(X)
    X, Y = X[o], Y[o]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(X * xs, Y * ys, "o-", color="C0", label="model")
    txt = ""
    if len(X) >= 2:
        k, b = np.polyfit(X, Y, 1)
        r2 = 1.0 - np.sum((Y - (k * X + b)) ** 2) / max(np.sum((Y - Y.mean()) ** 2), 1e-300)
        xx = np.linspace(X.min(), X.max(), 50)
        ax.plot(xx * xs, (k * xx + b) * ys, ":", color="C0",
                label=f"fit {k * ys / xs:.4g}·x {'+' if b >= 0 else '−'} {abs(b) * ys:.4g}, R² = {r2:.4f}")
        txt = f"Least-squares line: slope {k:.6g} (SI), intercept {b:.6g}, R² = {r2:.5f}."
    pts = paper.get("points")
    if pts:
        P = np.asarray(pts, float)
        ax.plot(P[:, 0] * xs, P[:, 1] * ys, "s", color="C1", mec="k", label="seed 002, Fig. 10")
    ax.set_xlabel(cfg.get("x_label", x))
    ax.set_ylabel(cfg.get("y_label", metric))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Maximum boom tip displacement with different rotary speeds (seed 002, Fig. 10 form)", fontsize=10)
    rep.parts.append("<h3>Seed 002, Fig. 10</h3>")
    rep.savefig(fig, "seed002_fig10", f"{metric} versus {x}")
    if paper.get("statement"):
        txt += f" Seed: “{paper['statement']}”"
    rep.parts.append(f"<p>{_esc(txt)}</p>")


# ---- seed 000, acceleration versus velocity
def _input_value(spec, field: str | None) -> float:
    """A number from one case's input-table definition: a [[t, v], ...] table -> its largest |v| (the
    plateau of a step command); a {trapezoid = {rate, ramp, ...}} -> rate, ramp, or rate/ramp for
    "acceleration"."""
    if isinstance(spec, dict) and "trapezoid" in spec:
        tz = spec["trapezoid"]
        if field in (None, "rate"):
            return float(tz["rate"])
        if field == "acceleration":
            return float(tz["rate"]) / float(tz["ramp"])
        return float(tz[field])
    if isinstance(spec, list) and field is None:
        return float(np.max(np.abs(np.asarray(spec, float)[:, 1])))
    raise _Skip(f"cannot read {field!r} from the input table {spec!r}")


def _first_input(res: Results) -> str | None:
    for c in res.study.get("cases", []) or []:
        for k in (c.get("input_tables") or {}):
            return str(k)
    return None


def _column(df, expr: str, res: Results | None = None):
    """Values of ``expr`` for the rows of ``df``: a results column, ``"a/b"`` (two columns divided), or
    ``"input:NAME[.field]"``, read from each case's input table NAME in the study file's [[cases]]."""
    if expr in df.columns:
        return df[expr].to_numpy(float)
    if expr.startswith("input:") and res is not None:
        name, field = expr[6:], None
        cases = {str(c.get("name")): c for c in res.study.get("cases", []) or []}
        out = []
        for cn in df["case_name"].astype(str):
            tables = (cases.get(cn, {}) or {}).get("input_tables") or {}
            key = name if name in tables else None
            if key is None and "." in name:
                base, fld = name.rsplit(".", 1)
                if base in tables:
                    key, field = base, fld
            if key is None:
                raise _Skip(f"case {cn!r} has no input table {name!r}")
            out.append(_input_value(tables[key], field))
        return np.asarray(out, float)
    if "/" in expr:
        a, b = expr.split("/", 1)
        if a in df.columns and b in df.columns:
            return df[a].to_numpy(float) / df[b].to_numpy(float)
    raise _Skip(f"column {expr!r} not found")


def _mode(v: np.ndarray) -> float:
    r = np.round(v, 12)
    vals, counts = np.unique(r, return_counts=True)
    return float(vals[np.argmax(counts)])


def fig_seed000(rep: Report, cfg: dict, paper: dict):
    res, df = rep.res, rep.res.df
    plt = _plt()
    first = _first_input(res)
    a_expr = cfg.get("acceleration") or (f"input:{first}.acceleration" if first else None)
    v_expr = cfg.get("velocity") or (f"input:{first}.rate" if first else None)
    if not a_expr or not v_expr:
        raise _Skip("set [report.seed000_acc_vs_vel] acceleration and velocity (columns, \"a/b\" or \"input:NAME.field\")")
    ok = df[df["status"].astype(str) == "ok"]
    acc, vel = _column(ok, a_expr, res), _column(ok, v_expr, res)
    a_ref, v_ref = _mode(acc), _mode(vel)
    s_acc = np.isclose(vel, v_ref, rtol=1e-9)          # equal speed: the acceleration varies
    s_vel = np.isclose(acc, a_ref, rtol=1e-9)          # equal acceleration: the speed varies
    ref = s_acc & s_vel
    if not ref.any() or s_acc.sum() < 2 or s_vel.sum() < 2:
        raise _Skip("needs a reference case shared by an equal-speed and an equal-acceleration series of >= 2 cases")
    i_ref = int(np.nonzero(ref)[0][0])
    metrics = [m for m in cfg.get("metrics", res.metrics) if m in ok.columns]
    fig, axs = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.8), squeeze=False)
    rows, verdicts = [], []
    for ax, m in zip(axs[0], metrics):
        y = ok[m].to_numpy(float)
        y0 = y[i_ref]
        for sel, xv, x0, lab, c in ((s_acc, acc, a_ref, "acceleration (equal speed)", "C3"),
                                    (s_vel, vel, v_ref, "velocity (equal acceleration)", "C0")):
            o = np.argsort(xv[sel])
            ax.plot(xv[sel][o] / x0, y[sel][o] / y0, "o-", color=c, label=lab)
        ax.set_xlabel("parameter / reference")
        ax.set_ylabel(f"{m} / reference")
        ax.set_title(m, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        spread = {}
        for key, sel, xv in (("acceleration", s_acc, acc), ("velocity", s_vel, vel)):
            ys, xsel = np.abs(y[sel]), np.abs(xv[sel])
            spread[key] = (ys.max() / ys.min() if ys.min() > 0 else float("inf"), xsel.max() / xsel.min())
        # sensitivity per factor of parameter change: log(y spread) / log(x spread)
        el = {k: (math.log(s[0]) / math.log(s[1]) if s[1] > 1 and math.isfinite(s[0]) else float("nan"))
              for k, s in spread.items()}
        more = "acceleration" if el["acceleration"] > el["velocity"] else "velocity"
        verdicts.append(more)
        rows.append([_esc(m), _fmt(spread["acceleration"][0]), _fmt(spread["acceleration"][1]), _fmt(el["acceleration"]),
                     _fmt(spread["velocity"][0]), _fmt(spread["velocity"][1]), _fmt(el["velocity"]), _esc(more)])
    fig.suptitle("Seed 000: luffing acceleration against luffing velocity", fontsize=10)
    fig.tight_layout()
    rep.parts.append("<h3>Seed 000: acceleration versus velocity</h3>")
    rep.savefig(fig, "seed000_acc_vs_vel", "each metric relative to the reference case, against the varied "
                                           "parameter relative to its reference value")
    rep.parts.append("<p>Sensitivity = ln(max/min of the metric) / ln(max/min of the varied quantity) within "
                     "each series (1: proportional, 0: no effect).</p>")
    rep.parts.append(rep.table(["metric", "acc. series: metric max/min", "acceleration max/min", "sensitivity",
                                "vel. series: metric max/min", "velocity max/min", "sensitivity", "more sensitive to"],
                               rows))
    exp = paper.get("more_sensitive_to")
    if paper.get("statement") or exp:
        s = f"Seed: “{paper.get('statement', '')}”" if paper.get("statement") else "Seed:"
        if exp:
            n = sum(v == exp for v in verdicts)
            cls = "agree" if n == len(verdicts) else "disagree"
            s += f' <span class="{cls}">{n} of {len(verdicts)} metrics more sensitive to {_esc(exp)}</span>'
        rep.parts.append(f"<p>{s}</p>")


# ---- Sobol indices
def fig_sobol(rep: Report, cfg: dict, paper: dict):
    s = rep.res.sobol
    plt = _plt()
    if s is None:
        raise _Skip("no sobol.parquet in the results directory")
    rep.parts.append("<h3>Sobol indices</h3><p>First-order (S1) and total (ST) indices with their confidence "
                     "half-widths; parameters ranked by ST.</p>")
    # overview: total index of every parameter for every metric, parameters ranked by their largest ST
    ms = list(dict.fromkeys(s["metric"].astype(str)))
    st = {(str(r["metric"]), str(r["parameter"])): (float(r["ST"]), float(r["ST_conf"])) for _, r in s.iterrows()}
    ps = list(dict.fromkeys(s["parameter"].astype(str)))
    ps.sort(key=lambda q: -max(st.get((m, q), (0.0, 0.0))[0] for m in ms))
    rep.parts.append("<h4>Ranking: total index ST (± confidence) per metric</h4>" + rep.table(
        ["rank", "parameter", *[_esc(m) for m in ms]],
        [[str(i + 1), f"<code>{_esc(q)}</code>",
          *[(f"{_fmt(st[(m, q)][0], 3)} ± {_fmt(st[(m, q)][1], 2)}" if (m, q) in st else "–") for m in ms]]
         for i, q in enumerate(ps)], left=2))
    for m in list(dict.fromkeys(s["metric"].astype(str))):
        d = s[s["metric"].astype(str) == m].sort_values("ST", ascending=False)
        fig, ax = plt.subplots(figsize=(max(5.0, 0.9 * len(d) + 2), 3.6))
        x = np.arange(len(d))
        ax.bar(x - 0.2, d["S1"], 0.4, yerr=d["S1_conf"], capsize=3, label="S1", color="C0")
        ax.bar(x + 0.2, d["ST"], 0.4, yerr=d["ST_conf"], capsize=3, label="ST", color="C1")
        ax.set_xticks(x, list(d["parameter"].astype(str)), rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("Sobol index")
        ax.set_title(f"{m}", fontsize=10)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        rep.savefig(fig, f"sobol_{m}", f"Sobol indices of {m}")
        rep.parts.append(rep.table(["rank", "parameter", "S1", "± S1", "ST", "± ST"],
                                   [[str(i + 1), f"<code>{_esc(r['parameter'])}</code>", _fmt(r["S1"], 3),
                                     _fmt(r["S1_conf"], 2), _fmt(r["ST"], 3), _fmt(r["ST_conf"], 2)]
                                    for i, (_, r) in enumerate(d.iterrows())], left=2))


# ---- generic scatter
def fig_scatter(rep: Report, cfg: dict, paper: dict):
    res, df = rep.res, rep.res.df
    plt = _plt()
    params = [p for p in cfg.get("parameters", res.params) if p in df.columns]
    metrics = [m for m in cfg.get("metrics", res.metrics) if m in df.columns]
    if not params or not metrics:
        raise _Skip("no parameter or metric to scatter")
    ok = df[df["status"].astype(str) == "ok"]
    rep.parts.append("<h3>Metrics against the sampled parameters</h3>")
    for m in metrics:
        _, du, f = rep.munit(m)
        ncol = min(4, len(params))
        nrow = math.ceil(len(params) / ncol)
        fig, axs = plt.subplots(nrow, ncol, figsize=(3.3 * ncol, 2.8 * nrow), squeeze=False)
        for ax, p in zip(axs.flat, params):
            ax.plot(ok[p], ok[m] * f, ".", ms=4, alpha=0.7)
            ax.set_xlabel(p, fontsize=8)
            ax.set_ylabel(f"{m}" + (f" [{du}]" if du else ""), fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
        for ax in list(axs.flat)[len(params):]:
            ax.set_visible(False)
        fig.tight_layout()
        rep.savefig(fig, f"scatter_{m}", f"{m} against each varied parameter ({len(ok)} ok cases)")


FIGURES = {
    "seed003_fig15_17": fig_seed003,
    "seed001_strategies": fig_seed001,
    "seed002_rotary": fig_seed002_rotary,
    "seed002_fig10": fig_seed002_fig10,
    "seed000_acc_vs_vel": fig_seed000,
    "sobol": fig_sobol,
    # names used by the study files of seeds 000-002
    "seed001_strategy_table": fig_seed001,
    "seed002_rotary_cases": fig_seed002_rotary,
    "seed000_acceleration_velocity": fig_seed000,
    "scatter": fig_scatter,
}


# ----------------------------------------------------------------------------------------------- entry points
def build_report(results_dir: str | Path, out_dir: str | Path = "docs/studies") -> Report:
    res = load_results(results_dir)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rep = Report(res, out)
    if rep.fig_dir.exists():            # figures of an earlier report of the same study
        if (rep.fig_dir / "results.parquet").exists() or (rep.fig_dir / "cases").exists():
            raise ValueError(f"{rep.fig_dir} holds study results, not report figures: choose another --out")
        shutil.rmtree(rep.fig_dir)
    rep.summary()
    rep.results_table()
    rep.failures()
    rep.figures_section()
    rep.metric_legend()
    rep.provenance()
    rep.parts.extend(rep.tail)
    page = out / f"{rep.name}.html"
    page.write_text(rep.render(), encoding="utf-8")
    rep.page = page
    for n in rep.notes:
        print(f"cranefmu report: note: {n}", file=sys.stderr)
    return rep


def write_report(results_dir: str | Path, out_dir: str | Path = "docs/studies") -> Path:
    """Write OUT/<study name>.html (figures in OUT/<study name>_files/) from a results directory; return the page."""
    return build_report(results_dir, out_dir).page


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cranefmu report", description=__doc__.split("\n\n")[0])
    ap.add_argument("results_dir", help="results directory written by `cranefmu run`")
    ap.add_argument("--out", default="docs/studies", help="output directory (default docs/studies)")
    ap.add_argument("--screenshot", metavar="PNG", help="also save a headless-Chromium screenshot of the page")
    a = ap.parse_args(argv)
    page = write_report(a.results_dir, a.out)
    print(page)
    if a.screenshot:
        from .report_browser import screenshot
        print(screenshot(page, a.screenshot))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
