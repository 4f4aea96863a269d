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
        self.integrate_core_counted(f, &mut j, t0, t1, y, true, &mut |_: &DenseStep<N>| false).map(|_| ())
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
        self.integrate_core_counted(f, jac, t0, t1, y, false, &mut |_: &DenseStep<N>| false).map(|_| ())
    }

    /// The one step loop. After every accepted step `on_step` gets the step with its continuous
    /// extension; `true` stops the integration after that step (returned as `Ok(Some(step))`).
    #[allow(clippy::too_many_arguments)]
    fn integrate_core_counted<F, J, C>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>, analytic: bool, on_step: &mut C) -> Result<Option<DenseStep<N>>, (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>, u64),
        C: FnMut(&DenseStep<N>) -> bool,
    {
        let mut t = t0;
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(None);
        }
        let mut h = control::first_step(self.h_next, span, self.h_max);
        let mut f0 = f(t, y);
        self.n_rhs += 1;
        if !f0.iter().all(|x| x.is_finite()) {
            return Err((SolveError::NonFinite { time: t }, t));
        }
        let mut steps = 0usize;
        while t < t1 {
            let remaining = t1 - t;
            let (h_try, clipped) = control::step_to_try(h, remaining);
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
                Some((ynew, f2, err, k1, k2))
            })();
            self.n_rhs += 2;
            let (ynew, f2, errn, k1, k2) = match ok {
                Some((ynew, f2, err, k1, k2)) => {
                    let e = self.err_norm(&err, y, &ynew);
                    let finite = ynew.iter().all(|x| x.is_finite()) && f2.iter().all(|x| x.is_finite());
                    (ynew, f2, if finite && e.is_finite() { e } else { f64::INFINITY }, k1, k2)
                }
                None => (*y, f0, f64::INFINITY, f0, f0),
            };
            if errn <= 1.0 {
                let t_new = if clipped && h_try == remaining { t1 } else { t + h_try };
                let step = DenseStep { t0: t, t1: t_new, y0: *y, y1: ynew, k1, k2 };
                t = t_new;
                // A state decaying to zero (a chamber drained to tank) would pass through the
                // subnormal numbers, where every operation costs ~100× more: below 2.2e-308 it
                // is zero.
                *y = ynew.map(|x| if x.is_subnormal() { 0.0 } else { x });
                f0 = f2;
                self.n_steps += 1;
                h = control::after_accept(h, h_try, errn, clipped, self.h_max);
                if on_step(&step) {
                    self.h_next = h;
                    return Ok(Some(step));
                }
            } else {
                self.n_rejected += 1;
                h = control::after_reject(h_try, errn);
                if h < self.h_min {
                    return Err((SolveError::StepTooSmall { time: t, step: h }, t));
                }
            }
        }
        self.h_next = h;
        Ok(None)
    }
}

/// Step-size control shared by [`Rosenbrock23`] and `Rosenbrock23Dyn` (one definition, so both
/// take the same steps).
pub(super) mod control {
    use crate::portable_math::PortableMath;
    /// First step of a call: the saved proposal, else a tenth of the span; at most `h_max`.
    #[inline]
    pub fn first_step(h_next: f64, span: f64, h_max: f64) -> f64 {
        let h = if h_next > 0.0 { h_next } else { (span * 0.1).min(h_max).max(1e-6 * span) };
        h.min(h_max)
    }

    /// Step to try and whether it was shortened: land exactly on t1, avoid a sliver step.
    #[inline]
    pub fn step_to_try(h: f64, remaining: f64) -> (f64, bool) {
        if h >= remaining * (1.0 - 1e-12) {
            (remaining, true)
        } else if h > 0.5 * remaining {
            (0.5 * remaining, true)
        } else {
            (h, false)
        }
    }

    /// Next step after an accepted step with error norm `errn` (≤ 1).
    #[inline]
    pub fn after_accept(h: f64, h_try: f64, errn: f64, clipped: bool, h_max: f64) -> f64 {
        let fac: f64 = if errn > 0.0 { (0.8 * inv_cbrt(errn)).clamp(0.2, 5.0) } else { 5.0 };
        let h_prop = (h_try * fac).min(h_max);
        // A step shortened to hit t1 says nothing about the next: keep the larger.
        if clipped {
            h.max(h_prop)
        } else {
            h_prop
        }
    }

    /// Next step after a rejected step with error norm `errn` (> 1, or infinite).
    #[inline]
    pub fn after_reject(h_try: f64, errn: f64) -> f64 {
        let fac: f64 = if errn.is_finite() { (0.8 * inv_cbrt(errn)).clamp(0.1, 0.5) } else { 0.1 };
        h_try * fac
    }

    /// x^(−1/3) for the step-size factor 0.8·err^(−1/3) (order 2 + 1): an exponent-halving
    /// bit estimate refined by four division-free Newton steps y ← y·(4 − x·y³)/3 (relative
    /// error < 2e-13 for 1e-15 ≤ x ≤ 1e15; outside, the clamped factor does not depend on
    /// it). A tenth of the instructions of the library's pow or cbrt, run every step.
    #[inline]
    pub fn inv_cbrt(x: f64) -> f64 {
        if !(x > 1e-15 && x < 1e15) {
            return if x > 0.0 { x.libm_powf(-1.0 / 3.0) } else { f64::INFINITY };
        }
        let mut y = f64::from_bits(0x5540_0000_0000_0000 - x.to_bits() / 3);
        for _ in 0..4 {
            y *= (4.0 - x * y * y * y) * (1.0 / 3.0);
        }
        y
    }
}

/// One accepted step of [`Rosenbrock23::integrate_dense_with_jacobian`] with its continuous
/// extension: the second-order interpolant of ode23s (Shampine & Reichelt 1997) from the
/// stages k1, k2,
/// `y(t0 + s·h) = y0 + h·( s(1−s)/(1−2d)·k1 + s(s−2d)/(1−2d)·k2 )`, `d = 1/(2+√2)`,
/// which is `y0` at `s = 0` and the step's result `y0 + h·k2` at `s = 1`.
#[derive(Clone, Copy, Debug)]
pub struct DenseStep<const N: usize> {
    pub t0: f64,
    pub t1: f64,
    pub y0: SVector<f64, N>,
    pub y1: SVector<f64, N>,
    k1: SVector<f64, N>,
    k2: SVector<f64, N>,
}

impl<const N: usize> DenseStep<N> {
    /// State at `t` in `[t0, t1]` (the step's ends exactly at `t0`, `t1`).
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        if t >= self.t1 {
            return self.y1;
        }
        if t <= self.t0 {
            return self.y0;
        }
        let h = self.t1 - self.t0;
        let s = (t - self.t0) / h;
        let c = 1.0 / (1.0 - 2.0 * D);
        self.y0 + (self.k1 * (s * (1.0 - s) * c) + self.k2 * (s * (s - 2.0 * D) * c)) * h
    }
}

impl<const N: usize> Rosenbrock23<N> {
    /// [`integrate_with_jacobian`](Self::integrate_with_jacobian) without stopping at output
    /// points: after every accepted step `on_step` receives the step with its continuous
    /// extension ([`DenseStep`]), from which the caller fills its output grid. When `on_step`
    /// returns `true` (e.g. an event lies in the step) integration stops after that step and
    /// `Ok(Some(step))` is returned with `y` at the step's end; otherwise `y` is the state at
    /// `t1` and `Ok(None)` is returned. Same step-size control as `integrate_with_jacobian`
    /// (the same step loop, so the FMUs' results do not depend on this method).
    pub fn integrate_dense_with_jacobian<F, J, C>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>, on_step: &mut C) -> Result<Option<DenseStep<N>>, (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>),
        C: FnMut(&DenseStep<N>) -> bool,
    {
        let mut j = |f: &mut F, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>, h: f64| {
            let (a, b) = jac(f, t, y, f0, h);
            (a, b, 0)
        };
        self.integrate_core_counted(f, &mut j, t0, t1, y, true, on_step)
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
    fn inverse_cube_root_matches_pow() {
        for k in -400..=400 {
            let x = 10f64.powf(k as f64 * 0.04) * 1.37;
            let want = x.powf(-1.0 / 3.0);
            assert!((super::control::inv_cbrt(x) / want - 1.0).abs() < 5e-13, "x = {:e}", x);
        }
        assert_eq!(super::control::inv_cbrt(0.0), f64::INFINITY);
        assert!((super::control::inv_cbrt(1e-300) / 1e100 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_state_decaying_to_zero_skips_the_subnormal_range() {
        // y' = −y from 1e-305 (far below the absolute tolerance), stepped like doSteps of 1 s:
        // the decay passes 2.2e-308 within a few steps; the state never is a subnormal number
        // (where every operation on it costs ~100× more) but becomes and stays 0.
        let mut s = Rosenbrock23::<1>::new(Tolerances::from_nominal(1e-6, [1.0]), 1.0);
        let mut y = SVector::<f64, 1>::new(1e-305);
        let mut f = |_: f64, y: &SVector<f64, 1>| -y;
        for k in 0..60 {
            s.integrate(&mut f, k as f64, k as f64 + 1.0, &mut y).unwrap();
            assert!(!y[0].is_subnormal(), "t = {}: {:e}", k + 1, y[0]);
        }
        assert_eq!(y[0], 0.0);
    }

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

    /// Oscillator y'' = -y with its Jacobian, integrated by the dense method; returns the steps.
    fn oscillator_steps(rel: f64, stop_after: Option<usize>) -> (Vec<DenseStep<2>>, SVector<f64, 2>, Option<DenseStep<2>>) {
        let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(rel, [1.0, 1.0]), 1.0);
        let mut y = SVector::<f64, 2>::new(1.0, 0.0);
        let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
        let mut jac = |_f: &mut _, _t: f64, _y: &SVector<f64, 2>, _f0: &SVector<f64, 2>, _h: f64| (SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0), SVector::<f64, 2>::zeros());
        let mut steps = vec![];
        let mut on_step = |st: &DenseStep<2>| {
            steps.push(*st);
            stop_after.map_or(false, |n| steps.len() >= n)
        };
        let hit = s.integrate_dense_with_jacobian(&mut f, &mut jac, 0.0, 10.0, &mut y, &mut on_step).unwrap();
        (steps, y, hit)
    }

    #[test]
    fn dense_output_is_continuous_and_follows_the_solution_between_steps() {
        let (steps, y, hit) = oscillator_steps(1e-4, None);
        assert!(hit.is_none());
        assert!(steps.len() > 10, "{}", steps.len());
        assert_eq!(steps.last().unwrap().t1, 10.0);
        assert_eq!(steps.last().unwrap().y1, y);
        let (mut worst_dense, mut worst_linear, mut worst_end) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (n, st) in steps.iter().enumerate() {
            // the interpolant passes through both step ends, and steps join up
            assert_eq!(st.eval(st.t0), st.y0);
            assert_eq!(st.eval(st.t1), st.y1);
            if n > 0 {
                assert_eq!(steps[n - 1].t1, st.t0);
                assert_eq!(steps[n - 1].y1, st.y0);
            }
            // Against the exact solution from the step's start (local error) at its end and at
            // interior points: the interpolant's error stays at the level of the step's own
            // error, while straight lines between the ends would be far worse.
            let exact = |t: f64| {
                let (c, s) = ((t - st.t0).cos(), (t - st.t0).sin());
                SVector::<f64, 2>::new(st.y0[0] * c + st.y0[1] * s, -st.y0[0] * s + st.y0[1] * c)
            };
            worst_end = worst_end.max((st.y1 - exact(st.t1)).amax());
            for q in [0.25, 0.5, 0.75] {
                let t = st.t0 + q * (st.t1 - st.t0);
                worst_dense = worst_dense.max((st.eval(t) - exact(t)).amax());
                let lin = st.y0 + (st.y1 - st.y0) * q;
                worst_linear = worst_linear.max((lin - exact(t)).amax());
            }
        }
        assert!(worst_dense < 2.0 * worst_end, "dense {worst_dense:e}, step ends {worst_end:e}");
        assert!(worst_dense < 0.2 * worst_linear, "dense {worst_dense:e}, linear {worst_linear:e}");
    }

    #[test]
    fn dense_integration_stops_after_the_step_the_caller_flags() {
        let (steps, y, hit) = oscillator_steps(1e-6, Some(3));
        assert_eq!(steps.len(), 3);
        let st = hit.expect("stopped");
        assert_eq!(st.t1, steps[2].t1);
        assert!(st.t1 < 10.0);
        assert_eq!(y, st.y1);
    }
}
