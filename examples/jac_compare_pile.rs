// TEMP: derived vs hand-written Jacobian of PileDrive.
use crane_fmu::fmi::model::Values;
use crane_fmu::models::pile_luffing_drive::{self as pd, vr, DriveInputs, PileDrive};
use nalgebra::SVector;
use std::time::Instant;
fn main() {
    let mut seed: u64 = 4242;
    let mut rnd = || { seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); ((seed >> 11) as f64) / ((1u64 << 53) as f64) };
    let mpa = 1e6;
    let (mut we, mut wn) = (0.0f64, 0.0f64);
    let mut wat = String::new();
    let mut all = vec![];
    for hold in [true, false] {
        for strategy in [0, 1, 2, 3] {
            let mut v = Values::from_table(pd::VARIABLES);
            v.bools[vr::HV as usize] = hold;
            v.ints[vr::STRAT as usize] = strategy;
            v.reals[vr::QMAX as usize] = if strategy == 3 { 1.0e-3 } else { 1.5e-3 };
            let mut d = PileDrive::new(&v).unwrap();
            let inp0 = DriveInputs { velocity: [-0.03, -0.03], position: [1.0, 1.0], command: [0.0; 2] };
            d.update_schedule(1.0, &inp0);
            for k in 0..3000 {
                let mut p = SVector::<f64, 4>::zeros();
                for i in 0..4 { p[i] = if rnd() < 0.1 { (rnd() - 0.7) * 2e5 } else if rnd() < 0.1 { 32.0 * mpa + (rnd() - 0.5) * 2e3 } else { rnd() * 31.0 * mpa }; }
                let cmd = [rnd() * 2.0 - 1.0, if k % 3 == 0 { 0.0 } else { rnd() * 2.0 - 1.0 }];
                let x = [rnd() * 2.0 - 0.01, rnd() * 1.2 - 0.01];
                let vel = [(rnd() - 0.6) * 0.1, (rnd() - 0.6) * 0.1];
                let acc = [(rnd() - 0.5) * 0.05, (rnd() - 0.5) * 0.05];
                let inp = DriveInputs { velocity: vel, position: x, command: cmd };
                let t = 1.0 + rnd() * 4.0;
                let a = d.jacobian_and_time_rate(t, &p, &inp, x, vel, acc);
                let b = d.jacobian_and_time_rate_hand(t, &p, &inp, x, vel, acc);
                for (xa, xb, n) in [(a.0.as_slice(), b.0.as_slice(), "J"), (a.1.as_slice(), b.1.as_slice(), "ft")] {
                    let sc = xa.iter().chain(xb.iter()).fold(0.0f64, |s, v| s.max(v.abs()));
                    for i in 0..xa.len() {
                        let e = (xa[i] - xb[i]).abs(); let m = xa[i].abs().max(xb[i].abs());
                        if m > 0.0 && e / m > we { we = e / m; wat = format!("hold {} strat {} {} entry {}: {:e} vs {:e} (scale {:e})", hold, strategy, n, i, xa[i], xb[i], sc); }
                        if sc > 0.0 && e / sc > wn { wn = e / sc; }
                    }
                }
                all.push((d.clone(), t, p, inp, x, vel, acc));
            }
        }
    }
    println!("PileDrive: max entry rel diff {:e} ({}); normwise {:e}", we, wat, wn);
    let (mut th, mut td, mut acc_) = (0.0, 0.0, 0.0);
    for _ in 0..5 {
        let t0 = Instant::now(); for (d, t, p, inp, x, vel, acc) in &all { acc_ += d.jacobian_and_time_rate_hand(*t, p, inp, *x, *vel, *acc).0[(0, 0)]; } th += t0.elapsed().as_secs_f64();
        let t0 = Instant::now(); for (d, t, p, inp, x, vel, acc) in &all { acc_ += d.jacobian_and_time_rate(*t, p, inp, *x, *vel, *acc).0[(0, 0)]; } td += t0.elapsed().as_secs_f64();
    }
    let n = 5.0 * all.len() as f64;
    println!("per call: hand {:.1} ns, dual(5 dirs) {:.1} ns, ratio {:.2} ({})", th / n * 1e9, td / n * 1e9, td / th, acc_.is_finite());
}
