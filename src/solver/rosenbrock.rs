//! The Rosenbrock 2(3) integrator (Shampine & Reichelt 1997, "The MATLAB ODE suite", ode23s),
//! written once for fixed-size (`Const<N>`, stack) and run-time-size (`Dyn`, allocated once at
//! construction) state vectors: [`Rosenbrock<D>`] is generic over nalgebra's dimension `D`, and
//! [`Rosenbrock23<N>`](Rosenbrock23) and [`Rosenbrock23Dyn`] are its two instances.
//!
//! One step loop (`Rosenbrock::run`) serves every entry point; they differ only in who builds
//! and solves the iteration matrix `W = I − hd·J` (a [`Linearisation`]): the dense difference
//! Jacobian (optionally only its acceleration rows, with a half-size Schur solve,
//! [`Rosenbrock::with_second_order`]), a caller's dense Jacobian
//! ([`Rosenbrock23::integrate_with_jacobian`]), or a model's own linear algebra
//! ([`StructuredJacobian`], e.g. a bordered-band solve). The whole state is the state vector and
//! `h_next`, so a restored instance continues bit for bit; a step does not allocate.

use super::structured::StructuredJacobian;
use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector, SMatrix, SVector, U1};

/// Error tolerances: component `i` is accepted when `|err_i| <= abs[i] + rel * |y_i|`.
#[derive(Clone, Debug)]
pub struct Tolerances<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    pub rel: f64,
    pub abs: OVector<f64, D>,
}

impl<const N: usize> Copy for Tolerances<Const<N>> {}

impl<const N: usize> Tolerances<Const<N>> {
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

/// Vectors of the Rosenbrock stages (used by the step loop of every path).
#[derive(Clone, Debug)]
struct Stages<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    f0: OVector<f64, D>,
    ft: OVector<f64, D>,
    f1: OVector<f64, D>,
    f2: OVector<f64, D>,
    k1: OVector<f64, D>,
    k2: OVector<f64, D>,
    k3: OVector<f64, D>,
    ytmp: OVector<f64, D>,
    ynew: OVector<f64, D>,
}

/// Work of the dense paths (difference or caller Jacobian, dense LU).
#[derive(Clone, Debug)]
struct DenseWork<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    jac: OMatrix<f64, D, D>,
    /// LU factors of `W` (of its leading `np × np` Schur block when second order).
    lu: OMatrix<f64, D, D>,
    piv: OVector<usize, D>,
    /// Perturbed state and its right-hand side (also the Schur solve's scratch).
    yp: OVector<f64, D>,
    fp: OVector<f64, D>,
}

/// Rosenbrock 2(3) integrator over the state storage `D` (see the module documentation).
#[derive(Clone, Debug)]
pub struct Rosenbrock<D: Storage>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    pub tol: Tolerances<D>,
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
    /// Steps with a caller-supplied dense Jacobian (statistics).
    pub n_jac_analytic: u64,
    /// `Some(np)`: the system is second order, `y = [p, v]` with `ṗ = v` exactly for the first
    /// `np` components (and `2·np = n`). Then only the acceleration rows of the difference
    /// Jacobian are formed and `W` is solved through its half-size Schur complement
    /// `S = I − hd·A_v − (hd)²·A_p` (8× fewer flops for the factorisation).
    second_order: Option<usize>,
    /// The step loop's workspace where the storage keeps it ([`Storage`]).
    keep: D::Keep,
}

/// Fixed-size instance (state on the stack).
pub type Rosenbrock23<const N: usize> = Rosenbrock<Const<N>>;
/// Run-time-size instance (state dimension chosen by a parameter, e.g. the number of beam
/// elements), with its workspace allocated once at construction.
pub type Rosenbrock23Dyn = Rosenbrock<Dyn>;

/// The step loop's workspace: stage vectors and the dense paths' matrices.
#[derive(Clone, Debug)]
pub struct Work<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    st: Stages<D>,
    dense: DenseWork<D>,
}

impl<D: Dim> Work<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    #[inline(always)]
    fn zeros(d: D) -> Self {
        let z = || OVector::<f64, D>::zeros_generic(d, U1);
        Work {
            st: Stages { f0: z(), ft: z(), f1: z(), f2: z(), k1: z(), k2: z(), k3: z(), ytmp: z(), ynew: z() },
            dense: DenseWork { jac: OMatrix::zeros_generic(d, d), lu: OMatrix::zeros_generic(d, d), piv: OVector::from_element_generic(d, U1, 0), yp: z(), fp: z() },
        }
    }
}

/// Where a storage keeps the step loop's [`Work`]: on the stack of each call for a fixed size
/// (the integrator stays a few numbers: three drives copy theirs in every communication step,
/// which with the workspace inside was a copy of 1–2.5 kB each time), inside the integrator for
/// a run-time size (allocated once at construction, so a step allocates nothing).
pub trait Storage: Dim
where
    DefaultAllocator: Allocator<Self> + Allocator<Self, Self>,
{
    type Keep: Clone + std::fmt::Debug;
    fn keep(d: Self) -> Self::Keep;
    fn with_work<R>(keep: &mut Self::Keep, d: Self, f: impl FnOnce(&mut Work<Self>) -> R) -> R;
}

impl<const N: usize> Storage for Const<N> {
    type Keep = ();
    fn keep(_: Self) {}
    #[inline(always)]
    fn with_work<R>(_: &mut (), d: Self, f: impl FnOnce(&mut Work<Self>) -> R) -> R {
        let _ = d;
        // SAFETY: a `Work<Const<N>>` is f64 and usize arrays only (nalgebra's `ArrayStorage`),
        // for which all-zero bytes are valid values (0.0, 0). Zeroed in place: built with
        // `Work::zeros` (or from zero arrays) it was assembled and then copied, 3 % more
        // instructions per step of the five-state crane drive (callgrind, 4676 vs 4530).
        // The compiler holds the first half of that: no field of Work may own memory or have a
        // destructor (a Vec, a Box), whose all-zero bytes would be invalid.
        const { assert!(!std::mem::needs_drop::<Work<Const<N>>>(), "Work<Const<N>> must stay plain arrays of numbers for mem::zeroed") };
        let mut w: Work<Self> = unsafe { std::mem::zeroed() };
        f(&mut w)
    }
}

impl Storage for Dyn {
    type Keep = Work<Dyn>;
    fn keep(d: Self) -> Work<Dyn> {
        Work::zeros(d)
    }
    #[inline(always)]
    fn with_work<R>(keep: &mut Work<Dyn>, _: Self, f: impl FnOnce(&mut Work<Self>) -> R) -> R {
        f(keep)
    }
}

const D: f64 = 0.292_893_218_813_452_5; // 1 / (2 + sqrt 2)
const E32: f64 = 7.414_213_562_373_095; // 6 + sqrt 2

/// The right-hand side as the step loop calls it: `out ← f(t, y)`.
pub(super) trait Rhs<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    fn eval(&mut self, t: f64, y: &OVector<f64, D>, out: &mut OVector<f64, D>);
}

/// `f(t, y, out)` writing into the caller's vector.
struct InPlace<'a, F>(&'a mut F);

impl<Dm: Dim, F: FnMut(f64, &OVector<f64, Dm>, &mut OVector<f64, Dm>)> Rhs<Dm> for InPlace<'_, F>
where
    DefaultAllocator: Allocator<Dm>,
{
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &OVector<f64, Dm>, out: &mut OVector<f64, Dm>) {
        (self.0)(t, y, out)
    }
}

/// `f(t, y)` returning a fixed-size vector by value.
struct ByValue<'a, F>(&'a mut F);

impl<const N: usize, F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>> Rhs<Const<N>> for ByValue<'_, F> {
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &SVector<f64, N>, out: &mut SVector<f64, N>) {
        *out = (self.0)(t, y)
    }
}

/// Who builds and solves `W = I − hd·J` for the step loop.
trait Linearisation<Dm: Dim, R>
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    /// `∂f/∂t` into `ft`, and `W` built and factorised at `(t, y)` (`f0 = f(t, y)`, `h` the
    /// step about to be taken, `hd = h·d`); right-hand sides counted in `n_rhs`. False if
    /// singular (the step is rejected and retried smaller).
    #[allow(clippy::too_many_arguments)]
    fn factor(&mut self, f: &mut R, t: f64, y: &OVector<f64, Dm>, f0: &OVector<f64, Dm>, h: f64, hd: f64, ft: &mut OVector<f64, Dm>, n_rhs: &mut u64, cx: Context<'_, Dm>) -> bool;
    /// `x ← W⁻¹ x` with the last factorisation.
    fn solve(&mut self, x: &mut OVector<f64, Dm>, cx: Context<'_, Dm>);
    /// The caller supplied ∂f/∂y (counted in `n_jac_analytic`).
    const ANALYTIC: bool = false;
}

/// What a linearisation may use of the integrator: its tolerances, second-order structure and
/// dense work.
struct Context<'a, Dm: Dim>
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    tol: &'a Tolerances<Dm>,
    second_order: Option<usize>,
    w: &'a mut DenseWork<Dm>,
}

/// `ft ← ∂f/∂t` at `(t, y)` by a forward difference (one evaluation of `f`), `f0 = f(t, y)`.
#[inline]
fn time_rate_fd<Dm: Dim, R: Rhs<Dm>>(f: &mut R, t: f64, y: &OVector<f64, Dm>, f0: &OVector<f64, Dm>, h: f64, ft: &mut OVector<f64, Dm>)
where
    DefaultAllocator: Allocator<Dm>,
{
    let dt = 1e-7 * t.abs().max(h).max(1e-9);
    f.eval(t + dt, y, ft);
    for (d, f0) in ft.as_mut_slice().iter_mut().zip(f0.as_slice()) {
        *d = (*d - f0) / dt;
    }
}

/// The dense difference Jacobian of `integrate`.
struct DifferenceJacobian {
    hd: f64,
}

impl<Dm: Dim, R: Rhs<Dm>> Linearisation<Dm, R> for DifferenceJacobian
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    fn factor(&mut self, f: &mut R, t: f64, y: &OVector<f64, Dm>, f0: &OVector<f64, Dm>, h: f64, hd: f64, ft: &mut OVector<f64, Dm>, n_rhs: &mut u64, cx: Context<'_, Dm>) -> bool {
        let (w, abs, rel, second_order) = (cx.w, &cx.tol.abs, cx.tol.rel, cx.second_order);
        let n = y.len();
        self.hd = hd;
        // Jacobian by forward differences (only the acceleration rows when second order).
        w.yp.copy_from(y);
        let i0 = second_order.unwrap_or(0);
        for j in 0..n {
            let dy = 1e-7 * y[j].abs().max(abs[j] / rel.max(1e-14) * 1e-2).max(1e-10);
            w.yp[j] = y[j] + dy;
            f.eval(t, &w.yp, &mut w.fp);
            w.yp[j] = y[j];
            for i in i0..n {
                w.jac[(i, j)] = (w.fp[i] - f0[i]) / dy;
            }
        }
        time_rate_fd(f, t, y, f0, h, ft);
        *n_rhs += n as u64 + 1;
        match second_order {
            None => {
                w_from_jacobian(&w.jac, hd, &mut w.lu);
                lu_factor(&mut w.lu, &mut w.piv, n)
            }
            Some(np) => {
                // S = I − hd·A_v − hd²·A_p with A_p = J[np.., ..np], A_v = J[np.., np..]
                for j in 0..np {
                    for i in 0..np {
                        w.lu[(i, j)] = -hd * w.jac[(np + i, np + j)] - hd * hd * w.jac[(np + i, j)];
                    }
                    w.lu[(j, j)] += 1.0;
                }
                lu_factor(&mut w.lu, &mut w.piv, np)
            }
        }
    }

    fn solve(&mut self, x: &mut OVector<f64, Dm>, cx: Context<'_, Dm>) {
        let (w, hd) = (cx.w, self.hd);
        match cx.second_order {
            None => lu_solve(&w.lu, &w.piv, x, 0, x.len()),
            Some(np) => {
                // W [kp; kv] = [bp; bv]: S kv = bv + hd A_p bp, kp = bp + hd kv
                let rhs = &mut w.fp;
                for i in 0..np {
                    let mut s = x[np + i];
                    for j in 0..np {
                        s += hd * w.jac[(np + i, j)] * x[j];
                    }
                    rhs[i] = s;
                }
                for i in 0..np {
                    x[np + i] = rhs[i];
                }
                lu_solve(&w.lu, &w.piv, x, np, np);
                for i in 0..np {
                    x[i] += hd * x[np + i];
                }
            }
        }
    }
}

/// A caller's dense `(∂f/∂y, ∂f/∂t)` (fixed size), factorised by the dense LU.
struct CallerJacobian<'a, J>(&'a mut J);

impl<'f, F, J, const N: usize> Linearisation<Const<N>, ByValue<'f, F>> for CallerJacobian<'_, J>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>),
{
    const ANALYTIC: bool = true;

    fn factor(&mut self, f: &mut ByValue<'f, F>, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>, h: f64, hd: f64, ft: &mut SVector<f64, N>, _n_rhs: &mut u64, cx: Context<'_, Const<N>>) -> bool {
        let (j, dt) = (self.0)(f.0, t, y, f0, h);
        *ft = dt;
        w_from_jacobian(&j, hd, &mut cx.w.lu);
        lu_factor(&mut cx.w.lu, &mut cx.w.piv, N)
    }

    fn solve(&mut self, x: &mut SVector<f64, N>, cx: Context<'_, Const<N>>) {
        lu_solve(&cx.w.lu, &cx.w.piv, x, 0, N)
    }
}

/// A model's [`StructuredJacobian`] as the step loop's linearisation (`∂f/∂t` differenced
/// unless the model says the system is autonomous).
struct Supplied<'a, J>(&'a mut J);

impl<Dm: Dim, R: Rhs<Dm>, J: StructuredJacobian<Dm>> Linearisation<Dm, R> for Supplied<'_, J>
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    fn factor(&mut self, f: &mut R, t: f64, y: &OVector<f64, Dm>, f0: &OVector<f64, Dm>, h: f64, hd: f64, ft: &mut OVector<f64, Dm>, n_rhs: &mut u64, _cx: Context<'_, Dm>) -> bool {
        if self.0.autonomous() {
            ft.fill(0.0);
        } else {
            time_rate_fd(f, t, y, f0, h, ft);
            *n_rhs += 1;
        }
        let before = self.0.rhs_evaluations();
        let ok = self.0.factor(t, y, f0, hd);
        *n_rhs += self.0.rhs_evaluations() - before;
        ok
    }

    fn solve(&mut self, x: &mut OVector<f64, Dm>, _cx: Context<'_, Dm>) {
        self.0.solve(x)
    }
}

/// What the step loop tells the caller after an accepted step: `(t0, t1, y0, y1, k1, k2)`;
/// `true` stops the integration after that step.
trait OnStep<Dm: Dim>
where
    DefaultAllocator: Allocator<Dm>,
{
    #[allow(clippy::too_many_arguments)]
    fn accepted(&mut self, t0: f64, t1: f64, y0: &OVector<f64, Dm>, y1: &OVector<f64, Dm>, k1: &OVector<f64, Dm>, k2: &OVector<f64, Dm>) -> bool;
}

/// No dense output.
struct Quiet;

impl<Dm: Dim> OnStep<Dm> for Quiet
where
    DefaultAllocator: Allocator<Dm>,
{
    #[inline(always)]
    fn accepted(&mut self, _: f64, _: f64, _: &OVector<f64, Dm>, _: &OVector<f64, Dm>, _: &OVector<f64, Dm>, _: &OVector<f64, Dm>) -> bool {
        false
    }
}

impl<Dm: Storage> Rosenbrock<Dm>
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    /// The integrator for tolerances `tol` (the state dimension is that of `tol.abs`).
    pub fn with_tolerances(tol: Tolerances<Dm>, h_max: f64) -> Self {
        let d = tol.abs.shape_generic().0;
        Rosenbrock {
            tol,
            h_next: 0.0,
            h_min: 1e-12,
            h_max,
            max_steps: 200_000,
            n_steps: 0,
            n_rejected: 0,
            n_rhs: 0,
            n_jac_analytic: 0,
            second_order: None,
            keep: Dm::keep(d),
        }
    }

    /// Declare the second-order structure (see the field `second_order`) for the difference
    /// Jacobian path.
    pub fn with_second_order(mut self, np: usize) -> Self {
        assert_eq!(2 * np, self.dim(), "second-order structure needs n = 2 np");
        self.second_order = Some(np);
        self
    }

    pub fn dim(&self) -> usize {
        self.tol.abs.len()
    }

    /// FMU state of a model whose whole state is `y` and this integrator: `[y, h_next]`.
    pub fn save_state(&self, y: &OVector<f64, Dm>, out: &mut Vec<f64>) {
        out.extend_from_slice(y.as_slice());
        out.push(self.h_next);
    }

    /// Inverse of [`save_state`](Self::save_state); refuses a buffer of the wrong length.
    pub fn restore_state(&mut self, y: &mut OVector<f64, Dm>, d: &[f64]) -> Result<(), String> {
        let n = y.len();
        if d.len() != n + 1 {
            return Err(format!("mechanics state has {} numbers, expected {}", d.len(), n + 1));
        }
        y.copy_from_slice(&d[..n]);
        self.h_next = d[n];
        Ok(())
    }

    /// `y' = f(t, y)` (written into `out` by `f(t, y, out)`) from `t0` to `t1` with the dense
    /// difference Jacobian (n + 1 extra evaluations of `f` per step, one of them for ∂f/∂t).
    /// On error, `y` holds the state at the returned last successful time.
    pub fn integrate_in_place<F>(&mut self, f: &mut F, t0: f64, t1: f64, y: &mut OVector<f64, Dm>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &OVector<f64, Dm>, &mut OVector<f64, Dm>),
    {
        self.integrate_difference(&mut InPlace(f), t0, t1, y)
    }

    fn integrate_difference<R: Rhs<Dm>>(&mut self, f: &mut R, t0: f64, t1: f64, y: &mut OVector<f64, Dm>) -> Result<(), (SolveError, f64)> {
        self.run(f, &mut DifferenceJacobian { hd: 0.0 }, &mut Quiet, t0, t1, y).map(|_| ())
    }

    /// As the difference-Jacobian integration (same method, step control and saved state), but
    /// `W` is built and solved by the model's `jac`: no difference Jacobian (only `∂f/∂t` is
    /// differenced, unless `jac` says the system is autonomous), and the dense work is unused.
    pub fn integrate_structured<F, J>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut OVector<f64, Dm>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &OVector<f64, Dm>, &mut OVector<f64, Dm>),
        J: StructuredJacobian<Dm>,
    {
        self.run(&mut InPlace(f), &mut Supplied(jac), &mut Quiet, t0, t1, y).map(|_| ())
    }

    /// The Rosenbrock 2(3) step loop with its step-size control, for any linearisation. After
    /// every accepted step `on_step` gets the step; `true` stops the integration after that
    /// step (returned as `Ok(true)`).
    fn run<R, L, C>(&mut self, f: &mut R, lin: &mut L, on_step: &mut C, t0: f64, t1: f64, y: &mut OVector<f64, Dm>) -> Result<bool, (SolveError, f64)>
    where
        R: Rhs<Dm>,
        L: Linearisation<Dm, R>,
        C: OnStep<Dm>,
    {
        let n = self.tol.abs.len();
        assert_eq!(y.len(), n, "state dimension does not match the integrator");
        let (rel, h_min, h_max, max_steps) = (self.tol.rel, self.h_min, self.h_max, self.max_steps);
        let mut t = t0;
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(false);
        }
        let mut h = control::first_step(self.h_next, span, h_max);
        let Rosenbrock { tol, n_steps, n_rejected, n_rhs, n_jac_analytic, keep, h_next, second_order, .. } = self;
        let (second_order, tol) = (*second_order, &*tol);
        Dm::with_work(keep, tol.abs.shape_generic().0, |work| {
        let Work { st: ws, dense } = work;
        macro_rules! cx {
            () => {
                Context { tol, second_order, w: &mut *dense }
            };
        }
        let abs = &tol.abs;
        f.eval(t, y, &mut ws.f0);
        *n_rhs += 1;
        if !ws.f0.iter().all(|x| x.is_finite()) {
            return Err((SolveError::NonFinite { time: t }, t));
        }
        let mut steps = 0usize;
        while t < t1 {
            let remaining = t1 - t;
            let (h_try, clipped) = control::step_to_try(h, remaining);
            steps += 1;
            if steps > max_steps {
                return Err((SolveError::TooManySteps { time: t, steps: max_steps }, t));
            }
            let hd = h_try * D;
            // Jacobian (W factorised) and df/dt.
            let ok = lin.factor(f, t, y, &ws.f0, h_try, hd, &mut ws.ft, n_rhs, cx!());
            if L::ANALYTIC {
                *n_jac_analytic += 1;
            }
            let errn = if ok {
                // k1 = W^-1 (f0 + h d ft)
                // (element-wise loops on slices: no index checks, same arithmetic)
                for ((k1, f0), ft) in ws.k1.as_mut_slice().iter_mut().zip(ws.f0.as_slice()).zip(ws.ft.as_slice()) {
                    *k1 = f0 + ft * hd;
                }
                lin.solve(&mut ws.k1, cx!());
                for ((yt, yi), k1) in ws.ytmp.as_mut_slice().iter_mut().zip(y.as_slice()).zip(ws.k1.as_slice()) {
                    *yt = yi + k1 * (0.5 * h_try);
                }
                f.eval(t + 0.5 * h_try, &ws.ytmp, &mut ws.f1);
                // k2 = W^-1 (f1 - k1) + k1
                for ((k2, f1), k1) in ws.k2.as_mut_slice().iter_mut().zip(ws.f1.as_slice()).zip(ws.k1.as_slice()) {
                    *k2 = f1 - k1;
                }
                lin.solve(&mut ws.k2, cx!());
                for (((k2, k1), yn), yi) in ws.k2.as_mut_slice().iter_mut().zip(ws.k1.as_slice()).zip(ws.ynew.as_mut_slice()).zip(y.as_slice()) {
                    *k2 += k1;
                    *yn = yi + *k2 * h_try;
                }
                f.eval(t + h_try, &ws.ynew, &mut ws.f2);
                {
                    let (k1, k2, f0, f1, f2, ft) = (&ws.k1.as_slice()[..n], &ws.k2.as_slice()[..n], &ws.f0.as_slice()[..n], &ws.f1.as_slice()[..n], &ws.f2.as_slice()[..n], &ws.ft.as_slice()[..n]);
                    for (i, k3) in ws.k3.as_mut_slice()[..n].iter_mut().enumerate() {
                        *k3 = f2[i] - (k2[i] - f1[i]) * E32 - (k1[i] - f0[i]) * 2.0 + ft[i] * hd;
                    }
                }
                lin.solve(&mut ws.k3, cx!());
                *n_rhs += 2;
                let mut s = 0.0;
                let mut finite = true;
                let (k1, k2, k3, yn, f2, ab, yo) = (&ws.k1.as_slice()[..n], &ws.k2.as_slice()[..n], &ws.k3.as_slice()[..n], &ws.ynew.as_slice()[..n], &ws.f2.as_slice()[..n], &abs.as_slice()[..n], &y.as_slice()[..n]);
                for i in 0..n {
                    let e = (k1[i] - k2[i] * 2.0 + k3[i]) * (h_try / 6.0);
                    let sc = ab[i] + rel * yo[i].abs().max(yn[i].abs());
                    s += (e / sc) * (e / sc);
                    finite &= yn[i].is_finite() && f2[i].is_finite();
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
                let t_new = if clipped && h_try == remaining { t1 } else { t + h_try };
                let stop = on_step.accepted(t, t_new, y, &ws.ynew, &ws.k1, &ws.k2);
                t = t_new;
                // A state decaying to zero (a chamber drained to tank) would pass through the
                // subnormal numbers, where every operation costs ~100× more: below 2.2e-308 it
                // is zero.
                for (yi, yn) in y.as_mut_slice().iter_mut().zip(ws.ynew.as_slice()) {
                    *yi = if yn.is_subnormal() { 0.0 } else { *yn };
                }
                std::mem::swap(&mut ws.f0, &mut ws.f2);
                *n_steps += 1;
                h = control::after_accept(h, h_try, errn, clipped, h_max);
                if stop {
                    *h_next = h;
                    return Ok(true);
                }
            } else {
                *n_rejected += 1;
                h = control::after_reject(h_try, errn);
                if h < h_min {
                    return Err((SolveError::StepTooSmall { time: t, step: h }, t));
                }
            }
        }
        *h_next = h;
        Ok(false)
        })
    }
}

impl<const N: usize> Rosenbrock23<N> {
    pub fn new(tol: Tolerances<Const<N>>, h_max: f64) -> Self {
        Self::with_tolerances(tol, h_max)
    }

    /// Integrate `y' = f(t, y)` from `t0` to `t1`. On error, `y` holds the state at the
    /// returned last successful time. The Jacobian is formed by forward differences
    /// (N + 1 extra evaluations of `f` per step, one of them for ∂f/∂t).
    pub fn integrate<F>(&mut self, f: &mut F, t0: f64, t1: f64, y: &mut SVector<f64, N>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        self.integrate_difference(&mut ByValue(f), t0, t1, y)
    }

    /// [`integrate`](Self::integrate) with the Jacobian from the caller:
    /// `jac(f, t, y, f(t, y), h)` returns `(∂f/∂y, ∂f/∂t)` at `(t, y)` (`h` is the step about
    /// to be taken; [`time_derivative_fd`](Self::time_derivative_fd) gives ∂f/∂t by the same
    /// forward difference as `integrate`). A Jacobian is evaluated once per step, like the
    /// finite-difference one: the solver keeps no Jacobian between steps, so its state
    /// remains the state vector and `h_next`.
    pub fn integrate_with_jacobian<F, J>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>),
    {
        self.run(&mut ByValue(f), &mut CallerJacobian(jac), &mut Quiet, t0, t1, y).map(|_| ())
    }

    /// [`integrate_with_jacobian`](Self::integrate_with_jacobian) without stopping at output
    /// points: after every accepted step `on_step` receives the step with its continuous
    /// extension ([`DenseStep`]), from which the caller fills its output grid. When `on_step`
    /// returns `true` (e.g. an event lies in the step) integration stops after that step and
    /// `Ok(Some(step))` is returned with `y` at the step's end; otherwise `y` is the state at
    /// `t1` and `Ok(None)` is returned. Same step loop as `integrate_with_jacobian`, so the
    /// FMUs' results do not depend on this method.
    pub fn integrate_dense_with_jacobian<F, J, C>(&mut self, f: &mut F, jac: &mut J, t0: f64, t1: f64, y: &mut SVector<f64, N>, on_step: &mut C) -> Result<Option<DenseStep<N>>, (SolveError, f64)>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        J: FnMut(&mut F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> (SMatrix<f64, N, N>, SVector<f64, N>),
        C: FnMut(&DenseStep<N>) -> bool,
    {
        let mut dense = Dense { on_step, hit: None };
        let stopped = self.run(&mut ByValue(f), &mut CallerJacobian(jac), &mut dense, t0, t1, y)?;
        Ok(if stopped { dense.hit } else { None })
    }

    /// ∂f/∂t at `(t, y)` by a forward difference (one evaluation of `f`), `f0 = f(t, y)`.
    pub fn time_derivative_fd<F>(f: &mut F, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>, h: f64) -> SVector<f64, N>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let mut ft = SVector::zeros();
        time_rate_fd(&mut ByValue(f), t, y, f0, h, &mut ft);
        ft
    }
}

impl Rosenbrock23Dyn {
    /// `abs[i] = rel * nominal[i]`.
    pub fn new(rel: f64, nominal: &[f64], h_max: f64) -> Self {
        let abs = OVector::<f64, Dyn>::from_iterator(nominal.len(), nominal.iter().map(|x| x * rel));
        Self::with_tolerances(Tolerances { rel, abs }, h_max)
    }

    /// Integrate `y' = f(t, y)` (`f(t, y, out)`) from `t0` to `t1` with the dense difference
    /// Jacobian ([`integrate_in_place`](Self::integrate_in_place)).
    pub fn integrate<F>(&mut self, f: &mut F, t0: f64, t1: f64, y: &mut OVector<f64, Dyn>) -> Result<(), (SolveError, f64)>
    where
        F: FnMut(f64, &OVector<f64, Dyn>, &mut OVector<f64, Dyn>),
    {
        self.integrate_in_place(f, t0, t1, y)
    }
}

/// Step-size control of the step loop.
#[doc(hidden)]
pub mod control {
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

/// The caller's `on_step` of the dense integration, and the step it stopped at.
struct Dense<'a, C, const N: usize> {
    on_step: &'a mut C,
    hit: Option<DenseStep<N>>,
}

impl<C: FnMut(&DenseStep<N>) -> bool, const N: usize> OnStep<Const<N>> for Dense<'_, C, N> {
    fn accepted(&mut self, t0: f64, t1: f64, y0: &SVector<f64, N>, y1: &SVector<f64, N>, k1: &SVector<f64, N>, k2: &SVector<f64, N>) -> bool {
        let step = DenseStep { t0, t1, y0: *y0, y1: *y1, k1: *k1, k2: *k2 };
        let stop = (self.on_step)(&step);
        if stop {
            self.hit = Some(step);
        }
        stop
    }
}

/// `lu ← W = I − hd·J` (`−hd·J`, then 1 added on the diagonal).
#[inline]
fn w_from_jacobian<Dm: Dim>(jac: &OMatrix<f64, Dm, Dm>, hd: f64, lu: &mut OMatrix<f64, Dm, Dm>)
where
    DefaultAllocator: Allocator<Dm, Dm>,
{
    for (l, j) in lu.as_mut_slice().iter_mut().zip(jac.as_slice()) {
        *l = -hd * j;
    }
    for j in 0..jac.nrows() {
        lu[(j, j)] += 1.0;
    }
}

/// In-place LU with partial pivoting of the leading `m × m` block of `a` (stack only for a
/// fixed size, no allocation). Returns false when singular.
#[inline(always)]
#[doc(hidden)]
pub fn lu_factor<Dm: Dim>(a: &mut OMatrix<f64, Dm, Dm>, piv: &mut OVector<usize, Dm>, m: usize) -> bool
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    assert!(m <= a.nrows() && m <= a.ncols() && m <= piv.len());
    for k in 0..m {
        let mut p = k;
        let mut best = a[(k, k)].abs();
        for i in k + 1..m {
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
        for i in k + 1..m {
            let l = a[(i, k)] / d;
            a[(i, k)] = l;
            // structurally sparse Jacobians (block-coupled components): a zero multiplier
            // leaves the row unchanged, so skipping it gives the same factors
            if l == 0.0 {
                continue;
            }
            for j in k + 1..m {
                a[(i, j)] -= l * a[(k, j)];
            }
        }
    }
    true
}

/// Solve with the factors of [`lu_factor`] (size `m`) for the sub-vector `x[off..off+m]`.
#[inline(always)]
#[doc(hidden)]
pub fn lu_solve<Dm: Dim>(a: &OMatrix<f64, Dm, Dm>, piv: &OVector<usize, Dm>, x: &mut OVector<f64, Dm>, off: usize, m: usize)
where
    DefaultAllocator: Allocator<Dm> + Allocator<Dm, Dm>,
{
    assert!(m <= a.nrows() && m <= a.ncols() && m <= piv.len() && off + m <= x.len());
    for k in 0..m {
        x.swap_rows(off + k, off + piv[k]);
    }
    // forward (unit lower) and backward substitution, row by row
    for i in 0..m {
        let mut s = x[off + i];
        for j in 0..i {
            s -= a[(i, j)] * x[off + j];
        }
        x[off + i] = s;
    }
    for i in (0..m).rev() {
        let mut s = x[off + i];
        for j in i + 1..m {
            s -= a[(i, j)] * x[off + j];
        }
        x[off + i] = s / a[(i, i)];
    }
}
