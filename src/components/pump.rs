//! Fixed-displacement pump at constant shaft speed with laminar leakage (seed 003, eq. 16):
//! `Q = ω·Dp − p/R_lk`.

use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct FixedPump {
    /// Displacement Dp [m³/rad].
    pub displacement: f64,
    /// Shaft speed ω [rad/s].
    pub speed: f64,
    /// Leakage resistance R_lk [Pa·s/m³] (flow to the drain).
    pub leakage_resistance: f64,
}

impl FixedPump {
    /// Geometric flow ω·Dp [m³/s].
    #[inline]
    pub fn ideal_flow(&self) -> f64 {
        self.speed * self.displacement
    }
    /// Leakage flow at outlet pressure `p` [m³/s].
    #[inline]
    pub fn leakage<T: Real>(&self, p: T) -> T {
        p / self.leakage_resistance
    }
}
