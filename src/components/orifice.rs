//! Sharp-edged (turbulent) orifice: `Q = Cd·A·sqrt(2|Δp|/ρ)·sign(Δp)`.
//!
//! Regularised near Δp = 0 by `Q = K·Δp/(Δp² + p_lam²)^¼`, which equals the turbulent law for
//! |Δp| ≫ p_lam and is laminar (linear) below it, so the flow stays differentiable.

use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct Orifice {
    /// Discharge coefficient Cd [-].
    pub discharge_coefficient: f64,
    /// Oil density ρ [kg/m³].
    pub density: f64,
    /// Transition pressure to laminar flow p_lam [Pa].
    pub laminar_pressure: f64,
}

impl Orifice {
    /// Flow [m³/s] from port 1 to port 2 through an opening of `area` [m²].
    #[inline]
    pub fn flow<T: Real>(&self, area: T, dp: T) -> T {
        let k = T::c(self.discharge_coefficient) * area * (2.0 / self.density).sqrt();
        k * dp / (dp * dp + self.laminar_pressure * self.laminar_pressure).sqrt().sqrt()
    }
    /// [`flow`](Self::flow) and [`flow_slope`](Self::flow_slope) together (one fourth root;
    /// the same values bit for bit).
    #[inline]
    pub fn flow_and_slope(&self, area: f64, dp: f64) -> (f64, f64) {
        let k = self.discharge_coefficient * area * (2.0 / self.density).sqrt();
        let pl2 = self.laminar_pressure * self.laminar_pressure;
        let s = dp * dp + pl2;
        let r = s.sqrt().sqrt();
        (k * dp / r, k / r * (0.5 * dp * dp + pl2) / s)
    }
    /// ∂flow/∂dp of [`flow`](Self::flow): with s = dp² + p_lam², q = k·dp·s^(−1/4) gives
    /// q′ = k·s^(−1/4)·(dp²/2 + p_lam²)/s.
    #[inline]
    pub fn flow_slope(&self, area: f64, dp: f64) -> f64 {
        let k = self.discharge_coefficient * area * (2.0 / self.density).sqrt();
        let pl2 = self.laminar_pressure * self.laminar_pressure;
        let s = dp * dp + pl2;
        k / s.sqrt().sqrt() * (0.5 * dp * dp + pl2) / s
    }
}
