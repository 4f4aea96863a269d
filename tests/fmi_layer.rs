//! The generic FMI layer over every FMU of the crate: state machine, value checks, logging,
//! FMU-state serialisation, GUID selection, independence of instances.

use crane_fmu::fmi::capi::select_model;
use crane_fmu::fmi::instance::{Instance, Logger, Mode, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind, Variability};
use crane_fmu::models::ALL;
use std::sync::{Arc, Mutex};

type Log = Arc<Mutex<Vec<(Status, String, String)>>>;

fn instance(info: &'static ModelInfo) -> (Instance, Log) {
    let log: Log = Arc::new(Mutex::new(Vec::new()));
    let l = log.clone();
    let logger = Logger::Rust(Box::new(move |s, c, m| l.lock().unwrap().push((s, c.to_string(), m.to_string()))));
    (Instance::new(info, "test", logger, false).unwrap(), log)
}

fn last_message(log: &Log) -> String {
    log.lock().unwrap().last().map(|x| x.2.clone()).unwrap_or_default()
}

fn initialized(info: &'static ModelInfo) -> (Instance, Log) {
    let (mut i, log) = instance(info);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok, "{}", last_message(&log));
    (i, log)
}

fn real_outputs(info: &ModelInfo) -> Vec<u32> {
    info.variables.iter().filter(|v| v.causality == Causality::Output && v.kind == Kind::Real).map(|v| v.vr).collect()
}

#[test]
fn wrong_call_order_is_an_error_with_a_message_and_reset_recovers() {
    for info in ALL {
        let (mut i, log) = instance(info);
        assert_eq!(i.do_step(0.0, 1e-3), Status::Error);
        assert!(last_message(&log).contains("illegal call sequence"), "{}", last_message(&log));
        assert_eq!(i.mode(), Mode::Error);
        // In the error state only diagnostics, state restore, reset and free are allowed.
        assert_eq!(i.enter_initialization_mode(), Status::Error);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.mode(), Mode::Instantiated);
        assert_eq!(i.exit_initialization_mode(), Status::Error, "exit before enter");
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.setup_experiment(None, 0.0, Some(1.0)), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.setup_experiment(None, 0.0, Some(1.0)), Status::Error, "setupExperiment in init mode");
        // fmi2Terminate before a step is complete is illegal, and get before init is too.
        let (mut j, _) = instance(info);
        let mut out = [0.0];
        assert_eq!(j.get_real(&[1], &mut out), Status::Error);
        let (mut k, _) = initialized(info);
        assert_eq!(k.terminate(), Status::Ok);
        assert_eq!(k.do_step(0.0, 1e-3), Status::Error);
    }
}

#[test]
fn nan_inputs_unknown_references_and_out_of_range_parameters_are_rejected_by_name() {
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Input) {
            let (mut i, log) = initialized(info);
            let before = i.values().clone();
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(i.set_real(&[v.vr], &[bad]), Status::Error);
                assert!(last_message(&log).contains(v.name), "{}", last_message(&log));
                assert_eq!(i.values(), &before, "a rejected call must not change any value");
                assert_eq!(i.reset(), Status::Ok);
                let _ = i.setup_experiment(None, 0.0, None);
                let _ = i.enter_initialization_mode();
                let _ = i.exit_initialization_mode();
            }
        }
        // Parameters with a strictly positive range refuse 0 and negative values.
        for v in info.variables.iter().filter(|v| v.causality == Causality::Parameter && v.min_exclusive) {
            let (mut i, log) = instance(info);
            assert_eq!(i.set_real(&[v.vr], &[0.0]), Status::Error, "{}", v.name);
            assert!(last_message(&log).contains(v.name));
            assert!(last_message(&log).contains("physical range"));
        }
        let (mut i, log) = instance(info);
        let n = info.variables.len() as u32;
        assert_eq!(i.set_real(&[n + 7], &[1.0]), Status::Error);
        assert!(last_message(&log).contains("unknown value reference"));
        // An output cannot be set; a fixed parameter cannot be set after initialisation.
        let out = real_outputs(info)[0];
        let (mut i, log) = initialized(info);
        assert_eq!(i.set_real(&[out], &[1.0]), Status::Error);
        assert!(last_message(&log).contains("cannot be set"));
        if let Some(p) = info.variables.iter().find(|v| v.causality == Causality::Parameter && v.variability == Variability::Fixed && v.kind == Kind::Real) {
            let (mut i, log) = initialized(info);
            assert_eq!(i.set_real(&[p.vr], &[p.min.unwrap_or(0.0) + 1.0]), Status::Error);
            assert!(last_message(&log).contains("fixed parameter"));
        }
        // A wrong type for a value reference.
        let (mut i, log) = instance(info);
        assert_eq!(i.set_integer(&[out], &[1]), Status::Error);
        assert!(last_message(&log).contains("not a Integer"));
    }
}

#[test]
fn communication_point_must_match_with_a_drift_tolerance() {
    for info in ALL {
        let (mut i, log) = initialized(info);
        assert_eq!(i.do_step(0.0, 1e-3), Status::Ok);
        // float drift of an accumulating master is accepted
        assert_eq!(i.do_step(1e-3 + 1e-15, 1e-3), Status::Ok);
        assert_eq!(i.do_step(0.5, 1e-3), Status::Error);
        assert!(last_message(&log).contains("does not match"));
        let (mut i, _) = initialized(info);
        for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert_eq!(i.do_step(0.0, h), Status::Error, "step {}", h);
            assert_eq!(i.reset(), Status::Ok);
            let _ = i.setup_experiment(None, 0.0, None);
            let _ = i.enter_initialization_mode();
            let _ = i.exit_initialization_mode();
        }
        // Variable communication step sizes.
        let (mut i, _) = initialized(info);
        let mut t = 0.0;
        for h in [1e-3, 5e-3, 2e-4, 1e-2] {
            assert_eq!(i.do_step(t, h), Status::Ok);
            t += h;
        }
        assert!((i.time() - t).abs() < 1e-15);
        // stopTime is honoured
        let (mut i, _) = instance(info);
        i.setup_experiment(None, 0.0, Some(0.01));
        i.enter_initialization_mode();
        i.exit_initialization_mode();
        assert_eq!(i.do_step(0.0, 0.02), Status::Error);
    }
}

#[test]
fn debug_logging_categories() {
    let (mut i, log) = instance(ALL[0]);
    assert_eq!(i.set_debug_logging(true, &["logEvents", "logAll"]), Status::Ok);
    // an unknown category is ignored with a warning; the instance stays usable
    assert_eq!(i.set_debug_logging(true, &["noSuchCategory"]), Status::Warning);
    assert!(last_message(&log).contains("unknown log category \"noSuchCategory\" ignored"));
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    // logAll traces calls; with logging off nothing but errors is reported
    let (mut i, log) = instance(ALL[0]);
    i.set_debug_logging(true, &[]);
    i.setup_experiment(None, 0.0, None);
    assert!(log.lock().unwrap().iter().any(|m| m.2.contains("fmi2SetupExperiment called")));
    let (mut i, log) = instance(ALL[0]);
    i.set_debug_logging(false, &[]);
    i.setup_experiment(None, 0.0, None);
    assert!(log.lock().unwrap().is_empty());
}

fn run(i: &mut Instance, t0: f64, n: usize, h: f64) -> Vec<Vec<f64>> {
    let outs = real_outputs(i.info);
    let mut rows = Vec::new();
    let mut t = t0;
    for _ in 0..n {
        assert_eq!(i.do_step(t, h), Status::Ok, "{} at t = {}", i.info.model_name, t);
        t += h;
        let mut y = vec![0.0; outs.len()];
        assert_eq!(i.get_real(&outs, &mut y), Status::Ok);
        rows.push(y);
    }
    rows
}

/// Drive a model with a plausible input so its states move.
fn excite(i: &mut Instance) {
    let info = i.info;
    for (name, x) in [("cylinder.force", 3.2e5), ("cylinder.velocity", 0.01), ("motor.torque", 200.0), ("motor.speed", 10.0)] {
        if let Some(v) = info.var_by_name(name).filter(|v| v.causality == Causality::Input) {
            assert_eq!(i.set_real(&[v.vr], &[x]), Status::Ok);
        }
    }
}

#[test]
fn serialized_state_continues_bit_for_bit_in_a_fresh_instance() {
    for info in ALL {
        let (mut a, _) = initialized(info);
        excite(&mut a);
        run(&mut a, 0.0, 200, 1e-3);
        let bytes = a.serialize("test").unwrap();
        let cont_a = run(&mut a, 0.2, 300, 1e-3);
        let (mut b, _) = instance(info);
        assert_eq!(b.deserialize("test", &bytes), Status::Ok);
        assert_eq!(b.mode(), Mode::StepComplete);
        let cont_b = run(&mut b, 0.2, 300, 1e-3);
        assert_eq!(cont_a, cont_b, "{}: restored run differs", info.model_name);
        // Rollback in the same instance too.
        assert_eq!(a.deserialize("test", &bytes), Status::Ok);
        assert_eq!(run(&mut a, 0.2, 300, 1e-3), cont_b);
        // Truncated, corrupted and foreign states are refused with a message.
        let (mut c, log) = initialized(info);
        assert_eq!(c.deserialize("test", &bytes[..bytes.len() - 9]), Status::Error);
        assert!(last_message(&log).contains("truncated"), "{}", last_message(&log));
        let mut bad = bytes.clone();
        bad[40] ^= 0x55;
        let (mut c, _) = initialized(info);
        assert_eq!(c.deserialize("test", &bad), Status::Error);
        for other in ALL.iter().filter(|o| o.guid() != info.guid()) {
            let (mut o, _) = initialized(other);
            let ob = o.serialize("test").unwrap();
            let (mut c, log) = initialized(info);
            assert_eq!(c.deserialize("test", &ob), Status::Error);
            assert!(last_message(&log).contains("another FMU"), "{}", last_message(&log));
        }
    }
}

#[test]
fn instances_are_independent_and_deterministic_across_threads() {
    for info in ALL {
        let sequential: Vec<Vec<Vec<f64>>> = (0..4)
            .map(|_| {
                let (mut i, _) = initialized(info);
                excite(&mut i);
                run(&mut i, 0.0, 500, 1e-3)
            })
            .collect();
        // 16 instances stepped in parallel threads (canBeInstantiatedOnlyOncePerProcess = false)
        let handles: Vec<_> = (0..16)
            .map(|_| {
                std::thread::spawn(move || {
                    let (mut i, _) = initialized(info);
                    excite(&mut i);
                    run(&mut i, 0.0, 500, 1e-3)
                })
            })
            .collect();
        let bits = |r: &Vec<Vec<f64>>| -> Vec<u64> { r.iter().flatten().map(|x| x.to_bits()).collect() };
        for h in handles {
            assert_eq!(bits(&h.join().unwrap()), bits(&sequential[0]), "{}: a parallel instance differs from the sequential run", info.model_name);
        }
        assert!(sequential.iter().all(|r| r == &sequential[0]));
    }
}

#[test]
fn guid_selects_the_model_and_a_wrong_guid_is_refused() {
    for info in ALL {
        assert!(std::ptr::eq(select_model(ALL, &info.guid(), None).ok().unwrap(), *info));
        assert!(std::ptr::eq(select_model(ALL, &info.guid(), Some(info.identifier)).ok().unwrap(), *info));
        let e = select_model(ALL, "{00000000-0000-0000-0000-000000000000}", Some(info.identifier)).err().unwrap();
        assert!(e.contains("wrong GUID"));
        for other in ALL.iter().filter(|o| o.guid() != info.guid()) {
            // the library file of one FMU refuses the GUID of another
            assert!(select_model(ALL, &other.guid(), Some(info.identifier)).is_err());
        }
    }
    assert!(select_model(ALL, "nonsense", None).is_err());
}

#[test]
fn outputs_are_finite_after_initialisation_and_steps() {
    for info in ALL {
        let (mut i, _) = initialized(info);
        excite(&mut i);
        for row in run(&mut i, 0.0, 100, 1e-3) {
            assert!(row.iter().all(|x| x.is_finite()));
        }
    }
}

#[test]
fn xml_allows_many_instances_per_process() {
    // The claim that the 16-thread test above makes true, in every modelDescription.xml.
    for info in ALL {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription").join(format!("{}.xml", info.model_name));
        let xml = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {}", path.display(), e));
        assert!(xml.contains(r#"canBeInstantiatedOnlyOncePerProcess="false""#), "{}", path.display());
        assert!(!xml.contains(r#"canBeInstantiatedOnlyOncePerProcess="true""#));
    }
}
