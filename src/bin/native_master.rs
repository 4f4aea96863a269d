//! A native co-simulation master written with the `fmi` crate's *import* API: it loads two
//! `.fmu` archives (its own unzip, its own XML parser, its own library loader), wires them by
//! port name and runs a Gauss-Seidel (mechanics first) or Jacobi co-simulation.
//!
//! `cargo run --release --bin native_master -- dist/AugerLuffingMechanics.fmu dist/AugerLuffingDrive.fmu [--stop 300] [--step 1e-3] [--jacobi] [--csv out.csv]`
//!
//! Used by the valgrind test (no Python in the process) and for timing.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::fmi2::schema::Causality;
use fmi::traits::FmiImport;
use fmi::CS;
use std::collections::HashMap;
use std::io::Write;

struct Unit {
    inst: Instance<CS>,
    vr: HashMap<String, u32>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    #[allow(dead_code)]
    import: Box<Fmi2Import>,
}

fn load(path: &str, name: &str) -> Unit {
    let import: Box<Fmi2Import> = Box::new(fmi::import::from_path(path).unwrap_or_else(|e| panic!("{}: {}", path, e)));
    let md = import.model_description();
    let mut vr = HashMap::new();
    let mut inputs = Vec::new();
    let mut outputs = Vec::new();
    for v in &md.model_variables.variables {
        vr.insert(v.name.clone(), v.value_reference);
        match v.causality {
            Causality::Input => inputs.push(v.name.clone()),
            Causality::Output if !v.name.ends_with("closed") => outputs.push(v.name.clone()),
            _ => {}
        }
    }
    let inst = import.instantiate_cs(name, false, false).unwrap_or_else(|e| panic!("{}: {}", path, e));
    Unit { inst, vr, inputs, outputs, import }
}

fn get(u: &mut Unit, names: &[String]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| u.vr[n]).collect();
    let mut v = vec![0.0; vrs.len()];
    u.inst.get_real(&vrs, &mut v).expect("get_real");
    v
}

fn set(u: &mut Unit, names: &[String], v: &[f64]) {
    let vrs: Vec<u32> = names.iter().map(|n| u.vr[n]).collect();
    u.inst.set_real(&vrs, v).expect("set_real");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: &str| args.iter().position(|a| a == k).and_then(|i| args.get(i + 1)).cloned();
    let fmus: Vec<&String> = args.iter().skip(1).filter(|a| a.ends_with(".fmu")).collect();
    if fmus.len() != 2 {
        eprintln!("usage: native_master MECHANICS.fmu DRIVE.fmu [--stop S] [--step H] [--jacobi] [--csv FILE]");
        std::process::exit(2);
    }
    let stop: f64 = arg("--stop").map(|s| s.parse().unwrap()).unwrap_or(10.0);
    let h: f64 = arg("--step").map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let jacobi = args.iter().any(|a| a == "--jacobi");
    let mut m = load(fmus[0], "mechanics");
    let mut d = load(fmus[1], "drive");
    let m2d: Vec<String> = m.outputs.iter().filter(|n| d.inputs.contains(n)).cloned().collect();
    let d2m: Vec<String> = d.outputs.iter().filter(|n| m.inputs.contains(n)).cloned().collect();
    for u in [&mut m, &mut d] {
        u.inst.setup_experiment(None, 0.0, None).expect("setup");
        u.inst.enter_initialization_mode().expect("enter init");
    }
    for _ in 0..3 {
        let f = get(&mut d, &d2m);
        set(&mut m, &d2m, &f);
        let x = get(&mut m, &m2d);
        set(&mut d, &m2d, &x);
    }
    m.inst.exit_initialization_mode().expect("exit init");
    d.inst.exit_initialization_mode().expect("exit init");
    let rec: Vec<String> = ["boom.angle", "cylinder.cap_pressure", "cylinder.rod_pressure", "jointA.force", "cylinder.force"].iter().map(|s| s.to_string()).collect();
    let mut csv = arg("--csv").map(|p| std::io::BufWriter::new(std::fs::File::create(p).unwrap()));
    if let Some(w) = csv.as_mut() {
        writeln!(w, "time,{}", rec.join(",")).unwrap();
    }
    let n = (stop / h).round() as usize;
    let wall = std::time::Instant::now();
    let mut peak_cap: f64 = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        if jacobi {
            let f = get(&mut d, &d2m);
            let x = get(&mut m, &m2d);
            set(&mut m, &d2m, &f);
            set(&mut d, &m2d, &x);
            m.inst.do_step(t, h, true).expect("mechanics step");
            d.inst.do_step(t, h, true).expect("drive step");
        } else {
            let f = get(&mut d, &d2m);
            set(&mut m, &d2m, &f);
            m.inst.do_step(t, h, true).expect("mechanics step");
            let x = get(&mut m, &m2d);
            set(&mut d, &m2d, &x);
            d.inst.do_step(t, h, true).expect("drive step");
        }
        let p = get(&mut d, &rec[1..2]);
        peak_cap = peak_cap.max(p[0]);
        if let Some(w) = csv.as_mut() {
            if k % ((0.01 / h).round().max(1.0) as usize) == 0 {
                let a = get(&mut m, &rec[0..1]);
                let pr = get(&mut d, &rec[1..3]);
                let ja = get(&mut m, &rec[3..4]);
                let f = get(&mut d, &rec[4..5]);
                writeln!(w, "{},{},{},{},{},{}", t + h, a[0], pr[0], pr[1], ja[0], f[0]).unwrap();
            }
        }
    }
    let el = wall.elapsed().as_secs_f64();
    let a = get(&mut m, &rec[0..1]);
    let _ = m.inst.terminate();
    let _ = d.inst.terminate();
    println!(
        "{} steps of {} s: boom angle {:.4} deg, peak cap pressure {:.4} MPa; wall {:.3} s = {:.2} us per communication step, real-time factor {:.0}",
        n,
        h,
        a[0].to_degrees(),
        peak_cap / 1e6,
        el,
        el / n as f64 * 1e6,
        stop / el
    );
}
