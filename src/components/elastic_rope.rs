//! Elastic hoist rope between the boom tip and a point-mass payload (seed 000, Section 5,
//! assumption (2): "the payload rope is elastic"). Axial spring-damper that only pulls:
//! `T = max(0, k·(l − l0) + d·l')`, with `k = E·A/l0` from the rope's metallic area A, its
//! Young's modulus E and its unstretched length l0 (no hoisting, so l0 is constant).

#[derive(Clone, Copy, Debug)]
pub struct ElasticRope {
    /// Unstretched length l0 [m].
    pub length: f64,
    /// Metallic cross-section A [m²].
    pub area: f64,
    /// Young's modulus of the rope E [Pa].
    pub youngs_modulus: f64,
    /// Axial damping d [N·s/m].
    pub damping: f64,
}

impl ElasticRope {
    /// Axial stiffness k = E·A/l0 [N/m].
    #[inline]
    pub fn stiffness(&self) -> f64 {
        self.youngs_modulus * self.area / self.length
    }
    /// Tension [N] at length `l` and length rate `rate` (zero when slack).
    #[inline]
    pub fn tension(&self, l: f64, rate: f64) -> f64 {
        (self.stiffness() * (l - self.length) + self.damping * rate).max(0.0)
    }
    /// Elastic energy [J] stored at length `l`.
    #[inline]
    pub fn energy(&self, l: f64) -> f64 {
        let d = (l - self.length).max(0.0);
        0.5 * self.stiffness() * d * d
    }
    /// Stretched length that carries the static tension `t` [m].
    #[inline]
    pub fn static_length(&self, t: f64) -> f64 {
        self.length + t / self.stiffness()
    }
}
