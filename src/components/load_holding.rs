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

#[derive(Clone, Copy, Debug)]
pub struct LoadHolding {
    /// Valve on the cap line (holds compression loads), piloted from the rod line.
    pub cap: CounterbalanceValve,
    /// Valve on the rod line (holds tension loads), piloted from the cap line.
    pub rod: CounterbalanceValve,
}

/// Flow [m³/s] from a chamber at `p` (gauge) through a restriction of conductance `g = x/R`
/// in series with a turbulent orifice to tank (the section's meter-out orifice, `area`).
fn series_to_tank(section: &LsValveSection, g: f64, area: f64, p: f64) -> f64 {
    if p <= 0.0 || g <= 0.0 || area <= 0.0 {
        return 0.0;
    }
    // f(p_m) = g (p − p_m) − Q_orifice(p_m) falls monotonically from g·p at p_m = 0.
    let (mut lo, mut hi) = (0.0, p);
    for _ in 0..60 {
        let pm = 0.5 * (lo + hi);
        if g * (p - pm) > section.orifice.flow(area, pm) {
            lo = pm;
        } else {
            hi = pm;
        }
    }
    g * (p - 0.5 * (lo + hi))
}

impl LoadHolding {
    /// Flows (into cap, into rod) [m³/s] of a section with holding valves at opening `u`
    /// (positive = retract), supply share `share`, chamber pressures.
    pub fn flows(&self, section: &LsValveSection, u: f64, share: f64, p_cap: f64, p_rod: f64) -> (f64, f64) {
        let u = u.clamp(-1.0, 1.0);
        // Meter-in (free flow through the check of the fed line's valve), unchanged.
        let (q_in_cap, q_in_rod) = {
            let (qc, qr) = section.flows(u, share, p_cap, p_rod);
            (qc.max(0.0), qr.max(0.0))
        };
        if u > 0.0 {
            // The rod line is fed (pilot ≈ rod pressure); the cap drains through its valve.
            let x = self.cap.opening(p_cap, p_rod);
            let q = series_to_tank(section, x / self.cap.resistance, u * section.meter_out_area_retract, p_cap);
            (-q, q_in_rod)
        } else if u < 0.0 {
            let x = self.rod.opening(p_rod, p_cap);
            let q = series_to_tank(section, x / self.rod.resistance, -u * section.meter_out_area_extend, p_rod);
            (q_in_cap, -q)
        } else {
            // Neutral: pilots vented; the valves only relieve above their crack pressure.
            (-self.cap.opening(p_cap, 0.0) * p_cap.max(0.0) / self.cap.resistance, -self.rod.opening(p_rod, 0.0) * p_rod.max(0.0) / self.rod.resistance)
        }
    }
}
