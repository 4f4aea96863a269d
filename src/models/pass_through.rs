//! A trivial pass-through FMU (y = u, no states): the floor against which the benchmark
//! measures the cost of the crane FMUs' `fmi2DoStep` in the same master.

use crate::fmi::model::{Capabilities, Experiment, Model, ModelInfo, StepOutcome, Values};

crate::variables! {
    TIME: time(),
    U: input("u", 0.0, "", "Input, copied to y"),
    Y: output("y", "", "Output y = u (direct feedthrough)").depends(&[vr::U]),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "PassThrough",
    identifier: "pass_through",
    description: "Trivial pass-through FMU (y = u): the benchmark floor for the per-step cost of the FMI layer",
    source: "none (benchmark reference)",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3, tolerance: 1e-6 },
    create: |_| Ok(Box::new(PassThrough)),
    run_alone: "y = u: the output equals the input at every communication point (u starts at 0, so y stays 0).",
    capabilities: Capabilities::BASIC,
    domain: &super::units::DOMAIN,
};

pub struct PassThrough;

impl Model for PassThrough {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        v.set_real(vr::Y, v.real(vr::U));
        Ok(())
    }
    fn do_step(&mut self, _time: f64, _step: f64, v: &mut Values) -> StepOutcome {
        v.set_real(vr::Y, v.real(vr::U));
        StepOutcome::Ok
    }
    fn evaluate_outputs(&self, _time: f64, v: &mut Values) -> Result<(), String> {
        v.set_real(vr::Y, v.real(vr::U));
        Ok(())
    }
    fn save_state(&self, _out: &mut Vec<f64>) {}
    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.is_empty() {
            Ok(())
        } else {
            Err("pass-through state must be empty".into())
        }
    }
}
