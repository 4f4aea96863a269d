//! Output derivatives, directional derivatives and input interpolation agree with finite
//! differences of the FMU itself; declared direct dependencies are exactly the nonzero
//! partial derivatives (for every FMU that provides them).

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind};
use crane_fmu::models::ALL;

/// A state in motion: the mechanics lifting at 30 deg, the drive pushing a moving piston.
fn moving(info: &'static ModelInfo) -> (Instance, f64) {
    let mut i = Instance::new(info, "d", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    if let Some(a) = info.var_by_name("boom.initial_angle") {
        i.set_real(&[a.vr], &[0.5]);
    }
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    // seed 001 (two channels): pair forces a little above holding, pistons extending slowly
    let seed001 = [("front.force", -4.0e5), ("rear.force", -3.2e5), ("front.velocity", 0.01), ("rear.velocity", 0.01), ("front.position", 2.0), ("rear.position", 1.0)];
    for (n, x) in [("cylinder.force", 2.9e5), ("cylinder.velocity", 0.008), ("cylinder.position", 0.5)].into_iter().chain(seed001) {
        if let Some(v) = info.var_by_name(n).filter(|v| v.causality == Causality::Input) {
            i.set_real(&[v.vr], &[x]);
        }
    }
    let mut t = 0.0;
    for _ in 0..500 {
        assert_eq!(i.do_step(t, 1e-3), Status::Ok);
        t += 1e-3;
    }
    (i, t)
}

fn get(i: &mut Instance, vr: u32) -> f64 {
    let mut y = [0.0];
    assert_eq!(i.get_real(&[vr], &mut y), Status::Ok);
    y[0]
}

#[test]
fn output_derivatives_match_finite_differences_in_time() {
    for info in ALL.iter().filter(|m| m.capabilities.max_output_derivative_order >= 1) {
        let (mut i, t) = moving(info);
        let bytes = i.serialize("t").unwrap();
        let mut checked = 0;
        for v in info.variables.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real) {
            i.deserialize("t", &bytes);
            let mut d = [0.0];
            if i.get_real_output_derivatives(&[v.vr], &[1], &mut d) != Status::Ok {
                i.deserialize("t", &bytes);
                continue; // not every output offers a derivative
            }
            let h = 1e-5;
            let y0 = get(&mut i, v.vr);
            assert_eq!(i.do_step(t, h), Status::Ok);
            let y1 = get(&mut i, v.vr);
            i.deserialize("t", &bytes);
            assert_eq!(i.do_step(t - h, h), Status::Error, "time is restored with the state");
            i.deserialize("t", &bytes);
            // Backward point by a step from the restored state is not possible; use forward
            // differences with a small step and a tolerance for the O(h) term.
            let fd = (y1 - y0) / h;
            let scale = d[0].abs().max(fd.abs()).max(1e-9 * y0.abs().max(1.0));
            assert!((fd - d[0]).abs() <= 2e-3 * scale + 1e-12, "{}: {} d/dt = {} vs FD {}", info.model_name, v.name, d[0], fd);
            checked += 1;
        }
        assert!(checked >= 1, "{} offers no output derivative", info.model_name);
        // Order 2 is not offered when maxOutputDerivativeOrder = 1.
        let mut d = [0.0];
        let out = info.variables.iter().find(|v| v.causality == Causality::Output).unwrap();
        if info.capabilities.max_output_derivative_order < 2 {
            assert_eq!(i.get_real_output_derivatives(&[out.vr], &[2], &mut d), Status::Error);
        }
    }
}

#[test]
fn directional_derivatives_match_finite_differences_and_declared_dependencies() {
    for info in ALL.iter().filter(|m| m.capabilities.provides_directional_derivative) {
        let (mut i, _) = moving(info);
        let inputs: Vec<_> = info.variables.iter().filter(|v| v.causality == Causality::Input && v.kind == Kind::Real).collect();
        let outputs: Vec<_> = info.variables.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real).collect();
        for u in &inputs {
            let u0 = get(&mut i, u.vr);
            for y in &outputs {
                let mut d = [0.0];
                assert_eq!(i.get_directional_derivative(&[y.vr], &[u.vr], &[1.0], &mut d), Status::Ok);
                let declared = y.depends_on.contains(&u.vr);
                if !declared {
                    assert!(d[0] == 0.0, "{}: {} depends on {} (d = {}) but the table does not declare it", info.model_name, y.name, u.name, d[0]);
                    continue;
                }
                // Independent check: set the input, read the output (refreshed by the FMU).
                let bytes = i.serialize("t").unwrap();
                let (lo, hi) = (u.min.unwrap_or(f64::NEG_INFINITY), u.max.unwrap_or(f64::INFINITY));
                let du = (1e-4 * u0.abs().max(1e-2)).min(0.5 * (hi - u0).max(u0 - lo));
                let y0 = get(&mut i, y.vr);
                let ut = if u0 + du <= hi { u0 + du } else { u0 - du };
                assert!(i.set_real(&[u.vr], &[ut]) <= Status::Warning);
                let y1 = get(&mut i, y.vr);
                i.deserialize("t", &bytes);
                // central where the range allows (outputs such as force magnitudes are not linear)
                let mut fd = (y1 - y0) / (ut - u0);
                if u0 - du >= lo && u0 + du <= hi {
                    assert!(i.set_real(&[u.vr], &[u0 - du]) <= Status::Warning);
                    let ym = get(&mut i, y.vr);
                    i.deserialize("t", &bytes);
                    fd = (y1 - ym) / (2.0 * du);
                }
                let scale = d[0].abs().max(fd.abs());
                assert!((fd - d[0]).abs() <= 1e-4 * scale + 1e-9, "{}: d{}/d{} = {} vs FD {}", info.model_name, y.name, u.name, d[0], fd);
            }
        }
    }
}

#[test]
fn drive_force_sensitivity_to_velocity_is_minus_the_friction_coefficient() {
    let info = ALL.iter().find(|m| m.identifier == "auger_luffing_drive").unwrap();
    let (mut i, _) = moving(info);
    let f = info.var_by_name("cylinder.force").unwrap().vr;
    let v = info.var_by_name("cylinder.velocity").unwrap().vr;
    let rf = get(&mut i, info.var_by_name("cylinder.friction").unwrap().vr);
    let mut d = [0.0];
    assert_eq!(i.get_directional_derivative(&[f], &[v], &[1.0], &mut d), Status::Ok);
    assert!((d[0] + rf).abs() < 1e-6 * rf, "dF/dv = {} vs -r_f = {}", d[0], -rf);
}

#[test]
fn input_derivative_equals_the_exact_linear_input_in_the_limit() {
    // Mechanics with a force ramp: stepping with (F0, dF) over h must match many small steps
    // on the sampled ramp far better than zero-order hold.
    let info = ALL.iter().find(|m| m.identifier == "auger_luffing_mechanics").unwrap();
    let fvr = info.var_by_name("cylinder.force").unwrap().vr;
    let ang = info.var_by_name("boom.angle").unwrap().vr;
    let run = |mode: u8| {
        let (mut i, t0) = moving(info);
        let (f0, df, big) = (2.9e5, 4e5, 0.1);
        let n = if mode == 2 { 2000 } else { 1 };
        let h = big / n as f64;
        let mut t = t0;
        for k in 0..n {
            let tk = k as f64 * h;
            i.set_real(&[fvr], &[f0 + df * (if mode == 2 { tk + 0.5 * h } else { tk })]);
            if mode == 1 {
                assert_eq!(i.set_real_input_derivatives(&[fvr], &[1], &[df]), Status::Ok);
            }
            assert_eq!(i.do_step(t, h), Status::Ok);
            t += h;
        }
        get(&mut i, ang)
    };
    let (zoh, extrapolated, fine) = (run(0), run(1), run(2));
    assert!((extrapolated - fine).abs() < 0.05 * (zoh - fine).abs(), "zoh {} extrapolated {} fine {}", zoh, extrapolated, fine);
    // derivatives are rejected for outputs and for order 2
    let (mut i, _) = moving(info);
    assert_eq!(i.set_real_input_derivatives(&[ang], &[1], &[1.0]), Status::Error);
    let (mut i, _) = moving(info);
    assert_eq!(i.set_real_input_derivatives(&[fvr], &[2], &[1.0]), Status::Error);
}
