//! Output derivatives, directional derivatives and input interpolation agree with finite
//! differences of the FMU itself; declared direct dependencies are exactly the nonzero
//! partial derivatives (for every FMU that provides them).

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind};
use crane_fmu::models::ALL;

/// A state in motion: the mechanics lifting at 30 deg, the drive pushing a moving piston.
fn moving(info: &'static ModelInfo) -> (Instance, f64) {
    moving_in_mode(info, 0)
}

/// The same with `interface.mode` = `mode` where the FMU has it (1: TLM ports, the waves at
/// the force of the force/velocity case).
fn moving_in_mode(info: &'static ModelInfo, mode: i32) -> (Instance, f64) {
    let mut i = Instance::new(info, "d", Logger::Rust(Box::new(|s, _, m| eprintln!("{:?} {}", s, m))), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    if let Some(a) = info.var_by_name("boom.initial_angle") {
        i.set_real(&[a.vr], &[0.5]);
    }
    if let Some(m) = info.var_by_name("interface.mode") {
        assert_eq!(i.set_integer(&[m.vr], &[mode]), Status::Ok);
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
    // seed 003 TLM ports: the waves at the force of the force/velocity case
    for n in ["tlm.wave_to_mechanics", "tlm.wave_to_drive"] {
        if let Some(v) = info.var_by_name(n).filter(|v| v.causality == Causality::Input) {
            i.set_real(&[v.vr], &[2.9e5]);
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
    let cases = ALL.iter().filter(|m| m.capabilities.max_output_derivative_order >= 1).flat_map(|m| {
        let modes: &[i32] = if m.var_by_name("interface.mode").is_some() { &[0, 1] } else { &[0] };
        modes.iter().map(move |&k| (m, k))
    });
    for (info, mode) in cases {
        let (mut i, t) = moving_in_mode(info, mode);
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
            assert!((fd - d[0]).abs() <= 2e-3 * scale + 1e-12, "{} (mode {}): {} d/dt = {} vs FD {}", info.model_name, mode, v.name, d[0], fd);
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
    let cases = ALL.iter().filter(|m| m.capabilities.provides_directional_derivative).flat_map(|m| {
        let modes: &[i32] = if m.var_by_name("interface.mode").is_some() { &[0, 1] } else { &[0] };
        modes.iter().map(move |&k| (m, k))
    });
    for (info, _mode) in cases {
        let (mut i, _) = moving_in_mode(info, _mode);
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

fn vr_of(info: &ModelInfo, name: &str) -> u32 {
    info.var_by_name(name).unwrap_or_else(|| panic!("{} has no {}", info.model_name, name)).vr
}

fn ddir(i: &mut Instance, y: u32, u: u32) -> f64 {
    let mut d = [0.0];
    assert_eq!(i.get_directional_derivative(&[y], &[u], &[1.0], &mut d), Status::Ok);
    d[0]
}

#[test]
fn drive_force_rate_is_the_output_derivative_and_its_velocity_sensitivity_the_hydraulic_stiffness() {
    // What an implicit master needs over a step: dF(t+h)/dv = -r_f + h/2 * d(force_rate)/dv for
    // a velocity ramp, with d(force_rate)/dv = -beta (A_cap^2/V_cap + A_ann^2/V_rod) (eq. 18, 20).
    let info = ALL.iter().find(|m| m.identifier == "auger_luffing_drive").unwrap();
    let (mut i, mut t) = moving(info);
    let (f, rate, v) = (vr_of(info, "cylinder.force"), vr_of(info, "cylinder.force_rate"), vr_of(info, "cylinder.velocity"));
    // slow piston until the cap chamber is pressurised (valve opening ramp over)
    assert_eq!(i.set_real(&[v], &[0.001]), Status::Ok);
    for _ in 0..3000 {
        assert_eq!(i.do_step(t, 1e-3), Status::Ok);
        t += 1e-3;
    }
    let mut d = [0.0];
    assert_eq!(i.get_real_output_derivatives(&[f], &[1], &mut d), Status::Ok);
    let r = get(&mut i, rate);
    assert!((r - d[0]).abs() <= 1e-9 * d[0].abs().max(1.0), "force_rate {} vs dF/dt {}", r, d[0]);
    let g = |n: &str, i: &mut Instance| get(i, vr_of(info, n));
    let (dp, dr, x) = (g("cylinder.piston_diameter", &mut i), g("cylinder.rod_diameter", &mut i), g("cylinder.position", &mut i));
    let (stroke, vcap, vrod, beta) = (g("cylinder.stroke", &mut i), g("cylinder.cap_dead_volume", &mut i), g("cylinder.rod_dead_volume", &mut i), g("oil.bulk_modulus", &mut i));
    // above tank pressure both chambers have the full bulk modulus (no cavitation softening)
    assert!(g("cylinder.cap_pressure", &mut i) > 0.0 && g("cylinder.rod_pressure", &mut i) > 0.0, "chambers pressurised");
    let a_cap = std::f64::consts::PI / 4.0 * dp * dp;
    let a_ann = std::f64::consts::PI / 4.0 * (dp * dp - dr * dr);
    let k_h = beta * (a_cap * a_cap / (vcap + a_cap * x) + a_ann * a_ann / (vrod + a_ann * (stroke - x)));
    let d_rate = ddir(&mut i, rate, v);
    assert!((d_rate + k_h).abs() < 1e-4 * k_h, "d(force_rate)/dv = {} vs -k_h = {}", d_rate, -k_h);
}

#[test]
fn mechanics_piston_acceleration_sensitivity_to_force_is_one_over_the_reduced_mass() {
    // S_m of the implicit master: d(piston acceleration)/dF = h * d(alpha)/dF = h^2 / J_A.
    let info = ALL.iter().find(|m| m.identifier == "auger_luffing_mechanics").unwrap();
    let (mut i, _) = moving(info);
    let arm = get(&mut i, vr_of(info, "cylinder.lever_arm"));
    let g = |n: &str, i: &mut Instance| get(i, vr_of(info, n));
    let (m, jg, cx, cy) = (g("boom.mass", &mut i), g("boom.inertia", &mut i), g("boom.cg_x", &mut i), g("boom.cg_y", &mut i));
    let j_a = jg + m * (cx * cx + cy * cy);
    let d = ddir(&mut i, vr_of(info, "boom.angular_acceleration"), vr_of(info, "cylinder.force"));
    assert!((arm * d - arm * arm / j_a).abs() < 1e-4 * arm * arm / j_a, "h*dalpha/dF = {} vs h^2/J_A = {}", arm * d, arm * arm / j_a);
}

#[test]
fn tlm_ports_follow_the_line_equations() {
    // src/components/tlm_interface.rs: mechanics F = c - Zc v, b = F - Zc v; drive
    // v = (F_ch - c)/(Zc + r_f), F = c + Zc v, a = F + Zc v. Hand-calculated partials by the wave.
    let mech = ALL.iter().find(|m| m.identifier == "auger_luffing_mechanics").unwrap();
    let (mut i, _) = moving_in_mode(mech, 1);
    let zc = get(&mut i, vr_of(mech, "tlm.impedance"));
    let (c, v, f, b) = (get(&mut i, vr_of(mech, "tlm.wave_to_mechanics")), get(&mut i, vr_of(mech, "cylinder.velocity")), get(&mut i, vr_of(mech, "interface.force")), get(&mut i, vr_of(mech, "tlm.wave_to_drive")));
    assert!(v > 1e-4, "boom moving: v = {}", v);
    assert!((f - (c - zc * v)).abs() < 1e-9 * c.abs());
    assert!((b - (f - zc * v)).abs() < 1e-9 * c.abs());
    let w = vr_of(mech, "tlm.wave_to_mechanics");
    assert!((ddir(&mut i, vr_of(mech, "interface.force"), w) - 1.0).abs() < 1e-6);
    assert!((ddir(&mut i, vr_of(mech, "tlm.wave_to_drive"), w) - 1.0).abs() < 1e-6);
    // in TLM mode the force input is ignored (and the wave in mode 0)
    assert_eq!(ddir(&mut i, vr_of(mech, "interface.force"), vr_of(mech, "cylinder.force")), 0.0);
    let (mut i0, _) = moving_in_mode(mech, 0);
    assert_eq!(ddir(&mut i0, vr_of(mech, "interface.force"), w), 0.0);

    let drive = ALL.iter().find(|m| m.identifier == "auger_luffing_drive").unwrap();
    let (mut i, _) = moving_in_mode(drive, 1);
    let g = |n: &str, i: &mut Instance| get(i, vr_of(drive, n));
    let (zc, rf, c) = (g("tlm.impedance", &mut i), g("cylinder.friction", &mut i), g("tlm.wave_to_drive", &mut i));
    let (dp, dr) = (g("cylinder.piston_diameter", &mut i), g("cylinder.rod_diameter", &mut i));
    let a_cap = std::f64::consts::PI / 4.0 * dp * dp;
    let a_ann = std::f64::consts::PI / 4.0 * (dp * dp - dr * dr);
    let f_ch = a_cap * g("cylinder.cap_pressure", &mut i) - a_ann * g("cylinder.rod_pressure", &mut i);
    let v = g("interface.velocity", &mut i);
    assert!((v - (f_ch - c) / (zc + rf)).abs() < 1e-9 * v.abs().max(1e-6));
    let f = g("cylinder.force", &mut i);
    assert!((f - (c + zc * v)).abs() < 1e-9 * c.abs(), "F = {} vs c + Zc v = {}", f, c + zc * v);
    assert!((f - (f_ch - rf * v)).abs() < 1e-6 * c.abs(), "massless piston: F = F_ch - r_f v");
    assert!((g("tlm.wave_to_mechanics", &mut i) - (f + zc * v)).abs() < 1e-9 * c.abs());
    let w = vr_of(drive, "tlm.wave_to_drive");
    let (dv, df, da) = (ddir(&mut i, vr_of(drive, "interface.velocity"), w), ddir(&mut i, vr_of(drive, "cylinder.force"), w), ddir(&mut i, vr_of(drive, "tlm.wave_to_mechanics"), w));
    assert!((dv + 1.0 / (zc + rf)).abs() < 1e-6 / (zc + rf), "dv/dc = {}", dv);
    assert!((df - rf / (zc + rf)).abs() < 1e-6, "dF/dc = {}", df);
    assert!((da - (rf - zc) / (zc + rf)).abs() < 1e-6, "da/dc = {}", da);
    assert_eq!(ddir(&mut i, vr_of(drive, "cylinder.force"), vr_of(drive, "cylinder.velocity")), 0.0, "velocity input ignored in TLM mode");
}

#[test]
fn interface_mode_other_than_0_or_1_is_refused() {
    let info = ALL.iter().find(|m| m.identifier == "auger_luffing_drive").unwrap();
    let mut i = Instance::new(info, "d", Logger::Rust(Box::new(|_, _, _| {})), false).unwrap();
    i.setup_experiment(None, 0.0, None);
    // refused in the set (the range [0, 1] is declared in the table and the XML), not later
    assert_eq!(i.set_integer(&[vr_of(info, "interface.mode")], &[2]), Status::Error);
    assert_eq!(i.values().integer(vr_of(info, "interface.mode")), 0);
}

#[test]
fn directional_derivatives_of_the_seed001_drive_forces_equal_the_analytic_friction_terms() {
    // Independent of finite differences: the forces' only direct dependence on the piston
    // velocity is the viscous term of the force law, so fmi2GetDirectionalDerivative must return
    // its coefficient (analytic model Jacobian; the seed-003 pair is checked the same way above,
    // with the hydraulic stiffness and the reduced mass).
    // seed 001: F_i = 2 c_i (p_cap A_cap - p_rod A_ann - r_f c_i v_i), c = cos(gamma) front, 1 rear
    let info = ALL.iter().find(|m| m.identifier == "pile_luffing_drive").unwrap();
    let (mut i, _) = moving(info);
    let rf = get(&mut i, vr_of(info, "cylinder.friction"));
    let cg = get(&mut i, vr_of(info, "front.angle_to_plane")).cos();
    for (f, v, k) in [("front.force", "front.velocity", 2.0 * cg * cg * rf), ("rear.force", "rear.velocity", 2.0 * rf)] {
        let d = ddir(&mut i, vr_of(info, f), vr_of(info, v));
        // 1e-6: the FMU's directional derivative is a central difference of its outputs
        // (src/fmi/instance.rs, increment 1e-6 of the input, 1e-8 m/s here): no truncation error
        // for this linear term, round-off of F ~ 4e5 N: 2e-16 * 4e5 N / 1e-8 m/s = 8e-3 N s/m,
        // 2e-7 of the 4e4 N s/m coefficient. The analytic value is exact.
        assert!((d + k).abs() < 1e-6 * k, "analytic Jacobian: d{f}/d{v} = {d} vs {}", -k);
    }
}
