//! Valve opening profile of one cylinder pair for the seed-001 retraction motion law
//! (eq. 36–37: uniform retraction at v1 = 0.0468 m/s, v2 = 0.0426 m/s, with smooth start and
//! stop — the exact start/stop law is an image that did not survive, so it is assumed here).
//!
//! Start: smoothstep `3s² − 2s³`, s = (t − t_start)/τ. Stop: the opening follows
//! `√(x / (v·τ))` of the remaining stroke x, i.e. a uniform deceleration that ends at x = 0
//! after 2τ. The opening is the product of both, in [0, 1].

use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct RetractionProfile {
    /// Start/stop time constant τ [s].
    pub ramp_time: f64,
    /// Uniform speed v [m/s] (sets the braking distance v·τ).
    pub speed: f64,
}

impl RetractionProfile {
    /// Opening at time `t` for a channel started at `t_start`, with remaining stroke `x` [m].
    pub fn opening<T: Real>(&self, t: T, t_start: f64, x: T) -> T {
        if !(t >= t_start) {
            return T::c(0.0);
        }
        let s = ((t - t_start) / self.ramp_time).clamp(0.0, 1.0);
        let up = s * s * (T::c(3.0) - s * 2.0);
        let brake = self.speed * self.ramp_time;
        let down = (x.max(0.0) / brake).min(1.0).sqrt();
        up * down
    }
    /// Time rate of [`opening`](Self::opening) when the remaining stroke changes at `x_rate`
    /// [m/s] (the kinks at the ends of the start ramp and of the braking zone take the
    /// one-sided slope of their inner side, 0 outside).
    pub fn opening_rate(&self, t: f64, t_start: f64, x: f64, x_rate: f64) -> f64 {
        if !(t >= t_start) {
            return 0.0;
        }
        let s = ((t - t_start) / self.ramp_time).clamp(0.0, 1.0);
        let up = s * s * (3.0 - 2.0 * s);
        let up_rate = if s > 0.0 && s < 1.0 { 6.0 * s * (1.0 - s) / self.ramp_time } else { 0.0 };
        let brake = self.speed * self.ramp_time;
        let r = x.max(0.0) / brake;
        let down = r.min(1.0).sqrt();
        let down_rate = if r > 0.0 && r < 1.0 { 0.5 / down * x_rate / brake } else { 0.0 };
        up_rate * down + up * down_rate
    }
}
