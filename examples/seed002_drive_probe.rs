//! Seed-002 drive alone against a rigid slewing inertia (as the timing test in
//! tests/seed002_models.rs): prints integrator steps per doStep, for profiling with
//! `valgrind --tool=callgrind target/release/examples/seed002_drive_probe [step] [seconds] [name=value ...]`.
use crane_fmu::fmi::model::{Model, StepOutcome, Values};
use crane_fmu::models::slewing_drive::{self as sd, vr};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let h: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let t_end: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(20.0);
    let rpm = std::f64::consts::PI / 30.0;
    let mut v = Values::from_table(sd::VARIABLES);
    for a in args.iter().skip(3) {
        let (k, x) = a.split_once('=').expect("name=value");
        let var = sd::VARIABLES.iter().find(|w| w.name == k).unwrap_or_else(|| panic!("no variable {}", k));
        v.set_real(var.vr, x.parse().unwrap());
    }
    let mut d = sd::SlewingDrive::new(&v).unwrap();
    d.initialize(0.0, &mut v).unwrap();
    let (j, i) = (1.73e7, 3500.0);
    let (mut om, mut t, mut peak) = (0.0f64, 0.0, 0.0f64);
    let n = (t_end / h).round() as usize;
    let mut per_second = vec![0u64; t_end.ceil() as usize + 1];
    for _ in 0..n {
        let before = d.solver_stats().0;
        v.set_real(vr::MOTOR_SPEED, i * om);
        v.set_real(vr::SETPOINT, if t < 10.0 { 0.5 * rpm } else { 0.0 });
        assert!(matches!(d.do_step(t, h, &mut v), StepOutcome::Ok));
        om += i * v.real(vr::TORQUE) / j * h;
        peak = peak.max(om);
        per_second[t as usize] += d.solver_stats().0 - before;
        t += h;
    }
    println!("integrator steps per simulated second: {:?}", &per_second[..t_end.ceil() as usize]);
    let (acc, rej, rhs) = d.solver_stats();
    println!("{} doSteps of {} s: {:.2} steps, {:.2} rejected, {:.1} rhs per doStep; peak {:.6} rpm, final {:.6} rpm",
        n, h, acc as f64 / n as f64, rej as f64 / n as f64, rhs as f64 / n as f64, peak / rpm, om / rpm);
}
