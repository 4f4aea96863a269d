"""cranefmu.report: the static study pages, checked in headless Chromium.

The results directories are synthetic, written by ``make_results`` below to the format of the study
runner (results.parquet with the b"cranefmu" provenance metadata, study.toml, traces/<case>.parquet,
sobol.parquet), with metric values chosen so that the page's numbers can be checked by hand.

Browser checks (cranefmu.report_browser.check_page): a probe script injected into a copy of the page
records error events (scripts and failed resources), console.error/warn and every image's naturalWidth,
and is read back with ``chromium --dump-dom``; Chromium's own console log (--enable-logging=stderr) is
checked as well. The detection itself is tested: a page with a missing image and a page with console
errors must be reported as broken.
"""

from __future__ import annotations

import os

import json
import math
import shutil
import struct
import tomllib
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from cranefmu import report
from cranefmu.report_browser import check_page, chromium_binary, screenshot

# Under CI=true the browser is part of the set-up (scripts/setup.sh installs Debian's chromium): a
# missing one fails the run instead of skipping the checks.
needs_chromium = pytest.mark.skipif(chromium_binary() is None and os.environ.get("CI") != "true",
                                    reason="Debian package chromium not installed")

PROVENANCE = {"study": None, "study_file": "studies/x.toml", "git_commit": "0123456789abcdef0123456789abcdef01234567",
              "fmu_guids": {"AugerLuffingMechanics": "{11111111-2222-3333-4444-555555555555}",
                            "AugerLuffingDrive": "{66666666-7777-8888-9999-000000000000}"},
              "master": {"scheme": "gauss-seidel", "step": 0.01, "stop_time": 300.0, "path": "native"},
              "created": "2026-12-20T15:00:00Z", "python": "3.13", "versions": {"fmpy": "0.3.x"}}


def _write(d: Path, name: str, toml_text: str, rows: list[dict], traces: dict | None = None, sobol=None):
    d.mkdir(parents=True, exist_ok=True)
    (d / "study.toml").write_text(toml_text)
    tomllib.loads(toml_text)  # the fixture's own study file must parse
    cols = {k: [r.get(k) for r in rows] for k in rows[0]}
    t = pa.table(cols)
    prov = dict(PROVENANCE, study=name)
    t = t.replace_schema_metadata({b"cranefmu": json.dumps(prov).encode()})
    pq.write_table(t, d / "results.parquet")
    for case, tr in (traces or {}).items():
        (d / "traces").mkdir(exist_ok=True)
        pq.write_table(pa.table(tr), d / "traces" / f"{case}.parquet")
    if sobol is not None:
        pq.write_table(pa.table(sobol), d / "sobol.parquet")
    return d


def _row(case, name, params, metrics, status="ok", message=""):
    return {"case": case, "case_name": name, **params, "status": status, "message": message, **metrics,
            "wall_time": 0.5, "path": "native"}


# seed-003 synthetic values: nominal 230 s, 12.4 MPa, 465 kN; each variant as listed (SI)
S003 = {
    "nominal": (1.05, 3.7, 1.4, 230.0, 12.4e6, 465e3),
    "r1_minus10": (0.945, 3.7, 1.4, 221.0, 12.7e6, 480e3),
    "r1_plus10": (1.155, 3.7, 1.4, 240.0, 12.0e6, 450e3),
    "r3_minus10": (1.05, 3.33, 1.4, 228.0, 12.4e6, 455e3),
    "r3_plus10": (1.05, 4.07, 1.4, 233.0, 12.41e6, 476e3),
    "r4_minus10": (1.05, 3.7, 1.26, 225.0, 13.1e6, 590e3),
    "r4_plus10": (1.05, 3.7, 1.54, 238.0, 11.7e6, 430e3),
}
S003_TOML = """
metrics = ["time_to_vertical", "cap_pressure_peak", "joint_a_force_liftoff"]
[study]
name = "seed003_joint_positions"
title = "Seed 003: joint positions r1, r3, r4 at ±10 %"
seed = "003"
description = "synthetic fixture"
[variations]
type = "cases"
[report]
figures = ["seed003_fig15_17"]
[report.paper.seed003_fig15_17."geometry.r4"]
figure = "Fig. 15"
time_to_vertical = [226.5, 239.0]
cap_pressure_peak = [13.0e6, 11.8e6]
joint_a_force_liftoff = [597.5e3, 424.5e3]
[report.paper.seed003_fig15_17."geometry.r3"]
figure = "Fig. 16"
time_to_vertical = [229.0, 235.5]
cap_pressure_peak = "same"
joint_a_force_liftoff = [455.5e3, 474.5e3]
[report.paper.seed003_fig15_17."geometry.r1"]
figure = "Fig. 17"
time_to_vertical = [222.5, 243.0]
cap_pressure_peak = [12.6e6, 12.1e6]
joint_a_force_liftoff = [476.5e3, 446.5e3]
"""


def make_seed003(d: Path, flip_r1_time: bool = False) -> Path:
    rows, traces = [], {}
    for i, (name, (r1, r3, r4, tv, pk, fa)) in enumerate(S003.items()):
        if flip_r1_time and name.startswith("r1"):
            tv = 460.0 - tv
        rows.append(_row(i, name, {"geometry.r1": r1, "geometry.r3": r3, "geometry.r4": r4},
                         {"time_to_vertical": tv, "cap_pressure_peak": pk, "joint_a_force_liftoff": fa}))
        t = np.arange(0.0, 300.0 + 1e-9, 0.5)
        ang = np.clip(t / tv, 0, 1) * math.pi / 2
        traces[i] = {"time": t, "boom.angle": ang, "boom.angular_velocity": np.gradient(ang, t),
                     "cylinder.cap_pressure": np.where(t < tv, pk * (1 - 0.05 * t / tv), 2e4),
                     "jointA.force": fa * np.cos(ang) + 1.2e5 * np.sin(ang)}
    rows.append(_row(len(rows), "jacobi_20ms", {"geometry.r1": 1.05, "geometry.r3": 3.7, "geometry.r4": 1.4},
                     {"time_to_vertical": float("nan"), "cap_pressure_peak": float("nan"),
                      "joint_a_force_liftoff": float("nan")}, status="error",
                     message="mechanics doStep at t=12.34 s answered fmi2Discard: state not finite"))
    return _write(d, "seed003_joint_positions", S003_TOML, rows, traces)


def make_sobol(d: Path) -> Path:
    rng = np.random.default_rng(1)
    a, b = rng.uniform(0.5, 1.5, 32), rng.uniform(1e3, 2e3, 32)
    rows = [_row(i, f"s{i}", {"boom.cg_x": float(a[i]), "valve.inlet_area": float(b[i])},
                 {"time_to_vertical": float(200 + 30 * a[i] + 0.001 * b[i]), "cap_pressure_plateau": float(1e7 * a[i])})
            for i in range(32)]
    sobol = {"metric": ["time_to_vertical"] * 2 + ["cap_pressure_plateau"] * 2,
             "parameter": ["boom.cg_x", "valve.inlet_area"] * 2,
             "S1": [0.9, 0.05, 0.99, 0.0], "S1_conf": [0.05, 0.02, 0.01, 0.01],
             "ST": [0.93, 0.07, 1.0, 0.01], "ST_conf": [0.04, 0.02, 0.01, 0.01]}
    toml = """metrics = ["time_to_vertical", "cap_pressure_plateau"]
[study]
name = "seed003_sensitivity"
title = "Seed 003: Sobol sensitivity (synthetic)"
[variations]
type = "sobol"
"""
    return _write(d, "seed003_sensitivity", toml, rows, sobol=sobol)


def make_seed001(d: Path) -> Path:
    rows, traces = [], {}
    for i, (tl, c) in enumerate(((138.6, 76.4e3), (137.9, 23.8e3), (84.8, 51.1e3))):
        rows.append(_row(i, f"strategy{i + 1}", {"drive:strategy": float(i + 1)},
                         {"luffing_time": tl, "hinge_c_max_positive": c}))
        t = np.linspace(0, 160, 161)
        ang = np.clip(t / tl, 0, 1) * math.pi / 2
        traces[i] = {"time": t, "mast.angle": ang, "hingeA.signed_force": 3.6e5 * np.cos(ang), "hingeB.force": 3.6e5 * np.cos(ang),
                     "hingeC.signed_force": -2.4e5 * np.cos(ang) + 1e5 * np.sin(2 * ang), "hingeD.signed_force": 3e5 * np.cos(ang)}
    toml = """metrics = ["luffing_time", "hinge_c_max_positive"]
[study]
name = "seed001_strategies"
title = "Seed 001: retraction strategies"
[variations]
type = "cases"
[report]
figures = ["seed001_strategies"]
[report.paper.seed001_strategies.cases.strategy1]
label = "strategy 1"
luffing_time = 133.0
hinge_c_max_positive = 97.4e3
[report.paper.seed001_strategies.cases.strategy2]
label = "strategy 2"
luffing_time = 133.0
hinge_c_max_positive = 22.3e3
[report.paper.seed001_strategies.points.strategy1]
"hingeC.signed_force" = [[0.9076, 97.4e3]]
[report.paper.seed001_strategies.cases.strategy3]
label = "strategy 3"
luffing_time = 82.0
hinge_c_max_positive = 94.2e3
"""
    return _write(d, "seed001_strategies", toml, rows, traces)


def make_seed002(d: Path) -> Path:
    rows, traces = [], {}
    for i, (tip, t95) in enumerate(((1.334, 4.41), (1.526, 2.64), (1.721, 0.84))):
        rows.append(_row(i, f"rotary{i + 1}", {"drive:controller.gain": [5.0, 10.0, 25.0][i]},
                         {"tip_displacement_peak": tip, "rise_time_95": t95}))
        t = np.linspace(0, 30, 301)
        traces[i] = {"time": t, "slewing.speed": 0.05 * np.clip(t / t95, 0, 1) * (t < 10),
                     "boom.tip_displacement": tip * np.sin(t) * np.exp(-0.1 * t), "motor.torque": 100.0 * np.cos(t)}
    toml = """metrics = ["tip_displacement_peak", "rise_time_95"]
[study]
name = "seed002_rotary"
title = "Seed 002: rotary cases"
[variations]
type = "cases"
[report]
figures = ["seed002_rotary"]
[report.paper.seed002_rotary.cases.rotary1]
rise_time_95 = 4.0
[report.paper.seed002_rotary.cases.rotary2]
rise_time_95 = 2.0
[report.paper.seed002_rotary.cases.rotary3]
rise_time_95 = 2.0
"""
    return _write(d, "seed002_rotary", toml, rows, traces)


def make_seed002_fig10(d: Path) -> Path:
    speeds = np.array([0.1, 0.2, 0.3, 0.4, 0.5]) * 2 * math.pi / 60
    tips = np.array([297, 588, 867, 1123, 1334]) * 1e-3
    rows = [_row(i, f"speed{i}", {"controller.speed_command": float(s)}, {"tip_displacement_peak": float(y)})
            for i, (s, y) in enumerate(zip(speeds, tips))]
    toml = """metrics = ["tip_displacement_peak"]
[study]
name = "seed002_fig10"
[variations]
type = "cases"
[report]
figures = ["seed002_fig10"]
[report.seed002_fig10]
x = "controller.speed_command"
x_scale = 9.549296585513721
x_label = "rotary speed [rpm]"
y_scale = 1000.0
y_label = "maximum tip displacement [mm]"
[report.paper.seed002_fig10]
statement = "The relationship between the rotary speed and the maximum displacement of the boom tip is approximately linear"
"""
    return _write(d, "seed002_fig10", toml, rows)


def make_seed000(d: Path) -> Path:
    # (peak rate deg/s, ramp s, peak dyn rope force N): equal speed 0.8 with ta 1, 2, 4; equal acc 0.4 with 0.4, 0.6, 0.8
    data = [(0.8, 1.0, 1620.0), (0.8, 2.0, 1150.0), (0.8, 4.0, 660.0), (0.4, 1.0, 810.0), (0.6, 1.5, 820.0)]
    rows = [_row(i, f"c{i}", {"profile.peak_rate": v, "profile.ramp_time": ta}, {"rope_force_dynamic_peak": f})
            for i, (v, ta, f) in enumerate(data)]
    toml = """metrics = ["rope_force_dynamic_peak"]
[study]
name = "seed000_acc_vs_vel"
[variations]
type = "cases"
[report]
figures = ["seed000_acc_vs_vel"]
[report.seed000_acc_vs_vel]
acceleration = "profile.peak_rate/profile.ramp_time"
velocity = "profile.peak_rate"
[report.paper.seed000_acc_vs_vel]
statement = "the dynamic responses of crane are more sensitive to the luffing acceleration, in comparison with the luffing velocity"
more_sensitive_to = "acceleration"
"""
    return _write(d, "seed000_acc_vs_vel", toml, rows)


def make_seed000_inputs(d: Path) -> Path:
    """As make_seed000, but the cases differ only by their input tables (as studies/seed000_*.toml), and
    the figure kind under the study files' alias."""
    data = [(0.8, 1.0, 1620.0), (0.8, 2.0, 1150.0), (0.8, 4.0, 660.0), (0.4, 1.0, 810.0), (0.6, 1.5, 820.0)]
    rows = [_row(i, f"c{i}", {}, {"rope_force_dynamic_peak": f}) for i, (v, ta, f) in enumerate(data)]
    cases = "".join(f"""
[[cases]]
name = "c{i}"
input_tables = {{"boom.desired_angle" = {{trapezoid = {{from = 0.17, to = 0.52, rate = {math.radians(v)!r}, ramp = {ta!r}, start = 1.0}}}}}}
""" for i, (v, ta, f) in enumerate(data))
    toml = """metrics = ["rope_force_dynamic_peak"]
[study]
name = "seed000_inputs"
[variations]
type = "cases"
""" + cases + """
[report]
figures = ["seed000_acceleration_velocity"]
[report.paper.seed000_acceleration_velocity]
more_sensitive_to = "acceleration"
"""
    return _write(d, "seed000_inputs", toml, rows)


def make_seed002_fig10_inputs(d: Path) -> Path:
    rpm = [0.1, 0.2, 0.3, 0.4, 0.5]
    tips = [297, 588, 867, 1123, 1334]
    rows = [_row(i, f"w{i}", {}, {"tip_displacement_peak": y * 1e-3}) for i, y in enumerate(tips)]
    cases = "".join(f"""
[[cases]]
name = "w{i}"
input_tables = {{"controller.setpoint" = [[0.0, {w * math.pi / 30!r}], [10.0, {w * math.pi / 30!r}], [10.001, 0.0]]}}
""" for i, w in enumerate(rpm))
    toml = """metrics = ["tip_displacement_peak"]
[study]
name = "seed002_fig10_inputs"
[variations]
type = "cases"
""" + cases + """
[report]
figures = ["seed002_fig10"]
[report.seed002_fig10]
x_scale = 9.549296585513721
"""
    return _write(d, "seed002_fig10_inputs", toml, rows)


MAKERS = {"seed003": make_seed003, "sobol": make_sobol, "seed001": make_seed001, "seed002": make_seed002,
          "seed002_fig10": make_seed002_fig10, "seed000": make_seed000, "seed000_inputs": make_seed000_inputs}


def png_width(path: Path) -> int:
    b = path.read_bytes()[:24]
    assert b[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">I", b[16:20])[0]


# ------------------------------------------------------------------------------------------ content
def test_seed003_page_content(tmp_path):
    rep = report.build_report(make_seed003(tmp_path / "res"), tmp_path / "docs")
    page = rep.page.read_text()
    assert rep.page == tmp_path / "docs" / "seed003_joint_positions.html"
    assert rep.notes == []
    # provenance
    assert PROVENANCE["git_commit"] in page
    for g in PROVENANCE["fmu_guids"].values():
        assert g in page
    assert "gauss-seidel" in page and "stop_time" in page
    # % change against nominal, by hand: r1_plus10 240 vs 230 s -> +4.35 %; r4_minus10 590 vs 465 kN -> +26.88 %
    assert "+4.35 %" in page
    assert "+26.88 %" in page
    # display units: 12.4 MPa, 465 kN
    assert "[MPa]" in page and "[kN]" in page and "12.40" in page
    # failed case and its message
    assert "jacobi_20ms" in page and "answered fmi2Discard: state not finite" in page
    # one figure per parameter (Figs. 15-17); all trends of the fixture agree with the seed except none
    assert len(rep.figures) == 3 and all(p.exists() for p in rep.figures)
    assert "opposite sign" not in page
    # seed span of r4 time: (239 - 226.5)/226.5 = +5.52 %
    assert "+5.52 %" in page
    # ranges: seed time to vertical 222.5 - 243
    assert "222.5 – 243.0" in page
    assert "<script" not in page.lower() and "http" not in page


def test_seed003_opposite_trend_is_flagged(tmp_path):
    page = report.write_report(make_seed003(tmp_path / "res", flip_r1_time=True), tmp_path / "docs").read_text()
    assert page.count("opposite sign") == 1


def test_missing_traces_and_unknown_kind_are_noted(tmp_path):
    d = make_seed003(tmp_path / "res")
    shutil.rmtree(d / "traces")
    (d / "study.toml").write_text(S003_TOML.replace('figures = ["seed003_fig15_17"]', 'figures = ["seed003_fig15_17", "nope"]'))
    rep = report.build_report(d, tmp_path / "docs")
    assert len(rep.notes) == 4 and any("nope" in n for n in rep.notes)
    assert rep.figures == []


def test_fig10_fit_and_acc_vs_vel_verdict(tmp_path):
    p10 = report.write_report(make_seed002_fig10(tmp_path / "a"), tmp_path / "docs").read_text()
    s = np.array([0.1, 0.2, 0.3, 0.4, 0.5]) * 2 * math.pi / 60
    y = np.array([297, 588, 867, 1123, 1334]) * 1e-3
    r2 = np.corrcoef(s, y)[0, 1] ** 2
    assert f"R² = {r2:.5f}" in p10
    p0 = report.write_report(make_seed000(tmp_path / "b"), tmp_path / "docs").read_text()
    assert "1 of 1 metrics more sensitive to acceleration" in p0
    # acceleration series max/min of the force: 1620/660
    assert report._fmt(1620.0 / 660.0) in p0


def test_case_comparison_traces(tmp_path):
    rep = report.build_report(make_seed001(tmp_path / "res"), tmp_path / "docs")
    assert rep.notes == [] and [p.name for p in rep.figures] == ["seed001_strategies_bars.png",
                                                                 "seed001_strategies_traces.png"]
    page = rep.page.read_text()
    # per case: model 138.6 s beside the seed's 133 s, (138.6 - 133)/133 = +4.21 %
    assert "+4.21 %" in page
    d = make_seed002(tmp_path / "res2")
    import pyarrow.parquet as pq
    for f in (d / "traces").iterdir():          # motor.torque missing from every trace
        pq.write_table(pq.read_table(f).drop(["motor.torque"]), f)
    rep2 = report.build_report(d, tmp_path / "docs")
    assert rep2.notes == ["seed002_rotary: no case has the trace channels ['motor.torque']"]
    assert len(rep2.figures) == 2


def test_values_from_input_tables(tmp_path):
    p0 = report.write_report(make_seed000_inputs(tmp_path / "a"), tmp_path / "docs").read_text()
    assert "1 of 1 metrics more sensitive to acceleration" in p0
    assert report._fmt(1620.0 / 660.0) in p0
    rep = report.build_report(make_seed002_fig10_inputs(tmp_path / "b"), tmp_path / "docs")
    assert rep.notes == []
    s = np.array([0.1, 0.2, 0.3, 0.4, 0.5])
    y = np.array([297, 588, 867, 1123, 1334]) * 1e-3
    k = np.polyfit(s * math.pi / 30, y, 1)[0]        # slope in m per rad/s
    assert f"slope {k:.6g} (SI)" in rep.page.read_text()


def test_sobol_ranking(tmp_path):
    rep = report.build_report(make_sobol(tmp_path / "res"), tmp_path / "docs")
    page = rep.page.read_text()
    names = {p.name for p in rep.figures}
    assert {"sobol_time_to_vertical.png", "sobol_cap_pressure_plateau.png",
            "scatter_time_to_vertical.png", "scatter_cap_pressure_plateau.png"} <= names
    i = page.index("Sobol indices of time_to_vertical")
    assert page.index("boom.cg_x", i) < page.index("valve.inlet_area", i)
    # overall ranking by the largest ST: boom.cg_x (0.93, 1.0) before valve.inlet_area (0.07, 0.01)
    j = page.index("Ranking: total index ST")
    assert page.index("<td class=\"l\">1</td><td class=\"l\"><code>boom.cg_x</code>", j) < page.index("valve.inlet_area", j)
    assert "0.930 ± 0.040" in page
    # 32 cases: statistics first (min of time_to_vertical over the fixture), every case at the end
    d = report.load_results(tmp_path / "res").df
    assert report._fmt(d["time_to_vertical"].min()) in page and report._fmt(d["time_to_vertical"].max()) in page
    assert "All cases" in page and page.index("All cases") > page.index("Provenance")
    assert "no nominal case" in page


def test_main_writes_page(tmp_path, capsys):
    assert report.main([str(make_seed001(tmp_path / "res")), "--out", str(tmp_path / "docs")]) == 0
    out = capsys.readouterr().out.strip()
    assert out.endswith("seed001_strategies.html") and Path(out).exists()
    page = Path(out).read_text()
    assert "strategy 1 model" in page and "133.0" in page


# ------------------------------------------------------------------------------------------ browser
@needs_chromium
@pytest.mark.parametrize("kind", sorted(MAKERS))
def test_page_loads_in_chromium(tmp_path, kind):
    rep = report.build_report(MAKERS[kind](tmp_path / "res"), tmp_path / "docs")
    assert rep.notes == [], rep.notes
    r = check_page(rep.page)
    assert r["probe"], r
    assert r["errors"] == [] and r["console"] == [], r
    assert len(r["images"]) == len(rep.figures) > 0
    widths = {f"{rep.fig_dir.name}/{p.name}": png_width(p) for p in rep.figures}
    for im in r["images"]:
        assert im["complete"] and im["naturalWidth"] == widths[im["src"]] > 0, im
    assert r["ok"]


@needs_chromium
def test_broken_image_is_detected(tmp_path):
    rep = report.build_report(make_seed003(tmp_path / "res"), tmp_path / "docs")
    gone = rep.figures[1]
    gone.unlink()
    r = check_page(rep.page)
    assert r["probe"] and not r["ok"]
    bad = [im for im in r["images"] if im["naturalWidth"] == 0]
    assert [im["src"] for im in bad] == [f"{rep.fig_dir.name}/{gone.name}"]
    assert any(e.startswith("resource IMG") and gone.name in e for e in r["errors"]), r["errors"]


@needs_chromium
def test_console_errors_are_detected(tmp_path):
    p = tmp_path / "p.html"
    p.write_text("<!DOCTYPE html><html><head><meta charset='utf-8'></head><body><p>x</p>"
                 "<script>console.error('report-test-error'); missingFunction();</script></body></html>")
    r = check_page(p)
    assert r["probe"] and not r["ok"]
    assert any("report-test-error" in e for e in r["errors"])
    assert any("missingFunction" in e for e in r["errors"])
    assert any("report-test-error" in c for c in r["console"])   # Chromium's own log agrees
    clean = tmp_path / "q.html"
    clean.write_text("<!DOCTYPE html><html><head><meta charset='utf-8'></head><body><p>x</p></body></html>")
    assert check_page(clean)["ok"]


@needs_chromium
def test_screenshot(tmp_path):
    rep = report.build_report(make_seed003(tmp_path / "res"), tmp_path / "docs")
    shot = screenshot(rep.page, tmp_path / "shot.png", width=1000, height=1500)
    assert png_width(shot) == 1000
    import matplotlib.image as mpimg
    img = mpimg.imread(shot)
    assert img.shape[:2] == (1500, 1000)
    assert float(np.std(img[..., :3])) > 0.05     # not a blank page
