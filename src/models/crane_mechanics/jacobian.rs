//! Structured Jacobian of the seed-000 crane mechanics for Rosenbrock23Dyn: constant band
//! blocks, analytic gravity border, local differences of the cylinder and rope forces,
//! bordered-band solve (O(n) per step in the element count, no allocation).

use super::{CraneMechanics, NLOC};
use crate::portable_math::PortableMath;
use crate::solver::bordered_band::{Band, BorderedBand};
use crate::solver::StructuredJacobian;
use nalgebra::DVector;

/// Work of the structured Jacobian (allocated once; see [`MechJacobian`]).
#[derive(Clone, Debug)]
pub(super) struct JacWork {
    /// W's acceleration block S = M − hd·D − hd²·K_Q in the order (q, θ, x_L, y_L).
    pub(super) s: BorderedBand,
    /// ∂Q_b/∂g_a and ∂Q_b/∂ġ_a of the local (cylinder, end stop, rope) forces.
    pub(super) kloc: [[f64; NLOC]; NLOC],
    pub(super) dloc: [[f64; NLOC]; NLOC],
    /// Gravity stiffness: ∂Q_θ/∂θ and g·sin θ (∂Q_θ/∂q = ∂Q_q/∂θ = g sin θ f).
    pub(super) k_tt: f64,
    pub(super) g_sin: f64,
    pub(super) hd: f64,
    pub(super) ytmp: DVector<f64>,
    pub(super) r: Vec<f64>,
}

impl CraneMechanics {
    /// Combined index (q, θ, x_L, y_L) of the bordered-band matrix for coordinate `g`.
    #[inline]
    pub(super) fn cidx(&self, g: usize) -> usize {
        let nq = self.nb - 1;
        if g == 0 {
            nq
        } else if g < self.nb {
            g - 1
        } else {
            nq + 1 + (g - self.nb)
        }
    }
}

/// The structured Jacobian of the mechanics: y = (g, ġ), y' = (ġ, M⁻¹Q(g, ġ)), so
/// `W = I − hd·J` reduces to `S kv = M bv + hd K_Q bp`, `kp = bp + hd kv` with
/// `S = M − hd·D_Q − hd²·K_Q` (K_Q = ∂Q/∂g, D_Q = ∂Q/∂ġ). Elasticity, structural damping and
/// the mass matrix are constant (band), gravity couples θ to every node (border row/column,
/// analytic), and only the cylinder, end stops and rope are nonlinear: they act on at most 8
/// coordinates and are differenced there (16 evaluations of O(1)). S is bordered-banded
/// (interior q banded, border θ, x_L, y_L) and solved in O(n).
pub(super) struct MechJacobian<'a> {
    pub(super) m: &'a CraneMechanics,
    pub(super) w: &'a mut JacWork,
    pub(super) force: f64,
}

impl StructuredJacobian for MechJacobian<'_> {
    #[inline]
    fn autonomous(&self) -> bool {
        true // the force is held over the communication step
    }

    #[inline]
    fn factor(&mut self, _t: f64, y: &DVector<f64>, _f0: &DVector<f64>, hd: f64) -> bool {
        let (m, w) = (self.m, &mut *self.w);
        let (ng, nq, nl) = (m.ng, m.nb - 1, m.nloc);
        // Local forces: forward differences (increments as in Rosenbrock23Dyn::integrate).
        w.ytmp.copy_from(y);
        let mut base = [0.0; NLOC];
        let mut pert = [0.0; NLOC];
        // the positions are not perturbed in the velocity columns: their geometry is the base's
        let geom = m.local_geometry(&w.ytmp);
        m.local_forces_at(&geom, &w.ytmp, self.force, &mut base);
        for a in 0..nl {
            for vel in [false, true] {
                let k = m.loc[a] + if vel { ng } else { 0 };
                let x0 = w.ytmp[k];
                let d = 1e-7 * x0.abs().max(m.nominal[k] * 1e-2).max(1e-10);
                w.ytmp[k] = x0 + d;
                if vel {
                    m.local_forces_at(&geom, &w.ytmp, self.force, &mut pert);
                } else {
                    m.local_forces(&w.ytmp, self.force, &mut pert);
                }
                w.ytmp[k] = x0;
                for b in 0..nl {
                    let v = (pert[b] - base[b]) / d;
                    if vel {
                        w.dloc[b][a] = v;
                    } else {
                        w.kloc[b][a] = v;
                    }
                }
            }
        }
        // Gravity (analytic): Q_θ = −g S1 cos θ + g sin θ fᵀq, Q_q = −g cos θ f.
        let g = m.gravity;
        let (s, c) = y[0].libm_sin_cos();
        let fq = m.boom.gravity_vector.dot(&y.rows(1, nq));
        w.k_tt = g * m.boom.first_moment * s + g * c * fq;
        w.g_sin = g * s;
        w.hd = hd;
        // S = M − hd D − hd² K_Q: elastic block M_ee + (hd² + hd β) K (band) ...
        let h2 = hd * hd;
        w.s.band.assign_combination(1.0, &m.mee, h2 + hd * m.beta, &m.kband);
        w.s.col.fill(0.0);
        w.s.row.fill(0.0);
        w.s.corner.fill(0.0);
        // ... border θ: J0, c (mass coupling) and gravity ...
        let ct = m.cidx(0);
        w.s.add(ct, ct, m.boom.inertia_foot - h2 * w.k_tt);
        for i in 0..nq {
            let v = m.boom.coupling[i] - h2 * w.g_sin * m.boom.gravity_vector[i];
            w.s.add(i, ct, v);
            w.s.add(ct, i, v);
        }
        // ... payload mass ...
        for k in 0..2 {
            let cp = m.cidx(m.nb + k);
            w.s.add(cp, cp, m.payload_mass);
        }
        // ... and the local cylinder/rope block.
        for b in 0..nl {
            for a in 0..nl {
                let v = -hd * w.dloc[b][a] - h2 * w.kloc[b][a];
                if v != 0.0 {
                    w.s.add(m.cidx(m.loc[b]), m.cidx(m.loc[a]), v);
                }
            }
        }
        w.s.factor()
    }

    #[inline]
    fn solve(&mut self, x: &mut DVector<f64>) {
        let (m, w) = (self.m, &mut *self.w);
        let (ng, nb, nq, nl) = (m.ng, m.nb, m.nb - 1, m.nloc);
        let hd = w.hd;
        let xs = x.as_mut_slice();
        {
            let (bp, bv) = xs.split_at(ng);
            let r = &mut w.r;
            // r = M bv + hd K_Q bp, in the combined order (q, θ, x_L, y_L).
            let (rq, rb) = r.split_at_mut(nq);
            rq.fill(0.0);
            Band::mul_add_pair(&m.mee, 1.0, &bv[1..nb], &m.kband, -hd, &bp[1..nb], rq);
            let f = &m.boom.gravity_vector;
            let cvec = &m.boom.coupling;
            let mut rt = m.boom.inertia_foot * bv[0] + hd * w.k_tt * bp[0];
            for i in 0..nq {
                rq[i] += cvec[i] * bv[0] + hd * w.g_sin * f[i] * bp[0];
                rt += cvec[i] * bv[1 + i] + hd * w.g_sin * f[i] * bp[1 + i];
            }
            rb[0] = rt;
            rb[1] = m.payload_mass * bv[nb];
            rb[2] = m.payload_mass * bv[nb + 1];
            for b in 0..nl {
                let mut sum = 0.0;
                for a in 0..nl {
                    sum += w.kloc[b][a] * bp[m.loc[a]];
                }
                r[m.cidx(m.loc[b])] += hd * sum;
            }
        }
        w.s.solve(&mut w.r);
        for g in 0..ng {
            let kv = w.r[m.cidx(g)];
            xs[ng + g] = kv;
            xs[g] += hd * kv;
        }
    }
}

impl CraneMechanics {
    /// Check hook for `tests/structured_jacobians.rs` (not part of the FMU): the relative error
    /// of the structured solve of W·k = b (W = I − hd·J) against a dense solve with the Jacobian
    /// differenced column by column, at this model's state moved off equilibrium, under `force`.
    #[doc(hidden)]
    pub fn structured_solve_error(&self, force: f64, hd: f64) -> f64 {
        use nalgebra::DMatrix;
        let n = self.y.len();
        let mut y = self.y.clone();
        for i in 0..n {
            y[i] += 1e-3 * ((i as f64) * 0.77).sin() * self.nominal[i];
        }
        let mut work = self.work.clone();
        let mut f0 = DVector::zeros(n);
        self.rhs(&y, force, &mut f0, &mut work);
        let mut jac = DMatrix::zeros(n, n);
        let mut fp = DVector::zeros(n);
        let mut fm = DVector::zeros(n);
        for j in 0..n {
            let h = 1e-5 * y[j].abs().max(self.nominal[j]);
            let mut yp = y.clone();
            yp[j] += h;
            self.rhs(&yp, force, &mut fp, &mut work);
            yp[j] -= 2.0 * h;
            self.rhs(&yp, force, &mut fm, &mut work);
            jac.set_column(j, &((&fp - &fm) / (2.0 * h)));
        }
        let w = DMatrix::identity(n, n) - &jac * hd;
        let b = DVector::from_iterator(n, (0..n).map(|i| ((i as f64) * 1.3).cos()));
        let dense = w.lu().solve(&b).expect("dense W regular");
        let mut jw = self.jw.clone().expect("Jacobian work present between steps");
        let mut lin = MechJacobian { m: self, w: &mut jw, force };
        if !lin.factor(0.0, &y, &f0, hd) {
            return f64::INFINITY;
        }
        let mut k = b.clone();
        lin.solve(&mut k);
        (&k - &dense).amax() / dense.amax()
    }
}
