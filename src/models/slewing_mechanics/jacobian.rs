//! Structured Jacobian of the seed-002 slewing mechanics for Rosenbrock23Dyn: the banded boom
//! block bordered by φ and the load (x, y, z), block elimination, O(n) per step, no allocation.

use super::equations::{StateView, System};
use crate::components::timoshenko_beam::{BandCholesky, BandMatrix};
use crate::solver::StructuredJacobian;
use nalgebra::{DVector, Matrix4, Vector4};

/// Structured iteration matrix of the Rosenbrock step. In mass form `r(p, v, a) = 𝓜(p)·a −
/// F(p, v) = 0` the exact Jacobian is `J = −𝓜⁻¹·∂r/∂(p, v)` (at the current accelerations), so
/// the second-order Schur system becomes `H·k_v = 𝓜·b_v − hd·(∂r/∂p)·b_p` with
/// `H = 𝓜 + hd·∂r/∂v + hd²·∂r/∂p`. H is the banded boom block `M + hd·βK + hd²(K − Ω²M)` (plus
/// the rope at the tip DOF) bordered by four rows and columns (φ, x, y, z): φ couples to every
/// node, the load only to the tip. Block elimination on the border: five band solves to
/// factorise, one per solve, a 4×4 Schur complement, i.e. O(n) work and no allocation.
#[derive(Clone, Debug)]
pub(super) struct JacWs {
    pub(super) b: BandMatrix,
    pub(super) chol: BandCholesky,
    /// Border columns of H in the q rows (φ dense; x, y, z only at the tip), and B⁻¹ of them.
    pub(super) e_phi: Vec<f64>,
    pub(super) e_tip: [f64; 3],
    pub(super) y_cols: [Vec<f64>; 4],
    /// Border row φ of H in the q columns, and the load rows' tip entries.
    pub(super) f_phi: Vec<f64>,
    pub(super) f_tip: [f64; 3],
    pub(super) s4_inv: Matrix4<f64>,
    /// ∂r/∂p pieces for the right-hand side: row φ (q part, x, y), load rows [x, y, z, q_tip],
    /// tip row [x, y, z, q_tip] (on top of K − Ω²M).
    pub(super) rp_phi_q: Vec<f64>,
    pub(super) rp_phi_xy: [f64; 2],
    pub(super) rp_load: [[f64; 4]; 3],
    pub(super) rp_tip: [f64; 4],
    pub(super) om2: f64,
    pub(super) j_phi: f64,
    pub(super) xy: [f64; 2],
    pub(super) forcing: bool,
    /// `hd = h·d` of the last factorisation (the solves need it).
    pub(super) hd: f64,
    pub(super) w: Vec<f64>,
    pub(super) t1: Vec<f64>,
    pub(super) t2: Vec<f64>,
}

impl JacWs {
    #[inline]
    pub(super) fn new(sys: &System) -> Result<Self, String> {
        let nq = sys.nq();
        let z = || vec![0.0; nq];
        Ok(JacWs {
            b: sys.beam.mass.clone(),
            chol: BandCholesky::new(&sys.beam.mass)?,
            e_phi: z(),
            e_tip: [0.0; 3],
            y_cols: [z(), z(), z(), z()],
            f_phi: z(),
            f_tip: [0.0; 3],
            s4_inv: Matrix4::identity(),
            rp_phi_q: z(),
            rp_phi_xy: [0.0; 2],
            rp_load: [[0.0; 4]; 3],
            rp_tip: [0.0; 4],
            om2: 0.0,
            j_phi: 0.0,
            xy: [0.0; 2],
            forcing: false,
            hd: 0.0,
            w: z(),
            t1: z(),
            t2: z(),
        })
    }
}

/// The model's [`StructuredJacobian`] for one step: the system (immutable) and the workspace.
pub(super) struct Structured<'a> {
    pub(super) sys: &'a System,
    pub(super) ws: &'a mut JacWs,
}

impl StructuredJacobian for Structured<'_> {
    /// Without kinematic forcing f does not depend on t (the torque is held over the
    /// communication step), so ∂f/∂t = 0 exactly and is not differenced (one right-hand side
    /// per step fewer; the forward difference would give exactly 0 too).
    #[inline]
    fn autonomous(&self) -> bool {
        self.sys.forcing.is_none()
    }

    #[inline]
    fn factor(&mut self, _t: f64, y: &DVector<f64>, f0: &DVector<f64>, hd: f64) -> bool {
        let s = self.sys;
        let ws = &mut *self.ws;
        ws.hd = hd;
        let nq = s.nq();
        let np = s.npos();
        let tip = s.beam.tip();
        let StateView { q, x, yy, z, om, qd, xd, yd, zd, .. } = s.view(y.as_slice());
        let acc = &f0.as_slice()[np..];
        let (alpha, ax, ay) = (acc[0], acc[1 + nq], acc[2 + nq]);
        let m = s.mass;
        let forcing = s.forcing.is_some();
        ws.forcing = forcing;
        ws.om2 = om * om;
        ws.xy = [x, yy];
        // Mq in t1, Mq̇ in t2
        s.beam.mass.mul_into2(q, &mut ws.t1, qd, &mut ws.t2);
        let qmq: f64 = q.iter().zip(&ws.t1).map(|(a, b)| a * b).sum();
        let qmqd: f64 = q.iter().zip(&ws.t2).map(|(a, b)| a * b).sum();
        ws.j_phi = s.j_super + s.beam.slew_inertia + qmq + m * (x * x + yy * yy);
        // rope Jacobians
        let d = [x - s.tip_radius, yy - q[tip], z - s.tip_height];
        let dd = [xd, yd - qd[tip], zd];
        let (jd, jv) = s.rope_jacobian(d, dd);
        // ∂r/∂p and ∂r/∂v on the border
        let fz = if forcing { 0.0 } else { 1.0 };
        for i in 0..nq {
            ws.rp_phi_q[i] = fz * (2.0 * alpha * ws.t1[i] + 2.0 * om * ws.t2[i]);
            ws.f_phi[i] = fz * (s.beam.coupling[i] + hd * 2.0 * om * ws.t1[i]) + hd * hd * ws.rp_phi_q[i];
            ws.e_phi[i] = s.beam.coupling[i] - hd * 2.0 * om * ws.t1[i];
        }
        ws.rp_phi_xy = [fz * (2.0 * m * x * alpha + m * ay + 2.0 * m * om * xd), fz * (2.0 * m * yy * alpha - m * ax + 2.0 * m * om * yd)];
        let rv_phi_om = fz * 2.0 * (qmqd + m * (x * xd + yy * yd));
        let rv_phi_xy = [fz * 2.0 * m * om * x, fz * 2.0 * m * om * yy];
        let mut rv_load = [[0.0; 4]; 3];
        let mut rv_load_om = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                ws.rp_load[i][j] = -jd[i][j];
                rv_load[i][j] = -jv[i][j];
            }
            ws.rp_load[i][3] = jd[i][1];
            rv_load[i][3] = jv[i][1];
        }
        ws.rp_load[0][0] -= m * om * om;
        ws.rp_load[1][1] -= m * om * om;
        ws.rp_load[0][1] -= m * alpha;
        ws.rp_load[1][0] += m * alpha;
        rv_load[0][1] -= 2.0 * m * om;
        rv_load[1][0] += 2.0 * m * om;
        rv_load_om[0] = -m * (2.0 * yd + 2.0 * om * x);
        rv_load_om[1] = -m * (-2.0 * xd + 2.0 * om * yy);
        let mut rv_tip = [0.0; 4];
        for j in 0..3 {
            ws.rp_tip[j] = jd[1][j];
            rv_tip[j] = jv[1][j];
        }
        ws.rp_tip[3] = -jd[1][1];
        rv_tip[3] = -jv[1][1];
        // banded block B = M + hd βK + hd²(K − Ω²M) + tip rope terms
        let (mb, kb) = (&s.beam.mass.band, &s.beam.stiffness.band);
        let (c1, c2) = (hd * s.damping + hd * hd, 1.0 - hd * hd * om * om);
        for (k, bk) in ws.b.band.iter_mut().enumerate() {
            *bk = c2 * mb[k] + c1 * kb[k];
        }
        ws.b.band[tip * (crate::components::timoshenko_beam::BAND + 1)] += hd * rv_tip[3] + hd * hd * ws.rp_tip[3];
        if ws.chol.refactor(&ws.b).is_err() {
            return false;
        }
        for j in 0..3 {
            ws.e_tip[j] = hd * rv_tip[j] + hd * hd * ws.rp_tip[j];
            ws.f_tip[j] = hd * rv_load[j][3] + hd * hd * ws.rp_load[j][3];
        }
        // Y = B⁻¹E
        ws.y_cols[0].copy_from_slice(&ws.e_phi);
        ws.chol.solve(&mut ws.y_cols[0]);
        for j in 0..3 {
            let col = &mut ws.y_cols[j + 1];
            col.iter_mut().for_each(|v| *v = 0.0);
            col[tip] = ws.e_tip[j];
            ws.chol.solve(col);
        }
        // D4 (border-border block of H)
        let mut d4 = Matrix4::zeros();
        if forcing {
            d4[(0, 0)] = 1.0;
        } else {
            d4[(0, 0)] = ws.j_phi + hd * rv_phi_om;
            d4[(0, 1)] = -m * yy + hd * rv_phi_xy[0] + hd * hd * ws.rp_phi_xy[0];
            d4[(0, 2)] = m * x + hd * rv_phi_xy[1] + hd * hd * ws.rp_phi_xy[1];
        }
        let m_load_phi = [-m * yy, m * x, 0.0];
        for i in 0..3 {
            d4[(i + 1, 0)] = m_load_phi[i] + hd * rv_load_om[i];
            for j in 0..3 {
                d4[(i + 1, j + 1)] = if i == j { m } else { 0.0 } + hd * rv_load[i][j] + hd * hd * ws.rp_load[i][j];
            }
        }
        // S4 = D4 − F·Y
        for k in 0..4 {
            let fy: f64 = ws.f_phi.iter().zip(&ws.y_cols[k]).map(|(a, b)| a * b).sum();
            d4[(0, k)] -= fy;
            for i in 0..3 {
                d4[(i + 1, k)] -= ws.f_tip[i] * ws.y_cols[k][tip];
            }
        }
        match d4.try_inverse() {
            Some(inv) if inv.iter().all(|v| v.is_finite()) => {
                ws.s4_inv = inv;
                true
            }
            _ => false,
        }
    }

    #[inline]
    fn solve(&mut self, xv: &mut DVector<f64>) {
        let s = self.sys;
        let ws = &mut *self.ws;
        let hd = ws.hd;
        let nq = s.nq();
        let np = s.npos();
        let tip = s.beam.tip();
        let m = s.mass;
        let x = xv.as_mut_slice();
        let (bp, bv) = x.split_at_mut(np);
        let (bpq, bvq) = (&bp[1..1 + nq], &bv[1..1 + nq]);
        let bpl = [bp[1 + nq], bp[2 + nq], bp[3 + nq], bpq[tip]];
        let bvl = [bv[1 + nq], bv[2 + nq], bv[3 + nq]];
        let [xx, yy] = ws.xy;
        // q part of 𝓜 b_v − hd (∂r/∂p) b_p: c bv_φ + M bv_q − hd[(K − Ω²M) bp_q + tip terms]
        s.beam.mass.mul_into(bvq, &mut ws.w);
        BandMatrix::mul_pair_into(&s.beam.stiffness, &s.beam.mass, bpq, &mut ws.t1, &mut ws.t2);
        for i in 0..nq {
            ws.w[i] += s.beam.coupling[i] * bv[0] - hd * (ws.t1[i] - ws.om2 * ws.t2[i]);
        }
        ws.w[tip] -= hd * (ws.rp_tip[0] * bpl[0] + ws.rp_tip[1] * bpl[1] + ws.rp_tip[2] * bpl[2] + ws.rp_tip[3] * bpl[3]);
        // border part
        let mut rb = Vector4::zeros();
        if ws.forcing {
            rb[0] = bv[0];
        } else {
            let cb: f64 = s.beam.coupling.iter().zip(bvq).map(|(a, b)| a * b).sum();
            let rpq: f64 = ws.rp_phi_q.iter().zip(bpq).map(|(a, b)| a * b).sum();
            rb[0] = ws.j_phi * bv[0] + cb - m * yy * bvl[0] + m * xx * bvl[1] - hd * (rpq + ws.rp_phi_xy[0] * bpl[0] + ws.rp_phi_xy[1] * bpl[1]);
        }
        let m_load_phi = [-m * yy, m * xx, 0.0];
        for i in 0..3 {
            let rp: f64 = (0..4).map(|j| ws.rp_load[i][j] * bpl[j]).sum();
            rb[i + 1] = m_load_phi[i] * bv[0] + m * bvl[i] - hd * rp;
        }
        // block elimination: w ← B⁻¹ r_q, z_b = S4⁻¹ (r_b − F w), z_q = w − Y z_b
        ws.chol.solve(&mut ws.w);
        let fw: f64 = ws.f_phi.iter().zip(&ws.w).map(|(a, b)| a * b).sum();
        rb[0] -= fw;
        for i in 0..3 {
            rb[i + 1] -= ws.f_tip[i] * ws.w[tip];
        }
        let zb = ws.s4_inv * rb;
        for i in 0..nq {
            ws.w[i] -= ws.y_cols[0][i] * zb[0] + ws.y_cols[1][i] * zb[1] + ws.y_cols[2][i] * zb[2] + ws.y_cols[3][i] * zb[3];
        }
        bv[0] = zb[0];
        bv[1..1 + nq].copy_from_slice(&ws.w);
        bv[1 + nq] = zb[1];
        bv[2 + nq] = zb[2];
        bv[3 + nq] = zb[3];
        for i in 0..np {
            bp[i] += hd * bv[i];
        }
    }
}

impl super::SlewingMechanics {
    /// Check hook for `tests/structured_jacobians.rs` (not part of the FMU): the relative error
    /// of the structured solve of W·k = b (W = I − hd·J) against a dense solve with the Jacobian
    /// differenced column by column, on this model's state moved, swinging and deflected.
    #[doc(hidden)]
    pub fn structured_solve_error(&mut self, hd: f64) -> f64 {
        use nalgebra::DMatrix;
        let n = self.y.len();
        let np = n / 2;
        let nq = self.sys.nq();
        let mut y = self.y.clone();
        for i in 0..n {
            y[i] += 1e-2 * ((i as f64) * 0.77).sin() * if i < np { 1.0 } else { 0.3 };
        }
        y[np] = 0.05; // Ω
        y[1 + nq] += 0.8; // radial swing
        let (torque, t) = (120.0, 3.0);
        let sys = self.sys.clone();
        let mut sc = self.sc.clone();
        let mut f0 = DVector::zeros(n);
        sys.rhs(&mut sc, t, y.as_slice(), torque, 0.0, f0.as_mut_slice());
        let mut jac = DMatrix::zeros(n, n);
        let mut fp = DVector::zeros(n);
        let mut fm = DVector::zeros(n);
        for j in 0..n {
            let h = 1e-4 * y[j].abs().max(1e-3); // central: truncation ~1e-8, round-off small
            let mut yp = y.clone();
            yp[j] += h;
            sys.rhs(&mut sc, t, yp.as_slice(), torque, 0.0, fp.as_mut_slice());
            yp[j] -= 2.0 * h;
            sys.rhs(&mut sc, t, yp.as_slice(), torque, 0.0, fm.as_mut_slice());
            jac.set_column(j, &((&fp - &fm) / (2.0 * h)));
        }
        let w = DMatrix::identity(n, n) - &jac * hd;
        let b = DVector::from_iterator(n, (0..n).map(|i| ((i as f64) * 1.3).cos()));
        let dense = w.lu().solve(&b).expect("dense W regular");
        let mut lin = Structured { sys: &sys, ws: &mut self.jac };
        if !lin.factor(t, &y, &f0, hd) {
            return f64::INFINITY;
        }
        let mut k = b.clone();
        lin.solve(&mut k);
        (&k - &dense).amax() / dense.amax()
    }
}
