//! Hydraulic volume (pipe, hose or cylinder chamber) by continuity (seed 003, eq. 16–23,
//! `P = K·V_stored` with `K = β/V`): `dp/dt = β_eff/V·(ΣQ_in − dV/dt)`.
//!
//! Cavitation limit: the effective bulk modulus falls to a small fraction of β as the pressure
//! approaches `cavitation_pressure` (absolute zero, −1 bar gauge), so the pressure saturates
//! there instead of becoming arbitrarily negative.

#[derive(Clone, Copy, Debug)]
pub struct Volume {
    /// Bulk modulus β [Pa].
    pub bulk_modulus: f64,
    /// Gauge pressure at which the oil column breaks [Pa].
    pub cavitation_pressure: f64,
}

impl Volume {
    /// Effective bulk modulus at gauge pressure `p` [Pa] while the pressure falls.
    #[inline]
    pub fn effective_bulk_modulus(&self, p: f64) -> f64 {
        let band = 1e5;
        let s = ((p - self.cavitation_pressure) / band).clamp(0.0, 1.0);
        self.bulk_modulus * s * s * (3.0 - 2.0 * s)
    }
    /// Pressure rate [Pa/s] of a volume `v` [m³] with net inflow `q_net` [m³/s] and
    /// volume rate `dv_dt` [m³/s].
    /// d/dp of [`effective_bulk_modulus`](Self::effective_bulk_modulus).
    #[inline]
    pub fn effective_bulk_modulus_slope(&self, p: f64) -> f64 {
        let band = 1e5;
        let s = (p - self.cavitation_pressure) / band;
        if s <= 0.0 || s >= 1.0 {
            0.0
        } else {
            self.bulk_modulus * 6.0 * s * (1.0 - s) / band
        }
    }
    /// Partial derivatives of [`pressure_rate`](Self::pressure_rate):
    /// `(∂/∂q_net, ∂/∂p)` (the bulk modulus switches with the sign of the net flow; its
    /// jump at zero flow is not differentiated).
    #[inline]
    pub fn pressure_rate_slopes(&self, p: f64, v: f64, q_net: f64, dv_dt: f64) -> (f64, f64) {
        let q = q_net - dv_dt;
        if q >= 0.0 {
            (self.bulk_modulus / v, 0.0)
        } else {
            (self.effective_bulk_modulus(p) / v, self.effective_bulk_modulus_slope(p) / v * q)
        }
    }
    #[inline]
    pub fn pressure_rate(&self, p: f64, v: f64, q_net: f64, dv_dt: f64) -> f64 {
        let q = q_net - dv_dt;
        let beta = if q >= 0.0 { self.bulk_modulus } else { self.effective_bulk_modulus(p) };
        beta / v * q
    }
}
