//! Dynamic-size variant of [`super::Rosenbrock23`]: the same L-stable Rosenbrock 2(3) pair of
//! Shampine and Reichelt (MATLAB's `ode23s`), for state vectors whose length is only known at
//! run time (a flexible boom with a parameter-chosen number of beam elements).
//!
//! All work vectors, the Jacobian, the iteration matrix and its LU factors are allocated once
//! in [`Rosenbrock23Dyn::new`]; a step allocates nothing. The right-hand side writes into a
//! caller-provided vector (`f(t, y, dy)`). As in the fixed-size version, the whole integrator
//! state is the state vector plus `h_next`, so a saved and restored FMU continues bit for bit.
//!
//! Band structure: the mechanics right-hand side of this crate multiplies by the (dense)
//! inverse of the boom mass matrix, so its Jacobian is dense and a band LU would not help;
//! the LU here is a plain dense one with partial pivoting (n ≤ ~100 in practice).

use super::SolveError;
use nalgebra::{DMatrix, DVector};

const D: f64 = 0.292_893_218_813_452_5; // 1 / (2 + sqrt 2)
const E32: f64 = 7.414_213_562_373_095; // 6 + sqrt 2

/// Rosenbrock 2(3) with run-time state dimension and a preallocated workspace.
#[derive(Clone, Debug)]
pub struct Rosenbrock23Dyn {
    pub rel: f64,
    /// Absolute tolerance per component.
    pub abs: DVector<f64>,
    /// Step size proposed for the next step (part of the saved FMU state).
    pub h_next: f64,
    pub h_min: f64,
    pub h_max: f64,
    pub max_steps: usize,
    pub n_steps: u64,
    pub n_rejected: u64,
    pub n_rhs: u64,
    ws: Workspace,
}

#[derive(Clone, Debug)]
struct Workspace {
    jac: DMatrix<f64>,
    lu: DMatrix<f64>,
    piv: Vec<usize>,
    f0: DVector<f64>,
    f1: DVector<f64>,
    f2: DVector<f64>,
    ft: DVector<f64>,
    fp: DVector<f64>,
    yp: DVector<f64>,
    k1: DVector<f64>,
    k2: DVector<f64>,
    k3: DVector<f64>,
    ynew: DVector<f64>,
    rhs: DVector<f64>,
}

impl Rosenbrock23Dyn {
    /// `abs = rel * nominal` per component.
    pub fn new(rel: f64, nominal: &[f64], h_max: f64) -> Self {
        let n = nominal.len();
        let z = || DVector::<f64>::zeros(n);
        Rosenbrock23Dyn {
            rel,
            abs: DVector::from_iterator(n, nominal.iter().map(|x| x * rel)),
            h_next: 0.0,
            h_min: 1e-12,
            h_max,
            max_steps: 200_000,
            n_steps: 0,
            n_rejected: 0,
            n_rhs: 0,
            ws: Workspace {
                jac: DMatrix::zeros(n, n),
                lu: DMatrix::zeros(n, n),
                piv: vec![0; n],
                f0: z(),
                f1: z(),
                f2: z(),
                ft: z(),
                fp: z(),
                yp: z(),
                k1: z(),
                k2: z(),
                k3: z(),
                ynew: z(),
                rhs: z(),
            },
        }
    }

    pub fn dim(&self) -> usize {
        self.abs.len()
    }

    /// Integrate `y' = f(t, y)` from `t0` to `t1`; `f(t, y, dy)` writes the derivative into
    /// `dy`. On error, `y` holds the state at the returned last successful time.
    pub fn integrate<F>(&mut self, f: &mut F, t0: f64, t1: f64, y: &mut DVector<f64>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &DVector<f64>, &mut DVector<f64>),
    {
        let n = self.dim();
        assert_eq!(y.len(), n, "state dimension");
        let mut t = t0;
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(());
        }
        let mut h = if self.h_next > 0.0 { self.h_next } else { (span * 0.1).min(self.h_max).max(1e-6 * span) };
        h = h.min(self.h_max);
        let ws = &mut self.ws;
        f(t, y, &mut ws.f0);
        self.n_rhs += 1;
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
            if steps > self.max_steps {
                return Err((SolveError::TooManySteps { time: t, steps: self.max_steps }, t));
            }
            // Jacobian by forward differences, and df/dt.
            for j in 0..n {
                let dy = 1e-7 * y[j].abs().max(self.abs[j] / self.rel.max(1e-14) * 1e-2).max(1e-10);
                ws.yp.copy_from(y);
                ws.yp[j] += dy;
                f(t, &ws.yp, &mut ws.fp);
                for i in 0..n {
                    ws.jac[(i, j)] = (ws.fp[i] - ws.f0[i]) / dy;
                }
            }
            let dt = 1e-7 * t.abs().max(h_try).max(1e-9);
            f(t + dt, y, &mut ws.fp);
            for i in 0..n {
                ws.ft[i] = (ws.fp[i] - ws.f0[i]) / dt;
            }
            self.n_rhs += n as u64 + 1;

            // W = I − h·d·J, factorised in place.
            for j in 0..n {
                for i in 0..n {
                    ws.lu[(i, j)] = if i == j { 1.0 } else { 0.0 } - h_try * D * ws.jac[(i, j)];
                }
            }
            let ok = lu_factor(&mut ws.lu, &mut ws.piv);
            let mut errn = f64::INFINITY;
            if ok {
                // k1 = W \ (f0 + h d ft)
                for i in 0..n {
                    ws.rhs[i] = ws.f0[i] + ws.ft[i] * (h_try * D);
                }
                lu_solve(&ws.lu, &ws.piv, &ws.rhs, &mut ws.k1);
                // f1 = f(t + h/2, y + h/2 k1); k2 = W \ (f1 − k1) + k1
                for i in 0..n {
                    ws.yp[i] = y[i] + ws.k1[i] * (0.5 * h_try);
                }
                f(t + 0.5 * h_try, &ws.yp, &mut ws.f1);
                for i in 0..n {
                    ws.rhs[i] = ws.f1[i] - ws.k1[i];
                }
                lu_solve(&ws.lu, &ws.piv, &ws.rhs, &mut ws.k2);
                for i in 0..n {
                    ws.k2[i] += ws.k1[i];
                    ws.ynew[i] = y[i] + ws.k2[i] * h_try;
                }
                f(t + h_try, &ws.ynew, &mut ws.f2);
                // k3 = W \ (f2 − e32 (k2 − f1) − 2 (k1 − f0) + h d ft)
                for i in 0..n {
                    ws.rhs[i] = ws.f2[i] - (ws.k2[i] - ws.f1[i]) * E32 - (ws.k1[i] - ws.f0[i]) * 2.0 + ws.ft[i] * (h_try * D);
                }
                lu_solve(&ws.lu, &ws.piv, &ws.rhs, &mut ws.k3);
                self.n_rhs += 2;
                // error = h/6 (k1 − 2 k2 + k3), weighted RMS norm
                let mut s = 0.0;
                let mut finite = true;
                for i in 0..n {
                    let e = (ws.k1[i] - 2.0 * ws.k2[i] + ws.k3[i]) * (h_try / 6.0);
                    let sc = self.abs[i] + self.rel * y[i].abs().max(ws.ynew[i].abs());
                    s += (e / sc) * (e / sc);
                    finite &= ws.ynew[i].is_finite() && ws.f2[i].is_finite();
                }
                let e = (s / n as f64).sqrt();
                if finite && e.is_finite() {
                    errn = e;
                }
            }
            if errn <= 1.0 {
                t = if clipped && h_try == remaining { t1 } else { t + h_try };
                y.copy_from(&ws.ynew);
                std::mem::swap(&mut ws.f0, &mut ws.f2);
                self.n_steps += 1;
                let fac: f64 = if errn > 0.0 { (0.8 * errn.powf(-1.0 / 3.0)).clamp(0.2, 5.0) } else { 5.0 };
                let h_prop = (h_try * fac).min(self.h_max);
                h = if clipped { h.max(h_prop) } else { h_prop };
            } else {
                self.n_rejected += 1;
                let fac: f64 = if errn.is_finite() { (0.8_f64 * errn.powf(-1.0 / 3.0)).clamp(0.1, 0.5) } else { 0.1 };
                h = h_try * fac;
                if h < self.h_min {
                    return Err((SolveError::StepTooSmall { time: t, step: h }, t));
                }
            }
        }
        self.h_next = h;
        Ok(())
    }
}

/// In-place LU with partial pivoting; `false` if singular.
fn lu_factor(a: &mut DMatrix<f64>, piv: &mut [usize]) -> bool {
    let n = a.nrows();
    for k in 0..n {
        let mut p = k;
        let mut best = a[(k, k)].abs();
        for i in k + 1..n {
            if a[(i, k)].abs() > best {
                best = a[(i, k)].abs();
                p = i;
            }
        }
        piv[k] = p;
        if !(best > 0.0) || !best.is_finite() {
            return false;
        }
        if p != k {
            a.swap_rows(k, p);
        }
        let d = a[(k, k)];
        for i in k + 1..n {
            a[(i, k)] /= d;
        }
        for j in k + 1..n {
            let akj = a[(k, j)];
            if akj != 0.0 {
                for i in k + 1..n {
                    let l = a[(i, k)];
                    a[(i, j)] -= l * akj;
                }
            }
        }
    }
    true
}

fn lu_solve(lu: &DMatrix<f64>, piv: &[usize], b: &DVector<f64>, x: &mut DVector<f64>) {
    let n = lu.nrows();
    x.copy_from(b);
    for k in 0..n {
        x.swap_rows(k, piv[k]);
    }
    for j in 0..n {
        let xj = x[j];
        if xj != 0.0 {
            for i in j + 1..n {
                x[i] -= lu[(i, j)] * xj;
            }
        }
    }
    for j in (0..n).rev() {
        x[j] /= lu[(j, j)];
        let xj = x[j];
        if xj != 0.0 {
            for i in 0..j {
                x[i] -= lu[(i, j)] * xj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{Rosenbrock23, Tolerances};
    use nalgebra::SVector;

    #[test]
    fn lu_solves_a_pivoting_system() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0]);
        let x = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let b = &a * &x;
        let mut lu = a.clone();
        let mut piv = vec![0; 3];
        assert!(lu_factor(&mut lu, &mut piv));
        let mut y = DVector::zeros(3);
        lu_solve(&lu, &piv, &b, &mut y);
        assert!((y - x).norm() < 1e-12);
    }

    #[test]
    fn agrees_with_the_fixed_size_integrator() {
        // Same algorithm (LU loop order differs, so agreement to rounding, not bits): damped oscillator plus a stiff component.
        let rhs = |y: &[f64]| [y[1], -y[0] - 0.1 * y[1], -2000.0 * (y[2] - y[0])];
        let mut s = Rosenbrock23::<3>::new(Tolerances::from_nominal(1e-6, [1.0, 1.0, 1.0]), 0.5);
        let mut ys = SVector::<f64, 3>::new(1.0, 0.0, 0.0);
        let mut fs = |_t: f64, y: &SVector<f64, 3>| SVector::<f64, 3>::from(rhs(y.as_slice()));
        let mut d = Rosenbrock23Dyn::new(1e-6, &[1.0, 1.0, 1.0], 0.5);
        let mut yd = DVector::from_vec(vec![1.0, 0.0, 0.0]);
        let mut fd = |_t: f64, y: &DVector<f64>, dy: &mut DVector<f64>| dy.copy_from_slice(&rhs(y.as_slice()));
        for k in 0..20 {
            let (a, b) = (k as f64 * 0.25, (k + 1) as f64 * 0.25);
            s.integrate(&mut fs, a, b, &mut ys).unwrap();
            d.integrate(&mut fd, a, b, &mut yd).unwrap();
        }
        for i in 0..3 {
            assert!((ys[i] - yd[i]).abs() < 1e-12, "{} vs {}", ys[i], yd[i]);
        }
        assert!(d.n_steps < 2000);
    }

    #[test]
    fn stiff_decay_and_convergence_with_tolerance() {
        let mut errs = vec![];
        for rel in [1e-4, 1e-6, 1e-8] {
            let mut s = Rosenbrock23Dyn::new(rel, &[1.0, 1.0], 1.0);
            let mut y = DVector::from_vec(vec![1.0, 0.0]);
            let mut f = |_t: f64, y: &DVector<f64>, dy: &mut DVector<f64>| {
                dy[0] = y[1];
                dy[1] = -y[0];
            };
            s.integrate(&mut f, 0.0, 10.0, &mut y).unwrap();
            errs.push((y[0] - 10f64.cos()).abs());
        }
        assert!(errs[1] < errs[0] && errs[2] < errs[1], "{:?}", errs);
        // global error of an order-2 method over 1.6 periods: about 1e-5 at rel = 1e-8
        assert!(errs[2] < 2e-5, "{:?}", errs);
    }
}
