//! The structured Jacobians of the two flexible-boom mechanics (local Jacobian blocks with the
//! arrow/band solve of seed 000, the bordered-banded solve of seed 002) against the integrator's
//! reference path: the Jacobian differenced column by column and solved densely
//! (`solver.structured_jacobian = false`). Both paths integrate the same equations to a tight
//! tolerance (rtol 1e-8), so their trajectories may differ only by the two global errors, far
//! below the 1e-5 (relative to each output's largest magnitude) asserted here; a wrong entry
//! in a structured Jacobian changes the Rosenbrock stages and shows as a much larger difference.

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind};
use crane_fmu::models::{crane_mechanics, slewing_mechanics};

mod common;
use common::*;

fn instance(info: &'static ModelInfo, structured: bool, reals: &[(&str, f64)], ints: &[(&str, i32)]) -> Instance {
    let mut i = Instance::new(info, "t", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    let v = info.var_by_name("solver.structured_jacobian").unwrap();
    assert_eq!(i.set_boolean(&[v.vr], &[structured]), Status::Ok);
    for (n, x) in reals {
        set(&mut i, n, *x);
    }
    for (n, x) in ints {
        let v = info.var_by_name(n).unwrap();
        assert_eq!(i.set_integer(&[v.vr], &[*x]), Status::Ok, "{}", n);
    }
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

fn real_outputs(info: &ModelInfo) -> Vec<u32> {
    info.variables.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real).map(|v| v.vr).collect()
}

/// Steps both instances with the same inputs and returns the largest difference of any real
/// output relative to that output's largest magnitude over the run, and its name.
fn compare(a: &mut Instance, b: &mut Instance, steps: usize, h: f64, mut inputs: impl FnMut(f64, &mut Instance)) -> (f64, String) {
    let outs = real_outputs(a.info);
    let (mut ya, mut yb) = (vec![0.0; outs.len()], vec![0.0; outs.len()]);
    let mut scale = vec![0.0f64; outs.len()];
    let mut diff = vec![0.0f64; outs.len()];
    for k in 0..steps {
        let t = k as f64 * h;
        inputs(t, a);
        inputs(t, b);
        assert_eq!(a.do_step(t, h), Status::Ok);
        assert_eq!(b.do_step(t, h), Status::Ok);
        assert_eq!(a.get_real(&outs, &mut ya), Status::Ok);
        assert_eq!(b.get_real(&outs, &mut yb), Status::Ok);
        for j in 0..outs.len() {
            scale[j] = scale[j].max(ya[j].abs());
            diff[j] = diff[j].max((ya[j] - yb[j]).abs());
        }
    }
    let (j, d) = (0..outs.len()).map(|j| (j, diff[j] / scale[j].max(1e-300))).fold((0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    (d, a.info.variables[outs[j] as usize].name.to_string())
}

#[test]
fn seed000_structured_jacobian_gives_the_trajectory_of_the_dense_difference_jacobian() {
    for n in [1, 3, 6] {
        let p = [("payload.initial_swing_angle", 3f64.to_radians()), ("solver.relative_tolerance", 1e-10)];
        let mut a = instance(&crane_mechanics::INFO, true, &p, &[("boom.elements", n)]);
        let mut b = instance(&crane_mechanics::INFO, false, &p, &[("boom.elements", n)]);
        let f0 = get(&mut a, "cylinder.initial_force");
        let theta0 = get(&mut a, "boom.angle");
        // 2 % more than the holding force: the boom starts to rise and vibrate, the payload swings
        let (d, name) = compare(&mut a, &mut b, 1500, 1e-3, |_, i| set(i, "cylinder.force", 1.02 * f0));
        eprintln!("seed 000, n = {}: largest relative output difference {:.2e} ({})", n, d, name);
        assert!(d < 1e-5, "n = {}: structured vs dense difference Jacobian: {:e} in {}", n, d, name);
        assert!(get(&mut a, "boom.angle") > theta0 + 1e-3, "the boom moved");
    }
}

#[test]
fn seed002_structured_jacobian_gives_the_trajectory_of_the_dense_difference_jacobian() {
    let p = [("solver.relative_tolerance", 1e-8), ("load.initial_offset_radial", 0.8)];
    let mut a = instance(&slewing_mechanics::INFO, true, &p, &[]);
    let mut b = instance(&slewing_mechanics::INFO, false, &p, &[]);
    // torque up for 1 s, then braking: the superstructure turns, the boom bends, the load swings
    let (d, name) = compare(&mut a, &mut b, 1000, 2e-3, |t, i| set(i, "motor.torque", if t < 1.0 { 300.0 } else { -300.0 }));
    eprintln!("seed 002: largest relative output difference {:.2e} ({})", d, name);
    assert!(d < 1e-5, "structured vs dense difference Jacobian: {:e} in {}", d, name);
    assert!(get(&mut a, "slewing.speed").abs() > 1e-4, "the superstructure turned");
}

/// The solve itself, where a wrong Jacobian entry shows directly (the trajectories above hide
/// it: the Rosenbrock error control absorbs a 2 % error of the iteration matrix to ~1e-7):
/// the structured solve of (I − hd·J) k = b against a dense LU solve with J differenced
/// column by column (central differences: truncation ~1e-8 relative), for small and large hd.
/// Seed 000's structured Jacobian differences the local cylinder and rope forces itself
/// (forward differences), so it agrees to ~1e-6 and is held to 1e-5; seed 002's is analytic
/// (1e-6). A 2 % error of the iteration matrix gives about 1e-2 here.
#[test]
fn structured_solves_match_dense_solves_with_the_differenced_jacobian() {
    use crane_fmu::fmi::model::Values;
    use crane_fmu::models::crane_mechanics::CraneMechanics;
    use crane_fmu::models::slewing_mechanics::SlewingMechanics;
    for n in [1, 3, 6] {
        let mut v = Values::from_table(crane_mechanics::VARIABLES);
        v.ints[crane_mechanics::vr::ELEMENTS as usize] = n;
        v.set_real(crane_mechanics::vr::SWING0, 3f64.to_radians());
        let m = CraneMechanics::new(&v).unwrap();
        for hd in [1e-4, 3e-3, 0.1] {
            let e = m.structured_solve_error(1.02 * m.initial_force(), hd);
            eprintln!("seed 000, n = {}, hd = {}: structured vs dense solve {:.2e}", n, hd, e);
            assert!(e < 1e-5, "seed 000, n = {}, hd = {}: {:e}", n, hd, e);
        }
    }
    for forcing in [false, true] {
        for hd in [0.003, 0.1] {
            let mut v = Values::from_table(slewing_mechanics::VARIABLES);
            v.set_boolean(slewing_mechanics::vr::FORCING, forcing);
            let mut m = SlewingMechanics::new(&v).unwrap();
            let e = m.structured_solve_error(hd);
            eprintln!("seed 002, forcing {}, hd = {}: structured vs dense solve {:.2e}", forcing, hd, e);
            assert!(e < 1e-6, "seed 002, forcing {}, hd = {}: {:e}", forcing, hd, e);
        }
    }
}
