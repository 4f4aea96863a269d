//! The Jacobians derived by forward-mode dual numbers (src/dual.rs) are exact to rounding:
//! the seed-003, seed-001 and seed-002 drives' against their hand-written Jacobians (kept
//! because they pay, see `AugerDrive::jacobian`, `PileDrive::jacobian`,
//! `SlewingDrive::jacobian`), the seed-003 mechanics' against
//! the hand-derived partials of eq. 6 off the end stops. Finite-difference checks:
//! tests/jacobians.rs.

use crane_fmu::fmi::model::Values;
use crane_fmu::models::auger_drive::{self, AugerDrive, DriveInputs};
use crane_fmu::models::auger_mechanics::{self, AugerMechanics};
use nalgebra::SVector;

/// max |a − b| / max(|a|, |b|) over the block (normwise relative difference).
fn normwise(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// Pseudo-random numbers in [0, 1) (a fixed linear congruential sequence).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64)
}

#[test]
fn drive_dual_jacobian_equals_the_hand_written_one_to_rounding() {
    let dvals = Values::from_table(auger_drive::VARIABLES);
    let open = AugerDrive::new(&dvals).unwrap();
    let mut closing = AugerDrive::new(&dvals).unwrap();
    closing.update_latch(10.0, dvals.real(auger_drive::vr::CLOSE_ANGLE) + 1e-3);
    let bar = 1e5;
    let mut seed = 12345u64;
    let mut worst = 0.0f64;
    let mut seen_ramp = false;
    for k in 0..4000 {
        let mut p = SVector::<f64, 6>::zeros();
        for i in 0..6 {
            // 10 % of the volumes in the cavitation band, the rest 0..260 bar
            p[i] = if lcg(&mut seed) < 0.1 { -1e5 + (lcg(&mut seed) - 0.5) * 4e4 } else { (lcg(&mut seed) * 260.0 - 1.5) * bar };
        }
        if k % 3 == 0 {
            p[1] = p[2] + 1e5 + (lcg(&mut seed) - 0.5) * 3e3; // check valve in its band
        }
        if k % 5 == 0 {
            p[0] = 250.0 * bar + (lcg(&mut seed) - 0.5) * 3e3; // unloading valve in its band
        }
        let command = match k % 4 {
            0 | 2 => 1.0,
            1 => lcg(&mut seed) * 2.0 - 1.0,
            _ => -lcg(&mut seed),
        };
        let inp = DriveInputs { velocity: (lcg(&mut seed) - 0.5) * 0.04, position: lcg(&mut seed) * 2.4 - 0.05, command };
        let d = if k % 2 == 0 { &open } else { &closing };
        let t = lcg(&mut seed) * 12.0; // opening ramp 0..2 s, closing ramp 10..10.5 s
        let (a, b) = (d.jacobian_derived(t, &p, &inp, inp.position), d.jacobian(t, &p, &inp, inp.position));
        seen_ramp |= b.dt.norm() > 0.0;
        for (x, y) in [(a.dp.as_slice(), b.dp.as_slice()), (a.dv.as_slice(), b.dv.as_slice()), (a.dx.as_slice(), b.dx.as_slice()), (a.dt.as_slice(), b.dt.as_slice())] {
            worst = worst.max(normwise(x, y));
        }
    }
    assert!(seen_ramp, "some cases must fall inside a valve ramp");
    assert!(worst < 1e-12, "largest normwise relative difference {:e}", worst);
}

/// Off the end stops, eq. 6 gives α = (F·h(θ) + M_g(θ))/J_A, so ∂α/∂θ = (F·h' + m·g·y_G)/J_A
/// (h' = dh/dθ of the luffing kinematics, M_g = −m·g·x_G), ∂α/∂ω = 0, and ∂α/∂t = Ḟ·h/J_A.
#[test]
fn mechanics_dual_jacobian_equals_the_hand_derivatives_of_eq6() {
    let vals = Values::from_table(auger_mechanics::VARIABLES);
    let m = AugerMechanics::new(&vals).unwrap();
    let geo = *m.geometry();
    let (mass, g) = (vals.real(auger_mechanics::vr::MASS), vals.real(auger_mechanics::vr::GRAVITY));
    let cg = nalgebra::Vector2::new(vals.real(auger_mechanics::vr::CG_X), vals.real(auger_mechanics::vr::CG_Y));
    let ja_inertia = vals.real(auger_mechanics::vr::INERTIA) + mass * cg.norm_squared();
    for k in 1..=15 {
        let th = 0.1 * k as f64;
        let (om, force, dforce) = (0.01 * (k as f64 - 7.0), 2.0e5 + 1e4 * k as f64, 3e3);
        let (j, jt) = m.jacobian(&SVector::<f64, 2>::new(th, om), force, dforce);
        let kin = geo.cylinder(th);
        let y_g = th.sin() * cg.x + th.cos() * cg.y;
        let a_th = (force * geo.lever_arm_slope(&kin) + mass * g * y_g) / ja_inertia;
        let a_t = dforce * kin.lever_arm / ja_inertia;
        assert_eq!((j[(0, 0)], j[(0, 1)], j[(1, 1)], jt[0]), (0.0, 1.0, 0.0, 0.0));
        assert!((j[(1, 0)] - a_th).abs() <= 1e-12 * a_th.abs().max(force * kin.lever_arm / ja_inertia), "θ = {}: {} vs {}", th, j[(1, 0)], a_th);
        assert!((jt[1] - a_t).abs() <= 1e-13 * a_t.abs(), "θ = {}: {} vs {}", th, jt[1], a_t);
    }
}

#[test]
fn seed001_drive_dual_jacobian_and_time_rate_equal_the_hand_written_ones_to_rounding() {
    use crane_fmu::models::pile_luffing_drive::{self as pd, vr, DriveInputs as PdInputs, PileDrive};
    let mpa = 1e6;
    let mut seed = 4242u64;
    let mut worst = 0.0f64;
    let (mut seen_share, mut seen_rate) = (false, false);
    for hold in [true, false] {
        for strategy in 0..4 {
            let mut v = Values::from_table(pd::VARIABLES);
            v.bools[vr::HV as usize] = hold;
            v.ints[vr::STRAT as usize] = strategy;
            v.reals[vr::QMAX as usize] = if strategy == 3 { 1.0e-3 } else { 1.5e-3 }; // strategy 3: shared supply
            let mut d = PileDrive::new(&v).unwrap();
            d.update_schedule(1.0, &PdInputs { velocity: [-0.03; 2], position: [1.0; 2], command: [0.0; 2] });
            for k in 0..500 {
                let mut p = SVector::<f64, 4>::zeros();
                for i in 0..4 {
                    // cavitation band, relief band at 32 MPa, or 0..31 MPa
                    let r = lcg(&mut seed);
                    p[i] = if r < 0.1 { (lcg(&mut seed) - 0.7) * 2e5 } else if r < 0.2 { 32.0 * mpa + (lcg(&mut seed) - 0.5) * 2e3 } else { lcg(&mut seed) * 31.0 * mpa };
                }
                let command = [lcg(&mut seed) * 2.0 - 1.0, if k % 3 == 0 { 0.0 } else { lcg(&mut seed) * 2.0 - 1.0 }];
                let x = [lcg(&mut seed) * 2.0 - 0.01, lcg(&mut seed) * 1.2 - 0.01];
                let vel = [(lcg(&mut seed) - 0.6) * 0.1, (lcg(&mut seed) - 0.6) * 0.1];
                let acc = [(lcg(&mut seed) - 0.5) * 0.05, (lcg(&mut seed) - 0.5) * 0.05];
                let inp = PdInputs { velocity: vel, position: x, command };
                let t = 1.0 + lcg(&mut seed) * 4.0;
                let (ja, fa) = d.jacobian_and_time_rate_derived(t, &p, &inp, x, vel, acc);
                let (jb, fb) = d.jacobian_and_time_rate(t, &p, &inp, x, vel, acc);
                worst = worst.max(normwise(ja.as_slice(), jb.as_slice())).max(normwise(fa.as_slice(), fb.as_slice()));
                let u = d.openings(t, &inp, x);
                seen_share |= d.valve[0].demand(u[0]) + d.valve[1].demand(u[1]) > v.real(vr::QMAX);
                seen_rate |= strategy != 0 && d.opening_rates(t, x, vel).iter().any(|r| *r != 0.0);
            }
        }
    }
    assert!(seen_share && seen_rate, "cases must reach the shared supply and the opening ramps: {} {}", seen_share, seen_rate);
    assert!(worst < 1e-12, "largest normwise relative difference {:e}", worst);
}

#[test]
fn seed002_drive_dual_jacobian_equals_the_hand_written_one_to_rounding() {
    use crane_fmu::models::slewing_drive::{self as sd, vr, DriveInputs as SdInputs, SlewingDrive};
    let (bar, x1) = (1e5, 43.62e-3);
    let mut seed = 77u64;
    let mut worst = 0.0f64;
    let mut seen_gate = false;
    for clamp in [false, true] {
        for literal in [false, true] {
            let mut v = Values::from_table(sd::VARIABLES);
            v.bools[vr::CLAMP as usize] = clamp;
            v.bools[vr::LITERAL as usize] = literal;
            let d = SlewingDrive::new(&v).unwrap();
            for _ in 0..1000 {
                let mut r = || lcg(&mut seed);
                // [pA, pB, xs (in and beyond the stops), ẋs, pa, pb, xv, ẋv, xi, z]
                let s = SVector::<f64, 10>::from([(r() * 340.0 - 20.0) * bar, (r() * 340.0 - 2.0) * bar, (r() * 2.2 - 1.1) * x1, (r() - 0.5) * 0.1, (r() * 101.0 - 1.0) * bar, (r() * 101.0 - 1.0) * bar, (r() - 0.5) * 4e-3, (r() - 0.5) * 0.05, r() * 2.0 - 1.0, r() - 0.5]);
                let inp = SdInputs { motor_speed: (r() - 0.5) * 300.0, setpoint: (r() - 0.5) * 0.2, external_force: 0.0 };
                let (a, b) = (d.jacobian_derived(&s, &inp), d.jacobian(&s, &inp));
                seen_gate |= b[(8, 2)] != 0.0;
                for row in 0..10 {
                    let ra: Vec<f64> = (0..10).map(|c| a[(row, c)]).collect();
                    let rb: Vec<f64> = (0..10).map(|c| b[(row, c)]).collect();
                    worst = worst.max(normwise(&ra, &rb));
                }
            }
        }
    }
    assert!(seen_gate, "some cases must reach the anti-windup gate");
    assert!(worst < 1e-12, "largest row-normwise relative difference {:e}", worst);
}
