//! Hoist rope as a tension-only spring given by its stiffness (seed 002, Section 6: "the ropes are represented as a
//! spring element"): `T = max(0, k·(ℓ − ℓ0) + d·ℓ')`, `k = E·A/ℓ0`.

use super::smooth_ramp;

#[derive(Clone, Copy, Debug)]
pub struct RopeSpring {
    /// Unstretched length ℓ0 [m].
    pub length: f64,
    /// Axial stiffness k = E·A/ℓ0 [N/m].
    pub stiffness: f64,
    /// Axial damping d [N·s/m] (the seed neglects damping: 0).
    pub damping: f64,
}

impl RopeSpring {
    /// Rope tension [N] at length `l` and length rate `l_dot` (smoothed over 1 N at slack).
    #[inline]
    pub fn tension(&self, l: f64, l_dot: f64) -> f64 {
        smooth_ramp(self.stiffness * (l - self.length) + self.damping * l_dot, 1.0)
    }
    /// Static stretched length under the weight `w` [N].
    pub fn static_length(&self, w: f64) -> f64 {
        self.length + w / self.stiffness
    }
}
