//! Native co-simulation of a mechanics/drive FMU pair through the `fmi` crate's import API
//! (`crane_fmu::master`), Gauss-Seidel (mechanics first) or `--jacobi`.
//!
//! `cargo run --release --bin native_master -- dist/AugerLuffingMechanics.fmu dist/AugerLuffingDrive.fmu [--stop 300] [--step 1e-3] [--jacobi] [--csv out.csv] [--all]`
//! (`--all`: the CSV has every real output of both FMUs)

use crane_fmu::master::Pair;
use std::io::Write;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: &str| args.iter().position(|a| a == k).and_then(|i| args.get(i + 1)).cloned();
    let fmus: Vec<&String> = args.iter().skip(1).filter(|a| a.ends_with(".fmu")).collect();
    if fmus.len() != 2 {
        eprintln!("usage: native_master MECHANICS.fmu DRIVE.fmu [--stop S] [--step H] [--jacobi] [--csv FILE] [--all]");
        std::process::exit(2);
    }
    let stop: f64 = arg("--stop").map(|s| s.parse().unwrap()).unwrap_or(10.0);
    let h: f64 = arg("--step").map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let jacobi = args.iter().any(|a| a == "--jacobi");
    let mut p = Pair::load(fmus[0], fmus[1]).unwrap_or_else(|e| panic!("{}", e));
    p.initialize();
    let wanted = ["boom.angle", "cylinder.cap_pressure", "cylinder.rod_pressure", "jointA.force", "cylinder.force"];
    let all = args.iter().any(|a| a == "--all");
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
