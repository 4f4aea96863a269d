//! Transcendental functions of the models from the pure-Rust `libm` crate instead of the
//! platform's C library, so that the linux64 and win64 binaries compute the same bits (glibc's
//! and MinGW's sin, cos, atan2, exp and pow differ in the last bit). Written by a mechanical
//! conversion: `x.sin()` became `x.libm_sin()`, and so on.

/// `libm` versions of the f64 methods the models use (for `f64` here, for the dual numbers
/// of the derived Jacobians in `crate::dual` by the chain rule on these same values).
pub trait PortableMath: Sized {
    fn libm_sin(self) -> Self;
    fn libm_cos(self) -> Self;
    fn libm_tan(self) -> Self;
    fn libm_asin(self) -> Self;
    fn libm_acos(self) -> Self;
    fn libm_atan(self) -> Self;
    fn libm_atan2(self, other: Self) -> Self;
    fn libm_exp(self) -> Self;
    fn libm_exp_m1(self) -> Self;
    fn libm_ln(self) -> Self;
    fn libm_ln_1p(self) -> Self;
    fn libm_log10(self) -> Self;
    fn libm_log2(self) -> Self;
    fn libm_powf(self, other: Self) -> Self;
    fn libm_sinh(self) -> Self;
    fn libm_cosh(self) -> Self;
    fn libm_tanh(self) -> Self;
    fn libm_hypot(self, other: Self) -> Self;
    fn libm_cbrt(self) -> Self;
    fn libm_sin_cos(self) -> (Self, Self);
}

impl PortableMath for f64 {
    #[inline]
    fn libm_sin(self) -> f64 {
        libm::sin(self)
    }
    #[inline]
    fn libm_cos(self) -> f64 {
        libm::cos(self)
    }
    #[inline]
    fn libm_tan(self) -> f64 {
        libm::tan(self)
    }
    #[inline]
    fn libm_asin(self) -> f64 {
        libm::asin(self)
    }
    #[inline]
    fn libm_acos(self) -> f64 {
        libm::acos(self)
    }
    #[inline]
    fn libm_atan(self) -> f64 {
        libm::atan(self)
    }
    #[inline]
    fn libm_atan2(self, other: f64) -> f64 {
        libm::atan2(self, other)
    }
    #[inline]
    fn libm_exp(self) -> f64 {
        libm::exp(self)
    }
    #[inline]
    fn libm_exp_m1(self) -> f64 {
        libm::expm1(self)
    }
    #[inline]
    fn libm_ln(self) -> f64 {
        libm::log(self)
    }
    #[inline]
    fn libm_ln_1p(self) -> f64 {
        libm::log1p(self)
    }
    #[inline]
    fn libm_log10(self) -> f64 {
        libm::log10(self)
    }
    #[inline]
    fn libm_log2(self) -> f64 {
        libm::log2(self)
    }
    #[inline]
    fn libm_powf(self, other: f64) -> f64 {
        libm::pow(self, other)
    }
    #[inline]
    fn libm_sinh(self) -> f64 {
        libm::sinh(self)
    }
    #[inline]
    fn libm_cosh(self) -> f64 {
        libm::cosh(self)
    }
    #[inline]
    fn libm_tanh(self) -> f64 {
        libm::tanh(self)
    }
    #[inline]
    fn libm_hypot(self, other: f64) -> f64 {
        libm::hypot(self, other)
    }
    #[inline]
    fn libm_cbrt(self) -> f64 {
        libm::cbrt(self)
    }
    #[inline]
    fn libm_sin_cos(self) -> (f64, f64) {
        libm::sincos(self)
    }
}
