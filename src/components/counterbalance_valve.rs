//! Counterbalance (over-centre) valve on the rod line (seed 003, R_bv), piloted from the
//! line that feeds the opposite chamber (in the seed-003 drive: pipe 2, the directional valve's
//! A port upstream of the check valve). Opening `x = clamp((p_load + a·p_pilot − p_crack)/Δp_open, 0, 1)`, flow
//! `Q = x·(p_load − p_out)/R` towards the directional valve, and a built-in check valve for
//! free flow back into the cylinder.

use super::check_valve::CheckValve;
use super::{smooth_unit, smooth_unit_slope};
use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct CounterbalanceValve {
    /// Spring setting (load pressure that opens it without pilot) [Pa].
    pub crack_pressure: f64,
    /// Pilot area ratio a [-].
    pub pilot_ratio: f64,
    /// Pressure rise from closed to fully open [Pa].
    pub opening_band: f64,
    /// Resistance when fully open [Pa·s/m³].
    pub resistance: f64,
    /// Reverse free-flow check.
    pub check: CheckValve,
}

impl CounterbalanceValve {
    /// Relative opening 0..1.
    #[inline]
    pub fn opening<T: Real>(&self, p_load: T, p_pilot: T) -> T {
        smooth_unit((p_load + p_pilot * self.pilot_ratio - self.crack_pressure) / self.opening_band, 0.02)
    }
    /// `(∂x/∂p_load, ∂x/∂p_pilot)` of [`opening`](Self::opening).
    #[inline]
    pub fn opening_slopes(&self, p_load: f64, p_pilot: f64) -> (f64, f64) {
        let d = smooth_unit_slope((p_load + self.pilot_ratio * p_pilot - self.crack_pressure) / self.opening_band, 0.02) / self.opening_band;
        (d, self.pilot_ratio * d)
    }
    /// Net flow [m³/s] from the load (cylinder) port to the valve port.
    #[inline]
    pub fn flow<T: Real>(&self, p_load: T, p_out: T, p_pilot: T) -> T {
        self.opening(p_load, p_pilot) * (p_load - p_out) / self.resistance - self.check.flow(p_out, p_load)
    }
}
