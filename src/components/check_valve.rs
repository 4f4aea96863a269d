//! Check valve with cracking pressure: `Q = max(0, p_in − p_out − p_crack)/R` (seed 003, R_cv).

use super::smooth_ramp;
use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct CheckValve {
    /// Cracking pressure [Pa].
    pub cracking_pressure: f64,
    /// Resistance when open [Pa·s/m³].
    pub resistance: f64,
}

impl CheckValve {
    /// Flow [m³/s] in the free direction (in → out); zero backwards.
    #[inline]
    pub fn flow<T: Real>(&self, p_in: T, p_out: T) -> T {
        smooth_ramp(p_in - p_out - self.cracking_pressure, 1e3) / self.resistance
    }
}
