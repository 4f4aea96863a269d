//! 4/3 directional control valve, closed centre, proportional opening (seed 003, R_vi / R_vo).
//! Command u ∈ [−1, 1]: u > 0 opens P→A and B→T, u < 0 opens P→B and A→T, each through a
//! turbulent orifice whose area is the full area times |u|.

use super::orifice::Orifice;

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
pub struct ValveFlows {
    pub p_to_a: f64,
    pub b_to_t: f64,
    pub p_to_b: f64,
    pub a_to_t: f64,
}

impl DirectionalValve43 {
    #[inline]
    pub fn flows(&self, u: f64, p_p: f64, p_a: f64, p_b: f64, p_t: f64) -> ValveFlows {
        let up = u.max(0.0);
        let un = (-u).max(0.0);
        ValveFlows {
            p_to_a: self.orifice.flow(self.inlet_area * up, p_p - p_a),
            b_to_t: self.orifice.flow(self.outlet_area * up, p_b - p_t),
            p_to_b: self.orifice.flow(self.inlet_area * un, p_p - p_b),
            a_to_t: self.orifice.flow(self.outlet_area * un, p_a - p_t),
        }
    }
}
