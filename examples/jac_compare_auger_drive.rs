// TEMP: derived vs hand-written Jacobian of AugerDrive (exactness and cost).
use crane_fmu::fmi::model::Values;
use crane_fmu::models::auger_drive::{self, AugerDrive, DriveInputs};
use nalgebra::SVector;
use std::time::Instant;

fn main() {
    let dvals = Values::from_table(auger_drive::VARIABLES);
    let mut d = AugerDrive::new(&dvals).unwrap();
    let mut seed: u64 = 12345;
    let mut rnd = || { seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); ((seed >> 11) as f64) / ((1u64 << 53) as f64) };
    let bar = 1e5;
    let (mut worst_entry, mut worst_norm) = (0.0f64, 0.0f64);
    let mut worst_at = String::new();
    let mut cases = vec![];
    for k in 0..20000 {
        let mut p = SVector::<f64, 6>::zeros();
        for i in 0..6 { p[i] = if rnd() < 0.1 { -1e5 + (rnd() - 0.5) * 4e4 } else { (rnd() * 260.0 - 1.5) * bar }; }
        if k % 3 == 0 { p[1] = p[2] + 1e5 + (rnd() - 0.5) * 3e3; }
        if k % 5 == 0 { p[0] = 250.0 * bar + (rnd() - 0.5) * 3e3; }
        let u = match k % 4 { 0 => 1.0, 1 => rnd() * 2.0 - 1.0, 2 => 1.0, _ => -rnd() };
        let inp = DriveInputs { velocity: (rnd() - 0.5) * 0.04, position: rnd() * 2.4 - 0.05, command: u };
        let cs = if k % 2 == 0 { f64::NAN } else { 10.0 };
        d.set_ramps(0.0, cs);
        let t = rnd() * 12.0;
        let a = d.jacobian(t, &p, &inp, inp.position);
        let b = d.jacobian_hand(t, &p, &inp, inp.position);
        let pairs = [(a.dp.as_slice().to_vec(), b.dp.as_slice().to_vec(), 6usize), (a.dv.as_slice().to_vec(), b.dv.as_slice().to_vec(), 1), (a.dx.as_slice().to_vec(), b.dx.as_slice().to_vec(), 1), (a.dt.as_slice().to_vec(), b.dt.as_slice().to_vec(), 1)];
        for (n, (x, y, _)) in pairs.iter().enumerate() {
            let scale = x.iter().chain(y.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..x.len() {
                let e = (x[i] - y[i]).abs();
                let m = x[i].abs().max(y[i].abs());
                if m > 0.0 && e / m > worst_entry && e > 1e-300 { worst_entry = e / m; worst_at = format!("case {} block {} entry {}: {:e} vs {:e}", k, n, i, x[i], y[i]); }
                if scale > 0.0 { worst_norm = worst_norm.max(e / scale); }
            }
        }
        cases.push((t, p, inp, cs));
    }
    println!("AugerDrive: max entry rel diff {:e} ({}), max normwise rel diff {:e}", worst_entry, worst_at, worst_norm);
    // cost: interleaved rounds
    let n = cases.len();
    let mut acc = 0.0;
    let (mut th, mut td) = (0.0, 0.0);
    for _round in 0..5 {
        let t0 = Instant::now();
        for (t, p, inp, _) in &cases { acc += d.jacobian_hand(*t, p, inp, inp.position).dp[(2, 2)]; }
        th += t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        for (t, p, inp, _) in &cases { acc += d.jacobian(*t, p, inp, inp.position).dp[(2, 2)]; }
        td += t0.elapsed().as_secs_f64();
    }
    let t0 = Instant::now();
    for _round in 0..5 { for (t, p, inp, _) in &cases { acc += d.rhs(*t, p, inp, inp.position)[2]; } }
    let tr = t0.elapsed().as_secs_f64();
    println!("per call: hand {:.1} ns, dual(9 dirs) {:.1} ns, rhs {:.1} ns, ratio {:.2} ({})", th / (5.0 * n as f64) * 1e9, td / (5.0 * n as f64) * 1e9, tr / (5.0 * n as f64) * 1e9, td / th, acc.is_finite());
}
