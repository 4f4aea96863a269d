//! Hydrostatic closed loop of the seed-002 slewing drive (seed 002, Section 4.1, eq. 25–32):
//! variable pump (constant speed n1, displacement set by the regulator stroke xs) directly
//! ported to a fixed motor, cross-port relief valves and a boost circuit holding the low side.
//!
//! * pump flow, eq. 29: `Q_in = n1·V1max·xs/x1max` (SI: n1 in rad/s, V in m³/rad);
//! * motor flow, eq. 30: `Q_m = n2·V2`; motor torque, eq. 31: `M2 = Δp·V2`;
//! * relief, eq. 28: `Q_r = Kr·(p − p_set)` above the setting, else 0.
//!
//! Two forms ([`LoopForm`]):
//! * `TwoLine` (default): line A (pump outlet for xs > 0) and line B, each of capacity Ch.
//!   A shuttle (flushing) valve connects the lower line to the boost supply at p0 through a
//!   conductance G_b, so the low side sits at p0 and the high side carries the load, in either
//!   direction (braking makes B the high side). Cross-port reliefs A→B and B→A at p_set.
//!   `ṗ_A = (Q_in − Q_m − Q_rAB + Q_rBA + Q_bA)/Ch`, `ṗ_B = (−Q_in + Q_m + Q_rAB − Q_rBA + Q_bB)/Ch`,
//!   `M2 = (p_A − p_B)·V2`.
//!   Cavitation limit (two-line form): a falling line pressure saturates at absolute zero
//!   (−1 bar gauge), as in [`super::volume::Volume`]: the effective capacity stiffness fades out
//!   over the last bar, so an overrunning motor that the boost cannot feed empties its line
//!   instead of pulling it to arbitrarily negative pressure.
//! * `Literal`: eq. 32 as printed, one pressure p_h with the low side fixed at p0,
//!   `ṗ_h = (Q_in − Q_r − Q_m)/Ch`, `Q_r = Kr·(p_h − sign(p_h)·p_set)` for |p_h| > p_set,
//!   `M2 = (p_h − p0)·V2`. Braking drives p_h below p0 (down to −p_set).

use crate::portable_math::PortableMath;
use super::{smooth_ramp, smooth_ramp_slope};
use crate::dual::Real;

/// Absolute zero as gauge pressure [Pa]: the cavitation limit of the lines (two-line form).
pub const CAVITATION_PRESSURE: f64 = -1e5;

/// Factor on a falling line pressure's rate: 1 above 0 Pa gauge, fading smoothly to 0 at
/// [`CAVITATION_PRESSURE`] (the smoothstep of `Volume::effective_bulk_modulus`).
#[inline]
fn cavitation_factor<T: Real>(p: T, rate: T) -> T {
    if rate >= 0.0 {
        return T::c(1.0);
    }
    let s = ((p - CAVITATION_PRESSURE) / 1e5).clamp(0.0, 1.0);
    s * s * (T::c(3.0) - s * 2.0)
}

/// ∂/∂p of [`cavitation_factor`] (the switch at zero rate is not differentiated).
#[inline]
fn cavitation_factor_slope(p: f64, rate: f64) -> f64 {
    if rate >= 0.0 {
        return 0.0;
    }
    let s = (p - CAVITATION_PRESSURE) / 1e5;
    if s <= 0.0 || s >= 1.0 { 0.0 } else { 6.0 * s * (1.0 - s) / 1e5 }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopForm {
    TwoLine,
    Literal,
}

#[derive(Clone, Copy, Debug)]
pub struct HydrostaticLoop {
    pub form: LoopForm,
    /// Pump shaft speed n1 [rad/s].
    pub pump_speed: f64,
    /// Maximum pump displacement V1max [m³/rad].
    pub pump_displacement: f64,
    /// Regulator stroke at V1max, x1max [m].
    pub max_stroke: f64,
    /// Motor displacement V2 [m³/rad].
    pub motor_displacement: f64,
    /// Hydraulic capacity of one line Ch [m³/Pa].
    pub capacity: f64,
    /// Relief-valve coefficient Kr [m³/(s·Pa)].
    pub relief_coefficient: f64,
    /// Relief setting |p_set| [Pa].
    pub relief_pressure: f64,
    /// Low (boost) pressure p0 [Pa].
    pub low_pressure: f64,
    /// Boost/flushing conductance G_b [m³/(s·Pa)] (two-line form).
    pub boost_conductance: f64,
}

/// Flows [m³/s] of the loop at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct LoopFlows<T = f64> {
    pub pump: T,
    pub motor: T,
    /// Total relief flow (≥ 0 in the two-line form; signed in the literal form).
    pub relief: T,
    /// Boost flow into the loop (two-line form).
    pub boost: T,
    pub dpa: T,
    pub dpb: T,
}

impl HydrostaticLoop {
    /// Pump flow for regulator stroke `xs` (eq. 29).
    #[inline]
    pub fn pump_flow<T: Real>(&self, xs: T) -> T {
        xs * (self.pump_speed * self.pump_displacement) / self.max_stroke
    }
    /// Motor torque [N·m] (eq. 31).
    #[inline]
    pub fn torque(&self, pa: f64, pb: f64) -> f64 {
        match self.form {
            LoopForm::TwoLine => (pa - pb) * self.motor_displacement,
            LoopForm::Literal => (pa - self.low_pressure) * self.motor_displacement,
        }
    }
    /// High-side pressure: max of the lines (two-line), p_h (literal).
    pub fn high_pressure(&self, pa: f64, pb: f64) -> f64 {
        match self.form {
            LoopForm::TwoLine => pa.max(pb),
            LoopForm::Literal => pa,
        }
    }
    /// Flows and pressure rates for line pressures `pa`, `pb`, stroke `xs`, motor speed `n2`.
    pub fn flows<T: Real>(&self, pa: T, pb: T, xs: T, n2: f64) -> LoopFlows<T> {
        let q_in = self.pump_flow(xs);
        let q_m = T::c(n2 * self.motor_displacement);
        let w = 1e3; // smoothing of the relief kink [Pa]
        match self.form {
            LoopForm::TwoLine => {
                let r_ab = smooth_ramp(pa - self.relief_pressure, w) * self.relief_coefficient;
                let r_ba = smooth_ramp(pb - self.relief_pressure, w) * self.relief_coefficient;
                // shuttle: s = 1 connects B (the lower line) to the boost supply
                let s = ((pa - pb) / 1e5).libm_tanh() * 0.5 + 0.5;
                let b_a = (T::c(self.low_pressure) - pa) * self.boost_conductance * (T::c(1.0) - s);
                let b_b = (T::c(self.low_pressure) - pb) * self.boost_conductance * s;
                let dpa = (q_in - q_m - r_ab + r_ba + b_a) / self.capacity;
                let dpb = (-q_in + q_m + r_ab - r_ba + b_b) / self.capacity;
                LoopFlows {
                    pump: q_in,
                    motor: q_m,
                    relief: r_ab + r_ba,
                    boost: b_a + b_b,
                    dpa: cavitation_factor(pa, dpa) * dpa,
                    dpb: cavitation_factor(pb, dpb) * dpb,
                }
            }
            LoopForm::Literal => {
                let r = (smooth_ramp(pa - self.relief_pressure, w) - smooth_ramp(-pa - self.relief_pressure, w)) * self.relief_coefficient;
                LoopFlows { pump: q_in, motor: q_m, relief: r, boost: T::c(0.0), dpa: (q_in - r - q_m) / self.capacity, dpb: T::c(0.0) }
            }
        }
    }

    /// Partial derivatives of the pressure rates of [`flows`](Self::flows):
    /// `[[∂ṗ_A/∂p_A, ∂ṗ_A/∂p_B, ∂ṗ_A/∂xs], [∂ṗ_B/∂p_A, ∂ṗ_B/∂p_B, ∂ṗ_B/∂xs]]` (∂/∂n2 = −V2/Ch
    /// on ṗ_A and +V2/Ch on ṗ_B before the cavitation factor; not needed by the drive).
    pub fn rate_slopes(&self, pa: f64, pb: f64, xs: f64, n2: f64) -> [[f64; 3]; 2] {
        let k_in = self.pump_speed * self.pump_displacement / self.max_stroke / self.capacity;
        let w = 1e3;
        let kr = self.relief_coefficient / self.capacity;
        match self.form {
            LoopForm::TwoLine => {
                let q_in = self.pump_flow(xs);
                let q_m = n2 * self.motor_displacement;
                let r_ab = self.relief_coefficient * smooth_ramp(pa - self.relief_pressure, w);
                let r_ba = self.relief_coefficient * smooth_ramp(pb - self.relief_pressure, w);
                let th = ((pa - pb) / 1e5).libm_tanh();
                let s = 0.5 + 0.5 * th;
                let sd = 0.5 * (1.0 - th * th) / 1e5; // ∂s/∂p_A = −∂s/∂p_B
                let gb = self.boost_conductance / self.capacity;
                let (p0, cap) = (self.low_pressure, self.capacity);
                let b_a = self.boost_conductance * (p0 - pa) * (1.0 - s);
                let b_b = self.boost_conductance * (p0 - pb) * s;
                let ra = (q_in - q_m - r_ab + r_ba + b_a) / cap;
                let rb = (-q_in + q_m + r_ab - r_ba + b_b) / cap;
                let dab = kr * smooth_ramp_slope(pa - self.relief_pressure, w);
                let dba = kr * smooth_ramp_slope(pb - self.relief_pressure, w);
                // ∂b_a/∂p_A, ∂b_a/∂p_B, ∂b_b/∂p_A, ∂b_b/∂p_B (over Ch)
                let ba_a = -gb * (1.0 - s) - gb * (p0 - pa) * sd;
                let ba_b = gb * (p0 - pa) * sd;
                let bb_a = gb * (p0 - pb) * sd;
                let bb_b = -gb * s - gb * (p0 - pb) * sd;
                let a_row = [-dab + ba_a, dba + ba_b, k_in];
                let b_row = [dab + bb_a, -dba + bb_b, -k_in];
                let (ca, cb) = (cavitation_factor(pa, ra), cavitation_factor(pb, rb));
                let (sa, sb) = (cavitation_factor_slope(pa, ra), cavitation_factor_slope(pb, rb));
                [
                    [ca * a_row[0] + sa * ra, ca * a_row[1], ca * a_row[2]],
                    [cb * b_row[0], cb * b_row[1] + sb * rb, cb * b_row[2]],
                ]
            }
            LoopForm::Literal => {
                let dr = kr * (smooth_ramp_slope(pa - self.relief_pressure, w) + smooth_ramp_slope(-pa - self.relief_pressure, w));
                [[-dr, 0.0, k_in], [0.0, 0.0, 0.0]]
            }
        }
    }
}
