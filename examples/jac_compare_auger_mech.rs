// TEMP: derived vs hand-written Jacobian of AugerMechanics.
use crane_fmu::fmi::model::Values;
use crane_fmu::models::auger_mechanics::{self, AugerMechanics};
use nalgebra::SVector;
use std::time::Instant;
fn main() {
    let mut seed: u64 = 999;
    let mut rnd = || { seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); ((seed >> 11) as f64) / ((1u64 << 53) as f64) };
    for mode in [0, 1] {
        let mut vals = Values::from_table(auger_mechanics::VARIABLES);
        vals.ints[auger_mechanics::vr::MODE as usize] = mode;
        let m = AugerMechanics::new(&vals).unwrap();
        let (mut we, mut wn) = (0.0f64, 0.0f64);
        let mut cases = vec![];
        for _ in 0..20000 {
            let y = SVector::<f64, 2>::new(rnd() * 1.75 - 0.03, (rnd() - 0.5) * 0.1);
            let (f, df, w, dw) = (rnd() * 6e5, (rnd() - 0.5) * 1e4, rnd() * 6e5, (rnd() - 0.5) * 1e4);
            let (a, b) = if mode == 0 { (m.jacobian(&y, f, df), m.jacobian_hand(&y, f, df)) } else { (m.tlm_jac_dual(&y, f, df, w, dw), m.interface_jacobian_hand(&y, f, df, w, dw)) };
            let x: Vec<f64> = a.0.iter().chain(a.1.iter()).cloned().collect();
            let z: Vec<f64> = b.0.iter().chain(b.1.iter()).cloned().collect();
            let sc = x.iter().chain(z.iter()).fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..x.len() { let e = (x[i] - z[i]).abs(); let mm = x[i].abs().max(z[i].abs()); if mm > 0.0 { we = we.max(e / mm); } wn = wn.max(e / sc); }
            cases.push((y, f, df));
        }
        println!("AugerMechanics mode {}: max entry rel diff {:e}, normwise {:e}", mode, we, wn);
        if mode == 0 {
            let (mut th, mut td, mut acc) = (0.0, 0.0, 0.0);
            for _ in 0..5 {
                let t0 = Instant::now(); for (y, f, df) in &cases { acc += m.jacobian_hand(y, *f, *df).0[(1, 0)]; } th += t0.elapsed().as_secs_f64();
                let t0 = Instant::now(); for (y, f, df) in &cases { acc += m.jacobian(y, *f, *df).0[(1, 0)]; } td += t0.elapsed().as_secs_f64();
            }
            let n = 5.0 * cases.len() as f64;
            println!("per call: hand {:.1} ns, dual(3 dirs) {:.1} ns, ratio {:.2} ({})", th / n * 1e9, td / n * 1e9, td / th, acc.is_finite());
        }
    }
}
