//! The monolithic seed-003 reference (`crane_fmu::reference`): it completes the luffing
//! manoeuvre, converges as its tolerance tightens, locates the valve latch independently of
//! the output grid (its steps do not depend on the grid) and satisfies the quasi-static moment balance during the lift.

use crane_fmu::fmi::model::Values;
use crane_fmu::models::auger_drive;
use crane_fmu::models::auger_mechanics::{self, AugerMechanics};
use crane_fmu::reference::{seed003_reference, seed003_reference_default, ReferenceResult, CSV_COLUMNS};
use std::f64::consts::FRAC_PI_2;
use std::sync::OnceLock;

/// The nominal reference (300 s, rtol 1e-9, 0.01 s grid), computed once (~1 s in release).
fn nominal() -> &'static ReferenceResult {
    static R: OnceLock<ReferenceResult> = OnceLock::new();
    R.get_or_init(|| seed003_reference_default(300.0, 1e-9, 0.01))
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn output_grid_and_columns() {
    let r = seed003_reference_default(1.0, 1e-7, 0.03);
    // 0, 0.03, ..., 0.99, then the stop time itself.
    assert_eq!(r.len(), 35);
    assert_eq!(r.time[0], 0.0);
    assert!((r.time[1] - 0.03).abs() < 1e-15);
    assert_eq!(*r.time.last().unwrap(), 1.0);
    let mut csv = Vec::new();
    r.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), CSV_COLUMNS.join(","));
    assert_eq!(lines.count(), r.len());
    // Starts at rest on the transport rest with empty chambers.
    assert!(r.angle[0] <= 0.0 && r.angle[0] > -1e-3);
    assert_eq!(r.angular_velocity[0], 0.0);
    assert!(r.pressures.iter().all(|p| p[0] == 0.0));
}

#[test]
fn reference_reaches_vertical_and_settles() {
    let r = nominal();
    let tl = r.latch_time.expect("the boom must reach valve.close_angle");
    // (its value is checked against a hand calculation in
    // time_to_vertical_matches_the_quasi_static_hand_calculation)
    let max = r.angle.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert!(max >= FRAC_PI_2, "max angle {} deg", max.to_degrees());
    // Before the latch the angle is below 90 deg, after it it stays within 0.5 deg of vertical.
    for (k, &t) in r.time.iter().enumerate() {
        if t < tl - 1e-6 {
            assert!(r.angle[k] < FRAC_PI_2, "angle {} deg at {} s, before the latch", r.angle[k].to_degrees(), t);
        }
        if t > tl + 1.0 {
            assert!((r.angle[k] - FRAC_PI_2).abs() < 0.5f64.to_radians(), "angle {} deg at {} s", r.angle[k].to_degrees(), t);
        }
    }
    // Settled at the end: no motion, no creep.
    let n = r.len();
    assert!(r.angular_velocity[n - 1].abs() < 1e-6);
    // Peak cap pressure (the lift-off transient) above the luffing peak (hand-checked in
    // time_to_vertical_matches_the_quasi_static_hand_calculation) and
    // within the overshoot of a valve opening over 2 s (< 5 %, an instant opening gives ≈14 MPa).
    let pk = r.peak_cap_pressure();
    let (_, p3_hand, _) = hand_time_to_vertical(&Values::from_table(auger_mechanics::VARIABLES), &Values::from_table(auger_drive::VARIABLES));
    assert!(pk >= p3_hand && pk < 1.05 * p3_hand, "hand calculation: peak cap pressure {pk} Pa vs the static {p3_hand} Pa");
}

#[test]
fn latch_time_is_independent_of_the_output_grid() {
    let a = nominal().latch_time.unwrap();
    let b = seed003_reference_default(240.0, 1e-9, 0.07).latch_time.unwrap();
    assert!((a - b).abs() < 1e-5, "latch times {a} vs {b}");
}

#[test]
fn integration_does_not_depend_on_the_output_grid() {
    // The integrator steps freely between the valve-ramp breakpoints and the grid is filled
    // from its continuous extension: the same steps on a 0.01 s and a 0.5 s grid, the same
    // latch, and the same values at the common times (up to the rounding of the grid times).
    let fine = seed003_reference_default(300.0, 1e-6, 0.01);
    let coarse = seed003_reference_default(300.0, 1e-6, 0.5);
    assert_eq!((fine.n_steps, fine.n_rejected), (coarse.n_steps, coarse.n_rejected));
    assert_eq!(fine.latch_time, coarse.latch_time);
    assert_eq!(coarse.len(), 601);
    for (j, &t) in coarse.time.iter().enumerate() {
        let k = (t / 0.01).round() as usize;
        assert!((fine.time[k] - t).abs() < 1e-9, "grid times {} vs {}", fine.time[k], t);
        assert!((fine.angle[k] - coarse.angle[j]).abs() < 1e-10, "angle at {t} s");
        assert!((fine.pressures[2][k] - coarse.pressures[2][j]).abs() < 1e-3, "cap pressure at {t} s");
    }
}

#[test]
fn reference_converges_when_the_tolerance_tightens() {
    let r9 = nominal();
    let r8 = seed003_reference_default(300.0, 1e-8, 0.01);
    let r7 = seed003_reference_default(300.0, 1e-7, 0.01);
    let d7 = max_abs_diff(&r7.angle, &r9.angle);
    let d8 = max_abs_diff(&r8.angle, &r9.angle);
    // 1e-7 is already within 1e-5 rad (0.0006 deg) of 1e-9 everywhere ...
    assert!(d7 < 1e-5, "angle 1e-7 vs 1e-9: {d7} rad");
    // ... and 1e-8 is closer still.
    assert!(d8 < d7, "angle differences do not shrink: 1e-7 {d7}, 1e-8 {d8}");
    let p7 = max_abs_diff(&r7.pressures[2], &r9.pressures[2]);
    assert!(p7 < 1e-4 * r9.peak_cap_pressure(), "cap pressure 1e-7 vs 1e-9: {p7} Pa");
    let f7 = max_abs_diff(&r7.force, &r9.force);
    assert!(f7 < 1e-4 * r9.force.iter().cloned().fold(0.0_f64, |m, x| m.max(x.abs())), "force 1e-7 vs 1e-9: {f7} N");
    assert!((r7.peak_joint_a() - r9.peak_joint_a()).abs() < 1e-5 * r9.peak_joint_a());
    assert!((r7.latch_time.unwrap() - r9.latch_time.unwrap()).abs() < 1e-4);
}

#[test]
fn quasi_static_lift_balances_the_moments() {
    // Between the decay of the lift-off oscillation and the approach to vertical the boom
    // moves at an almost constant rate: F·h(θ) + M_g(θ) = J_A·α ≈ 0.
    let r = nominal();
    let mech = AugerMechanics::new(&Values::from_table(auger_mechanics::VARIABLES)).unwrap();
    let drive_v = Values::from_table(auger_drive::VARIABLES);
    let a_cap = std::f64::consts::PI / 4.0 * drive_v.real(auger_drive::vr::D_PIS).powi(2);
    let a_ann = a_cap - std::f64::consts::PI / 4.0 * drive_v.real(auger_drive::vr::D_ROD).powi(2);
    let rf = drive_v.real(auger_drive::vr::FRICTION);
    let mut checked = 0;
    for (k, &t) in r.time.iter().enumerate() {
        if !(30.0..=200.0).contains(&t) {
            continue;
        }
        let s = mech.evaluate(r.angle[k], r.angular_velocity[k], r.force[k]);
        let moment = r.force[k] * s.lever_arm + s.gravity_moment;
        assert!(moment.abs() < 2e-3 * s.gravity_moment.abs(), "t = {t}: F h + M_g = {moment} N m of M_g = {} N m", s.gravity_moment);
        // The force is the drive's eq. 19 with the mechanics' piston velocity h·ω.
        assert!((r.velocity[k] - s.velocity).abs() < 1e-12);
        let f19 = r.pressures[2][k] * a_cap - r.pressures[3][k] * a_ann - rf * r.velocity[k];
        assert!((f19 - r.force[k]).abs() < 1e-6 * r.force[k].abs());
        // Piston moving out at the rate the meter-in flow allows (about 9 mm/s).
        assert!(r.velocity[k] > 5e-3 && r.velocity[k] < 15e-3);
        checked += 1;
    }
    assert!(checked > 10_000);
}

#[test]
fn parameters_are_taken_from_the_values() {
    // A lighter boom lifts off earlier and luffs faster; disabling auto-close never latches.
    let mut mech = Values::from_table(auger_mechanics::VARIABLES);
    mech.set_real(auger_mechanics::vr::MASS, 7.0e3);
    let mut drive = Values::from_table(auger_drive::VARIABLES);
    let light = seed003_reference(&mech, &drive, 300.0, 1e-7, 0.05);
    assert!(light.latch_time.unwrap() < nominal().latch_time.unwrap());
    drive.set_boolean(auger_drive::vr::AUTO_CLOSE, false);
    let open = seed003_reference(&Values::from_table(auger_mechanics::VARIABLES), &drive, 20.0, 1e-7, 0.05);
    assert!(open.latch_time.is_none());
}

#[path = "common/doc_table.rs"]
mod doc_table;

/// Figures of one reference run in the units of `docs/seed003.md`.
struct Figures {
    t_vertical: f64,
    p_cap_peak_luffing: f64,
    p_rod_hold: f64,
    p_cap_hold: f64,
    p_rod_peak_closed: f64,
    joint_a_liftoff: f64,
}

fn figures(r: &ReferenceResult, close_time: f64, mech: &AugerMechanics) -> Figures {
    let tl = r.latch_time.expect("the boom must reach valve.close_angle");
    let t_closed = tl + close_time;
    let t_end = *r.time.last().unwrap();
    let (mut pk, mut rod_peak, mut rod_sum, mut cap_sum, mut n) = (0.0f64, 0.0f64, 0.0, 0.0, 0);
    for (k, &t) in r.time.iter().enumerate() {
        if t > 2.0 && t < tl {
            pk = pk.max(r.pressures[2][k]);
        }
        if t >= t_closed {
            rod_peak = rod_peak.max(r.pressures[3][k]);
        }
        if t >= t_end - 20.0 {
            rod_sum += r.pressures[3][k];
            cap_sum += r.pressures[2][k];
            n += 1;
        }
    }
    // Lift-off (as scripts/demo_seed003.py): the first sample at which the transport rest, having
    // carried the boom, carries nothing any more.
    let rest = |k: usize| mech.evaluate(r.angle[k], r.angular_velocity[k], r.force[k]).stop_moment;
    let loaded = (0..r.len()).position(|k| rest(k) > 0.0).expect("the boom starts on its rest");
    let k0 = (loaded..r.len()).position(|k| rest(k) == 0.0).expect("the boom must lift off") + loaded;
    Figures {
        t_vertical: tl,
        p_cap_peak_luffing: pk / 1e6,
        p_rod_hold: rod_sum / n as f64 / 1e6,
        p_cap_hold: cap_sum / n as f64 / 1e6,
        p_rod_peak_closed: rod_peak / 1e6,
        joint_a_liftoff: r.joint_a[k0] / 1e3,
    }
}

/// The reference with one geometry parameter scaled by `factor` (the seed's ±10 % studies).
fn variant(id: u32, factor: f64) -> Figures {
    let mut mech = Values::from_table(auger_mechanics::VARIABLES);
    mech.set_real(id, mech.real(id) * factor);
    let mut drive = Values::from_table(auger_drive::VARIABLES);
    // The stroke follows the geometry as in the default (stroke to vertical + 40 mm):
    // l(θ) = |P(θ) − C|, C = (r1, −r4), P = r3 (cos θ, sin θ).
    let (r1, r3, r4) = (mech.real(auger_mechanics::vr::R1), mech.real(auger_mechanics::vr::R3), mech.real(auger_mechanics::vr::R4));
    let l = |th: f64| (r3 * th.cos() - r1).hypot(r3 * th.sin() + r4);
    let stroke = l(FRAC_PI_2) - l(0.0) + 0.04;
    mech.set_real(auger_mechanics::vr::STROKE, stroke);
    drive.set_real(auger_drive::vr::STROKE, stroke);
    figures(&seed003_reference(&mech, &drive, 300.0, 1e-8, 0.01), drive.real(auger_drive::vr::CLOSE_TIME), &AugerMechanics::new(&mech).unwrap())
}

#[test]
fn calibrated_versus_predicted_table_matches_the_reference() {
    // Every row of docs/seed003.md is recomputed from the monolithic reference (the FMUs'
    // equations in one integrator), to the resolution printed there.
    let close_time = Values::from_table(auger_drive::VARIABLES).real(auger_drive::vr::CLOSE_TIME);
    let nom = figures(nominal(), close_time, &AugerMechanics::new(&Values::from_table(auger_mechanics::VARIABLES)).unwrap());
    let mut cache: Vec<(String, Figures)> = Vec::new();
    let mut wrong = Vec::new();
    for row in doc_table::rows("seed003.md") {
        let mut get = |key: &str| -> f64 {
            let (param, factor, what) = match key.split('.').collect::<Vec<_>>()[..] {
                [what] => return pick(&nom, what, &row.id),
                [p, f, what] => (p, f, what),
                _ => panic!("docs/seed003.md: row id `{}` not understood", row.id),
            };
            let tag = format!("{param}.{factor}");
            if !cache.iter().any(|(t, _)| *t == tag) {
                let id = match param {
                    "r1" => auger_mechanics::vr::R1,
                    "r3" => auger_mechanics::vr::R3,
                    "r4" => auger_mechanics::vr::R4,
                    _ => panic!("docs/seed003.md: parameter `{param}` of `{}`", row.id),
                };
                let f = match factor {
                    "minus10" => 0.9,
                    "plus10" => 1.1,
                    _ => panic!("docs/seed003.md: factor `{factor}` of `{}`", row.id),
                };
                cache.push((tag.clone(), variant(id, f)));
            }
            pick(&cache.iter().find(|(t, _)| *t == tag).unwrap().1, what, &row.id)
        };
        let model = get(&row.id);
        println!("{} ({}): doc {} model {:.4}", row.id, row.kind, row.model, model);
        if (model - row.model).abs() > row.resolution + 1e-9 {
            wrong.push(format!("`{}` ({}): the table says {}, the monolithic reference gives {:.4}", row.id, row.kind, row.model, model));
        }
    }
    assert!(wrong.is_empty(), "docs/seed003.md disagrees with the monolithic reference:\n{}", wrong.join("\n"));
}

fn pick(f: &Figures, what: &str, id: &str) -> f64 {
    match what {
        "t_vertical" => f.t_vertical,
        "p_cap_peak_luffing" => f.p_cap_peak_luffing,
        "p_rod_hold" => f.p_rod_hold,
        "p_cap_hold" => f.p_cap_hold,
        "p_rod_peak_closed" => f.p_rod_peak_closed,
        "joint_a_liftoff" => f.joint_a_liftoff,
        _ => panic!("docs/seed003.md: row id `{id}` not understood"),
    }
}

/// Hand calculation of the time to vertical (quasi-static lift, independent of the crate's
/// components): at each angle the boom's weight moment fixes the cylinder force, the rod-side
/// flow A_ann·v sets the back-pressure (counterbalance valve open, meter-out orifice, filter),
/// the cap pressure follows, and the turbulent meter-in orifice between the pump (sitting on the
/// unloading valve) and the cap line sets the flow. Continuity on the cap side with the oil's
/// compressibility: Q_in = A_cap·v + (V_cap + V_2)/β·dp3/dt (p3 falls by 12 MPa over the lift,
/// which releases ≈1 % of the stroke volume), dp3/dt = dp3/dθ·v/h; t = ∫ h(θ)/v(θ) dθ, plus
/// half the valve's opening ramp (the flow grows linearly over it).
fn hand_time_to_vertical(mech: &Values, drive: &Values) -> (f64, f64, Vec<(f64, f64)>) {
    use auger_drive::vr as d;
    use auger_mechanics::vr as m;
    let (r1, r3, r4) = (mech.real(m::R1), mech.real(m::R3), mech.real(m::R4));
    let (mass, g, cx, cy) = (mech.real(m::MASS), mech.real(m::GRAVITY), mech.real(m::CG_X), mech.real(m::CG_Y));
    let pi4 = std::f64::consts::PI / 4.0;
    let a_cap = pi4 * drive.real(d::D_PIS).powi(2);
    let a_ann = a_cap - pi4 * drive.real(d::D_ROD).powi(2);
    let (cd, rho) = (drive.real(d::CD), drive.real(d::RHO));
    let orifice_dp = |q: f64, area: f64| 0.5 * rho * (q / (cd * area)).powi(2);
    let q_pump = drive.real(d::PUMP_DISP) * drive.real(d::PUMP_SPEED);
    let (p_set, r_rl, r_lk) = (drive.real(d::PSET), drive.real(d::RRL), drive.real(d::PUMP_RLK));
    let (cv_crack, r_cv) = (drive.real(d::CV_CRACK), drive.real(d::CV_R));
    let (r_cbv, r_fil, r_f) = (drive.real(d::CBV_R), drive.real(d::R_FILTER), drive.real(d::FRICTION));
    let (cbv_ratio, cbv_crack, cbv_band) = (drive.real(d::CBV_RATIO), drive.real(d::CBV_CRACK), drive.real(d::CBV_BAND));
    let (a_in, a_out) = (drive.real(d::A_IN), drive.real(d::A_OUT));
    // l(θ) = |P − C|, C = (r1, −r4), P = r3 (cos θ, sin θ); h = dl/dθ
    let h_of = |th: f64| {
        let (px, py) = (r3 * th.cos(), r3 * th.sin());
        let (dx, dy) = (px - r1, py + r4);
        (dx * (-py) + dy * px) / dx.hypot(dy)
    };
    let (beta, v_cap0, v2) = (drive.real(d::BETA), drive.real(d::V_CAP), drive.real(d::V2));
    let l_of = |th: f64| (r3 * th.cos() - r1).hypot(r3 * th.sin() + r4);
    // static cap pressure (no flow terms) for its slope along the path
    let p3_static = |th: f64| mass * g * (cx * th.cos() - cy * th.sin()) / h_of(th) / a_cap;
    let n = 20_000;
    let dth = FRAC_PI_2 / n as f64;
    let mut t = 0.5 * drive.real(d::OPEN_TIME);
    let mut p3_max = 0.0f64;
    let mut path = Vec::new();
    for k in 0..n {
        let th = (k as f64 + 0.5) * dth;
        let h = h_of(th);
        let force = mass * g * (cx * th.cos() - cy * th.sin()) / h; // F h = weight moment
        let dp3_dth = (p3_static(th + 0.5 * dth) - p3_static(th - 0.5 * dth)) / dth;
        let v_oil = v_cap0 + a_cap * (l_of(th) - l_of(0.0)) + v2;
        let (mut v, mut p2_prev) = (0.01, 2e7);
        for _ in 0..40 {
            let q_out = a_ann * v;
            // counterbalance valve opening from its load and pilot (pipe 2) pressures
            let p5 = q_out * r_fil + orifice_dp(q_out, a_out);
            let mut p4 = p5 + q_out * r_cbv;
            for _ in 0..20 {
                let x = ((p4 + cbv_ratio * p2_prev - cbv_crack) / cbv_band).clamp(1e-3, 1.0);
                p4 = p5 + q_out * r_cbv / x;
            }
            let p3 = (force + r_f * v + p4 * a_ann) / a_cap;
            let q_in = cd * a_in * (2.0 * (p_set - p3) / rho).sqrt(); // first guess of p1 − p2
            let p2 = p3 + cv_crack + q_in * r_cv;
            p2_prev = p2;
            let p1 = p_set + (q_pump - q_in - p_set / r_lk) * r_rl / (1.0 + r_rl / r_lk);
            let q_in = cd * a_in * (2.0 * (p1 - p2) / rho).sqrt();
            v = q_in / (a_cap + v_oil / beta * dp3_dth / h);
            p3_max = p3_max.max(p3);
            if k % 500 == 0 {
                path.push((th, p3));
            }
        }
        t += h * dth / v;
    }
    path.dedup_by(|a, b| a.0 == b.0);
    (t, p3_max, path)
}

/// Tolerance of the hand time to vertical: the lift-off delay (the cap is pressurised to
/// 12 MPa before the boom moves: lift-off at 0.66 s) and the over-centre metering past 88.3°
/// are not in the hand model; together below 0.5 s.
const HAND_T90_TOL: f64 = 0.5;

#[test]
fn time_to_vertical_matches_the_quasi_static_hand_calculation() {
    let (mech, drive) = (Values::from_table(auger_mechanics::VARIABLES), Values::from_table(auger_drive::VARIABLES));
    let (hand, _, _) = hand_time_to_vertical(&mech, &drive);
    let r = nominal();
    let tl = r.latch_time.expect("the boom must reach valve.close_angle");
    eprintln!("time to vertical: reference {tl:.3} s, hand {hand:.3} s");
    assert!((tl - hand).abs() < HAND_T90_TOL, "hand calculation (quasi-static meter-in flow): reference {tl:.3} s vs {hand:.3} s");
    // The check can fail: a 2 % larger meter-in area (the calibrated parameter) moves the
    // reference's time to vertical by ≈4.5 s, nine times the tolerance.
    let mut d2 = drive.clone();
    d2.set_real(auger_drive::vr::A_IN, 1.02 * drive.real(auger_drive::vr::A_IN));
    let t2 = seed003_reference(&mech, &d2, 300.0, 1e-7, 0.05).latch_time.unwrap();
    eprintln!("meter-in area +2 %: reference {t2:.3} s against the hand {hand:.3} s");
    assert!((t2 - hand).abs() > 4.0 * HAND_T90_TOL, "a 2 % meter-in change must be caught: {t2:.3} s vs {hand:.3} s");
}
