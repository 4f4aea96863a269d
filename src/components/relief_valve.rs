//! Pressure relief (unloading) valve: passes flow only above its setting,
//! `Q = max(0, p − p_set)/R` (seed 003, eq. 16, read as "flow passes above the setting").

use super::smooth_ramp;
use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct ReliefValve {
    /// Setting (cracking pressure) p_set [Pa].
    pub set_pressure: f64,
    /// Flow resistance above the setting R [Pa·s/m³].
    pub resistance: f64,
}

impl ReliefValve {
    /// Flow [m³/s] from the pressure port to tank.
    #[inline]
    pub fn flow<T: Real>(&self, p: T, p_tank: T) -> T {
        smooth_ramp(p - p_tank - self.set_pressure, 1e3) / self.resistance
    }
}
