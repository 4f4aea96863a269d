//! One FMU instance: the FMI 2.0 co-simulation state machine, value access with range checks,
//! logging, and FMU-state save/restore. Safe Rust; the C API in `capi.rs` is a thin wrapper.
//!
//! Modelled on the Reference FMUs (`fmi2Functions.c`): every function has a mask of the states
//! in which it may be called; a call outside it is answered `fmi2Error` with "illegal call
//! sequence". Any `fmi2Error` moves the instance to the *error* state, from which only
//! diagnostics (get), `fmi2SetFMUstate`, `fmi2Reset` and `fmi2FreeInstance` lead on
//! (FMI 2.0, section 4.2.4). A rejected call changes no value ("nothing lost").

use super::model::{Fnv128, ModelInfo, Model, StepOutcome, Values};
use super::vars::{fmt_num, Causality, Kind, Var, Variability};
use std::ffi::CString;

/// FMI status codes (same numbers as `fmi2Status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// States of the FMI 2.0 co-simulation state machine (without the asynchronous ones).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Mode {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    StepFailed = 3,
    Terminated = 4,
    Error = 5,
    Fatal = 6,
}

impl Mode {
    fn bit(self) -> u8 {
        1 << (self as u8)
    }
    fn from_u8(x: u8) -> Option<Mode> {
        Some(match x {
            0 => Mode::Instantiated,
            1 => Mode::InitializationMode,
            2 => Mode::StepComplete,
            3 => Mode::StepFailed,
            4 => Mode::Terminated,
            5 => Mode::Error,
            6 => Mode::Fatal,
            _ => return None,
        })
    }
}

/// Masks of the states each function may be called in (FMI 2.0 CS state machine).
pub mod mask {
    const I: u8 = 1 << 0; // instantiated
    const N: u8 = 1 << 1; // initialization mode
    const C: u8 = 1 << 2; // step complete
    const F: u8 = 1 << 3; // step failed
    const T: u8 = 1 << 4; // terminated
    const E: u8 = 1 << 5; // error
    pub const SET_DEBUG_LOGGING: u8 = I | N | C | F | T | E;
    pub const SETUP_EXPERIMENT: u8 = I;
    pub const ENTER_INIT: u8 = I;
    pub const EXIT_INIT: u8 = N;
    pub const TERMINATE: u8 = C | F;
    pub const RESET: u8 = I | N | C | F | T | E;
    pub const GET: u8 = N | C | F | T | E;
    pub const SET: u8 = I | N | C;
    pub const FMU_STATE: u8 = I | N | C | F | T | E;
    pub const DIRECTIONAL: u8 = N | C | F | T | E;
    pub const SET_INPUT_DERIVATIVES: u8 = I | N | C;
    pub const GET_OUTPUT_DERIVATIVES: u8 = C | F | T | E;
    pub const DO_STEP: u8 = C;
    pub const CANCEL_STEP: u8 = 0; // only after fmi2Pending, which these FMUs never return
    pub const GET_STATUS: u8 = C | F | T;
}

/// Log categories declared in every `modelDescription.xml` (the XML states the model's own
/// description of its discrete events, `Domain::events`, for `logEvents`).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Discrete events of the model"),
    ("logStatusWarning", "Calls answered fmi2Warning"),
    ("logStatusDiscard", "Calls answered fmi2Discard"),
    ("logStatusError", "Calls answered fmi2Error"),
    ("logStatusFatal", "Calls answered fmi2Fatal"),
    ("logAll", "Everything, including every FMI call"),
];
const CAT_EVENTS: usize = 0;
const CAT_ALL: usize = 5;

/// Where log messages go: the host's C callback or, for Rust tests, a closure.
pub enum Logger {
    C(Box<dyn Fn(Status, &str, &str) + Send>),
    Rust(Box<dyn Fn(Status, &str, &str) + Send>),
}

impl Logger {
    fn call(&self, status: Status, category: &str, message: &str) {
        match self {
            Logger::C(f) | Logger::Rust(f) => f(status, category, message),
        }
    }
}

/// Header of a serialized state (format 1; "CRANE" from the crate name, kept so states saved by
/// earlier builds still load).
const STATE_MAGIC: &[u8; 8] = b"CRANEST1";

/// A saved FMU state: the self-contained serialized bytes (no pointers).
pub struct SavedState {
    pub bytes: Vec<u8>,
}

pub struct Instance {
    pub info: &'static ModelInfo,
    pub name: String,
    guid: String,
    logger: Logger,
    /// Debug categories switched on by `fmi2SetDebugLogging` (status categories are always on).
    debug: [bool; 6],
    mode: Mode,
    values: Values,
    model: Option<Box<dyn Model>>,
    /// Initial outputs must be recomputed (a parameter or input changed during initialisation).
    init_dirty: bool,
    /// An input changed after a step: outputs with direct feedthrough are recomputed on get.
    outputs_dirty: bool,
    /// Which inputs were set since the last step or refresh (indexed by value reference).
    inputs_changed: Vec<bool>,
    /// Values before [`Model::evaluate_outputs`]: everything that does not depend on a
    /// changed input is put back from here (the declared ModelStructure is authoritative).
    scratch_reals: Vec<f64>,
    scratch_bools: Vec<bool>,
    /// Some output declares a direct dependency on an input (ModelStructure/Outputs).
    has_feedthrough: bool,
    /// Real outputs with a declared physical range (checked after every step and on get).
    ranged_outputs: Vec<u32>,
    /// Input derivatives may be non-zero (set since the last step, or restored): cleared after
    /// the next step.
    derivatives_set: bool,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    /// Keeps the strings handed out by `fmi2GetString` alive until the next call.
    pub string_cache: Vec<CString>,
}

impl Instance {
    pub fn new(info: &'static ModelInfo, name: &str, logger: Logger, logging_on: bool) -> Result<Instance, String> {
        info.check_table()?;
        let values = Values::from_table(info.variables);
        Ok(Instance {
            info,
            name: name.to_string(),
            guid: info.guid(),
            logger,
            debug: [logging_on; 6],
            mode: Mode::Instantiated,
            values,
            model: None,
            init_dirty: true,
            outputs_dirty: false,
            inputs_changed: vec![false; info.variables.len()],
            scratch_reals: vec![0.0; info.variables.len()],
            scratch_bools: vec![false; info.variables.len()],
            has_feedthrough: info.variables.iter().any(|v| !v.depends_on.is_empty()),
            ranged_outputs: info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Output && (v.min.is_some() || v.max.is_some())).map(|v| v.vr).collect(),
            derivatives_set: false,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            string_cache: Vec::new(),
        })
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn values(&self) -> &Values {
        &self.values
    }

    // ---------------------------------------------------------------- logging

    /// Log a message; status messages always, debug messages only when their category is on.
    pub fn log(&self, status: Status, category: usize, message: &str) {
        let always = status >= Status::Warning;
        if always || self.debug[category] || self.debug[CAT_ALL] {
            let cat = match status {
                Status::Ok => LOG_CATEGORIES[category].0,
                Status::Warning => "logStatusWarning",
                Status::Discard => "logStatusDiscard",
                Status::Error => "logStatusError",
                Status::Fatal => "logStatusFatal",
            };
            self.logger.call(status, cat, message);
        }
    }

    /// Log an error for `function` and move to the error state.
    pub fn fail(&mut self, function: &str, message: &str) -> Status {
        self.log(Status::Error, 0, &format!("{}: {}", function, message));
        if self.mode != Mode::Fatal {
            self.mode = Mode::Error;
        }
        Status::Error
    }

    /// Mark the instance as irreparably broken (a panic was caught).
    pub fn fatal(&mut self, function: &str, message: &str) -> Status {
        self.mode = Mode::Fatal;
        self.log(Status::Fatal, 0, &format!("{}: internal failure: {}", function, message));
        Status::Fatal
    }

    fn check(&mut self, function: &str, mask: u8) -> Result<(), Status> {
        if self.debug[CAT_ALL] {
            self.log(Status::Ok, CAT_ALL, &format!("{} called in state {:?}", function, self.mode));
        }
        if self.mode == Mode::Fatal {
            self.log(Status::Error, 0, &format!("{}: refused: an internal failure (fmi2Fatal) broke this instance; only fmi2FreeInstance is allowed", function));
            return Err(Status::Error);
        }
        if mask & self.mode.bit() == 0 {
            let msg = format!("illegal call sequence: not allowed in state {:?}", self.mode);
            return Err(self.fail(function, &msg));
        }
        Ok(())
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.check("fmi2SetDebugLogging", mask::SET_DEBUG_LOGGING) {
            return s;
        }
        if categories.is_empty() {
            self.debug = [on; 6];
            return Status::Ok;
        }
        // An unknown category (some tools send every category they know to every FMU) is
        // ignored with a warning; the known ones are switched and the instance stays usable.
        let mut unknown = Vec::new();
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => self.debug[i] = on,
                None => unknown.push(*c),
            }
        }
        if unknown.is_empty() {
            return Status::Ok;
        }
        let names: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
        let list: Vec<String> = unknown.iter().map(|c| format!("\"{}\"", c)).collect();
        self.log(Status::Warning, 0, &format!("fmi2SetDebugLogging: unknown log category {} ignored (known: {})", list.join(", "), names.join(", ")));
        Status::Warning
    }

    // ---------------------------------------------------------------- life cycle

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.check("fmi2SetupExperiment", mask::SETUP_EXPERIMENT) {
            return s;
        }
        if !start.is_finite() {
            return self.fail("fmi2SetupExperiment", &format!("startTime = {} is not finite", start));
        }
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return self.fail("fmi2SetupExperiment", &format!("stopTime = {} must be finite and >= startTime = {}", stop, start));
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.fail("fmi2SetupExperiment", &format!("tolerance = {} must be > 0", tol));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.last_successful_time = start;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check("fmi2EnterInitializationMode", mask::ENTER_INIT) {
            return s;
        }
        self.mode = Mode::InitializationMode;
        self.init_dirty = true;
        Status::Ok
    }

    /// Build the model from the current values and compute its initial outputs.
    fn initialize_model(&mut self, function: &str) -> Status {
        let model = (self.info.create)(&self.values).and_then(|mut m| {
            m.initialize(self.time, &mut self.values)?;
            Ok(m)
        });
        match model {
            Ok(m) => {
                self.model = Some(m);
                self.init_dirty = false;
                // the initial outputs were computed from the current inputs
                self.outputs_dirty = false;
                self.inputs_changed.iter_mut().for_each(|c| *c = false);
                if let Some(v) = self.first_nonfinite_output() {
                    return self.fail(function, &format!("initial value of {} is not finite", v.name));
                }
                Status::Ok
            }
            Err(e) => {
                self.model = None;
                self.fail(function, &e)
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check("fmi2ExitInitializationMode", mask::EXIT_INIT) {
            return s;
        }
        let s = self.initialize_model("fmi2ExitInitializationMode");
        if s == Status::Ok {
            self.mode = Mode::StepComplete;
            self.last_successful_time = self.time;
            return self.warn_out_of_range("fmi2ExitInitializationMode");
        }
        s
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check("fmi2Terminate", mask::TERMINATE) {
            return s;
        }
        self.mode = Mode::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check("fmi2Reset", mask::RESET) {
            return s;
        }
        self.values = Values::from_table(self.info.variables);
        self.model = None;
        self.init_dirty = true;
        self.mode = Mode::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.last_successful_time = 0.0;
        Status::Ok
    }

    // ---------------------------------------------------------------- values

    fn lookup(&self, vr: u32, kind: Kind) -> Result<&'static Var, String> {
        match self.info.variables.get(vr as usize) {
            Some(v) if v.kind == kind => Ok(v),
            Some(v) => Err(format!("value reference {} is {} ({:?}), not a {:?} variable", vr, v.name, v.kind, kind)),
            None => Err(format!("unknown value reference {} (this FMU has {} variables)", vr, self.info.variables.len())),
        }
    }

    /// Bring outputs up to date during initialisation (FMI 2.0: getting an output in
    /// initialization mode computes it from the values set so far) and after inputs were set
    /// between steps.
    fn refresh_for_get(&mut self, function: &str) -> Result<(), Status> {
        if self.mode == Mode::InitializationMode && self.init_dirty {
            let s = self.initialize_model(function);
            if s != Status::Ok {
                return Err(s);
            }
        }
        self.refresh_feedthrough(function)
    }

    /// Outputs with direct feedthrough after inputs were set since the last step.
    fn refresh_feedthrough(&mut self, function: &str) -> Result<(), Status> {
        if self.outputs_dirty && self.mode == Mode::StepComplete {
            self.outputs_dirty = false;
            if self.has_feedthrough {
                if let Some(m) = self.model.as_ref() {
                    // FMI 2.0: outputs with direct feedthrough reflect the inputs set since the
                    // step. The model recomputes its outputs from its states and the current
                    // inputs; only the outputs that declare a dependency on a changed input take
                    // the new values, all others keep what fmi2DoStep gave them (a model may
                    // write them from inputs extrapolated over the step).
                    self.scratch_reals.copy_from_slice(&self.values.reals);
                    self.scratch_bools.copy_from_slice(&self.values.bools);
                    if let Err(e) = m.evaluate_outputs(self.time, &mut self.values) {
                        self.inputs_changed.iter_mut().for_each(|c| *c = false);
                        return Err(self.fail(function, &e));
                    }
                    for v in self.info.variables {
                        let i = v.vr as usize;
                        let refreshed = v.causality == Causality::Output && v.depends_on.iter().any(|&d| self.inputs_changed[d as usize]);
                        if !refreshed {
                            self.values.reals[i] = self.scratch_reals[i];
                            self.values.bools[i] = self.scratch_bools[i];
                        }
                    }
                }
            }
            self.inputs_changed.iter_mut().for_each(|c| *c = false);
        }
        Ok(())
    }

    fn get_common(&mut self, function: &str, vrs: &[u32], kind: Kind) -> Result<(), Status> {
        self.check(function, mask::GET)?;
        for &vr in vrs {
            if let Err(e) = self.lookup(vr, kind) {
                return Err(self.fail(function, &e));
            }
        }
        self.refresh_for_get(function)
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        if let Err(s) = self.get_common("fmi2GetReal", vrs, Kind::Real) {
            return s;
        }
        let mut outside: Option<&'static Var> = None;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let x = if vr == 0 && self.info.variables[0].causality == Causality::Independent { self.time } else { self.values.real(vr) };
            let var = &self.info.variables[vr as usize];
            if !x.is_finite() {
                // after a discarded step or a failed initialisation the model may have left a
                // non-finite value: never hand it out as a valid number
                let why = match self.mode {
                    Mode::StepFailed => " (the last step was discarded)",
                    Mode::Error => " (the instance is in the error state)",
                    _ => "",
                };
                return self.fail("fmi2GetReal", &format!("{} = {} is not a finite number{}", var.name, x, why));
            }
            if outside.is_none() && var.causality == Causality::Output && !var.in_range(x) {
                outside = Some(var);
            }
            *o = x;
        }
        if let Some(var) = outside {
            let x = self.values.real(var.vr);
            self.log(Status::Warning, 0, &format!("fmi2GetReal: {} = {} {} is outside its physical range {} at t = {}", var.name, fmt_num(x), var.unit, var.range_text(), fmt_num(self.time)));
            return Status::Warning;
        }
        Status::Ok
    }

    /// fmi2Warning with a message when a real output left its declared physical range.
    fn warn_out_of_range(&self, function: &str) -> Status {
        let mut bad = Vec::new();
        for &vr in &self.ranged_outputs {
            let v = &self.info.variables[vr as usize];
            let x = self.values.reals[vr as usize];
            if !v.in_range(x) {
                bad.push(format!("{} = {} {} (range {})", v.name, fmt_num(x), v.unit, v.range_text()));
            }
        }
        if bad.is_empty() {
            return Status::Ok;
        }
        let more = if bad.len() > 3 { format!(" and {} more", bad.len() - 3) } else { String::new() };
        bad.truncate(3);
        self.log(Status::Warning, 0, &format!("{}: output outside its physical range at t = {}: {}{}", function, fmt_num(self.time), bad.join(", "), more));
        Status::Warning
    }
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        if let Err(s) = self.get_common("fmi2GetInteger", vrs, Kind::Integer) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.values.ints[vr as usize];
        }
        Status::Ok
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        if let Err(s) = self.get_common("fmi2GetBoolean", vrs, Kind::Boolean) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.values.bools[vr as usize];
        }
        Status::Ok
    }
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, Status> {
        self.get_common("fmi2GetString", vrs, Kind::String)?;
        Ok(vrs.iter().map(|&vr| self.values.strings[vr as usize].clone()).collect())
    }

    /// Can `var` be set in the current state?
    fn settable(&self, var: &Var) -> Result<(), String> {
        let ok = match (var.causality, var.variability) {
            (_, Variability::Constant) => false,
            (Causality::Input, _) => true,
            (Causality::Parameter, Variability::Tunable) => true,
            (Causality::Parameter, _) => matches!(self.mode, Mode::Instantiated | Mode::InitializationMode),
            _ => false,
        };
        if ok {
            Ok(())
        } else if matches!(var.causality, Causality::Parameter) {
            Err(format!("{} is a fixed parameter and can only be set before fmi2ExitInitializationMode", var.name))
        } else {
            Err(format!("{} has causality {:?} and cannot be set", var.name, var.causality))
        }
    }

    /// Validate all values first; apply only if all are valid.
    fn set_common<T: Copy>(&mut self, function: &str, vrs: &[u32], vals: &[T], kind: Kind, check: impl Fn(&Var, T) -> Result<(T, bool), String>, mut apply: impl FnMut(&mut Values, u32, T)) -> Status {
        if let Err(s) = self.check(function, mask::SET) {
            return s;
        }
        // Validate everything first (nothing is applied when one value is rejected), then
        // apply; `check` is pure, so the second pass repeats it instead of collecting the
        // checked values in a heap-allocated list (fmi2SetReal is on every master's hot path).
        let mut warnings = Vec::new();
        for (&vr, &x) in vrs.iter().zip(vals) {
            let var = match self.lookup(vr, kind) {
                Ok(v) => v,
                Err(e) => return self.fail(function, &e),
            };
            if let Err(e) = self.settable(var) {
                return self.fail(function, &e);
            }
            match check(var, x) {
                Ok((_, saturated)) => {
                    if saturated {
                        warnings.push(format!("{} outside its range {}: saturated", var.name, var.range_text()));
                    }
                }
                Err(e) => return self.fail(function, &e),
            }
        }
        let mut tunable_changed = false;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let var = &self.info.variables[vr as usize];
            let y = match check(var, x) {
                Ok((y, _)) => y,
                Err(_) => unreachable!("checked in the first pass"),
            };
            apply(&mut self.values, vr, y);
            if var.causality == Causality::Parameter {
                tunable_changed = true;
            } else {
                self.outputs_dirty = true;
                self.inputs_changed[vr as usize] = true;
            }
        }
        if self.mode == Mode::InitializationMode || self.mode == Mode::Instantiated {
            self.init_dirty = true;
        } else if tunable_changed {
            if let Some(m) = self.model.as_mut() {
                if let Err(e) = m.parameters_changed(&self.values) {
                    return self.fail(function, &e);
                }
            }
            self.log(Status::Ok, CAT_EVENTS, "tunable parameter changed");
        }
        if warnings.is_empty() {
            Status::Ok
        } else {
            for w in &warnings {
                self.log(Status::Warning, 0, &format!("{}: {}", function, w));
            }
            Status::Warning
        }
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        self.set_common("fmi2SetReal", vrs, vals, Kind::Real, |var, x| var.check_value(x), |v, vr, x| v.reals[vr as usize] = x)
    }
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        self.set_common(
            "fmi2SetInteger",
            vrs,
            vals,
            Kind::Integer,
            |var, x| var.check_value(x as f64).map(|_| (x, false)),
            |v, vr, x| v.ints[vr as usize] = x,
        )
    }
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> Status {
        self.set_common("fmi2SetBoolean", vrs, vals, Kind::Boolean, |_, x| Ok((x, false)), |v, vr, x| v.bools[vr as usize] = x)
    }
    pub fn set_string(&mut self, vrs: &[u32], vals: &[&str]) -> Status {
        let owned: Vec<usize> = (0..vals.len()).collect();
        self.set_common("fmi2SetString", vrs, &owned, Kind::String, |_, i| Ok((i, false)), |v, vr, i| v.strings[vr as usize] = vals[i].to_string())
    }

    fn first_nonfinite_output(&self) -> Option<&'static Var> {
        // Fast path (every doStep): all reals finite means no output is non-finite.
        if all_finite(&self.values.reals) {
            return None;
        }
        self.info
            .variables
            .iter()
            .find(|v| v.kind == Kind::Real && matches!(v.causality, Causality::Output | Causality::CalculatedParameter) && !self.values.real(v.vr).is_finite())
    }

    // ---------------------------------------------------------------- stepping

    /// Tolerance for matching `currentCommunicationPoint` with the internal time (float drift
    /// of a master that adds up its steps).
    fn time_tolerance(t: f64) -> f64 {
        1e-9 * t.abs().max(1.0)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.check(F, mask::DO_STEP) {
            return s;
        }
        if !t.is_finite() {
            return self.fail(F, &format!("currentCommunicationPoint = {} is not finite", t));
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(F, &format!("communicationStepSize = {} must be finite and > 0", h));
        }
        if self.time + h == self.time {
            return self.fail(F, &format!("communicationStepSize = {} is below the time resolution at t = {} (the step would not advance time)", fmt_num(h), fmt_num(self.time)));
        }
        if (t - self.time).abs() > Self::time_tolerance(self.time) {
            return self.fail(F, &format!("currentCommunicationPoint = {} does not match the FMU's time {} (the previous step ended there)", t, self.time));
        }
        if let Some(stop) = self.stop_time {
            if self.time + h > stop + Self::time_tolerance(stop) {
                return self.fail(F, &format!("step to {} would pass stopTime = {}", self.time + h, stop));
            }
        }
        let model = match self.model.as_mut() {
            Some(m) => m,
            None => return self.fail(F, "model not initialised"),
        };
        let t0 = self.time;
        let outcome = model.do_step(t0, h, &mut self.values);
        if self.outputs_dirty {
            self.outputs_dirty = false;
            self.inputs_changed.iter_mut().for_each(|c| *c = false);
        }
        // Input derivatives hold for one step only (the master sets them before each step).
        if self.derivatives_set {
            self.values.input_derivatives.iter_mut().for_each(|d| *d = 0.0);
            self.derivatives_set = false;
        }
        match outcome {
            StepOutcome::Ok => {
                self.time = t0 + h;
                self.last_successful_time = self.time;
                if let Some(v) = self.first_nonfinite_output() {
                    let msg = format!("output {} became non-finite at t = {}", v.name, self.time);
                    return self.fail(F, &msg);
                }
                self.warn_out_of_range(F)
            }
            StepOutcome::Discard { message, last_successful_time } => {
                self.time = last_successful_time;
                self.last_successful_time = last_successful_time;
                self.mode = Mode::StepFailed;
                let note = match self.first_nonfinite_output() {
                    Some(v) => format!("; {} is not finite and fmi2GetReal refuses it", v.name),
                    None => String::new(),
                };
                self.log(Status::Discard, 0, &format!("{}: {} (last successful time {}){}", F, message, last_successful_time, note));
                Status::Discard
            }
            StepOutcome::Error(e) => self.fail(F, &e),
        }
    }

    /// `fmi2SetRealInputDerivatives`: first derivatives of real inputs for the next step.
    pub fn set_real_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], vals: &[f64]) -> Status {
        const F: &str = "fmi2SetRealInputDerivatives";
        if let Err(s) = self.check(F, mask::SET_INPUT_DERIVATIVES) {
            return s;
        }
        if !self.info.capabilities.can_interpolate_inputs {
            return self.fail(F, "not supported (canInterpolateInputs = false)");
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(vals) {
            let var = match self.lookup(vr, Kind::Real) {
                Ok(v) => v,
                Err(e) => return self.fail(F, &e),
            };
            if var.causality != Causality::Input {
                return self.fail(F, &format!("{} is not an input", var.name));
            }
            if order != 1 {
                return self.fail(F, &format!("derivative order {} of {} is not supported (only 1)", order, var.name));
            }
            if !x.is_finite() {
                return self.fail(F, &format!("derivative of {} = {} is not finite", var.name, x));
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.values.input_derivatives[vr as usize] = x;
            self.derivatives_set = true;
        }
        Status::Ok
    }

    /// `fmi2GetRealOutputDerivatives` at the current time.
    pub fn get_real_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Status {
        const F: &str = "fmi2GetRealOutputDerivatives";
        if let Err(s) = self.check(F, mask::GET_OUTPUT_DERIVATIVES) {
            return s;
        }
        let max = self.info.capabilities.max_output_derivative_order as i32;
        for ((&vr, &order), o) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let var = match self.lookup(vr, Kind::Real) {
                Ok(v) => v,
                Err(e) => return self.fail(F, &e),
            };
            if var.causality != Causality::Output {
                return self.fail(F, &format!("{} is not an output", var.name));
            }
            if order < 1 || order > max {
                return self.fail(F, &format!("derivative order {} of {} is outside 1..{} (maxOutputDerivativeOrder)", order, var.name, max));
            }
            let r = match self.model.as_ref() {
                Some(m) => m.output_derivative(self.time, &self.values, vr, order),
                None => Err("model not initialised".into()),
            };
            match r {
                Ok(x) if x.is_finite() => *o = x,
                Ok(x) => return self.fail(F, &format!("derivative of {} is {}", var.name, x)),
                Err(e) => return self.fail(F, &e),
            }
        }
        Status::Ok
    }

    /// `fmi2GetDirectionalDerivative`: ∂(unknowns)/∂(knowns)·dv at the current point, by
    /// central differences of [`Model::evaluate_outputs`] (states held, inputs perturbed).
    pub fn get_directional_derivative(&mut self, unknown: &[u32], known: &[u32], dv_known: &[f64], dv_unknown: &mut [f64]) -> Status {
        const F: &str = "fmi2GetDirectionalDerivative";
        if let Err(s) = self.check(F, mask::DIRECTIONAL) {
            return s;
        }
        if !self.info.capabilities.provides_directional_derivative {
            return self.fail(F, "not provided (providesDirectionalDerivative = false)");
        }
        for &vr in unknown {
            match self.lookup(vr, Kind::Real) {
                Ok(v) if v.causality == Causality::Output => {}
                Ok(v) => return self.fail(F, &format!("unknown {} is not an output", v.name)),
                Err(e) => return self.fail(F, &e),
            }
        }
        for (&vr, &d) in known.iter().zip(dv_known) {
            match self.lookup(vr, Kind::Real) {
                Ok(v) if v.causality == Causality::Input => {}
                Ok(v) => return self.fail(F, &format!("known {} is not an input", v.name)),
                Err(e) => return self.fail(F, &e),
            }
            if !d.is_finite() {
                return self.fail(F, "seed vector dvKnown is not finite");
            }
        }
        if let Err(s) = self.refresh_for_get(F) {
            return s;
        }
        let Some(model) = self.model.as_ref() else { return self.fail(F, "model not initialised") };
        // Step size relative to the inputs' magnitude along the seed direction.
        let mut scale = 0.0f64;
        let mut dnorm = 0.0f64;
        for (&vr, &d) in known.iter().zip(dv_known) {
            scale = scale.max(self.values.real(vr).abs());
            dnorm = dnorm.max(d.abs());
        }
        if dnorm == 0.0 {
            dv_unknown.iter_mut().for_each(|x| *x = 0.0);
            return Status::Ok;
        }
        // The seed is normalised (d / |d|max): a seed of 1e300 perturbs the inputs as much as a
        // seed of 1, and the result is scaled back by |d|max at the end.
        let eps = 1e-6 * scale.max(1e-3);
        // Central differences, one-sided where an input sits at its min/max (e.g. a command at
        // its full value), so the derivative is the one inside the range.
        let outside = |sign: f64| {
            known.iter().zip(dv_known).any(|(&vr, &d)| {
                let var = &self.info.variables[vr as usize];
                let x = self.values.real(vr) + sign * eps * (d / dnorm);
                var.min.map(|lo| x < lo).unwrap_or(false) || var.max.map(|hi| x > hi).unwrap_or(false)
            })
        };
        let (a, b) = match (outside(1.0), outside(-1.0)) {
            (false, false) | (true, true) => (1.0, -1.0),
            (true, false) => (0.0, -1.0),
            (false, true) => (1.0, 0.0),
        };
        let mut plus = self.values.clone();
        let mut minus = self.values.clone();
        for (&vr, &d) in known.iter().zip(dv_known) {
            plus.reals[vr as usize] += a * eps * (d / dnorm);
            minus.reals[vr as usize] += b * eps * (d / dnorm);
        }
        let r = model.evaluate_outputs(self.time, &mut plus).and_then(|_| model.evaluate_outputs(self.time, &mut minus));
        if let Err(e) = r {
            return self.fail(F, &e);
        }
        for (o, &vr) in dv_unknown.iter_mut().zip(unknown) {
            let x = (plus.real(vr) - minus.real(vr)) / ((a - b) * eps) * dnorm;
            if !x.is_finite() {
                let name = self.info.variables[vr as usize].name;
                return self.fail(F, &format!("derivative of {} along the seed (largest component {}) is not representable ({})", name, fmt_num(dnorm), x));
            }
            *o = x;
        }
        Status::Ok
    }

    pub fn last_successful_time(&mut self) -> Result<f64, Status> {
        self.check("fmi2GetRealStatus", mask::GET_STATUS)?;
        Ok(self.last_successful_time)
    }

    pub fn check_status_call(&mut self, function: &str) -> Result<(), Status> {
        self.check(function, mask::GET_STATUS)
    }

    /// State-machine check for the FMU-state functions that do not touch this instance's state.
    pub fn check_fmu_state_call(&mut self, function: &str) -> Result<(), Status> {
        self.check(function, mask::FMU_STATE)
    }

    /// Gate for functions whose capability flag is false: check the state, then refuse.
    pub fn unsupported(&mut self, function: &str, m: u8, why: &str) -> Status {
        if let Err(s) = self.check(function, m) {
            return s;
        }
        self.fail(function, why)
    }

    // ---------------------------------------------------------------- FMU state

    pub fn serialize(&mut self, function: &str) -> Result<Vec<u8>, Status> {
        self.check(function, mask::FMU_STATE)?;
        // The saved outputs are consistent with the saved inputs (restoring needs no refresh).
        self.refresh_feedthrough(function)?;
        let mut b = Vec::with_capacity(256 + 16 * self.values.reals.len());
        b.extend_from_slice(STATE_MAGIC);
        put_bytes(&mut b, self.guid.as_bytes());
        b.push(self.mode as u8);
        b.push(self.init_dirty as u8);
        for x in [self.time, self.last_successful_time, self.start_time, self.stop_time.unwrap_or(f64::NAN)] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.push(self.stop_time.is_some() as u8);
        b.extend_from_slice(&(self.values.reals.len() as u32).to_le_bytes());
        for x in &self.values.reals {
            b.extend_from_slice(&x.to_le_bytes());
        }
        for x in &self.values.ints {
            b.extend_from_slice(&x.to_le_bytes());
        }
        for x in &self.values.bools {
            b.push(*x as u8);
        }
        for s in &self.values.strings {
            put_bytes(&mut b, s.as_bytes());
        }
        match &self.model {
            Some(m) => {
                b.push(1);
                let mut st = Vec::new();
                m.save_state(&mut st);
                b.extend_from_slice(&(st.len() as u32).to_le_bytes());
                for x in st {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
            None => b.push(0),
        }
        let mut h = Fnv128::new();
        h.write(&b);
        b.extend_from_slice(&h.finish().to_le_bytes());
        Ok(b)
    }

    pub fn deserialize(&mut self, function: &str, bytes: &[u8]) -> Status {
        if let Err(s) = self.check(function, mask::FMU_STATE) {
            return s;
        }
        match self.restore_bytes(bytes) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(function, &e),
        }
    }

    /// Check a serialized state without applying it: the same checks as
    /// `fmi2SetFMUstate` (format, checksum, and every value as if it were set), including
    /// building the model from it.
    pub fn validate_state(&self, bytes: &[u8]) -> Result<(), String> {
        let s = self.parse_state(bytes)?;
        self.build_restored(&s).map(|_| ())
    }

    /// The model of a parsed state, built from its values and restored to its saved states.
    fn build_restored(&self, s: &ParsedState) -> Result<Option<Box<dyn Model>>, String> {
        match &s.model {
            Some(st) => {
                let mut m = (self.info.create)(&s.values)?;
                m.restore_state(st)?;
                Ok(Some(m))
            }
            None => Ok(None),
        }
    }

    /// Every restored value passes the checks a set value passes (a state whose fields were
    /// edited and whose checksum was recomputed is refused): the mode is one a state can be
    /// saved in, times are finite and ordered, parameters and inputs are inside their ranges,
    /// everything else is finite (outputs of a discarded step excepted).
    fn check_restored(&self, p: &ParsedState) -> Result<(), String> {
        const W: &str = "restored state: ";
        if p.mode == Mode::Fatal {
            return Err(format!("{}mode {:?} cannot be restored (only fmi2FreeInstance is allowed after fmi2Fatal)", W, p.mode));
        }
        for (what, x) in [("time", p.time), ("last successful time", p.last), ("start time", p.start)] {
            if !x.is_finite() {
                return Err(format!("{}{} = {} is not a finite number", W, what, x));
            }
        }
        let tol = Self::time_tolerance(p.time);
        // the FMU's time and its last successful time are always equal (a completed step and a
        // discarded one set both), and not before the start time
        if p.time + tol < p.start || (p.last - p.time).abs() > tol {
            return Err(format!("{}times are inconsistent: start {}, last successful {}, current {}", W, fmt_num(p.start), fmt_num(p.last), fmt_num(p.time)));
        }
        if let Some(stop) = p.stop {
            if !stop.is_finite() || stop < p.start || p.time > stop + Self::time_tolerance(stop) {
                return Err(format!("{}stop time {} is not finite or not after start {} and current time {}", W, fmt_num(stop), fmt_num(p.start), fmt_num(p.time)));
            }
        }
        if p.values.input_derivatives.iter().any(|d| !d.is_finite()) {
            return Err(format!("{}an input derivative is not finite", W));
        }
        for v in self.info.variables {
            let i = v.vr as usize;
            match v.kind {
                Kind::Real => {
                    let x = p.values.reals[i];
                    match v.causality {
                        Causality::Parameter | Causality::Input => match v.check_value(x) {
                            Ok((_, false)) => {}
                            Ok((_, true)) => return Err(format!("{}{} = {} is outside its range {}", W, v.name, fmt_num(x), v.range_text())),
                            Err(e) => return Err(format!("{}{}", W, e)),
                        },
                        // a state saved after a discarded step may hold the non-finite
                        // outputs the model left there (fmi2GetReal refuses to hand them out)
                        _ if !x.is_finite() && !matches!(p.mode, Mode::StepFailed | Mode::Error) => return Err(format!("{}{} = {} is not a finite number", W, v.name, x)),
                        _ => {}
                    }
                }
                Kind::Integer if matches!(v.causality, Causality::Parameter | Causality::Input) => {
                    v.check_value(p.values.ints[i] as f64).map_err(|e| format!("{}{}", W, e))?;
                }
                _ => {}
            }
        }
        // The model's own states are checked by its `restore_state` (some use NaN as "not set").
        Ok(())
    }

    fn parse_state(&self, bytes: &[u8]) -> Result<ParsedState, String> {
        if bytes.len() < STATE_MAGIC.len() + 16 || &bytes[..8] != STATE_MAGIC {
            return Err(format!("not a state of this FMU family ({} bytes, bad header)", bytes.len()));
        }
        let (body, sum) = bytes.split_at(bytes.len() - 16);
        let mut h = Fnv128::new();
        h.write(body);
        if h.finish().to_le_bytes() != sum {
            return Err(format!("state is truncated or corrupted ({} bytes, checksum mismatch)", bytes.len()));
        }
        let mut r = Reader { b: body, p: 8 };
        let guid = r.bytes()?;
        if guid != self.guid.as_bytes() {
            return Err(format!(
                "state was saved by another FMU (GUID {}), this is {} (GUID {})",
                String::from_utf8_lossy(guid),
                self.info.model_name,
                self.guid
            ));
        }
        let mode = Mode::from_u8(r.u8()?).ok_or("bad mode in state")?;
        let init_dirty = r.u8()? != 0;
        let time = r.f64()?;
        let last = r.f64()?;
        let start = r.f64()?;
        let stop = r.f64()?;
        let has_stop = r.u8()? != 0;
        let n = r.u32()? as usize;
        if n != self.values.reals.len() {
            return Err("state has a different number of variables".into());
        }
        let mut values = Values::from_table(self.info.variables);
        for i in 0..n {
            values.reals[i] = r.f64()?;
        }
        for i in 0..n {
            values.ints[i] = r.i32()?;
        }
        for i in 0..n {
            values.bools[i] = r.u8()? != 0;
        }
        for i in 0..n {
            values.strings[i] = String::from_utf8(r.bytes()?.to_vec()).map_err(|_| "bad string in state")?;
        }
        let model = if r.u8()? == 1 {
            let m = r.u32()? as usize;
            let mut st = Vec::with_capacity(m.min(1 << 20));
            for _ in 0..m {
                st.push(r.f64()?);
            }
            Some(st)
        } else {
            None
        };
        if r.p != body.len() {
            return Err("state has trailing bytes".into());
        }
        let p = ParsedState { mode, init_dirty, time, last, start, stop: if has_stop { Some(stop) } else { None }, values, model };
        self.check_restored(&p)?;
        Ok(p)
    }

    fn restore_bytes(&mut self, bytes: &[u8]) -> Result<(), String> {
        // Everything is checked and the model built before anything of the instance changes.
        let s = self.parse_state(bytes)?;
        let model = self.build_restored(&s)?;
        self.model = model;
        self.values = s.values;
        self.derivatives_set = true;
        self.mode = s.mode;
        self.init_dirty = s.init_dirty;
        self.time = s.time;
        self.last_successful_time = s.last;
        self.start_time = s.start;
        self.stop_time = s.stop;
        // saved with up-to-date outputs (see serialize)
        self.outputs_dirty = false;
        self.inputs_changed.iter_mut().for_each(|c| *c = false);
        Ok(())
    }
}

struct ParsedState {
    mode: Mode,
    init_dirty: bool,
    time: f64,
    last: f64,
    start: f64,
    stop: Option<f64>,
    values: Values,
    model: Option<Vec<f64>>,
}

fn put_bytes(b: &mut Vec<u8>, s: &[u8]) {
    b.extend_from_slice(&(s.len() as u32).to_le_bytes());
    b.extend_from_slice(s);
}

struct Reader<'a> {
    b: &'a [u8],
    p: usize,
}
impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.p + n > self.b.len() {
            return Err("state is truncated".into());
        }
        let s = &self.b[self.p..self.p + n];
        self.p += n;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.u32()? as usize;
        self.take(n)
    }
}

/// Every value finite? `x·0` is 0 for finite `x` and NaN for ±inf and NaN, so sums of it
/// stay 0 exactly when all are finite; four independent sums without an early exit let the
/// compiler keep them in SIMD registers (this runs after every doStep).
#[inline]
pub fn all_finite(xs: &[f64]) -> bool {
    let mut acc = [0.0f64; 4];
    let chunks = xs.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for k in 0..4 {
            acc[k] += c[k] * 0.0;
        }
    }
    for (k, x) in rest.iter().enumerate() {
        acc[k] += x * 0.0;
    }
    (acc[0] + acc[1] + acc[2] + acc[3]) == 0.0
}
