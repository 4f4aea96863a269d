//! Cylinder and rope of the seed-000 crane: the two forces that act on only a few coordinates.
//! * Cylinder (virtual work, seed eqs. 7–18): `Q = F·∂l/∂g`, l = |P(θ, q) − C| the pin-to-pin
//!   length, P = R(θ)·(s_P − d_P·w'(s_P), d_P + w(s_P)) the eye on the deformed boom, plus the
//!   end stops of the stroke.
//! * Rope (seed Section 5, assumption (2)): tip T = R(θ)·(L, w(L)), tension
//!   `T = max(0, k(l_r − l_0) + d·l_r')` ([`ElasticRope`](crate::components::elastic_rope::ElasticRope))
//!   along the rope, on the tip (through ∂T/∂θ, ∂T/∂w(L)) and on the payload.

use super::{perp, rot, CraneMechanics, MechEval};
use crate::portable_math::PortableMath;
use nalgebra::{DVector, Vector2};

/// Position-dependent quantities of the cylinder and rope forces (see
/// `CraneMechanics::local_geometry`).
#[derive(Clone, Copy, Debug)]
pub(super) struct LocalGeometry {
    pub(super) l: f64,
    pub(super) dl_dth: f64,
    pub(super) dl_dq: [f64; 4],
    pub(super) tip: Vector2<f64>,
    pub(super) e2: Vector2<f64>,
    pub(super) lr: f64,
    pub(super) e: Vector2<f64>,
}

/// Most coordinates touched by the cylinder and the rope: θ, 4 eye DOFs, the tip DOF, payload.
pub(super) const NLOC: usize = 8;

impl CraneMechanics {
    /// Generalised forces of the cylinder (with its end stops) and of the rope, at the local
    /// coordinates `self.loc` (into `out`, by slot); O(1). Also the geometric quantities.
    #[inline]
    pub(super) fn local_forces(&self, y: &DVector<f64>, force: f64, out: &mut [f64; NLOC]) -> MechEval {
        let g = self.local_geometry(y);
        self.local_forces_at(&g, y, force, out)
    }

    /// The position-dependent part of [`CraneMechanics::local_forces`] (cylinder eye, pin
    /// distance and its gradient, rope direction); it depends on θ, q and the payload position
    /// only, so the velocity columns of the local Jacobian reuse it.
    #[inline]
    pub(super) fn local_geometry(&self, y: &DVector<f64>) -> LocalGeometry {
        let (nb, nq) = (self.nb, self.nb - 1);
        let th = y[0];
        let q = &y.as_slice()[1..1 + nq];
        let (s, c) = th.libm_sin_cos();
        // Cylinder eye on the deformed boom.
        let (wp, dwp) = self.eye_shape.eval(q);
        let p = rot(s, c, Vector2::new(self.eye_s - self.eye_d * dwp, self.eye_d + wp));
        let d = p - self.base;
        let l = d.norm();
        let u = d / l;
        let dl_dth = u.dot(&perp(p));
        let mut dl_dq = [0.0; 4];
        for k in 0..4 {
            if self.eye_shape.dofs[k].is_some() {
                let dv = rot(s, c, Vector2::new(-self.eye_d * self.eye_shape.dphi[k], self.eye_shape.phi[k]));
                dl_dq[k] = u.dot(&dv);
            }
        }
        // Rope between the tip and the payload.
        let it = self.boom.tip_dof();
        let tip = rot(s, c, Vector2::new(self.boom.length, q[it]));
        let e2 = Vector2::new(-s, c);
        let rl = Vector2::new(y[nb], y[nb + 1]);
        let dr = rl - tip;
        let lr = dr.norm();
        let e = dr / lr;
        LocalGeometry { l, dl_dth, dl_dq, tip, e2, lr, e }
    }

    /// [`CraneMechanics::local_forces`] with the geometry `g` of the positions of `y`.
    #[inline]
    pub(super) fn local_forces_at(&self, g: &LocalGeometry, y: &DVector<f64>, force: f64, out: &mut [f64; NLOC]) -> MechEval {
        let (nb, ng, nq) = (self.nb, self.ng, self.nb - 1);
        let om = y[ng];
        let qd = &y.as_slice()[ng + 1..ng + 1 + nq];
        let (l, dl_dth, dl_dq, tip, e2, lr, e) = (g.l, g.dl_dth, g.dl_dq, g.tip, g.e2, g.lr, g.e);
        let mut ldot = dl_dth * om;
        for k in 0..4 {
            if let Some(i) = self.eye_shape.dofs[k] {
                ldot += dl_dq[k] * qd[i];
            }
        }
        let x = l - self.l_min;
        let stop = self.stop.force(-x, -ldot) - self.stop.force(x - self.stroke, ldot);
        let f = force + stop;
        let it = self.boom.tip_dof();
        let tip_v = perp(tip) * om + e2 * qd[it];
        let vl = Vector2::new(y[ng + nb], y[ng + nb + 1]);
        let lr_dot = e.dot(&(vl - tip_v));
        let tension = self.rope.tension(lr, lr_dot);
        let f_tip = e * tension;
        *out = [0.0; NLOC];
        out[0] = f * dl_dth + f_tip.dot(&perp(tip)); // virtual work of cylinder and rope on θ
        for k in 0..4 {
            if self.eye_shape.dofs[k].is_some() {
                out[self.eye_slot[k]] += f * dl_dq[k]; // eq. 7-18: F ∂l/∂q at the eye
            }
        }
        out[self.tip_slot] += f_tip.dot(&e2);
        out[self.nloc - 2] = -f_tip.x;
        out[self.nloc - 1] = -f_tip.y;
        MechEval {
            length: l,
            velocity: ldot,
            lever_arm: dl_dth,
            stop_force: stop,
            tip,
            tip_velocity: tip_v,
            rope_length: lr,
            rope_force: tension,
            rope_dir: e,
            swing_angle: 0.0, // set by evaluate_with (outputs only: no atan2 per right-hand side)
            foot: Vector2::zeros(),
            angular_acceleration: 0.0,
        }
    }
}
