//! Rigid boom pivoting at joint A, luffed by a cylinder between C (platform) and P (boom)
//! (seed 003, Fig. 1 and 4, eq. 3–6 and 11; geometry of Table 1).
//!
//! Frame: A = (0, 0), x horizontal towards the boom tip, y up. B lies under A (AB = r4), C is
//! r1 from B towards the tip: C = (r1, −r4). P is on the boom axis: P = r3·(cos θ, sin θ).
//! The centre of gravity G sits at (x_G, y_G) in the boom frame.

use crate::portable_math::PortableMath;
use crate::dual::Real;
use nalgebra::{Scalar, Vector2};

#[derive(Clone, Copy, Debug)]
pub struct LuffingGeometry {
    /// BC: horizontal distance from B (under A) to the cylinder base C [m].
    pub r1: f64,
    /// AP: distance from the boom pivot A to the cylinder eye P [m].
    pub r3: f64,
    /// AB: vertical distance from A down to B [m].
    pub r4: f64,
}

/// Cylinder kinematics at one boom angle.
#[derive(Clone, Copy, Debug, Default)]
pub struct CylinderKinematics<T: Scalar = f64> {
    /// Pin-to-pin length l = |CP| [m].
    pub length: T,
    /// Unit vector from C to P.
    pub axis: Vector2<T>,
    /// Lever arm h = dl/dθ [m]: the moment of a cylinder force F about A is F·h (eq. 11 by
    /// virtual work, l' = h·θ').
    pub lever_arm: T,
    /// Eye position P [m].
    pub eye: Vector2<T>,
    /// (sin θ, cos θ) of the boom angle (evaluated once, reused by the boom's gravity terms).
    pub sin_cos: (T, T),
}

impl LuffingGeometry {
    pub fn base_c(&self) -> Vector2<f64> {
        Vector2::new(self.r1, -self.r4)
    }
    pub fn eye_p(&self, theta: f64) -> Vector2<f64> {
        Vector2::new(self.r3 * theta.libm_cos(), self.r3 * theta.libm_sin())
    }
    pub fn cylinder<T: Real>(&self, theta: T) -> CylinderKinematics<T> {
        let (s, c) = theta.libm_sin_cos();
        let p = Vector2::new(c * self.r3, s * self.r3);
        let d = Vector2::new(p.x - self.r1, p.y + self.r4); // P − C
        let length = (d.x * d.x + d.y * d.y).sqrt();
        let axis = Vector2::new(d.x / length, d.y / length);
        // Moment arm: z-component of P × axis.
        let lever_arm = p.x * axis.y - p.y * axis.x;
        CylinderKinematics { length, axis, lever_arm, eye: p, sin_cos: (s, c) }
    }
    /// Piston stroke from the horizontal boom (θ = 0) to the vertical one (θ = 90°) [m]:
    /// l(90°) − l(0) (2.210 m with seed 003's Table 1).
    pub fn stroke_to_vertical(&self) -> f64 {
        self.cylinder(std::f64::consts::FRAC_PI_2).length - self.cylinder(0.0).length
    }
    /// dh/dθ = d²l/dθ² with `k = self.cylinder(θ)`: for d = P − C,
    /// l·h = d·P′ and P″ = −P give h′ = (r3² − d·P − h²)/l.
    #[inline]
    pub fn lever_arm_slope(&self, k: &CylinderKinematics) -> f64 {
        let p = k.eye;
        let d_dot_p = k.axis.dot(&p) * k.length;
        (self.r3 * self.r3 - d_dot_p - k.lever_arm * k.lever_arm) / k.length
    }
    /// Boom angle at which the cylinder has length `l` (inverse kinematics, law of cosines).
    pub fn angle_for_length(&self, l: f64) -> f64 {
        let ac2 = self.r1 * self.r1 + self.r4 * self.r4;
        let ac = ac2.sqrt();
        let phi0 = self.r4.libm_atan2(self.r1);
        let c = ((self.r3 * self.r3 + ac2 - l * l) / (2.0 * self.r3 * ac)).clamp(-1.0, 1.0);
        c.libm_acos() - phi0
    }
}

#[derive(Clone, Copy, Debug)]
pub struct RigidBoom {
    pub mass: f64,
    /// Moment of inertia about the centre of gravity [kg·m²].
    pub inertia_cg: f64,
    /// Centre of gravity in the boom frame [m].
    pub cg: Vector2<f64>,
    pub gravity: f64,
}

impl RigidBoom {
    /// Moment of inertia about A [kg·m²] (parallel axes).
    pub fn inertia_a(&self) -> f64 {
        self.inertia_cg + self.mass * self.cg.norm_squared()
    }
    /// Position of G in the inertial frame (eq. 3).
    pub fn cg_world(&self, theta: f64) -> Vector2<f64> {
        self.cg_world_sc(theta.libm_sin_cos())
    }
    /// [`cg_world`](Self::cg_world) from `(sin θ, cos θ)`.
    #[inline]
    pub fn cg_world_sc<T: Real>(&self, (s, c): (T, T)) -> Vector2<T> {
        Vector2::new(c * self.cg.x - s * self.cg.y, s * self.cg.x + c * self.cg.y)
    }
    /// Gravity moment about A [N·m] (positive raises the boom).
    pub fn gravity_moment(&self, theta: f64) -> f64 {
        self.gravity_moment_sc(theta.libm_sin_cos())
    }
    /// [`gravity_moment`](Self::gravity_moment) from `(sin θ, cos θ)`.
    #[inline]
    pub fn gravity_moment_sc<T: Real>(&self, sc: (T, T)) -> T {
        self.cg_world_sc(sc).x * (-self.mass * self.gravity)
    }
    /// Force of joint A on the boom [N] from Newton's law for the centre of gravity (eq. 6):
    /// m·a_G = R_A + F_P + m·g.
    pub fn joint_force(&self, sin_cos: (f64, f64), omega: f64, alpha: f64, force_at_p: Vector2<f64>) -> Vector2<f64> {
        let r = self.cg_world_sc(sin_cos);
        let a_g = Vector2::new(-alpha * r.y, alpha * r.x) - r * (omega * omega);
        self.mass * a_g - force_at_p - Vector2::new(0.0, -self.mass * self.gravity)
    }
}
