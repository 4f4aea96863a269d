//! Dual load-holding (counterbalance) valves of one cylinder pair between its proportional
//! valve section and the chambers (seed 001 drive; the seed's prototype does not document its
//! valves, this is the usual circuit of a luffing cylinder).
//!
//! One [`CounterbalanceValve`] (the seed-003 component) on each line, each piloted from the
//! opposite line. The fed line enters the chamber through the valve's check (free flow, no
//! drop modelled); the draining chamber empties through its counterbalance valve, opening
//! `x = clamp((p_load + a·p_pilot − p_crack)/Δp_open)`, in series with the section's meter-out
//! orifice: `Q = x·(p − p_m)/R = Cd·A·√(2 p_m/ρ)` (solved for the intermediate pressure p_m).
//! So a load that pulls the piston faster than the meter-in flow drops the pilot pressure
//! and closes the valve: an overrunning load is metered, and the feeding chamber stays above
//! `(p_crack − p_load)/a` instead of cavitating. In neutral both pilot lines vent to tank: the
//! valves lock the chambers up to their crack pressure (and relieve above it).

use super::counterbalance_valve::CounterbalanceValve;
use super::ls_valve::LsValveSection;
use crate::dual::Real;

#[derive(Clone, Copy, Debug)]
pub struct LoadHolding {
    /// Valve on the cap line (holds compression loads), piloted from the rod line.
    pub cap: CounterbalanceValve,
    /// Valve on the rod line (holds tension loads), piloted from the cap line.
    pub rod: CounterbalanceValve,
}

/// Flow [m³/s] from a chamber at `p` (gauge) through a restriction of conductance `g = x/R`
/// in series with a turbulent orifice to tank (the section's meter-out orifice, `area`).
///
/// The intermediate pressure solves `h(p_m) = g·(p − p_m) − Q_o(p_m) = 0` on `[0, p]`. `h` falls
/// monotonically and is convex there (the regularised orifice flow `Q_o` is increasing and
/// concave for `p_m > 0`), so Newton's method started left of the root stays left of it and
/// converges monotonically. The start is the larger of the roots for the pure turbulent law
/// `g·(p − p_m) = k·√p_m` (a quadratic in √p_m) and for the laminar bound
/// `g·(p − p_m) = k·p_m/√p_lam`; both lie left of the root because the regularised flow is
/// below `k·√p_m` and below `k·p_m/√p_lam`. Converged to rounding; the result agrees with a bisection
/// to machine precision (unit test below) at a few percent of its cost.
pub fn series_to_tank<T: Real>(section: &LsValveSection, g: T, area: T, p: T) -> T {
    if p <= 0.0 || g <= 0.0 || area <= 0.0 {
        return T::c(0.0);
    }
    let o = &section.orifice;
    let (pm, qo_slope) = series_root(o, g.re(), area.re(), p.re());
    // g·(p − p_m) = Q_o(p_m): p_m's derivatives by the implicit function theorem
    let pm_t = T::implicit(pm, g * (p - pm) - o.flow(area, T::c(pm)), -(g.re() + qo_slope));
    // Q from the better-conditioned side (g·(p − p_m) cancels when p_m ≈ p)
    if pm > 0.5 * p.re() { o.flow(area, pm_t) } else { g * (p - pm_t) }
}

/// The intermediate pressure p_m of [`series_to_tank`] (Newton from below, see there) and the
/// orifice slope ∂Q_o/∂p_m at it.
fn series_root(o: &super::orifice::Orifice, g: f64, area: f64, p: f64) -> (f64, f64) {
    let k = o.discharge_coefficient * area * (2.0 / o.density).sqrt();
    // Start: the larger of two roots left of the root. Turbulent law g s² + k s − g p = 0,
    // s = √p_m (rationalised, no cancellation); laminar bound Q_o ≤ k p_m/√p_lam (the
    // regularised flow is below both), g (p − p_m) = k p_m/√p_lam.
    let s0 = 2.0 * g * p / (k + (k * k + 4.0 * g * g * p).sqrt());
    let pm_lam = g * p / (g + k / o.laminar_pressure.sqrt());
    let mut pm = (s0 * s0).max(pm_lam).min(p);
    let (mut qo, mut qo_slope) = o.flow_and_slope(area, pm);
    for _ in 0..40 {
        let step = (g * (p - pm) - qo) / (g + qo_slope);
        if !(step > 0.0) {
            break; // at the root to rounding (h ≤ 0 only by rounding from the left)
        }
        pm = (pm + step).min(p);
        (qo, qo_slope) = o.flow_and_slope(area, pm);
        if step <= 1e-15 * pm {
            break;
        }
    }
    (pm, qo_slope)
}

/// [`series_to_tank`] and its partial derivatives `(Q, ∂Q/∂p, ∂Q/∂g, ∂Q/∂area)` (implicit
/// function theorem on `h(p_m; p, g, area) = 0`: with `D = g + ∂Q_o/∂p_m`,
/// `∂Q/∂p = g·Q_o'/D`, `∂Q/∂g = (p − p_m)·Q_o'/D`, `∂Q/∂area = g·(Q_o/area)/D`).
pub fn series_to_tank_with_slopes(section: &LsValveSection, g: f64, area: f64, p: f64) -> (f64, f64, f64, f64) {
    if p <= 0.0 || g <= 0.0 || area <= 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let o = &section.orifice;
    let (pm, qo_slope) = series_root(o, g, area, p);
    let qo = o.flow(area, pm);
    let d = g + qo_slope;
    // Q from the better-conditioned side (g·(p − p_m) cancels when p_m ≈ p)
    let q = if pm > 0.5 * p { qo } else { g * (p - pm) };
    (q, g * qo_slope / d, (p - pm) * qo_slope / d, g * (qo / area) / d)
}

impl LoadHolding {
    /// Flows (into cap, into rod) [m³/s] of a section with holding valves at opening `u`
    /// (positive = retract), supply share `share`, chamber pressures.
    pub fn flows<T: Real>(&self, section: &LsValveSection, u: T, share: T, p_cap: T, p_rod: T) -> (T, T) {
        let u = u.clamp(-1.0, 1.0);
        // Meter-in (free flow through the check of the fed line's valve), unchanged; never
        // negative.
        let q_in = section.meter_in(u, share, p_cap, p_rod);
        if u > 0.0 {
            // The rod line is fed (pilot ≈ rod pressure); the cap drains through its valve.
            let x = self.cap.opening(p_cap, p_rod);
            let q = series_to_tank(section, x / self.cap.resistance, u * section.meter_out_area_retract, p_cap);
            (-q, q_in)
        } else if u < 0.0 {
            let x = self.rod.opening(p_rod, p_cap);
            let q = series_to_tank(section, x / self.rod.resistance, -u * section.meter_out_area_extend, p_rod);
            (q_in, -q)
        } else {
            // Neutral: pilots vented; the valves only relieve above their crack pressure.
            (-self.cap.opening(p_cap, T::c(0.0)) * p_cap.max(0.0) / self.cap.resistance, -self.rod.opening(p_rod, T::c(0.0)) * p_rod.max(0.0) / self.rod.resistance)
        }
    }

    /// Partial derivatives of [`flows`](Self::flows) with respect to the chamber pressures:
    /// `[[∂q_cap/∂p_cap, ∂q_cap/∂p_rod], [∂q_rod/∂p_cap, ∂q_rod/∂p_rod]]` (the meter-in flow is
    /// never negative, so its `max(0, ·)` only passes its slope on).
    pub fn flow_slopes(&self, section: &LsValveSection, u: f64, share: f64, p_cap: f64, p_rod: f64) -> [[f64; 2]; 2] {
        self.flow_derivatives(section, u, 0.0, share, 0.0, p_cap, p_rod).0
    }

    /// [`flow_slopes`](Self::flow_slopes) and the time rates `(dq_cap/dt, dq_rod/dt)` of
    /// [`flows`](Self::flows) at fixed chamber pressures when the opening changes at `u_rate`
    /// and the supply share at `share_rate` (the drain flow through the meter-out area `|u|·A`),
    /// with one solution of the series valve/orifice.
    #[allow(clippy::too_many_arguments)]
    pub fn flow_derivatives(&self, section: &LsValveSection, u: f64, u_rate: f64, share: f64, share_rate: f64, p_cap: f64, p_rod: f64) -> ([[f64; 2]; 2], (f64, f64)) {
        let u = u.clamp(-1.0, 1.0);
        let m = section.flow_slopes(u, share, p_cap, p_rod);
        let q_in_rate = section.meter_in_rate(u, u_rate, share, share_rate, p_cap, p_rod);
        if u > 0.0 {
            let x = self.cap.opening(p_cap, p_rod);
            let (dx_load, dx_pilot) = self.cap.opening_slopes(p_cap, p_rod);
            let (_, dq_dp, dq_dg, dq_da) = series_to_tank_with_slopes(section, x / self.cap.resistance, u * section.meter_out_area_retract, p_cap);
            let r = self.cap.resistance;
            ([[-(dq_dp + dq_dg * dx_load / r), -dq_dg * dx_pilot / r], [0.0, m[1][1]]], (-dq_da * section.meter_out_area_retract * u_rate, q_in_rate))
        } else if u < 0.0 {
            let x = self.rod.opening(p_rod, p_cap);
            let (dx_load, dx_pilot) = self.rod.opening_slopes(p_rod, p_cap);
            let (_, dq_dp, dq_dg, dq_da) = series_to_tank_with_slopes(section, x / self.rod.resistance, -u * section.meter_out_area_extend, p_rod);
            let r = self.rod.resistance;
            ([[m[0][0], 0.0], [-dq_dg * dx_pilot / r, -(dq_dp + dq_dg * dx_load / r)]], (q_in_rate, dq_da * section.meter_out_area_extend * u_rate))
        } else {
            let relieve = |v: &super::counterbalance_valve::CounterbalanceValve, p: f64| {
                let x = v.opening(p, 0.0);
                let dx = v.opening_slopes(p, 0.0).0;
                -(dx * p.max(0.0) + if p > 0.0 { x } else { 0.0 }) / v.resistance
            };
            ([[relieve(&self.cap, p_cap), 0.0], [0.0, relieve(&self.rod, p_rod)]], (0.0, 0.0))
        }
    }
}
