//! Cost of CraneLuffingMechanics::doStep at 1 ms against the element count (release build):
//! `cargo run --release --example seed000_bench [seconds]`. Scenario: holding force F0, the
//! payload released at 2 deg swing (boom and rope vibrate), through the safe FMI layer.
use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::models::crane_mechanics::INFO;
use std::time::Instant;

fn main() {
    let secs: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(2.0);
    let mut pts = vec![];
    println!("{:>8} {:>12} {:>14} {:>10} {:>14}", "elements", "us/doStep", "s per sim. s", "steps", "tip at end [m]");
    let list: Vec<i32> = match std::env::args().nth(2) {
        Some(a) => a.split(',').map(|x| x.parse().unwrap()).collect(),
        None => vec![4, 8, 16, 32, 64],
    };
    for n in list {
        let mut i = Instance::new(&INFO, "b", Logger::Rust(Box::new(|_, _, _| {})), false).unwrap();
        i.setup_experiment(None, 0.0, None);
        let vr = |name: &str| INFO.var_by_name(name).unwrap().vr;
        i.set_integer(&[vr("boom.elements")], &[n]);
        i.set_real(&[vr("payload.initial_swing_angle")], &[2f64.to_radians()]);
        if let Ok(z) = std::env::var("ZETA") {
            i.set_real(&[vr("boom.damping_ratio")], &[z.parse().unwrap()]);
        }
        i.enter_initialization_mode();
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        let mut f0 = [0.0];
        i.get_real(&[vr("cylinder.initial_force")], &mut f0);
        i.set_real(&[vr("cylinder.force")], &f0);
        let h = 1e-3;
        let mut t = 0.0;
        for _ in 0..50 {
            assert_eq!(i.do_step(t, h), Status::Ok);
            t += h;
        }
        let steps = (secs / h) as usize;
        let t0 = Instant::now();
        for _ in 0..steps {
            assert_eq!(i.do_step(t, h), Status::Ok);
            t += h;
        }
        let dt = t0.elapsed().as_secs_f64();
        let mut tip = [0.0];
        i.get_real(&[vr("boom.tip_deflection")], &mut tip);
        let us = dt / steps as f64 * 1e6;
        println!("{:8} {:12.2} {:14.5} {:10} {:14.9}", n, us, us * 1e-6 / h, steps, tip[0]);
        pts.push(((n as f64).ln(), us.ln()));
    }
    let fit = |p: &[(f64, f64)]| {
        let k = p.len() as f64;
        let (sx, sy) = p.iter().fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        let (mx, my) = (sx / k, sy / k);
        p.iter().map(|(x, y)| (x - mx) * (y - my)).sum::<f64>() / p.iter().map(|(x, _)| (x - mx) * (x - mx)).sum::<f64>()
    };
    if pts.len() >= 2 {
        println!("fitted exponent over all points (cost ~ n^b): {:.2}", fit(&pts));
    }
}
