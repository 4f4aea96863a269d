//! Planar 2-DOF luffing mechanism of a pile driver (seed 001, Fig. 4, assumptions 1–2).
//!
//! Six rigid bodies: 1 mast (about B), 2 front cylinder block (pinned at A on the mast),
//! 3 front rod (pinned at E), 4 luffing frame (about C = origin), 5 rear rod (pinned at E),
//! 6 rear block (pinned at D on the platform); E is the compound joint of bodies 3, 4, 5.
//! Generalised coordinates q = (α, β): mast angle (0 = horizontal, forward = +x) and frame
//! angle of C→E. Inputs are the planar cylinder lengths d1 = |E − A|, d2 = |E − D|.
//!
//! * Inverse position (eq. 9–10): d1 = |E(β) − A(α)|, d2 = |E(β) − D|.
//! * Forward position (eq. 4–8): β from triangle C-D-E (cosine theorem), then α from
//!   triangle B-E-A; branch: frame above the platform, mast on the forward side.
//! * Jacobian and Hessian (eq. 11–20, hierarchical): ∂d/∂q and ∂²d/∂q² analytically;
//!   q' = J⁻¹ d', q'' = J⁻¹ (d'' − q'ᵀ H q'). β depends on d2 only (J is triangular).
//! * Body kinematics (eq. 21–28): centroid position/angle of every body with its first and
//!   second derivatives in q ("jets").
//! * Dynamics: the Newton–Euler equations of the six bodies (eq. 29–35) with the constraint
//!   forces eliminated give M(q) q'' + h(q, q') = Q_g(q) + Jᵀ F; [`Mechanism::hinge_forces`]
//!   then recovers every constraint force body by body, and the moment balances of the mast
//!   about B and the frame about C (not used for solving) are returned as residuals.
//!
//! Forces F = (F1, F2) are the planar forces of the cylinder pairs, positive pushing
//! (extending); the real mechanism carries a tension (negative F) while erecting.

use crate::portable_math::PortableMath;
use nalgebra::{Matrix2, Vector2};

type V2 = Vector2<f64>;

#[inline]
fn cross(a: &V2, b: &V2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A point with its first and second derivatives w.r.t. q = (α, β).
#[derive(Clone, Copy, Debug)]
pub struct PointJet {
    pub v: V2,
    pub g: [V2; 2],
    pub h: [[V2; 2]; 2],
}

/// A scalar with its first and second derivatives w.r.t. q.
#[derive(Clone, Copy, Debug)]
pub struct ScalarJet {
    pub v: f64,
    pub g: [f64; 2],
    pub h: [[f64; 2]; 2],
}

impl PointJet {
    pub fn fixed(p: V2) -> Self {
        PointJet { v: p, g: [V2::zeros(); 2], h: [[V2::zeros(); 2]; 2] }
    }
    /// `pivot + r·(cos(q_k + off), sin(q_k + off))`.
    pub fn rotating(pivot: V2, r: f64, q: f64, off: f64, k: usize) -> Self {
        let (s, c) = (q + off).libm_sin_cos();
        let mut j = PointJet::fixed(pivot + V2::new(c, s) * r);
        j.g[k] = V2::new(-s, c) * r;
        j.h[k][k] = V2::new(-c, -s) * r;
        j
    }
    pub fn sub(&self, o: &PointJet) -> PointJet {
        let mut j = *self;
        j.v -= o.v;
        for i in 0..2 {
            j.g[i] -= o.g[i];
            for k in 0..2 {
                j.h[i][k] -= o.h[i][k];
            }
        }
        j
    }
    /// Velocity J·q'.
    pub fn velocity(&self, qd: &V2) -> V2 {
        self.g[0] * qd[0] + self.g[1] * qd[1]
    }
    /// Acceleration J·q'' + q'ᵀ H q'.
    pub fn acceleration(&self, qd: &V2, qdd: &V2) -> V2 {
        self.velocity(qdd) + self.quadratic(qd)
    }
    pub fn quadratic(&self, qd: &V2) -> V2 {
        let mut a = V2::zeros();
        for i in 0..2 {
            for k in 0..2 {
                a += self.h[i][k] * (qd[i] * qd[k]);
            }
        }
        a
    }
}

impl ScalarJet {
    pub fn velocity(&self, qd: &V2) -> f64 {
        self.g[0] * qd[0] + self.g[1] * qd[1]
    }
    pub fn quadratic(&self, qd: &V2) -> f64 {
        let mut a = 0.0;
        for i in 0..2 {
            for k in 0..2 {
                a += self.h[i][k] * qd[i] * qd[k];
            }
        }
        a
    }
}

/// Length and direction angle of the vector `w` (jets): d = |w|, φ = atan2(w).
pub fn length_and_angle(w: &PointJet) -> (ScalarJet, ScalarJet) {
    let d = w.v.norm();
    let mut dj = ScalarJet { v: d, g: [0.0; 2], h: [[0.0; 2]; 2] };
    let mut pj = ScalarJet { v: w.v.y.libm_atan2(w.v.x), g: [0.0; 2], h: [[0.0; 2]; 2] };
    for i in 0..2 {
        dj.g[i] = w.v.dot(&w.g[i]) / d;
        pj.g[i] = cross(&w.v, &w.g[i]) / (d * d);
    }
    for i in 0..2 {
        for k in 0..2 {
            dj.h[i][k] = (w.g[k].dot(&w.g[i]) + w.v.dot(&w.h[i][k])) / d - dj.g[i] * dj.g[k] / d;
            pj.h[i][k] = (cross(&w.g[k], &w.g[i]) + cross(&w.v, &w.h[i][k])) / (d * d) - 2.0 * pj.g[i] * dj.g[k] / d;
        }
    }
    (dj, pj)
}

/// `base + r·(cos φ, sin φ)` along a line of angle φ (jets).
pub fn along(base: &PointJet, phi: &ScalarJet, r: f64) -> PointJet {
    let (s, c) = phi.v.libm_sin_cos();
    let u = V2::new(c, s);
    let n = V2::new(-s, c);
    let mut j = *base;
    j.v += u * r;
    for i in 0..2 {
        j.g[i] += n * (r * phi.g[i]);
        for k in 0..2 {
            j.h[i][k] += (n * phi.h[i][k] - u * (phi.g[i] * phi.g[k])) * r;
        }
    }
    j
}

/// Hinge coordinates (C = origin) and link lengths of the planar mechanism.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Mast pivot B on the platform [m].
    pub b: V2,
    /// Rear cylinder base D on the platform [m].
    pub d: V2,
    /// |C E| of the luffing frame [m].
    pub ce: f64,
    /// |B A| along the mast axis [m].
    pub ba: f64,
}

/// Mass properties. Mast and frame: inertia about their pivots B and C (seed: I1B, I4C);
/// cylinder parts: inertia about their own centroid (I2, I3, I5, I6).
#[derive(Clone, Copy, Debug)]
pub struct MassProperties {
    pub m: [f64; 6],
    /// I1B, I2, I3, I4C, I5, I6 [kg·m²].
    pub inertia: [f64; 6],
    /// r1 (B→G1 along the mast), r2 (A→G2), r3 (E→G3), r4 (C→G4 along C E), r5 (E→G5), r6 (D→G6) [m].
    pub r: [f64; 6],
    pub gravity: f64,
}

/// Everything kinematic at one posture.
#[derive(Clone, Copy, Debug)]
pub struct Posture {
    pub a: PointJet,
    pub e: PointJet,
    pub d1: ScalarJet,
    pub d2: ScalarJet,
    /// Angles of the front (A→E) and rear (D→E) cylinder axes.
    pub phi1: ScalarJet,
    pub phi2: ScalarJet,
    /// Centroids of bodies 1..6 and their angles.
    pub cg: [PointJet; 6],
    pub angle: [ScalarJet; 6],
}

/// Constraint forces [N]: force of the hinge on the body named.
#[derive(Clone, Copy, Debug, Default)]
pub struct HingeForces {
    /// On the front block at A (from the mast).
    pub a: V2,
    /// On the mast at B (from the platform).
    pub b: V2,
    /// On the frame at C (from the platform).
    pub c: V2,
    /// On the rear block at D (from the platform).
    pub d: V2,
    /// On the frame at E (from the pin, i.e. from both rods).
    pub e: V2,
    /// On the front rod / rear rod at E.
    pub e_front: V2,
    pub e_rear: V2,
    /// Transverse force and moment in the front / rear sliding pair.
    pub slide_front: (f64, f64),
    pub slide_rear: (f64, f64),
    /// Moment balance residuals of the mast about B and the frame about C [N·m], and force
    /// residual of the pin E [N] (zero when the equations are consistent).
    pub residual_mast: f64,
    pub residual_frame: f64,
}

#[derive(Clone, Copy, Debug)]
pub struct Mechanism {
    pub geo: Geometry,
    pub mass: MassProperties,
}

impl Mechanism {
    /// Inverse position problem (eq. 9–10) with all jets.
    pub fn posture(&self, alpha: f64, beta: f64) -> Posture {
        let mp = &self.mass;
        let a = PointJet::rotating(self.geo.b, self.geo.ba, alpha, 0.0, 0);
        let e = PointJet::rotating(V2::zeros(), self.geo.ce, beta, 0.0, 1);
        let dj = PointJet::fixed(self.geo.d);
        let (d1, phi1) = length_and_angle(&e.sub(&a));
        let (d2, phi2) = length_and_angle(&e.sub(&dj));
        let g1 = PointJet::rotating(self.geo.b, mp.r[0], alpha, 0.0, 0);
        let g4 = PointJet::rotating(V2::zeros(), mp.r[3], beta, 0.0, 1);
        let g2 = along(&a, &phi1, mp.r[1]);
        let g3 = along(&e, &phi1, -mp.r[2]);
        let g5 = along(&e, &phi2, -mp.r[4]);
        let g6 = along(&dj, &phi2, mp.r[5]);
        let ang = |v: f64, k: usize| {
            let mut s = ScalarJet { v, g: [0.0; 2], h: [[0.0; 2]; 2] };
            s.g[k] = 1.0;
            s
        };
        Posture { a, e, d1, d2, phi1, phi2, cg: [g1, g2, g3, g4, g5, g6], angle: [ang(alpha, 0), phi1, phi1, ang(beta, 1), phi2, phi2] }
    }

    /// Inverse position: (α, β) → (d1, d2) (eq. 9–10).
    pub fn lengths(&self, alpha: f64, beta: f64) -> (f64, f64) {
        let a = self.geo.b + V2::new(alpha.libm_cos(), alpha.libm_sin()) * self.geo.ba;
        let e = V2::new(beta.libm_cos(), beta.libm_sin()) * self.geo.ce;
        ((e - a).norm(), (e - self.geo.d).norm())
    }

    /// Forward position: (d1, d2) → (α, β) by the cosine theorem (eq. 4–8). `None` when the
    /// triangles do not close.
    pub fn angles(&self, d1: f64, d2: f64) -> Option<(f64, f64)> {
        let dd = self.geo.d.norm();
        let e = self.geo.ce;
        let c = (e * e + dd * dd - d2 * d2) / (2.0 * e * dd);
        if !(c.abs() <= 1.0) {
            return None;
        }
        let beta = self.geo.d.y.libm_atan2(self.geo.d.x) - c.libm_acos();
        let ep = V2::new(beta.libm_cos(), beta.libm_sin()) * e;
        let eb = ep - self.geo.b;
        let n = eb.norm();
        let a = self.geo.ba;
        let c2 = (a * a + n * n - d1 * d1) / (2.0 * a * n);
        if !(c2.abs() <= 1.0) {
            return None;
        }
        let alpha = eb.y.libm_atan2(eb.x) - c2.libm_acos();
        Some((alpha, beta))
    }

    /// Jacobian ∂(d1, d2)/∂(α, β).
    pub fn jacobian(p: &Posture) -> Matrix2<f64> {
        Matrix2::new(p.d1.g[0], p.d1.g[1], p.d2.g[0], p.d2.g[1])
    }

    /// Forward velocity and acceleration: q' = J⁻¹ d', q'' = J⁻¹ (d'' − q'ᵀ H q') (eq. 11–20).
    pub fn forward_rates(p: &Posture, dd: &V2, ddd: &V2) -> Option<(V2, V2)> {
        let ji = Self::jacobian(p).try_inverse()?;
        let qd = ji * dd;
        let qdd = ji * (ddd - V2::new(p.d1.quadratic(&qd), p.d2.quadratic(&qd)));
        Some((qd, qdd))
    }

    /// Mass matrix M(q), velocity terms h(q, q') and gravity forces Q_g(q) (generalised).
    pub fn dynamics_terms(&self, p: &Posture, qd: &V2) -> (Matrix2<f64>, V2, V2) {
        let mp = &self.mass;
        let mut m = Matrix2::zeros();
        let mut h = V2::zeros();
        let mut qg = V2::zeros();
        for b in 0..6 {
            let (mass, inertia) = self.body_mass(b);
            let g = &p.cg[b];
            let th = &p.angle[b];
            let a0 = g.quadratic(qd);
            let t0 = th.quadratic(qd);
            for i in 0..2 {
                for k in 0..2 {
                    m[(i, k)] += mass * g.g[i].dot(&g.g[k]) + inertia * th.g[i] * th.g[k];
                }
                h[i] += mass * g.g[i].dot(&a0) + inertia * th.g[i] * t0;
                qg[i] -= mass * mp.gravity * g.g[i].y;
            }
        }
        (m, h, qg)
    }

    /// Mass and centroidal inertia of body `b` (0-based).
    pub fn body_mass(&self, b: usize) -> (f64, f64) {
        let mp = &self.mass;
        match b {
            0 | 3 => (mp.m[b], mp.inertia[b] - mp.m[b] * mp.r[b] * mp.r[b]),
            _ => (mp.m[b], mp.inertia[b]),
        }
    }

    /// Accelerations q'' under planar cylinder forces `f` (positive pushing).
    pub fn acceleration(&self, p: &Posture, qd: &V2, f: &V2) -> V2 {
        let (m, h, qg) = self.dynamics_terms(p, qd);
        let q_f = Self::jacobian(p).transpose() * f;
        m.lu().solve(&(q_f + qg - h)).unwrap_or_else(|| V2::new(f64::NAN, f64::NAN))
    }

    /// Cylinder forces that hold the posture at rest: Jᵀ F + Q_g = 0.
    pub fn static_forces(&self, alpha: f64, beta: f64) -> V2 {
        let p = self.posture(alpha, beta);
        let (_, _, qg) = self.dynamics_terms(&p, &V2::zeros());
        Self::jacobian(&p).transpose().lu().solve(&(-qg)).unwrap_or_else(|| V2::new(f64::NAN, f64::NAN))
    }

    /// Constraint forces of all hinges from the Newton–Euler equations of the six bodies
    /// (eq. 29–35) at posture `p`, rates q', accelerations q'' and axial forces `f`.
    pub fn hinge_forces(&self, p: &Posture, qd: &V2, qdd: &V2, f: &V2) -> HingeForces {
        let gv = V2::new(0.0, -self.mass.gravity);
        let acc = |b: usize| p.cg[b].acceleration(qd, qdd);
        let angacc = |b: usize| p.angle[b].velocity(qdd) + p.angle[b].quadratic(qd);
        // One cylinder: block (body ib, pinned at P1) and rod (body ir, pinned at P2).
        // Unknowns: R1 (pin on block), R2 (pin on rod), transverse force N and moment Mp of
        // the sliding pair (acting on the block at its centroid); axial force f (eq. 30–31, 33–34).
        let cylinder = |ib: usize, ir: usize, phi: &ScalarJet, d: f64, rb: f64, rr: f64, force: f64| {
            let (mb, ib_) = self.body_mass(ib);
            let (mr, ir_) = self.body_mass(ir);
            let (s, c) = phi.v.libm_sin_cos();
            let u = V2::new(c, s);
            let n = V2::new(-s, c);
            let phidd = angacc(ib);
            let lb = (acc(ib) - gv) * mb;
            let lr = (acc(ir) - gv) * mr;
            let nn = ((ib_ + ir_) * phidd + rb * cross(&u, &lb) - rr * cross(&u, &lr)) / d;
            let r1 = lb + u * force - n * nn;
            let r2 = lr - u * force + n * nn;
            let mp = ib_ * phidd + rb * cross(&u, &lb) - rb * nn;
            (r1, r2, nn, mp)
        };
        let r = &self.mass.r;
        let (ra, re_f, nf, mf) = cylinder(1, 2, &p.phi1, p.d1.v, r[1], r[2], f[0]);
        let (rd, re_r, nr, mr) = cylinder(5, 4, &p.phi2, p.d2.v, r[5], r[4], f[1]);
        // Mast (eq. 29): R_B − R_A + m1 g = m1 a1.
        let (m1, _) = self.body_mass(0);
        let rb = (acc(0) - gv) * m1 + ra;
        let b = self.geo.b;
        let res_mast = cross(&(p.a.v - b), &(-ra)) + cross(&(p.cg[0].v - b), &(gv * m1)) - self.mass.inertia[0] * angacc(0);
        // Pin E (eq. 35): the forces of the pin on the three bodies sum to zero.
        let re = -(re_f + re_r);
        // Frame (eq. 32): R_C + R_E + m4 g = m4 a4.
        let (m4, _) = self.body_mass(3);
        let rc = (acc(3) - gv) * m4 - re;
        let res_frame = cross(&p.e.v, &re) + cross(&p.cg[3].v, &(gv * m4)) - self.mass.inertia[3] * angacc(3);
        HingeForces { a: ra, b: rb, c: rc, d: rd, e: re, e_front: re_f, e_rear: re_r, slide_front: (nf, mf), slide_rear: (nr, mr), residual_mast: res_mast, residual_frame: res_frame }
    }
}
