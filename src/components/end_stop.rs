//! Unilateral end stop (penalty spring-damper): force only while in contact and only pushing
//! back, `F = max(0, k·δ + c·δ')` for penetration δ > 0, else 0.

use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct EndStop {
    /// Contact stiffness [N/m] (or [N·m/rad] for an angular stop).
    pub stiffness: f64,
    /// Contact damping [N·s/m] (or [N·m·s/rad]).
    pub damping: f64,
}

impl EndStop {
    /// Restoring force (≥ 0) for penetration `depth` and penetration rate `rate`.
    #[inline]
    pub fn force<T: Real>(&self, depth: T, rate: T) -> T {
        if depth <= 0.0 {
            T::c(0.0)
        } else {
            (depth * self.stiffness + rate * self.damping).max(0.0)
        }
    }
    /// Partial derivatives `(∂force/∂depth, ∂force/∂rate)` of [`force`](Self::force)
    /// (zero while not in contact or while the contact force is clipped at zero).
    #[inline]
    pub fn force_slopes(&self, depth: f64, rate: f64) -> (f64, f64) {
        if depth > 0.0 && self.stiffness * depth + self.damping * rate > 0.0 {
            (self.stiffness, self.damping)
        } else {
            (0.0, 0.0)
        }
    }
}
