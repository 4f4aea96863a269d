//! The units of the crane models (SI, with the exponents the XML states) and their display
//! units (bar, MPa, deg, L/min, kN, ...), supplied to the generic FMI layer through
//! [`DOMAIN`], which every model's `ModelInfo` references. A new unit is added here.

use crate::fmi::units::{DisplayUnit, Domain, Unit};

/// The units, display units and discrete events of every model in this crate.
pub static DOMAIN: Domain = Domain { units: UNITS, display_units: DISPLAY_UNITS, events: "Discrete events: valve latches, end stops, parameter changes" };

const fn u(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
    Unit::mechanical(name, kg, m, s, rad)
}

pub const UNITS: &[Unit] = &[
    u("s", 0, 0, 1, 0),
    u("m", 0, 1, 0, 0),
    u("m/s", 0, 1, -1, 0),
    u("m/s2", 0, 1, -2, 0),
    u("m2", 0, 2, 0, 0),
    u("m3", 0, 3, 0, 0),
    u("m3/s", 0, 3, -1, 0),
    u("m3/rad", 0, 3, 0, -1),
    u("rad", 0, 0, 0, 1),
    u("rad/s", 0, 0, -1, 1),
    u("rad/s2", 0, 0, -2, 1),
    u("kg", 1, 0, 0, 0),
    u("kg.m2", 1, 2, 0, 0),
    u("kg/m3", 1, -3, 0, 0),
    u("N", 1, 1, -2, 0),
    u("N.m", 1, 2, -2, 0),
    u("N/m", 1, 0, -2, 0),
    u("N.s/m", 1, 0, -1, 0),
    u("N.m/rad", 1, 2, -2, -1),
    u("N.m.s/rad", 1, 2, -1, -1),
    u("Pa", 1, -1, -2, 0),
    u("Pa.s/m3", 1, -4, -1, 0),
    u("J", 1, 2, -2, 0),
    u("W", 1, 2, -3, 0),
    u("Hz", 0, 0, -1, 0),
    u("N.m2", 1, 3, -2, 0),
    u("m/rad", 0, 1, 0, -1),
    u("m3/Pa", -1, 4, 2, 0),
    u("m3/(s.Pa)", -1, 4, 1, 0),
    u("s/rad", 0, 0, 1, -1),
    u("N.m.s", 1, 2, -1, 0),
    u("N/s", 1, 1, -3, 0),
    u("kg/m", 1, -1, 0, 0),
    u("m4", 0, 4, 0, 0),
];

const RAD2DEG: f64 = 57.295_779_513_082_32;
const RADS2RPM: f64 = 9.549_296_585_513_72; // 60 / (2 pi)

pub const DISPLAY_UNITS: &[DisplayUnit] = &[
    DisplayUnit { name: "deg", unit: "rad", factor: RAD2DEG },
    DisplayUnit { name: "deg/s", unit: "rad/s", factor: RAD2DEG },
    DisplayUnit { name: "rpm", unit: "rad/s", factor: RADS2RPM },
    DisplayUnit { name: "bar", unit: "Pa", factor: 1e-5 },
    DisplayUnit { name: "MPa", unit: "Pa", factor: 1e-6 },
    DisplayUnit { name: "kN", unit: "N", factor: 1e-3 },
    DisplayUnit { name: "kN.m", unit: "N.m", factor: 1e-3 },
    DisplayUnit { name: "L/min", unit: "m3/s", factor: 60_000.0 },
    DisplayUnit { name: "L", unit: "m3", factor: 1000.0 },
    DisplayUnit { name: "mm2", unit: "m2", factor: 1e6 },
    DisplayUnit { name: "mm", unit: "m", factor: 1000.0 },
    DisplayUnit { name: "mm/s", unit: "m/s", factor: 1000.0 },
    DisplayUnit { name: "ml/rev", unit: "m3/rad", factor: 6_283_185.307_179_586 }, // 1e6 * 2 pi
    DisplayUnit { name: "kW", unit: "W", factor: 1e-3 },
    DisplayUnit { name: "kJ", unit: "J", factor: 1e-3 },
    DisplayUnit { name: "cm3/bar", unit: "m3/Pa", factor: 1e11 },
    DisplayUnit { name: "cm3/(s.bar)", unit: "m3/(s.Pa)", factor: 1e11 },
    DisplayUnit { name: "N/mm", unit: "N/m", factor: 1e-3 },
    DisplayUnit { name: "cm2", unit: "m2", factor: 1e4 },
    DisplayUnit { name: "cm3", unit: "m3", factor: 1e6 },
];
