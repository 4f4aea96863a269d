"""Seed-000 helpers shared by the tests and the demo: the desired-angle profile, the
beam-theory static deflection, and a one-call co-simulation of the mechanics/drive pair."""

from __future__ import annotations

import math

from .master import Slave, cosimulate, fmu_path
from .profiles import trapezoid  # noqa: F401  (the seed-000 desired-angle profile)

G = 9.81


def calculated(params: dict) -> dict:
    """Calculated parameters (first bending frequency, static loads, ...) and the static tip
    deflection of a CraneLuffingMechanics instance initialised with `params`."""
    s = Slave(fmu_path("CraneLuffingMechanics"), "m")
    try:
        s.fmu.setupExperiment(startTime=0.0)
        s.set_by_name(params)
        s.fmu.enterInitializationMode()
        out = s.get(s.calculated_parameters + ["boom.tip_deflection"])
        s.fmu.exitInitializationMode()
    finally:
        s.free()
    return out


def cantilever_tip_deflection(th, force, boom_mass=8000.0, length=30.0, ei=8.4e8, payload=5300.0,
                              base=(1.0, -2.2), eye=(7.0, -0.5)):
    """Beam-theory tip deflection [m] of the boom clamped in its floating frame: uniform
    weight, payload at the tip, normal cylinder force at s_P and the moment of its axial
    component about the eye offset (superposition of the cantilever cases)."""
    s, c = math.sin(th), math.cos(th)
    sp, dp = eye
    p = (c * sp - s * dp, s * sp + c * dp)
    d = (p[0] - base[0], p[1] - base[1])
    l = math.hypot(*d)
    u = (d[0] / l, d[1] / l)
    q = boom_mass / length * G * c
    pt = payload * G * c
    fn = force * (-s * u[0] + c * u[1])
    fa = force * (c * u[0] + s * u[1])
    m = -dp * fa
    L = length
    return (-q * L**4 / (8 * ei) - pt * L**3 / (3 * ei) + fn * sp * sp * (3 * L - sp) / (6 * ei)
            + m * sp * (2 * L - sp) / (2 * ei))


def run(stop_time, step=1e-3, mech_params=None, drive_params=None, desired=None, drive_inputs=None,
        record_every=0.01):
    """Co-simulate CraneLuffingMechanics + CraneLuffingDrive; `desired` is w(t) or None."""
    mech = Slave(fmu_path("CraneLuffingMechanics"), "mechanics")
    drive = Slave(fmu_path("CraneLuffingDrive"), "drive")
    try:
        fn = (lambda t: {"boom.desired_angle": desired(t)}) if desired is not None else None
        res = cosimulate(mech, drive, stop_time, step, mech_params=mech_params, drive_params=drive_params,
                         drive_inputs=drive_inputs, drive_input_fn=fn, record_every=record_every)
        res.calculated = mech.get(mech.calculated_parameters)
        res.calculated.update(drive.get(drive.calculated_parameters))
    finally:
        mech.free()
        drive.free()
    return res
