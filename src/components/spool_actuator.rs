//! Second-order spool dynamics of the servo valve (seed 000, eq. 23, Newton's law for the
//! spool): `x_v' = u_v`, `u_v' = ω_v²·(v_y − x_v) − 2ζ_v·ω_v·u_v`, i.e.
//! `m_v·u_v' = c_v·v_y − d_v·u_v − c_v·x_v` with ω_v² = c_v/m_v and 2ζ_vω_v = d_v/m_v. The
//! command v_y [m of spool travel] is limited to the spool stroke ±x_v,max before it acts
//! (the valve's electronics saturate), so the spool itself stays within the stroke up to the
//! small overshoot of the second-order response; the flow uses the clamped opening.

#[derive(Clone, Copy, Debug)]
pub struct SpoolActuator {
    /// Natural frequency ω_v [rad/s].
    pub natural_frequency: f64,
    /// Damping ratio ζ_v [-].
    pub damping_ratio: f64,
    /// Stroke limit of the command x_v,max [m].
    pub max_command: f64,
}

impl SpoolActuator {
    /// (x_v', u_v') for spool position `xv`, velocity `uv` and command `vy`.
    #[inline]
    pub fn rates(&self, xv: f64, uv: f64, vy: f64) -> (f64, f64) {
        let w = self.natural_frequency;
        let u = vy.clamp(-self.max_command, self.max_command);
        (uv, w * w * (u - xv) - 2.0 * self.damping_ratio * w * uv)
    }
}
