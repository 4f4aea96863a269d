//! `cargo run --release --bin bench [-- --quick] [--no-python] [--write-docs]`: the benchmark
//! table, written to results/benchmarks.md (docs/benchmarks.md with `--write-docs`).
//!
//! Every figure is a ratio or a cost measured in this one run on the same machine:
//! 1. µs per fmi2DoStep at 1 ms of every FMU in dist/ against the pass-through FMU, through the
//!    native master (`fmi` import API) and through fmpy;
//! 2. real-time factor of each two-FMU co-simulation at 1 ms and 10 ms (Gauss-Seidel), native
//!    and fmpy master (plus the seed-003 pair at 20 ms, the largest step of the coupling
//!    study's 1 % accuracy);
//! 3. the monolithic SciPy script (benches/seed003_scipy.py) against the crate's monolithic
//!    reference at equal accuracy;
//! 4. cost per simulated second of the flexible-boom mechanics against the element count;
//! 5. heap allocations per fmi2DoStep (counting global allocator of this binary, FMUs run
//!    in-process through the crate's FMI layer) and resident memory per instance;
//! and the targets, met or not, from these figures.
//! The fmpy and SciPy figures come from `python3 benches/bench_python.py --summary FILE`, run
//! by this binary in the same run (skip with `--no-python`); it also writes
//! results/benchmarks_python.md (docs/ with `--write-docs`) with the details.

use crane_fmu::alloc_count::{allocations_per_step, CountingAllocator};
use crane_fmu::master::{Pair, Unit};
use crane_fmu::models::ALL;
use fmi::fmi2::instance::{CoSimulation, Common};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::time::Instant;

#[path = "common/args.rs"]
mod args;

const USAGE: &str = "usage: cargo run --release --bin bench [-- [--quick] [--no-python] [--write-docs]]
Benchmarks the FMUs in dist/ (build them first: cargo run --release --bin package):
per-doStep cost against the pass-through FMU, real-time factors, SciPy vs the monolithic
reference, element scaling, allocations and memory. Prints the table and writes
results/benchmarks.md and results/benchmarks_python.md.
  --quick       fewer steps and repeats (a smoke run; writes nothing)
  --no-python   skip benches/bench_python.py (the fmpy and SciPy columns)
  --write-docs  write docs/benchmarks.md and docs/benchmarks_python.md instead (committed files)";

/// Counting allocator (part 5): sees the allocations of the FMUs run in-process.
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Key/value lines of `benches/bench_python.py --summary`.
#[derive(Default)]
struct PySummary {
    pass_us: Option<f64>,
    step_us: HashMap<String, f64>,
    /// (pair "M+D", step) → (real-time factor, simulated span)
    rtf: HashMap<(String, String), (f64, f64)>,
    /// Rust reference: wall, rtol, max angle error, max cap-pressure error
    rust_ref: Option<[f64; 4]>,
    /// SciPy method → rtol, wall, max angle error, max cap-pressure error
    scipy: Vec<(String, [f64; 4])>,
}

fn run_python(quick: bool, out_dir: &str) -> Option<PySummary> {
    let path = std::env::temp_dir().join(format!("bench_python_summary_{}.txt", std::process::id()));
    let mut cmd = std::process::Command::new("python3");
    cmd.arg("benches/bench_python.py").arg("--summary").arg(&path);
    if quick {
        cmd.arg("--quick").arg("--out").arg(std::env::temp_dir().join("benchmarks_python_quick.md"));
    } else {
        cmd.arg("--out").arg(format!("{}/benchmarks_python.md", out_dir)); // docs/ only with --write-docs
    }
    eprintln!("running python3 benches/bench_python.py (fmpy and SciPy figures) ...");
    match cmd.status() {
        Ok(s) if s.success() => {}
        other => {
            eprintln!("bench_python.py failed ({:?}): fmpy and SciPy columns left empty", other);
            return None;
        }
    }
    let text = std::fs::read_to_string(&path).ok()?;
    let _ = std::fs::remove_file(&path);
    let mut s = PySummary::default();
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| w.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(f64::NAN);
        match w.first().copied() {
            Some("pass_us") => s.pass_us = Some(num(1)),
            Some("fmpy_step") => {
                s.step_us.insert(w[1].to_string(), num(2));
            }
            Some("fmpy_rtf") => {
                s.rtf.insert((w[1].to_string(), w[2].to_string()), (num(3), num(4)));
            }
            Some("rust_ref") => s.rust_ref = Some([num(1), num(2), num(3), num(4)]),
            Some("scipy") => s.scipy.push((w[1].to_string(), [num(2), num(3), num(4), num(5)])),
            _ => {}
        }
    }
    Some(s)
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{:.*}", digits, v),
        Some(_) => "failed".into(),
        None => "–".into(),
    }
}

fn dist(name: &str) -> String {
    format!("dist/{}.fmu", name)
}

/// One FMU instance stepped at 1 ms with plausible constant inputs (after warm-up steps).
struct Stepper {
    u: Unit,
    k: usize,
}

impl Stepper {
    fn new(name: &str, warmup: usize) -> Stepper {
        let mut u = Unit::load(&dist(name), "bench").unwrap();
        u.inst.setup_experiment(None, 0.0, None).unwrap();
        u.inst.enter_initialization_mode().unwrap();
        u.inst.exit_initialization_mode().unwrap();
        // Plausible inputs: the static holding force where the FMU computes one, else typical values.
        let hold = if u.calculated.contains(&"cylinder.initial_force".to_string()) { u.get(&["cylinder.initial_force".to_string()])[0] } else { 3.0e5 };
        for (inp, x) in [("cylinder.force", hold), ("cylinder.velocity", 0.005), ("motor.speed", 10.0), ("motor.torque", 50.0), ("u", 1.0)] {
            if u.inputs.contains(&inp.to_string()) {
                u.set(&[inp.to_string()], &[x]);
            }
        }
        let mut s = Stepper { u, k: 0 };
        s.run(warmup);
        s
    }
    /// µs per doStep over `n` further steps.
    fn run(&mut self, n: usize) -> f64 {
        let w = Instant::now();
        for _ in 0..n {
            self.u.inst.do_step(self.k as f64 * 1e-3, 1e-3, true).unwrap();
            self.k += 1;
        }
        w.elapsed().as_secs_f64() / n.max(1) as f64 * 1e6
    }
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = x.len();
    if n % 2 == 1 { x[n / 2] } else { 0.5 * (x[n / 2 - 1] + x[n / 2]) }
}

/// Blocks per FMU in part 1: each block times the FMU and, right before it, the pass-through
/// FMU; the ratio is the median of the block ratios (load bursts of the shared machine hit
/// single blocks, not the median).
const BLOCKS: usize = 7;

/// (median µs per doStep, median of the per-block ratios to the pass-through) of `name`
/// stepped `n` times per block, interleaved with `n_pass` pass-through steps.
fn per_step(name: &str, n: usize, pass: &mut Stepper, n_pass: usize) -> (f64, f64, f64) {
    let mut s = Stepper::new(name, (n / 10).max(10));
    let (mut us, mut ratios, mut floors) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..BLOCKS {
        let f = pass.run(n_pass);
        let c = s.run(n);
        us.push(c);
        floors.push(f);
        ratios.push(c / f);
    }
    (median(us), median(ratios), median(floors))
}

fn rss_kb() -> f64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    s.split_whitespace().nth(1).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0) * 4.0
}

fn main() {
    let cli = args::parse(USAGE, &["--quick", "--no-python", "--write-docs"], &[], 0);
    let quick = cli.flag("--quick");
    let no_python = cli.flag("--no-python");
    let out_dir = if cli.flag("--write-docs") { "docs" } else { "results" };
    let scale = if quick { 0.1 } else { 1.0 };
    let wall_total = Instant::now();
    let mut md = String::new();
    writeln!(md, "# Benchmarks\n\n`cargo run --release --bin bench` (release build; native master on the `fmi` crate's import API, and `python3 benches/bench_python.py` for the fmpy and SciPy columns, run by the same command). **One run on a shared 2-core machine loaded by other jobs: absolute times move from run to run; the figures that carry over are the ratios within this run.** Details of the Python side: [benchmarks_python.md](benchmarks_python.md); callgrind profile of the hot path, before and after: [benchmarks_profile.md](benchmarks_profile.md).\n").unwrap();

    // 1. per-step cost against the floor (native)
    let n_for = |name: &str| -> usize {
        let heavy = name.contains("Mechanics") && !name.starts_with("Auger");
        ((if heavy { 2_000.0 } else { 20_000.0 }) * scale) as usize
    };
    let mut pass = Stepper::new("PassThrough", 10_000);
    let n_pass = (30_000.0 * scale) as usize;
    let mut floors = vec![pass.run((200_000.0 * scale) as usize)];
    let mut costs = Vec::new();
    for m in ALL.iter().filter(|m| m.model_name != "PassThrough") {
        let (c, ratio, f) = per_step(m.model_name, n_for(m.model_name) / BLOCKS * 2, &mut pass, n_pass);
        floors.push(f);
        costs.push((m.model_name, c, ratio));
    }
    let floor = median(floors);

    // 2. real-time factors (native)
    let pairs = [
        ("AugerLuffingMechanics", "AugerLuffingDrive", 300.0, &[1e-3, 1e-2, 2e-2][..]),
        ("CraneLuffingMechanics", "CraneLuffingDrive", 10.0, &[1e-3, 1e-2][..]),
        ("SlewingCraneMechanics", "SlewingCraneDrive", 10.0, &[1e-3, 1e-2][..]),
        ("PileLuffingMechanics", "PileLuffingDrive", 30.0, &[1e-3, 1e-2][..]),
    ];
    let mut rtfs = Vec::new();
    for (m, d, span, steps) in pairs {
        for &h in steps {
            let span: f64 = span * scale;
            let mut p = match Pair::load(&dist(m), &dist(d)) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("{} + {}: {}", m, d, e);
                    continue;
                }
            };
            // Best of three runs from t = 0 (the least disturbed by other jobs on the machine).
            let n = (span / h).round() as usize;
            let mut el = f64::INFINITY;
            let mut ok = true;
            for run in 0..3 {
                if run > 0 {
                    p = Pair::load(&dist(m), &dist(d)).unwrap();
                }
                p.initialize();
                let w = Instant::now();
                for k in 0..n {
                    if p.step(k as f64 * h, h, false).is_err() {
                        ok = false;
                        break;
                    }
                }
                el = el.min(w.elapsed().as_secs_f64());
            }
            rtfs.push((m, d, h, span, el, if ok { Some(span / el) } else { None }));
        }
    }

    // 4. scaling with the element count
    let mut scaling = Vec::new();
    for name in ["CraneLuffingMechanics", "SlewingCraneMechanics"] {
        let mut pts = Vec::new();
        for ne in [4usize, 8, 16, 32, 64] {
            let c = per_step_with_elements(name, ne, ((if ne >= 32 { 300.0 } else { 1000.0 }) * scale) as usize);
            pts.push((ne as f64, c));
        }
        scaling.push((name, pts));
    }

    // 5. allocations (in-process) and memory per instance
    let allocs: Vec<(&str, (f64, f64))> = ALL.iter().map(|m| (m.model_name, allocations_per_step(m).unwrap_or((f64::NAN, f64::NAN)))).collect();
    let mut rss = Vec::new();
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
        rss.push((m.model_name, (rss_kb() - r0) / 20.0));
    }

    // fmpy and SciPy (same run)
    let py = if no_python { None } else { run_python(quick, out_dir) };
    let py_ref = py.as_ref();

    writeln!(md, "## 1. Cost per fmi2DoStep at 1 ms\n\nEach FMU alone, stepped at 1 ms with plausible constant inputs. Native: after warm-up steps, {} blocks per FMU, each block timing the PassThrough FMU right before the FMU; cost = median over the blocks, ratio = median of the per-block ratios (PassThrough row: median of all its blocks). fmpy: `FMU2Slave.doStep` with the same inputs, PassThrough measured interleaved, median. Ratio = cost / PassThrough's in the same master.\n\n| FMU | native µs per doStep | native ratio | fmpy µs per doStep | fmpy ratio |\n|---|---:|---:|---:|---:|", BLOCKS).unwrap();
    let pass_py = py_ref.and_then(|p| p.pass_us);
    writeln!(md, "| PassThrough | {:.3} | 1.0 | {} | 1.0 |", floor, fmt_opt(pass_py, 2)).unwrap();
    let mut py_ratios = Vec::new();
    for (name, c, ratio) in &costs {
        let f = py_ref.and_then(|p| p.step_us.get(*name).copied());
        let fr = match (f, pass_py) {
            (Some(a), Some(b)) => Some(a / b),
            _ => None,
        };
        if let Some(r) = fr {
            py_ratios.push((*name, r));
        }
        writeln!(md, "| {} | {:.3} | {:.1} | {} | {} |", name, c, ratio, fmt_opt(f, 2), fmt_opt(fr, 1)).unwrap();
    }

    writeln!(md, "\n## 2. Real-time factor of the two-FMU co-simulations (Gauss-Seidel, mechanics first)\n\nFrom t = 0 of each seed scenario (FMU start values). Native: this binary's master (`crane_fmu::master::Pair`, value references resolved once); fmpy: `python/cranemaster.py cosimulate` recording every 0.1 s (shorter spans, see benchmarks_python.md). 20 ms is the largest step at which the coupling study (docs/coupling_study.md) keeps the seed-003 metrics within 1 %.\n\n| system | step | native: simulated [s] | native wall [s] | native real-time factor | fmpy: simulated [s] | fmpy real-time factor |\n|---|---:|---:|---:|---:|---:|---:|").unwrap();
    for (m, d, h, span, el, rtf) in &rtfs {
        let key = (format!("{}+{}", m, d), format!("{}", h));
        let f = py_ref.and_then(|p| p.rtf.get(&key).copied());
        writeln!(md, "| {} + {} | {} ms | {} | {:.3} | {} | {} | {} |", m, d, h * 1e3, span, el, rtf.map(|r| format!("{:.0}", r)).unwrap_or("failed".into()), f.map(|x| format!("{}", x.1)).unwrap_or("–".into()), f.map(|x| fmt_opt(Some(x.0), 0)).unwrap_or("–".into())).unwrap();
    }

    writeln!(md, "\n## 3. Against what a user would write instead: SciPy vs the crate's monolithic reference (seed 003, 0–300 s)\n\nBoth are compared with the crate's tight reference (rtol 1e-9) on the 0.01 s output grid. The Rust reference (`reference` binary, Rosenbrock23 with the analytic Jacobian) runs at rtol 1e-6; the SciPy script's rtol is the loosest of a scan whose max |Δθ| and max |Δp_cap| are both no larger than the Rust reference's (equal accuracy). Wall times: Rust as printed by the binary (integration, best of 5), SciPy best of 3 including the dense-output fill of the grid.\n\n| program | rtol | wall [s] | max \\|Δθ\\| [rad] | max \\|Δp_cap\\| [MPa] | wall / Rust |\n|---|---:|---:|---:|---:|---:|").unwrap();
    let mut scipy_best: Option<f64> = None;
    let mut ref_wall: Option<f64> = None;
    if let Some(p) = py_ref {
        if let Some(r) = p.rust_ref {
            ref_wall = Some(r[0]);
            writeln!(md, "| Rust `reference` | {:e} | {:.3} | {:.2e} | {:.2e} | 1 |", r[1], r[0], r[2], r[3] / 1e6).unwrap();
            for (m, x) in &p.scipy {
                scipy_best = Some(scipy_best.map_or(x[1], |b: f64| b.min(x[1])));
                writeln!(md, "| SciPy solve_ivp {} | {:e} | {:.3} | {:.2e} | {:.2e} | {:.1}× |", m, x[0], x[1], x[2], x[3] / 1e6, x[1] / r[0]).unwrap();
            }
        }
    } else {
        writeln!(md, "| (not run: --no-python) | | | | | |").unwrap();
    }

    writeln!(md, "\n## 4. Flexible-boom mechanics: cost per simulated second against the element count\n\n| FMU | elements | µs per doStep (1 ms) | s per simulated s |\n|---|---:|---:|---:|").unwrap();
    for (name, pts) in &scaling {
        for (ne, c) in pts {
            writeln!(md, "| {} | {} | {:.1} | {:.3} |", name, ne, c, c * 1e-6 * 1000.0).unwrap();
        }
        let (n0, c0) = pts[0];
        let (n1, c1) = pts[pts.len() - 1];
        writeln!(md, "| {} | fitted exponent (4 → {}) | {:.2} | |", name, n1, (c1 / c0).ln() / (n1 / n0).ln()).unwrap();
    }

    writeln!(md, "\n## 5. Memory and allocation\n\nHeap allocations inside fmi2DoStep in steady operation: this binary's counting global allocator around 1000 doSteps of 1 ms of each FMU run in-process through the crate's FMI layer (the same code as the .so; inputs as in tests/alloc.rs, which asserts the zeros). Resident memory: growth of VmRSS per instance over 20 instances loaded through the `fmi` importer (includes its unzip directory and the loaded library).\n\n| FMU | allocations per doStep | bytes per doStep | resident memory per instance [kB] |\n|---|---:|---:|---:|").unwrap();
    for ((name, (a, b)), (_, r)) in allocs.iter().zip(&rss) {
        writeln!(md, "| {} | {:.2} | {:.0} | {:.0} |", name, a, b, r).unwrap();
    }

    // Targets
    writeln!(md, "\n## Targets (issue 8)\n").unwrap();
    let verdict = |ok: bool| if ok { "**met**" } else { "**not met**" };
    if let (Some(s), Some(r)) = (scipy_best, ref_wall) {
        let x = s / r;
        writeln!(md, "* Monolithic reference ≥ 20× faster than the SciPy script at equal accuracy: {} — {:.1}× (fastest SciPy method {:.3} s vs {:.3} s).{}", verdict(x >= 20.0), x, s, r, if x >= 20.0 { "" } else { " Why: see docs/benchmarks_profile.md (the reference already integrates freely between the valve-ramp breakpoints and fills the grid from the ode23s interpolant)." }).unwrap();
    } else {
        writeln!(md, "* Monolithic reference ≥ 20× faster than the SciPy script: not measured in this run (--no-python).").unwrap();
    }
    let find = |m: &str, h: f64| rtfs.iter().find(|r| r.0 == m && (r.2 - h).abs() < 1e-12).and_then(|r| r.5);
    if let Some(r20) = find("AugerLuffingMechanics", 2e-2) {
        let vs = scipy_best.map(|s| s / (300.0 * scale / r20));
        writeln!(md, "* Two-FMU co-simulation, best scheme (Gauss-Seidel) at the largest step within 1 % (20 ms), native: ≥ 2000× real time and ≥ 4× faster than the SciPy script: {} — {:.0}× real time{}.", verdict(r20 >= 2000.0 && vs.map_or(true, |v| v >= 4.0)), r20, vs.map(|v| format!(", {:.1}× faster than SciPy (300 s in {:.3} s)", v, 300.0 / r20)).unwrap_or_default()).unwrap();
    }
    if let Some(r1) = find("AugerLuffingMechanics", 1e-3) {
        writeln!(md, "* Seed-003 pair at 1 ms, native: ≥ 500× real time: {} — {:.0}× (best of three runs).{}", verdict(r1 >= 500.0), r1, if r1 >= 500.0 { "" } else { " Why: at 1 ms every communication step costs each FMU at least one full Rosenbrock step (Jacobian, LU, three right-hand sides) plus six FMI calls and their checks; instruction counts per communication step in docs/benchmarks_profile.md." }).unwrap();
    }
    let worst = costs.iter().map(|(n, _, r)| (*n, *r)).fold(("", 0.0f64), |a, b| if b.1 > a.1 { b } else { a });
    let within: Vec<String> = costs.iter().filter(|(_, _, r)| *r <= 10.0).map(|(n, _, r)| format!("{} {:.1}×", n, r)).collect();
    let over: Vec<String> = costs.iter().filter(|(_, _, r)| *r > 10.0).map(|(n, _, r)| format!("{} {:.0}×", n, r)).collect();
    writeln!(md, "* Each FMU's doStep at 1 ms within 10× the pass-through, native master: {} — within: {}; over: {} (worst {}). The pass-through floor is {:.3} µs, the bare FMI call with its state and finiteness checks; one stiff implicit step (Jacobian, LU of the Rosenbrock matrix, three right-hand sides) of even the smallest model costs several empty calls, and the flexible booms carry 50–100 states. Deterministic instruction-count ratios: docs/benchmarks_profile.md.", verdict(over.is_empty()), if within.is_empty() { "none".into() } else { within.join(", ") }, if over.is_empty() { "none".into() } else { over.join(", ") }, worst.0, floor).unwrap();
    if !py_ratios.is_empty() {
        let over_py: Vec<String> = py_ratios.iter().filter(|(_, r)| *r > 10.0).map(|(n, r)| format!("{} {:.1}×", n, r)).collect();
        writeln!(md, "* The same through fmpy (`FMU2Slave`, the master most of our tests and users run): {} — {} of {} FMUs within 10×{}.", verdict(over_py.is_empty()), py_ratios.len() - over_py.len(), py_ratios.len(), if over_py.is_empty() { String::new() } else { format!("; over: {}", over_py.join(", ")) }).unwrap();
    }
    let nonzero: Vec<String> = allocs.iter().filter(|(_, (a, _))| !(*a == 0.0)).map(|(n, (a, _))| format!("{} {:.2}", n, a)).collect();
    writeln!(md, "* Zero heap allocations inside doStep in steady operation: {} — {}.{}", verdict(nonzero.is_empty()), if nonzero.is_empty() { "0 for every FMU".to_string() } else { format!("allocating per doStep: {}", nonzero.join(", ")) }, if nonzero.is_empty() { "" } else { " Why: the flexible-boom mechanics FMUs (seeds 000/002) build nalgebra temporaries in their output evaluation; they are being reworked by their owners (element scaling), tests/alloc.rs keeps them listed as known. Every other FMU: 0." }).unwrap();
    writeln!(md, "\nWhole benchmark run: {:.0} s.", wall_total.elapsed().as_secs_f64()).unwrap();

    print!("{}", md);
    if !quick {
        let path = format!("{}/benchmarks.md", out_dir);
        std::fs::create_dir_all(out_dir).unwrap();
        std::fs::write(&path, &md).unwrap();
        eprintln!("wrote {}", path);
    }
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
