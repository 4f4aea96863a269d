//! Optional structured path of [`Rosenbrock23Dyn`]: the model supplies `W = I − h·d·J` as a
//! factorisation it builds itself (analytic or partly differenced Jacobian, banded or bordered
//! solve), instead of the dense column-by-column difference Jacobian and dense LU of
//! [`Rosenbrock23Dyn::integrate`]. Same method, same step-size control, same saved state.

use super::{Rosenbrock23Dyn, D, E32};
use crate::solver::SolveError;
use nalgebra::DVector;

/// The model's linear algebra for the Rosenbrock stages.
pub trait StructuredJacobian {
    /// Build and factorise `W = I − hd·∂f/∂y` at `(t, y)` (`f0 = f(t, y)`); false if singular.
    fn factor(&mut self, t: f64, y: &DVector<f64>, f0: &DVector<f64>, hd: f64) -> bool;
    /// `x ← W⁻¹ x` with the last factorisation.
    fn solve(&mut self, x: &mut DVector<f64>);
    /// True if f does not depend on t explicitly (then ∂f/∂t = 0 and is not differenced).
    fn autonomous(&self) -> bool {
        false
    }
    /// Right-hand-side evaluations spent inside `factor` (for the statistics).
    fn rhs_evaluations(&self) -> u64 {
        0
    }
}

impl Rosenbrock23Dyn {
    /// As [`Rosenbrock23Dyn::integrate`], with `W` built and solved by `jac`.
    pub fn integrate_structured<F, J>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut DVector<f64>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &DVector<f64>, &mut DVector<f64>),
        J: StructuredJacobian,
    {
        let n = self.dim();
        assert_eq!(y.len(), n, "state dimension does not match the integrator");
        let mut t = t0;
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(());
        }
        let mut h = if self.h_next > 0.0 { self.h_next } else { (span * 0.1).min(self.h_max).max(1e-6 * span) };
        h = h.min(self.h_max);
        let Rosenbrock23Dyn { rel, abs, ws, h_next, h_min, h_max, max_steps, n_steps, n_rejected, n_rhs, .. } = self;
        let rel = *rel;
        let (h_min, h_max, max_steps) = (*h_min, *h_max, *max_steps);
        let autonomous = jac.autonomous();
        f(t, y, &mut ws.f0);
        *n_rhs += 1;
        if !ws.f0.iter().all(|x| x.is_finite()) {
            return Err((SolveError::NonFinite { time: t }, t));
        }
        let mut steps = 0usize;
        while t < t1 {
            let remaining = t1 - t;
            let (h_try, clipped) = if h >= remaining * (1.0 - 1e-12) {
                (remaining, true)
            } else if h > 0.5 * remaining {
                (0.5 * remaining, true)
            } else {
                (h, false)
            };
            steps += 1;
            if steps > max_steps {
                return Err((SolveError::TooManySteps { time: t, steps: max_steps }, t));
            }
            if autonomous {
                ws.ft.fill(0.0);
            } else {
                let dt = 1e-7 * t.abs().max(h_try).max(1e-9);
                f(t + dt, y, &mut ws.ft);
                for i in 0..n {
                    ws.ft[i] = (ws.ft[i] - ws.f0[i]) / dt;
                }
                *n_rhs += 1;
            }
            let hd = h_try * D;
            let before = jac.rhs_evaluations();
            let ok = jac.factor(t, y, &ws.f0, hd);
            *n_rhs += jac.rhs_evaluations() - before;
            let errn = if ok {
                for i in 0..n {
                    ws.k1[i] = ws.f0[i] + ws.ft[i] * hd;
                }
                jac.solve(&mut ws.k1);
                for i in 0..n {
                    ws.ytmp[i] = y[i] + ws.k1[i] * (0.5 * h_try);
                }
                f(t + 0.5 * h_try, &ws.ytmp, &mut ws.f1);
                for i in 0..n {
                    ws.k2[i] = ws.f1[i] - ws.k1[i];
                }
                jac.solve(&mut ws.k2);
                for i in 0..n {
                    ws.k2[i] += ws.k1[i];
                    ws.ynew[i] = y[i] + ws.k2[i] * h_try;
                }
                f(t + h_try, &ws.ynew, &mut ws.f2);
                for i in 0..n {
                    ws.k3[i] = ws.f2[i] - (ws.k2[i] - ws.f1[i]) * E32 - (ws.k1[i] - ws.f0[i]) * 2.0 + ws.ft[i] * hd;
                }
                jac.solve(&mut ws.k3);
                *n_rhs += 2;
                let mut s = 0.0;
                let mut finite = true;
                for i in 0..n {
                    let e = (ws.k1[i] - ws.k2[i] * 2.0 + ws.k3[i]) * (h_try / 6.0);
                    let sc = abs[i] + rel * y[i].abs().max(ws.ynew[i].abs());
                    s += (e / sc) * (e / sc);
                    finite &= ws.ynew[i].is_finite() && ws.f2[i].is_finite();
                }
                let e = (s / n as f64).sqrt();
                if finite && e.is_finite() {
                    e
                } else {
                    f64::INFINITY
                }
            } else {
                f64::INFINITY
            };
            if errn <= 1.0 {
                t = if clipped && h_try == remaining { t1 } else { t + h_try };
                y.copy_from(&ws.ynew);
                std::mem::swap(&mut ws.f0, &mut ws.f2);
                *n_steps += 1;
                let fac: f64 = if errn > 0.0 { (0.8 * errn.powf(-1.0 / 3.0)).clamp(0.2, 5.0) } else { 5.0 };
                let h_prop = (h_try * fac).min(h_max);
                h = if clipped { h.max(h_prop) } else { h_prop };
            } else {
                *n_rejected += 1;
                let fac: f64 = if errn.is_finite() { (0.8_f64 * errn.powf(-1.0 / 3.0)).clamp(0.1, 0.5) } else { 0.1 };
                h = h_try * fac;
                if h < h_min {
                    return Err((SolveError::StepTooSmall { time: t, step: h }, t));
                }
            }
        }
        *h_next = h;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// Dense exact Jacobian of a linear system, as a structured solver: same steps as the
    /// difference-Jacobian path.
    struct Dense {
        a: DMatrix<f64>,
        lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    }
    impl StructuredJacobian for Dense {
        fn factor(&mut self, _t: f64, _y: &DVector<f64>, _f0: &DVector<f64>, hd: f64) -> bool {
            let n = self.a.nrows();
            self.lu = Some((DMatrix::identity(n, n) - &self.a * hd).lu());
            true
        }
        fn solve(&mut self, x: &mut DVector<f64>) {
            let s = self.lu.as_ref().unwrap().solve(x).unwrap();
            x.copy_from(&s);
        }
        fn autonomous(&self) -> bool {
            true
        }
    }

    #[test]
    fn structured_path_matches_the_difference_jacobian_path() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -1e4, -0.5, 2e3, 0.0, 0.0, -50.0]);
        let y0 = DVector::from_vec(vec![0.1, 0.0, 1.0]);
        let mut f = |_t: f64, y: &DVector<f64>, o: &mut DVector<f64>| o.copy_from(&(&a * y));
        let mut s1 = Rosenbrock23Dyn::new(1e-6, &[1.0; 3], 1.0);
        let mut s2 = Rosenbrock23Dyn::new(1e-6, &[1.0; 3], 1.0);
        let (mut y1, mut y2) = (y0.clone(), y0.clone());
        s1.integrate(&mut f, 0.0, 1.0, &mut y1).unwrap();
        let mut j = Dense { a: a.clone(), lu: None };
        s2.integrate_structured(&mut f, &mut j, 0.0, 1.0, &mut y2).unwrap();
        assert!((&y1 - &y2).amax() < 1e-8, "{} vs {}", y1, y2);
        assert!(s1.n_steps.abs_diff(s2.n_steps) <= 2, "{} vs {} steps", s1.n_steps, s2.n_steps);
        assert!(s2.n_rhs < s1.n_rhs / 2, "no difference Jacobian: {} vs {}", s2.n_rhs, s1.n_rhs);
    }
}
