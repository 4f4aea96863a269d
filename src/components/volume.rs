//! Hydraulic volume (pipe, hose or cylinder chamber) by continuity (seed 003, eq. 16–23,
//! `P = K·V_stored` with `K = β/V`): `dp/dt = β_eff/V·(ΣQ_in − dV/dt)`.
//!
//! Two cavitation laws. [`Volume::state_rate`] (seed-003 drive) conserves the oil: below
//! the cavitation pressure the state stores the cavity volume, which inflow fills before the
//! pressure rises again. [`Volume::pressure_rate`] (seeds 000–002) is the older limit:
//! the effective bulk modulus falls to a small fraction of β as the pressure
//! approaches `cavitation_pressure` (absolute zero, −1 bar gauge), so the pressure saturates
//! there instead of becoming arbitrarily negative.

use super::{smooth_ramp, smooth_ramp_slope};
use crate::dual::Real;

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
    pub fn effective_bulk_modulus<T: Real>(&self, p: T) -> T {
        let band = 1e5;
        let s = ((p - self.cavitation_pressure) / band).clamp(0.0, 1.0);
        T::c(self.bulk_modulus) * s * s * (T::c(3.0) - s * 2.0)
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
    pub fn pressure_rate<T: Real>(&self, p: T, v: T, q_net: T, dv_dt: T) -> T {
        let q = q_net - dv_dt;
        let beta = if q >= 0.0 { T::c(self.bulk_modulus) } else { self.effective_bulk_modulus(p) };
        beta / v * q
    }
}

/// Reference volume [m³] that scales a cavity in the oil state ψ of
/// [`Volume::state_rate`]: ψ = p_cav − β·V_cavity/CAVITY_REFERENCE_VOLUME below the
/// cavitation pressure.
pub const CAVITY_REFERENCE_VOLUME: f64 = 1e-3;
/// Rounding width [Pa] of the pressure at the cavitation limit.
pub const CAVITY_BAND: f64 = 1e4;

/// Mass-conserving cavitation (seed-003 drive). The state of a volume is the oil state ψ:
/// its gauge pressure while the oil is liquid (ψ ≥ p_cav), and below the cavitation pressure
/// a stored cavity `V_c = V_ref·(p_cav − ψ)/β`. Continuity holds in both regimes:
/// liquid `dψ/dt = β/V·(ΣQ − dV/dt)` (eq. 16–23), cavity `dV_c/dt = −(ΣQ − dV/dt)`. The
/// pressure stays at p_cav while a cavity exists: inflow first fills the cavity, and only then
/// does the pressure rise again. Both laws are blended over ±[`CAVITY_BAND`] so the right-hand
/// side stays continuously differentiable for the implicit integrator.
impl Volume {
    /// Gauge pressure [Pa] of the oil state `psi`.
    #[inline]
    pub fn pressure<T: Real>(&self, psi: T) -> T {
        T::c(self.cavitation_pressure) + smooth_ramp(psi - self.cavitation_pressure, CAVITY_BAND)
    }
    /// d/dψ of [`pressure`](Self::pressure) (1 liquid, 0 while a cavity exists).
    #[inline]
    pub fn pressure_slope<T: Real>(&self, psi: T) -> T {
        smooth_ramp_slope(psi - self.cavitation_pressure, CAVITY_BAND)
    }
    /// Cavity volume [m³] stored in the oil state `psi` (0 while liquid).
    #[inline]
    pub fn cavity_volume(&self, psi: f64) -> f64 {
        CAVITY_REFERENCE_VOLUME * (self.cavitation_pressure - psi).max(0.0) / self.bulk_modulus
    }
    /// Rate [Pa/s] of the oil state of a volume `v` [m³] with net inflow `q_net` and volume
    /// rate `dv_dt` [m³/s].
    #[inline]
    pub fn state_rate<T: Real>(&self, psi: T, v: T, q_net: T, dv_dt: T) -> T {
        let s = self.pressure_slope(psi);
        T::c(self.bulk_modulus) * (s / v + (T::c(1.0) - s) / CAVITY_REFERENCE_VOLUME) * (q_net - dv_dt)
    }
    /// `(∂/∂q_net, ∂/∂ψ)` of [`state_rate`](Self::state_rate).
    #[inline]
    pub fn state_rate_slopes(&self, psi: f64, v: f64, q_net: f64, dv_dt: f64) -> (f64, f64) {
        let s = self.pressure_slope(psi);
        let x = psi - self.cavitation_pressure;
        let ds = if x > -CAVITY_BAND && x < CAVITY_BAND { 0.5 / CAVITY_BAND } else { 0.0 };
        (self.bulk_modulus * (s / v + (1.0 - s) / CAVITY_REFERENCE_VOLUME), self.bulk_modulus * ds * (1.0 / v - 1.0 / CAVITY_REFERENCE_VOLUME) * (q_net - dv_dt))
    }
}
