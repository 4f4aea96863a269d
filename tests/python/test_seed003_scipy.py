"""The SciPy re-implementation of seed 003 (benches/seed003_scipy.py) against the crate.

It backs the SciPy-vs-Rust benchmark (docs/benchmarks_python.md), so it must solve the *same*
system: its parameter defaults are checked against the FMUs' start values in
modelDescription/*.xml and its cavitation constants against src/, and one run is compared with
the monolithic reference (`reference` binary), the oracle for the equations.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benches"))

import seed003_scipy as sp  # noqa: E402

# SciPy key -> FMU variable name
MECH_NAMES = {
    "r1": "geometry.r1", "r3": "geometry.r3", "r4": "geometry.r4", "mass": "boom.mass",
    "inertia": "boom.inertia", "cg_x": "boom.cg_x", "cg_y": "boom.cg_y", "gravity": "gravity",
    "stroke_margin": "cylinder.stroke_margin", "stop_k": "cylinder.end_stop_stiffness",
    "stop_d": "cylinder.end_stop_damping", "rest_k": "rest.stiffness", "rest_d": "rest.damping",
    "angle0": "boom.initial_angle",
}
DRIVE_NAMES = {
    "pump_speed": "pump.speed", "pump_disp": "pump.displacement", "pump_rlk": "pump.leakage_resistance",
    "pset": "unloading_valve.set_pressure", "rrl": "unloading_valve.resistance", "beta": "oil.bulk_modulus",
    "rho": "oil.density", "cd": "valve.discharge_coefficient", "a_in": "valve.inlet_area",
    "a_out": "valve.outlet_area", "close_angle": "valve.close_angle", "close_time": "valve.close_time",
    "auto_close": "valve.auto_close", "open_time": "valve.open_time",
    "cv_crack": "check_valve.cracking_pressure", "cv_r": "check_valve.resistance",
    "cbv_crack": "counterbalance_valve.crack_pressure", "cbv_ratio": "counterbalance_valve.pilot_ratio",
    "cbv_band": "counterbalance_valve.opening_band", "cbv_r": "counterbalance_valve.resistance",
    "r_filter": "filter.resistance", "v1": "pipe1.volume", "v2": "pipe2.volume", "v5": "pipe5.volume",
    "v6": "pipe6.volume", "v_cap": "cylinder.cap_dead_volume", "v_rod": "cylinder.rod_dead_volume",
    "d_pis": "cylinder.piston_diameter", "d_rod": "cylinder.rod_diameter", "friction": "cylinder.friction",
    "p_init": "initial_pressure", "command": "valve.command",
}
# Not part of the monolithic system: solver settings, TLM ports; the drive's cylinder.stroke is
# replaced by the mechanics' calculated one (as a master copies it).
NOT_MODELLED = {"solver.relative_tolerance", "interface.mode", "tlm.impedance", "cylinder.stroke"}


def start_values(model):
    """Start values of the parameters, and of the one input the monolithic system holds fixed
    (valve.command)."""
    root = ET.parse(ROOT / "modelDescription" / f"{model}.xml").getroot()
    out = {}
    for sv in root.iter("ScalarVariable"):
        if sv.get("causality") == "parameter" or sv.get("name") == "valve.command":
            start = sv[0].get("start")
            out[sv.get("name")] = {"true": 1.0, "false": 0.0}.get(start, start)
    return out


@pytest.mark.parametrize("model,table,names", [
    ("AugerLuffingMechanics", sp.MECH, MECH_NAMES),
    ("AugerLuffingDrive", sp.DRIVE, DRIVE_NAMES),
])
def test_defaults_are_the_fmus_start_values(model, table, names):
    xml = start_values(model)
    missing = sorted(set(xml) - NOT_MODELLED - set(names.values()))
    assert not missing, f"{model} parameters without a SciPy counterpart: {missing}"
    for key, name in names.items():
        assert float(table[key]) == float(xml[name]), f"{key} = {table[key]} but {model} {name} = {xml[name]}"


def test_cavitation_constants_are_the_drives():
    vol = (ROOT / "src" / "components" / "volume.rs").read_text()
    drive = (ROOT / "src" / "models" / "auger_drive.rs").read_text()
    const = lambda name: float(re.search(rf"pub const {name}: f64 = ([-0-9.e]+);", vol).group(1))  # noqa: E731
    assert sp.CAVITY_REF_VOLUME == const("CAVITY_REFERENCE_VOLUME")
    assert sp.CAVITY_BAND == const("CAVITY_BAND")
    assert sp.CAVITATION_PRESSURE == float(re.search(r"cavitation_pressure: ([-0-9.e]+)", drive).group(1))
    assert sp.LAMINAR_PRESSURE == float(re.search(r"laminar_pressure: ([-0-9.e]+)", drive).group(1))


def test_calculated_stroke_is_table1s():
    # docs/seed003.md: 2.25 m usable stroke with Table 1 (2.210 m to vertical + the margin)
    assert abs(sp.Seed003().stroke - 2.25) < 1e-12


def test_oil_state_conserves_a_cavity():
    s = sp.Seed003()
    v = 1e-3
    # liquid: d psi/dt = beta/V q; cavity (psi well below p_cav): the pressure stays at p_cav
    # and d V_c/dt = -q with V_c = V_ref (p_cav - psi)/beta
    assert s.oil_rate(0.0, v, 1e-4, 0.0) == pytest.approx(7e8 / v * 1e-4, rel=1e-15)
    psi = sp.CAVITATION_PRESSURE - 5e5
    assert s.pressure(psi) == sp.CAVITATION_PRESSURE
    dvc = -sp.CAVITY_REF_VOLUME / 7e8 * s.oil_rate(psi, v, 2e-5, -1e-5)
    assert dvc == pytest.approx(-(2e-5 + 1e-5), rel=1e-15)


def test_agrees_with_the_monolithic_reference(tmp_path):
    """SciPy Radau at rtol 1e-6 against the Rust reference at 1e-9 (its atol: 1 Pa, 1e-6 rad).
    The bounds sit far above that integration error (measured: latch 1e-7 s, angle 3e-7 rad,
    rod-pressure peak 4e-7 MPa) and far below what a stale model shows (the old cavitation law
    and cg_y = 0.175 m: latch +0.22 s, angle 4e-3 rad, cap pressure 0.27 MPa, trapped cap
    pressure +0.125 MPa, rod pressure after closing -0.25 MPa)."""
    csv = tmp_path / "ref.csv"
    subprocess.run(["cargo", "run", "--release", "--quiet", "--bin", "reference", "--", "--stop", "300",
                    "--dt", "0.01", "--rtol", "1e-9", "--out", str(csv)], cwd=ROOT, check=True,
                   capture_output=True)
    t, rows, latch, _ = sp.simulate(1e-6, "Radau")
    c = sp.compare(t, rows, latch, sp.read_csv(csv))
    assert abs(c["t_vert"] - c["t_vert_ref"]) < 1e-4
    assert abs(latch - c["t_vert_ref"]) < 1e-4
    assert c["max_dangle"] < 1e-5
    assert c["max_dp3"] < 1e3 and c["max_dp4"] < 1e3
    assert abs(c["rod_peak"] - c["rod_peak_ref"]) < 1e2
    assert abs(c["rod_hold"] - c["rod_hold_ref"]) < 1e2
    # the trapped cap chamber holds a cavity: both at the cavitation limit
    assert c["cap_hold"] == pytest.approx(sp.CAVITATION_PRESSURE, abs=1.0)
    assert abs(c["cap_hold"] - c["cap_hold_ref"]) < 1.0
    assert math.isfinite(c["peak_p3"]) and abs(c["peak_p3"] - c["peak_p3_ref"]) < 1e3
    assert np.all(np.isfinite(rows))
