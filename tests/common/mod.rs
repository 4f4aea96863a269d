//! Name-based helpers shared by the model tests (through the safe FMI layer API).
#![allow(dead_code)]

use crane_fmu::fmi::instance::{Instance, Status};

/// Real value of `name` (must succeed).
pub fn get(i: &mut Instance, name: &str) -> f64 {
    let v = i.info.var_by_name(name).unwrap_or_else(|| panic!("no variable {}", name));
    let mut y = [0.0];
    assert_eq!(i.get_real(&[v.vr], &mut y), Status::Ok, "{}", name);
    y[0]
}

/// Boolean value of `name` (must succeed).
pub fn getb(i: &mut Instance, name: &str) -> bool {
    let v = i.info.var_by_name(name).unwrap_or_else(|| panic!("no variable {}", name));
    let mut y = [false];
    assert_eq!(i.get_boolean(&[v.vr], &mut y), Status::Ok, "{}", name);
    y[0]
}

/// Set a real input or parameter (OK or a saturation warning).
pub fn set(i: &mut Instance, name: &str, x: f64) {
    let v = i.info.var_by_name(name).unwrap_or_else(|| panic!("no variable {}", name));
    assert!(i.set_real(&[v.vr], &[x]) <= Status::Warning, "{}", name);
}

/// `n` communication steps of `h` from `*t`, each must succeed.
pub fn steps(i: &mut Instance, t: &mut f64, n: usize, h: f64) {
    for _ in 0..n {
        assert_eq!(i.do_step(*t, h), Status::Ok, "t = {}", t);
        *t += h;
    }
}
