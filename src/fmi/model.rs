//! What a model provides to the generic FMI layer.
//!
//! A model is a small type that reads its parameters from [`Values`] when it is built, advances
//! its own states in [`Model::do_step`], writes its outputs back into [`Values`] and can save and
//! restore its states as plain `f64`s (for `fmi2GetFMUstate` and serialisation). It knows nothing
//! about C, the state machine or XML.

use super::units::Domain;
use super::vars::{Kind, Start, Var};

/// Values of all variables of one instance, indexed by value reference (= table index).
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub reals: Vec<f64>,
    pub ints: Vec<i32>,
    pub bools: Vec<bool>,
    pub strings: Vec<String>,
    /// First time derivative of each real input for the coming step
    /// (`fmi2SetRealInputDerivatives`); zero = hold the input constant. Reset after every step.
    pub input_derivatives: Vec<f64>,
}

impl Values {
    /// Start values of a table.
    pub fn from_table(vars: &[Var]) -> Values {
        let n = vars.len();
        let mut v = Values { reals: vec![0.0; n], ints: vec![0; n], bools: vec![false; n], strings: vec![String::new(); n], input_derivatives: vec![0.0; n] };
        for (i, var) in vars.iter().enumerate() {
            match var.start {
                Start::Real(x) => v.reals[i] = x,
                Start::Integer(x) => v.ints[i] = x,
                Start::Boolean(x) => v.bools[i] = x,
                Start::String(s) => v.strings[i] = s.to_string(),
                Start::None => {}
            }
        }
        v
    }
    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.reals[vr as usize]
    }
    #[inline]
    pub fn set_real(&mut self, vr: u32, x: f64) {
        self.reals[vr as usize] = x;
    }
    /// Time derivative of a real input over the coming step (0 unless the master set it).
    #[inline]
    pub fn real_derivative(&self, vr: u32) -> f64 {
        self.input_derivatives[vr as usize]
    }
    #[inline]
    pub fn boolean(&self, vr: u32) -> bool {
        self.bools[vr as usize]
    }
    #[inline]
    pub fn set_boolean(&mut self, vr: u32, x: bool) {
        self.bools[vr as usize] = x;
    }
    #[inline]
    pub fn integer(&self, vr: u32) -> i32 {
        self.ints[vr as usize]
    }
}

/// Result of one communication step of a model.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    Ok,
    /// The step could not be completed (e.g. the integrator could not meet its tolerance).
    /// The model's states are those at `last_successful_time`, and its outputs match them.
    Discard { message: String, last_successful_time: f64 },
    /// Unrecoverable for this instance.
    Error(String),
}

/// The equations of one FMU.
pub trait Model: Send {
    /// Compute start-time outputs (and calculated parameters) from the current values.
    /// Called at `fmi2ExitInitializationMode` and when outputs are read during initialisation.
    fn initialize(&mut self, time: f64, values: &mut Values) -> Result<(), String>;
    /// Advance from `time` to `time + step`. Inputs are in `values`; write outputs there.
    fn do_step(&mut self, time: f64, step: f64, values: &mut Values) -> StepOutcome;
    /// Append the model's dynamic state (integrator states, latches, step-size memory).
    fn save_state(&self, out: &mut Vec<f64>);
    /// Restore what [`Model::save_state`] wrote. The model was just built from the saved values.
    fn restore_state(&mut self, data: &[f64]) -> Result<(), String>;
    /// Recompute the outputs from the current states and the inputs in `values` without
    /// advancing time. Required of every model whose table declares a direct dependency
    /// (`Var::depends`): the FMI layer calls it on a get after an input was set between steps
    /// (and keeps only the outputs that depend on a changed input), and for
    /// `fmi2GetDirectionalDerivative` by finite differences.
    fn evaluate_outputs(&self, time: f64, values: &mut Values) -> Result<(), String> {
        let _ = (time, values);
        Err("this FMU does not recompute its outputs between steps".into())
    }
    /// Time derivative of `order` of output `vr` at the current time (`fmi2GetRealOutputDerivatives`).
    fn output_derivative(&self, time: f64, values: &Values, vr: u32, order: i32) -> Result<f64, String> {
        let _ = (time, values, order);
        Err(format!("no output derivative for value reference {}", vr))
    }
    /// A tunable parameter changed between steps: re-read it.
    fn parameters_changed(&mut self, values: &Values) -> Result<(), String> {
        let _ = values;
        Ok(())
    }
}

/// Default experiment written into the XML.
#[derive(Clone, Copy, Debug)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

/// Optional FMI 2.0 co-simulation capabilities of a model (`<CoSimulation>` attributes).
#[derive(Clone, Copy, Debug)]
pub struct Capabilities {
    /// `canInterpolateInputs`: the model uses first derivatives of its inputs inside a step.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`: orders answered by [`Model::output_derivative`].
    pub max_output_derivative_order: u32,
    /// `providesDirectionalDerivative`: [`Model::evaluate_outputs`] is implemented.
    pub provides_directional_derivative: bool,
}

impl Capabilities {
    /// Zero-order hold only.
    pub const BASIC: Capabilities = Capabilities { can_interpolate_inputs: false, max_output_derivative_order: 0, provides_directional_derivative: false };
    /// Input interpolation, first output derivatives and directional derivatives.
    pub const COUPLING: Capabilities = Capabilities { can_interpolate_inputs: true, max_output_derivative_order: 1, provides_directional_derivative: true };
}

/// Static description of one FMU: its table, its metadata and its constructor.
pub struct ModelInfo {
    /// `modelName` in the XML.
    pub model_name: &'static str,
    /// `modelIdentifier`: the name of the shared library inside the FMU.
    pub identifier: &'static str,
    pub description: &'static str,
    /// Where the equations come from (a paper, a standard; for documentation).
    pub source: &'static str,
    pub variables: &'static [Var],
    pub experiment: Experiment,
    /// Builds the model from validated values; `Err` names the offending parameter(s).
    pub create: fn(&Values) -> Result<Box<dyn Model>, String>,
    /// What a run of this FMU alone shows (default experiment, inputs at their start values),
    /// plain text for `documentation/index.html`. The equations are not copied here: they are
    /// documented once, with the model's code and in the project's docs pages.
    pub run_alone: &'static str,
    pub capabilities: Capabilities,
    /// The model's units, display units and event words (supplied by the models).
    pub domain: &'static Domain,
}

impl ModelInfo {
    /// The run-time part of the table check: start values inside their ranges, units and
    /// display units known. The structure (value reference = index, unique names, start
    /// presence and type, `min <= max`, dependencies on inputs) is checked when the crate
    /// compiles, by [`variables!`](crate::variables) ([`super::declare::table_fault`]).
    pub fn check_table(&self) -> Result<(), String> {
        for v in self.variables {
            match (v.kind, v.start) {
                (_, Start::None) => {}
                (Kind::Real, Start::Real(x)) => {
                    v.check_value(x).map_err(|e| format!("{}: start value: {}", self.model_name, e))?;
                }
                (Kind::Integer, Start::Integer(x)) => {
                    v.check_value(x as f64).map_err(|e| format!("{}: start value: {}", self.model_name, e))?;
                }
                (Kind::Boolean, Start::Boolean(_)) | (Kind::String, Start::String(_)) => {}
                _ => return Err(format!("{}: variable {} start has the wrong type", self.model_name, v.name)),
            }
            if !v.unit.is_empty() && self.domain.unit(v.unit).is_none() {
                return Err(format!("{}: unknown unit {} of {}", self.model_name, v.unit, v.name));
            }
            if !v.display_unit.is_empty() {
                match self.domain.display_unit(v.display_unit) {
                    Some(d) if d.unit == v.unit => {}
                    _ => return Err(format!("{}: display unit {} does not fit {} of {}", self.model_name, v.display_unit, v.unit, v.name)),
                }
            }
        }
        Ok(())
    }

    /// GUID derived from everything in the table that the XML states (FNV-1a, 128 bit).
    pub fn guid(&self) -> String {
        let mut h = Fnv128::new();
        h.write(self.model_name.as_bytes());
        h.write(self.identifier.as_bytes());
        h.write(format!("{:?}", self.capabilities).as_bytes());
        for v in self.variables {
            h.write(format!("{:?}|{}|{:?}|{:?}|{:?}|{:?}|{}|{}|{:?}|{:?}|{}|{:?}|{:?}", v.vr, v.name, v.kind, v.causality, v.variability, v.start, v.unit, v.display_unit, v.min, v.max, v.min_exclusive, v.out_of_range, v.depends_on).as_bytes());
        }
        let x = h.finish();
        let b = x.to_be_bytes();
        let hex: String = b.iter().map(|b| format!("{:02x}", b)).collect();
        format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
    }

    pub fn var_by_name(&self, name: &str) -> Option<&'static Var> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// 128-bit FNV-1a hash (GUIDs, state checksums). Not cryptographic; only for identity.
pub struct Fnv128(u128);
impl Fnv128 {
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    pub fn new() -> Self {
        Fnv128(0x6c62272e07bb014262b821756295c58d)
    }
    pub fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= *b as u128;
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }
    pub fn finish(&self) -> u128 {
        self.0
    }
}
impl Default for Fnv128 {
    fn default() -> Self {
        Self::new()
    }
}
