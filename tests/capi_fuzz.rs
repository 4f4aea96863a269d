//! Deterministic call-sequence fuzzing of the C API, over every FMU of the crate.
//!
//! Random sequences of FMI calls with random (also invalid) arguments — wrong order, repeated
//! calls, calls after terminate, zero/negative/NaN steps, mismatched communication points,
//! NULL arrays, huge nvr, unknown value references, non-UTF-8 strings — checked against the
//! FMI 2.0 co-simulation state machine: the process never crashes, a call that the state
//! machine forbids answers fmi2Error, no call answers fmi2Fatal, every fmi2Error comes with a
//! readable logged message, every fmi2OK getReal returns finite numbers, and afterwards a valid
//! run on a new instance gives the same result as on a fresh process.
//! The number of sequences is `CRANE_FUZZ_SEQUENCES` (default 4000 per FMU); the long run is
//! `CRANE_FUZZ_SEQUENCES=200000 cargo test --release --test capi_fuzz -- --nocapture`.

use crane_fmu::fmi::capi::*;
use crane_fmu::fmi2Instantiate;
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::model::Fnv128;
use crane_fmu::fmi::vars::{Causality, Kind};
use crane_fmu::models::ALL;
use fmi::fmi2::binding as b;
use std::ffi::{c_void, CString};

#[path = "common/host_log.rs"]
mod host_log;
use host_log::callbacks;

fn setup_logger() {
    host_log::install();
}
fn n_errors_logged() -> usize {
    host_log::count(log::Level::Error)
}
fn last_log() -> String {
    host_log::last()
}
fn clear_log() {
    host_log::clear();
}

/// xorshift64*: deterministic and dependency-free.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

const OK: u32 = b::fmi2Status_fmi2OK;
const WARNING: u32 = b::fmi2Status_fmi2Warning;
const DISCARD: u32 = b::fmi2Status_fmi2Discard;
const ERROR: u32 = b::fmi2Status_fmi2Error;

fn instantiate(info: &ModelInfo, cb: &b::fmi2CallbackFunctions) -> b::fmi2Component {
    let guid = CString::new(info.guid()).unwrap();
    unsafe { fmi2Instantiate(c"fuzz%s%n".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), cb, 0, 0) }
}

/// A valid reference run: the outputs after 300 steps of 1 ms with default inputs.
fn reference_run(info: &ModelInfo) -> Vec<f64> {
    let cb = callbacks();
    let c = instantiate(info, &cb);
    assert!(!c.is_null());
    let outs: Vec<u32> = info.variables.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real).map(|v| v.vr).collect();
    let mut y = vec![0.0; outs.len()];
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        for k in 0..300 {
            assert_eq!(fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), OK);
        }
        assert_eq!(fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()), OK);
        fmi2FreeInstance(c);
    }
    y
}

fn random_value(r: &mut Rng, lo: Option<f64>, hi: Option<f64>) -> f64 {
    match r.below(10) {
        0 => f64::NAN,
        1 => [f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 0.0, -0.0][r.below(6) as usize],
        2 => -(r.unit() * 1e6),
        _ => {
            let lo = lo.filter(|x| x.is_finite()).unwrap_or(-1e6);
            let hi = hi.filter(|x| x.is_finite()).unwrap_or(lo.abs().max(1.0) * 4.0);
            lo + (hi - lo) * r.unit()
        }
    }
}

struct Stats {
    sequences: usize,
    calls: usize,
    errors: usize,
    /// steps answered fmi2Warning (an output outside its physical range)
    range_warnings: usize,
    edited_states_refused: usize,
}

/// The value oracle on an fmi2OK fmi2GetReal: every value finite, every output inside its
/// declared physical range.
fn check_values(info: &ModelInfo, vrs: &[u32], y: &[f64], context: &str) {
    for (&vr, &x) in vrs.iter().zip(y) {
        let Some(v) = info.variables.get(vr as usize) else { continue };
        assert!(x.is_finite(), "{}: {}: fmi2GetReal fmi2OK with {} = {}", info.model_name, context, v.name, x);
        if v.causality == Causality::Output {
            assert!(v.in_range(x), "{}: {}: fmi2GetReal fmi2OK with {} = {} outside {}", info.model_name, context, v.name, x, v.range_text());
        }
    }
}

/// Read every real variable; fmi2OK values must pass the oracle.
fn read_all(info: &ModelInfo, c: b::fmi2Component, context: &str) -> u32 {
    let vrs: Vec<u32> = info.variables.iter().filter(|v| v.kind == Kind::Real).map(|v| v.vr).collect();
    let mut y = vec![0.0; vrs.len()];
    let st = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), y.as_mut_ptr()) };
    if st == OK {
        check_values(info, &vrs, &y, context);
    }
    st
}

/// Serialize the current state of `c`, set one parameter or input to a value a set would refuse
/// (or the time to NaN / -1e300, or the mode to Fatal), recompute the checksum: the edited state
/// must be refused by fmi2DeSerializeFMUstate with a logged message.
fn edited_state_is_refused(info: &ModelInfo, c: b::fmi2Component, r: &mut Rng) -> bool {
    unsafe {
        let mut st: b::fmi2FMUstate = std::ptr::null_mut();
        if fmi2GetFMUstate(c, &mut st) != OK {
            return false;
        }
        let mut n = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut n), OK);
        let mut data = vec![0u8; n];
        assert_eq!(fmi2SerializeFMUstate(c, st, data.as_mut_ptr() as *mut i8, n), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut st), OK);
        let rd = |d: &[u8], p: usize| u32::from_le_bytes(d[p..p + 4].try_into().unwrap()) as usize;
        let mode = 12 + rd(&data, 8);
        let time = mode + 2;
        let nv = rd(&data, time + 33);
        let reals = time + 37;
        let ints = reals + 8 * nv;
        let cands: Vec<_> = info.variables.iter().filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input) && (v.kind == Kind::Real || v.max.is_some())).collect();
        let what = match r.below(6) {
            0 => {
                data[mode] = 6;
                "mode = Fatal".to_string()
            }
            1 => {
                let x = [f64::NAN, -1e300, 1e300][r.below(3) as usize];
                data[time..time + 8].copy_from_slice(&x.to_le_bytes());
                format!("time = {}", x)
            }
            _ => {
                let v = cands[r.below(cands.len() as u64) as usize];
                if v.kind == Kind::Integer {
                    let x = v.max.unwrap() as i32 + 1 + r.below(100) as i32;
                    data[ints + 4 * v.vr as usize..][..4].copy_from_slice(&x.to_le_bytes());
                    format!("{} = {}", v.name, x)
                } else {
                    let x = match (r.below(3), v.min) {
                        (0, _) => f64::NAN,
                        (1, Some(lo)) => if lo > 0.0 { -1e4 } else { lo - 1.0 - lo.abs() },
                        _ => v.max.map(|hi| hi + 1.0 + hi.abs()).unwrap_or(f64::INFINITY),
                    };
                    data[reals + 8 * v.vr as usize..][..8].copy_from_slice(&x.to_le_bytes());
                    format!("{} = {}", v.name, x)
                }
            }
        };
        let body = data.len() - 16;
        let mut h = Fnv128::new();
        h.write(&data[..body]);
        data.truncate(body);
        data.extend_from_slice(&h.finish().to_le_bytes());
        let before = n_errors_logged();
        let mut p: b::fmi2FMUstate = std::ptr::null_mut();
        let s = fmi2DeSerializeFMUstate(c, data.as_ptr() as *const i8, data.len(), &mut p);
        assert_eq!(s, ERROR, "{}: edited state accepted ({})", info.model_name, what);
        assert!(n_errors_logged() > before && last_log().contains("restored state"), "{}: {}", info.model_name, last_log());
        assert!(p.is_null());
        true
    }
}

fn fuzz_one(info: &'static ModelInfo, seed: u64, stats: &mut Stats) {
    let mut r = Rng(seed | 1);
    let cb = callbacks();
    // Instantiation itself: sometimes with a wrong GUID or without logger.
    match r.below(20) {
        0 => {
            let before = n_errors_logged();
            let c = unsafe { fmi2Instantiate(c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, c"{wrong}".as_ptr(), std::ptr::null(), &cb, 0, 0) };
            assert!(c.is_null());
            assert!(n_errors_logged() > before && last_log().contains("GUID"));
            stats.calls += 1;
            return;
        }
        1 => {
            let mut nolog = callbacks();
            nolog.logger = None;
            let guid = CString::new(info.guid()).unwrap();
            let c = unsafe { fmi2Instantiate(c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &nolog, 0, 0) };
            assert!(c.is_null());
            stats.calls += 1;
            return;
        }
        2 => {
            let guid = CString::new(info.guid()).unwrap();
            let c = unsafe { fmi2Instantiate(c"x".as_ptr(), b::fmi2Type_fmi2ModelExchange, guid.as_ptr(), std::ptr::null(), &cb, 0, 0) };
            assert!(c.is_null());
            stats.calls += 1;
            return;
        }
        _ => {}
    }
    let c = instantiate(info, &cb);
    assert!(!c.is_null());
    stats.sequences += 1;
    let vars = info.variables;
    let nvars = vars.len() as u32;
    let mut s = S::Instantiated;
    let mut t = 0.0f64;
    let mut saved: Vec<(b::fmi2FMUstate, S, f64)> = Vec::new();
    let n_calls = 1 + r.below(40);
    for _ in 0..n_calls {
        stats.calls += 1;
        let before = n_errors_logged();
        let call = r.below(22);
        // vr array: valid, unknown, wrong type, or null
        let pick_vr = |r: &mut Rng, kind: Kind| -> u32 {
            match r.below(10) {
                0 => nvars + r.below(1000) as u32,
                1 => r.below(nvars as u64) as u32,
                _ => {
                    let cands: Vec<u32> = vars.iter().filter(|v| v.kind == kind).map(|v| v.vr).collect();
                    if cands.is_empty() {
                        nvars + 1
                    } else {
                        cands[r.below(cands.len() as u64) as usize]
                    }
                }
            }
        };
        let n = if r.chance(0.05) { 0 } else { 1 + r.below(3) as usize };
        let null_arrays = r.chance(0.05);
        let huge = r.chance(0.02);
        let nn = if huge { 1usize << 40 } else { n };
        let mut force_error = false;
        let (status, legal): (u32, bool) = unsafe {
            match call {
                0 => (fmi2SetupExperiment(c, r.below(2) as i32, 1e-6, if r.chance(0.9) { 0.0 } else { f64::NAN }, r.below(2) as i32, 1e6), s == S::Instantiated),
                1 => (fmi2EnterInitializationMode(c), s == S::Instantiated),
                2 => (fmi2ExitInitializationMode(c), s == S::Init),
                3 | 4 | 5 => {
                    let h = match r.below(14) {
                        0 => 0.0,
                        1 => -1e-3,
                        2 => f64::NAN,
                        3 => 1e-300, // below the time resolution once t > 0
                        4 => 5e-324,
                        _ => 1e-4 + r.unit() * 5e-3,
                    };
                    let tc = if r.chance(0.9) { t } else { t + 0.5 };
                    let st = fmi2DoStep(c, tc, h, 0);
                    let advances = !(h > 0.0) || t + h != t;
                    if st == OK || st == WARNING {
                        t += h;
                        if st == WARNING {
                            stats.range_warnings += 1;
                        }
                        // the physical-range oracle after every completed step
                        let g = read_all(info, c, "after a completed step");
                        assert!(g == OK || g == WARNING, "{}: outputs unreadable after a completed step ({})", info.model_name, g);
                    }
                    if st == DISCARD {
                        // GetReal after Discard: never fmi2OK with a non-finite or out-of-range value
                        let g = read_all(info, c, "after fmi2Discard");
                        force_error = g == ERROR;
                    }
                    (st, s == S::StepComplete && advances)
                }
                6 | 7 => {
                    let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut r, Kind::Real)).collect();
                    let vals: Vec<f64> = vrs.iter().map(|&vr| {
                        let v = vars.get(vr as usize);
                        random_value(&mut r, v.and_then(|v| v.min), v.and_then(|v| v.max))
                    }).collect();
                    let p = if null_arrays { std::ptr::null() } else { vrs.as_ptr() };
                    (fmi2SetReal(c, p, nn, vals.as_ptr()), matches!(s, S::Instantiated | S::Init | S::StepComplete))
                }
                8 | 9 => {
                    let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut r, Kind::Real)).collect();
                    let mut out = vec![0.0; n];
                    let p = if null_arrays { std::ptr::null_mut() } else { out.as_mut_ptr() };
                    let st = fmi2GetReal(c, vrs.as_ptr(), nn, p);
                    if st == OK {
                        check_values(info, &vrs, &out, "random get");
                    }
                    (st, matches!(s, S::Init | S::StepComplete | S::StepFailed | S::Terminated | S::Error))
                }
                10 => {
                    let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut r, Kind::Boolean)).collect();
                    let vals: Vec<i32> = (0..n).map(|_| r.below(3) as i32).collect();
                    (fmi2SetBoolean(c, vrs.as_ptr(), nn, vals.as_ptr()), matches!(s, S::Instantiated | S::Init | S::StepComplete))
                }
                11 => {
                    let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut r, Kind::String)).collect();
                    let bad = [0xffu8, 0xfe, 0x41, 0];
                    let strs: Vec<*const i8> = (0..n).map(|_| bad.as_ptr() as *const i8).collect();
                    (fmi2SetString(c, vrs.as_ptr(), nn, strs.as_ptr()), matches!(s, S::Instantiated | S::Init | S::StepComplete))
                }
                12 => {
                    let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut r, Kind::Integer)).collect();
                    let mut out = vec![0i32; n];
                    (fmi2GetInteger(c, vrs.as_ptr(), nn, out.as_mut_ptr()), matches!(s, S::Init | S::StepComplete | S::StepFailed | S::Terminated | S::Error))
                }
                13 => (fmi2Terminate(c), matches!(s, S::StepComplete | S::StepFailed)),
                14 => {
                    let st = fmi2Reset(c);
                    if st == OK {
                        t = 0.0;
                    }
                    (st, true) // legal in every state
                }
                15 => {
                    let mut st: b::fmi2FMUstate = std::ptr::null_mut();
                    let res = fmi2GetFMUstate(c, &mut st);
                    if res == OK {
                        saved.push((st, s, t));
                    }
                    (res, true)
                }
                16 => {
                    if let Some(&(st, _, _)) = saved.last() {
                        let res = fmi2SetFMUstate(c, st);
                        (res, true)
                    } else {
                        (fmi2SetFMUstate(c, std::ptr::null_mut()), false)
                    }
                }
                17 => {
                    let cats = [c"logAll".as_ptr(), c"nonsense".as_ptr()];
                    let k = r.below(3) as usize;
                    let st = fmi2SetDebugLogging(c, r.below(2) as i32, k, cats.as_ptr());
                    // an unknown category is a warning, the instance stays usable
                    if s != S::Error {
                        assert_eq!(st, if k == 2 { WARNING } else { OK }, "{}: fmi2SetDebugLogging with {} categories", info.model_name, k);
                    }
                    (st, true)
                }
                19 => {
                    // edited-and-rechecksummed state
                    if matches!(s, S::Error) {
                        let st = fmi2Reset(c);
                        if st == OK {
                            t = 0.0;
                        }
                        (st, true)
                    } else {
                        if edited_state_is_refused(info, c, &mut r) {
                            stats.edited_states_refused += 1;
                            s = S::Error;
                        }
                        continue;
                    }
                }
                20 => {
                    // directional derivatives with extreme seeds
                    let ins: Vec<u32> = vars.iter().filter(|v| v.causality == Causality::Input && v.kind == Kind::Real).map(|v| v.vr).collect();
                    let outs: Vec<u32> = vars.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real).map(|v| v.vr).collect();
                    if ins.is_empty() || outs.is_empty() {
                        continue;
                    }
                    let k = ins[r.below(ins.len() as u64) as usize];
                    let seed = [1e300, -1e300, f64::MAX, 5e-324, 1e-300, 1.0, -1e6][r.below(7) as usize];
                    let mut dy = vec![0.0; outs.len()];
                    let st = fmi2GetDirectionalDerivative(c, outs.as_ptr(), outs.len(), &k, 1, &seed, dy.as_mut_ptr());
                    if st == OK {
                        assert!(dy.iter().all(|x| x.is_finite()), "{}: directional derivative with seed {} answered fmi2OK with {:?}", info.model_name, seed, dy);
                    }
                    (st, info.capabilities.provides_directional_derivative && !matches!(s, S::Instantiated))
                }
                _ => {
                    let mut x = 0.0;
                    (fmi2GetRealStatus(c, b::fmi2StatusKind_fmi2LastSuccessfulTime, &mut x), matches!(s, S::StepComplete | S::StepFailed | S::Terminated))
                }
            }
        };
        assert_ne!(status, b::fmi2Status_fmi2Fatal, "{}: fatal on call {} ({})", info.model_name, call, last_log());
        assert!(status <= ERROR, "status {} out of range", status);
        if !legal || s == S::Error && !matches!(call, 8 | 9 | 12 | 14 | 15 | 16 | 17 | 19 | 20) {
            assert_eq!(status, ERROR, "{}: call {} in state {:?} must be refused", info.model_name, call, s);
        }
        if status == ERROR {
            stats.errors += 1;
            assert!(n_errors_logged() > before, "{}: fmi2Error without a logged message (call {} in {:?})", info.model_name, call, s);
            let m = last_log();
            assert!(!m.trim().is_empty() && m.len() < 2000);
        }
        if status == DISCARD {
            assert!(matches!(call, 3 | 4 | 5), "discard only from doStep");
        }
        // Track the state machine.
        s = match (status, call) {
            (ERROR, _) => S::Error,
            (OK | WARNING, 1) => S::Init,
            (OK, 19) => S::Instantiated,
            (OK | WARNING, 2) => S::StepComplete, // fmi2Warning: an initial output out of its range
            (DISCARD, 3..=5) => S::StepFailed,
            (OK, 13) => S::Terminated,
            (OK, 14) => S::Instantiated,
            (OK, 16) => {
                let (_, saved_s, saved_t) = *saved.last().unwrap();
                t = saved_t;
                saved_s
            }
            _ => s,
        };
        if force_error {
            s = S::Error;
        }
    }
    unsafe {
        for (mut st, _, _) in saved {
            let _ = fmi2FreeFMUstate(c, &mut st);
        }
        fmi2FreeInstance(c);
    }
}

#[test]
fn random_call_sequences_never_crash_and_follow_the_state_machine() {
    setup_logger();
    let n: usize = std::env::var("CRANE_FUZZ_SEQUENCES").ok().and_then(|s| s.parse().ok()).unwrap_or(4000);
    // Long runs split over processes: CRANE_FUZZ_SEED_OFFSET shifts the seeds (distinct
    // sequences per run), CRANE_FUZZ_FMUS=Name1,Name2 restricts the FMUs.
    let offset: u64 = std::env::var("CRANE_FUZZ_SEED_OFFSET").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let only: Option<Vec<String>> = std::env::var("CRANE_FUZZ_FMUS").ok().map(|s| s.split(',').map(|x| x.trim().to_string()).collect());
    for (k, info) in ALL.iter().enumerate() {
        if only.as_ref().map(|o| !o.iter().any(|x| x == info.model_name)).unwrap_or(false) {
            continue;
        }
        let reference = reference_run(info);
        let t0 = std::time::Instant::now();
        let mut stats = Stats { sequences: 0, calls: 0, errors: 0, range_warnings: 0, edited_states_refused: 0 };
        for i in 0..n {
            clear_log();
            fuzz_one(info, 0x9E37_79B9_7F4A_7C15 ^ ((k as u64) << 40) ^ (i as u64 + offset), &mut stats);
            if n >= 100_000 && (i + 1) % (n / 10) == 0 {
                println!("  {}: {} of {} sequences, {:.0} s", info.model_name, i + 1, n, t0.elapsed().as_secs_f64());
            }
        }
        // After all that, a valid run on a new instance is exactly the fresh-process result.
        assert_eq!(reference_run(info), reference, "{}: results changed after fuzzing", info.model_name);
        println!(
            "{}: {} sequences, {} calls, {} answered fmi2Error, {} steps answered fmi2Warning (output out of range), {} edited states refused, 0 crashes, 0 fmi2OK with non-finite or out-of-range values",
            info.model_name, stats.sequences, stats.calls, stats.errors, stats.range_warnings, stats.edited_states_refused
        );
    }
}

#[test]
fn null_instance_and_null_pointers_are_refused() {
    setup_logger();
    unsafe {
        let null = std::ptr::null_mut::<c_void>();
        assert_eq!(fmi2DoStep(null, 0.0, 1e-3, 0), ERROR);
        assert_eq!(fmi2Terminate(null), ERROR);
        let mut x = 0.0;
        let vr = 0u32;
        assert_eq!(fmi2GetReal(null, &vr, 1, &mut x), ERROR);
        fmi2FreeInstance(null);
        assert!(fmi2Instantiate(std::ptr::null(), 1, std::ptr::null(), std::ptr::null(), std::ptr::null(), 0, 0).is_null());
        let cb = callbacks();
        let guid = CString::new(ALL[0].guid()).unwrap();
        assert!(fmi2Instantiate(std::ptr::null(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        assert!(last_log().contains("instanceName"));
        let c = instantiate(ALL[0], &cb);
        assert_eq!(fmi2GetFMUstate(c, std::ptr::null_mut()), ERROR);
        assert_eq!(fmi2SetFMUstate(c, std::ptr::null_mut()), ERROR);
        let mut sz = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, std::ptr::null_mut(), &mut sz), ERROR);
        assert_eq!(fmi2DeSerializeFMUstate(c, std::ptr::null(), 10, std::ptr::null_mut()), ERROR);
        assert_eq!(fmi2CancelStep(c), ERROR);
        fmi2FreeInstance(c);
        assert_eq!(std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(), "default");
    }
}
