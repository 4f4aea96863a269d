//! Small fixed workloads for `valgrind --tool=callgrind` (deterministic instruction counts of
//! the hot path; see docs/benchmarks.md, "Profile"):
//!
//! * `profile pair MECH.fmu DRIVE.fmu STOP STEP`: native-master co-simulation (Gauss-Seidel),
//!   exactly the loop of the benchmark's part 2;
//! * `profile reference STOP RTOL`: the monolithic seed-003 reference, no CSV;
//! * `profile single FMU.fmu N [hold]`: N doSteps of 1 ms of one FMU (the loop of part 1); with
//!   `hold`, the inputs of part 1 first (`cylinder.force` = `cylinder.initial_force` where the
//!   FMU computes one, `motor.torque` = 50 N·m where it has that input), else the start values;
//! * `profile model NAME N [vr=value ...]`: N steps of one model without the C API (source lines
//!   resolve in this binary).

use crane_fmu::master::{Pair, Unit};
use fmi::fmi2::instance::{CoSimulation, Common};

#[path = "common/args.rs"]
mod args;

const USAGE: &str = "usage: profile pair MECH.fmu DRIVE.fmu STOP STEP | reference STOP RTOL | single FMU.fmu N [hold] | model NAME N [vr=value ...]
Fixed workloads for valgrind --tool=callgrind; build with line tables:
  cargo build --profile profiling --bin profile
  valgrind --tool=callgrind target/profiling/profile pair dist/AugerLuffingMechanics.fmu dist/AugerLuffingDrive.fmu 2 1e-3";

fn main() {
    let cli = args::parse(USAGE, &[], &[], 64);
    // a[0] is the program, as in std::env::args()
    let a: Vec<String> = std::iter::once(String::from("profile")).chain(cli.positional.iter().cloned()).collect();
    let num = |i: usize| -> f64 { cli.pos_num(i - 1, "number") };
    match a.get(1).map(|s| s.as_str()) {
        Some("pair") => {
            let mut p = Pair::load(&a[2], &a[3]).unwrap();
            p.initialize();
            let (stop, h) = (num(4), num(5));
            let n = (stop / h).round() as usize;
            for k in 0..n {
                p.step(k as f64 * h, h, false).unwrap();
            }
            println!("{} communication steps", n);
        }
        Some("reference") => {
            let r = crane_fmu::reference::seed003_reference_default(num(2), num(3), 0.01);
            println!("{} steps, {} rejected, latch {:?}", r.n_steps, r.n_rejected, r.latch_time);
        }
        Some("single") => {
            let mut u = Unit::load(&a[2], "profile").unwrap();
            u.inst.setup_experiment(None, 0.0, None).unwrap();
            u.inst.enter_initialization_mode().unwrap();
            u.inst.exit_initialization_mode().unwrap();
            if a.get(4).map(|s| s.as_str()) == Some("hold") {
                let f0 = "cylinder.initial_force".to_string();
                let hold = if u.calculated.contains(&f0) { u.get(&[f0])[0] } else { 3.0e5 };
                for (inp, x) in [("cylinder.force", hold), ("motor.torque", 50.0)] {
                    if u.inputs.contains(&inp.to_string()) {
                        u.set(&[inp.to_string()], &[x]);
                    }
                }
            }
            let n = num(3) as usize;
            for k in 0..n {
                u.inst.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
            }
            println!("{} doSteps", n);
        }
        Some("model") => {
            // The model alone, without the C API (source lines resolve in this binary):
            // `profile model MODEL_NAME N [vr=value ...]`.
            let info = crane_fmu::models::ALL.iter().find(|m| m.model_name == a[2]).expect("model name");
            let mut v = crane_fmu::fmi::model::Values::from_table(info.variables);
            for kv in &a[4..] {
                let (k, x) = kv.split_once('=').expect("vr=value");
                v.reals[k.parse::<usize>().expect("vr")] = x.parse().expect("value");
            }
            let mut m = (info.create)(&v).unwrap();
            m.initialize(0.0, &mut v).unwrap();
            let n = num(3) as usize;
            for k in 0..n {
                let _ = m.do_step(k as f64 * 1e-3, 1e-3, &mut v);
            }
            println!("{} model steps", n);
        }
        _ => cli.fail("give a workload"),
    }
}
