//! `cargo run --release --bin bench [-- --quick]`: the benchmark table (docs/benchmarks.md).
//!
//! Every figure is a ratio or a cost measured in this one run on the same machine:
//! 1. µs per fmi2DoStep at 1 ms of every FMU in dist/ against the pass-through FMU, through the
//!    native master (`fmi` import API);
//! 2. real-time factor of each two-FMU co-simulation at 1 ms and 10 ms (Gauss-Seidel, native);
//! 4. cost per simulated second of the flexible-boom mechanics against the element count;
//! 5. resident memory per instance.
//! (Part 3, the SciPy comparison, and the fmpy column are `python3 benches/bench_python.py`.)

use crane_fmu::master::{Pair, Unit};
use fmi::fmi2::instance::{CoSimulation, Common};
use crane_fmu::models::ALL;
use std::fmt::Write as _;
use std::time::Instant;

fn dist(name: &str) -> String {
    format!("dist/{}.fmu", name)
}

/// µs per doStep of one FMU stepped `n` times at 1 ms with plausible inputs.
fn per_step(name: &str, n: usize, params: &[(&str, f64)]) -> f64 {
    let mut u = Unit::load(&dist(name), "bench").unwrap();
    u.inst.setup_experiment(None, 0.0, None).unwrap();
    let ps: Vec<(String, f64)> = params.iter().filter(|(p, _)| u.parameters.contains(&p.to_string())).map(|(p, x)| (p.to_string(), *x)).collect();
    for (p, x) in &ps {
        u.set(std::slice::from_ref(p), &[*x]);
    }
    u.inst.enter_initialization_mode().unwrap();
    u.inst.exit_initialization_mode().unwrap();
    // Plausible inputs: the static holding force where the FMU computes one, else typical values.
    let hold = if u.calculated.contains(&"cylinder.initial_force".to_string()) { u.get(&["cylinder.initial_force".to_string()])[0] } else { 3.0e5 };
    for (inp, x) in [("cylinder.force", hold), ("cylinder.velocity", 0.005), ("motor.speed", 10.0), ("u", 1.0)] {
        if u.inputs.contains(&inp.to_string()) {
            u.set(&[inp.to_string()], &[x]);
        }
    }

    for k in 0..(n / 10).max(10) {
        u.inst.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
    }
    let t0 = (n / 10).max(10);
    let w = Instant::now();
    for k in 0..n {
        u.inst.do_step((t0 + k) as f64 * 1e-3, 1e-3, true).unwrap();
    }
    w.elapsed().as_secs_f64() / n as f64 * 1e6
}

fn rss_kb() -> f64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    s.split_whitespace().nth(1).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0) * 4.0
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let scale = if quick { 0.1 } else { 1.0 };
    let mut md = String::new();
    writeln!(md, "# Benchmarks\n\n`cargo run --release --bin bench` (native master on the `fmi` crate's import API), one run on this machine (2 cores, shared: figures are ratios within the run). Python columns: `python3 benches/bench_python.py`.\n").unwrap();

    // 1. per-step cost against the floor
    let n_for = |name: &str| -> usize {
        let heavy = name.contains("Mechanics") && !name.starts_with("Auger");
        ((if heavy { 2_000.0 } else { 20_000.0 }) * scale) as usize
    };
    let floor = per_step("PassThrough", (200_000.0 * scale) as usize, &[]);
    writeln!(md, "## 1. Cost per fmi2DoStep at 1 ms (native master)\n\n| FMU | µs per doStep | ratio to pass-through |\n|---|---:|---:|").unwrap();
    writeln!(md, "| PassThrough | {:.3} | 1.0 |", floor).unwrap();
    let mut costs = Vec::new();
    for m in ALL.iter().filter(|m| m.model_name != "PassThrough") {
        let c = per_step(m.model_name, n_for(m.model_name), &[]);
        costs.push((m.model_name, c));
        writeln!(md, "| {} | {:.2} | {:.0} |", m.model_name, c, c / floor).unwrap();
    }

    // 2. real-time factors of the two-FMU co-simulations
    writeln!(md, "\n## 2. Real-time factor of the two-FMU co-simulations (native master, Gauss-Seidel)\n\n| system | step | simulated | wall [s] | real-time factor |\n|---|---:|---:|---:|---:|").unwrap();
    for (m, d, span) in [("AugerLuffingMechanics", "AugerLuffingDrive", 300.0), ("CraneLuffingMechanics", "CraneLuffingDrive", 10.0), ("SlewingCraneMechanics", "SlewingCraneDrive", 10.0)] {
        for h in [1e-3f64, 1e-2] {
            let span: f64 = span * scale;
            let mut p = Pair::load(&dist(m), &dist(d)).unwrap();
            p.initialize();
            let n = (span / h).round() as usize;
            let w = Instant::now();
            let mut ok = true;
            for k in 0..n {
                if p.step(k as f64 * h, h, false).is_err() {
                    ok = false;
                    break;
                }
            }
            let el = w.elapsed().as_secs_f64();
            writeln!(md, "| {} + {} | {} ms | {} s | {:.3} | {} |", m, d, h * 1e3, span, el, if ok { format!("{:.0}", span / el) } else { "failed".into() }).unwrap();
        }
    }

    // 4. scaling with the element count
    writeln!(md, "\n## 4. Flexible-boom mechanics: cost per simulated second against the element count\n\n| FMU | elements | µs per doStep (1 ms) | s per simulated s |\n|---|---:|---:|---:|").unwrap();
    for name in ["CraneLuffingMechanics", "SlewingCraneMechanics"] {
        let mut pts = Vec::new();
        for ne in [4usize, 8, 16, 32] {
            let c = per_step_with_elements(name, ne, ((if ne >= 32 { 300.0 } else { 1000.0 }) * scale) as usize);
            pts.push((ne as f64, c));
            writeln!(md, "| {} | {} | {:.1} | {:.3} |", name, ne, c, c * 1e-6 * 1000.0).unwrap();
        }
        let (n0, c0) = pts[0];
        let (n1, c1) = pts[pts.len() - 1];
        writeln!(md, "| {} | fitted exponent (4 → {}) | {:.2} | |", name, n1, (c1 / c0).ln() / (n1 / n0).ln()).unwrap();
    }

    // 5. memory per instance
    writeln!(md, "\n## 5. Memory\n\nAllocations inside fmi2DoStep: `cargo test --release --test alloc -- --nocapture` (0 for the seed-003 and drive FMUs).\n\n| FMU | resident memory per instance [kB] |\n|---|---:|").unwrap();
    for m in ALL.iter() {
        let r0 = rss_kb();
        let mut keep = Vec::new();
        for k in 0..20 {
            let mut u = Unit::load(&dist(m.model_name), &format!("m{}", k)).unwrap();
            u.inst.setup_experiment(None, 0.0, None).unwrap();
            u.inst.enter_initialization_mode().unwrap();
            u.inst.exit_initialization_mode().unwrap();
            keep.push(u);
        }
        let r1 = rss_kb();
        writeln!(md, "| {} | {:.0} (incl. the importer's unzip and library) |", m.model_name, (r1 - r0) / 20.0).unwrap();
    }
    print!("{}", md);
    if !quick {
        std::fs::create_dir_all("docs").unwrap();
        std::fs::write("docs/benchmarks.md", &md).unwrap();
        eprintln!("wrote docs/benchmarks.md");
    }
    let _ = costs;
}

fn per_step_with_elements(name: &str, elements: usize, n: usize) -> f64 {

    let info = ALL.iter().find(|m| m.model_name == name).unwrap();
    let evr = info.var_by_name("boom.elements").unwrap().vr;
    let mut u = Unit::load(&dist(name), "bench").unwrap();
    u.inst.setup_experiment(None, 0.0, None).unwrap();
    u.inst.set_integer(&[evr], &[elements as i32]).unwrap();
    u.inst.enter_initialization_mode().unwrap();
    u.inst.exit_initialization_mode().unwrap();
    let hold = if u.calculated.contains(&"cylinder.initial_force".to_string()) { u.get(&["cylinder.initial_force".to_string()])[0] } else { 3.0e5 };
    for (inp, x) in [("cylinder.force", hold), ("motor.torque", 50.0)] {
        if u.inputs.contains(&inp.to_string()) {
            u.set(&[inp.to_string()], &[x]);
        }
    }
    for k in 0..20 {
        u.inst.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
    }
    let w = Instant::now();
    for k in 0..n {
        u.inst.do_step((20 + k) as f64 * 1e-3, 1e-3, true).unwrap();
    }
    w.elapsed().as_secs_f64() / n as f64 * 1e6
}
