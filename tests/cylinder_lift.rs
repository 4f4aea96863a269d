//! The worked example of docs/adding_a_model.md (CylinderLift) against hand calculations:
//! holding pressure m·g/A, continuity and force balance while lifting, the relief valve at the
//! end of the stroke. The generic tests over `models::ALL` cover its FMI behaviour.

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::models::cylinder_lift::INFO;

mod common;
use common::*;

// Defaults of the table, restated for the hand calculations.
const M: f64 = 2000.0;
const G: f64 = 9.81;
const D: f64 = 0.08;
const OMEGA_DP: f64 = 157.0 * 1.6e-6; // pump geometric flow [m³/s]
const R_LK: f64 = 1e12;
const P_SET: f64 = 1e7;
const R_RL: f64 = 1e9;
const R_F: f64 = 2e4;
const CD_AV: f64 = 0.7 * 2e-5; // Cd·A of the open valve path
const RHO: f64 = 870.0;

fn area() -> f64 {
    std::f64::consts::PI / 4.0 * D * D
}

/// Pump flow over the relief valve with nothing else open: ω·D_p − p/R_lk = (p − p_set)/R_rl.
fn unloading_pressure() -> f64 {
    (OMEGA_DP + P_SET / R_RL) / (1.0 / R_LK + 1.0 / R_RL)
}

fn lift(x0: f64) -> Instance {
    let mut i = Instance::new(&INFO, "lift", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    set(&mut i, "cylinder.initial_position", x0);
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Valve closed: the load hangs still at p = m·g/A (39.03 bar), the pump unloads over the relief
/// valve (102.4 bar), for the whole run.
#[test]
fn closed_valve_holds_the_load_at_m_g_over_a() {
    let mut i = lift(0.5);
    let p_hold = M * G / area();
    assert!(rel(get(&mut i, "cylinder.holding_pressure"), p_hold) < 1e-12);
    let mut t = 0.0;
    steps(&mut i, &mut t, 2000, 1e-3);
    assert!(rel(get(&mut i, "cylinder.cap_pressure"), p_hold) < 1e-9, "{}", get(&mut i, "cylinder.cap_pressure"));
    assert!((get(&mut i, "cylinder.position") - 0.5).abs() < 1e-9);
    assert!(rel(get(&mut i, "supply.pressure"), unloading_pressure()) < 1e-9);
    let q_relief = OMEGA_DP - unloading_pressure() / R_LK;
    assert!(rel(get(&mut i, "relief.flow"), q_relief) < 1e-9);
}

/// Valve open (u = 1): in steady lift all the pump's delivery goes into the cap chamber,
/// A·v = ω·D_p − p_s/R_lk (continuity; the relief stays shut), the piston force balances load and
/// friction, p_a·A = m·g + r_f·v, and the valve drop is turbulent, p_s − p_a = ρ/2·(A·v/(C_d·A_v))².
#[test]
fn open_valve_lifts_at_the_pump_flow_over_the_piston_area() {
    let mut i = lift(0.2);
    set(&mut i, "valve.command", 1.0);
    let mut t = 0.0;
    steps(&mut i, &mut t, 3000, 1e-3); // the oil-column mode (about 17 Hz, 5 % damped) has died out
    let (v, p_s, p_a) = (get(&mut i, "cylinder.velocity"), get(&mut i, "supply.pressure"), get(&mut i, "cylinder.cap_pressure"));
    eprintln!("v = {} m/s, p_s = {} Pa, p_a = {} Pa", v, p_s, p_a);
    assert_eq!(get(&mut i, "relief.flow"), 0.0);
    assert!(rel(area() * v, OMEGA_DP - p_s / R_LK) < 1e-5, "continuity");
    assert!(rel(p_a * area(), M * G + R_F * v) < 1e-5, "force balance");
    // regularised orifice: within (p_lam/Δp)² ≈ 0.5 % of the turbulent law
    let q = area() * v;
    assert!(rel(p_s - p_a, RHO / 2.0 * (q / CD_AV).powi(2)) < 1e-2, "valve drop {} Pa", p_s - p_a);
    // the hand figure of the guide: 49.2 mm/s, the pump flow less its leakage at the holding
    // pressure (the valve drop and the friction add 0.3 MPa, 0.13 % of the flow)
    assert!(rel(v, (OMEGA_DP - M * G / area() / R_LK) / area()) < 3e-3, "{} m/s", v);
    let x_expected = 0.2 + v * 3.0;
    assert!((get(&mut i, "cylinder.position") - x_expected).abs() < 0.01, "position");
}

/// Valve open with the piston on its outer end stop: no flow into the chamber, so p_a = p_s,
/// and the pump flow goes over the relief valve at the unloading pressure again.
#[test]
fn at_the_end_of_the_stroke_the_relief_valve_takes_the_pump_flow() {
    let mut i = lift(0.95);
    set(&mut i, "valve.command", 1.0);
    let mut t = 0.0;
    steps(&mut i, &mut t, 3000, 1e-3);
    let (x, p_s, p_a) = (get(&mut i, "cylinder.position"), get(&mut i, "supply.pressure"), get(&mut i, "cylinder.cap_pressure"));
    assert!(rel(p_s, unloading_pressure()) < 1e-6, "{} Pa", p_s);
    assert!(rel(p_a, p_s) < 1e-6);
    // static penetration of the stop: (p·A − m·g)/k
    let pen = (p_a * area() - M * G) / 1e8;
    assert!((x - (1.0 + pen)).abs() < 1e-6, "x = {} m, expected {}", x, 1.0 + pen);
}

/// The Rust excerpts of docs/adding_a_model.md are the source as it is (the guide cannot go stale).
#[test]
fn the_guide_quotes_the_source() {
    let root = env!("CARGO_MANIFEST_DIR");
    let guide = std::fs::read_to_string(format!("{}/docs/adding_a_model.md", root)).unwrap();
    let src = std::fs::read_to_string(format!("{}/src/models/cylinder_lift.rs", root)).unwrap();
    let mods = std::fs::read_to_string(format!("{}/src/models/mod.rs", root)).unwrap();
    let mut n = 0;
    for block in guide.split("```rust\n").skip(1) {
        let code = block.split("```").next().unwrap();
        assert!(src.contains(code) || mods.contains(code), "the guide's excerpt is not in the source:\n{}", code);
        n += 1;
    }
    assert!(n >= 4, "{} excerpts", n);
}
