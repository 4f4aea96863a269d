//! Byte-driven call-sequence fuzzing of the C API, shared by the libFuzzer target
//! (`fuzz/fuzz_targets/capi_sequence.rs`, long runs) and the ordinary test `tests/capi_sequence.rs`
//! (short deterministic run on stable Rust: fixed seeds and the committed corpus).
//!
//! An input is decoded into a sequence of FMI calls with arguments: byte 0 picks the FMU from
//! `crane_fmu::models::ALL`, then each call is an opcode byte followed by the bytes its
//! arguments need (an exhausted input reads zeros). The calls cover wrong order, repeats,
//! calls after terminate and after free (stale handles), zero/negative/NaN/huge steps,
//! mismatched communication points, NULL arrays, huge `nvr`, unknown and wrong-type value
//! references, NaN/inf/out-of-range values, non-UTF-8 and NULL strings, and own, truncated,
//! corrupted and foreign serialized FMU states.
//!
//! Every answer is checked against an independent model of the FMI 2.0 co-simulation state
//! machine (section 4.2.4, table of allowed calls per state): a call the state machine forbids,
//! or one with an argument that is invalid on its face, must answer fmi2Error; no call may answer
//! fmi2Fatal (a caught panic) or a status outside the enum; every fmi2Error/fmi2Warning of a live
//! instance comes with a logged, readable message naming the function; fmi2Discard only comes
//! from fmi2DoStep (with a logged reason and `fmi2LastSuccessfulTime` inside the step) or from a
//! status query; an fmi2OK fmi2GetReal returns finite numbers, and after every fmi2OK step all
//! real variables are finite. After the sequence, a valid run on a new instance must give the
//! same result, to the bit, as on a fresh process.
#![allow(dead_code)]

use crane_fmu::fmi::capi::*;
use crane_fmu::fmi2Instantiate;
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind, OutOfRange, Var, Variability};
use crane_fmu::models::ALL;
use fmi::fmi2::binding as b;
use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::sync::{Mutex, OnceLock};

// ------------------------------------------------------------------ log capture

thread_local! {
    static LOG: RefCell<Vec<(log::Level, String)>> = const { RefCell::new(Vec::new()) };
}

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        LOG.with(|l| {
            let mut l = l.borrow_mut();
            if l.len() < 10_000 {
                l.push((r.level(), r.args().to_string()))
            }
        });
    }
    fn flush(&self) {}
}
static CAPTURE: Capture = Capture;

/// Route the messages of fmi-sys's C logger trampoline (which formats the FMU's "%s" message
/// and forwards it to the `log` facade: Error/Fatal → Error, Warning → Warn, Discard → Trace)
/// into a per-thread buffer.
pub fn install_logger() {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Trace);
}

fn log_len() -> usize {
    LOG.with(|l| l.borrow().len())
}
fn logged_since(n: usize) -> Vec<(log::Level, String)> {
    LOG.with(|l| l.borrow()[n.min(l.borrow().len())..].to_vec())
}
fn clear_log() {
    LOG.with(|l| l.borrow_mut().clear());
}

fn callbacks(with_logger: bool) -> b::fmi2CallbackFunctions {
    b::fmi2CallbackFunctions {
        logger: if with_logger { Some(b::logger::callback_logger_handler) } else { None },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

// ------------------------------------------------------------------ input decoding

/// Reads the fuzz input; once exhausted every read is 0 (which decodes to benign choices).
pub struct Bytes<'a> {
    d: &'a [u8],
    p: usize,
}
impl<'a> Bytes<'a> {
    pub fn new(d: &'a [u8]) -> Self {
        Bytes { d, p: 0 }
    }
    fn u8(&mut self) -> u8 {
        let x = self.d.get(self.p).copied().unwrap_or(0);
        self.p += 1;
        x
    }
    fn done(&self) -> bool {
        self.p >= self.d.len()
    }
    fn below(&mut self, n: usize) -> usize {
        if n <= 256 {
            self.u8() as usize % n
        } else {
            (self.u8() as usize | (self.u8() as usize) << 8) % n
        }
    }
    fn chance(&mut self, in256: u8) -> bool {
        self.u8() < in256
    }
    fn f64_raw(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }
}

const SPECIAL: [f64; 22] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MIN_POSITIVE,
    5e-324,
    1e-12,
    1e3,
    1e6,
    -1e6,
    1e9,
    f64::MAX,
    -2.0,
    1.5,
    1e17,
    1e-300,
];

/// A real value for `var`: mostly inside or near its range / start, sometimes special or raw.
fn real_value(r: &mut Bytes, var: Option<&Var>) -> f64 {
    let sel = r.u8();
    let start = match var.map(|v| v.start) {
        Some(crane_fmu::fmi::vars::Start::Real(x)) => x,
        _ => 1.0,
    };
    match sel {
        0..=39 => SPECIAL[r.below(SPECIAL.len())],
        40..=49 => r.f64_raw(),
        50..=149 => {
            // a factor around the start value
            const F: [f64; 12] = [1.0, 0.5, 2.0, 0.9, 1.1, 1e-3, 1e3, 0.0, -1.0, 10.0, 0.1, 1.01];
            let f = F[r.below(F.len())];
            if start == 0.0 {
                f * 0.1
            } else {
                start * f
            }
        }
        _ => {
            let v = var.copied();
            let lo = v.and_then(|v| v.min).unwrap_or(-2.0 * start.abs().max(1.0));
            let hi = v.and_then(|v| v.max).unwrap_or(2.0 * start.abs().max(1.0));
            let u = r.u8() as f64 / 255.0;
            lo + (hi - lo) * u * 1.2 - (hi - lo) * 0.1
        }
    }
}

// ------------------------------------------------------------------ state machine model

/// FMI 2.0 co-simulation states (without the asynchronous ones, which these FMUs never enter).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}
use S::*;

/// In which states a function may be called (FMI 2.0, section 4.2.4).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    Directional,
    SetInputDerivatives,
    GetOutputDerivatives,
    DoStep,
    CancelStep,
    Status,
}
fn allowed(f: F, s: S) -> bool {
    match f {
        F::SetDebugLogging | F::Reset | F::FmuState => true,
        F::SetupExperiment | F::EnterInit => s == Instantiated,
        F::ExitInit => s == Init,
        F::Terminate => matches!(s, StepComplete | StepFailed),
        F::Get | F::Directional => s != Instantiated,
        F::Set | F::SetInputDerivatives => matches!(s, Instantiated | Init | StepComplete),
        F::GetOutputDerivatives => matches!(s, StepComplete | StepFailed | Terminated | Error),
        F::DoStep => s == StepComplete,
        F::CancelStep => false, // only after fmi2Pending, never returned
        F::Status => matches!(s, StepComplete | StepFailed | Terminated),
    }
}

const OK: u32 = b::fmi2Status_fmi2OK;
const WARNING: u32 = b::fmi2Status_fmi2Warning;
const DISCARD: u32 = b::fmi2Status_fmi2Discard;
const ERROR: u32 = b::fmi2Status_fmi2Error;
const FATAL: u32 = b::fmi2Status_fmi2Fatal;

/// Can `v` be set in state `s` (causality/variability rules of FMI 2.0, section 2.2.7)?
fn settable(v: &Var, s: S) -> bool {
    match (v.causality, v.variability) {
        (_, Variability::Constant) => false,
        (Causality::Input, _) => true,
        (Causality::Parameter, Variability::Tunable) => true,
        (Causality::Parameter, _) => matches!(s, Instantiated | Init),
        _ => false,
    }
}

/// Expected answer to a real value: Err = must be refused, Ok(true) = saturated with a warning.
fn real_verdict(v: &Var, x: f64) -> Result<bool, ()> {
    if !x.is_finite() {
        return Err(());
    }
    let lo_bad = v.min.map(|lo| x < lo || (v.min_exclusive && x <= lo)).unwrap_or(false);
    let hi_bad = v.max.map(|hi| x > hi).unwrap_or(false);
    if !(lo_bad || hi_bad) {
        Ok(false)
    } else if v.out_of_range == OutOfRange::Saturate && v.causality == Causality::Input {
        Ok(true)
    } else {
        Err(())
    }
}

// ------------------------------------------------------------------ references

/// Serialized state of every FMU right after initialisation (foreign states for the others).
fn initial_states() -> &'static Vec<Vec<u8>> {
    static S: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    S.get_or_init(|| {
        ALL.iter()
            .map(|info| unsafe {
                let cb = callbacks(true);
                let c = instantiate(info, &cb);
                assert!(!c.is_null());
                assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!(fmi2EnterInitializationMode(c), OK);
                assert_eq!(fmi2ExitInitializationMode(c), OK);
                let mut st: b::fmi2FMUstate = std::ptr::null_mut();
                assert_eq!(fmi2GetFMUstate(c, &mut st), OK);
                let mut n = 0usize;
                assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut n), OK);
                let mut buf = vec![0u8; n];
                assert_eq!(fmi2SerializeFMUstate(c, st, buf.as_mut_ptr() as *mut c_char, n), OK);
                fmi2FreeInstance(c); // frees the state too
                buf
            })
            .collect()
    })
}

fn instantiate(info: &ModelInfo, cb: &b::fmi2CallbackFunctions) -> b::fmi2Component {
    let guid = CString::new(info.guid()).unwrap();
    unsafe { fmi2Instantiate(c"fuzz%s%n".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), cb, 0, 0) }
}

/// Steps of the valid run that must not depend on anything that happened before.
pub const VALID_STEPS: usize = 20;

/// A valid run on a new instance: all real outputs after `VALID_STEPS` steps of 1 ms with a
/// mid-range value on every input.
pub fn valid_run(info: &ModelInfo) -> Vec<u64> {
    let cb = callbacks(true);
    let c = instantiate(info, &cb);
    assert!(!c.is_null());
    let outs: Vec<u32> = info.variables.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real).map(|v| v.vr).collect();
    let mut y = vec![0.0; outs.len()];
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        for k in 0..VALID_STEPS {
            assert_eq!(fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), OK, "{}: valid step {}", info.model_name, k);
        }
        assert_eq!(fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()), OK);
        fmi2FreeInstance(c);
    }
    y.iter().map(|x| x.to_bits()).collect()
}

/// The valid-run result of each FMU in this process before any fuzzing, computed once.
fn fresh_results() -> &'static Mutex<Vec<Option<Vec<u64>>>> {
    static R: OnceLock<Mutex<Vec<Option<Vec<u64>>>>> = OnceLock::new();
    R.get_or_init(|| Mutex::new(vec![None; ALL.len()]))
}

/// Remember the fresh-process result of FMU `k` (call before fuzzing it).
pub fn record_fresh_result(k: usize) {
    let mut r = fresh_results().lock().unwrap();
    if r[k].is_none() {
        r[k] = Some(valid_run(ALL[k]));
    }
}

// ------------------------------------------------------------------ the run

#[derive(Default, Clone, Copy, Debug)]
pub struct Stats {
    pub sequences: usize,
    pub calls: usize,
    pub errors: usize,
    pub warnings: usize,
    pub discards: usize,
    pub steps_ok: usize,
}
impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.sequences += o.sequences;
        self.calls += o.calls;
        self.errors += o.errors;
        self.warnings += o.warnings;
        self.discards += o.discards;
        self.steps_ok += o.steps_ok;
    }
}

/// A live FMU state and what restoring it must give.
struct Saved {
    p: b::fmi2FMUstate,
    s: S,
    t: f64,
    stop: Option<f64>,
}

struct Run {
    k: usize,
    info: &'static ModelInfo,
    cb: b::fmi2CallbackFunctions,
    c: b::fmi2Component,
    /// None = no live instance.
    s: Option<S>,
    t: f64,
    stop: Option<f64>,
    stale: Vec<b::fmi2Component>,
    states: Vec<Saved>,
    freed_states: Vec<b::fmi2FMUstate>,
    blobs: Vec<(Vec<u8>, S, f64, Option<f64>)>,
    stats: Stats,
    trace: Vec<String>,
}

const MAX_CALLS: usize = 256;

impl Run {
    fn fail(&self, what: &str) -> ! {
        panic!("{}: {}\ncall trace (last 30):\n  {}", self.info.model_name, what, self.trace[self.trace.len().saturating_sub(30)..].join("\n  "));
    }

    /// Check one answer. `f` = function class, `name` = C name, `must_error` = an argument is
    /// invalid on its face, `live` = the call went to a live instance.
    fn check(&mut self, name: &str, f: F, status: u32, must_error: bool, live: bool, log0: usize) {
        self.stats.calls += 1;
        self.trace.push(format!("{} -> {} (state {:?}, t = {})", name, status, self.s, self.t));
        if status == FATAL {
            self.fail(&format!("{} answered fmi2Fatal", name));
        }
        if status > FATAL {
            self.fail(&format!("{} answered status {} outside fmi2Status", name, status));
        }
        let s = match (live, self.s) {
            (true, Some(s)) => s,
            _ => {
                if status != ERROR {
                    self.fail(&format!("{} on a null/freed instance answered {}", name, status));
                }
                self.stats.errors += 1;
                return;
            }
        };
        if !allowed(f, s) && status != ERROR {
            self.fail(&format!("{} in state {:?} is illegal but answered {}", name, s, status));
        }
        if must_error && status != ERROR {
            self.fail(&format!("{} with an invalid argument answered {}", name, status));
        }
        if status == DISCARD && !matches!(f, F::DoStep | F::Status) {
            self.fail(&format!("{} answered fmi2Discard", name));
        }
        let msgs = logged_since(log0);
        let want = match status {
            ERROR => Some(log::Level::Error),
            WARNING => Some(log::Level::Warn),
            DISCARD if f == F::DoStep => Some(log::Level::Trace),
            _ => None,
        };
        if let Some(level) = want {
            let m = msgs.iter().find(|(l, _)| *l == level);
            match m {
                None => self.fail(&format!("{} answered {} without a logged {} message", name, status, level)),
                Some((_, m)) => {
                    // The trampoline turns a message that is not UTF-8 into "NULL".
                    let readable = m.starts_with("fmi2") && m.len() > name.len() + 4 && m.len() < 4000 && m != "NULL" && !m.chars().any(|c| c.is_control() && c != '\n');
                    if !readable {
                        self.fail(&format!("{} logged an unreadable message {:?}", name, m));
                    }
                }
            }
        }
        match status {
            ERROR => self.stats.errors += 1,
            WARNING => self.stats.warnings += 1,
            DISCARD => self.stats.discards += 1,
            _ => {}
        }
        if status == ERROR {
            self.s = Some(Error);
        }
    }

    fn live(&self) -> bool {
        self.s.is_some()
    }

    /// Target of a call: the live instance, or (sometimes / when there is none) a stale or null one.
    fn target(&mut self, r: &mut Bytes) -> (b::fmi2Component, bool) {
        let x = r.u8();
        if self.live() && x >= 12 {
            (self.c, true)
        } else if !self.stale.is_empty() && x % 2 == 0 {
            (self.stale[x as usize % self.stale.len()], false)
        } else if self.live() && x % 4 == 1 {
            (self.c, true)
        } else {
            (std::ptr::null_mut(), false)
        }
    }

    /// A value reference: mostly of `kind` (and, for a set, mostly an input or parameter),
    /// sometimes of any kind, sometimes unknown.
    fn pick_vr(&self, r: &mut Bytes, kind: Kind, for_set: bool) -> (u32, Option<&'static Var>) {
        let vars = self.info.variables;
        let n = vars.len() as u32;
        match r.u8() {
            0..=15 => {
                let vr = match r.u8() % 4 {
                    0 => u32::MAX,
                    1 => n,
                    _ => n + r.u8() as u32,
                };
                (vr, None)
            }
            16..=31 => {
                let v = &vars[r.below(vars.len())];
                (v.vr, Some(v))
            }
            x => {
                let settable = |v: &Var| matches!(v.causality, Causality::Input | Causality::Parameter);
                let mut cands: Vec<&Var> = vars.iter().filter(|v| v.kind == kind && (!for_set || x < 64 || settable(v))).collect();
                if cands.is_empty() {
                    cands = vars.iter().filter(|v| v.kind == kind).collect();
                }
                if cands.is_empty() {
                    (n + 1, None)
                } else {
                    let v = cands[r.below(cands.len())];
                    (v.vr, Some(v))
                }
            }
        }
    }

    /// `n` for an array call and whether the arrays are passed as NULL.
    fn arity(r: &mut Bytes) -> (usize, usize, bool) {
        let n = match r.u8() {
            0..=9 => 0,
            10..=13 => 1usize << 40,
            14..=15 => usize::MAX,
            x => 1 + (x as usize % 4),
        };
        let null = r.chance(12);
        let real = n.min(4);
        (n, real, null)
    }

    /// Read every real variable after a step (or after fmi2Discard) and apply the value oracle.
    /// After a completed step the read must succeed (fmi2OK, or fmi2Warning for an output out of
    /// its range); after a discarded step it may also be refused (a non-finite value is).
    fn all_reals_finite(&mut self) {
        self.read_all_reals(false);
    }

    fn read_all_reals(&mut self, may_refuse: bool) {
        let vrs: Vec<u32> = self.info.variables.iter().filter(|v| v.kind == Kind::Real).map(|v| v.vr).collect();
        let mut y = vec![0.0; vrs.len()];
        let log0 = log_len();
        let st = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), y.as_mut_ptr()) };
        let ctx = if may_refuse { "after fmi2Discard" } else { "after an fmi2OK step" };
        if !(st == OK || st == WARNING || (may_refuse && st == ERROR)) {
            self.fail(&format!("fmi2GetReal of all reals {} answered {}", ctx, st));
        }
        self.check("fmi2GetReal", F::Get, st, false, true, log0);
        if st == OK {
            self.value_oracle(&vrs, &y, ctx);
        }
    }

    /// fmi2OK values are finite, and outputs lie inside their declared physical range.
    fn value_oracle(&self, vrs: &[u32], y: &[f64], ctx: &str) {
        for (&vr, &x) in vrs.iter().zip(y) {
            let Some(v) = self.info.variables.get(vr as usize) else { continue };
            if !x.is_finite() {
                self.fail(&format!("fmi2GetReal {} answered fmi2OK with {} = {}", ctx, v.name, x));
            }
            if v.causality == Causality::Output && !v.in_range(x) {
                self.fail(&format!("fmi2GetReal {} answered fmi2OK with {} = {} outside {}", ctx, v.name, x, v.range_text()));
            }
        }
    }

    fn free_instance(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
        self.stats.calls += 1;
        self.trace.push("fmi2FreeInstance".into());
        // fmi2FreeInstance frees the instance's FMU states too.
        for st in self.states.drain(..) {
            self.freed_states.push(st.p);
        }
        self.stale.push(self.c);
        self.c = std::ptr::null_mut();
        self.s = None;
    }

    fn after_step(&mut self, st: u32, t_before: f64, h: f64) {
        if self.s != Some(StepComplete) {
            return;
        }
        if st == OK || st == WARNING {
            self.t += h;
            self.stats.steps_ok += 1;
            self.all_reals_finite();
        } else if st == DISCARD {
            self.s = Some(StepFailed);
            let mut lst = f64::NAN;
            let s2 = unsafe { fmi2GetRealStatus(self.c, b::fmi2StatusKind_fmi2LastSuccessfulTime, &mut lst) };
            self.stats.calls += 1;
            if s2 != OK || !(lst >= t_before && lst <= t_before + h) {
                self.fail(&format!("after fmi2Discard, fmi2LastSuccessfulTime answered {} with {} (step {} + {})", s2, lst, t_before, h));
            }
            self.t = lst;
            // GetReal after Discard: never fmi2OK with a non-finite or out-of-range value
            self.read_all_reals(true);
        }
    }

    fn op(&mut self, r: &mut Bytes) {
        let log0 = log_len();
        // Opcodes 25..49: one legal step forward in the life cycle (a valid 1 ms step when
        // stepping), so that random inputs reach the deep states often.
        let mut op = r.u8() % 50;
        if op >= 25 {
            op = match self.s {
                None => 0,
                Some(Instantiated) => 3,
                Some(Init) => 4,
                Some(StepComplete) => 100,
                Some(_) => 9,
            };
        }
        if op == 100 {
            let st = unsafe { fmi2DoStep(self.c, self.t, 1e-3, 1) };
            let t0 = self.t;
            self.check("fmi2DoStep", F::DoStep, st, false, true, log0);
            self.after_step(st, t0, 1e-3);
            return;
        }
        let vars = self.info.variables;
        unsafe {
            match op {
                0 => {
                    // fmi2Instantiate, valid or with one wrong argument
                    if self.live() {
                        self.free_instance();
                    }
                    let variant = r.u8() % 16;
                    let guid = CString::new(self.info.guid()).unwrap();
                    let other = CString::new(format!("{} ", self.info.guid())).unwrap();
                    let nolog = callbacks(false);
                    let bad_utf8 = [b'{', 0xff, 0xfe, b'}', 0];
                    let (name, ty, g, cb): (*const c_char, u32, *const c_char, *const b::fmi2CallbackFunctions) = match variant {
                        0 => (c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, c"{00000000-0000-0000-0000-000000000000}".as_ptr(), &self.cb),
                        1 => (c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, other.as_ptr(), &self.cb),
                        2 => (c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, std::ptr::null(), &self.cb),
                        3 => (c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, bad_utf8.as_ptr() as *const c_char, &self.cb),
                        4 => (std::ptr::null(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), &self.cb),
                        5 => (c"".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), &self.cb),
                        6 => (c"x".as_ptr(), b::fmi2Type_fmi2ModelExchange, guid.as_ptr(), &self.cb),
                        7 => (c"x".as_ptr(), 7, guid.as_ptr(), &self.cb),
                        8 => (c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null()),
                        9 => (c"x".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), &nolog),
                        10 => (bad_utf8.as_ptr() as *const c_char, b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), &self.cb),
                        _ => (c"fuzz%s%n".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), &self.cb),
                    };
                    let c = fmi2Instantiate(name, ty, g, std::ptr::null(), cb, r.u8() as i32 % 2, r.u8() as i32 % 2);
                    self.stats.calls += 1;
                    self.trace.push(format!("fmi2Instantiate variant {} -> {:?}", variant, c));
                    let valid = variant >= 10;
                    if valid != !c.is_null() {
                        self.fail(&format!("fmi2Instantiate variant {} gave {:?}", variant, c));
                    }
                    if !valid && !matches!(variant, 8 | 9) {
                        // refused with a logged reason (there is a logger to log to)
                        let msgs = logged_since(log0);
                        if !msgs.iter().any(|(l, m)| *l == log::Level::Error && m.starts_with("fmi2Instantiate: ")) {
                            self.fail(&format!("fmi2Instantiate variant {} refused without a message", variant));
                        }
                    }
                    if !c.is_null() {
                        self.stale.retain(|&x| x != c); // the allocator may reuse an address
                        self.c = c;
                        self.s = Some(Instantiated);
                        self.t = 0.0;
                        self.stop = None;
                        // logging_on may be on: logAll then traces calls (Info level), harmless.
                    }
                }
                1 => {
                    let (c, live) = self.target(r);
                    if live {
                        self.free_instance();
                    } else {
                        fmi2FreeInstance(c); // stale or null: must be ignored
                        self.stats.calls += 1;
                    }
                }
                2 => {
                    let (c, live) = self.target(r);
                    let tol_def = r.u8() % 2;
                    let tol = if r.chance(200) { 1e-6 } else { real_value(r, None) };
                    let start = if r.chance(200) { 0.0 } else { real_value(r, None) };
                    let stop_def = r.u8() % 2;
                    let stop = if r.chance(128) { start + 1.0 + r.u8() as f64 } else { real_value(r, None) };
                    let st = fmi2SetupExperiment(c, tol_def as i32, tol, start, stop_def as i32, stop);
                    let bad = !start.is_finite() || (stop_def == 1 && !(stop.is_finite() && stop >= start)) || (tol_def == 1 && !(tol.is_finite() && tol > 0.0));
                    self.check("fmi2SetupExperiment", F::SetupExperiment, st, bad, live, log0);
                    if st == OK && live {
                        self.t = start;
                        self.stop = if stop_def == 1 { Some(stop) } else { None };
                    }
                }
                3 => {
                    let (c, live) = self.target(r);
                    let st = fmi2EnterInitializationMode(c);
                    self.check("fmi2EnterInitializationMode", F::EnterInit, st, false, live, log0);
                    if st == OK && live {
                        self.s = Some(Init);
                    }
                }
                4 => {
                    let (c, live) = self.target(r);
                    let st = fmi2ExitInitializationMode(c);
                    self.check("fmi2ExitInitializationMode", F::ExitInit, st, false, live, log0);
                    // fmi2Warning: an initial output is outside its physical range
                    if (st == OK || st == WARNING) && live {
                        self.s = Some(StepComplete);
                        self.all_reals_finite();
                    }
                }
                5..=7 => {
                    let (c, live) = self.target(r);
                    const H: [f64; 18] = [1e-3, 1e-3, 1e-3, 1e-3, 2e-3, 5e-3, 1e-4, 1e-2, 0.0, -1e-3, f64::NAN, f64::INFINITY, 1e-9, 0.05, -0.0, f64::NEG_INFINITY, 1e-300, 5e-324];
                    let h = if r.chance(4) { real_value(r, None).min(0.2) } else { H[r.below(H.len())] };
                    let tc = match r.u8() % 16 {
                        0 => self.t + 0.5,
                        1 => self.t - 1e-3,
                        2 => f64::NAN,
                        3 => self.t + 1e-15,
                        4 => f64::INFINITY,
                        _ => self.t,
                    };
                    let t_before = self.t;
                    let mismatch = !tc.is_finite() || (tc - self.t).abs() > 1e-6 * self.t.abs().max(1.0);
                    let past_stop = self.stop.map(|s| self.t + h > s + 1e-6 * s.abs().max(1.0)).unwrap_or(false);
                    // a step below the time resolution at t (t + h == t) must be refused
                    let no_advance = h.is_finite() && h > 0.0 && self.t + h == self.t;
                    let bad = !(h.is_finite() && h > 0.0) || mismatch || past_stop || no_advance;
                    let st = fmi2DoStep(c, tc, h, r.u8() as i32 % 2);
                    self.check("fmi2DoStep", F::DoStep, st, bad, live, log0);
                    if live {
                        self.after_step(st, t_before, h);
                    }
                }
                8 => {
                    let (c, live) = self.target(r);
                    let st = fmi2Terminate(c);
                    self.check("fmi2Terminate", F::Terminate, st, false, live, log0);
                    if st == OK && live {
                        self.s = Some(Terminated);
                    }
                }
                9 => {
                    let (c, live) = self.target(r);
                    let st = fmi2Reset(c);
                    self.check("fmi2Reset", F::Reset, st, false, live, log0);
                    if st == OK && live {
                        self.s = Some(Instantiated);
                        self.t = 0.0;
                        self.stop = None;
                    }
                }
                10 | 11 => {
                    let (c, live) = self.target(r);
                    let (n, m, null) = Self::arity(r);
                    let mut vrs = Vec::new();
                    let mut vals = Vec::new();
                    let mut bad = n > 10_000 || null && n > 0;
                    let mut warn = false;
                    for _ in 0..m {
                        let (vr, v) = self.pick_vr(r, Kind::Real, true);
                        let x = real_value(r, v);
                        match v {
                            Some(v) if v.kind == Kind::Real => {
                                if !self.s.map(|s| settable(v, s)).unwrap_or(false) {
                                    bad = true;
                                }
                                match real_verdict(v, x) {
                                    Err(()) => bad = true,
                                    Ok(w) => warn |= w,
                                }
                            }
                            _ => bad = true,
                        }
                        vrs.push(vr);
                        vals.push(x);
                    }
                    let which = r.u8();
                    let pv = if null && which % 2 == 0 { std::ptr::null() } else { vrs.as_ptr() };
                    let px = if null && which % 2 == 1 { std::ptr::null() } else { vals.as_ptr() };
                    if n > m && !(null && n > 0) && n <= 10_000 {
                        // never hand the FMU a length longer than the arrays
                        return;
                    }
                    let st = fmi2SetReal(c, pv, n, px);
                    self.check("fmi2SetReal", F::Set, st, bad, live, log0);
                    let s_ok = live && self.s.map(|s| s != Error).unwrap_or(false);
                    if s_ok && !bad && st != (if warn { WARNING } else { OK }) && st != ERROR {
                        self.fail(&format!("fmi2SetReal answered {} (saturation expected: {})", st, warn));
                    }
                }
                12 => {
                    let (c, live) = self.target(r);
                    let (n, m, null) = Self::arity(r);
                    let mut vrs = Vec::new();
                    let mut bad = n > 10_000 || null && n > 0;
                    for _ in 0..m {
                        let (vr, v) = self.pick_vr(r, Kind::Real, false);
                        if v.map(|v| v.kind != Kind::Real).unwrap_or(true) {
                            bad = true;
                        }
                        vrs.push(vr);
                    }
                    if n > m && !(null && n > 0) && n <= 10_000 {
                        return;
                    }
                    let mut out = vec![0.0; m];
                    let which = r.u8();
                    let pv = if null && which % 2 == 0 { std::ptr::null() } else { vrs.as_ptr() };
                    let po = if null && which % 2 == 1 { std::ptr::null_mut() } else { out.as_mut_ptr() };
                    let st = fmi2GetReal(c, pv, n, po);
                    self.check("fmi2GetReal", F::Get, st, bad, live, log0);
                    if st == OK {
                        self.value_oracle(&vrs, &out, "");
                    }
                }
                13 | 14 | 15 => {
                    let (c, live) = self.target(r);
                    let kind = [Kind::Integer, Kind::Boolean, Kind::String][op as usize - 13];
                    let set = r.u8() % 2 == 0;
                    let (n, m, null) = Self::arity(r);
                    let mut vrs = Vec::new();
                    let mut bad = n > 10_000 || null && n > 0;
                    let bad_utf8 = [0xc3u8, 0x28, 0xff, 0];
                    let mut strs: Vec<*const c_char> = Vec::new();
                    let mut ints: Vec<i32> = Vec::new();
                    for _ in 0..m {
                        let (vr, v) = self.pick_vr(r, kind, set);
                        match v {
                            Some(v) if v.kind == kind => {
                                if set && !self.s.map(|s| settable(v, s)).unwrap_or(false) {
                                    bad = true;
                                }
                            }
                            _ => bad = true,
                        }
                        vrs.push(vr);
                        let x = r.u8();
                        ints.push(match x % 4 {
                            0 => i32::MIN,
                            1 => x as i32 - 128,
                            2 => 2,
                            _ => x as i32 % 8,
                        });
                        strs.push(match x % 3 {
                            0 => bad_utf8.as_ptr() as *const c_char,
                            1 => std::ptr::null(),
                            _ => c"ok".as_ptr(),
                        });
                        if set && kind == Kind::String && x % 3 != 2 {
                            bad = true;
                        }
                        if set && kind == Kind::Integer {
                            if let Some(v) = v.filter(|v| v.kind == kind) {
                                if real_verdict(v, ints[ints.len() - 1] as f64).is_err() {
                                    bad = true;
                                }
                            }
                        }
                    }
                    if n > m && !(null && n > 0) && n <= 10_000 {
                        return;
                    }
                    let pv = if null { std::ptr::null() } else { vrs.as_ptr() };
                    let mut outi = vec![0i32; m];
                    let mut outs: Vec<*const c_char> = vec![std::ptr::null(); m];
                    let (name, st) = match (kind, set) {
                        (Kind::Integer, true) => ("fmi2SetInteger", fmi2SetInteger(c, pv, n, ints.as_ptr())),
                        (Kind::Integer, false) => ("fmi2GetInteger", fmi2GetInteger(c, pv, n, outi.as_mut_ptr())),
                        (Kind::Boolean, true) => ("fmi2SetBoolean", fmi2SetBoolean(c, pv, n, ints.as_ptr())),
                        (Kind::Boolean, false) => ("fmi2GetBoolean", fmi2GetBoolean(c, pv, n, outi.as_mut_ptr())),
                        (_, true) => ("fmi2SetString", fmi2SetString(c, pv, n, strs.as_ptr())),
                        (_, false) => ("fmi2GetString", fmi2GetString(c, pv, n, outs.as_mut_ptr())),
                    };
                    self.check(name, if set { F::Set } else { F::Get }, st, bad, live, log0);
                    if st == OK && !set && kind == Kind::String {
                        for p in outs {
                            if p.is_null() || std::ffi::CStr::from_ptr(p).to_str().is_err() {
                                self.fail("fmi2GetString answered fmi2OK with a null or non-UTF-8 string");
                            }
                        }
                    }
                }
                16 => {
                    let (c, live) = self.target(r);
                    let into_existing = !self.states.is_empty() && r.u8() % 3 == 0;
                    let null = r.chance(10);
                    let mut p: b::fmi2FMUstate = if into_existing { self.states[self.states.len() - 1].p } else { std::ptr::null_mut() };
                    let st = fmi2GetFMUstate(c, if null { std::ptr::null_mut() } else { &mut p });
                    self.check("fmi2GetFMUstate", F::FmuState, st, null, live, log0);
                    if st == OK && live {
                        self.freed_states.retain(|&x| x != p);
                        let s = self.s.unwrap_or(Error);
                        // the state is that before the call (a successful call changes nothing)
                        let rec = Saved { p, s: if s == Error { Error } else { s }, t: self.t, stop: self.stop };
                        if into_existing {
                            let n = self.states.len();
                            self.states[n - 1] = rec;
                        } else {
                            self.states.push(rec);
                        }
                    }
                }
                17 => {
                    let (c, live) = self.target(r);
                    let x = r.u8();
                    let (p, rec) = if !self.states.is_empty() && x >= 64 {
                        let k = x as usize % self.states.len();
                        (self.states[k].p, Some((self.states[k].s, self.states[k].t, self.states[k].stop)))
                    } else if !self.freed_states.is_empty() && x % 2 == 0 {
                        (self.freed_states[x as usize % self.freed_states.len()], None)
                    } else {
                        (std::ptr::null_mut(), None)
                    };
                    let st = fmi2SetFMUstate(c, p);
                    self.check("fmi2SetFMUstate", F::FmuState, st, rec.is_none(), live, log0);
                    if st == OK && live {
                        let (s, t, stop) = rec.unwrap();
                        self.s = Some(s);
                        self.t = t;
                        self.stop = stop;
                    }
                }
                18 => {
                    let (c, live) = self.target(r);
                    let x = r.u8();
                    let st;
                    let mut bad = false;
                    if !self.states.is_empty() && x >= 64 {
                        let k = x as usize % self.states.len();
                        let mut p = self.states[k].p;
                        st = fmi2FreeFMUstate(c, &mut p);
                        if st == OK && live {
                            let rec = self.states.remove(k);
                            self.freed_states.push(rec.p);
                            if !p.is_null() {
                                self.fail("fmi2FreeFMUstate did not set the pointer to NULL");
                            }
                        }
                    } else if !self.freed_states.is_empty() && x % 2 == 0 {
                        let mut p = self.freed_states[x as usize % self.freed_states.len()];
                        st = fmi2FreeFMUstate(c, &mut p);
                        bad = true;
                    } else if x % 2 == 1 {
                        st = fmi2FreeFMUstate(c, std::ptr::null_mut());
                        bad = true;
                    } else {
                        let mut p: b::fmi2FMUstate = std::ptr::null_mut();
                        st = fmi2FreeFMUstate(c, &mut p); // freeing NULL is a no-op
                    }
                    self.check("fmi2FreeFMUstate", F::FmuState, st, bad, live, log0);
                }
                19 => {
                    let (c, live) = self.target(r);
                    if self.states.is_empty() {
                        let mut n = 0usize;
                        let st = fmi2SerializedFMUstateSize(c, std::ptr::null_mut(), &mut n);
                        self.check("fmi2SerializedFMUstateSize", F::FmuState, st, true, live, log0);
                        return;
                    }
                    let k = r.below(self.states.len());
                    let (p, s, t, stop) = (self.states[k].p, self.states[k].s, self.states[k].t, self.states[k].stop);
                    let mut n = 0usize;
                    let null_size = r.chance(10);
                    let st = fmi2SerializedFMUstateSize(c, p, if null_size { std::ptr::null_mut() } else { &mut n });
                    self.check("fmi2SerializedFMUstateSize", F::FmuState, st, null_size, live, log0);
                    if st != OK {
                        return;
                    }
                    let log1 = log_len();
                    let short = r.chance(30);
                    let size = if short { n.saturating_sub(1 + r.u8() as usize) } else { n };
                    let mut buf = vec![0u8; n];
                    let null_buf = r.chance(10);
                    let st = fmi2SerializeFMUstate(c, p, if null_buf { std::ptr::null_mut() } else { buf.as_mut_ptr() as *mut c_char }, size);
                    self.check("fmi2SerializeFMUstate", F::FmuState, st, short || null_buf, live, log1);
                    if st == OK {
                        self.blobs.push((buf, s, t, stop));
                    }
                }
                20 => {
                    let (c, live) = self.target(r);
                    let x = r.u8();
                    let mut data: Vec<u8>;
                    let mut rec = None;
                    match x % 10 {
                        7 | 8 if !self.blobs.is_empty() => {
                            // edited and re-checksummed: a field set to a value that a set would
                            // refuse; the restore checks must refuse it as well
                            let k = r.below(self.blobs.len());
                            data = self.blobs[k].0.clone();
                            edit_state(&mut data, self.info, r);
                        }
                        0..=2 if !self.blobs.is_empty() => {
                            let k = r.below(self.blobs.len());
                            data = self.blobs[k].0.clone();
                            rec = Some((self.blobs[k].1, self.blobs[k].2, self.blobs[k].3));
                        }
                        3 if !self.blobs.is_empty() => {
                            let k = r.below(self.blobs.len());
                            data = self.blobs[k].0.clone();
                            let cut = 1 + r.below(data.len().max(1));
                            data.truncate(data.len() - cut.min(data.len()));
                        }
                        4 if !self.blobs.is_empty() => {
                            let k = r.below(self.blobs.len());
                            data = self.blobs[k].0.clone();
                            let i = r.below(data.len());
                            data[i] ^= 1 << (r.u8() % 8);
                        }
                        5 => {
                            let k = (self.k + 1 + r.below(ALL.len() - 1)) % ALL.len();
                            data = initial_states()[k].clone();
                        }
                        6 => {
                            data = (0..r.u8()).map(|_| r.u8()).collect();
                            if r.u8() % 2 == 0 && data.len() >= 8 {
                                data[..8].copy_from_slice(b"CRANEST1");
                            }
                        }
                        _ => data = Vec::new(),
                    }
                    let null_data = r.chance(10);
                    let mut p: b::fmi2FMUstate = std::ptr::null_mut();
                    let st = fmi2DeSerializeFMUstate(c, if null_data { std::ptr::null() } else { data.as_ptr() as *const c_char }, data.len(), &mut p);
                    self.check("fmi2DeSerializeFMUstate", F::FmuState, st, rec.is_none() || null_data, live, log0);
                    if st == OK && live {
                        self.freed_states.retain(|&x| x != p);
                        let (s, t, stop) = rec.unwrap();
                        self.states.push(Saved { p, s, t, stop });
                    }
                }
                21 => {
                    let (c, live) = self.target(r);
                    let bad_utf8 = [0xffu8, 0];
                    let all: [*const c_char; 5] = [c"logAll".as_ptr(), c"logEvents".as_ptr(), c"nonsense".as_ptr(), bad_utf8.as_ptr() as *const c_char, std::ptr::null()];
                    let n = r.u8() as usize % 3;
                    let cats: Vec<*const c_char> = (0..n).map(|_| all[r.below(5)]).collect();
                    // a null or non-UTF-8 category is an invalid argument; an unknown one is
                    // ignored with a warning and the instance stays usable
                    let bad = cats.iter().any(|&p| p == all[3] || p == all[4]);
                    let unknown = cats.iter().any(|&p| p == all[2]);
                    let st = fmi2SetDebugLogging(c, r.u8() as i32 % 2, n, cats.as_ptr());
                    self.check("fmi2SetDebugLogging", F::SetDebugLogging, st, bad, live, log0);
                    if live && !bad && self.s.map(|s| s != Error).unwrap_or(false) && st != (if unknown { WARNING } else { OK }) {
                        self.fail(&format!("fmi2SetDebugLogging answered {} (unknown category: {})", st, unknown));
                    }
                }
                22 => {
                    let (c, live) = self.target(r);
                    let kind = r.u8() as u32 % 5; // 0..2 valid fmi2StatusKind, 3..4 beyond
                    let null = r.chance(12);
                    let mut st_v: b::fmi2Status = 0;
                    let mut x = 0.0;
                    let mut i = 0;
                    let mut bo = 0;
                    let mut s: b::fmi2String = std::ptr::null();
                    let which = r.u8() % 5;
                    let (name, st) = match which {
                        0 => ("fmi2GetStatus", fmi2GetStatus(c, kind, if null { std::ptr::null_mut() } else { &mut st_v })),
                        1 => ("fmi2GetRealStatus", fmi2GetRealStatus(c, kind, if null { std::ptr::null_mut() } else { &mut x })),
                        2 => ("fmi2GetIntegerStatus", fmi2GetIntegerStatus(c, kind, if null { std::ptr::null_mut() } else { &mut i })),
                        3 => ("fmi2GetBooleanStatus", fmi2GetBooleanStatus(c, kind, if null { std::ptr::null_mut() } else { &mut bo })),
                        _ => ("fmi2GetStringStatus", fmi2GetStringStatus(c, kind, if null { std::ptr::null_mut() } else { &mut s })),
                    };
                    self.check(name, F::Status, st, null, live, log0);
                    if st == OK && which == 1 && !x.is_finite() {
                        self.fail("fmi2GetRealStatus answered fmi2OK with a non-finite time");
                    }
                }
                23 => {
                    let (c, live) = self.target(r);
                    let which = r.u8() % 3;
                    let (n, m, null) = Self::arity(r);
                    if n > m && !(null && n > 0) && n <= 10_000 {
                        return;
                    }
                    let mut vrs = Vec::new();
                    let mut vals = Vec::new();
                    let mut orders = Vec::new();
                    for _ in 0..m {
                        vrs.push(self.pick_vr(r, Kind::Real, which == 1).0);
                        vals.push(real_value(r, None));
                        orders.push([1, 1, 1, 0, 2, -1, i32::MAX][r.below(7)]);
                    }
                    let mut out = vec![0.0; m];
                    let pv = if null { std::ptr::null() } else { vrs.as_ptr() };
                    let caps = self.info.capabilities;
                    let huge = n > 10_000 || null && n > 0;
                    let (name, f, st, bad) = match which {
                        0 => {
                            let st = fmi2GetDirectionalDerivative(c, pv, n, vrs.as_ptr(), n.min(m), vals.as_ptr(), out.as_mut_ptr());
                            ("fmi2GetDirectionalDerivative", F::Directional, st, huge || !caps.provides_directional_derivative)
                        }
                        1 => {
                            let st = fmi2SetRealInputDerivatives(c, pv, n, orders.as_ptr(), vals.as_ptr());
                            ("fmi2SetRealInputDerivatives", F::SetInputDerivatives, st, huge || !caps.can_interpolate_inputs)
                        }
                        _ => {
                            let st = fmi2GetRealOutputDerivatives(c, pv, n, orders.as_ptr(), out.as_mut_ptr());
                            ("fmi2GetRealOutputDerivatives", F::GetOutputDerivatives, st, huge || (caps.max_output_derivative_order == 0 && n > 0))
                        }
                    };
                    self.check(name, f, st, bad, live, log0);
                    if st == OK && which != 1 {
                        if let Some(x) = out.iter().find(|x| !x.is_finite()) {
                            self.fail(&format!("{} answered fmi2OK with {}", name, x));
                        }
                    }
                }
                _ => {
                    let (c, live) = self.target(r);
                    let st = fmi2CancelStep(c);
                    self.check("fmi2CancelStep", F::CancelStep, st, true, live, log0);
                    let v = std::ffi::CStr::from_ptr(fmi2GetVersion()).to_bytes();
                    let p = std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()).to_bytes();
                    if v != b"2.0" || p != b"default" {
                        self.fail("fmi2GetVersion/fmi2GetTypesPlatform");
                    }
                    let _ = vars;
                }
            }
        }
    }
}

/// Edit one field of a serialized state to a value that must be refused, and recompute the
/// checksum (what a forger or a buggy tool does): a real parameter/input outside its range or
/// NaN, an integer parameter outside its range, a non-finite or absurd time, or the Fatal mode.
/// The layout is that of `Instance::serialize`.
fn edit_state(data: &mut Vec<u8>, info: &ModelInfo, r: &mut Bytes) {
    let rd = |d: &[u8], p: usize| u32::from_le_bytes(d[p..p + 4].try_into().unwrap()) as usize;
    let mode = 12 + rd(data, 8);
    let time = mode + 2;
    let n = rd(data, time + 33);
    let reals = time + 37;
    let ints = reals + 8 * n;
    let settable: Vec<&Var> = info.variables.iter().filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input) && (v.kind == Kind::Real || (v.kind == Kind::Integer && v.max.is_some()))).collect();
    match r.u8() % 8 {
        0 => data[mode] = 6, // Fatal
        1 if r.u8() % 2 == 0 => {
            let x = [f64::NAN, -1e300, 1e300, f64::INFINITY][r.below(4)];
            data[time..time + 8].copy_from_slice(&x.to_le_bytes()); // current time
        }
        1 => {
            let x = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][r.below(3)];
            data[time + 16..time + 24].copy_from_slice(&x.to_le_bytes()); // start time
        }
        _ if !settable.is_empty() => {
            let v = settable[r.below(settable.len())];
            if v.kind == Kind::Integer {
                let x = v.max.unwrap() as i32 + 1 + r.u8() as i32;
                let p = ints + 4 * v.vr as usize;
                data[p..p + 4].copy_from_slice(&x.to_le_bytes());
            } else {
                let x = match (r.u8() % 4, v.min, v.max) {
                    (0, _, _) => f64::NAN,
                    (1, Some(lo), _) => if lo > 0.0 { -1e4 } else { lo - 1.0 - lo.abs() },
                    (2, _, Some(hi)) => hi + 1.0 + hi.abs(),
                    _ => f64::NEG_INFINITY,
                };
                let p = reals + 8 * v.vr as usize;
                data[p..p + 8].copy_from_slice(&x.to_le_bytes());
            }
        }
        _ => data[mode] = 6,
    }
    let body = data.len() - 16;
    let mut h = crane_fmu::fmi::model::Fnv128::new();
    h.write(&data[..body]);
    data.truncate(body);
    data.extend_from_slice(&h.finish().to_le_bytes());
}

/// Run one fuzz input. Panics (with the call trace) when a check fails.
pub fn run_input(data: &[u8]) -> Stats {
    install_logger();
    let _ = initial_states();
    clear_log();
    let mut r = Bytes::new(data);
    let k = r.u8() as usize % ALL.len();
    let info = ALL[k];
    record_fresh_result(k);
    let mut run = Run {
        k,
        info,
        cb: callbacks(true),
        c: std::ptr::null_mut(),
        s: None,
        t: 0.0,
        stop: None,
        stale: Vec::new(),
        states: Vec::new(),
        freed_states: Vec::new(),
        blobs: Vec::new(),
        stats: Stats { sequences: 1, ..Stats::default() },
        trace: Vec::new(),
    };
    // Most sequences start from a live instance; byte 1 = 0 starts without one.
    if r.u8() != 0 {
        run.c = instantiate(info, &run.cb);
        run.stats.calls += 1;
        assert!(!run.c.is_null());
        run.s = Some(Instantiated);
    }
    let mut n = 0;
    while !r.done() && n < MAX_CALLS {
        run.op(&mut r);
        n += 1;
        if LOG.with(|l| l.borrow().len()) > 5000 {
            clear_log();
        }
    }
    if run.live() {
        // leave some states for fmi2FreeInstance to free
        if let Some(mut st) = run.states.pop() {
            unsafe { fmi2FreeFMUstate(run.c, &mut st.p) };
        }
        run.free_instance();
    }
    if std::env::var_os("CRANE_FUZZ_TRACE").is_some() {
        eprintln!("{}:\n  {}", info.model_name, run.trace.join("\n  "));
    }
    // A valid run on a new instance gives the fresh-process result.
    let now = valid_run(info);
    let fresh = fresh_results().lock().unwrap()[k].clone().unwrap();
    if now != fresh {
        run.fail("a valid run after the sequence differs from the fresh-process run");
    }
    run.stats.calls += VALID_STEPS + 5;
    clear_log();
    run.stats
}

/// Deterministic pseudo-random inputs for FMU `k` (xorshift64*), for the stable test.
pub fn seeded_input(k: usize, seed: u64, len: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut v = Vec::with_capacity(len);
    v.push(k as u8);
    v.push(1 + (seed % 200) as u8);
    while v.len() < len {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        let y = x.wrapping_mul(0x2545_F491_4F6C_DD1D);
        v.extend_from_slice(&y.to_le_bytes());
    }
    v.truncate(len);
    v
}

/// A valid life cycle for FMU `k` as fuzz input (corpus seed): instantiate, setup, init, steps,
/// get, state save/restore, terminate, reset, steps again.
pub fn valid_sequence_input(k: usize) -> Vec<u8> {
    let mut v = vec![k as u8, 1];
    let live = 200u8; // target byte: the live instance
    for round in 0..2 {
        v.extend_from_slice(&[2, live, 0, 0, 0, 0, 0, 0]); // setup: no tolerance, start 0, no stop
        v.extend_from_slice(&[3, live, 4, live]);
        for _ in 0..10 {
            v.extend_from_slice(&[5, live, 255, 0, 5, 0]); // step of 1 ms at the right time
        }
        if round == 0 {
            v.extend_from_slice(&[16, live, 200]); // get state
        } else {
            v.extend_from_slice(&[16, live, 1, 200]); // get state into the existing one
        }
        v.extend_from_slice(&[19, live, 0, 200, 200, 200]); // serialize it
        v.extend_from_slice(&[12, live, 17, 200, 40, 1, 40, 2, 1]); // get 2 reals
        v.extend_from_slice(&[8, live, 9, live]); // terminate, reset
    }
    v.extend_from_slice(&[20, live, 0, 0, 200, 17, live, 200]); // deserialize, set state
    v
}
