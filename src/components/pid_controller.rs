//! PID speed controller of the seed-002 slewing drive (seed 002, Section 4.3, eq. 44–46):
//! `fR = Kp·(xd + xi/Tp + Tv·ẋd)`, `ẋi = xd`, with the error `xd = k·(w − Ω)`.
//!
//! The seed gives neither the unit of xd nor a scale of fR; `k` (error gain) makes that
//! explicit: k = 60/(2π) s/rad reads the error in rpm of the superstructure, k = 180/π s/rad in
//! deg/s (seed preset). The derivative uses a first-order filtered differentiator
//! (`ż = (s − z)/T_f`, `ṡ ≈ (s − z)/T_f`) of either the measured signal `−k·Ω` (default: no
//! derivative kick from the command step; the seed's eq. 47 with ẇ = 0 almost everywhere) or the
//! whole error. Anti-windup: the model passes a gate g ∈ [0, 1] that scales ẋi.

use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct PidController {
    pub kp: f64,
    pub tp: f64,
    pub tv: f64,
    /// Error gain k [s/rad].
    pub error_gain: f64,
    /// Time constant of the derivative filter T_f [s].
    pub filter_time: f64,
    /// Differentiate the whole error (true) or only the measurement (false).
    pub derivative_on_error: bool,
}

impl PidController {
    /// Error xd for command `w` and measurement `omega` [rad/s].
    #[inline]
    pub fn error(&self, w: f64, omega: f64) -> f64 {
        self.error_gain * (w - omega)
    }
    /// The signal the derivative acts on.
    #[inline]
    pub fn derivative_signal(&self, w: f64, omega: f64) -> f64 {
        if self.derivative_on_error {
            self.error(w, omega)
        } else {
            -self.error_gain * omega
        }
    }
    /// (fR, ẋi, ż) for integrator state `xi`, filter state `z`, gate `g`.
    #[inline]
    pub fn evaluate<T: Real>(&self, w: f64, omega: f64, xi: T, z: T, gate: T) -> (T, T, T) {
        let xd = self.error(w, omega);
        let d = (T::c(self.derivative_signal(w, omega)) - z) / self.filter_time;
        ((T::c(xd) + xi / self.tp + d * self.tv) * self.kp, gate * xd, d)
    }
}
