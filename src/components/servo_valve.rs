//! Zero-lapped (critical-centre) 4/3 servo/proportional spool valve with turbulent flow
//! (seed 000, eqs. 19–20): for x_v ≥ 0 `Q_a = B_v·x_v·√(p_s − p_a)` into chamber a and
//! `Q_b = B_v·x_v·√(p_b − p_T)` out of chamber b; for x_v < 0 `Q_a = B_v·x_v·√(p_a − p_T)` and
//! `Q_b = B_v·x_v·√(p_s − p_b)`. B_v is the flow coefficient per metre of spool travel.
//! Zero lap: every edge opens exactly at x_v = 0, so no flow passes at the centre (no
//! leakage, seed assumption (3)). The square root is regularised by
//! `√|Δp|·sign Δp ≈ Δp/(Δp² + p_lam²)^¼` (laminar below p_lam) to keep the flows
//! differentiable for the implicit integrator and to allow reverse flow if Δp changes sign.
//! The spool opening is limited to |x_v| ≤ x_v,max (its stroke).

#[derive(Clone, Copy, Debug)]
pub struct ZeroLappedValve {
    /// Flow coefficient B_v [m³/(s·m·√Pa)] = [m²/(s·√Pa)].
    pub flow_coefficient: f64,
    /// Spool stroke x_v,max [m].
    pub max_opening: f64,
    /// Laminar transition pressure p_lam [Pa].
    pub laminar_pressure: f64,
}

/// Flows [m³/s]: `into_a` into chamber a, `out_of_b` out of chamber b.
#[derive(Clone, Copy, Debug, Default)]
pub struct ServoFlows {
    pub into_a: f64,
    pub out_of_b: f64,
    /// Flow drawn from the supply (P port) and returned to tank (T port).
    pub supply: f64,
    pub tank: f64,
}

impl ZeroLappedValve {
    /// Regularised signed square root √|Δp|·sign(Δp).
    #[inline]
    pub fn root(&self, dp: f64) -> f64 {
        dp / (dp * dp + self.laminar_pressure * self.laminar_pressure).sqrt().sqrt()
    }

    #[inline]
    pub fn flows(&self, xv: f64, ps: f64, pt: f64, pa: f64, pb: f64) -> ServoFlows {
        let x = xv.clamp(-self.max_opening, self.max_opening);
        let (xp, xn) = (x.max(0.0), (-x).max(0.0));
        let bv = self.flow_coefficient;
        let p_a = bv * xp * self.root(ps - pa); // P -> A
        let b_t = bv * xp * self.root(pb - pt); // B -> T
        let a_t = bv * xn * self.root(pa - pt); // A -> T
        let p_b = bv * xn * self.root(ps - pb); // P -> B
        ServoFlows { into_a: p_a - a_t, out_of_b: b_t - p_b, supply: p_a + p_b, tank: b_t + a_t }
    }
}
