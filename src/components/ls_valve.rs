//! Load-sensing, pressure-compensated proportional valve section for one cylinder pair (seed
//! 001, Section 6: "flow only determined by the opening of the proportional reversing valve and
//! not influenced by the load"; rated 30 MPa, 90 L/min).
//!
//! Opening u ∈ [−1, 1], positive = retract (meter-in to the rod side). Meter-in flow
//! `Q_in = |u|·Q_nom·s·φ(p_max − p_in)`: the nominal flow of the section, scaled by the supply
//! share `s` when the sections together ask for more than the pump gives, and faded out by the
//! smooth unit ramp φ over `pressure_band` as the chamber pressure reaches the LS pump's
//! maximum pressure (the supply cannot push harder). Meter-out: turbulent orifice
//! `Q_out = Cd·|u|·A_out·√(2p/ρ)` from the other chamber to tank (it restrains overrunning loads).

use super::orifice::Orifice;
use super::{smooth_unit, smooth_unit_slope};
use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct LsValveSection {
    /// Meter-in flow at full opening when retracting [m³/s].
    pub nominal_flow_retract: f64,
    /// Meter-in flow at full opening when extending [m³/s].
    pub nominal_flow_extend: f64,
    /// Meter-out orifice area at full opening [m²] (retracting: cap → tank).
    pub meter_out_area_retract: f64,
    /// Meter-out orifice area at full opening when extending (rod → tank) [m²].
    pub meter_out_area_extend: f64,
    pub orifice: Orifice,
    /// Maximum pressure the LS supply can deliver [Pa].
    pub max_pressure: f64,
    /// Width of the flow fade below the maximum pressure [Pa].
    pub pressure_band: f64,
}

impl LsValveSection {
    /// Flows (into cap, into rod) [m³/s] at opening `u`, supply share `share`, chamber pressures.
    pub fn flows<T: Real>(&self, u: T, share: T, p_cap: T, p_rod: T) -> (T, T) {
        let u = u.clamp(-1.0, 1.0);
        let q_in = self.meter_in(u, share, p_cap, p_rod);
        if u > 0.0 {
            let q_out = self.orifice.flow(u * self.meter_out_area_retract, p_cap);
            (-q_out, q_in)
        } else if u < 0.0 {
            let q_out = self.orifice.flow(-u * self.meter_out_area_extend, p_rod);
            (q_in, -q_out)
        } else {
            (T::c(0.0), T::c(0.0))
        }
    }
    /// Meter-in flow [m³/s] into the fed chamber (rod when `u > 0`, cap when `u < 0`; 0 at
    /// `u = 0`) of [`flows`](Self::flows).
    #[inline]
    pub fn meter_in<T: Real>(&self, u: T, share: T, p_cap: T, p_rod: T) -> T {
        let u = u.clamp(-1.0, 1.0);
        if u > 0.0 {
            u * self.nominal_flow_retract * share * smooth_unit((T::c(self.max_pressure) - p_rod) / self.pressure_band, 0.1)
        } else if u < 0.0 {
            -u * self.nominal_flow_extend * share * smooth_unit((T::c(self.max_pressure) - p_cap) / self.pressure_band, 0.1)
        } else {
            T::c(0.0)
        }
    }
    /// Partial derivatives of [`flows`](Self::flows) with respect to the chamber pressures:
    /// `[[∂q_cap/∂p_cap, ∂q_cap/∂p_rod], [∂q_rod/∂p_cap, ∂q_rod/∂p_rod]]`.
    pub fn flow_slopes(&self, u: f64, share: f64, p_cap: f64, p_rod: f64) -> [[f64; 2]; 2] {
        let u = u.clamp(-1.0, 1.0);
        if u > 0.0 {
            let dq_in = -u * self.nominal_flow_retract * share * smooth_unit_slope((self.max_pressure - p_rod) / self.pressure_band, 0.1) / self.pressure_band;
            let dq_out = self.orifice.flow_slope(u * self.meter_out_area_retract, p_cap);
            [[-dq_out, 0.0], [0.0, dq_in]]
        } else if u < 0.0 {
            let dq_in = u * self.nominal_flow_extend * share * smooth_unit_slope((self.max_pressure - p_cap) / self.pressure_band, 0.1) / self.pressure_band;
            let dq_out = self.orifice.flow_slope(-u * self.meter_out_area_extend, p_rod);
            [[dq_in, 0.0], [0.0, -dq_out]]
        } else {
            [[0.0; 2]; 2]
        }
    }
    /// Time rates of [`flows`](Self::flows) at fixed chamber pressures when the opening changes
    /// at `u_rate` and the supply share at `share_rate` (the flows are linear in `u·share`
    /// and in the orifice area `|u|·A`).
    pub fn flow_rates(&self, u: f64, u_rate: f64, share: f64, share_rate: f64, p_cap: f64, p_rod: f64) -> (f64, f64) {
        let u = u.clamp(-1.0, 1.0);
        let q_in_rate = self.meter_in_rate(u, u_rate, share, share_rate, p_cap, p_rod);
        if u > 0.0 {
            (-self.orifice.flow(self.meter_out_area_retract, p_cap) * u_rate, q_in_rate)
        } else if u < 0.0 {
            (q_in_rate, self.orifice.flow(self.meter_out_area_extend, p_rod) * u_rate)
        } else {
            (0.0, 0.0)
        }
    }
    /// Time rate of [`meter_in`](Self::meter_in) (see [`flow_rates`](Self::flow_rates)).
    #[inline]
    pub fn meter_in_rate(&self, u: f64, u_rate: f64, share: f64, share_rate: f64, p_cap: f64, p_rod: f64) -> f64 {
        let u = u.clamp(-1.0, 1.0);
        if u > 0.0 {
            self.nominal_flow_retract * smooth_unit((self.max_pressure - p_rod) / self.pressure_band, 0.1) * (u_rate * share + u * share_rate)
        } else if u < 0.0 {
            -self.nominal_flow_extend * smooth_unit((self.max_pressure - p_cap) / self.pressure_band, 0.1) * (u_rate * share + u * share_rate)
        } else {
            0.0
        }
    }
    /// Time rate of [`demand`](Self::demand) at opening rate `u_rate`.
    pub fn demand_rate(&self, u: f64, u_rate: f64) -> f64 {
        let u = u.clamp(-1.0, 1.0);
        if u >= 0.0 {
            u_rate * self.nominal_flow_retract
        } else {
            -u_rate * self.nominal_flow_extend
        }
    }
    /// Meter-in flow demanded at opening `u` (before sharing and pressure fade) [m³/s].
    pub fn demand<T: Real>(&self, u: T) -> T {
        let u = u.clamp(-1.0, 1.0);
        if u >= 0.0 {
            u * self.nominal_flow_retract
        } else {
            -u * self.nominal_flow_extend
        }
    }
}
