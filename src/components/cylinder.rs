//! Double-acting hydraulic cylinder (seed 003, eq. 18–20): chamber volumes from the stroke
//! position and the force `F = p_cap·A_cap − p_rod·A_ann − r_f·v` (eq. 19).
//! Position x = 0 at the start of the stroke used, v = dx/dt > 0 when extending.

use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct Cylinder {
    pub piston_diameter: f64,
    pub rod_diameter: f64,
    /// Usable stroke [m].
    pub stroke: f64,
    /// Dead volume of the cap side at x = 0 (incl. pipe 3) [m³].
    pub cap_dead_volume: f64,
    /// Dead volume of the rod side at x = stroke (incl. pipe 4) [m³].
    pub rod_dead_volume: f64,
    /// Viscous friction r_f [N·s/m].
    pub friction: f64,
}

impl Cylinder {
    /// Piston (cap-side) area [m²].
    #[inline]
    pub fn cap_area(&self) -> f64 {
        std::f64::consts::PI / 4.0 * self.piston_diameter * self.piston_diameter
    }
    /// Annulus (rod-side) area [m²].
    #[inline]
    pub fn annulus_area(&self) -> f64 {
        std::f64::consts::PI / 4.0 * (self.piston_diameter * self.piston_diameter - self.rod_diameter * self.rod_diameter)
    }
    /// Cap-side volume [m³] at position `x` (clamped to the stroke).
    #[inline]
    pub fn cap_volume<T: Real>(&self, x: T) -> T {
        T::c(self.cap_dead_volume) + T::c(self.cap_area()) * x.clamp(0.0, self.stroke)
    }
    /// Rod-side volume [m³] at position `x`.
    #[inline]
    pub fn rod_volume<T: Real>(&self, x: T) -> T {
        T::c(self.rod_dead_volume) + T::c(self.annulus_area()) * (T::c(self.stroke) - x.clamp(0.0, self.stroke))
    }
    /// Force on the rod [N], positive pushing (eq. 19).
    #[inline]
    pub fn force<T: Real>(&self, p_cap: T, p_rod: T, v: T) -> T {
        p_cap * self.cap_area() - p_rod * self.annulus_area() - v * self.friction
    }
}
