//! `cargo run --release --bin reference -- [--stop 300] [--dt 0.01] [--rtol 1e-9] [--out results/seed003_reference.csv]`
//!
//! Monolithic reference of the seed-003 luffing system (both FMUs' equations in one 8-state
//! ODE, valve latch located in continuous time): writes the CSV (header row of names, SI
//! units) and prints the latch time, peaks and wall time.

use crane_fmu::reference::seed003_reference_default;
use std::path::PathBuf;
use std::time::Instant;

#[path = "common/args.rs"]
mod args;

const USAGE: &str = "usage: cargo run --release --bin reference -- [--stop 300] [--dt 0.01] [--rtol 1e-9] [--out results/seed003_reference.csv]
The seed-003 monolithic reference (one integrator over the mechanics and the drive): writes the
CSV (every --dt seconds) and prints the latch time, peak cap pressure and joint-A force.";

fn main() {
    let a = args::parse(USAGE, &[], &["--stop", "--dt", "--rtol", "--out"], 0);
    let stop = a.num("--stop", 300.0);
    let dt = a.num("--dt", 0.01);
    let rtol = a.num("--rtol", 1e-9);
    let out = PathBuf::from(a.value("--out").unwrap_or("results/seed003_reference.csv"));
    if !(stop > 0.0 && dt > 0.0 && rtol > 0.0) {
        eprintln!("error: --stop, --dt and --rtol must be positive");
        std::process::exit(2);
    }
    let t0 = Instant::now();
    let r = seed003_reference_default(stop, rtol, dt);
    let wall = t0.elapsed().as_secs_f64();
    if let Some(d) = out.parent() {
        if !d.as_os_str().is_empty() {
            std::fs::create_dir_all(d).expect("create output directory");
        }
    }
    let f = std::fs::File::create(&out).unwrap_or_else(|e| {
        eprintln!("error: {}: {}", out.display(), e);
        std::process::exit(1)
    });
    r.write_csv(std::io::BufWriter::new(f)).expect("write CSV");
    match r.latch_time {
        Some(t) => println!("latch_time {:.9} s", t),
        None => println!("latch_time none"),
    }
    println!("peak_cap_pressure {:.6} MPa", r.peak_cap_pressure() / 1e6);
    println!("peak_joint_a {:.6} kN", r.peak_joint_a() / 1e3);
    println!("final_angle {:.6} deg", r.angle.last().unwrap().to_degrees());
    println!("steps {} rejected {}", r.n_steps, r.n_rejected);
    println!("rows {} -> {}", r.len(), out.display());
    println!("wall_time {:.3} s", wall);
}
