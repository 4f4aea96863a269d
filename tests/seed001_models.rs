//! Seed-001 models (2-DOF pile-driver luffing mechanism and its load-sensing drive) through the
//! component API and the FMI layer: kinematic identities, Jacobian/Hessian against finite
//! differences, statics and Newton–Euler consistency, hydraulic hand checks and the three
//! retraction strategies.

use crane_fmu::components::luffing_2dof::{Geometry, MassProperties, Mechanism};
use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::Start;
use crane_fmu::models::{pile_luffing_drive as drv, pile_luffing_mechanics as mch};
use nalgebra::Vector2;

mod common;
use common::*;

/// Start value of a parameter of the mechanics FMU (the fitted geometry lives in its table).
fn par(name: &str) -> f64 {
    match mch::INFO.var_by_name(name).unwrap_or_else(|| panic!("{}", name)).start {
        Start::Real(x) => x,
        _ => panic!("{} is not real", name),
    }
}

fn mechanism() -> Mechanism {
    let g = par;
    Mechanism {
        geo: Geometry { b: Vector2::new(g("geometry.B_x"), g("geometry.B_y")), d: Vector2::new(g("geometry.D_x"), g("geometry.D_y")), ce: g("geometry.CE"), ba: g("geometry.BA") },
        mass: MassProperties {
            m: [g("mast.mass"), g("front.block_mass"), g("front.rod_mass"), g("frame.mass"), g("rear.rod_mass"), g("rear.block_mass")],
            inertia: [g("mast.inertia_B"), g("front.block_inertia"), g("front.rod_inertia"), g("frame.inertia_C"), g("rear.rod_inertia"), g("rear.block_inertia")],
            r: [g("mast.cg_distance"), g("front.block_cg"), g("front.rod_cg"), g("frame.cg_distance"), g("rear.rod_cg"), g("rear.block_cg")],
            gravity: 9.81,
        },
    }
}
fn d_max() -> [f64; 2] {
    [par("front.extended_length"), par("rear.extended_length")]
}
const STROKE: [f64; 2] = [3.84, 2.17];

fn grid() -> Vec<(f64, f64)> {
    let mut g = vec![];
    for i in 0..=12 {
        for k in 0..=12 {
            g.push((d_max()[0] - STROKE[0] * i as f64 / 12.0, d_max()[1] - STROKE[1] * k as f64 / 12.0));
        }
    }
    g
}

#[test]
fn forward_and_inverse_kinematics_are_inverse_over_the_workspace() {
    let m = mechanism();
    let mut worst: f64 = 0.0;
    for (d1, d2) in grid() {
        let (a, b) = m.angles(d1, d2).expect("workspace posture must close");
        let (l1, l2) = m.lengths(a, b);
        worst = worst.max((l1 - d1).abs()).max((l2 - d2).abs());
        // and the other way round
        let (a2, b2) = m.angles(l1, l2).unwrap();
        worst = worst.max((a2 - a).abs() * 20.0).max((b2 - b).abs() * 5.0);
        // the posture jets agree with the plain inverse position
        let p = m.posture(a, b);
        worst = worst.max((p.d1.v - l1).abs()).max((p.d2.v - l2).abs());
    }
    assert!(worst < 1e-9, "forward∘inverse error {:e} m", worst);
    // The seed's start and end postures: horizontal, and about vertical after both strokes.
    let (a0, _) = m.angles(d_max()[0], d_max()[1]).unwrap();
    let (a1, _) = m.angles(d_max()[0] - STROKE[0], d_max()[1] - STROKE[1]).unwrap();
    assert!(a0.to_degrees().abs() < 0.01, "start angle {}", a0.to_degrees());
    assert!((a1.to_degrees() - 90.0).abs() < 1.5, "end angle {}", a1.to_degrees());
}

#[test]
fn jacobian_and_hessian_agree_with_finite_differences() {
    let m = mechanism();
    let h = 1e-5;
    let mut worst_j: f64 = 0.0;
    let mut worst_h: f64 = 0.0;
    for (d1, d2) in grid() {
        let (a, b) = m.angles(d1, d2).unwrap();
        let p = m.posture(a, b);
        let q = [a, b];
        let shifted = |k: usize, s: f64| {
            let mut qq = q;
            qq[k] += s;
            m.posture(qq[0], qq[1])
        };
        for k in 0..2 {
            let (pp, pm) = (shifted(k, h), shifted(k, -h));
            for (jv, jp, jm) in [(&p.d1, &pp.d1, &pm.d1), (&p.d2, &pp.d2, &pm.d2), (&p.phi1, &pp.phi1, &pm.phi1), (&p.phi2, &pp.phi2, &pm.phi2)] {
                worst_j = worst_j.max((jv.g[k] - (jp.v - jm.v) / (2.0 * h)).abs());
                for i in 0..2 {
                    worst_h = worst_h.max((jv.h[i][k] - (jp.g[i] - jm.g[i]) / (2.0 * h)).abs());
                }
            }
            for b_ in 0..6 {
                let fd = (pp.cg[b_].v - pm.cg[b_].v) / (2.0 * h);
                worst_j = worst_j.max((p.cg[b_].g[k] - fd).norm());
                for i in 0..2 {
                    worst_h = worst_h.max((p.cg[b_].h[i][k] - (pp.cg[b_].g[i] - pm.cg[b_].g[i]) / (2.0 * h)).norm());
                }
            }
        }
        // Forward rates: q' = J⁻¹ d', q'' = J⁻¹(d'' − q'ᵀHq') against differences of the forward
        // position along d(t) = d0 + v t + a t²/2.
        let (v, acc) = (Vector2::new(-0.0468, -0.0426), Vector2::new(0.01, -0.02));
        let (qd, qdd) = crane_fmu::components::luffing_2dof::Mechanism::forward_rates(&p, &v, &acc).unwrap();
        let dt = 1e-3;
        let at = |t: f64| m.angles(d1 + v[0] * t + 0.5 * acc[0] * t * t, d2 + v[1] * t + 0.5 * acc[1] * t * t).unwrap();
        let (ap, bp) = at(dt);
        let (am, bm) = at(-dt);
        worst_j = worst_j.max((qd[0] - (ap - am) / (2.0 * dt)).abs()).max((qd[1] - (bp - bm) / (2.0 * dt)).abs());
        worst_h = worst_h.max((qdd[0] - (ap - 2.0 * a + am) / (dt * dt)).abs()).max((qdd[1] - (bp - 2.0 * b + bm) / (dt * dt)).abs());
    }
    assert!(worst_j < 1e-7, "Jacobian error {:e}", worst_j);
    assert!(worst_h < 1e-5, "Hessian error {:e}", worst_h);
}

#[test]
fn statics_hinge_forces_balance_gravity_in_every_posture() {
    let m = mechanism();
    let weight: f64 = m.mass.m.iter().sum::<f64>() * m.mass.gravity;
    for (d1, d2) in grid() {
        let (a, b) = m.angles(d1, d2).unwrap();
        let f = m.static_forces(a, b);
        let p = m.posture(a, b);
        let z = Vector2::zeros();
        let qdd = m.acceleration(&p, &z, &f);
        assert!(qdd.norm() < 1e-9, "holding forces do not hold: {:?}", qdd);
        let h = m.hinge_forces(&p, &z, &qdd, &f);
        // Sum of moments on the mast about B and on the frame about C, the pin E balance and the
        // ground reactions against the total weight (independent of the reduced dynamics).
        assert!(h.residual_mast.abs() < 1e-6 * weight * 20.0, "mast moment residual {}", h.residual_mast);
        assert!(h.residual_frame.abs() < 1e-6 * weight * 5.0, "frame moment residual {}", h.residual_frame);
        let ground = h.b + h.c + h.d;
        assert!((ground.y - weight).abs() < 1e-6 * weight && ground.x.abs() < 1e-6 * weight, "ground {:?} vs weight {}", ground, weight);
        // Total moment about C of the ground reactions balances the weight's moment.
        let mut mg = 0.0;
        for k in 0..6 {
            mg += p.cg[k].v.x * m.mass.m[k] * m.mass.gravity;
        }
        let cross = |r: Vector2<f64>, f: Vector2<f64>| r.x * f.y - r.y * f.x;
        let mr = cross(m.geo.b, h.b) + cross(m.geo.d, h.d);
        assert!((mr - mg).abs() < 1e-6 * weight * 20.0, "ground moment {} vs weight moment {}", mr, mg);
    }
}

#[test]
fn newton_euler_hinge_forces_are_consistent_with_the_reduced_dynamics_in_motion() {
    // Arbitrary rates and forces: the moment balances of mast and frame (not used to solve for
    // the hinge forces) close only if M, h and Q_g are right.
    let m = mechanism();
    for (n, (d1, d2)) in grid().into_iter().enumerate() {
        let (a, b) = m.angles(d1, d2).unwrap();
        let p = m.posture(a, b);
        let qd = Vector2::new(0.02 * ((n % 5) as f64 - 2.0), 0.03 * ((n % 3) as f64 - 1.0));
        let f = m.static_forces(a, b) + Vector2::new(2e4 * ((n % 7) as f64 - 3.0), -1.5e4 * ((n % 4) as f64 - 1.5));
        let qdd = m.acceleration(&p, &qd, &f);
        assert!(qdd.norm() > 1e-4);
        let h = m.hinge_forces(&p, &qd, &qdd, &f);
        assert!(h.residual_mast.abs() < 1e-3 && h.residual_frame.abs() < 1e-3, "residuals {} {}", h.residual_mast, h.residual_frame);
    }
}

fn instance(info: &'static ModelInfo, params: &[(&str, f64)], ints: &[(&str, i32)]) -> Instance {
    let mut i = Instance::new(info, "t", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    for (n, x) in params {
        let v = info.var_by_name(n).unwrap_or_else(|| panic!("{}", n));
        assert_eq!(i.set_real(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    for (n, x) in ints {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_integer(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    i.enter_initialization_mode();
    i
}


const M2D: [&str; 4] = ["front.velocity", "front.position", "rear.velocity", "rear.position"];
const D2M: [&str; 2] = ["front.force", "rear.force"];

/// Pass the coupled values both ways (initialisation).
fn exchange(m: &mut Instance, d: &mut Instance) {
    for n in M2D {
        let x = get(m, n);
        set(d, n, x);
    }
    for n in D2M {
        let x = get(d, n);
        set(m, n, x);
    }
}

/// One Gauss–Seidel communication step, mechanics first.
fn gs_step(m: &mut Instance, d: &mut Instance, t: f64, h: f64) {
    for n in D2M {
        let x = get(d, n);
        set(m, n, x);
    }
    assert_eq!(m.do_step(t, h), Status::Ok, "mechanics at t = {}", t);
    for n in M2D {
        let x = get(m, n);
        set(d, n, x);
    }
    assert_eq!(d.do_step(t, h), Status::Ok, "drive at t = {}", t);
}

struct Run {
    t: Vec<f64>,
    rows: Vec<Vec<f64>>,
    names: Vec<&'static str>,
    finish: f64,
}
impl Run {
    fn col(&self, n: &str) -> Vec<f64> {
        let k = self.names.iter().position(|x| *x == n).unwrap();
        self.rows.iter().map(|r| r[k]).collect()
    }
}

/// Gauss–Seidel co-simulation of the pair (mechanics first), like python/cranemaster.py.
fn cosim(strategy: i32, stop: f64, h: f64) -> Run {
    let mut m = instance(&mch::INFO, &[], &[]);
    let hold = [get(&mut m, "front.holding_force"), get(&mut m, "rear.holding_force")];
    let mut d = instance(&drv::INFO, &[], &[("strategy", strategy)]);
    set(&mut d, "front.holding_force", hold[0]);
    set(&mut d, "rear.holding_force", hold[1]);
    exchange(&mut m, &mut d);
    assert_eq!(m.exit_initialization_mode(), Status::Ok);
    assert_eq!(d.exit_initialization_mode(), Status::Ok);
    let names = vec!["mast.angle", "frame.angle", "front.position", "rear.position", "front.velocity", "rear.velocity", "hingeA.signed_force", "hingeB.force", "hingeC.signed_force", "hingeD.signed_force", "check.mast_moment_residual", "front.force", "rear.force", "front.rod_pressure", "rear.rod_pressure", "front.cap_pressure", "rear.cap_pressure", "supply.flow"];
    let mut run = Run { t: vec![], rows: vec![], names: names.clone(), finish: 0.0 };
    let n = (stop / h).round() as usize;
    let mut t = 0.0;
    for k in 0..n {
        gs_step(&mut m, &mut d, t, h);
        t += h;
        if k % 20 == 0 {
            let row: Vec<f64> = names.iter().map(|nm| if nm.starts_with("front.force") || nm.starts_with("rear.force") || nm.contains("pressure") || nm.starts_with("supply") { get(&mut d, nm) } else { get(&mut m, nm) }).collect();
            run.t.push(t);
            run.rows.push(row);
        }
        if run.finish == 0.0 && getb(&mut d, "luffing.done") {
            run.finish = get(&mut d, "luffing.finish_time");
        }
        if run.finish > 0.0 && run.t.last().is_some_and(|&tr| tr >= run.finish + 5.0) {
            break; // recorded past 5 s at rest after luffing: the end values
        }
    }
    run
}

fn sign_changes(alpha: &[f64], f: &[f64]) -> Vec<f64> {
    let mut out = vec![];
    for k in 1..f.len() {
        if (f[k - 1] < 0.0) != (f[k] < 0.0) {
            out.push(alpha[k].to_degrees());
        }
    }
    out
}

/// Quasi-static hinge-C force along C-E (tension +) at lengths (d1, d2) under the holding forces.
fn static_c(m: &Mechanism, d1: f64, d2: f64) -> (f64, f64) {
    let (a, b) = m.angles(d1, d2).unwrap();
    let p = m.posture(a, b);
    let f = m.static_forces(a, b);
    let h = m.hinge_forces(&p, &Vector2::zeros(), &Vector2::zeros(), &f);
    (a, -h.c.dot(&(p.e.v / p.e.v.norm())))
}

/// First α [deg] below 86° where the quasi-static hinge-C force changes sign along the path of
/// a strategy at the uniform speeds (eq. 36–37 without ramps).
fn static_c_sign_change(m: &Mechanism, strategy: i32) -> Option<f64> {
    let (dm, s, v) = (d_max(), STROKE, [0.0468, 0.0426]);
    let t_all = s[0] / v[0] + s[1] / v[1];
    let path = |t: f64| -> (f64, f64) {
        match strategy {
            1 => (dm[0] - (v[0] * (t - s[1] / v[1])).clamp(0.0, s[0]), dm[1] - (v[1] * t).min(s[1])),
            2 => (dm[0] - (v[0] * t).min(s[0]), dm[1] - (v[1] * (t - s[0] / v[0])).clamp(0.0, s[1])),
            _ => (dm[0] - (v[0] * t).min(s[0]), dm[1] - (v[1] * t).min(s[1])),
        }
    };
    let mut prev = static_c(m, dm[0], dm[1]);
    for k in 1..=4000 {
        let (d1, d2) = path(t_all * k as f64 / 4000.0);
        let cur = static_c(m, d1, d2);
        if cur.0.to_degrees() >= 86.0 {
            return None;
        }
        if (prev.1 < 0.0) != (cur.1 < 0.0) {
            return Some((prev.0 + (cur.0 - prev.0) * prev.1 / (prev.1 - cur.1)).to_degrees());
        }
        prev = cur;
    }
    None
}

#[test]
fn calibration_check_fitted_geometry_reproduces_its_fit_targets() {
    // CALIBRATION CHECK, not validation: scripts/fit_seed001_geometry.py fitted the lost
    // Table 1 to exactly these start forces, switch angles and sign changes (docs/seed001.md,
    // "Calibrated versus predicted"); this test only guards the fit against regressions. The
    // predictions are checked in calibrated_versus_predicted_table_matches_the_cosimulation.
    let m = mechanism();
    let (a0, b0) = m.angles(d_max()[0], d_max()[1]).unwrap();
    let p = m.posture(a0, b0);
    let f = m.static_forces(a0, b0);
    let h = m.hinge_forces(&p, &Vector2::zeros(), &Vector2::zeros(), &f);
    let u1 = Vector2::new(p.phi1.v.cos(), p.phi1.v.sin());
    let u2 = Vector2::new(p.phi2.v.cos(), p.phi2.v.sin());
    let (fa, fb, fc, fd) = (-h.a.dot(&u1) / 1e3, h.b.norm() / 1e3, -h.c.dot(&(p.e.v / p.e.v.norm())) / 1e3, -h.d.dot(&u2) / 1e3);
    eprintln!("start: A {:.1} B {:.1} C {:.1} D {:.1} kN (seed 363.8 360.7 -239.4 301.6)", fa, fb, fc, fd);
    for (x, seed) in [(fa, 363.8), (fb, 360.7), (fc, -239.4), (fd, 301.6)] {
        assert!((x - seed).abs() < 0.05 * seed.abs(), "calibration check (fit target): start force {} vs seed {}", x, seed);
    }
    // Section 2, condition 2: driving angle of the front cylinder at the start >= 10°.
    let (mast, cyl) = (p.a.v - m.geo.b, p.e.v - p.a.v);
    let drive_angle = 180.0 - (mast.dot(&cyl) / (mast.norm() * cyl.norm())).acos().to_degrees();
    assert!(drive_angle >= 9.95, "driving angle {}", drive_angle);
    // Switch angles of the paths (S1 rear in 35°, S2 front in 58°, S3 rear in 71°).
    let dm = d_max();
    let sw = [m.angles(dm[0], dm[1] - STROKE[1]), m.angles(dm[0] - STROKE[0], dm[1]), m.angles(dm[0] - 51.0 * 0.0468, dm[1] - STROKE[1])];
    for (x, seed) in sw.iter().zip([35.0, 58.0, 71.0]) {
        assert!((x.unwrap().0.to_degrees() - seed).abs() < 1.0, "switch {} vs {}", x.unwrap().0.to_degrees(), seed);
    }
    // Hinge C changes sign near the seed's 32° (S1) and 49° (S2); S3 changes sign too, but at
    // about 44°, not the seed's 4° (docs/seed001.md: irreconcilable with the start forces).
    let c: Vec<Option<f64>> = (1..=3).map(|s| static_c_sign_change(&m, s)).collect();
    eprintln!("quasi-static C sign changes: {:?} (seed 32, 49, 4)", c);
    assert!((c[0].unwrap() - 32.0).abs() < 1.5 && (c[1].unwrap() - 49.0).abs() < 1.5);
    assert!(c[2].unwrap() > 30.0 && c[2].unwrap() < c[1].unwrap());
}

#[test]
fn strategies_luff_the_mast_to_vertical_and_simultaneous_is_fastest() {
    let mut fin = [0.0; 4];
    let mech = mechanism();
    for s in 1..=3 {
        let r = cosim(s, 160.0, 5e-3);
        let alpha = r.col("mast.angle");
        let c = r.col("hingeC.signed_force");
        let a = r.col("hingeA.signed_force");
        let dd = r.col("hingeD.signed_force");
        let amax = alpha.iter().cloned().fold(f64::MIN, f64::max).to_degrees();
        eprintln!("strategy {}: finish {:.2} s, final alpha {:.2} deg, max {:.2}", s, r.finish, alpha.last().unwrap().to_degrees(), amax);
        eprintln!("  start A {:.1} D {:.1} C {:.1} B {:.1} kN; end A {:.1} D {:.1} C {:.1} B {:.1}", a[0] / 1e3, dd[0] / 1e3, c[0] / 1e3, r.col("hingeB.force")[0] / 1e3, a.last().unwrap() / 1e3, dd.last().unwrap() / 1e3, c.last().unwrap() / 1e3, r.col("hingeB.force").last().unwrap() / 1e3);
        eprintln!("  max rod pressures {:.1} {:.1} MPa", r.col("front.rod_pressure").iter().cloned().fold(0.0, f64::max) / 1e6, r.col("rear.rod_pressure").iter().cloned().fold(0.0, f64::max) / 1e6);
        assert!(r.finish > 0.0, "strategy {} did not finish", s);
        assert!((alpha.last().unwrap().to_degrees() - 90.0).abs() < 1.5);
        let res = r.col("check.mast_moment_residual").iter().cloned().fold(0.0, |m: f64, x| m.max(x.abs()));
        assert!(res < 1.0, "Newton-Euler residual {} N.m", res);
        // Near collinearity of D, E, A the frame is loaded along C-E only by its own weight, so
        // the hinge-C force changes sign there (seed 5.3): the coupled run follows the
        // quasi-static prediction of the fitted geometry (within 2°: the motion is slow).
        let c_at: Vec<f64> = sign_changes(&alpha, &c).into_iter().filter(|x| *x < 80.0).collect();
        let want = static_c_sign_change(&mech, s).unwrap();
        eprintln!("  C sign changes at alpha = {:?}, quasi-static {:.1}", c_at, want);
        assert!(!c_at.is_empty() && (c_at[0] - want).abs() < 2.0, "strategy {}: C changes sign at {:?}, quasi-static {}", s, c_at, want);
        fin[s as usize] = r.finish;
    }
    // Times: each pair alone at its speed, + 1 s delay, + 1.5 τ = 3 s per pair for its smooth
    // start (τ/2) and uniform-deceleration stop (τ). Both pairs together ask for
    // 42.3 + 38.5 = 80.8 L/min <= the rated 90 L/min, so strategy 3 is not flow-limited.
    let t_fast = 1.0 + 3.84 / 0.0468 + 3.0;
    let t_seq = t_fast + 2.17 / 0.0426 + 3.0;
    assert!((fin[3] - t_fast).abs() < 2.0, "strategy 3 took {} s, expected ≈ {}", fin[3], t_fast);
    for s in 1..=2 {
        assert!((fin[s] - t_seq).abs() < 4.0, "strategy {} took {} s, expected ≈ {}", s, fin[s], t_seq);
    }
    assert!(fin[3] < 0.7 * fin[1] && fin[3] < 0.7 * fin[2]);
}


#[test]
fn strategy_3_takes_the_seeds_82_s_at_uniform_speeds_within_the_rated_supply() {
    // Both nominal flows (80.8 L/min) fit in the rated 90 L/min: the front pair alone sets the time.
    let mut m = instance(&mch::INFO, &[], &[]);
    let hold = [get(&mut m, "front.holding_force"), get(&mut m, "rear.holding_force")];
    let mut d = instance(&drv::INFO, &[("front.holding_force", hold[0]), ("rear.holding_force", hold[1])], &[("strategy", 3)]);
    assert_eq!(m.exit_initialization_mode(), Status::Ok);
    assert_eq!(d.exit_initialization_mode(), Status::Ok);
    let h = 5e-3;
    let mut t = 0.0;
    let mut rear_done_alpha = f64::NAN;
    let mut v_mid = [0.0; 2];
    while t < 120.0 && !getb(&mut d, "luffing.done") {
        gs_step(&mut m, &mut d, t, h);
        t += h;
        if (t - 30.0).abs() < h / 2.0 {
            v_mid = [get(&mut m, "front.velocity"), get(&mut m, "rear.velocity")];
            // Flow balance at uniform speed: rod flow = 2·A_ann·cos γ·|v| (front), up to the
            // compressibility term V/β·dp/dt (the rod pressure falls ~0.25 MPa/s: ≈ 1.2 %).
            let q = get(&mut d, "front.rod_flow");
            let a_ann = std::f64::consts::PI / 4.0 * (0.14f64.powi(2) - 0.1f64.powi(2));
            assert!((q - 2.0 * a_ann * 0.0873f64.cos() * (-v_mid[0])).abs() < 0.02 * q, "flow balance {} vs {}", q, 2.0 * a_ann * 0.0873f64.cos() * (-v_mid[0]));
            assert!(2.0 * a_ann * 0.0873f64.cos() * (-v_mid[0]) > q, "falling pressure must release oil");
        }
        if rear_done_alpha.is_nan() && getb(&mut d, "rear.retracted") {
            rear_done_alpha = get(&mut m, "mast.angle").to_degrees();
        }
    }
    let fin = get(&mut d, "luffing.finish_time");
    assert!(get(&mut d, "supply.flow") <= 1.5e-3 + 1e-9);
    eprintln!("strategy 3: {:.2} s, rear in at alpha = {:.1} deg, speeds {:?}", fin, rear_done_alpha, v_mid);
    assert!((v_mid[0] + 0.0468).abs() < 0.02 * 0.0468 && (v_mid[1] + 0.0426).abs() < 0.02 * 0.0426, "uniform speeds {:?}", v_mid);
    assert!((fin - (1.0 + 3.84 / 0.0468 + 3.0)).abs() < 1.5, "finish {}", fin);
    // The seed: the rear pair is in at α = 71°; the fitted geometry gives 70.5° (uniform speeds).
    assert!((rear_done_alpha - 71.0).abs() < 3.0, "rear done at {}", rear_done_alpha);
}

#[test]
fn mechanics_fmu_holds_the_start_and_end_postures_under_its_holding_forces() {
    let weight = (par("mast.mass") + 1200.0 + 600.0 + 1500.0 + 600.0 + 1200.0) * 9.81;
    for (x1, x2, label) in [(0.0, 0.0, "start"), (3.84, 2.17, "end"), (1.9, 1.0, "mid")] {
        let mut m = instance(&mch::INFO, &[("front.initial_retraction", x1), ("rear.initial_retraction", x2)], &[]);
        let hold = [get(&mut m, "front.holding_force"), get(&mut m, "rear.holding_force")];
        set(&mut m, "front.force", hold[0]);
        set(&mut m, "rear.force", hold[1]);
        assert_eq!(m.exit_initialization_mode(), Status::Ok);
        let a0 = get(&mut m, "mast.angle");
        let mut t = 0.0;
        for _ in 0..400 {
            assert_eq!(m.do_step(t, 5e-3), Status::Ok);
            t += 5e-3;
        }
        let da = (get(&mut m, "mast.angle") - a0).abs();
        let gy = get(&mut m, "check.ground_force_y");
        let (fa, fb, fc, fd) = (get(&mut m, "hingeA.signed_force"), get(&mut m, "hingeB.force"), get(&mut m, "hingeC.signed_force"), get(&mut m, "hingeD.signed_force"));
        eprintln!("{}: alpha {:.2} deg, A {:.1} B {:.1} C {:.1} D {:.1} kN (holding {:.1} {:.1})", label, a0.to_degrees(), fa / 1e3, fb / 1e3, fc / 1e3, fd / 1e3, hold[0] / 1e3, hold[1] / 1e3);
        assert!(da < 1e-9, "{}: mast moved {:e} rad", label, da);
        assert!((gy - weight).abs() < 1e-6 * weight, "{}: ground {} vs weight {}", label, gy, weight);
        assert!(get(&mut m, "check.mast_moment_residual").abs() < 1e-3 && get(&mut m, "check.frame_moment_residual").abs() < 1e-3);
        // A carries F1 and D carries F2 up to the weight of the cylinder parts (seed 5.3).
        assert!((fa + hold[0]).abs() < 0.05 * hold[0].abs() + 15e3, "{}: A {} vs F1 {}", label, fa, hold[0]);
        assert!((fd + hold[1]).abs() < 0.05 * hold[1].abs() + 15e3, "{}: D {} vs F2 {}", label, fd, hold[1]);
        if label == "end" {
            // Near vertical the mast weight goes almost straight into B (seed: B 75.6 kN, A 7.5 kN).
            // Calibration check: the end forces were fit targets (docs/seed001.md).
            assert!((fb - 75.6e3).abs() < 5e3 && fb > par("mast.mass") * 9.81, "calibration check (fit target): end B {}", fb);
            assert!(fa.abs() < 30e3, "end A {}", fa);
        }
    }
}

#[test]
fn external_valve_commands_set_load_independent_speeds_in_both_directions() {
    // Strategy 0: a third-party controller opens the sections. Retracting (u > 0) the LS valve
    // makes the speed u·v_i whatever the load (pressure-compensated meter-in). Extending (u < 0)
    // the tension load overruns: without counterbalance valves the speed is set by the rod-side
    // meter-out orifice alone, 2·c·A_ann·v = Cd·|u|·A_out·(A_ann/A_cap)·√(2 p_rod/ρ) (hand check),
    // faster than the meter-in flow, so the cap side runs near cavitation.
    for (u1, u2, x1, x2) in [(0.5, 0.0, 1.0, 1.0), (0.5, 0.0, 3.0, 0.5), (0.0, 0.8, 2.0, 1.0), (-0.3, 0.0, 1.0, 1.0)] {
        // 15 s at 5 ms without holding valves, means over the last 5 s
        let (v, _, p_rod, _) = commanded([x1, x2], [u1, u2], false, 15.0, 5.0);
        let a_ann = [std::f64::consts::PI / 4.0 * (0.14f64.powi(2) - 0.01), std::f64::consts::PI / 4.0 * (0.14f64.powi(2) - 0.01)];
        let a_cap = [std::f64::consts::PI / 4.0 * 0.14f64.powi(2), std::f64::consts::PI / 4.0 * 0.14f64.powi(2)];
        let c = [0.0873f64.cos(), 1.0];
        let uu = [u1, u2];
        let want: Vec<f64> = (0..2).map(|i| {
            if uu[i] >= 0.0 {
                -uu[i] * [0.0468, 0.0426][i]
            } else {
                let q = 0.67 * (-uu[i]) * 5e-5 * a_ann[i] / a_cap[i] * (2.0 * p_rod[i] / 870.0).sqrt();
                q / (2.0 * c[i] * c[i] * a_ann[i]) // planar rate = real rate / c
            }
        }).collect();
        eprintln!("u = ({}, {}) at x = ({}, {}): v = ({:.5}, {:.5}) m/s, want ({:.5}, {:.5})", u1, u2, x1, x2, v[0], v[1], want[0], want[1]);
        for i in 0..2 {
            // 8 %: the hand check uses the mean rod pressure and neglects the compliance of the
            // cavitating cap side (the overrunning pair rides on a rippling rod pressure)
            assert!((v[i] - want[i]).abs() < 0.08 * want[i].abs().max(0.0468), "pair {}: v = {} want {}", i, v[i], want[i]);
        }
    }
}

/// Pair under external commands from a posture; returns (mean planar velocities, mean cap
/// pressures, mean rod pressures) over the last `avg` s of `dur` s, and the mast angle history;
/// checks that strategy 0 schedules nothing.
fn commanded(x: [f64; 2], u: [f64; 2], holding: bool, dur: f64, avg: f64) -> ([f64; 2], [f64; 2], [f64; 2], Vec<f64>) {
    let mut m = instance(&mch::INFO, &[("front.initial_retraction", x[0]), ("rear.initial_retraction", x[1])], &[]);
    let hold = [get(&mut m, "front.holding_force"), get(&mut m, "rear.holding_force")];
    let mut d = instance(&drv::INFO, &[("front.holding_force", hold[0]), ("rear.holding_force", hold[1])], &[("strategy", 0)]);
    let hv = drv::INFO.var_by_name("holding_valves").unwrap().vr;
    assert_eq!(d.set_boolean(&[hv], &[holding]), Status::Ok);
    exchange(&mut m, &mut d);
    assert_eq!(m.exit_initialization_mode(), Status::Ok);
    assert_eq!(d.exit_initialization_mode(), Status::Ok);
    set(&mut d, "front.command", u[0]);
    set(&mut d, "rear.command", u[1]);
    let (h, mut t) = (5e-3, 0.0);
    let n = (dur / h).round() as usize;
    let n0 = ((dur - avg) / h).round() as usize;
    let (mut v, mut pc, mut pr, mut cnt) = ([0.0; 2], [0.0; 2], [0.0; 2], 0.0);
    let mut alpha = vec![];
    for k in 0..n {
        gs_step(&mut m, &mut d, t, h);
        t += h;
        alpha.push(get(&mut m, "mast.angle"));
        if k >= n0 {
            for (i, ch) in ["front", "rear"].iter().enumerate() {
                v[i] += get(&mut m, &format!("{}.velocity", ch));
                pc[i] += get(&mut d, &format!("{}.cap_pressure", ch));
                pr[i] += get(&mut d, &format!("{}.rod_pressure", ch));
            }
            cnt += 1.0;
        }
    }
    assert!(!getb(&mut d, "luffing.done"), "no schedule in strategy 0");
    (v.map(|x| x / cnt), pc.map(|x| x / cnt), pr.map(|x| x / cnt), alpha)
}

#[test]
fn holding_valves_hold_the_mast_and_meter_an_overrunning_extension() {
    // Closed (u = 0) in a mid posture: the valves lock both chambers of both pairs (pilots vented,
    // load pressures below the 29 MPa crack setting): the mast holds within the oil compliance.
    let (_, _, _, alpha) = commanded([1.9, 1.0], [0.0, 0.0], true, 10.0, 1.0);
    let drift = alpha.iter().map(|a| (a - alpha[0]).abs()).fold(0.0, f64::max).to_degrees();
    eprintln!("closed: drift {:.2e} deg over 10 s", drift);
    assert!(drift < 0.01, "mast drifted {} deg with the holding valves closed", drift);
    // Lowering the mast (extending the front pair, u = -0.3) under its tension load: with holding
    // valves the speed is the meter-in flow's, 0.3 v1 (the rod-side valve throttles until the cap
    // pressure pilots it open), and the cap stays pressurised at about (p_crack - p_rod)/a.
    let (v, pc, pr, _) = commanded([1.0, 1.0], [-0.3, 0.0], true, 15.0, 5.0);
    let (crack, ratio) = (29e6, 4.0);
    eprintln!("overrunning, holding valves: v1 {:.5} m/s (want {:.5}), cap {:.2} MPa, rod {:.2} MPa", v[0], 0.3 * 0.0468, pc[0] / 1e6, pr[0] / 1e6);
    assert!((v[0] - 0.3 * 0.0468).abs() < 0.03 * 0.3 * 0.0468, "extension speed {}", v[0]);
    assert!(pc[0] > 1e6 && (pc[0] - (crack - pr[0]) / ratio).abs() < 0.05e6, "cap pressure {} must sit at (p_crack - p_rod)/a", pc[0]);
    assert!(v[1].abs() < 1e-4, "rear pair locked");
    // Without them the same command overruns: faster than the meter-in flow, cap near cavitation.
    let (v0, pc0, _, _) = commanded([1.0, 1.0], [-0.3, 0.0], false, 15.0, 5.0);
    eprintln!("overrunning, no holding valves: v1 {:.5} m/s, cap {:.2} MPa", v0[0], pc0[0] / 1e6);
    assert!(v0[0] > 1.5 * 0.3 * 0.0468 && pc0[0] < 0.2e6);
}

#[test]
fn the_valve_start_latches_at_the_communication_point_whatever_the_masters_time_rounding() {
    // The start (start_delay = 1 s) is looked at only at communication points. A master that adds
    // h = 0.5 ms 2000 times reaches 1 - 5.5e-14 s, one that counts integer nanoseconds (libcosim)
    // reaches 1 s exactly (its h is then t[k+1] - t[k], 5e-4 to within a few ulp). Both must open
    // the front section at that point: 0.5 ms later the opening is the smooth start
    // 3 s^2 - 2 s^3 at s = 0.5 ms / tau (tau = 2 s), far from the stroke end. Latched one step
    // late, it would be 0 (and every later value shifted by a step: 5e-4 of the mast angle over 3 s
    // between libcosim and the hand-built master, before this was fixed).
    let h = 5e-4;
    let s = h / 2.0;
    let expected = s * s * (3.0 - 2.0 * s);
    let mut got = Vec::new();
    for ns_clock in [false, true] {
        let mut d = instance(&drv::INFO, &[], &[("strategy", 2)]);
        assert_eq!(d.exit_initialization_mode(), Status::Ok);
        let mut t = 0.0;
        if ns_clock {
            for k in 0..2001u64 {
                let (t0, t1) = ((k * 500_000) as f64 / 1e9, ((k + 1) * 500_000) as f64 / 1e9);
                assert_eq!(d.do_step(t0, t1 - t0), Status::Ok);
                t = t1;
            }
        } else {
            steps(&mut d, &mut t, 2000, h);
            assert!(t < 1.0, "the summed time {:e} is meant to fall short of 1 s", t);
            steps(&mut d, &mut t, 1, h);
        }
        let u = get(&mut d, "front.opening");
        eprintln!("ns clock {}: t = {:.17}, front opening {:e} (smooth start {:e})", ns_clock, t, u, expected);
        assert!((u - expected).abs() < 1e-9 * expected, "ns clock {}: opening {:e}, expected {:e}", ns_clock, u, expected);
        assert_eq!(get(&mut d, "rear.opening"), 0.0);
        got.push(u);
    }
    // what remains is the clocks' own 5.5e-14 s difference, 0.5 ms into the ramp: 2e-10 relative
    assert!((got[0] - got[1]).abs() < 1e-9 * expected);
}

#[path = "common/doc_table.rs"]
mod doc_table;

/// Value of `name` at time `t` (linear between the 0.1 s records of [`cosim`]).
fn at(run: &Run, name: &str, t: f64) -> f64 {
    let y = run.col(name);
    let k = run.t.iter().position(|&x| x >= t).expect("recorded until then");
    if k == 0 {
        return y[0];
    }
    let w = (t - run.t[k - 1]) / (run.t[k] - run.t[k - 1]);
    y[k - 1] + w * (y[k] - y[k - 1])
}

#[test]
fn calibrated_versus_predicted_table_matches_the_cosimulation() {
    // Every row of docs/seed001.md's calibrated-versus-predicted table, recomputed from the
    // Gauss–Seidel co-simulation at 5 ms (the step of docs/seed001_results.md), to the printed
    // resolution plus 0.1 % (the 0.1 s record grid of this master against the demo's).
    let runs: Vec<Run> = (1..=3).map(|s| cosim(s, 160.0, 5e-3)).collect();
    let mut wrong = Vec::new();
    for row in doc_table::rows("seed001.md") {
        let (s, what) = row.id.split_once('.').unwrap_or_else(|| panic!("row id `{}`", row.id));
        let r = &runs[s.trim_start_matches('s').parse::<usize>().expect("strategy") - 1];
        let deg: Vec<f64> = r.col("mast.angle").iter().map(|a| a.to_degrees()).collect();
        let luff: Vec<usize> = (0..r.t.len()).filter(|&k| r.t[k] <= r.finish).collect();
        let max_of = |name: &str| luff.iter().map(|&k| r.col(name)[k]).fold(f64::NEG_INFINITY, f64::max);
        let model = match what {
            "time" => r.finish,
            "end_A" => at(r, "hingeA.signed_force", r.finish + 5.0) / 1e3,
            "end_B" => at(r, "hingeB.force", r.finish + 5.0) / 1e3,
            "end_C" => at(r, "hingeC.signed_force", r.finish + 5.0) / 1e3,
            "end_D" => at(r, "hingeD.signed_force", r.finish + 5.0) / 1e3,
            "peak_A" => max_of("hingeA.signed_force") / 1e3,
            "peak_D" => max_of("hingeD.signed_force") / 1e3,
            "max_C86" => luff.iter().filter(|&&k| deg[k] < 86.0).map(|&k| r.col("hingeC.signed_force")[k]).fold(f64::NEG_INFINITY, f64::max) / 1e3,
            "c_sign" => sign_changes(&r.col("mast.angle"), &r.col("hingeC.signed_force"))[0],
            "front_rod_peak" => max_of("front.rod_pressure") / 1e6,
            "supply_peak" => max_of("supply.flow") * 60e3,
            _ => panic!("docs/seed001.md: row id `{}` not understood", row.id),
        };
        println!("{} ({}): doc {} model {:.4}", row.id, row.kind, row.model, model);
        if (model - row.model).abs() > row.resolution + 1e-3 * row.model.abs() {
            wrong.push(format!("`{}` ({}): the table says {}, the co-simulation gives {:.4}", row.id, row.kind, row.model, model));
        }
    }
    assert!(wrong.is_empty(), "docs/seed001.md disagrees with the co-simulation:\n{}", wrong.join("\n"));
}
