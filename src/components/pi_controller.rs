//! PI angle-position controller (seed 000, eqs. 21–22): error `x_d = w − θ` between the
//! desired and the measured luffing angle, integrator `ξ' = x_d` and valve command
//! `v_y = K_p·(x_d + ξ/T_p)` [m of spool travel]. Anti-windup (assumption, the seed gives
//! none): while the command is beyond the spool stroke and the error would drive it further
//! out, the integrator stops (conditional integration).

#[derive(Clone, Copy, Debug)]
pub struct PiController {
    /// Proportional gain K_p [m/rad].
    pub gain: f64,
    /// Integral (reset) time T_p [s].
    pub reset_time: f64,
    /// Command limit [m] (the spool stroke).
    pub limit: f64,
}

impl PiController {
    /// Unlimited command v_y for error `e` and integrator state `xi`.
    #[inline]
    pub fn command(&self, e: f64, xi: f64) -> f64 {
        self.gain * (e + xi / self.reset_time)
    }
    /// Integrator rate ξ' (0 while saturated and winding up).
    #[inline]
    pub fn integrator_rate(&self, e: f64, xi: f64) -> f64 {
        let u = self.command(e, xi);
        if (u > self.limit && e > 0.0) || (u < -self.limit && e < 0.0) {
            0.0
        } else {
            e
        }
    }
}
