//! Physical components, one per file, in the manner of Hopsan's component library: plain
//! Rust types with SI parameters and the equations in plain sight. Pressures are gauge
//! pressures in Pa (tank = 0), flows in m³/s, forces in N, lengths in m, angles in rad.
//! FMUs compose these; the FMI layer knows nothing about them.

pub mod check_valve;
pub mod counterbalance_valve;
pub mod cylinder;
pub mod directional_valve;
pub mod end_stop;
pub mod luffing_boom;
pub mod orifice;
pub mod pump;
pub mod relief_valve;
pub mod volume;

/// Smooth ramp `max(0, x)` with a rounding width `w` (same units as `x`): `(x + sqrt(x² + w²))/2`.
/// Keeps valve characteristics differentiable for the implicit integrator; the error is
/// `w²/(4|x|)` far from the corner.
#[inline]
pub fn smooth_ramp(x: f64, w: f64) -> f64 {
    0.5 * (x + (x * x + w * w).sqrt())
}

/// Smooth clamp of `x` to `[0, 1]` with rounding width `w`.
#[inline]
pub fn smooth_unit(x: f64, w: f64) -> f64 {
    smooth_ramp(x, w) - smooth_ramp(x - 1.0, w)
}
