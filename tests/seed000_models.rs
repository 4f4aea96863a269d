//! Seed-000 models through the FMI layer (Rust side): static equilibrium against beam
//! theory, bending frequencies against the analytic cantilever, energy conservation, valve
//! and relief-valve steady states against hand calculations.

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::models::{crane_drive, crane_mechanics};

mod common;
use common::*;

fn instance(info: &'static ModelInfo, params: &[(&str, f64)], ints: &[(&str, i32)], bools: &[(&str, bool)]) -> Instance {
    let mut i = Instance::new(info, "t", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    for (n, x) in params {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_real(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    for (n, x) in ints {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_integer(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    for (n, x) in bools {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_boolean(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}




const G: f64 = 9.81;
const MB: f64 = 8000.0;
const LB: f64 = 30.0;
const EI: f64 = 8.4e8;
const ML: f64 = 5300.0;

/// Hand calculation at boom angle `th` (rigid geometry, loads on the undeformed boom):
/// holding force from the moment balance about the foot, and the tip deflection of the
/// cantilever (clamped in the floating frame at the foot) by superposition of beam-theory
/// cases: uniform weight, payload at the tip, the normal component of the cylinder force at
/// s_P and the moment of its axial component about the boom axis (eye offset d_P).
fn hand(th: f64) -> (f64, f64) {
    let (s, c) = th.sin_cos();
    let (sp, dp) = (7.0, -0.5);
    let p = [c * sp - s * dp, s * sp + c * dp];
    let d = [p[0] - 1.0, p[1] + 2.2];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let u = [d[0] / l, d[1] / l];
    let h = u[1] * p[0] - u[0] * p[1];
    let force = G * (MB * LB / 2.0 + ML * LB) * c / h;
    let q = MB / LB * G * c;
    let pt = ML * G * c;
    let fn_ = force * (-s * u[0] + c * u[1]);
    let fa = force * (c * u[0] + s * u[1]);
    let m = -dp * fa;
    let w = -q * LB.powi(4) / (8.0 * EI) - pt * LB.powi(3) / (3.0 * EI) + fn_ * sp * sp * (3.0 * LB - sp) / (6.0 * EI) + m * sp * (2.0 * LB - sp) / (2.0 * EI);
    (force, w)
}

#[test]
fn static_equilibrium_matches_beam_theory_and_holds_still() {
    for deg in [10.0f64, 45.0] {
        let th = deg.to_radians();
        let mut m = instance(&crane_mechanics::INFO, &[("boom.initial_angle", th)], &[], &[]);
        let (f_hand, w_hand) = hand(th);
        let f0 = get(&mut m, "cylinder.initial_force");
        let w0 = get(&mut m, "boom.tip_deflection");
        eprintln!("{} deg: F0/hand - 1 = {:.2e}, w/hand - 1 = {:.2e}", deg, f0 / f_hand - 1.0, w0 / w_hand - 1.0);
        // The deflection shifts the payload's moment arm by about w*sin(th)/L (1 % at 45 deg).
        assert!((f0 / f_hand - 1.0).abs() < 0.015, "{} deg: F0 = {} vs hand {}", deg, f0, f_hand);
        assert!((w0 / w_hand - 1.0).abs() < 0.02, "{} deg: tip deflection {} vs beam theory {}", deg, w0, w_hand);
        assert!((get(&mut m, "rope.force") / (ML * G) - 1.0).abs() < 1e-9);
        assert!(get(&mut m, "payload.swing_angle").abs() < 1e-12);
        assert!((get(&mut m, "boom.tip_y") - get(&mut m, "payload.y") - get(&mut m, "payload.pendulum_length")).abs() < 1e-9);
        set(&mut m, "cylinder.force", f0);
        let mut t = 0.0;
        steps(&mut m, &mut t, 1000, 1e-3);
        assert!((get(&mut m, "boom.angle") - th).abs() < 1e-9, "boom moved");
        assert!((get(&mut m, "boom.tip_deflection") - w0).abs() < 1e-9, "tip moved");
        assert!((get(&mut m, "rope.force") / (ML * G) - 1.0).abs() < 1e-8);
        // The foot carries weight and cylinder force: R_A = -F u - (m_b + m_L) g
        let fx = get(&mut m, "foot.force_x");
        let fy = get(&mut m, "foot.force_y");
        let fc = get(&mut m, "cylinder.initial_force");
        // Cylinder direction on the undeformed boom (the eye moves by w(s_P) ~ 5 cm).
        let (s, c) = th.sin_cos();
        let p = [c * 7.0 + s * 0.5, s * 7.0 - c * 0.5];
        let d = [p[0] - 1.0, p[1] + 2.2];
        let ln = (d[0] * d[0] + d[1] * d[1]).sqrt();
        eprintln!("foot: {:.2e} {:.2e}", (fx + fc * d[0] / ln) / fc, (fy + fc * d[1] / ln - (MB + ML) * G) / fc);
        assert!((fx + fc * d[0] / ln).abs() < 2e-3 * fc, "foot x {} vs {}", fx, -fc * d[0] / ln);
        assert!((fy + fc * d[1] / ln - (MB + ML) * G).abs() < 2e-3 * fc, "foot y {} vs {}", fy, -fc * d[1] / ln + (MB + ML) * G);
    }
}

#[test]
fn bending_frequencies_match_the_analytic_cantilever_and_converge() {
    let mu = MB / LB;
    let f1_exact = 1.875_104_068_711_961f64.powi(2) / (2.0 * std::f64::consts::PI) * (EI / (mu * LB.powi(4))).sqrt();
    let f2_exact = 4.694_091_132_974_175f64.powi(2) / (2.0 * std::f64::consts::PI) * (EI / (mu * LB.powi(4))).sqrt();
    let mut prev = f64::INFINITY;
    let mut errs = vec![];
    for n in [1, 2, 4, 8, 16] {
        let mut m = instance(&crane_mechanics::INFO, &[], &[("boom.elements", n)], &[]);
        let f1 = get(&mut m, "boom.frequency_1");
        assert!(f1 >= f1_exact * (1.0 - 1e-10) && f1 < prev, "n = {}: {} (exact {})", n, f1, f1_exact);
        errs.push(f1 / f1_exact - 1.0);
        prev = f1;
    }
    // Hermite elements: frequency error falls like n^-4.
    eprintln!("f1 errors {:?}", errs);
    assert!(errs[3] < errs[2] / 8.0, "{:?}", errs);
    let mut m = instance(&crane_mechanics::INFO, &[], &[], &[]);
    assert!((get(&mut m, "boom.frequency_1") / f1_exact - 1.0).abs() < 0.02);
    assert!((get(&mut m, "boom.frequency_2") / f2_exact - 1.0).abs() < 0.02);
    // And the static tip deflection converges to the same value for every element count
    // (nodal values of Hermite elements are exact for Euler-Bernoulli statics).
    let w: Vec<f64> = [2, 3, 6, 12]
        .iter()
        .map(|&n| {
            let mut m = instance(&crane_mechanics::INFO, &[], &[("boom.elements", n)], &[]);
            get(&mut m, "boom.tip_deflection")
        })
        .collect();
    for x in &w {
        assert!((x / w[3] - 1.0).abs() < 5e-3, "{:?}", w);
    }
}

#[test]
fn mechanics_conserves_energy_under_a_constant_force() {
    // With the rope damping off and a constant cylinder force (potential -F*l), the sum
    // E_mech - F*l is a constant of motion of the model. A constant force is only a weak
    // support (the boom slowly drifts towards an end stop, whose damping would dissipate), so
    // the check covers 8 s, 1.3 swing periods, with the piston clear of the stops.
    let mut m = instance(&crane_mechanics::INFO, &[("rope.damping", 0.0), ("boom.damping_ratio", 0.0), ("payload.initial_swing_angle", 5f64.to_radians())], &[], &[]);
    let f0 = get(&mut m, "cylinder.initial_force");
    set(&mut m, "cylinder.force", f0);
    let e = |m: &mut Instance| get(m, "mechanics.energy") - f0 * get(m, "cylinder.length");
    let e0 = e(&mut m);
    let swing = ML * G * 10.026 * (1.0 - 5f64.to_radians().cos());
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    let mut swing_seen: f64 = 0.0;
    for _ in 0..80 {
        steps(&mut m, &mut t, 100, 1e-3);
        worst = worst.max((e(&mut m) - e0).abs());
        swing_seen = swing_seen.max(get(&mut m, "payload.swing_angle").abs());
        let x = get(&mut m, "cylinder.position");
        assert!(x > 0.05 && x < 2.75, "piston at {} m: end stop engaged", x);
    }
    assert!(swing_seen > 4f64.to_radians(), "payload swings");
    eprintln!("energy drift {} J of {} J; angle {} pos {}", worst, swing, get(&mut m, "boom.angle"), get(&mut m, "cylinder.position"));
    assert!(worst < 1e-5 * swing, "energy drift {} J of a {} J swing", worst, swing);
}

fn drive(params: &[(&str, f64)], bools: &[(&str, bool)]) -> Instance {
    instance(&crane_drive::INFO, params, &[], bools)
}

const AA: f64 = std::f64::consts::PI / 4.0 * 0.32 * 0.32;
const AB: f64 = std::f64::consts::PI / 4.0 * (0.32 * 0.32 - 0.22 * 0.22);

#[test]
fn drive_starts_in_equilibrium_with_the_initial_force() {
    // Leak-free: pb locked at its preload, pa carries the force, spool centred.
    let mut d = drive(&[("cylinder.initial_force", 1.0e6), ("cylinder.leakage_coefficient", 0.0)], &[]);
    set(&mut d, "cylinder.position", 0.5);
    let mut t = 0.0;
    steps(&mut d, &mut t, 500, 1e-3);
    assert!((get(&mut d, "cylinder.force") - 1.0e6).abs() < 1e-6, "{}", get(&mut d, "cylinder.force"));
    assert!((get(&mut d, "cylinder.pressure_b") - 1e6).abs() < 1e-6);
    assert!((get(&mut d, "cylinder.pressure_a") - (1e6 + 1e6 * AB) / AA).abs() < 1e-6);
    assert_eq!(get(&mut d, "valve.spool_position"), 0.0);
    // With leakage (default) the rest state is the valve bridge's: pa + pb = ps, the spool open
    // just enough that P->a and b->T both pass the leakage flow CL (pa - pb), held by the PI
    // integrator; nothing drifts.
    let cl = 1e-11;
    let mut d = drive(&[("cylinder.initial_force", 1.0e6)], &[]);
    set(&mut d, "cylinder.position", 0.5);
    let mut t = 0.0;
    steps(&mut d, &mut t, 2000, 1e-3);
    let pa = (1.0e6 + 25e6 * AB) / (AA + AB);
    let pb = 25e6 - pa;
    let ql = cl * (pa - pb);
    let bv = 1.795e-3 / (5e-3 * 3.5e6f64.sqrt());
    assert!((get(&mut d, "cylinder.force") / 1.0e6 - 1.0).abs() < 1e-9, "{}", get(&mut d, "cylinder.force"));
    assert!((get(&mut d, "cylinder.pressure_a") / pa - 1.0).abs() < 1e-9, "pa {} vs {}", get(&mut d, "cylinder.pressure_a"), pa);
    assert!((get(&mut d, "cylinder.pressure_b") / pb - 1.0).abs() < 1e-9);
    assert!((get(&mut d, "cylinder.leakage_flow") / ql - 1.0).abs() < 1e-9);
    assert!((get(&mut d, "valve.flow_a") / ql - 1.0).abs() < 1e-6 && (get(&mut d, "valve.flow_b") / ql - 1.0).abs() < 1e-6);
    let xv = ql / (bv * (25e6 - pa).sqrt());
    assert!((get(&mut d, "valve.spool_position") / xv - 1.0).abs() < 1e-3, "xv {} vs {}", get(&mut d, "valve.spool_position"), xv);
}

#[test]
fn valve_flows_follow_the_turbulent_law_at_steady_piston_speed() {
    // Controller off, spool at 60 %; the piston extends at v: steady chamber pressures from
    // Qa = Bv xv sqrt(ps - pa) = Aa v and Qb = Bv xv sqrt(pb - pT) = Ab v.
    let mut d = drive(&[("cylinder.leakage_coefficient", 0.0)], &[("controller.enabled", false)]);
    set(&mut d, "valve.command", 0.6);
    let (v, h) = (0.02, 1e-3);
    set(&mut d, "cylinder.velocity", v);
    let mut x = 0.5;
    let mut t = 0.0;
    for _ in 0..3000 {
        set(&mut d, "cylinder.position", x);
        assert_eq!(d.do_step(t, h), Status::Ok);
        t += h;
        x += v * h;
    }
    let bv = 1.795e-3 / (5e-3 * 3.5e6f64.sqrt());
    assert!((get(&mut d, "valve.flow_coefficient") / bv - 1.0).abs() < 1e-12);
    let xv = 0.6 * 5e-3;
    assert!((get(&mut d, "valve.spool_position") - xv).abs() < 1e-9);
    let pa = 25e6 - (AA * v / (bv * xv)).powi(2);
    let pb = (AB * v / (bv * xv)).powi(2);
    assert!((get(&mut d, "cylinder.pressure_a") / pa - 1.0).abs() < 1e-3, "pa {} vs {}", get(&mut d, "cylinder.pressure_a"), pa);
    assert!((get(&mut d, "cylinder.pressure_b") / pb - 1.0).abs() < 2e-3, "pb {} vs {}", get(&mut d, "cylinder.pressure_b"), pb);
    assert!((get(&mut d, "valve.flow_a") / (AA * v) - 1.0).abs() < 1e-4);
    assert!((get(&mut d, "valve.flow_b") / (AB * v) - 1.0).abs() < 1e-4);
    let f = get(&mut d, "cylinder.pressure_a") * AA - get(&mut d, "cylinder.pressure_b") * AB - 5e4 * v;
    assert!((get(&mut d, "cylinder.force") - f).abs() < 1e-6 * f);
}

#[test]
fn cross_port_relief_valves_cap_the_pressure_difference_and_feed_the_other_chamber() {
    let (pr, r) = (15e6, 5.4e8);
    // s1: spool fully open P->a, b->T, piston blocked. pa rises until s1 opens; its flow goes
    // into chamber b and leaves through b->T: Q(P->a) = Qr1 = Q(b->T) (+ the leakage, off here).
    let mut d = drive(&[("cylinder.leakage_coefficient", 0.0), ("relief_valve_1.set_pressure", pr)], &[("controller.enabled", false)]);
    set(&mut d, "valve.command", 1.0);
    set(&mut d, "cylinder.position", 1.4);
    let mut t = 0.0;
    let mut peak: f64 = 0.0;
    // (the common mode pa + pb settles through the valve edges with tau ~ 0.2 s)
    for _ in 0..6000 {
        steps(&mut d, &mut t, 1, 1e-3);
        peak = peak.max(get(&mut d, "cylinder.pressure_a") - get(&mut d, "cylinder.pressure_b"));
    }
    let (pa, pb, q1) = (get(&mut d, "cylinder.pressure_a"), get(&mut d, "cylinder.pressure_b"), get(&mut d, "relief_valve_1.flow"));
    eprintln!("s1: pa {} pb {} Qr1 {} Qa {} Qb {}", pa, pb, q1, get(&mut d, "valve.flow_a"), get(&mut d, "valve.flow_b"));
    assert!(q1 > 1e-4, "s1 passes flow: {}", q1);
    assert!(((pa - pb) - (pr + r * q1)).abs() < 1e3, "pa - pb = {} vs setting + R Q = {}", pa - pb, pr + r * q1);
    assert!(peak < pr + r * q1 + 2e5, "overshoot {}", peak);
    assert!((get(&mut d, "valve.flow_a") / q1 - 1.0).abs() < 1e-6, "P->a feeds s1");
    assert!((get(&mut d, "valve.flow_b") / q1 - 1.0).abs() < 1e-6, "s1 discharges into b, b->T returns it");
    assert_eq!(get(&mut d, "relief_valve_2.flow"), 0.0);
    // Hand calculation of the steady flow: Bv xv sqrt(ps - pa) = Q = Bv xv sqrt(pb), pa - pb = pr + R Q.
    let bvx = 1.795e-3 / 3.5e6f64.sqrt();
    let q = {
        let (mut lo, mut hi) = (0.0, 1e-2);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            let pb = (m / bvx).powi(2);
            let pa = pb + pr + r * m;
            if bvx * (25e6 - pa).max(0.0).sqrt() > m { lo = m } else { hi = m }
        }
        lo
    };
    assert!((q1 / q - 1.0).abs() < 1e-3, "Qr1 {} vs hand {}", q1, q);
    // s2: valve closed, the load pulls the piston out at v: chamber b is compressed, its whole
    // displaced flow Ab v crosses s2 into chamber a (which cavitates: Aa v > Ab v).
    let v = 0.01;
    let mut d = drive(&[("cylinder.leakage_coefficient", 0.0), ("relief_valve_2.set_pressure", pr)], &[("controller.enabled", false)]);
    set(&mut d, "cylinder.velocity", v);
    let mut x = 1.4;
    let mut t = 0.0;
    for _ in 0..3000 {
        set(&mut d, "cylinder.position", x);
        assert_eq!(d.do_step(t, 1e-3), Status::Ok);
        t += 1e-3;
        x += v * 1e-3;
    }
    let (pa, pb, q2) = (get(&mut d, "cylinder.pressure_a"), get(&mut d, "cylinder.pressure_b"), get(&mut d, "relief_valve_2.flow"));
    eprintln!("s2: pa {} pb {} Qr2 {}", pa, pb, q2);
    assert!((q2 / (AB * v) - 1.0).abs() < 1e-4, "Qr2 {} vs Ab v {}", q2, AB * v);
    assert!(((pb - pa) / (pr + r * AB * v) - 1.0).abs() < 1e-4, "pb - pa {} vs {}", pb - pa, pr + r * AB * v);
    assert!(pa < 0.0 && pa > -1.01e5, "chamber a at the cavitation limit: {}", pa);
    assert_eq!(get(&mut d, "relief_valve_1.flow"), 0.0);
}

#[test]
fn pi_controller_integrates_the_angle_error() {
    // Piston held, a constant error e: vy = Kp (e + e t / Tp), the spool follows it.
    let mut d = drive(&[("cylinder.leakage_coefficient", 0.0)], &[]);
    let e = 1e-3;
    set(&mut d, "boom.desired_angle", 0.174_532_925_199_432_95 + e);
    let mut t = 0.0;
    steps(&mut d, &mut t, 2000, 1e-3);
    let vy = 0.15 * (e + e * t / 5.0);
    assert!((get(&mut d, "controller.command") - vy).abs() < 1e-9 * vy.max(1.0), "{} vs {}", get(&mut d, "controller.command"), vy);
    assert!((get(&mut d, "valve.spool_position") - vy).abs() < 0.01 * vy, "spool {} vs {}", get(&mut d, "valve.spool_position"), vy);
    // Kp is tunable between steps.
    set(&mut d, "controller.gain", 0.5);
    steps(&mut d, &mut t, 1, 1e-3);
    let vy2 = 0.5 * (e + e * t / 5.0);
    assert!((get(&mut d, "controller.command") - vy2).abs() < 1e-9);
}

/// Pendulum released at 2° with the PI holding the boom at `deg` (Gauss-Seidel, 1 ms, as
/// `cranemaster.cosimulate`): growth rate σ of the swing (slope of ln of the positive peaks)
/// and the mean power the dynamic cylinder force (F − F0) delivers to the boom over those periods.
fn pendulum_growth(deg: f64, kp: f64, stop: f64) -> (f64, f64) {
    let th = deg.to_radians();
    let mut m = instance(&crane_mechanics::INFO, &[("boom.initial_angle", th), ("payload.initial_swing_angle", 2f64.to_radians())], &[], &[]);
    let f0 = get(&mut m, "cylinder.initial_force");
    let (v, x) = (get(&mut m, "cylinder.velocity"), get(&mut m, "cylinder.position"));
    let params = [("cylinder.initial_force", f0), ("controller.gain", kp), ("boom.desired_angle", th), ("boom.angle", th), ("cylinder.velocity", v), ("cylinder.position", x)];
    let mut d = drive(&params, &[]);
    let h = 1e-3;
    let mut t = 0.0;
    let (mut p1, mut p2, mut w, mut v0) = (f64::NAN, f64::NAN, 0.0, v);
    let mut peaks: Vec<(f64, f64, f64)> = vec![];
    let f = get(&mut d, "cylinder.force");
    set(&mut m, "cylinder.force", f);
    while t < stop {
        assert_eq!(m.do_step(t, h), Status::Ok);
        for n in ["cylinder.velocity", "cylinder.position", "boom.angle"] {
            let y = get(&mut m, n);
            set(&mut d, n, y);
        }
        assert_eq!(d.do_step(t, h), Status::Ok);
        let v1 = get(&mut m, "cylinder.velocity");
        w += (get(&mut m, "cylinder.force") - f0) * 0.5 * (v0 + v1) * h;
        v0 = v1;
        let f = get(&mut d, "cylinder.force");
        set(&mut m, "cylinder.force", f);
        t += h;
        let p = get(&mut m, "payload.swing_angle");
        if p2 < p1 && p1 > p && p1 > 0.0 && t > 1.0 {
            peaks.push((t - h, p1.ln(), w));
        }
        p2 = p1;
        p1 = p;
    }
    let k = peaks.len() as f64;
    assert!(k >= 5.0, "{} peaks", k);
    let (mx, my) = (peaks.iter().map(|p| p.0).sum::<f64>() / k, peaks.iter().map(|p| p.1).sum::<f64>() / k);
    let sxy: f64 = peaks.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = peaks.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let (a, b) = (peaks[0], peaks[peaks.len() - 1]);
    (sxy / sxx, (b.2 - a.2) / (b.0 - a.0))
}

#[test]
fn pendulum_under_pi_control_decays_at_the_default_gain_and_grows_at_kp_025() {
    // docs/seed000.md "Pendulum damping under PI control": at 60° the drive (valve, PI, leakage)
    // is the only element that exchanges noticeable energy with the 0.155 Hz swing (rope
    // damping is axial, 3e-6 W). Monolithic linearisation (examples/seed000_probe.rs, exact
    // coupling): σ = −2.35e-4 1/s at Kp = 0.15, +3.19e-4 1/s at Kp = 0.25; the co-simulation
    // gives the same to 2 % at 1, 0.5 and 0.2 ms, so it is physics, not coupling error.
    let (s15, p15) = pendulum_growth(60.0, 0.15, 40.0);
    let (s25, p25) = pendulum_growth(60.0, 0.25, 40.0);
    eprintln!("60 deg: Kp 0.15 sigma {:.3e} 1/s, drive power {:.3e} W; Kp 0.25 sigma {:.3e} 1/s, drive power {:.3e} W", s15, p15, s25, p25);
    // Oracle: the monolithic linearisation (eigenvalues of the exactly coupled linear model,
    // examples/seed000_probe.rs), within 5 %: the estimate here is a log-linear fit to the peaks of
    // a finite (2°) swing over 6 periods of a co-simulation at 1 ms, whose coupling error is below
    // 2 % (docs/seed000.md: the same at 1, 0.5 and 0.2 ms).
    let (lin15, lin25) = (-2.35e-4, 3.19e-4);
    assert!((s15 / lin15 - 1.0).abs() < 0.05, "monolithic linearisation: default gain sigma {s15} vs {lin15} 1/s");
    assert!((s25 / lin25 - 1.0).abs() < 0.05, "monolithic linearisation: Kp 0.25 sigma {s25} vs {lin25} 1/s");
    // The check can fail: Kp 0.16 instead of 0.15 moves sigma well outside the 5 % band.
    let (s16, _) = pendulum_growth(60.0, 0.16, 40.0);
    eprintln!("60 deg: Kp 0.16 sigma {s16:.3e} 1/s");
    assert!((s16 / lin15 - 1.0).abs() > 0.1, "a 0.01 change of Kp must be caught: sigma {s16}");
    // the energy comes from / goes to the drive: its mean dynamic power has the sign of sigma
    assert!(p15 < 0.0 && p25 > 0.0, "drive power {} W (Kp 0.15), {} W (Kp 0.25)", p15, p25);
}
