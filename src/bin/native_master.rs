//! Native co-simulation of a mechanics/drive FMU pair through the `fmi` crate's import API
//! (`crane_fmu::master`), Gauss-Seidel (mechanics first) or `--jacobi`.
//!
//! `cargo run --release --bin native_master -- dist/AugerLuffingMechanics.fmu dist/AugerLuffingDrive.fmu [--stop 300] [--step 1e-3] [--jacobi] [--csv out.csv] [--all]`
//! (`--all`: the CSV has every real output of both FMUs)

use crane_fmu::master::Pair;
use std::io::Write;

#[path = "common/args.rs"]
mod args;

const USAGE: &str = "usage: cargo run --release --bin native_master -- MECHANICS.fmu DRIVE.fmu [--stop 10] [--step 1e-3] [--jacobi] [--csv FILE] [--all]
Co-simulates a mechanics/drive FMU pair through the fmi crate's import API (Gauss-Seidel,
mechanics first; --jacobi: both from the last values) and prints the final boom angle, the peak
cap pressure and the cost per communication step. --csv writes a few outputs every 0.01 s
(--all: every real output of both FMUs).";

fn main() {
    let cli = args::parse(USAGE, &["--jacobi", "--all"], &["--stop", "--step", "--csv"], 2);
    if cli.positional.len() != 2 || !cli.positional.iter().all(|f| f.ends_with(".fmu")) {
        cli.fail("give the mechanics and the drive FMU");
    }
    let fmus: Vec<&String> = cli.positional.iter().collect();
    let arg = |k: &str| cli.value(k).map(|s| s.to_string());
    let stop: f64 = cli.num("--stop", 10.0);
    let h: f64 = cli.num("--step", 1e-3);
    let jacobi = cli.flag("--jacobi");
    let mut p = Pair::load(fmus[0], fmus[1]).unwrap_or_else(|e| panic!("{}", e));
    p.initialize();
    let wanted = ["boom.angle", "cylinder.cap_pressure", "cylinder.rod_pressure", "jointA.force", "cylinder.force"];
    let all = cli.flag("--all");
    let mut rec_m: Vec<String> = wanted.iter().filter(|n| p.mech.vr.contains_key(**n) && p.mech.outputs.contains(&n.to_string())).map(|s| s.to_string()).collect();
    let mut rec_d: Vec<String> = wanted.iter().filter(|n| p.drive.outputs.contains(&n.to_string())).map(|s| s.to_string()).collect();
    if all {
        // --all: every real output of both FMUs (the Wine test compares platforms on them)
        rec_m = p.mech.outputs.clone();
        rec_d = p.drive.outputs.clone();
    }
    let mut csv = arg("--csv").map(|f| std::io::BufWriter::new(std::fs::File::create(f).unwrap()));
    if let Some(w) = csv.as_mut() {
        writeln!(w, "time,{},{}", rec_m.join(","), rec_d.join(",")).unwrap();
    }
    let n = (stop / h).round() as usize;
    let every = (0.01 / h).round().max(1.0) as usize;
    let cap = p.drive.outputs.iter().find(|n| *n == "cylinder.cap_pressure").cloned();
    let mut peak_cap = f64::NEG_INFINITY;
    let wall = std::time::Instant::now();
    for k in 0..n {
        if let Err(e) = p.step(k as f64 * h, h, jacobi) {
            eprintln!("step {} failed: {}", k, e);
            std::process::exit(1);
        }
        if let Some(c) = &cap {
            peak_cap = peak_cap.max(p.drive.get(std::slice::from_ref(c))[0]);
        }
        if let Some(w) = csv.as_mut() {
            if k % every == 0 {
                let a = p.mech.get(&rec_m);
                let b = p.drive.get(&rec_d);
                let row: Vec<String> = a.iter().chain(b.iter()).map(|x| x.to_string()).collect();
                writeln!(w, "{},{}", (k + 1) as f64 * h, row.join(",")).unwrap();
            }
        }
    }
    let el = wall.elapsed().as_secs_f64();
    let angle = p.mech.outputs.iter().find(|n| n.contains("angle")).cloned();
    let a = angle.map(|n| p.mech.get(&[n])[0].to_degrees()).unwrap_or(f64::NAN);
    println!(
        "{} steps of {} s: boom angle {:.4} deg, peak cap pressure {:.4} MPa; wall {:.3} s = {:.2} us per communication step, real-time factor {:.0}",
        n, h, a, peak_cap / 1e6, el, el / n as f64 * 1e6, stop / el
    );
}
