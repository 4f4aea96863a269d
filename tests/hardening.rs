//! Regression tests of issue 17 ("what a hostile host still finds"), through the exported C API,
//! over every FMU of `crane_fmu::models::ALL` (the cases are found from the variable tables,
//! never per model). Each test replays the call sequence that reproduced the defect and asserts
//! the FMI answer: a refusal is fmi2Error with a logged message naming the function, a doubtful
//! result is fmi2Warning with a message, and nothing answers fmi2OK with a non-finite value or an
//! output outside its declared physical range.
//!
//! The panic path (item 8) uses a test-only model defined here and instantiated through
//! `instantiate_model_for_tests` (a Rust-only entry, not exported to C); every other call goes
//! through the exported `fmi2*` functions.

use crane_fmu::fmi::capi::*;
use crane_fmu::fmi2Instantiate;
use crane_fmu::fmi::model::{Capabilities, Experiment, Fnv128, Model, ModelInfo, StepOutcome, Values};
use crane_fmu::fmi::vars::{Causality, Kind, Var, Variability};
use crane_fmu::fmi::xml::model_description;
use crane_fmu::models::ALL;
use fmi::fmi2::binding as b;
use std::ffi::{c_char, CString};

// ------------------------------------------------------------------ host harness

#[path = "common/host_log.rs"]
mod host_log;
use host_log::callbacks;

/// Messages logged since the last call (fmi-sys's trampoline: Error/Fatal → Error, Warning → Warn).
fn take_log() -> Vec<(log::Level, String)> {
    host_log::take()
}
fn last_message(level: log::Level) -> String {
    take_log().into_iter().rev().find(|(l, _)| *l == level).map(|x| x.1).unwrap_or_default()
}

const OK: u32 = b::fmi2Status_fmi2OK;
const WARNING: u32 = b::fmi2Status_fmi2Warning;
const DISCARD: u32 = b::fmi2Status_fmi2Discard;
const ERROR: u32 = b::fmi2Status_fmi2Error;
const FATAL: u32 = b::fmi2Status_fmi2Fatal;


/// One instance of an FMU behind the C API.
struct Fmu {
    info: &'static ModelInfo,
    c: b::fmi2Component,
    _cb: Box<b::fmi2CallbackFunctions>,
}
impl Fmu {
    fn new(info: &'static ModelInfo) -> Fmu {
        let cb = Box::new(callbacks());
        let guid = CString::new(info.guid()).unwrap();
        let c = unsafe { fmi2Instantiate(c"hardening".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &*cb, 0, 0) };
        assert!(!c.is_null(), "{}: instantiate", info.model_name);
        Fmu { info, c, _cb: cb }
    }
    fn initialized(info: &'static ModelInfo, start: f64) -> Fmu {
        let f = Fmu::new(info);
        unsafe {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), OK);
            assert!(fmi2ExitInitializationMode(f.c) <= WARNING, "{}: exit init", info.model_name);
        }
        take_log();
        f
    }
    fn step(&self, t: f64, h: f64) -> u32 {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn set_real(&self, vr: u32, x: f64) -> u32 {
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }
    fn set_int(&self, vr: u32, x: i32) -> u32 {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &x) }
    }
    fn get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let mut y = vec![0.0; vrs.len()];
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), y.as_mut_ptr()) };
        (s, y)
    }
    fn serialize(&self) -> Vec<u8> {
        unsafe {
            let mut st: b::fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(self.c, &mut st), OK);
            let mut n = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(self.c, st, &mut n), OK);
            let mut buf = vec![0u8; n];
            assert_eq!(fmi2SerializeFMUstate(self.c, st, buf.as_mut_ptr() as *mut c_char, n), OK);
            assert_eq!(fmi2FreeFMUstate(self.c, &mut st), OK);
            buf
        }
    }
}
impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn reals(info: &ModelInfo) -> Vec<u32> {
    info.variables.iter().filter(|v| v.kind == Kind::Real).map(|v| v.vr).collect()
}

/// The oracle on every fmi2GetReal: fmi2OK means every value finite and every output inside its
/// declared range; a non-finite value is refused with a message; a value outside its range is
/// answered fmi2Warning with a message.
fn check_get(f: &Fmu, context: &str) -> (u32, Vec<f64>) {
    let vrs = reals(f.info);
    take_log();
    let (s, y) = f.get_reals(&vrs);
    let vars = f.info.variables;
    match s {
        OK => {
            for (&vr, &x) in vrs.iter().zip(&y) {
                let v = &vars[vr as usize];
                assert!(x.is_finite(), "{}: {}: fmi2GetReal fmi2OK with {} = {}", f.info.model_name, context, v.name, x);
                if v.causality == Causality::Output {
                    assert!(v.in_range(x), "{}: {}: fmi2GetReal fmi2OK with {} = {} outside {}", f.info.model_name, context, v.name, x, v.range_text());
                }
            }
        }
        WARNING => assert!(last_message(log::Level::Warn).contains("outside its physical range"), "{}: {}: warning without message", f.info.model_name, context),
        ERROR => assert!(last_message(log::Level::Error).starts_with("fmi2GetReal: "), "{}: {}: error without message", f.info.model_name, context),
        other => panic!("{}: {}: fmi2GetReal answered {}", f.info.model_name, context, other),
    }
    (s, y)
}

// ------------------------------------------------------------------ 1. unknown log category

#[test]
fn item01_unknown_log_category_is_a_warning_and_the_instance_stays_usable() {
    for info in ALL {
        let f = Fmu::initialized(info, 0.0);
        // sequence: instantiate, setup, init, fmi2SetDebugLogging(on, ["logEvents", "logDynamicStateSelection"]), doStep
        let cats = [c"logEvents".as_ptr(), c"logDynamicStateSelection".as_ptr()];
        let s = unsafe { fmi2SetDebugLogging(f.c, 1, 2, cats.as_ptr()) };
        assert_eq!(s, WARNING, "{}", info.model_name);
        let m = last_message(log::Level::Warn);
        assert!(m.starts_with("fmi2SetDebugLogging: unknown log category \"logDynamicStateSelection\" ignored"), "{}: {}", info.model_name, m);
        let s1 = unsafe { fmi2SetDebugLogging(f.c, 0, 1, cats[1..].as_ptr()) };
        assert_eq!(s1, WARNING);
        assert!(f.step(0.0, 1e-3) <= WARNING, "{}: the instance must stay usable", info.model_name);
        assert!(check_get(&f, "after an unknown log category").0 <= WARNING);
    }
}

// ------------------------------------------------------------------ 2. edited states

/// Field offsets of a serialized state (the layout of `Instance::serialize`).
struct Layout {
    mode: usize,
    time: usize,
    reals: usize,
    ints: usize,
    n: usize,
}
fn layout(bytes: &[u8]) -> Layout {
    let rd = |p: usize| u32::from_le_bytes(bytes[p..p + 4].try_into().unwrap()) as usize;
    let guid_len = rd(8);
    let mode = 12 + guid_len;
    let time = mode + 2;
    let n = rd(time + 33);
    let reals = time + 37;
    let ints = reals + 8 * n;
    Layout { mode, time, reals, ints, n }
}
/// Recompute the FNV-1a checksum after an edit (what a forger does).
fn rechecksum(bytes: &mut Vec<u8>) {
    let body = bytes.len() - 16;
    let mut h = Fnv128::new();
    h.write(&bytes[..body]);
    bytes.truncate(body);
    bytes.extend_from_slice(&h.finish().to_le_bytes());
}

/// Edits of a state: (what, new bytes). One per real parameter/input (below its range), per
/// integer parameter (above its range), times, mode, and a model state.
fn edited_states(info: &ModelInfo, good: &[u8]) -> Vec<(String, Vec<u8>)> {
    let l = layout(good);
    assert_eq!(l.n, info.variables.len());
    let mut out = Vec::new();
    let mut edit = |what: String, f: &dyn Fn(&mut Vec<u8>)| {
        let mut b = good.to_vec();
        f(&mut b);
        rechecksum(&mut b);
        out.push((what, b));
    };
    for v in info.variables.iter().filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input)) {
        let bad = match (v.kind, v.min, v.max) {
            (Kind::Real, Some(lo), _) => Some(if lo > 0.0 { -1e4 } else { lo - 1.0 - lo.abs() }),
            (Kind::Real, None, Some(hi)) => Some(hi + 1.0 + hi.abs()),
            (Kind::Integer, _, Some(hi)) => Some(hi + 1.0),
            _ => None,
        };
        let Some(x) = bad else { continue };
        let p = if v.kind == Kind::Real { l.reals + 8 * v.vr as usize } else { l.ints + 4 * v.vr as usize };
        let kind = v.kind;
        edit(format!("{} = {}", v.name, x), &move |b| {
            if kind == Kind::Real {
                b[p..p + 8].copy_from_slice(&x.to_le_bytes())
            } else {
                b[p..p + 4].copy_from_slice(&(x as i32).to_le_bytes())
            }
        });
    }
    if let Some(v) = info.variables.iter().find(|v| v.kind == Kind::Real && v.causality == Causality::Parameter) {
        let p = l.reals + 8 * v.vr as usize;
        edit(format!("{} = NaN", v.name), &move |b| b[p..p + 8].copy_from_slice(&f64::NAN.to_le_bytes()));
    }
    let t = l.time;
    edit("time = -1e300".into(), &move |b| b[t..t + 8].copy_from_slice(&(-1e300f64).to_le_bytes()));
    edit("time = NaN".into(), &move |b| b[t..t + 8].copy_from_slice(&f64::NAN.to_le_bytes()));
    edit("time = 1e300".into(), &move |b| b[t..t + 8].copy_from_slice(&1e300f64.to_le_bytes()));
    let m = l.mode;
    edit("mode = Fatal".into(), &move |b| b[m] = 6);
    out
}

#[test]
fn item02_edited_and_rechecksummed_states_are_refused_by_deserialize_and_set_state() {
    let mut n_cases = 0;
    for info in ALL {
        let f = Fmu::initialized(info, 0.0);
        for k in 0..5 {
            assert!(f.step(k as f64 * 1e-3, 1e-3) <= WARNING);
        }
        let good = f.serialize();
        // the unedited state with a recomputed checksum is still accepted (the edit is the cause)
        let mut same = good.clone();
        rechecksum(&mut same);
        assert_eq!(same, good);
        let (_, before) = f.get_reals(&reals(info));
        for (what, bytes) in edited_states(info, &good) {
            n_cases += 1;
            // sequence: serialize, edit a field, recompute the checksum, fmi2DeSerializeFMUstate
            let g = Fmu::initialized(info, 0.0);
            take_log();
            let mut st: b::fmi2FMUstate = std::ptr::null_mut();
            let s = unsafe { fmi2DeSerializeFMUstate(g.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut st) };
            assert_eq!(s, ERROR, "{}: fmi2DeSerializeFMUstate accepted {}", info.model_name, what);
            let m = last_message(log::Level::Error);
            assert!(m.starts_with("fmi2DeSerializeFMUstate: restored state: "), "{}: {}: {}", info.model_name, what, m);
            assert!(st.is_null());
            // and through Instance::deserialize (what fmi2SetFMUstate runs) on a live instance:
            // refused, and the instance's values are unchanged
            let mut i = crane_fmu::fmi::instance::Instance::new(info, "x", crane_fmu::fmi::instance::Logger::Rust(Box::new(|_, _, _| {})), false).unwrap();
            assert_eq!(i.deserialize("fmi2SetFMUstate", &good), crane_fmu::fmi::instance::Status::Ok);
            let vals = i.values().clone();
            assert_eq!(i.deserialize("fmi2SetFMUstate", &bytes), crane_fmu::fmi::instance::Status::Error, "{}: set state accepted {}", info.model_name, what);
            assert_eq!(i.values(), &vals, "{}: a refused state changed values ({})", info.model_name, what);
            assert_eq!(i.time(), 5e-3);
        }
        let (_, after) = f.get_reals(&reals(info));
        assert_eq!(before.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), after.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    }
    assert!(n_cases > 9 * 5, "{} edited states", n_cases);
}

#[test]
fn item02_the_own_state_still_restores_after_the_new_checks() {
    for info in ALL {
        let f = Fmu::initialized(info, 0.0);
        assert!(f.step(0.0, 1e-3) <= WARNING);
        let bytes = f.serialize();
        let g = Fmu::initialized(info, 0.0);
        let mut st: b::fmi2FMUstate = std::ptr::null_mut();
        unsafe {
            assert_eq!(fmi2DeSerializeFMUstate(g.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut st), OK);
            assert_eq!(fmi2SetFMUstate(g.c, st), OK, "{}", info.model_name);
        }
        assert!(g.step(1e-3, 1e-3) <= WARNING);
        assert!(f.step(1e-3, 1e-3) <= WARNING);
        let (_, a) = f.get_reals(&reals(info));
        let (_, c) = g.get_reals(&reals(info));
        assert_eq!(a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), c.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), "{}", info.model_name);
    }
}

// ------------------------------------------------------------------ 3. and 4. extreme values

/// Every real input and parameter at 1e300, -1e300 and 1e-300 is refused by name with its range;
/// tunables between steps too.
#[test]
fn item04_parameters_and_inputs_of_1e300_and_1e_300_are_refused_with_their_range() {
    let mut n = 0;
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Real && matches!(v.causality, Causality::Parameter | Causality::Input)) {
            assert!(v.min.is_some() && v.max.is_some(), "{}: {} has no declared physical range", info.model_name, v.name);
            for x in [1e300, -1e300, 1e-300] {
                if v.in_range(x) {
                    continue;
                }
                let f = Fmu::new(info);
                unsafe { assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK) };
                take_log();
                let s = f.set_real(v.vr, x);
                if s == WARNING {
                    // a saturating input (a physical stop): saturated, with a warning
                    assert!(last_message(log::Level::Warn).contains("saturated"));
                    continue;
                }
                assert_eq!(s, ERROR, "{}: {} = {} accepted", info.model_name, v.name, x);
                let m = last_message(log::Level::Error);
                assert!(m.starts_with(&format!("fmi2SetReal: {} = ", v.name)) && m.contains("outside its physical range"), "{}", m);
                assert!(!m.contains("0000000000"), "{}: number printed in full: {}", info.model_name, m);
                n += 1;
            }
            if v.variability == Variability::Tunable {
                // sequence: init, doStep, fmi2SetReal(tunable = 1e-12 / 1e300) between steps
                let f = Fmu::initialized(info, 0.0);
                assert!(f.step(0.0, 1e-3) <= WARNING);
                for x in [1e-12, 1e300] {
                    if !v.in_range(x) {
                        assert_eq!(f.set_real(v.vr, x), ERROR, "{}: tunable {} = {} accepted between steps", info.model_name, v.name, x);
                    }
                }
            }
        }
    }
    assert!(n > 300, "{} refusals", n);
}

/// Drive every FMU with each input at the largest magnitude it accepts (both signs), one at a
/// time, and read everything after every step: no answer is fmi2OK with a non-finite value or an
/// output outside its range (issue 17 items 3 and 4: joint forces of inf after a discard, a cap
/// pressure of 3.6e10 Pa with fmi2OK).
#[test]
fn item03_04_extreme_accepted_inputs_never_give_ok_with_garbage() {
    let mut warnings = 0;
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Input) {
            for x in [v.max.unwrap(), v.min.unwrap()] {
                let f = Fmu::initialized(info, 0.0);
                assert!(f.set_real(v.vr, x) <= WARNING, "{}: {} = {}", info.model_name, v.name, x);
                let mut t = 0.0;
                for _ in 0..10 {
                    take_log();
                    let s = f.step(t, 1e-3);
                    let ctx = format!("{} = {} after a step answered {}", v.name, x, s);
                    match s {
                        OK => {}
                        WARNING => {
                            assert!(last_message(log::Level::Warn).starts_with("fmi2DoStep: output outside its physical range"), "{}", ctx);
                            warnings += 1;
                        }
                        DISCARD | ERROR => {
                            check_get(&f, &ctx);
                            break;
                        }
                        _ => panic!("{}: {}", info.model_name, ctx),
                    }
                    t += 1e-3;
                    check_get(&f, &ctx);
                }
            }
        }
    }
    println!("{} steps answered fmi2Warning (output outside its physical range)", warnings);
}

// ------------------------------------------------------------------ 4. declared ranges in the XML

#[test]
fn item04_07_every_declared_range_is_in_the_xml() {
    for info in ALL {
        let xml = model_description(info);
        for v in info.variables.iter().filter(|v| matches!(v.kind, Kind::Real | Kind::Integer) && (v.min.is_some() || v.max.is_some())) {
            let at = xml.find(&format!("name=\"{}\"", v.name)).unwrap();
            let el = &xml[at..at + xml[at..].find("</ScalarVariable>").unwrap()];
            for (attr, x) in [("min", v.min), ("max", v.max)] {
                if let Some(x) = x {
                    let want = if v.kind == Kind::Integer { format!("{}=\"{}\"", attr, x as i64) } else { format!("{}=\"{}\"", attr, crane_fmu::fmi::xml::fmt_real(x)) };
                    assert!(el.contains(&want), "{}: {} lacks {} in the XML: {}", info.model_name, v.name, want, el);
                }
            }
        }
    }
}

// ------------------------------------------------------------------ 5. directional derivatives

#[test]
fn item05_directional_derivatives_with_extreme_seeds_are_finite_and_scale_or_are_refused() {
    let mut checked = 0;
    for info in ALL.iter().filter(|m| m.capabilities.provides_directional_derivative) {
        let outs: Vec<u32> = info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Output).map(|v| v.vr).collect();
        for input in info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Input) {
            // sequence: init, 10 steps, fmi2GetDirectionalDerivative(all outputs, one input, seed)
            let f = Fmu::initialized(info, 0.0);
            for k in 0..10 {
                assert!(f.step(k as f64 * 1e-3, 1e-3) <= WARNING);
            }
            let dd = |seed: f64| {
                let mut y = vec![0.0; outs.len()];
                take_log();
                let s = unsafe { fmi2GetDirectionalDerivative(f.c, outs.as_ptr(), outs.len(), &input.vr, 1, &seed, y.as_mut_ptr()) };
                (s, y)
            };
            let (s1, unit) = dd(1.0);
            assert_eq!(s1, OK, "{}: d/d{}: {:?}", info.model_name, input.name, take_log());
            for seed in [1e300, -1e300, f64::MAX, 1e-300, 5e-324] {
                let (s, y) = dd(seed);
                match s {
                    OK => {
                        for ((&vr, &a), &u) in outs.iter().zip(&y).zip(&unit) {
                            let name = info.variables[vr as usize].name;
                            assert!(a.is_finite(), "{}: d{}/d{} with seed {} = {} answered fmi2OK", info.model_name, name, input.name, seed, a);
                            // linear in the seed: the same derivative, scaled (to round-off)
                            let want = u * seed;
                            if want.is_finite() && want.abs() > f64::MIN_POSITIVE * 1e10 {
                                assert!((a - want).abs() <= 1e-6 * want.abs() + 1e-9 * u.abs() * seed.abs(), "{}: d{}/d{} seed {}: {} vs {}", info.model_name, name, input.name, seed, a, want);
                            }
                        }
                    }
                    ERROR => assert!(last_message(log::Level::Error).contains("is not representable"), "{}", info.model_name),
                    _ => panic!("{}: seed {} answered {}", info.model_name, seed, s),
                }
                if s == ERROR {
                    break; // the instance is in the error state now
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 10);
}

// ------------------------------------------------------------------ 6. steps below the time resolution

#[test]
fn item06_steps_below_the_time_resolution_are_refused() {
    for info in ALL {
        // t = 0.001 with h = 1e-300
        let f = Fmu::initialized(info, 0.0);
        assert!(f.step(0.0, 1e-3) <= WARNING);
        assert_eq!(f.step(1e-3, 1e-300), ERROR, "{}", info.model_name);
        let m = last_message(log::Level::Error);
        assert!(m.starts_with("fmi2DoStep: communicationStepSize = 1e-300 is below the time resolution at t = 0.001"), "{}", m);
        // start time 1e17 with h = 1e-3
        let g = Fmu::initialized(info, 1e17);
        assert_eq!(g.step(1e17, 1e-3), ERROR, "{}", info.model_name);
        assert!(last_message(log::Level::Error).contains("below the time resolution"));
        // the smallest step that does advance is still accepted
        let h = Fmu::initialized(info, 0.0);
        assert!(h.step(0.0, 1e-3) <= WARNING);
        let next = f64::from_bits(1e-3f64.to_bits() + 1) - 1e-3;
        assert!(h.step(1e-3, next * 2.0) <= DISCARD, "{}", info.model_name);
    }
}

// ------------------------------------------------------------------ 7. integer ranges

#[test]
fn item07_integer_parameters_outside_their_range_are_refused_in_the_set() {
    let named = [("SlewingCraneMechanics", "boom.elements", 1, 64), ("PileLuffingDrive", "strategy", 0, 3), ("AugerLuffingMechanics", "interface.mode", 0, 1)];
    for (model, var, lo, hi) in named {
        let info = ALL.iter().find(|m| m.model_name == model).unwrap();
        let v = info.var_by_name(var).unwrap();
        assert_eq!((v.min, v.max), (Some(lo as f64), Some(hi as f64)), "{}.{}", model, var);
    }
    let mut n = 0;
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Integer && v.causality == Causality::Parameter) {
            let (Some(lo), Some(hi)) = (v.min, v.max) else { panic!("{}: integer {} has no range", info.model_name, v.name) };
            for x in [lo as i32 - 1, hi as i32 + 1, i32::MIN, i32::MAX] {
                // sequence: instantiate, fmi2SetInteger(65)
                let f = Fmu::new(info);
                take_log();
                assert_eq!(f.set_int(v.vr, x), ERROR, "{}: {} = {} accepted", info.model_name, v.name, x);
                let m = last_message(log::Level::Error);
                assert!(m.contains(&format!("{} = {}", v.name, x)) && m.contains(&format!("[{}, {}]", lo, hi)), "{}", m);
                n += 1;
            }
            let f = Fmu::new(info);
            assert_eq!(f.set_int(v.vr, hi as i32), OK);
        }
    }
    assert!(n >= 5 * 4);
}

// ------------------------------------------------------------------ 8. panics and fmi2FreeInstance

/// A test-only model that panics where its parameter `panic.where` says: 1 in do_step,
/// 2 in save_state (fmi2GetFMUstate), 3 in its drop (fmi2FreeInstance).
struct Panicky {
    at: i32,
}
impl Model for Panicky {
    fn initialize(&mut self, _t: f64, v: &mut Values) -> Result<(), String> {
        if self.at == 5 {
            // a failed initialisation that leaves a non-finite output behind
            v.reals[2] = f64::INFINITY;
            return Err("injected initialisation failure".into());
        }
        v.reals[2] = 1.0;
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, v: &mut Values) -> StepOutcome {
        if self.at == 1 {
            panic!("injected panic in do_step");
        }
        if self.at == 4 {
            // a discarded step that leaves a non-finite output behind (item 3's guard)
            v.reals[2] = f64::NAN;
            return StepOutcome::Discard { message: "injected discard".into(), last_successful_time: 0.0 };
        }
        StepOutcome::Ok
    }
    fn save_state(&self, _out: &mut Vec<f64>) {
        if self.at == 2 {
            panic!("injected panic in save_state");
        }
    }
    fn restore_state(&mut self, _d: &[f64]) -> Result<(), String> {
        Ok(())
    }
}
impl Drop for Panicky {
    fn drop(&mut self) {
        if self.at == 3 && !std::thread::panicking() {
            panic!("injected panic in drop");
        }
    }
}
static PANICKY_VARS: [Var; 3] = [
    Var::time(0),
    Var::int_param(1, "panic.where", 0, "Where the model panics: 1 do_step, 2 save_state, 3 drop; 4 discard with NaN, 5 failed init with inf").range(0.0, 5.0),
    Var::output(2, "y", "", "An output"),
];
static PANICKY: ModelInfo = ModelInfo {
    model_name: "Panicky",
    identifier: "Panicky",
    description: "test-only model that panics",
    source: "tests/hardening.rs",
    variables: &PANICKY_VARS,
    experiment: Experiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3, tolerance: 1e-6 },
    create: |v| Ok(Box::new(Panicky { at: v.integer(1) })),
    run_alone: "",
    capabilities: Capabilities::BASIC,
    domain: &crane_fmu::models::units::DOMAIN,
};

fn panicky(at: i32) -> (b::fmi2Component, Box<b::fmi2CallbackFunctions>) {
    let cb = Box::new(callbacks());
    let c = unsafe { instantiate_model_for_tests(&PANICKY, "panicky", &*cb) };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2SetInteger(c, &1, 1, &at), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
    take_log();
    (c, cb)
}

#[test]
fn item08_a_panic_is_fmi2fatal_with_its_message_and_the_host_survives() {
    unsafe {
        // panic in fmi2DoStep
        let (c, _cb) = panicky(1);
        let mut st: b::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut st), OK); // a state owned by the instance
        take_log();
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), FATAL);
        let m = last_message(log::Level::Error);
        assert_eq!(m, "fmi2DoStep: internal failure: injected panic in do_step");
        // every later call is refused with a message (Reset included); free is safe
        let calls: [(&str, &dyn Fn() -> u32); 3] = [("fmi2DoStep", &|| fmi2DoStep(c, 0.0, 1e-3, 1)), ("fmi2Reset", &|| fmi2Reset(c)), ("fmi2SetFMUstate", &|| fmi2SetFMUstate(c, st))];
        for (name, call) in calls {
            take_log();
            assert_eq!(call(), ERROR, "{}", name);
            let m = last_message(log::Level::Error);
            assert!(m.starts_with(&format!("{}: refused: an internal failure (fmi2Fatal)", name)), "{}", m);
        }
        fmi2FreeInstance(c); // frees the owned state too
        fmi2FreeInstance(c); // stale: ignored
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), ERROR);

        // panic in fmi2GetFMUstate
        let (c, _cb) = panicky(2);
        let mut st: b::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut st), FATAL);
        assert_eq!(last_message(log::Level::Error), "fmi2GetFMUstate: internal failure: injected panic in save_state");
        assert!(st.is_null());
        fmi2FreeInstance(c);

        // panic in the model's drop, inside fmi2FreeInstance, with owned states to free
        let (c, _cb) = panicky(3);
        let mut st: b::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut st), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        fmi2FreeInstance(c); // must not unwind into the host
        assert_eq!(fmi2SetFMUstate(c, st), ERROR); // the handle is gone
    }
    // the host goes on: every real FMU still runs
    for info in ALL {
        let f = Fmu::initialized(info, 0.0);
        assert!(f.step(0.0, 1e-3) <= WARNING, "{}", info.model_name);
    }
}

#[test]
fn item03_get_real_refuses_a_non_finite_value_left_by_a_discarded_step() {
    unsafe {
        let (c, _cb) = panicky(4);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), DISCARD);
        assert!(take_log().iter().any(|(_, m)| m.contains("y is not finite and fmi2GetReal refuses it")));
        let mut y = 0.0;
        assert_eq!(fmi2GetReal(c, &2, 1, &mut y), ERROR);
        assert_eq!(last_message(log::Level::Error), "fmi2GetReal: y = NaN is not a finite number (the last step was discarded)");
        fmi2FreeInstance(c);
    }
}

#[test]
fn item03_get_real_refuses_a_non_finite_value_left_by_a_failed_initialisation() {
    unsafe {
        let cb = Box::new(callbacks());
        let c = instantiate_model_for_tests(&PANICKY, "panicky", &*cb);
        assert_eq!(fmi2SetInteger(c, &1, 1, &5), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(last_message(log::Level::Error), "fmi2ExitInitializationMode: injected initialisation failure");
        let mut y = 0.0;
        assert_eq!(fmi2GetReal(c, &2, 1, &mut y), ERROR);
        assert_eq!(last_message(log::Level::Error), "fmi2GetReal: y = inf is not a finite number (the instance is in the error state)");
        fmi2FreeInstance(c);
    }
}

#[test]
fn item08_deserialize_bounds_size_before_reading() {
    for info in ALL {
        let f = Fmu::initialized(info, 0.0);
        let good = f.serialize();
        take_log();
        for size in [usize::MAX, isize::MAX as usize + 1, MAX_STATE_BYTES + 1] {
            // sequence: fmi2DeSerializeFMUstate(valid pointer to a short buffer, size = huge)
            let mut st: b::fmi2FMUstate = std::ptr::null_mut();
            let s = unsafe { fmi2DeSerializeFMUstate(f.c, good.as_ptr() as *const c_char, size, &mut st) };
            assert_eq!(s, ERROR, "{}", info.model_name);
            assert!(last_message(log::Level::Error).contains("is larger than any state of this FMU can be"));
            unsafe { assert_eq!(fmi2Reset(f.c), OK) };
        }
        assert!(good.len() < MAX_STATE_BYTES / 100);
    }
}

// ------------------------------------------------------------------ 11. range messages

#[test]
fn item11_range_messages_show_exclusive_minima_and_short_numbers() {
    let mut v = Var::param(0, "x", 0.005, "m", "");
    v.min = Some(0.0);
    v.min_exclusive = true;
    v.max = Some(0.01);
    let e = v.check_value(0.0).unwrap_err();
    assert_eq!(e, "x = 0 m is outside its physical range (0, 0.01] m");
    let e = v.check_value(1e300).unwrap_err();
    assert_eq!(e, "x = 1e300 m is outside its physical range (0, 0.01] m");
    let e = Var::param(0, "m", 1.0, "kg", "").positive().check_value(-1e-300).unwrap_err();
    assert_eq!(e, "m = -1e-300 kg is outside its physical range [1e-6, 1e8] kg");
}
