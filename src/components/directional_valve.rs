//! 4/3 directional control valve, closed centre, proportional opening (seed 003, R_vi / R_vo).
//! Command u ∈ [−1, 1]: u > 0 opens P→A and B→T, u < 0 opens P→B and A→T, each through a
//! turbulent orifice whose area is the full area times |u|.

use super::orifice::Orifice;
use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct DirectionalValve43 {
    pub orifice: Orifice,
    /// Meter-in area P→A / P→B at full opening [m²].
    pub inlet_area: f64,
    /// Meter-out area B→T / A→T at full opening [m²].
    pub outlet_area: f64,
}

/// Flows through the valve [m³/s], positive in the direction named.
#[derive(Clone, Copy, Debug, Default)]
pub struct ValveFlows<T = f64> {
    pub p_to_a: T,
    pub b_to_t: T,
    pub p_to_b: T,
    pub a_to_t: T,
}

impl DirectionalValve43 {
    #[inline]
    pub fn flows<T: Real>(&self, u: T, p_p: T, p_a: T, p_b: T, p_t: T) -> ValveFlows<T> {
        // (max(u, 0), max(−u, 0)); an opening u that starts from 0 opens the P→A side.
        let (up, un) = if u >= 0.0 { (u, T::c(0.0)) } else { (T::c(0.0), -u) };
        ValveFlows {
            p_to_a: self.orifice.flow(up * self.inlet_area, p_p - p_a),
            b_to_t: self.orifice.flow(up * self.outlet_area, p_b - p_t),
            p_to_b: self.orifice.flow(un * self.inlet_area, p_p - p_b),
            a_to_t: self.orifice.flow(un * self.outlet_area, p_a - p_t),
        }
    }
}
