use nalgebra::{SMatrix, SVector};

/// Error tolerances: component `i` is accepted when `|err_i| <= abs[i] + rel * |y_i|`.
#[derive(Clone, Copy, Debug)]
pub struct Tolerances<const N: usize> {
    pub rel: f64,
    pub abs: SVector<f64, N>,
}

impl<const N: usize> Tolerances<N> {
    /// `abs = rel * nominal` per component (nominal = typical magnitude, e.g. 1e6 Pa).
    pub fn from_nominal(rel: f64, nominal: [f64; N]) -> Self {
        Tolerances { rel, abs: SVector::from(nominal) * rel }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// The step size fell below the limit without meeting the tolerance.
    StepTooSmall { time: f64, step: f64 },
    /// The right-hand side produced NaN or inf.
    NonFinite { time: f64 },
    /// Too many internal steps in one call.
    TooManySteps { time: f64, steps: usize },
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::StepTooSmall { time, step } => write!(f, "integrator step size fell to {:e} s at t = {} s without meeting the tolerance", step, time),
            SolveError::NonFinite { time } => write!(f, "equations produced a non-finite value at t = {} s", time),
            SolveError::TooManySteps { time, steps } => write!(f, "integrator needed more than {} steps in one communication step (stopped at t = {} s)", steps, time),
        }
    }
}

/// Rosenbrock 2(3) integrator (Shampine & Reichelt 1997, "The MATLAB ODE suite", ode23s).
#[derive(Clone, Debug)]
pub struct Rosenbrock23<const N: usize> {
    pub tol: Tolerances<N>,
    /// Step size proposed for the next step (carried across communication steps; part of the
    /// saved FMU state).
    pub h_next: f64,
    pub h_min: f64,
    pub h_max: f64,
    pub max_steps: usize,
    /// Statistics (not part of the state).
    pub n_steps: u64,
    pub n_rejected: u64,
    pub n_rhs: u64,
    /// Steps with a caller-supplied Jacobian (statistics).
    pub n_jac_analytic: u64,
}

const D: f64 = 0.292_893_218_813_452_5; // 1 / (2 + sqrt 2)
const E32: f64 = 7.414_213_562_373_095; // 6 + sqrt 2

impl<const N: usize> Rosenbrock23<N> {
    pub fn new(tol: Tolerances<N>, h_max: f64) -> Self {
        Rosenbrock23 { tol, h_next: 0.0, h_min: 1e-12, h_max, max_steps: 200_000, n_steps: 0, n_rejected: 0, n_rhs: 0, n_jac_analytic: 0 }
    }

    fn err_norm(&self, err: &SVector<f64, N>, y0: &SVector<f64, N>, y1: &SVector<f64, N>) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.tol.abs[i] + self.tol.rel * y0[i].abs().max(y1[i].abs());
            let e = err[i] / sc;
            s += e * e;
        }
        (s / N as f64).sqrt()
    }

    /// Integrate `y' = f(t, y)` from `t0` to `t1`. On error, `y` holds the state at the
    /// returned last successful time. The Jacobian is formed by forward differences
    /// (N + 1 extra evaluations of `f` per step, one of them for ∂f/∂t).
    pub fn integrate<F>(&mut self, f: &mut F, t0: f64, t1: f64, y: &mut SVector<f64, N>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let tol = self.tol;
        let mut jac = |f: &mut F, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>, h: f64| {
            let mut j = SMatrix::<f64, N, N>::zeros();
            for c in 0..N {
                let dy = 1e-7 * y[c].abs().max(tol.abs[c] / tol.rel.max(1e-14) * 1e-2).max(1e-10);
                let mut yp = *y;
                yp[c] += dy;
                let fp = f(t, &yp);
                let col = (fp - f0) / dy;
                j.set_column(c, &col);
            }
            (j, Self::time_derivative_fd(f, t, y, f0, h), N as u64 + 1)
        };
        self.integrate_core(f, &mut jac, t0, t1, y)
    }

    /// [`integrate`](Self::integrate) with the Jacobian from the caller:
    /// `jac(t, y, f(t, y), h)` returns `(∂f/∂y, ∂f/∂t)` at `(t, y)` (`h` is the step about to
    /// be taken; [`time_derivative_fd`](Self::time_derivative_fd) gives ∂f/∂t by the same
    /// forward difference as `integrate`). A Jacobian is evaluated once per step, like the
    /// finite-difference one: the solver keeps no Jacobian between steps, so its state
    /// remains the state vector and `h_next`.
    pub fn integrate_with_jacobian<F, J>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>),
    {
        let mut j = |f: &mut F, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>, h: f64| {
            let (a, b) = jac(f, t, y, f0, h);
            (a, b, 0)
        };
        self.integrate_core_counted(f, &mut j, t0, t1, y, true)
    }

    /// ∂f/∂t at `(t, y)` by a forward difference (one evaluation of `f`), `f0 = f(t, y)`.
    pub fn time_derivative_fd<F>(f: &mut F, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>, h: f64) -> SVector<f64, N>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let dt = 1e-7 * t.abs().max(h).max(1e-9);
        (f(t + dt, y) - f0) / dt
    }

    fn integrate_core<F, J>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>, u64),
    {
        self.integrate_core_counted(f, jac, t0, t1, y, false)
    }

    fn integrate_core_counted<F, J>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>, analytic: bool) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>, u64),
    {
        let mut t = t0;
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(());
        }
        let mut h = if self.h_next > 0.0 { self.h_next } else { (span * 0.1).min(self.h_max).max(1e-6 * span) };
        h = h.min(self.h_max);
        let mut f0 = f(t, y);
        self.n_rhs += 1;
        if !f0.iter().all(|x| x.is_finite()) {
            return Err((SolveError::NonFinite { time: t }, t));
        }
        let mut steps = 0usize;
        while t < t1 {
            let remaining = t1 - t;
            // Land exactly on t1; avoid a sliver step at the end.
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
            // Jacobian and df/dt (forward differences, or the caller's).
            let (jac, ft, n_f) = jac(f, t, y, &f0, h_try);
            self.n_rhs += n_f;
            if analytic {
                self.n_jac_analytic += 1;
            }

            let w = SMatrix::<f64, N, N>::identity() - jac * (h_try * D);
            let lu = Lu::new(w);
            let ok = (|| {
                let k1 = lu.solve(&(f0 + ft * (h_try * D)))?;
                let f1 = f(t + 0.5 * h_try, &(*y + k1 * (0.5 * h_try)));
                let k2 = lu.solve(&(f1 - k1))? + k1;
                let ynew = *y + k2 * h_try;
                let f2 = f(t + h_try, &ynew);
                let k3 = lu.solve(&(f2 - (k2 - f1) * E32 - (k1 - f0) * 2.0 + ft * (h_try * D)))?;
                let err = (k1 - k2 * 2.0 + k3) * (h_try / 6.0);
                Some((ynew, f2, err))
            })();
            self.n_rhs += 2;
            let (ynew, f2, errn) = match ok {
                Some((ynew, f2, err)) => {
                    let e = self.err_norm(&err, y, &ynew);
                    let finite = ynew.iter().all(|x| x.is_finite()) && f2.iter().all(|x| x.is_finite());
                    (ynew, f2, if finite && e.is_finite() { e } else { f64::INFINITY })
                }
                None => (*y, f0, f64::INFINITY),
            };
            if errn <= 1.0 {
                t = if clipped && h_try == remaining { t1 } else { t + h_try };
                *y = ynew;
                f0 = f2;
                self.n_steps += 1;
                let fac: f64 = if errn > 0.0 { (0.8 * errn.powf(-1.0 / 3.0)).clamp(0.2, 5.0) } else { 5.0 };
                let h_prop = (h_try * fac).min(self.h_max);
                // A step shortened to hit t1 says nothing about the next: keep the larger.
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

/// Dense LU with partial pivoting on a fixed-size matrix (stack only, no allocation).
/// nalgebra's own `lu()` needs type-level dimension bounds that a `const N` generic cannot
/// name, so the few lines are written here.
struct Lu<const N: usize> {
    a: SMatrix<f64, N, N>,
    piv: [usize; N],
    singular: bool,
}

impl<const N: usize> Lu<N> {
    fn new(mut a: SMatrix<f64, N, N>) -> Self {
        let mut piv = [0usize; N];
        let mut singular = false;
        for k in 0..N {
            let mut p = k;
            let mut best = a[(k, k)].abs();
            for i in k + 1..N {
                if a[(i, k)].abs() > best {
                    best = a[(i, k)].abs();
                    p = i;
                }
            }
            piv[k] = p;
            if !(best > 0.0) || !best.is_finite() {
                singular = true;
                break;
            }
            if p != k {
                a.swap_rows(k, p);
            }
            let d = a[(k, k)];
            for i in k + 1..N {
                let l = a[(i, k)] / d;
                a[(i, k)] = l;
                // structurally sparse Jacobians (block-coupled components): a zero multiplier
                // leaves the row unchanged, so skipping it gives the same factors
                if l == 0.0 {
                    continue;
                }
                for j in k + 1..N {
                    a[(i, j)] -= l * a[(k, j)];
                }
            }
        }
        Lu { a, piv, singular }
    }

    fn solve(&self, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        if self.singular {
            return None;
        }
        let mut x = *b;
        for k in 0..N {
            x.swap_rows(k, self.piv[k]);
        }
        for i in 0..N {
            let mut s = x[i];
            for j in 0..i {
                s -= self.a[(i, j)] * x[j];
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in i + 1..N {
                s -= self.a[(i, j)] * x[j];
            }
            x[i] = s / self.a[(i, i)];
        }
        Some(x)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn lu_solves_a_pivoting_system() {
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let b = a * x;
        let y = Lu::new(a).solve(&b).unwrap();
        assert!((y - x).norm() < 1e-12);
    }

    use super::*;

    #[test]
    fn stiff_linear_decay_is_stable_and_accurate() {
        // y' = -1e6 (y - cos t): stiff (an explicit method would need h < 2e-6, i.e. 1e6 steps),
        // smooth solution close to cos t.
        let lam = 1e6;
        let mut s = Rosenbrock23::<1>::new(Tolerances::from_nominal(1e-6, [1.0]), 1.0);
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut f = |t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(-lam * (y[0] - t.cos()));
        s.integrate(&mut f, 0.0, 2.0, &mut y).unwrap();
        // exact: y = (lam^2 cos t + lam sin t)/(lam^2+1) + C e^{-lam t}
        let exact = (lam * lam * 2f64.cos() + lam * 2f64.sin()) / (lam * lam + 1.0);
        assert!((y[0] - exact).abs() < 1e-5, "{} vs {}", y[0], exact);
        assert!(s.n_steps < 2000, "too many steps for a stiff problem: {}", s.n_steps);
    }

    #[test]
    fn harmonic_oscillator_converges_with_tolerance() {
        let mut errs = vec![];
        for rel in [1e-4, 1e-6, 1e-8] {
            let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(rel, [1.0, 1.0]), 1.0);
            let mut y = SVector::<f64, 2>::new(1.0, 0.0);
            let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
            s.integrate(&mut f, 0.0, 10.0, &mut y).unwrap();
            errs.push((y[0] - 10f64.cos()).abs());
        }
        assert!(errs[1] < errs[0] && errs[2] < errs[1], "{:?}", errs);
        assert!(errs[2] < 2e-5, "{:?}", errs);
    }

    #[test]
    fn split_integration_is_deterministic() {
        // Same result whether integrated in one call or in many (the step size carries over).
        let run = |n: usize| {
            let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(1e-6, [1.0, 1.0]), 1.0);
            let mut y = SVector::<f64, 2>::new(1.0, 0.0);
            let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0] - 0.1 * y[1]);
            for k in 0..n {
                s.integrate(&mut f, k as f64 * 5.0 / n as f64, (k + 1) as f64 * 5.0 / n as f64, &mut y).unwrap();
            }
            y
        };
        let a = run(50);
        let b = run(50);
        assert_eq!(a, b);
        assert!((run(1)[0] - a[0]).abs() < 1e-4);
    }
}
