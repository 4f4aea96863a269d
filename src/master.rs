//! A small native co-simulation master on the `fmi` crate's *import* API (its own unzip, XML
//! parser and library loader — nothing of this crate's FMI layer): used by the native-master
//! binary, the study worker, the valgrind test and the benchmarks.
//!
//! [`Fmu`] is an FMU unpacked and its library loaded once; [`Unit`] is one instance of it.
//! [`run_case`] runs one design-study case on fresh instances of a pair, in exactly the call
//! sequence of the fmpy master (`cranefmu.master.cosimulate`), so both give the same numbers.

use crate::components::tlm_interface::is_tlm_port;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiImport;
use fmi::CS;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Type of a scalar variable, as far as this master sets and gets it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    /// String and Enumeration: never set or exchanged here.
    Other,
}

/// One scalar variable of a model description.
#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
}

/// An unpacked FMU (temporary directory, model description) whose shared library stays loaded
/// for the lifetime of this value, so instantiating it again costs no unzip and no dlopen.
pub struct Fmu {
    pub path: String,
    pub model_name: String,
    /// All scalar variables, in model-description order.
    pub vars: Vec<VarInfo>,
    index: HashMap<String, usize>,
    // kept loaded: every instance's own handle is then only a reference count
    _lib: <Fmi2Import as FmiImport>::Binding,
    import: Fmi2Import,
}

impl Fmu {
    pub fn load(path: &str) -> Result<Fmu, String> {
        let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| format!("{}: {}", path, e))?;
        let md = import.model_description();
        let model_name = md.model_name.clone();
        let ident = md.co_simulation.as_ref().map(|c| c.model_identifier.clone()).ok_or_else(|| format!("{}: not a co-simulation FMU", path))?;
        let mut vars = Vec::new();
        for v in &md.model_variables.variables {
            let ty = match v.elem {
                ScalarVariableElement::Real(_) => VarType::Real,
                ScalarVariableElement::Integer(_) => VarType::Integer,
                ScalarVariableElement::Boolean(_) => VarType::Boolean,
                _ => VarType::Other,
            };
            vars.push(VarInfo { name: v.name.clone(), vr: v.value_reference, ty, causality: v.causality.clone() });
        }
        let index = vars.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        let lib = import.binding(&ident).map_err(|e| format!("{}: {}", path, e))?;
        Ok(Fmu { path: path.to_string(), model_name, vars, index, _lib: lib, import })
    }

    pub fn var(&self, name: &str) -> Option<&VarInfo> {
        self.index.get(name).map(|&i| &self.vars[i])
    }

    /// Names of the variables of one causality (all types), in model-description order.
    pub fn names(&self, causality: Causality) -> Vec<String> {
        self.vars.iter().filter(|v| v.causality == causality).map(|v| v.name.clone()).collect()
    }

    fn instantiate(&self, name: &str) -> Result<Instance<CS>, String> {
        self.import.instantiate_cs(name, false, false).map_err(|e| format!("{}: fmi2Instantiate: {}", self.path, e))
    }
}

/// One imported FMU instance with name-based access to its real variables.
pub struct Unit {
    pub inst: Instance<CS>,
    pub vr: HashMap<String, u32>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub parameters: Vec<String>,
    pub calculated: Vec<String>,
    pub model_name: String,
    pub fmu: Arc<Fmu>,
}

impl Unit {
    /// Load and instantiate an `.fmu` (real variables only are mapped).
    pub fn load(path: &str, name: &str) -> Result<Unit, String> {
        Unit::new(Arc::new(Fmu::load(path)?), name)
    }

    /// A fresh instance of an already loaded FMU.
    pub fn new(fmu: Arc<Fmu>, name: &str) -> Result<Unit, String> {
        let (mut vr, mut inputs, mut outputs, mut parameters, mut calculated) = (HashMap::new(), vec![], vec![], vec![], vec![]);
        for v in fmu.vars.iter().filter(|v| v.ty == VarType::Real) {
            vr.insert(v.name.clone(), v.vr);
            match v.causality {
                Causality::Input => inputs.push(v.name.clone()),
                Causality::Output => outputs.push(v.name.clone()),
                Causality::Parameter => parameters.push(v.name.clone()),
                Causality::CalculatedParameter => calculated.push(v.name.clone()),
                _ => {}
            }
        }
        let inst = fmu.instantiate(name)?;
        Ok(Unit { inst, vr, inputs, outputs, parameters, calculated, model_name: fmu.model_name.clone(), fmu })
    }

    pub fn get(&mut self, names: &[String]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr[n]).collect();
        let mut v = vec![0.0; vrs.len()];
        self.inst.get_real(&vrs, &mut v).expect("fmi2GetReal");
        v
    }

    pub fn set(&mut self, names: &[String], v: &[f64]) {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr[n]).collect();
        self.inst.set_real(&vrs, v).expect("fmi2SetReal");
    }

    /// Value references of `names` (resolve once, outside a stepping loop).
    pub fn vrs(&self, names: &[String]) -> Vec<u32> {
        names.iter().map(|n| self.vr[n]).collect()
    }
}

/// One connection direction of a [`Pair`]: value references on both sides and the buffer
/// that carries the values (resolved and allocated once, so a communication step does no
/// name lookup and no heap allocation in the master).
pub struct Link {
    pub from: Vec<u32>,
    pub to: Vec<u32>,
    pub buf: Vec<f64>,
}

impl Link {
    fn new(from: &Unit, to: &Unit, names: &[String]) -> Link {
        Link { from: from.vrs(names), to: to.vrs(names), buf: vec![0.0; names.len()] }
    }
    fn get(&mut self, u: &mut Unit) {
        u.inst.get_real(&self.from, &mut self.buf).expect("fmi2GetReal");
    }
    fn set(&self, u: &mut Unit) {
        u.inst.set_real(&self.to, &self.buf).expect("fmi2SetReal");
    }
}

/// A mechanics/drive pair wired by port name (output of one = input of the other).
pub struct Pair {
    pub mech: Unit,
    pub drive: Unit,
    pub m2d: Vec<String>,
    pub d2m: Vec<String>,
    m2d_link: Link,
    d2m_link: Link,
}

impl Pair {
    pub fn load(mech: &str, drive: &str) -> Result<Pair, String> {
        Pair::new(Unit::load(mech, "mechanics")?, Unit::load(drive, "drive")?)
    }

    /// Wire two instances by port name.
    pub fn new(mech: Unit, drive: Unit) -> Result<Pair, String> {
        // TLM wave ports belong to a delay-line master, not to this one
        let m2d: Vec<String> = mech.outputs.iter().filter(|n| drive.inputs.contains(n) && !is_tlm_port(n)).cloned().collect();
        let d2m: Vec<String> = drive.outputs.iter().filter(|n| mech.inputs.contains(n) && !is_tlm_port(n)).cloned().collect();
        let m2d_link = Link::new(&mech, &drive, &m2d);
        let d2m_link = Link::new(&drive, &mech, &d2m);
        Ok(Pair { mech, drive, m2d, d2m, m2d_link, d2m_link })
    }

    /// setupExperiment, initialisation with exchange (and calculated parameters of one FMU
    /// copied to the parameter of the same name of the other).
    pub fn initialize(&mut self) {
        for u in [&mut self.mech, &mut self.drive] {
            u.inst.setup_experiment(None, 0.0, None).expect("setupExperiment");
            u.inst.enter_initialization_mode().expect("enterInitializationMode");
        }
        let shared: Vec<String> = self.mech.calculated.iter().filter(|n| self.drive.parameters.contains(n)).cloned().collect();
        if !shared.is_empty() {
            let x = self.mech.get(&shared);
            self.drive.set(&shared, &x);
        }
        for _ in 0..3 {
            let f = self.drive.get(&self.d2m);
            self.mech.set(&self.d2m, &f);
            let x = self.mech.get(&self.m2d);
            self.drive.set(&self.m2d, &x);
        }
        self.mech.inst.exit_initialization_mode().expect("exitInitializationMode");
        self.drive.inst.exit_initialization_mode().expect("exitInitializationMode");
    }

    /// One communication step, Gauss-Seidel (mechanics first) or Jacobi.
    pub fn step(&mut self, t: f64, h: f64, jacobi: bool) -> Result<(), String> {
        if jacobi {
            self.d2m_link.get(&mut self.drive);
            self.m2d_link.get(&mut self.mech);
            self.d2m_link.set(&mut self.mech);
            self.m2d_link.set(&mut self.drive);
            self.mech.inst.do_step(t, h, true).map_err(|e| format!("mechanics: {:?}", e))?;
            self.drive.inst.do_step(t, h, true).map_err(|e| format!("drive: {:?}", e))?;
        } else {
            self.d2m_link.get(&mut self.drive);
            self.d2m_link.set(&mut self.mech);
            self.mech.inst.do_step(t, h, true).map_err(|e| format!("mechanics: {:?}", e))?;
            self.m2d_link.get(&mut self.mech);
            self.m2d_link.set(&mut self.drive);
            self.drive.inst.do_step(t, h, true).map_err(|e| format!("drive: {:?}", e))?;
        }
        Ok(())
    }
}

// ------------------------------------------------------------------------------------------
// Design-study cases (issue 14): one case on fresh instances, same call sequence as the fmpy
// master `cranefmu.master.cosimulate` (the reference path), so both give the same numbers.
// ------------------------------------------------------------------------------------------

/// A parameter or input value as a study gives it; it is set with the variable's own type,
/// converted the way the fmpy master converts (`float(x)`, `int(x)`, `bool(x)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Int(i64),
    Bool(bool),
}

impl Value {
    fn as_real(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Int(i) => i as f64,
            Value::Bool(b) => b as i32 as f64,
        }
    }
    /// `int(x)`: truncation toward zero; values an fmi2Integer cannot hold are refused.
    fn as_int(self) -> Result<i32, String> {
        match self {
            Value::Real(x) if x.is_finite() && x.trunc() >= i32::MIN as f64 && x.trunc() <= i32::MAX as f64 => Ok(x.trunc() as i32),
            Value::Real(x) => Err(format!("{} is not a 32-bit integer", x)),
            Value::Int(i) => i32::try_from(i).map_err(|_| format!("{} is not a 32-bit integer", i)),
            Value::Bool(b) => Ok(b as i32),
        }
    }
    fn as_bool(self) -> bool {
        match self {
            Value::Real(x) => x != 0.0,
            Value::Int(i) => i != 0,
            Value::Bool(b) => b,
        }
    }
}

/// One case of a design study, as the run paths receive it (see python/cranefmu/native.py).
#[derive(Clone, Debug, Default)]
pub struct CaseSpec {
    /// Parameters, set after setupExperiment and before initialisation (mechanics first).
    pub mechanics: Vec<(String, Value)>,
    pub drive: Vec<(String, Value)>,
    /// Constant drive inputs, set before initialisation.
    pub drive_inputs: Vec<(String, Value)>,
    /// Piecewise-linear drive inputs (t strictly increasing, held beyond the ends like numpy's
    /// `interp`), applied at t = 0 and before every step at the step's start time.
    pub input_tables: Vec<(String, Vec<(f64, f64)>)>,
    pub jacobi: bool,
    pub step: f64,
    pub stop_time: f64,
    /// None: every step.
    pub record_every: Option<f64>,
    /// Output names (of either FMU) to record.
    pub record: Vec<String>,
    /// Plausibility limits on recorded channels (name as recorded, lower, upper): a recorded
    /// value outside (or NaN) ends the case with status "diverged" — a co-simulation that blows
    /// up without any FMU noticing (e.g. seed 003 with Jacobi at 20 ms).
    pub limits: Vec<(String, f64, f64)>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CaseStatus {
    Ok,
    Discard,
    Error,
    Fatal,
    Diverged,
}

impl CaseStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            CaseStatus::Ok => "ok",
            CaseStatus::Discard => "discard",
            CaseStatus::Error => "error",
            CaseStatus::Fatal => "fatal",
            CaseStatus::Diverged => "diverged",
        }
    }
}

/// Outcome of one case: `n` recorded rows of `1 + names.len()` values (time first), row-major;
/// on failure the rows recorded before the failing call.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub status: CaseStatus,
    pub message: String,
    pub names: Vec<String>,
    pub n: usize,
    pub rows: Vec<f64>,
}

impl CaseResult {
    pub fn error(message: String) -> CaseResult {
        CaseResult { status: CaseStatus::Error, message, names: vec![], n: 0, rows: vec![] }
    }
}

// FMU messages of status discard or worse: fmi-sys forwards the FMUs' logger calls to the `log`
// facade (discard as Trace, error and fatal as Error, target = instance name).
static MESSAGES: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        if r.module_path() == Some("logger") && matches!(r.level(), log::Level::Error | log::Level::Trace) {
            if let Ok(mut m) = MESSAGES.lock() {
                m.push((r.target().to_string(), r.args().to_string()));
            }
        }
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Install the logger that keeps the FMUs' failure messages for [`run_case`]'s messages (once
/// per process; without it a failure's message says only the status).
pub fn capture_fmu_messages() {
    if log::set_logger(&CAPTURE).is_ok() {
        log::set_max_level(log::LevelFilter::Trace);
    }
}

fn take_messages(instance: &str) -> String {
    let mut m = match MESSAGES.lock() {
        Ok(m) => m,
        Err(_) => return String::new(),
    };
    let mine: Vec<String> = m.iter().filter(|(i, _)| i == instance).map(|(_, s)| s.clone()).collect();
    m.clear();
    if mine.is_empty() {
        "(no message from the FMU)".to_string()
    } else {
        mine.join("; ")
    }
}

struct Fail {
    status: CaseStatus,
    message: String,
}

impl Fail {
    fn plain(message: String) -> Fail {
        Fail { status: CaseStatus::Error, message }
    }
}

/// One fresh instance of a case.
struct Side {
    inst: Instance<CS>,
    fmu: Arc<Fmu>,
    role: &'static str,
}

impl Side {
    fn new(fmu: &Arc<Fmu>, role: &'static str) -> Result<Side, Fail> {
        // instance name = model name, as fmpy's master names its instances
        let inst = fmu.instantiate(&fmu.model_name).map_err(|e| Fail::plain(format!("{}: {}", role, e)))?;
        Ok(Side { inst, fmu: fmu.clone(), role })
    }

    /// Turn a failed FMI call into the case's failure: "<role>: <function> returned <status>
    /// [at t = ... s]: <the FMU's messages>" (the fmpy path words it the same way).
    fn check<T>(&self, function: &str, r: Result<T, Fmi2Error>, t: Option<f64>) -> Result<T, Fail> {
        r.map_err(|e| {
            let status = match e {
                Fmi2Error::Discard => CaseStatus::Discard,
                Fmi2Error::Fatal => CaseStatus::Fatal,
                _ => CaseStatus::Error,
            };
            let at = t.map(|t| format!(" at t = {:.6} s", t)).unwrap_or_default();
            let msg = take_messages(&self.fmu.model_name);
            Fail { status, message: format!("{}: {} returned {}{}: {}", self.role, function, status.as_str(), at, msg) }
        })
    }

    /// Set values by name with each variable's type, grouped like the fmpy master's
    /// `Slave.set`: all reals in one fmi2SetReal, then booleans, then integers.
    fn set_values(&mut self, vals: &[(usize, Value)]) -> Result<(), Fail> {
        let (mut rv, mut rx, mut bv, mut bx, mut iv, mut ix) = (vec![], vec![], vec![], vec![], vec![], vec![]);
        for &(i, x) in vals {
            let v = &self.fmu.vars[i];
            match v.ty {
                VarType::Real => {
                    rv.push(v.vr);
                    rx.push(x.as_real());
                }
                VarType::Boolean => {
                    bv.push(v.vr);
                    bx.push(x.as_bool() as i32);
                }
                VarType::Integer => {
                    iv.push(v.vr);
                    ix.push(x.as_int().map_err(|e| Fail::plain(format!("{}: {}: {}", self.role, v.name, e)))?);
                }
                VarType::Other => return Err(Fail::plain(format!("{}: {} has a type this master cannot set", self.role, v.name))),
            }
        }
        if !rv.is_empty() {
            let r = self.inst.set_real(&rv, &rx);
            self.check("fmi2SetReal", r, None)?;
        }
        if !bv.is_empty() {
            let r = self.inst.set_boolean(&bv, &bx);
            self.check("fmi2SetBoolean", r, None)?;
        }
        if !iv.is_empty() {
            let r = self.inst.set_integer(&iv, &ix);
            self.check("fmi2SetInteger", r, None)?;
        }
        Ok(())
    }

    /// `Slave.get` of one variable: Real and Boolean are read, Integer is not (fmpy master).
    fn get_value(&mut self, i: usize) -> Result<Option<Value>, Fail> {
        let v = self.fmu.vars[i].clone();
        match v.ty {
            VarType::Real => {
                let mut x = [0.0];
                let r = self.inst.get_real(&[v.vr], &mut x);
                self.check("fmi2GetReal", r, None)?;
                Ok(Some(Value::Real(x[0])))
            }
            VarType::Boolean => {
                let mut x = [0];
                let r = self.inst.get_boolean(&[v.vr], &mut x);
                self.check("fmi2GetBoolean", r, None)?;
                Ok(Some(Value::Bool(x[0] != 0)))
            }
            _ => Ok(None),
        }
    }
}

/// One direction of the exchange: the outputs of one FMU that are inputs (same name) of the other.
struct Xfer {
    names: Vec<(usize, usize)>, // (index in source, index in destination)
    // fast path: real to real, one fmi2GetReal and one fmi2SetReal into a reused buffer
    real: Option<(Vec<u32>, Vec<u32>, Vec<f64>)>,
}

impl Xfer {
    fn new(src: &Fmu, dst: &Fmu) -> Xfer {
        let names: Vec<(usize, usize)> = src
            .vars
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output && !is_tlm_port(&v.name))
            .filter_map(|(i, v)| dst.index.get(&v.name).filter(|&&j| dst.vars[j].causality == Causality::Input).map(|&j| (i, j)))
            .collect();
        let all_real = names.iter().all(|&(i, j)| src.vars[i].ty == VarType::Real && dst.vars[j].ty == VarType::Real);
        let real = all_real.then(|| {
            (names.iter().map(|&(i, _)| src.vars[i].vr).collect(), names.iter().map(|&(_, j)| dst.vars[j].vr).collect(), vec![0.0; names.len()])
        });
        Xfer { names, real }
    }

    fn get(&mut self, src: &mut Side) -> Result<Vec<(usize, Value)>, Fail> {
        if let Some((from, _, buf)) = self.real.as_mut() {
            if !from.is_empty() {
                let r = src.inst.get_real(from, buf);
                src.check("fmi2GetReal", r, None)?;
            }
            return Ok(vec![]);
        }
        // general path, as `Slave.get`: the reals in one call, then each boolean
        let real: Vec<(usize, usize)> = self.names.iter().copied().filter(|&(i, _)| src.fmu.vars[i].ty == VarType::Real).collect();
        let mut out = Vec::new();
        if !real.is_empty() {
            let vrs: Vec<u32> = real.iter().map(|&(i, _)| src.fmu.vars[i].vr).collect();
            let mut x = vec![0.0; vrs.len()];
            let r = src.inst.get_real(&vrs, &mut x);
            src.check("fmi2GetReal", r, None)?;
            out.extend(real.iter().zip(x).map(|(&(_, j), x)| (j, Value::Real(x))));
        }
        for &(i, j) in &self.names {
            if src.fmu.vars[i].ty == VarType::Boolean {
                if let Some(x) = src.get_value(i)? {
                    out.push((j, x));
                }
            }
        }
        Ok(out)
    }

    fn set(&self, dst: &mut Side, vals: &[(usize, Value)]) -> Result<(), Fail> {
        if let Some((_, to, buf)) = self.real.as_ref() {
            if !to.is_empty() {
                let r = dst.inst.set_real(to, buf);
                dst.check("fmi2SetReal", r, None)?;
            }
            return Ok(());
        }
        dst.set_values(vals)
    }

    fn pass(&mut self, src: &mut Side, dst: &mut Side) -> Result<(), Fail> {
        let v = self.get(src)?;
        self.set(dst, &v)
    }
}

/// numpy's `interp(x, xp, fp)` for strictly increasing xp, with its arithmetic (values held
/// beyond the ends, `slope*(x - xp[j]) + fp[j]` inside), so both run paths set the same bits.
pub fn interp(x: f64, tab: &[(f64, f64)]) -> f64 {
    let n = tab.len();
    if x.is_nan() {
        return x;
    }
    if x <= tab[0].0 {
        return tab[0].1; // x == xp[0] gives fp[0] as well
    }
    if x >= tab[n - 1].0 {
        return tab[n - 1].1;
    }
    let j = tab.partition_point(|p| p.0 <= x) - 1; // xp[j] <= x < xp[j+1]
    let ((x0, y0), (x1, y1)) = (tab[j], tab[j + 1]);
    let slope = (y1 - y0) / (x1 - x0);
    let mut y = slope * (x - x0) + y0;
    if y.is_nan() {
        y = slope * (x - x1) + y1;
        if y.is_nan() && y0 == y1 {
            y = y0;
        }
    }
    y
}

fn resolve(fmu: &Fmu, role: &str, vals: &[(String, Value)], want: Causality, what: &str) -> Result<Vec<(usize, Value)>, String> {
    vals.iter()
        .map(|(n, x)| {
            let i = *fmu.index.get(n).ok_or_else(|| format!("{}: unknown {} '{}': {} has no variable of that name", role, what, n, fmu.model_name))?;
            let v = &fmu.vars[i];
            if v.causality != want {
                return Err(format!("{}: '{}' is not a {} of {} (its causality is {:?})", role, n, what, fmu.model_name, v.causality));
            }
            if v.ty == VarType::Other {
                return Err(format!("{}: '{}' of {} is neither Real, Integer nor Boolean", role, n, fmu.model_name));
            }
            if let (VarType::Integer, Err(e)) = (v.ty, x.as_int()) {
                return Err(format!("{}: '{}': {}", role, n, e));
            }
            Ok((i, *x))
        })
        .collect()
}

/// Run one case on fresh instances of `mech` and `drive` (see [`CaseSpec`]). Never panics on
/// bad input: an unknown name, a bad value or a failing FMI call give status error / discard
/// with a message, and the rows recorded up to there.
pub fn run_case(mech: &Arc<Fmu>, drive: &Arc<Fmu>, case: &CaseSpec) -> CaseResult {
    if let Ok(mut m) = MESSAGES.lock() {
        m.clear();
    }
    let mut out = CaseResult::error(String::new());
    match execute(mech, drive, case, &mut out) {
        Ok(()) => out.status = CaseStatus::Ok,
        Err(f) => {
            out.status = f.status;
            out.message = f.message;
        }
    }
    out
}

fn execute(mf: &Arc<Fmu>, df: &Arc<Fmu>, case: &CaseSpec, out: &mut CaseResult) -> Result<(), Fail> {
    // --- validate everything before any FMU call
    let (h, stop) = (case.step, case.stop_time);
    if !(h.is_finite() && h > 0.0) {
        return Err(Fail::plain(format!("step = {} must be finite and > 0", h)));
    }
    if !(stop.is_finite() && stop >= 0.0) {
        return Err(Fail::plain(format!("stop_time = {} must be finite and >= 0", stop)));
    }
    if let Some(r) = case.record_every {
        if !(r.is_finite() && r > 0.0) {
            return Err(Fail::plain(format!("record_every = {} must be finite and > 0", r)));
        }
    }
    let n_steps = (stop / h).round_ties_even();
    if n_steps > 1e9 {
        return Err(Fail::plain(format!("stop_time / step = {} steps is too many", n_steps)));
    }
    let n_steps = n_steps as usize;
    let every = ((case.record_every.unwrap_or(h) / h).round_ties_even().min(1e18) as u64).max(1) as usize;
    let mech_p = resolve(mf, "mechanics", &case.mechanics, Causality::Parameter, "parameter").map_err(Fail::plain)?;
    let drive_p = resolve(df, "drive", &case.drive, Causality::Parameter, "parameter").map_err(Fail::plain)?;
    let drive_in = resolve(df, "drive", &case.drive_inputs, Causality::Input, "input").map_err(Fail::plain)?;
    let mut tables: Vec<(u32, &[(f64, f64)])> = Vec::new();
    for (n, tab) in &case.input_tables {
        let r = resolve(df, "drive", &[(n.clone(), Value::Real(0.0))], Causality::Input, "input").map_err(Fail::plain)?;
        let v = &df.vars[r[0].0];
        if v.ty != VarType::Real {
            return Err(Fail::plain(format!("input_tables: '{}' is not a Real input", n)));
        }
        if tab.is_empty() || tab.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) || tab.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(Fail::plain(format!("input_tables: '{}' needs at least one [t, value] pair, finite, t strictly increasing", n)));
        }
        tables.push((v.vr, tab.as_slice()));
    }
    let is_real_output = |f: &Fmu, n: &str| f.var(n).is_some_and(|v| v.causality == Causality::Output && v.ty == VarType::Real);
    for n in &case.record {
        if !is_real_output(mf, n) && !is_real_output(df, n) {
            return Err(Fail::plain(format!("record: '{}' is not a Real output of {} or {}", n, mf.model_name, df.model_name)));
        }
    }
    // recorded channels as the fmpy master's recorder: mechanics outputs, then drive outputs
    // (model-description order), a drive name also recorded from the mechanics as "drive.NAME"
    fn pick<'a>(f: &'a Fmu, record: &[String]) -> Vec<&'a VarInfo> {
        f.vars.iter().filter(|v| v.causality == Causality::Output && v.ty == VarType::Real && record.contains(&v.name)).collect()
    }
    let (rec_m, rec_d) = (pick(mf, &case.record), pick(df, &case.record));
    let mut names: Vec<String> = rec_m.iter().map(|v| v.name.clone()).collect();
    for v in &rec_d {
        let clash = rec_m.iter().any(|m| m.name == v.name);
        names.push(if clash { format!("drive.{}", v.name) } else { v.name.clone() });
    }
    let rec_mv: Vec<u32> = rec_m.iter().map(|v| v.vr).collect();
    let rec_dv: Vec<u32> = rec_d.iter().map(|v| v.vr).collect();
    let mut limits: Vec<(usize, f64, f64)> = Vec::new();
    for (n, lo, hi) in &case.limits {
        let col = names.iter().position(|x| x == n).ok_or_else(|| Fail::plain(format!("limits: '{}' is not a recorded channel", n)))?;
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(Fail::plain(format!("limits: '{}' needs lower <= upper", n)));
        }
        limits.push((col, *lo, *hi));
    }
    out.names = names; // from here on, a failure keeps the channel names (and the rows so far)
    let width = 1 + out.names.len();
    out.rows = Vec::with_capacity(width * (n_steps / every + 2).min(1 << 24));

    // --- the sequence of cranefmu.master._start_pair
    let mut m = Side::new(mf, "mechanics")?;
    let mut d = Side::new(df, "drive")?;
    let stop_exp = stop * (1.0 + 1e-9) + h;
    for (s, p) in [(&mut m, &mech_p), (&mut d, &drive_p)] {
        let r = s.inst.setup_experiment(None, 0.0, Some(stop_exp));
        s.check("fmi2SetupExperiment", r, None)?;
        s.set_values(p)?;
    }
    d.set_values(&drive_in)?;
    let mut tab_buf: Vec<f64> = vec![0.0; tables.len()];
    let tab_vrs: Vec<u32> = tables.iter().map(|t| t.0).collect();
    let mut apply_tables = |d: &mut Side, t: f64| -> Result<(), Fail> {
        if tables.is_empty() {
            return Ok(());
        }
        for (b, (_, tab)) in tab_buf.iter_mut().zip(&tables) {
            *b = interp(t, tab);
        }
        let r = d.inst.set_real(&tab_vrs, &tab_buf);
        d.check("fmi2SetReal", r, Some(t)).map(|_| ())
    };
    apply_tables(&mut d, 0.0)?;
    for s in [&mut m, &mut d] {
        let r = s.inst.enter_initialization_mode();
        s.check("fmi2EnterInitializationMode", r, None)?;
    }
    // check_interface: this master (force/velocity) needs interface.mode = 0 in both
    let (im, id) = (mf.var("interface.mode").map(|v| v.vr), df.var("interface.mode").map(|v| v.vr));
    match (im, id) {
        (None, None) => {}
        (Some(a), Some(b)) => {
            let (mut x, mut y) = ([0], [0]);
            let r = m.inst.get_integer(&[a], &mut x);
            m.check("fmi2GetInteger", r, None)?;
            let r = d.inst.get_integer(&[b], &mut y);
            d.check("fmi2GetInteger", r, None)?;
            if x[0] != 0 || y[0] != 0 {
                return Err(Fail::plain(format!(
                    "interface.mode is {} in the mechanics and {} in the drive; this master (force/velocity) needs 0 in both",
                    x[0], y[0]
                )));
            }
        }
        _ => return Err(Fail::plain("only one FMU of the pair has interface.mode: they do not belong together".into())),
    }
    // calculated parameters of one FMU -> the parameter of the same name of the other
    for first in [true, false] {
        let (src, dst) = if first { (&mut m, &mut d) } else { (&mut d, &mut m) };
        let shared: Vec<(usize, usize)> = src
            .fmu
            .vars
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::CalculatedParameter && !is_tlm_port(&v.name))
            .filter_map(|(i, v)| dst.fmu.index.get(&v.name).filter(|&&j| dst.fmu.vars[j].causality == Causality::Parameter).map(|&j| (i, j)))
            .collect();
        for (i, j) in shared {
            if let Some(x) = src.get_value(i)? {
                dst.set_values(&[(j, x)])?;
            }
        }
    }
    let mut d2m = Xfer::new(df, mf);
    let mut m2d = Xfer::new(mf, df);
    for _ in 0..3 {
        d2m.pass(&mut d, &mut m)?;
        m2d.pass(&mut m, &mut d)?;
    }
    for s in [&mut m, &mut d] {
        let r = s.inst.exit_initialization_mode();
        s.check("fmi2ExitInitializationMode", r, None)?;
    }
    d2m.pass(&mut d, &mut m)?;
    m2d.pass(&mut m, &mut d)?;

    // --- stepping (cranefmu.master.cosimulate)
    let mut buf_m = vec![0.0; rec_mv.len()];
    let mut buf_d = vec![0.0; rec_dv.len()];
    let mut record = |m: &mut Side, d: &mut Side, out: &mut CaseResult, t: f64| -> Result<(), Fail> {
        if !rec_mv.is_empty() {
            let r = m.inst.get_real(&rec_mv, &mut buf_m);
            m.check("fmi2GetReal", r, Some(t))?;
        }
        if !rec_dv.is_empty() {
            let r = d.inst.get_real(&rec_dv, &mut buf_d);
            d.check("fmi2GetReal", r, Some(t))?;
        }
        out.rows.push(t);
        out.rows.extend_from_slice(&buf_m);
        out.rows.extend_from_slice(&buf_d);
        out.n += 1;
        let row = &out.rows[out.rows.len() - width..];
        for &(col, lo, hi) in &limits {
            let x = row[1 + col];
            if !(lo <= x && x <= hi) {
                return Err(Fail {
                    status: CaseStatus::Diverged,
                    message: format!("{} = {:.6e} outside [{:.6e}, {:.6e}] at t = {:.6} s", out.names[col], x, lo, hi, t),
                });
            }
        }
        Ok(())
    };
    record(&mut m, &mut d, out, 0.0)?;
    for k in 0..n_steps {
        let t = k as f64 * h; // the fmpy master's t = (k + 1) * step of the previous step
        apply_tables(&mut d, t)?;
        if case.jacobi {
            let um = d2m.get(&mut d)?;
            let ud = m2d.get(&mut m)?;
            d2m.set(&mut m, &um)?;
            m2d.set(&mut d, &ud)?;
            let r = m.inst.do_step(t, h, true);
            m.check("fmi2DoStep", r, Some(t))?;
            let r = d.inst.do_step(t, h, true);
            d.check("fmi2DoStep", r, Some(t))?;
        } else {
            d2m.pass(&mut d, &mut m)?;
            let r = m.inst.do_step(t, h, true);
            m.check("fmi2DoStep", r, Some(t))?;
            m2d.pass(&mut m, &mut d)?;
            let r = d.inst.do_step(t, h, true);
            d.check("fmi2DoStep", r, Some(t))?;
        }
        if (k + 1) % every == 0 || k + 1 == n_steps {
            record(&mut m, &mut d, out, (k + 1) as f64 * h)?;
        }
    }
    Ok(())
}
