//! Physical components, one per file, in the manner of Hopsan's component library: plain
//! Rust types with SI parameters and the equations in plain sight. Pressures are gauge
//! pressures in Pa (tank = 0), flows in m³/s, forces in N, lengths in m, angles in rad.
//! FMUs compose these; the FMI layer knows nothing about them.

use crate::dual::Real;

pub mod check_valve;
pub mod counterbalance_valve;
pub mod cylinder;
pub mod directional_valve;
pub mod elastic_rope;
pub mod end_stop;
pub mod flexible_boom;
pub mod luffing_2dof;
pub mod load_holding;
pub mod luffing_boom;
pub mod ls_valve;
pub mod orifice;
pub mod pi_controller;
pub mod hydrostatic_loop;
pub mod pid_controller;
pub mod pump;
pub mod regulator_unit;
pub mod relief_valve;
pub mod retraction_profile;
pub mod servo_valve;
pub mod spool_actuator;
pub mod slew_profile;
pub mod tied_boom;
pub mod timoshenko_beam;
pub mod tlm_interface;
pub mod volume;

/// Ramp `max(0, x)` rounded by a parabola within `|x| < w` (same units as `x`): continuously
/// differentiable for the implicit integrator, and exact (no leakage) outside the band.
#[inline]
pub fn smooth_ramp<T: Real>(x: T, w: f64) -> T {
    if x <= -w {
        T::c(0.0)
    } else if x >= w {
        x
    } else {
        (x + w) * (x + w) / (4.0 * w)
    }
}

/// Smooth clamp of `x` to `[0, 1]` with rounding width `w`.
/// d/dx of [`smooth_ramp`].
#[inline]
pub fn smooth_ramp_slope<T: Real>(x: T, w: f64) -> T {
    if x <= -w {
        T::c(0.0)
    } else if x >= w {
        T::c(1.0)
    } else {
        (x + w) / (2.0 * w)
    }
}

/// d/dx of [`smooth_unit`].
#[inline]
pub fn smooth_unit_slope(x: f64, w: f64) -> f64 {
    smooth_ramp_slope(x, w) - smooth_ramp_slope(x - 1.0, w)
}

#[inline]
pub fn smooth_unit<T: Real>(x: T, w: f64) -> T {
    smooth_ramp(x, w) - smooth_ramp(x - 1.0, w)
}
