//! FMI 2.0 direct feedthrough for every FMU: an input set after fmi2ExitInitializationMode or
//! between steps is reflected on the next get by exactly the outputs that declare a dependency
//! on it (ModelStructure/Outputs, `Var::depends`); all other outputs keep their values.
//!
//! Reference for the new value: the same FMU state (fmi2GetFMUstate-style copy) advanced by a
//! step of 1e-9 s with the changed input, i.e. the output map of fmi2DoStep at (practically)
//! the same states. Its drift over that step without the change bounds the tolerance. At
//! t = 0 a fresh instance initialised with the changed input is a second reference wherever its
//! model state equals that of the instance whose input was changed afterwards.
//!
//! Run for each FMU in its default configuration and with each Boolean parameter flipped and
//! each small-range Integer parameter at its other values (controller off, TLM mode, ...).

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind, Start, Var};
use crane_fmu::models::ALL;

const EPS_STEP: f64 = 1e-9;

/// Inputs whose declared dependents do not move in the states this test reaches (at rest or
/// 1 ms after the start), with the reason. Listed so that the test still fails if they start
/// to move (then remove them here) and so that nothing else is silently exempt.
const NOT_EXCITED: &[(&str, &str, &str)] = &[
    ("AugerLuffingDrive", "cylinder.position", "enters cylinder.force_rate only through the chamber volumes, which multiply pressure rates that are zero at rest"),
    ("PileLuffingDrive", "front.position", "enters the valve opening only through the deceleration ramp near the end of the retraction profile"),
    ("PileLuffingDrive", "rear.position", "enters the valve opening only through the deceleration ramp near the end of the retraction profile"),
];

/// Record a failed check (all failures are listed at the end).
macro_rules! check {
    ($errs:expr, $cond:expr, $($fmt:tt)+) => {
        if !$cond {
            $errs.push(format!($($fmt)+));
        }
    };
}

#[derive(Clone, Copy, Debug)]
enum Setting {
    Bool(u32, bool),
    Int(u32, i32),
}

fn variants(info: &ModelInfo) -> Vec<Vec<Setting>> {
    let mut out = vec![vec![]];
    for v in info.variables.iter().filter(|v| v.causality == Causality::Parameter) {
        match (v.kind, v.start) {
            (Kind::Boolean, Start::Boolean(b)) => out.push(vec![Setting::Bool(v.vr, !b)]),
            // small integer options (interface.mode 0/1, strategy 0..3); values a model
            // refuses at initialisation are skipped
            (Kind::Integer, Start::Integer(s)) => {
                let (lo, hi) = (v.min.unwrap_or(0.0) as i32, v.max.unwrap_or(3.0) as i32);
                for x in lo..=hi.min(lo + 3) {
                    if x != s {
                        out.push(vec![Setting::Int(v.vr, x)]);
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn instance(info: &'static ModelInfo) -> Instance {
    Instance::new(info, "feedthrough", Logger::Rust(Box::new(|_, _, _| {})), false).unwrap()
}

/// Initialised instance with `settings` and the inputs `inputs` (vr, value) set before
/// initialisation; None if this configuration is refused at initialisation.
fn initialized(info: &'static ModelInfo, settings: &[Setting], inputs: &[(u32, f64)]) -> Option<Instance> {
    let mut i = instance(info);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    for s in settings {
        let st = match *s {
            Setting::Bool(vr, b) => i.set_boolean(&[vr], &[b]),
            Setting::Int(vr, x) => i.set_integer(&[vr], &[x]),
        };
        assert_eq!(st, Status::Ok);
    }
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    for &(vr, x) in inputs {
        assert!(i.set_real(&[vr], &[x]) <= Status::Warning, "{}: set {} = {}", info.model_name, info.variables[vr as usize].name, x);
    }
    (i.exit_initialization_mode() == Status::Ok).then_some(i)
}

/// A clearly different value of input `u` inside its range.
fn changed_value(u: &Var) -> f64 {
    let start = match u.start {
        Start::Real(x) => x,
        _ => unreachable!(),
    };
    let scale = match u.unit {
        "N" => 2e4_f64,
        "N.m" => 2e3,
        "m/s" => 0.02,
        "m" => 0.02,
        "rad" => 0.05,
        "rad/s" => 1.0,
        _ => 0.3,
    };
    let (lo, hi) = (u.min.unwrap_or(f64::NEG_INFINITY), u.max.unwrap_or(f64::INFINITY));
    let d = scale.max(0.2 * start.abs()).min(0.25 * (hi - lo));
    if start + d <= hi {
        start + d
    } else {
        start - d
    }
}

fn outputs(info: &ModelInfo) -> Vec<&'static Var> {
    info.variables.iter().filter(|v| v.causality == Causality::Output && matches!(v.kind, Kind::Real | Kind::Boolean)).collect()
}

fn get_all(i: &mut Instance, outs: &[&Var]) -> Vec<f64> {
    outs.iter()
        .map(|v| match v.kind {
            Kind::Real => {
                let mut y = [0.0];
                assert_eq!(i.get_real(&[v.vr], &mut y), Status::Ok, "get {}", v.name);
                y[0]
            }
            _ => {
                let mut y = [false];
                assert_eq!(i.get_boolean(&[v.vr], &mut y), Status::Ok, "get {}", v.name);
                y[0] as u8 as f64
            }
        })
        .collect()
}

/// The model's own state (the tail of the serialized FMU state after the values).
fn model_state(bytes: &[u8]) -> &[u8] {
    let body = &bytes[..bytes.len() - 16];
    let u32_at = |p: usize| u32::from_le_bytes(body[p..p + 4].try_into().unwrap()) as usize;
    let mut p = 8;
    p += 4 + u32_at(p); // GUID
    p += 2 + 4 * 8 + 1; // mode, init_dirty, times, has_stop
    let n = u32_at(p);
    p += 4 + n * 8 + n * 4 + n; // reals, ints, bools
    for _ in 0..n {
        p += 4 + u32_at(p); // strings
    }
    &body[p..]
}

fn restored(info: &'static ModelInfo, bytes: &[u8]) -> Instance {
    let mut i = instance(info);
    assert_eq!(i.deserialize("test", bytes), Status::Ok);
    i
}

struct Counts {
    cases: usize,
    moved: usize,
}

/// One case: instance `i` at time `t` (just initialised or after one step); input `u` is
/// changed to `x`. Returns how many declared outputs moved measurably.
fn check_case(errs: &mut Vec<String>, info: &'static ModelInfo, label: &str, i: &mut Instance, t: f64, u: &Var, x: f64, fresh: Option<&mut Instance>) -> usize {
    let outs = outputs(info);
    let before = get_all(i, &outs);
    let bytes = i.serialize("test").unwrap();
    assert!(i.set_real(&[u.vr], &[x]) <= Status::Warning, "{}: set {} = {}", label, u.name, x);
    let after = get_all(i, &outs);
    // a second get is stable
    assert_eq!(get_all(i, &outs), after, "{}: second get differs", label);

    // the step output map at the same states: y(0) = 2 y(eps) - y(2 eps) + O(eps^2)
    let step_map = |change: bool| -> (Vec<f64>, Vec<f64>) {
        let mut ys = Vec::new();
        for h in [EPS_STEP, 2.0 * EPS_STEP] {
            let mut r = restored(info, &bytes);
            if change {
                assert!(r.set_real(&[u.vr], &[x]) <= Status::Warning);
            }
            assert_eq!(r.do_step(t, h), Status::Ok, "{}", label);
            ys.push(get_all(&mut r, &outs));
        }
        let y0 = ys[0].iter().zip(&ys[1]).zip(&outs).map(|((a, b), v)| if v.kind == Kind::Real { 2.0 * a - b } else { *a }).collect();
        let motion = ys[0].iter().zip(&ys[1]).map(|(a, b)| (b - a).abs()).collect();
        (y0, motion)
    };
    // calculated parameters are fixed after initialisation, whatever the inputs do
    let calculated: Vec<&Var> = info.variables.iter().filter(|v| v.causality == Causality::CalculatedParameter && v.kind == Kind::Real).collect();
    let calc_before = get_all(i, &calculated);
    {
        let mut r = restored(info, &bytes);
        assert!(r.set_real(&[u.vr], &[x]) <= Status::Warning);
        assert_eq!(r.do_step(t, 1e-3), Status::Ok, "{}", label);
        for (k, (a, b)) in calc_before.iter().zip(get_all(&mut r, &calculated)).enumerate() {
            check!(errs, a.to_bits() == b.to_bits(), "{}: calculated parameter {} changed from {:e} to {:e} in a step after {} was set", label, calculated[k].name, a, b, u.name);
        }
    }
    let (reference, motion) = step_map(true);
    let (drift, _) = step_map(false);

    let mut moved = 0;
    for (k, y) in outs.iter().enumerate() {
        // drift without the change, second-order remainder (1 % of the motion over one eps step
        // allows stiffness up to 1e7/s), rounding, and 1 ppm of the change itself
        // balance residuals (`check.*_residual`, 0 up to rounding) are the rounding of sums of
        // moments of order 1e6 N·m: 1e-8 absolute (1e-14 of the terms) is their rounding floor
        let residual_floor = if y.name.starts_with("check.") && y.name.ends_with("_residual") { 1e-8 } else { 0.0 };
        let tol = 4.0 * (drift[k] - before[k]).abs() + 0.01 * motion[k] + 1e-9 * before[k].abs().max(reference[k].abs()) + 1e-6 * (reference[k] - before[k]).abs() + 1e-13 + residual_floor;
        let declared = y.depends_on.contains(&u.vr);
        if declared {
            check!(
                errs,
                (after[k] - reference[k]).abs() <= tol,
                "{}: {} depends on {} but after setting it to {} reads {:e}; the step output map gives {:e} (before {:e}, tolerance {:e})",
                label,
                y.name,
                u.name,
                x,
                after[k],
                reference[k],
                before[k],
                tol
            );
            if (reference[k] - before[k]).abs() > 100.0 * tol {
                moved += 1;
            }
        } else {
            check!(errs, after[k].to_bits() == before[k].to_bits(), "{}: {} does not declare {} but changed from {:e} to {:e}", label, y.name, u.name, before[k], after[k]);
            check!(
                errs,
                (reference[k] - before[k]).abs() <= tol,
                "{}: {} does not declare a dependency on {} but the step output map moves it from {:e} to {:e} (tolerance {:e})",
                label,
                y.name,
                u.name,
                before[k],
                reference[k],
                tol
            );
        }
    }
    if let Some(f) = fresh {
        let fb = f.serialize("test").unwrap();
        if model_state(&fb) == model_state(&bytes) {
            let fy = get_all(f, &outs);
            for (k, y) in outs.iter().enumerate() {
                let tol = 1e-12 * fy[k].abs().max(after[k].abs()) + 1e-300;
                check!(errs, (fy[k] - after[k]).abs() <= tol, "{}: {} = {:e} after setting {} = {} differs from a fresh instance initialised with it: {:e}", label, y.name, after[k], u.name, x, fy[k]);
            }
        }
    }
    moved
}

#[test]
fn outputs_reflect_inputs_set_after_initialisation_and_between_steps_as_declared() {
    let mut report = Vec::new();
    let mut errs = Vec::new();
    for info in ALL {
        let inputs: Vec<&Var> = info.variables.iter().filter(|v| v.causality == Causality::Input && v.kind == Kind::Real).collect();
        for u in &inputs {
            let x = changed_value(u);
            let mut c = Counts { cases: 0, moved: 0 };
            for settings in variants(info) {
                let label = |at: &str| format!("{} {:?} {} at {}", info.model_name, settings, u.name, at);
                let Some(mut i) = initialized(info, &settings, &[]) else { continue };
                let mut fresh = initialized(info, &settings, &[(u.vr, x)]);
                c.moved += check_case(&mut errs, info, &label("t = 0"), &mut i, 0.0, u, x, fresh.as_mut());
                c.cases += 1;
                let mut i = initialized(info, &settings, &[]).unwrap();
                let h = 1e-3;
                assert_eq!(i.do_step(0.0, h), Status::Ok);
                c.moved += check_case(&mut errs, info, &label("t = 1 ms"), &mut i, h, u, x, None);
                c.cases += 1;
            }
            assert!(c.cases >= 2, "{}: default configuration did not initialise", info.model_name);
            let declared = outputs(info).iter().filter(|y| y.depends_on.contains(&u.vr)).count();
            // An input with declared dependents must move at least one of them in some case
            // (otherwise this test could not tell a stale output from a fresh one).
            let exempt = NOT_EXCITED.iter().any(|e| e.0 == info.model_name && e.1 == u.name);
            check!(errs, !exempt || c.moved == 0, "{}: {} is listed in NOT_EXCITED but moved {} declared outputs", info.model_name, u.name, c.moved);
            check!(errs, exempt || declared == 0 || c.moved > 0, "{}: no declared dependent of {} moved in {} cases", info.model_name, u.name, c.cases);
            report.push(format!("{:26} {:28} {:2} dependent outputs, {:3} moved over {} cases", info.model_name, u.name, declared, c.moved, c.cases));
        }
    }
    for r in report {
        println!("{}", r);
    }
    assert!(errs.is_empty(), "{} failures:\n{}", errs.len(), errs.join("\n"));
}

/// With input derivatives (canInterpolateInputs) fmi2DoStep writes outputs from the inputs
/// extrapolated to the end of the step. Setting another input afterwards must not put the
/// outputs that do not depend on it back on the held (start-of-step) input values.
#[test]
fn setting_one_input_keeps_outputs_computed_from_extrapolated_other_inputs() {
    let mut checked = 0;
    for info in ALL.iter().filter(|m| m.capabilities.can_interpolate_inputs) {
        let inputs: Vec<&Var> = info.variables.iter().filter(|v| v.causality == Causality::Input && v.kind == Kind::Real).collect();
        let outs = outputs(info);
        for ramp in &inputs {
            for w in inputs.iter().filter(|w| w.vr != ramp.vr) {
                let mut i = initialized(info, &[], &[]).unwrap();
                let x = changed_value(ramp);
                let start = match ramp.start {
                    Start::Real(s) => s,
                    _ => unreachable!(),
                };
                // the input ramps from its start value over the step: derivative (x - start)/h
                let h = 1e-3;
                assert_eq!(i.set_real_input_derivatives(&[ramp.vr], &[1], &[(x - start) / h]), Status::Ok);
                assert_eq!(i.do_step(0.0, h), Status::Ok);
                let before = get_all(&mut i, &outs);
                assert!(i.set_real(&[w.vr], &[changed_value(w)]) <= Status::Warning);
                let after = get_all(&mut i, &outs);
                for (k, y) in outs.iter().enumerate() {
                    if !y.depends_on.contains(&w.vr) {
                        assert_eq!(after[k].to_bits(), before[k].to_bits(), "{}: {} (ramp on {}) changed from {:e} to {:e} when {} was set", info.model_name, y.name, ramp.name, before[k], after[k], w.name);
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 0);
}

/// fmi2GetFMUstate right after an input was set (before any get) saves outputs that follow that
/// input: restoring the state, in a fresh instance or in the same one after it moved on, reads
/// the same outputs as the instance that was never saved.
#[test]
fn fmu_state_saved_after_a_set_restores_up_to_date_outputs() {
    for info in ALL {
        let outs = outputs(info);
        for u in info.variables.iter().filter(|v| v.causality == Causality::Input && v.kind == Kind::Real) {
            let mut i = initialized(info, &[], &[]).unwrap();
            assert_eq!(i.do_step(0.0, 1e-3), Status::Ok);
            assert!(i.set_real(&[u.vr], &[changed_value(u)]) <= Status::Warning);
            let bytes = i.serialize("test").unwrap();
            let expected = get_all(&mut i, &outs);
            let mut fresh = restored(info, &bytes);
            assert_eq!(get_all(&mut fresh, &outs), expected, "{}: {} restored in a fresh instance", info.model_name, u.name);
            assert_eq!(i.do_step(1e-3, 1e-3), Status::Ok);
            assert_eq!(i.deserialize("test", &bytes), Status::Ok);
            assert_eq!(get_all(&mut i, &outs), expected, "{}: {} restored after a step", info.model_name, u.name);
        }
    }
}
