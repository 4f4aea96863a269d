//! Boom of the seed-000 crane (floating frame, seed eqs. 5–6): gravity, elasticity and
//! structural damping on the generalised coordinates g = (θ, q, x_L, y_L), the arrow solve of
//! the constant mass matrix [[J0, cᵀ], [c, M_ee]], the right-hand side y' = (ġ, M⁻¹Q), the
//! foot reaction (momentum balance of the boom) and the energy.

use super::{perp, rot, CraneMechanics, MechEval, NLOC};
use crate::portable_math::PortableMath;
use crate::solver::bordered_band::Band;
use nalgebra::{DVector, Vector2};

/// Work vectors of one right-hand-side evaluation (no allocation per step).
#[derive(Clone, Debug)]
pub(super) struct Work {
    pub(super) qb: DVector<f64>,
    pub(super) acc: DVector<f64>,
    pub(super) kq: DVector<f64>,
}

impl CraneMechanics {
    /// Generalised forces on the boom coordinates (into `w.qb`; `w.kq` = K q + β K q̇) and the
    /// payload force, at state `y` under cylinder force `force`: gravity, elasticity and
    /// structural damping (band, O(n)) plus the local cylinder and rope forces.
    #[inline]
    pub(super) fn forces(&self, y: &DVector<f64>, force: f64, w: &mut Work) -> (MechEval, Vector2<f64>) {
        let (ng, nq) = (self.ng, self.nb - 1);
        let mut loc = [0.0; NLOC];
        let ev = self.local_forces(y, force, &mut loc);
        let q = &y.as_slice()[1..1 + nq];
        let qd = &y.as_slice()[ng + 1..ng + 1 + nq];
        let (s, c) = y[0].libm_sin_cos();
        let g = self.gravity;
        let fq = self.boom.gravity_vector.dot(&y.rows(1, nq));
        w.kq.fill(0.0);
        if self.beta > 0.0 {
            self.kband.mul_add2(1.0, q, self.beta, qd, w.kq.as_mut_slice()); // K q + structural damping β K q̇
        } else {
            self.kband.mul_add(1.0, q, w.kq.as_mut_slice());
        }
        w.qb[0] = -g * self.boom.first_moment * c + g * s * fq;
        for i in 0..nq {
            w.qb[1 + i] = -g * c * self.boom.gravity_vector[i] - w.kq[i];
        }
        for k in 0..self.nloc - 2 {
            w.qb[self.loc[k]] += loc[k];
        }
        let f_payload = Vector2::new(loc[self.nloc - 2], loc[self.nloc - 1] - self.payload_mass * g);
        (ev, f_payload)
    }

    /// Boom accelerations from the boom forces: [[J0, cᵀ], [c, M_ee]] a = Q (arrow solve).
    #[inline]
    pub(super) fn boom_accelerations(&self, w: &mut Work) {
        let nq = self.nb - 1;
        let a = w.acc.as_mut_slice();
        a[1..].copy_from_slice(&w.qb.as_slice()[1..]);
        self.mee_lu.solve(&mut a[1..]);
        let cy: f64 = self.boom.coupling.iter().zip(&a[1..]).map(|(c, y)| c * y).sum();
        let a0 = (w.qb[0] - cy) / self.m_schur;
        a[0] = a0;
        for i in 0..nq {
            a[1 + i] -= self.x_c[i] * a0;
        }
    }

    /// y' = (ġ, M⁻¹Q) into `dy`.
    #[inline]
    pub(super) fn rhs(&self, y: &DVector<f64>, force: f64, dy: &mut DVector<f64>, w: &mut Work) {
        let (nb, ng) = (self.nb, self.ng);
        let (_, fp) = self.forces(y, force, w);
        self.boom_accelerations(w);
        for i in 0..ng {
            dy[i] = y[ng + i];
        }
        for i in 0..nb {
            dy[ng + i] = w.acc[i];
        }
        dy[ng + nb] = fp.x / self.payload_mass;
        dy[ng + nb + 1] = fp.y / self.payload_mass;
    }

    /// State derivative y' at `y` under cylinder force `force` (allocates; for analysis and
    /// monolithic linearisation outside doStep).
    #[inline]
    pub fn derivatives(&self, y: &DVector<f64>, force: f64) -> DVector<f64> {
        let mut w = self.work.clone();
        let mut dy = DVector::zeros(y.len());
        self.rhs(y, force, &mut dy, &mut w);
        dy
    }

    /// Full evaluation for outputs: accelerations, foot reaction (allocates a work copy).
    #[inline]
    pub fn evaluate(&self, y: &DVector<f64>, force: f64) -> MechEval {
        let mut w = self.work.clone();
        self.evaluate_with(y, force, &mut w)
    }

    #[inline]
    pub(super) fn evaluate_with(&self, y: &DVector<f64>, force: f64, w: &mut Work) -> MechEval {
        let (mut ev, _) = self.forces(y, force, w);
        ev.swing_angle = (y[self.nb] - ev.tip.x).libm_atan2(ev.tip.y - y[self.nb + 1]);
        self.boom_accelerations(w);
        let (ng, nq) = (self.ng, self.nb - 1);
        let th = y[0];
        let om = y[ng];
        let (s, c) = th.libm_sin_cos();
        let al = w.acc[0];
        let f = &self.boom.gravity_vector;
        let (fq, fqd, fqdd) = (f.dot(&y.rows(1, nq)), f.dot(&y.rows(ng + 1, nq)), f.dot(&w.acc.rows(1, nq)));
        // Momentum of the boom: ∫μ r ds = R(θ)(S1, fᵀq); m a_G = its second derivative.
        let rm = rot(s, c, Vector2::new(self.boom.first_moment, fq));
        let rmd = rot(s, c, Vector2::new(0.0, fqd));
        let rmdd = rot(s, c, Vector2::new(0.0, fqdd));
        let ma = -rm * (om * om) + perp(rm) * al + perp(rmd) * (2.0 * om) + rmdd;
        // Cylinder force on the boom at P, along C→P.
        let (wp, dwp) = self.eye_shape.eval(&y.as_slice()[1..1 + nq]);
        let p = rot(s, c, Vector2::new(self.eye_s - self.eye_d * dwp, self.eye_d + wp));
        let u = (p - self.base).normalize();
        let f_cyl = u * (force + ev.stop_force);
        let weight = Vector2::new(0.0, -self.boom.total_mass() * self.gravity);
        ev.foot = ma - f_cyl - ev.rope_dir * ev.rope_force - weight;
        ev.angular_acceleration = al;
        ev
    }

    /// Total mechanical energy [J] (kinetic + gravity + elastic).
    #[inline]
    pub fn energy(&self, y: &DVector<f64>) -> f64 {
        let ev = self.evaluate(y, 0.0);
        self.energy_with(y, &ev)
    }

    /// Energy with the geometry `ev` of the same state (no allocation, O(n)).
    #[inline]
    pub(super) fn energy_with(&self, y: &DVector<f64>, ev: &MechEval) -> f64 {
        let (nb, ng, nq) = (self.nb, self.ng, self.nb - 1);
        let quad = |b: &Band, x: &[f64]| -> f64 { b.quad(x) };
        let om = y[ng];
        let qd = &y.as_slice()[ng + 1..ng + 1 + nq];
        let q = &y.as_slice()[1..1 + nq];
        let cqd: f64 = self.boom.coupling.iter().zip(qd).map(|(c, v)| c * v).sum();
        let kin_b = 0.5 * (self.boom.inertia_foot * om * om + 2.0 * om * cqd + quad(&self.mee, qd));
        let vl = Vector2::new(y[ng + nb], y[ng + nb + 1]);
        let kin_l = 0.5 * self.payload_mass * vl.norm_squared();
        let (s, c) = y[0].libm_sin_cos();
        let g = self.gravity;
        let pot_b = g * (s * self.boom.first_moment + c * self.boom.gravity_vector.dot(&y.rows(1, nq)));
        let el = 0.5 * quad(&self.kband, q);
        let rope = self.rope.energy(ev.rope_length);
        let x = ev.length - self.l_min;
        let pen = (-x).max(0.0) + (x - self.stroke).max(0.0);
        let stop = 0.5 * self.stop.stiffness * pen * pen;
        kin_b + kin_l + pot_b + el + rope + stop + self.payload_mass * g * y[nb + 1]
    }
}
