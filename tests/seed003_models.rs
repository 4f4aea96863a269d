//! Seed-003 models through the FMI layer (Rust side): steady states against hand
//! calculations, flow balances, static equilibrium.

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::models::{auger_drive, auger_mechanics};

mod common;
use common::*;

fn init(info: &'static ModelInfo, params: &[(&str, f64)]) -> Instance {
    let mut i = Instance::new(info, "t", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    for (n, x) in params {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_real(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}




#[test]
fn mechanics_holds_still_under_the_static_cylinder_force() {
    // Hand calculation of the holding force at 30 deg from Table 1 geometry and the assumed CG.
    let th = 30f64.to_radians();
    let (r1, r3, r4) = (1.05, 3.7, 1.4);
    let p = [r3 * th.cos(), r3 * th.sin()];
    let d = [p[0] - r1, p[1] + r4];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let h = (p[0] * d[1] - p[1] * d[0]) / l;
    let cg_y = auger_mechanics::VARIABLES[auger_mechanics::vr::CG_Y as usize].start;
    let cg_y = match cg_y { crane_fmu::fmi::vars::Start::Real(x) => x, _ => unreachable!() };
    let xg = 5.8 * th.cos() - cg_y * th.sin();
    let mg = 9.5e3 * 9.81;
    let force = mg * xg / h;
    let mut m = init(&auger_mechanics::INFO, &[("boom.initial_angle", th)]);
    assert!((get(&mut m, "cylinder.length") - l).abs() < 1e-12);
    assert!((get(&mut m, "cylinder.lever_arm") - h).abs() < 1e-12);
    set(&mut m, "cylinder.force", force);
    let mut t = 0.0;
    steps(&mut m, &mut t, 2000, 1e-3);
    assert!((get(&mut m, "boom.angle") - th).abs() < 1e-9, "boom moved: {}", get(&mut m, "boom.angle") - th);
    // Joint A carries weight minus cylinder force: R_A = -F e_CP + (0, M g).
    let ra = [-force * d[0] / l, -force * d[1] / l + mg];
    assert!((get(&mut m, "jointA.force_x") - ra[0]).abs() < 1e-6 * force);
    assert!((get(&mut m, "jointA.force_y") - ra[1]).abs() < 1e-6 * force);
    assert!((get(&mut m, "jointC.force") - force).abs() < 1e-6 * force);
    // 1 % more force lifts the boom, 1 % less lowers it.
    for (k, sign) in [(1.01, 1.0), (0.99, -1.0)] {
        let mut m = init(&auger_mechanics::INFO, &[("boom.initial_angle", th)]);
        set(&mut m, "cylinder.force", force * k);
        let mut t = 0.0;
        steps(&mut m, &mut t, 100, 1e-3);
        assert!(sign * (get(&mut m, "boom.angle") - th) > 0.0);
    }
}

#[test]
fn mechanics_rests_on_its_support_and_r2_matches_table_1() {
    let mut m = init(&auger_mechanics::INFO, &[]);
    assert!((get(&mut m, "geometry.r2") - 2.997).abs() < 5e-4, "r2 = {}", get(&mut m, "geometry.r2"));
    let mut t = 0.0;
    steps(&mut m, &mut t, 1000, 1e-3);
    assert!(get(&mut m, "boom.angle").abs() < 1e-4);
    let g = get(&mut m, "boom.gravity_moment");
    assert!((get(&mut m, "boom.stop_moment") + g).abs() < 1e-6 * g.abs());
    // 9.5 t at 5.8 m
    assert!((g + 9.5e3 * 9.81 * 5.8).abs() < 1e-5 * g.abs());
}

#[test]
fn drive_with_closed_valve_settles_at_the_unloading_pressure() {
    let mut d = init(&auger_drive::INFO, &[]);
    set(&mut d, "valve.command", 0.0);
    let mut t = 0.0;
    steps(&mut d, &mut t, 200, 1e-2);
    // pipe 1: ω·Dp = p1/R_lk + (p1 − p_set)/R_rl
    let (q, rlk, rrl, pset) = (151.843_644_923_506_8 * 1.702_958_8e-5, 1e12, 1e8, 2.5e7);
    let p1 = (q + pset / rrl) / (1.0 / rlk + 1.0 / rrl);
    let got = get(&mut d, "pump.pressure");
    assert!((got - p1).abs() < 1e-4 * p1, "p1 = {} vs hand {}", got, p1);
    let balance = get(&mut d, "pump.flow") - get(&mut d, "pump.leakage_flow") - get(&mut d, "unloading_valve.flow");
    assert!(balance.abs() < 1e-6 * q);
    let p3 = get(&mut d, "cylinder.cap_pressure");
    assert!(p3.abs() < 1e3, "closed valve lets nothing to the cylinder: p3 = {} p2 = {} p4 = {}", p3, get(&mut d, "pipe2.pressure"), get(&mut d, "cylinder.rod_pressure"));
}

#[test]
fn drive_at_constant_piston_speed_balances_flows() {
    let mut d = init(&auger_drive::INFO, &[]);
    let v = 0.009;
    let mut x = 0.1;
    let mut t = 0.0;
    let h = 1e-3;
    set(&mut d, "cylinder.velocity", v);
    for _ in 0..20_000 {
        set(&mut d, "cylinder.position", x);
        assert_eq!(d.do_step(t, h), Status::Ok);
        t += h;
        x += v * h;
    }
    let a_cap = std::f64::consts::PI / 4.0 * 0.18f64.powi(2);
    let a_ann = a_cap - std::f64::consts::PI / 4.0 * 0.125f64.powi(2);
    // Unloaded piston moving at v: the cap chamber takes A_cap·v, the rod side returns A_ann·v.
    let q_cap = get(&mut d, "cylinder.cap_flow");
    let q_out = get(&mut d, "valve.outlet_flow");
    assert!((q_cap - a_cap * v).abs() < 1e-3 * a_cap * v, "cap {} vs {}", q_cap, a_cap * v);
    assert!((q_out - a_ann * v).abs() < 1e-3 * a_ann * v, "out {} vs {}", q_out, a_ann * v);
    // Pump flow splits into leakage, unloading valve and meter-in.
    let bal = get(&mut d, "pump.flow") - get(&mut d, "pump.leakage_flow") - get(&mut d, "unloading_valve.flow") - get(&mut d, "valve.inlet_flow");
    assert!(bal.abs() < 1e-4 * get(&mut d, "pump.flow"));
    // Force consistent with eq. 19.
    let f = get(&mut d, "cylinder.cap_pressure") * a_cap - get(&mut d, "cylinder.rod_pressure") * a_ann - 1.5e5 * v;
    assert!((get(&mut d, "cylinder.force") - f).abs() < 1e-6 * f.abs().max(1.0));
}

#[test]
fn drive_closes_the_valve_at_the_target_angle_and_holds() {
    let mut d = init(&auger_drive::INFO, &[]);
    let mut t = 0.0;
    steps(&mut d, &mut t, 100, 1e-2);
    set(&mut d, "boom.angle", std::f64::consts::FRAC_PI_2 + 1e-3);
    steps(&mut d, &mut t, 50, 1e-2);
    let mut out = [false];
    let vr = auger_drive::vr::CLOSED;
    d.get_boolean(&[vr], &mut out);
    assert!(out[0]);
    assert_eq!(get(&mut d, "valve.opening"), 0.0);
    assert!(get(&mut d, "valve.inlet_flow").abs() < 1e-12);
}

#[test]
fn integrator_failure_is_a_discard_with_the_last_successful_time_never_ok_with_garbage() {
    // A tolerance the integrator cannot meet in floating point: the step must be discarded.
    let mut d = init(&auger_drive::INFO, &[("solver.relative_tolerance", 1e-17), ("initial_pressure", 5e6), ("valve.open_time", 0.0)]);
    let saved = d.serialize("t").unwrap();
    let st = d.do_step(0.0, 0.5);
    assert_eq!(st, Status::Discard);
    let t_last = d.last_successful_time().unwrap();
    assert!((0.0..0.5).contains(&t_last), "last successful time {}", t_last);
    // outputs are those of the last successful time, all finite
    for v in auger_drive::VARIABLES.iter().filter(|v| v.causality == crane_fmu::fmi::vars::Causality::Output && v.kind == crane_fmu::fmi::vars::Kind::Real) {
        assert!(get(&mut d, v.name).is_finite());
    }
    // no further step from a failed step; rollback works
    assert_eq!(d.do_step(t_last, 0.5), Status::Error);
    assert_eq!(d.deserialize("t", &saved), Status::Ok);
}

#[test]
fn cavitation_conserves_the_oil_a_cavity_refills_before_the_pressure_rises() {
    // Conservation law: a sealed 1 L volume expanded by 10 mL and compressed back by the same
    // 10 mL holds the same oil, so it must end at its initial pressure. On the way out the
    // first V·(p0 − p_cav)/β = 0.143 mL of expansion lowers the pressure to the cavitation
    // limit, the remaining 9.86 mL is a cavity, and on the way back the cavity refills at the
    // limit before the pressure rises. (The former law, the bulk modulus fading below 0 bar
    // and returning with the inflow, ended at +6.9 MPa here.)
    use crane_fmu::components::volume::Volume;
    let oil = Volume { bulk_modulus: 7e8, cavitation_pressure: -1e5 };
    let (v0, rate, n) = (1e-3, 1e-5, 100_000);
    let h = 1.0 / n as f64;
    let (mut psi, mut v, mut min_p, mut max_cavity) = (0.0f64, v0, f64::INFINITY, 0.0f64);
    for k in 0..2 * n {
        let dv = if k < n { rate } else { -rate };
        // explicit midpoint rule on the oil state; the volume follows exactly
        let mid = psi + 0.5 * h * oil.state_rate(psi, v, 0.0, dv);
        psi += h * oil.state_rate(mid, v + 0.5 * h * dv, 0.0, dv);
        v += h * dv;
        min_p = min_p.min(oil.pressure(psi));
        max_cavity = max_cavity.max(oil.cavity_volume(psi));
    }
    let expected_cavity = 1e-5 - v0 * 1e5 / 7e8;
    assert!((min_p + 1e5).abs() < 1.0, "conservation law: the pressure bottoms out at the cavitation limit, got {min_p} Pa");
    assert!((max_cavity - expected_cavity).abs() < 1e-3 * expected_cavity, "conservation law: cavity {max_cavity} m3, expected {expected_cavity} m3");
    assert!(oil.pressure(psi).abs() < 1e3, "conservation law: back at the initial volume the pressure must be the initial 0 Pa, got {} Pa", oil.pressure(psi));
}
