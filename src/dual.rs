//! Forward-mode automatic differentiation for the models' Jacobians: each model writes its
//! right-hand side once, generic over a [`Real`] scalar; `f64` gives the values, the
//! `num-dual` vector dual numbers [`Dual<N>`] give the values and all N partial derivatives in
//! one pass (on the stack, no allocation). The arithmetic comes from `num-dual`; the
//! elementary functions go through [`PortableMath`] (the pure-Rust `libm`) for both scalars,
//! so the values and the derivatives are the same bits on linux64 and win64. Branches
//! (smoothing bands, valve regimes, end stops) decide on the real part.

use crate::portable_math::PortableMath;
use nalgebra::{Const, SMatrix, SVector, U1};
use num_dual::{Derivative, DualVec};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Dual number with N derivative directions (num-dual's `DualSVec64<N>`).
pub type Dual<const N: usize> = num_dual::DualSVec64<N>;

/// The scalar a model's equations are written in: `f64`, or a [`Dual`] number.
/// Constants enter as `T::c(x)`; with `T = f64` every expression is the plain `f64` one.
pub trait Real:
    PortableMath
    + Copy
    + Debug
    + PartialOrd
    + PartialOrd<f64>
    + PartialEq<f64>
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// A constant (zero derivatives).
    fn c(x: f64) -> Self;
    /// The value (real part).
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// `f64::max` with a constant. At a kink (value equal to the constant) the derivative is
    /// the constant's (zero), as in the hand-derived slopes this replaced.
    fn max(self, o: f64) -> Self;
    fn min(self, o: f64) -> Self;
    /// `f64::clamp` with constant bounds (the derivative is 0 outside them and on them).
    fn clamp(self, lo: f64, hi: f64) -> Self;
    /// The root `x` of `r(x, θ) = 0`, found in `f64` (e.g. by Newton), as a scalar of this
    /// kind: `residual` = r(x, θ) evaluated with `x` held constant, `slope` = ∂r/∂x at `x`;
    /// the derivatives by the implicit function theorem, dx = −∂r/∂θ·dθ / (∂r/∂x).
    fn implicit(x: f64, residual: Self, slope: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn c(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: f64) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: f64) -> Self {
        f64::min(self, o)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn implicit(x: f64, _residual: Self, _slope: f64) -> Self {
        x
    }
}

#[inline(always)]
fn chain<const N: usize>(x: &Dual<N>, f0: f64, f1: f64) -> Dual<N> {
    DualVec::new(f0, x.eps * f1)
}

impl<const N: usize> Real for Dual<N> {
    #[inline(always)]
    fn c(x: f64) -> Self {
        DualVec::new(x, Derivative::none())
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        chain(&self, r, 0.5 / r)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self.re < 0.0 { -self } else { self }
    }
    #[inline(always)]
    fn max(self, o: f64) -> Self {
        if self.re > o { self } else { Self::c(o) }
    }
    #[inline(always)]
    fn min(self, o: f64) -> Self {
        if self.re < o { self } else { Self::c(o) }
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        if self.re <= lo {
            Self::c(lo)
        } else if self.re >= hi {
            Self::c(hi)
        } else {
            self
        }
    }
    #[inline(always)]
    fn implicit(x: f64, residual: Self, slope: f64) -> Self {
        DualVec::new(x, residual.eps * (-1.0 / slope))
    }
}

/// Elementary functions of the dual numbers: chain rule on the `libm` values.
impl<const N: usize> PortableMath for Dual<N> {
    fn libm_sin(self) -> Self {
        let (s, c) = self.re.libm_sin_cos();
        chain(&self, s, c)
    }
    fn libm_cos(self) -> Self {
        let (s, c) = self.re.libm_sin_cos();
        chain(&self, c, -s)
    }
    fn libm_tan(self) -> Self {
        let t = self.re.libm_tan();
        chain(&self, t, 1.0 + t * t)
    }
    fn libm_asin(self) -> Self {
        chain(&self, self.re.libm_asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }
    fn libm_acos(self) -> Self {
        chain(&self, self.re.libm_acos(), -1.0 / (1.0 - self.re * self.re).sqrt())
    }
    fn libm_atan(self) -> Self {
        chain(&self, self.re.libm_atan(), 1.0 / (1.0 + self.re * self.re))
    }
    fn libm_atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy − y dx)/(x² + y²)
        let (y, xr) = (self.re, x.re);
        let r2 = xr * xr + y * y;
        DualVec::new(y.libm_atan2(xr), self.eps * (xr / r2) - x.eps * (y / r2))
    }
    fn libm_exp(self) -> Self {
        let e = self.re.libm_exp();
        chain(&self, e, e)
    }
    fn libm_exp_m1(self) -> Self {
        chain(&self, self.re.libm_exp_m1(), self.re.libm_exp())
    }
    fn libm_ln(self) -> Self {
        chain(&self, self.re.libm_ln(), 1.0 / self.re)
    }
    fn libm_ln_1p(self) -> Self {
        chain(&self, self.re.libm_ln_1p(), 1.0 / (1.0 + self.re))
    }
    fn libm_log10(self) -> Self {
        chain(&self, self.re.libm_log10(), 1.0 / (self.re * std::f64::consts::LN_10))
    }
    fn libm_log2(self) -> Self {
        chain(&self, self.re.libm_log2(), 1.0 / (self.re * std::f64::consts::LN_2))
    }
    fn libm_powf(self, e: Self) -> Self {
        // d x^e = e x^(e−1) dx + x^e ln x de
        let (x, p) = (self.re, e.re);
        let v = x.libm_powf(p);
        let dx = if p == 0.0 { 0.0 } else { p * x.libm_powf(p - 1.0) };
        let de = if x > 0.0 { v * x.libm_ln() } else { 0.0 };
        DualVec::new(v, self.eps * dx + e.eps * de)
    }
    fn libm_sinh(self) -> Self {
        chain(&self, self.re.libm_sinh(), self.re.libm_cosh())
    }
    fn libm_cosh(self) -> Self {
        chain(&self, self.re.libm_cosh(), self.re.libm_sinh())
    }
    fn libm_tanh(self) -> Self {
        let t = self.re.libm_tanh();
        chain(&self, t, 1.0 - t * t)
    }
    fn libm_hypot(self, o: Self) -> Self {
        let h = self.re.libm_hypot(o.re);
        DualVec::new(h, self.eps * (self.re / h) + o.eps * (o.re / h))
    }
    fn libm_cbrt(self) -> Self {
        let c = self.re.libm_cbrt();
        chain(&self, c, 1.0 / (3.0 * c * c))
    }
    fn libm_sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.libm_sin_cos();
        (chain(&self, s, c), chain(&self, c, -s))
    }
}

/// The dual number of value `x` whose derivative is direction `i` of N.
#[inline]
pub fn var<const N: usize>(x: f64, i: usize) -> Dual<N> {
    Dual::<N>::from_re(x).derivative(i)
}

/// The states `y` as the first M of N directions.
#[inline]
pub fn seed<const M: usize, const N: usize>(y: &SVector<f64, M>) -> SVector<Dual<N>, M> {
    SVector::<Dual<N>, M>::from_fn(|i, _| var::<N>(y[i], i))
}

/// The derivatives of the M components of `f`: row i holds ∂f_i over the N directions.
#[inline]
pub fn derivatives<const M: usize, const N: usize>(f: &SVector<Dual<N>, M>) -> SMatrix<f64, M, N> {
    let mut j = SMatrix::<f64, M, N>::zeros();
    for i in 0..M {
        let d = f[i].eps.unwrap_generic(Const::<N>, U1);
        for k in 0..N {
            j[(i, k)] = d[k];
        }
    }
    j
}

/// The Jacobian (first M columns) and the last direction (column M) of N = M + 1 directions:
/// ∂f/∂y and the total time rate of a right-hand side seeded with [`seed`] and time as
/// direction M.
#[inline]
pub fn split_time<const M: usize, const N: usize>(f: &SVector<Dual<N>, M>) -> (SMatrix<f64, M, M>, SVector<f64, M>) {
    debug_assert_eq!(N, M + 1);
    let d = derivatives(f);
    (SMatrix::<f64, M, M>::from_fn(|i, k| d[(i, k)]), SVector::<f64, M>::from_fn(|i, _| d[(i, M)]))
}
