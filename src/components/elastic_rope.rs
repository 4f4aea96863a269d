//! Elastic hoist rope: an axial spring-damper that only pulls, the one rope law of the crate.
//! Seed 000 (Section 5, assumption (2): "the payload rope is elastic") and seed 002 (Section 6:
//! "the ropes are represented as a spring element"):
//!
//! `T = max(0, k·(l − l0) + d·l')`, `k = E·A/l0`,
//!
//! with the rope's metallic area A, its Young's modulus E, its unstretched length l0 (no
//! hoisting, so l0 is constant) and the axial damping d. `slack_width` > 0 rounds the kink at
//! slack by [`smooth_ramp`] over that many newtons (for an implicit integrator that differences
//! the force); 0 is the exact `max`.

use super::smooth_ramp;

#[derive(Clone, Copy, Debug)]
pub struct ElasticRope {
    /// Unstretched length l0 [m].
    pub length: f64,
    /// Axial stiffness k = E·A/l0 [N/m].
    pub stiffness: f64,
    /// Axial damping d [N·s/m].
    pub damping: f64,
    /// Rounding width of the slack kink [N] (0 = exact `max(0, ·)`).
    pub slack_width: f64,
}

impl ElasticRope {
    /// Rope of length `length` [m], metallic area `area` [m²], Young's modulus
    /// `youngs_modulus` [Pa] and damping `damping` [N·s/m]: k = E·A/l0, exact slack kink.
    pub fn new(length: f64, area: f64, youngs_modulus: f64, damping: f64) -> Self {
        ElasticRope { length, stiffness: youngs_modulus * area / length, damping, slack_width: 0.0 }
    }
    /// The same rope with the slack kink rounded over `width` [N].
    pub fn with_slack_width(self, width: f64) -> Self {
        ElasticRope { slack_width: width, ..self }
    }
    /// Tension [N] at length `l` and length rate `rate` (zero when slack).
    #[inline]
    pub fn tension(&self, l: f64, rate: f64) -> f64 {
        smooth_ramp(self.stiffness * (l - self.length) + self.damping * rate, self.slack_width)
    }
    /// Elastic energy [J] stored at length `l` (½k(l − l0)² when taut; the rounding band of
    /// `slack_width`, a fraction of a newton-millimetre, is not counted).
    #[inline]
    pub fn energy(&self, l: f64) -> f64 {
        let d = (l - self.length).max(0.0);
        0.5 * self.stiffness * d * d
    }
    /// Stretched length that carries the static tension `t` [m].
    #[inline]
    pub fn static_length(&self, t: f64) -> f64 {
        self.length + t / self.stiffness
    }
}
