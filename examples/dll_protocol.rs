//! FMI 2.0 protocol checks of the generic C-API layer on the binary of the platform this runs on,
//! loaded from packaged `.fmu` files through the `fmi` crate's importer. Built for
//! `x86_64-pc-windows-gnu` and run under Wine by `tests/python/test_wine.py`, it checks the win64
//! DLLs; on Linux it checks the linux64 libraries the same way.
//!
//! `dll_protocol FMU...` prints one line per check and `N passed, N failed`; exit status 1 on a
//! failure.
//!
//! Checks (FMI 2.0 standard, section 4.2.4 state machine of co-simulation):
//! * state machine: `fmi2DoStep` before initialisation and after `fmi2Terminate` is refused, a
//!   parameter cannot be set after initialisation;
//! * NaN refusal: a NaN input is refused and the input keeps its last value;
//! * FMU state round trip: get / serialize / deserialize / set the state, then the same steps give
//!   bit-identical outputs.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::fmi2::schema::Causality;
use fmi::traits::{FmiImport, FmiStatus};
use fmi::CS;

struct Fmu {
    import: Fmi2Import,
    inputs: Vec<(String, u32, f64)>,
    outputs: Vec<u32>,
    parameter: Option<(String, u32)>,
}

fn load(path: &str) -> Result<Fmu, String> {
    let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| format!("{}: {}", path, e))?;
    let md = import.model_description();
    let (mut inputs, mut outputs, mut parameter) = (vec![], vec![], None);
    for v in &md.model_variables.variables {
        if let fmi::fmi2::schema::ScalarVariableElement::Real(r) = &v.elem {
            match v.causality {
                Causality::Input => inputs.push((v.name.clone(), v.value_reference, r.start.unwrap_or(0.0))),
                Causality::Output => outputs.push(v.value_reference),
                Causality::Parameter if parameter.is_none() && v.variability == Some(fmi::fmi2::schema::Variability::Fixed) => parameter = Some((v.name.clone(), v.value_reference)),
                _ => {}
            }
        }
    }
    Ok(Fmu { import, inputs, outputs, parameter })
}

fn initialised(f: &Fmu, name: &str) -> Result<Instance<CS>, String> {
    let mut i = f.import.instantiate_cs(name, false, false).map_err(|e| format!("instantiate: {}", e))?;
    i.setup_experiment(None, 0.0, None).map_err(|e| format!("setupExperiment: {:?}", e))?;
    i.enter_initialization_mode().map_err(|e| format!("enterInitializationMode: {:?}", e))?;
    i.exit_initialization_mode().map_err(|e| format!("exitInitializationMode: {:?}", e))?;
    Ok(i)
}

fn outputs(i: &mut Instance<CS>, vrs: &[u32]) -> Vec<f64> {
    let mut v = vec![0.0; vrs.len()];
    i.get_real(vrs, &mut v).expect("fmi2GetReal");
    v
}

fn state_machine(f: &Fmu) -> Result<String, String> {
    let i = f.import.instantiate_cs("sm", false, false).map_err(|e| e.to_string())?;
    if i.do_step(0.0, 1e-3, true).is_ok() {
        return Err("fmi2DoStep accepted before initialisation".into());
    }
    drop(i);
    let mut i = initialised(f, "sm")?;
    i.do_step(0.0, 1e-3, true).map_err(|e| format!("first step: {:?}", e))?;
    i.terminate().map_err(|e| format!("terminate: {:?}", e))?;
    if i.do_step(1e-3, 1e-3, true).is_ok() {
        return Err("fmi2DoStep accepted after fmi2Terminate".into());
    }
    drop(i);
    let mut what = String::from("doStep before init and after terminate refused");
    if let Some((name, vr)) = &f.parameter {
        // a fresh instance: a refused call leaves the FMU in its error state (FMI 2.0)
        let mut i = initialised(f, "sm")?;
        if i.set_real(&[*vr], &[1.0]).is_ok() {
            return Err(format!("fmi2SetReal of parameter {} accepted after initialisation", name));
        }
        what.push_str(&format!(", parameter {} fixed after init", name));
    }
    Ok(what)
}

fn nan_refusal(f: &Fmu) -> Result<String, String> {
    let Some((name, vr, _)) = f.inputs.first().cloned() else { return Ok("no real input".into()) };
    let mut i = initialised(f, "nan")?;
    let mut before = [0.0];
    i.get_real(&[vr], &mut before).map_err(|e| format!("{:?}", e))?;
    if i.set_real(&[vr], &[f64::NAN]).is_ok() {
        return Err(format!("NaN accepted for input {}", name));
    }
    let mut after = [0.0];
    i.get_real(&[vr], &mut after).map_err(|e| format!("{:?}", e))?;
    if after[0].to_bits() != before[0].to_bits() {
        return Err(format!("{} changed from {} to {} by a refused NaN", name, before[0], after[0]));
    }
    Ok(format!("NaN refused for {}, value kept", name))
}

fn state_round_trip(f: &Fmu) -> Result<String, String> {
    let h = 1e-3;
    let mut i = initialised(f, "state")?;
    let mut t = 0.0;
    for _ in 0..50 {
        i.do_step(t, h, true).map_err(|e| format!("step: {:?}", e))?;
        t += h;
    }
    let s = i.get_fmu_state().map_err(|e| format!("fmi2GetFMUstate: {:?}", e))?;
    let bytes = i.serialize_fmu_state(&s).map_err(|e| format!("fmi2SerializeFMUstate: {:?}", e))?;
    let t_saved = t;
    let run = |i: &mut Instance<CS>, t0: f64| -> Result<Vec<u64>, String> {
        let mut t = t0;
        let mut trace = Vec::new();
        for _ in 0..200 {
            i.do_step(t, h, true).map_err(|e| format!("step: {:?}", e))?;
            t += h;
            trace.extend(outputs(i, &f.outputs).iter().map(|x| x.to_bits()));
        }
        Ok(trace)
    };
    let a = run(&mut i, t_saved)?;
    let restored = i.deserialize_fmu_state(&bytes).map_err(|e| format!("fmi2DeSerializeFMUstate: {:?}", e))?;
    let st = i.set_fmu_state(&restored);
    if st.ok().is_err() {
        return Err("fmi2SetFMUstate failed".into());
    }
    let b = run(&mut i, t_saved)?;
    if a != b {
        let k = a.iter().zip(&b).position(|(x, y)| x != y).unwrap_or(0);
        return Err(format!("outputs after the restored state differ (first at value {}: {} vs {})", k, f64::from_bits(a[k]), f64::from_bits(b[k])));
    }
    Ok(format!("{} serialized bytes, {} outputs x 200 steps bit-identical", bytes.len(), f.outputs.len()))
}

fn main() {
    let fmus: Vec<String> = std::env::args().skip(1).collect();
    if fmus.is_empty() || fmus.iter().any(|a| a == "-h" || a == "--help") {
        eprintln!("usage: dll_protocol FMU...");
        std::process::exit(2);
    }
    let (mut passed, mut failed) = (0, 0);
    for path in &fmus {
        let f = match load(path) {
            Ok(f) => f,
            Err(e) => {
                println!("FAIL {}: load: {}", path, e);
                failed += 1;
                continue;
            }
        };
        let name = f.import.model_description().model_name.clone();
        for (check, r) in [("state machine", state_machine(&f)), ("NaN refusal", nan_refusal(&f)), ("state round trip", state_round_trip(&f))] {
            match r {
                Ok(msg) => {
                    passed += 1;
                    println!("ok   {} {}: {}", name, check, msg)
                }
                Err(msg) => {
                    failed += 1;
                    println!("FAIL {} {}: {}", name, check, msg)
                }
            }
        }
    }
    println!("{} passed, {} failed", passed, failed);
    std::process::exit(if failed == 0 { 0 } else { 1 });
}
