//! Seed-002 models through the FMI layer (Rust side): static deflection and modal frequencies
//! against hand formulas, momentum and energy balances, loop continuity, relief limits, and the
//! seed's closed-loop slewing scenario.

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::models::{slewing_drive, slewing_mechanics};
use std::f64::consts::PI;

mod common;
use common::*;

const RPM: f64 = PI / 30.0;

#[derive(Default, Clone, Copy)]
struct P<'a> {
    reals: &'a [(&'a str, f64)],
    bools: &'a [(&'a str, bool)],
    ints: &'a [(&'a str, i32)],
}

fn init(info: &'static ModelInfo, p: P) -> Instance {
    let mut i = Instance::new(info, "t", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    for (n, x) in p.reals {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_real(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    for (n, x) in p.bools {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_boolean(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    for (n, x) in p.ints {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_integer(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}



/// Period of an oscillation from its upward zero crossings about the mean (linear interpolation).
fn period(t: &[f64], x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut cross = vec![];
    for k in 1..x.len() {
        let (a, b) = (x[k - 1] - mean, x[k] - mean);
        if a < 0.0 && b >= 0.0 {
            cross.push(t[k - 1] + (t[k] - t[k - 1]) * (-a) / (b - a));
        }
    }
    assert!(cross.len() >= 3, "too few zero crossings: {}", cross.len());
    (cross[cross.len() - 1] - cross[0]) / (cross.len() - 1) as f64
}

/// Free run of the mechanics alone, recording `name` every `h`.
fn free_run(m: &mut Instance, name: &str, t_end: f64, h: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut ts, mut xs) = (vec![], vec![]);
    let mut t = 0.0;
    while t < t_end - 1e-9 {
        assert_eq!(m.do_step(t, h), Status::Ok);
        t += h;
        ts.push(t);
        xs.push(get(m, name));
    }
    (ts, xs)
}

#[test]
fn static_tip_deflection_matches_the_timoshenko_cantilever_for_any_element_count() {
    // Lateral tip force F: w = F L^3/(3 E I) + F L/(G A_s) (the elements are nodally exact).
    let (e, i, g, a_s, l, f): (f64, f64, f64, f64, f64, f64) = (1.08e11, 0.0665, 1.08e11 / 2.6, 0.0032, 96.0, 1e4);
    let hand = f * l.powi(3) / (3.0 * e * i) + f * l / (g * a_s);
    for n in [1, 3, 8] {
        let mut m = init(&slewing_mechanics::INFO, P { reals: &[("boom.tip_force", f)], ints: &[("boom.elements", n)], ..Default::default() });
        let w = get(&mut m, "boom.tip_displacement");
        assert!((w / hand - 1.0).abs() < 1e-6, "n = {}: {} vs hand {}", n, w, hand);
        // the load hangs straight under the displaced tip, rope force = weight
        assert!(get(&mut m, "load.swing_tangential").abs() < 1e-6);
        assert!((get(&mut m, "rope.force") / ((55e3 + 5526.0) * 9.81) - 1.0).abs() < 1e-9);
    }
}

#[test]
fn radial_pendulum_period_matches_sqrt_l_over_g() {
    let mut m = init(&slewing_mechanics::INFO, P { reals: &[("load.initial_offset_radial", 0.5)], ..Default::default() });
    let l = get(&mut m, "load.pendulum_length");
    // static stretch m g / (E A / l0) on top of the 71.51 m rope
    let hand_l = 71.51 + (55e3 + 5526.0) * 9.81 / (1.08e11 * 4e-4 / 71.51);
    assert!((l - hand_l).abs() < 1e-9);
    let (t, x) = free_run(&mut m, "load.swing_radial", 60.0, 0.02);
    let tp = period(&t, &x);
    let hand = 2.0 * PI * (l / 9.81).sqrt();
    assert!((tp / hand - 1.0).abs() < 0.005, "period {} s vs 2 pi sqrt(l/g) = {} s", tp, hand);
    // the superstructure stays at rest (radial swing does not couple to slewing)
    assert!(get(&mut m, "slewing.speed").abs() < 1e-9);
}

#[test]
fn tangential_swing_with_a_stiff_boom_matches_the_two_body_frequency() {
    // Rigid boom, free superstructure: w^2 = g/l * (J + m R^2)/J with J = J_s + J_boom.
    let mut m = init(&slewing_mechanics::INFO, P { reals: &[("load.initial_offset_tangential", 0.5), ("boom.youngs_modulus", 1e14), ("boom.shear_modulus", 1e14)], ..Default::default() });
    let j = get(&mut m, "superstructure.inertia") + get(&mut m, "boom.slew_inertia");
    let l = get(&mut m, "load.pendulum_length");
    let mr2 = (55e3 + 5526.0) * 144.0;
    let hand = 2.0 * PI / ((9.81 / l) * (j + mr2) / j).sqrt();
    let h0 = get(&mut m, "mechanics.angular_momentum");
    let (t, x) = free_run(&mut m, "load.swing_tangential", 60.0, 0.02);
    let tp = period(&t, &x);
    assert!((tp / hand - 1.0).abs() < 0.01, "period {} s vs hand {} s", tp, hand);
    // without a motor torque the angular momentum about the axis is conserved
    let h1 = get(&mut m, "mechanics.angular_momentum");
    assert!((h1 - h0).abs() < 1e-6 * mr2 * 1e-2, "H {} -> {}", h0, h1);
    assert!(get(&mut m, "slewing.speed").abs() > 1e-4, "the superstructure must recoil");
}

#[test]
fn first_boom_mode_matches_the_euler_bernoulli_cantilever_and_converges_from_above() {
    // Nearly massless load, clamped superstructure (huge inertia), shear rigid: the classical
    // f1 = 1.8751^2/(2 pi) sqrt(E I/(mu L^4)).
    let hand = 1.875_104_068_711_961f64.powi(2) / (2.0 * PI) * (1.08e11 * 0.0665 / (550.0 * 96f64.powi(4))).sqrt();
    let mut prev = f64::INFINITY;
    for n in [2, 4, 8] {
        let reals = [("load.mass", 1.0), ("hook.mass", 0.0), ("superstructure.radius_of_gyration", 1e5), ("boom.shear_area", 1e3), ("boom.tip_force", 1e4)];
        let mut m = init(&slewing_mechanics::INFO, P { reals: &reals, ints: &[("boom.elements", n)], ..Default::default() });
        set(&mut m, "boom.tip_force", 0.0); // release from the static deflection
        let (t, x) = free_run(&mut m, "boom.tip_displacement", 25.0, 0.01);
        let f = 1.0 / period(&t, &x);
        eprintln!("n = {}: f1 = {:.5} Hz (hand {:.5} Hz)", n, f, hand);
        assert!((f / hand - 1.0).abs() < 0.02, "n = {}: {} Hz vs {} Hz", n, f, hand);
        assert!(f < prev * (1.0 + 1e-4), "consistent mass: frequencies fall towards the exact value");
        prev = f;
    }
    assert!((prev / hand - 1.0).abs() < 0.002);
}

#[test]
fn torque_impulse_equals_angular_momentum_and_work_equals_energy() {
    let mut m = init(&slewing_mechanics::INFO, P::default());
    let (h0, e0) = (get(&mut m, "mechanics.angular_momentum"), get(&mut m, "mechanics.energy"));
    let (mut t, h, i) = (0.0, 2e-3, 3500.0);
    let (mut impulse, mut work) = (0.0, 0.0);
    for k in 0..5000 {
        let tq = if k < 2000 { 300.0 } else if k < 3000 { -300.0 } else { 0.0 };
        set(&mut m, "motor.torque", tq);
        let w0 = get(&mut m, "motor.speed");
        assert_eq!(m.do_step(t, h), Status::Ok);
        t += h;
        impulse += i * tq * h;
        work += tq * 0.5 * (w0 + get(&mut m, "motor.speed")) * h;
    }
    let dh = get(&mut m, "mechanics.angular_momentum") - h0;
    assert!((dh / impulse - 1.0).abs() < 1e-6, "dH {} vs impulse {}", dh, impulse);
    let de = get(&mut m, "mechanics.energy") - e0;
    // trapezoidal work and the small Rayleigh damping (first mode 0.07 %): within 1 %
    assert!(de <= work * 1.0001 && de > 0.99 * work, "dE {} vs work {}", de, work);
    // Total slewing inertia against hand calculations from the parameters (Table 1 values):
    // J_s = m_s r_g^2 + m_cw r_cw^2 and load and hook at the tip radius (= load.radius), exactly;
    // the boom at least mu * integral_0^L (r0 + s cos(beta))^2 ds of its unloaded straight axis
    // (the static sag moves it outwards: measured +6 %; the sagged axis has no closed form, so the
    // upper bound 2x only guards against gross errors).
    let (l, mu, r0) = (get(&mut m, "boom.length"), get(&mut m, "boom.mass_per_length"), get(&mut m, "boom.foot_radius"));
    let c = get(&mut m, "boom.angle").cos();
    let radius = get(&mut m, "load.radius");
    let lo = mu * (r0 * r0 * l + r0 * c * l * l + c * c * l * l * l / 3.0);
    let j_boom = get(&mut m, "boom.slew_inertia");
    assert!(lo < j_boom && j_boom < 2.0 * lo, "boom slew inertia {} vs the unloaded straight axis {}", j_boom, lo);
    let j_super = 53e3 * 2.5f64.powi(2) + 150e3 * 6.0f64.powi(2);
    assert!((get(&mut m, "superstructure.inertia") / j_super - 1.0).abs() < 1e-12, "hand J_s");
    let j = get(&mut m, "slewing.total_inertia");
    let hand = j_super + j_boom + (55e3 + 5526.0) * radius * radius;
    assert!((j / hand - 1.0).abs() < 1e-12, "slewing inertia {} vs the sum of its parts {}", j, hand);
}

#[test]
fn drive_with_a_fixed_spool_force_settles_at_the_hand_calculated_regulator_state() {
    // fR = 150 N -> xv = fR/cv = 0.5 mm. Chamber balance Q1 = Q2 (underlap x0 = 1 mm):
    // pa/(ps - pa) = ((x0 + xv)/(x0 - xv))^2 = 9 -> pa = 90 bar, pb = 10 bar; piston:
    // (pa - pb) As = cs xs + f0 -> xs = 51.24 mm. The motor turns at the speed that swallows the
    // pump flow, so the loop lines stay at p0 and no torque is needed (continuity).
    let (ps, x0, xv, a_s, cs, f0): (f64, f64, f64, f64, f64, f64) = (1e7, 1e-3, 150.0 / 3e5, 1.3e-4, 1.9e4, 66.424);
    let r = ((x0 + xv) / (x0 - xv)).powi(2);
    let (pa, pb) = (ps * r / (1.0 + r), ps / (1.0 + r));
    let xs = ((pa - pb) * a_s - f0) / cs;
    let qp = 1680.0 * RPM * 71e-6 / (2.0 * PI) * xs / 43.62e-3;
    let n2 = qp / (90e-6 / (2.0 * PI));
    let mut d = init(&slewing_drive::INFO, P { bools: &[("controller.enabled", false)], ..Default::default() });
    set(&mut d, "controller.external_force", 150.0);
    // an ideal flow-matching load: the motor swallows the pump flow of the last step
    let mut t = 0.0;
    for _ in 0..500 {
        let q = get(&mut d, "pump.flow");
        set(&mut d, "motor.speed", q / (90e-6 / (2.0 * PI)));
        assert_eq!(d.do_step(t, 1e-2), Status::Ok);
        t += 1e-2;
    }
    assert!((get(&mut d, "motor.flow") / (n2 * 90e-6 / (2.0 * PI)) - 1.0).abs() < 0.002);
    assert!((get(&mut d, "valve.position") / xv - 1.0).abs() < 1e-6);
    assert!((get(&mut d, "regulator.pressure_a") - pa).abs() < 0.05e5, "pa {} vs {}", get(&mut d, "regulator.pressure_a"), pa);
    assert!((get(&mut d, "regulator.pressure_b") - pb).abs() < 0.05e5, "pb {} vs {}", get(&mut d, "regulator.pressure_b"), pb);
    assert!((get(&mut d, "pump.setting") / xs - 1.0).abs() < 0.002, "xs {} vs {}", get(&mut d, "pump.setting"), xs);
    let (q_pump, q_motor) = (get(&mut d, "pump.flow"), get(&mut d, "motor.flow"));
    assert!((q_pump / q_motor - 1.0).abs() < 0.01, "continuity: pump {} vs motor {}", q_pump, q_motor);
    assert!(get(&mut d, "relief.flow").abs() < 1e-12, "no relief flow below 300 bar");
    // the loop holds whatever oil the start-up transient trapped (no leakage): below the relief
    assert!(get(&mut d, "loop.high_pressure") < 3e7);
    let ta = (get(&mut d, "loop.pressure_a") - get(&mut d, "loop.pressure_b")) * 90e-6 / (2.0 * PI);
    assert!((get(&mut d, "motor.torque") - ta).abs() < 1e-9, "eq. 31");
}

#[test]
fn locked_motor_pressure_sits_at_the_relief_and_the_literal_form_brakes_beyond_it() {
    // Pump stroked by a fixed spool force against a locked motor: the pump flow goes over the
    // relief, torque = +-(p_set + Q/Kr - p0) V2 (two-line) or -(p_set + Q/Kr + p0) V2 reversed in
    // the literal form (p_h falls below p0: the seed's eq. 28 read literally).
    let v2 = 90e-6 / (2.0 * PI);
    for (literal, f, sign) in [(false, 150.0, 1.0), (false, -150.0, -1.0), (true, -150.0, -1.0)] {
        let mut d = init(&slewing_drive::INFO, P { bools: &[("controller.enabled", false), ("loop.literal_eq28", literal)], ..Default::default() });
        set(&mut d, "controller.external_force", f);
        let mut t = 0.0;
        for _ in 0..300 {
            // the literal form drives p_h below absolute zero: the FMU says so with fmi2Warning
            // (output outside its physical range); the two-line form stays inside
            let s = d.do_step(t, 1e-2);
            assert!(s == Status::Ok || (literal && s == Status::Warning), "{:?}", s);
            t += 1e-2;
        }
        let qp = get(&mut d, "pump.flow");
        assert!((get(&mut d, "relief.flow").abs() / qp.abs() - 1.0).abs() < 1e-3, "relief takes the pump flow: {} vs {}", get(&mut d, "relief.flow"), qp);
        let p_relief = 3e7 + qp.abs() / 1.85e-9;
        let hand = if literal { (sign * p_relief - 2e6) * v2 } else { sign * (p_relief - 2e6) * v2 };
        let tq = get(&mut d, "motor.torque");
        assert!((tq / hand - 1.0).abs() < 1e-3, "literal = {}, fR = {}: {} vs {}", literal, f, tq, hand);
    }
    let d = init(&slewing_drive::INFO, P::default());
    let mut d = d;
    assert!((get(&mut d, "relief.torque_limit") - 401.07).abs() < 0.01);
}

struct Run {
    t: Vec<f64>,
    speed: Vec<f64>,
    torque: Vec<f64>,
    tip: Vec<f64>,
    pa: Vec<f64>,
    pb: Vec<f64>,
    relief: Vec<f64>,
    h: Vec<f64>,
    qp: Vec<f64>,
    qm: Vec<f64>,
}

/// Gauss-Seidel co-simulation as python/cranemaster.py does it; command w for t < 10 s.
fn cosim(w: f64, drive: P, t_end: f64) -> Run {
    let mut m = init(&slewing_mechanics::INFO, P::default());
    let mut d = init(&slewing_drive::INFO, drive);
    let h = 2e-3;
    let mut r = Run { t: vec![], speed: vec![], torque: vec![], tip: vec![], pa: vec![], pb: vec![], relief: vec![], h: vec![], qp: vec![], qm: vec![] };
    let mut t = 0.0;
    for _ in 0..(t_end / h).round() as usize {
        set(&mut d, "controller.setpoint", if t < 10.0 { w } else { 0.0 });
        let tq = get(&mut d, "motor.torque");
        set(&mut m, "motor.torque", tq);
        assert_eq!(m.do_step(t, h), Status::Ok);
        let sp = get(&mut m, "motor.speed");
        set(&mut d, "motor.speed", sp);
        assert_eq!(d.do_step(t, h), Status::Ok);
        t += h;
        r.t.push(t);
        r.speed.push(get(&mut m, "slewing.speed"));
        r.torque.push(tq);
        r.tip.push(get(&mut m, "boom.tip_displacement"));
        r.pa.push(get(&mut d, "regulator.pressure_a"));
        r.pb.push(get(&mut d, "regulator.pressure_b"));
        r.relief.push(get(&mut d, "relief.flow"));
        r.h.push(get(&mut m, "mechanics.angular_momentum"));
        r.qp.push(get(&mut d, "pump.flow"));
        r.qm.push(get(&mut d, "motor.flow"));
    }
    r
}

#[test]
fn seed_scenario_rotary_1_reaches_speed_brakes_to_rest_with_symmetric_regulator_pressures() {
    let w = 0.5 * RPM;
    let r = cosim(w, P::default(), 25.0);
    let rise = r.t.iter().zip(&r.speed).find(|(_, s)| **s >= 0.95 * w).map(|x| *x.0).expect("never reached 95 %");
    let stop = r.t.iter().zip(&r.speed).find(|(t, s)| **t > 10.0 && **s <= 0.05 * w).map(|x| *x.0).expect("never stopped");
    eprintln!("rotary 1: 95 % at {:.2} s (seed ~4.0 s), 5 % at {:.2} s (seed ~14.0 s)", rise, stop);
    // feasibility study (issue): ~4.4 s with the deg/s reading of the error
    assert!(rise > 3.5 && rise < 5.5, "rise {}", rise);
    assert!(stop > 11.5 && stop < 15.0, "stop {}", stop);
    // settled within 2 % before braking and at rest afterwards (only pendulum ripple)
    let at = |tt: f64| r.speed[r.t.iter().position(|t| *t >= tt).unwrap()];
    assert!((at(9.9) / w - 1.0).abs() < 0.02, "speed at 9.9 s = {} rpm", at(9.9) / RPM);
    let late: f64 = r.t.iter().zip(&r.speed).filter(|(t, _)| **t > 20.0).map(|(_, s)| s.abs()).fold(0.0, f64::max);
    assert!(late < 0.02 * w, "after braking |speed| <= {} rpm", late / RPM);
    // regulator chambers mirror each other about ps/2 = 50 bar (seed Fig. 12)
    let asym = r.pa.iter().zip(&r.pb).map(|(a, b)| (a + b - 1e7).abs()).fold(0.0, f64::max);
    assert!(asym < 2e5, "pa + pb deviates from 100 bar by {} bar", asym / 1e5);
    let spread = r.pa.iter().zip(&r.pb).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(spread > 50e5, "the regulator actually works (pa - pb up to {} bar)", spread / 1e5);
    // torque capped by the relief (401 N m plus the Kr override)
    let tmax = r.torque.iter().map(|x| x.abs()).fold(0.0, f64::max);
    assert!(tmax < 401.07 * 1.05, "max torque {}", tmax);
    // the largest tip displacement occurs after the brake command (seed Fig. 8)
    let (k, _) = r.tip.iter().enumerate().fold((0, 0.0), |a, (k, x)| if x.abs() > a.1 { (k, x.abs()) } else { a });
    assert!(r.t[k] > 10.0, "peak tip displacement at {} s", r.t[k]);
    // steady slewing (t = 8..10 s): mean pump flow = mean motor flow, no relief flow
    let sel: Vec<usize> = (0..r.t.len()).filter(|k| r.t[*k] > 8.0 && r.t[*k] <= 10.0).collect();
    let mean = |x: &Vec<f64>| sel.iter().map(|k| x[*k]).sum::<f64>() / sel.len() as f64;
    assert!((mean(&r.qp) / mean(&r.qm) - 1.0).abs() < 0.01, "continuity {} vs {}", mean(&r.qp), mean(&r.qm));
    assert!(sel.iter().all(|k| r.relief[*k] == 0.0));
    // angular momentum follows the torque impulse (sign of the coupling)
    let imp: f64 = r.torque.iter().map(|x| x * 3500.0 * 2e-3).sum();
    let dh = r.h.last().unwrap() - 0.0;
    assert!((dh - imp).abs() < 0.02 * imp.abs().max(3500.0 * 100.0), "dH {} vs impulse {}", dh, imp);
}

#[test]
fn rotary_3_starts_at_the_relief_limit_and_clamped_pump_tops_out_near_0_38_rpm() {
    let w = 0.5 * RPM;
    let r = cosim(w, P { reals: &[("controller.kp", 25.0), ("controller.tp", 0.128)], ..Default::default() }, 12.0);
    let tmax = r.torque.iter().cloned().fold(0.0, f64::max);
    assert!(tmax > 0.97 * 401.07 && tmax < 1.05 * 401.07, "start-up torque {} at the relief limit", tmax);
    assert!(r.relief.iter().cloned().fold(0.0, f64::max) > 0.0);
    // with the swash-plate stop the crane cannot exceed 119.3/157.5 x 0.5 rpm
    let r = cosim(w, P { bools: &[("pump.clamp_displacement", true)], ..Default::default() }, 10.0);
    let top = 0.5 * 71.0 * 1680.0 / (90.0 * 1750.0);
    let vmax = r.speed.iter().cloned().fold(0.0, f64::max) / RPM;
    eprintln!("clamped: max speed {:.4} rpm (kinematic limit {:.4} rpm)", vmax, top);
    assert!(vmax < top * 1.05 && vmax > top * 0.9, "{} vs {}", vmax, top);
}

/// Unit vectors and geometry of the tied boom from the FMU's reported boom angle (defaults:
/// foot (1.5, 2.5) m, mast head (-10, 30) m).
fn tied_geometry(beta: f64) -> ([f64; 2], [f64; 2], [f64; 2], f64) {
    let (l, foot, mast) = (96.0, [1.5, 2.5], [-10.0, 30.0]);
    let e = [beta.cos(), beta.sin()];
    let n = [beta.sin(), -beta.cos()];
    let tip = [foot[0] + l * e[0], foot[1] + l * e[1]];
    let d = [mast[0] - tip[0], mast[1] - tip[1]];
    let lt = (d[0] * d[0] + d[1] * d[1]).sqrt();
    (e, n, [d[0] / lt, d[1] / lt], lt)
}

#[test]
fn in_plane_static_deflection_and_tie_force_match_the_hand_calculation_for_any_element_count() {
    // Pinned foot + one tie (truss) at the tip: statically determinate. Moment about the foot:
    // T L (e x t) = (W + mu g L/2) L cos(beta). Boom shortening from the axial force, tie
    // stretch T/k_t, compatibility d.t = -T/k_t with d = v n + u e gives the tip deflection v.
    let (mu, g, w, l, e_mod): (f64, f64, f64, f64, f64) = (550.0, 9.81, (55e3 + 5526.0) * 9.81, 96.0, 1.08e11);
    let (ea, k_t_num) = (e_mod * 0.0443, e_mod * 0.0084);
    let mut first = None;
    for n in [1, 2, 4, 8, 16] {
        let mut m = init(&slewing_mechanics::INFO, P { ints: &[("boom.elements", n)], ..Default::default() });
        let beta = get(&mut m, "boom.angle");
        let (e, nn, t, lt) = tied_geometry(beta);
        assert!((get(&mut m, "ties.length") - lt).abs() < 1e-9);
        let cross = e[0] * t[1] - e[1] * t[0];
        let tie_hand = (w + mu * g * l / 2.0) * beta.cos() / cross;
        let tie = get(&mut m, "ties.force");
        assert!((tie / tie_hand - 1.0).abs() < 1e-9, "n = {}: tie {} N vs moment balance {} N", n, tie, tie_hand);
        // tip equilibrium along the boom: compression N = -(T t + (0, -W)).e, plus the own weight
        let (a, b) = (nn[0] * t[0] + nn[1] * t[1], e[0] * t[0] + e[1] * t[1]);
        let n_tip = -(tie_hand * b) + w * beta.sin();
        let u = -(n_tip * l / ea + mu * g * beta.sin() * l * l / (2.0 * ea));
        let v_hand = (-tie_hand / (k_t_num / lt) - b * u) / a;
        let v = get(&mut m, "boom.inplane_tip_deflection");
        assert!((v / v_hand - 1.0).abs() < 1e-6, "n = {}: in-plane tip {} m vs hand {} m", n, v, v_hand);
        assert!(v > 0.05, "the loaded boom sags forwards");
        // the deflected tip (load under it) sits at load.radius = 12 m
        let drift = v * nn[0] + u * e[0];
        assert!((get(&mut m, "boom.tip_radius_unloaded") + drift - 12.0).abs() < 1e-8);
        assert!((get(&mut m, "boom.tip_radius_unloaded") - (1.5 + l * beta.cos())).abs() < 1e-9);
        // the rope hangs vertically under the statically deflected tip: rope force = weight
        assert!((get(&mut m, "rope.force") / w - 1.0).abs() < 1e-9);
        assert!(get(&mut m, "load.swing_radial").abs() < 1e-6);
        eprintln!("n = {}: beta = {:.4} deg, T = {:.1} kN, v_tip = {:.2} mm (hand {:.2} mm), u = {:.2} mm", n, beta.to_degrees(), tie / 1e3, v * 1e3, v_hand * 1e3, u * 1e3);
        // nodally exact elements: identical for every element count
        let f = *first.get_or_insert(v);
        assert!((v / f - 1.0).abs() < 1e-9);
    }
}

/// Smallest root of the Euler-Bernoulli pinned beam with a transverse tip spring k:
/// E I lambda^3 (cosh sin - sinh cos) = 2 k sinh sin, f = lambda^2 sqrt(EI/mu)/(2 pi).
fn pinned_spring_beam_frequency(ei: f64, mu: f64, l: f64, k: f64) -> f64 {
    let f = |x: f64| {
        let lam = x / l;
        ei * lam.powi(3) * (x.cosh() * x.sin() - x.sinh() * x.cos()) - 2.0 * k * x.sinh() * x.sin()
    };
    let (mut a, mut x) = (1e-3, 1e-3);
    while f(x).signum() == f(a).signum() {
        a = x;
        x += 1e-3;
        assert!(x < 4.0, "no root");
    }
    let mut b = x;
    for _ in 0..100 {
        let c = 0.5 * (a + b);
        if f(c).signum() == f(a).signum() {
            a = c
        } else {
            b = c
        }
    }
    let lam = 0.5 * (a + b) / l;
    lam * lam * (ei / mu).sqrt() / (2.0 * PI)
}

#[test]
fn in_plane_and_lateral_first_frequencies_match_the_continuous_beams_and_converge_from_above() {
    // Shear made rigid so the Euler-Bernoulli formulas apply. In plane: pinned beam with the
    // tie (in series with the boom's axial bar, condensed) as a transverse tip spring. Out of
    // plane: clamped cantilever, f = 1.8751^2/(2 pi) sqrt(EI/(mu L^4)).
    let (mu, l, e_mod): (f64, f64, f64) = (550.0, 96.0, 1.08e11);
    let lateral = 1.875_104_068_711_961f64.powi(2) / (2.0 * PI) * (e_mod * 0.0665 / (mu * l.powi(4))).sqrt();
    let (mut prev_in, mut prev_lat) = (f64::INFINITY, f64::INFINITY);
    let mut hand_in = 0.0;
    for n in [1, 2, 4, 8, 16] {
        let reals = [("boom.shear_area", 1e3), ("boom.shear_area_inplane", 1e3)];
        let mut m = init(&slewing_mechanics::INFO, P { reals: &reals, ints: &[("boom.elements", n)], ..Default::default() });
        let (e, nn, t, lt) = tied_geometry(get(&mut m, "boom.angle"));
        let (a, b) = (nn[0] * t[0] + nn[1] * t[1], e[0] * t[0] + e[1] * t[1]);
        let (kt, kax) = (e_mod * 0.0084 / lt, e_mod * 0.0443 / l);
        let k_eff = kt * a * a * kax / (kt * b * b + kax);
        hand_in = pinned_spring_beam_frequency(e_mod * 0.0838, mu, l, k_eff);
        let (f_in, f_lat) = (get(&mut m, "boom.inplane_frequency"), get(&mut m, "boom.lateral_frequency"));
        eprintln!("n = {}: in-plane {:.5} Hz (analytic {:.5}), lateral {:.5} Hz (analytic {:.5})", n, f_in, hand_in, f_lat, lateral);
        assert!(f_in < prev_in * (1.0 + 1e-9) && f_lat < prev_lat * (1.0 + 1e-9), "consistent mass: from above");
        if n >= 2 {
            assert!((f_in / hand_in - 1.0).abs() < 0.02, "n = {}: in-plane {} vs {} Hz", n, f_in, hand_in);
            assert!((f_lat / lateral - 1.0).abs() < 0.02, "n = {}: lateral {} vs {} Hz", n, f_lat, lateral);
        }
        prev_in = f_in;
        prev_lat = f_lat;
    }
    assert!((prev_in / hand_in - 1.0).abs() < 0.002 && (prev_lat / lateral - 1.0).abs() < 0.002);
}

/// Timing of the mechanics FMU alone (not a test of correctness; run on demand):
/// `[STEP=0.01] cargo test --release --test seed002_models timing -- --ignored --nocapture`.
/// Motor torque 150 N m for 1 s then -150 N m for 1 s, 1 ms steps (or STEP), n = 4…64 elements;
/// prints µs per doStep and the fitted exponent of cost against n.
#[test]
#[ignore]
fn timing_mechanics_do_step_against_element_count() {
    let mut pts = vec![];
    for n in [4, 8, 16, 32, 64] {
        let mut m = init(&slewing_mechanics::INFO, P { ints: &[("boom.elements", n)], ..Default::default() });
        let h: f64 = std::env::var("STEP").ok().and_then(|x| x.parse().ok()).unwrap_or(1e-3);
        let mut t = 0.0;
        let t0 = std::time::Instant::now();
        let steps = (2.0 / h).round() as usize;
        for k in 0..steps {
            set(&mut m, "motor.torque", if k < steps / 2 { 150.0 } else { -150.0 });
            assert_eq!(m.do_step(t, h), Status::Ok);
            t += h;
        }
        let us = t0.elapsed().as_secs_f64() * 1e6 / steps as f64;
        let tip = get(&mut m, "boom.tip_displacement");
        let om = get(&mut m, "slewing.speed");
        println!("n = {:2}: {:9.2} us/doStep  tip = {:.9e} m  speed = {:.9e} rad/s", n, us, tip, om);
        pts.push(((n as f64).ln(), us.ln()));
    }
    let k = pts.len() as f64;
    let (sx, sy) = (pts.iter().map(|p| p.0).sum::<f64>() / k, pts.iter().map(|p| p.1).sum::<f64>() / k);
    let slope = pts.iter().map(|p| (p.0 - sx) * (p.1 - sy)).sum::<f64>() / pts.iter().map(|p| (p.0 - sx).powi(2)).sum::<f64>();
    println!("fitted exponent (4..64): {:.2}", slope);
}

/// Timing of the drive FMU alone against a rigid slewing inertia (J = 1.73e7 kg m², i = 3500),
/// command 0.5 rpm for 10 s then 0, 20 s (not a test; run on demand):
/// `[STEP=0.01] [RTOL=1e-5] cargo test --release --test seed002_models timing_drive -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing_drive_do_step_against_a_rigid_inertia() {
    let h: f64 = std::env::var("STEP").ok().and_then(|x| x.parse().ok()).unwrap_or(1e-3);
    let rtol: f64 = std::env::var("RTOL").ok().and_then(|x| x.parse().ok()).unwrap_or(1e-6);
    let mut d = init(&slewing_drive::INFO, P { reals: &[("solver.relative_tolerance", rtol)], ..Default::default() });
    let (j, i) = (1.73e7, 3500.0);
    let mut peak: f64 = 0.0;
    let (mut om, mut t) = (0.0, 0.0);
    let steps = (20.0 / h).round() as usize;
    let t0 = std::time::Instant::now();
    for k in 0..steps {
        set(&mut d, "motor.speed", i * om);
        set(&mut d, "controller.setpoint", if t < 10.0 { 0.5 * RPM } else { 0.0 });
        assert_eq!(d.do_step(t, h), Status::Ok, "step {}", k);
        om += i * get(&mut d, "motor.torque") / j * h;
        peak = peak.max(om);
        t += h;
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / steps as f64;
    println!("drive: step {} s, rtol {:e}: {:.2} us/doStep, real-time factor {:.0}, peak speed {:.5} rpm, final {:.5} rpm", h, rtol, us, h * 1e6 / us, peak / RPM, om / RPM);
}

/// The drive's error norm (spool on the valve lap, velocities by their oscillator frequency)
/// does not resolve the spool ringing that every held-input jump at a communication point
/// excites (276 Hz, ζ = 0.086, eq. 35), yet the drive at the default rtol 1e-6 agrees with an
/// rtol-1e-9 solution to integrator accuracy: drive alone against a rigid slewing inertia
/// (J = 1.73e7 kg m², i = 3500), 1 ms steps, 0.5 rpm command for 2 s then 0 for 1 s.
#[test]
fn drive_at_default_tolerance_matches_a_tight_solution_without_resolving_the_spool_ringing() {
    use crane_fmu::fmi::model::{Model, StepOutcome, Values};
    use slewing_drive::vr;
    let run = |rtol: f64| {
        let mut v = Values::from_table(slewing_drive::VARIABLES);
        v.set_real(vr::RTOL, rtol);
        let mut d = slewing_drive::SlewingDrive::new(&v).unwrap();
        d.initialize(0.0, &mut v).unwrap();
        let (j, i, h) = (1.73e7, 3500.0, 1e-3);
        let (mut om, mut t) = (0.0f64, 0.0);
        let mut rec = vec![];
        for _ in 0..3000 {
            v.set_real(vr::MOTOR_SPEED, i * om);
            v.set_real(vr::SETPOINT, if t < 2.0 { 0.5 * RPM } else { 0.0 });
            assert_eq!(d.do_step(t, h, &mut v), StepOutcome::Ok);
            om += i * v.real(vr::TORQUE) / j * h;
            t += h;
            rec.push([om, v.real(vr::P_A), v.real(vr::P_B), v.real(vr::REG_PA), v.real(vr::REG_PB), v.real(vr::STROKE), v.real(vr::SPOOL)]);
        }
        (rec, d.solver_stats().0 as f64 / 3000.0)
    };
    let (a, steps) = run(1e-6);
    let (b, steps_tight) = run(1e-9);
    let dev = |c: usize| a.iter().zip(&b).map(|(x, y)| (x[c] - y[c]).abs()).fold(0.0, f64::max);
    let peak = |c: usize| b.iter().map(|x| x[c].abs()).fold(0.0, f64::max);
    eprintln!("steps per 1 ms doStep: {:.2} (rtol 1e-9: {:.2}); max deviation: speed {:.2e} rpm, p_A {:.2e} bar, p_B {:.2e} bar, pa {:.2e} bar, pb {:.2e} bar, xs {:.2e} mm, xv {:.2e} mm",
        steps, steps_tight, dev(0) / RPM, dev(1) / 1e5, dev(2) / 1e5, dev(3) / 1e5, dev(4) / 1e5, dev(5) * 1e3, dev(6) * 1e3);
    // the run is a real transient: start-up to ~0.4 rpm with the loop at tens of bar
    assert!(peak(0) > 0.3 * RPM && peak(1) > 40e5, "peak speed {} rpm, p_A {} bar", peak(0) / RPM, peak(1) / 1e5);
    // integrator accuracy relative to the peak of each quantity (measured: 1.3e-7, 6e-6, 7e-6,
    // 4e-5, 4e-5, 1e-6, 1e-4); the chambers and the spool carry the 276 Hz ringing
    let limits = [1e-6, 3e-5, 3e-5, 1e-4, 1e-4, 1e-5, 3e-4];
    for (c, name) in ["speed", "p_A", "p_B", "pa", "pb", "xs", "xv"].iter().enumerate() {
        assert!(dev(c) < limits[c] * peak(c), "{}: deviation {:e} vs peak {:e}", name, dev(c), peak(c));
    }
    // the ringing is not resolved to 1e-12 m any more (the old norm took 34 steps per doStep here, at deviations 3-5x smaller)
    assert!(steps < 8.0, "{} integrator steps per 1 ms doStep", steps);
}

#[test]
fn tangential_swing_on_the_compliant_boom_matches_the_pendulum_in_series_with_the_tip() {
    // Hand model (docs/seed002.md): the load (m = 60.5 t) on the pendulum spring m g / l in
    // series with the boom tip's lateral stiffness k_b = 3 E I / L^3 (2.44e4 N/m), the boom as
    // its cantilever tip mass 33/140 mu L; superstructure held (a 1e5 m radius of gyration makes
    // it immovable, as the hydraulic drive holds it). 2-DOF eigenproblem: T1 = 19.88 s, f2 = 0.259 Hz. The
    // bare pendulum 2 pi sqrt(l/g) = 17.08 s (the doc's former figure) is 14 % off.
    let mut m = init(&slewing_mechanics::INFO, P { reals: &[("load.initial_offset_tangential", 0.5), ("superstructure.radius_of_gyration", 1e5)], ..Default::default() });
    let l = get(&mut m, "load.pendulum_length");
    let (e, i, len, mu, mass, g) = (1.08e11, 0.0665, 96.0, 550.0, 55e3 + 5526.0, 9.81);
    let (kb, mt, kp) = (3.0 * e * i / (len * len * len), 33.0 / 140.0 * mu * len, mass * g / l);
    // det(K − w² M) = 0 for M = diag(mt, m), K = [[kb + kp, −kp], [−kp, kp]]
    let (a, b, c) = (mt * mass, -((kb + kp) * mass + kp * mt), kb * kp);
    let w1 = ((-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)).sqrt();
    let hand = 2.0 * PI / w1;
    let (t, x) = free_run(&mut m, "load.swing_tangential", 120.0, 0.02);
    let tp = period(&t, &x);
    eprintln!("tangential swing period {tp:.3} s, hand (pendulum in series with the tip) {hand:.3} s, bare pendulum {:.3} s", 2.0 * PI * (l / g).sqrt());
    assert!((tp / hand - 1.0).abs() < 0.01, "hand model (pendulum in series with the boom tip): period {tp} s vs {hand} s");
}

#[path = "common/doc_table.rs"]
mod doc_table;

#[test]
fn calibrated_versus_predicted_table_matches_the_cosimulation() {
    // Every row of docs/seed002.md's calibrated-versus-predicted table, recomputed from the
    // Gauss-Seidel co-simulation at 2 ms (the step of docs/seed002_results.md), to the printed
    // resolution plus one communication step (times) or 0.1 %.
    let w = 0.5 * RPM;
    let rotary = |k: usize, speed: f64| -> Run {
        let p: &'static [(&'static str, f64)] = match k {
            1 => &[],
            2 => &[("controller.kp", 10.0), ("controller.tp", 0.12)],
            _ => &[("controller.kp", 25.0), ("controller.tp", 0.128)],
        };
        cosim(speed, P { reals: p, ..Default::default() }, 25.0)
    };
    let peak_tip = |r: &Run| r.tip.iter().map(|x| x.abs()).fold(0.0, f64::max) * 1e3;
    let runs: Vec<Run> = (1..=3).map(|k| rotary(k, w)).collect();
    // Fig. 10: rotary-1 gains, 0.1 ... 0.5 rpm; least-squares line and its R².
    let speeds = [0.1, 0.2, 0.3, 0.4];
    let mut tips: Vec<f64> = speeds.iter().map(|s| peak_tip(&rotary(1, s * RPM))).collect();
    tips.push(peak_tip(&runs[0]));
    let xs = [0.1, 0.2, 0.3, 0.4, 0.5];
    let (mx, my) = (xs.iter().sum::<f64>() / 5.0, tips.iter().sum::<f64>() / 5.0);
    let sxy: f64 = xs.iter().zip(&tips).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    let ss_res: f64 = xs.iter().zip(&tips).map(|(x, y)| (y - my - slope * (x - mx)).powi(2)).sum();
    let ss_tot: f64 = tips.iter().map(|y| (y - my).powi(2)).sum();
    let r2 = 1.0 - ss_res / ss_tot;
    let mut wrong = Vec::new();
    for row in doc_table::rows("seed002.md") {
        let (run, what) = row.id.split_once('.').unwrap_or_else(|| panic!("row id `{}`", row.id));
        let (model, tol) = if run == "fig10" {
            match what {
                "r2" => (r2, 0.0),
                "slope" => (slope, 1e-3 * slope),
                s => (tips[s.trim_start_matches("tip").parse::<usize>().expect("fig10.tipN") - 1], 1e-3 * tips[4]),
            }
        } else {
            let r = &runs[run.trim_start_matches("rotary").parse::<usize>().expect("rotaryN") - 1];
            match what {
                "rise" => (r.t.iter().zip(&r.speed).find(|(_, s)| **s >= 0.95 * w).map_or(f64::NAN, |x| *x.0), 2e-3),
                "stop" => (r.t.iter().zip(&r.speed).find(|(t, s)| **t > 10.0 && **s <= 0.05 * w).map_or(f64::NAN, |x| *x.0), 2e-3),
                "peak_tip" => (peak_tip(r), 1e-3 * peak_tip(r)),
                _ => panic!("docs/seed002.md: row id `{}` not understood", row.id),
            }
        };
        println!("{} ({}): doc {} model {:.4}", row.id, row.kind, row.model, model);
        if !((model - row.model).abs() <= row.resolution + tol) {
            wrong.push(format!("`{}` ({}): the table says {}, the co-simulation gives {:.4}", row.id, row.kind, row.model, model));
        }
    }
    assert!(wrong.is_empty(), "docs/seed002.md disagrees with the co-simulation:\n{}", wrong.join("\n"));
}
