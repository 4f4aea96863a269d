//! Regulator unit of the seed-002 variable pump (seed 002, Section 4.2, Fig. 5, eq. 35–40): a
//! 4/3 control valve with lap x0 at supply ps feeds the two chambers a, b of a spring-centred
//! regulator cylinder whose stroke xs sets the pump displacement.
//!
//! * spool, eq. 35: `mv·ẍv = fR − dv·ẋv − cv·xv`;
//! * valve flows, eq. 36 (`Bv/2·(x ± x0 + |x ± x0|) = Bv·max(0, x0 ± xv)`, x0 > 0 an underlap,
//!   so pa = pb = ps/2 at neutral as in the seed's Fig. 12):
//!   `Q1 = Bv·max(0, x0+xv)·√(ps−pa)` (P→a), `Q2 = Bv·max(0, x0−xv)·√pa` (a→T),
//!   `Q3 = Bv·max(0, x0+xv)·√pb` (b→T), `Q4 = Bv·max(0, x0−xv)·√(ps−pb)` (P→b),
//!   signed square roots, regularised to laminar below 0.1 bar;
//! * chambers, eq. 37–38: `ṗa = E/va·(Q1 − Q2 − As·ẋs)`, `ṗb = E/vb·(Q4 − Q3 + As·ẋs)`,
//!   `va = vm + As·xs`, `vb = vm − As·xs`;
//! * piston, eq. 39: `ms·ẍs = (pa − pb)·As − ds·ẋs − cs·xs − f0·sign(xs)` (centring spring with
//!   preload f0; sign smoothed by tanh over 0.1 mm), plus an optional end stop at ±x_stop (the
//!   swash-plate limit x1max, off in the seed).

use crate::portable_math::PortableMath;
use super::end_stop::EndStop;
use super::{smooth_ramp, smooth_ramp_slope};
use crate::dual::Real;
use super::hydrostatic_loop::CAVITATION_PRESSURE;
use super::volume::Volume;

#[derive(Clone, Copy, Debug)]
pub struct RegulatorUnit {
    pub supply_pressure: f64,
    /// Flow coefficient Bv [m²/(s·√Pa)] (flow = Bv·opening[m]·√Δp).
    pub flow_coefficient: f64,
    /// Lap x0 [m] (> 0: underlap).
    pub lap: f64,
    pub spool_mass: f64,
    pub spool_stiffness: f64,
    pub spool_damping: f64,
    pub piston_area: f64,
    /// Chamber volume at xs = 0, vm [m³].
    pub chamber_volume: f64,
    pub piston_mass: f64,
    pub spring_stiffness: f64,
    pub spring_preload: f64,
    pub piston_damping: f64,
    pub bulk_modulus: f64,
    /// Stroke limit (swash-plate stop) and its contact law; `None` = unclamped (seed).
    pub stop: Option<(f64, EndStop)>,
}

/// State `[xs, ẋs, pa, pb, xv, ẋv]`.
pub type RegulatorState = [f64; 6];

#[derive(Clone, Copy, Debug, Default)]
pub struct RegulatorFlows<T = f64> {
    pub q1: T,
    pub q2: T,
    pub q3: T,
    pub q4: T,
    pub stop_force: T,
}

#[inline]
fn signed_sqrt<T: Real>(dp: T) -> T {
    const P_LAM: f64 = 1e4;
    dp / (dp * dp + P_LAM * P_LAM).sqrt().sqrt()
}

/// d/d(dp) of [`signed_sqrt`]: u^(−1/4)·(1 − dp²/(2u)), u = dp² + P_lam².
#[inline]
fn signed_sqrt_slope(dp: f64) -> f64 {
    const P_LAM: f64 = 1e4;
    let u = dp * dp + P_LAM * P_LAM;
    (1.0 - dp * dp / (2.0 * u)) / u.sqrt().sqrt()
}

impl RegulatorUnit {
    pub fn flows<T: Real>(&self, s: &[T; 6]) -> RegulatorFlows<T> {
        let [xs, vs, pa, pb, xv, _] = *s;
        let open_p = smooth_ramp(T::c(self.lap) + xv, 1e-6);
        let open_n = smooth_ramp(T::c(self.lap) - xv, 1e-6);
        let bv = self.flow_coefficient;
        let ps = self.supply_pressure;
        let stop_force = match self.stop {
            Some((lim, es)) => es.force(xs - lim, vs) - es.force(-xs - lim, -vs),
            None => T::c(0.0),
        };
        RegulatorFlows {
            q1: open_p * bv * signed_sqrt(T::c(ps) - pa),
            q2: open_n * bv * signed_sqrt(pa),
            q3: open_p * bv * signed_sqrt(pb),
            q4: open_n * bv * signed_sqrt(T::c(ps) - pb),
            stop_force,
        }
    }

    /// State derivative under the regulating force `f_r` [N].
    pub fn rates<T: Real>(&self, s: &[T; 6], f_r: T) -> [T; 6] {
        let [xs, vs, pa, pb, xv, vv] = *s;
        let q = self.flows(s);
        let a = self.piston_area;
        let va = T::c(self.chamber_volume) + xs * a;
        let vb = T::c(self.chamber_volume) - xs * a;
        let spring = xs * self.spring_stiffness + (xs / 1e-4).libm_tanh() * self.spring_preload;
        let oil = Volume { bulk_modulus: self.bulk_modulus, cavitation_pressure: CAVITATION_PRESSURE };
        [
            vs,
            ((pa - pb) * a - vs * self.piston_damping - spring - q.stop_force) / self.piston_mass,
            // chamber continuity with the cavitation limit of an oil volume (absolute zero)
            oil.pressure_rate(pa, va, q.q1 - q.q2, vs * a),
            oil.pressure_rate(pb, vb, q.q4 - q.q3, vs * -a),
            vv,
            (f_r - vv * self.spool_damping - xv * self.spool_stiffness) / self.spool_mass,
        ]
    }

    /// Neutral chamber pressure (both chambers) with the spool centred: ps/2 for equal openings.
    pub fn neutral_pressure(&self) -> f64 {
        0.5 * self.supply_pressure
    }

    /// Jacobian of [`rates`](Self::rates): `j[r][c] = ∂rate_r/∂state_c` over the state
    /// `[xs, ẋs, pa, pb, xv, ẋv]`, and `∂rate/∂f_r` (only the spool row: 1/mv).
    pub fn rates_jacobian(&self, s: &RegulatorState) -> ([[f64; 6]; 6], [f64; 6]) {
        let [xs, vs, pa, pb, xv, _] = *s;
        let q = self.flows(s);
        let (bv, ps, a) = (self.flow_coefficient, self.supply_pressure, self.piston_area);
        let open_p = smooth_ramp(self.lap + xv, 1e-6);
        let open_n = smooth_ramp(self.lap - xv, 1e-6);
        let dop = smooth_ramp_slope(self.lap + xv, 1e-6); // ∂open_p/∂xv
        let don = -smooth_ramp_slope(self.lap - xv, 1e-6); // ∂open_n/∂xv
        // ∂q/∂xv and ∂q/∂p of the four valve flows
        let q1_x = bv * dop * signed_sqrt(ps - pa);
        let q2_x = bv * don * signed_sqrt(pa);
        let q3_x = bv * dop * signed_sqrt(pb);
        let q4_x = bv * don * signed_sqrt(ps - pb);
        let q1_pa = -bv * open_p * signed_sqrt_slope(ps - pa);
        let q2_pa = bv * open_n * signed_sqrt_slope(pa);
        let q3_pb = bv * open_p * signed_sqrt_slope(pb);
        let q4_pb = -bv * open_n * signed_sqrt_slope(ps - pb);
        let (stop_x, stop_v) = match self.stop {
            Some((lim, es)) => {
                let (k1, c1) = es.force_slopes(xs - lim, vs);
                let (k2, c2) = es.force_slopes(-xs - lim, -vs);
                (k1 + k2, c1 + c2)
            }
            None => (0.0, 0.0),
        };
        let th = (xs / 1e-4).libm_tanh();
        let spring_x = self.spring_stiffness + self.spring_preload * (1.0 - th * th) / 1e-4;
        let va = self.chamber_volume + a * xs;
        let vb = self.chamber_volume - a * xs;
        let oil = Volume { bulk_modulus: self.bulk_modulus, cavitation_pressure: CAVITATION_PRESSURE };
        let ra = oil.pressure_rate(pa, va, q.q1 - q.q2, a * vs);
        let rb = oil.pressure_rate(pb, vb, q.q4 - q.q3, -a * vs);
        let (ga, ga_p) = oil.pressure_rate_slopes(pa, va, q.q1 - q.q2, a * vs);
        let (gb, gb_p) = oil.pressure_rate_slopes(pb, vb, q.q4 - q.q3, -a * vs);
        let (mk, mv) = (self.piston_mass, self.spool_mass);
        let j = [
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [-(spring_x + stop_x) / mk, -(self.piston_damping + stop_v) / mk, a / mk, -a / mk, 0.0, 0.0],
            // ṗa = β/va·(q1 − q2 − a ẋs): ∂/∂va = −ṗa/va
            [-ra / va * a, -ga * a, ga * (q1_pa - q2_pa) + ga_p, 0.0, ga * (q1_x - q2_x), 0.0],
            [rb / vb * a, gb * a, 0.0, gb * (q4_pb - q3_pb) + gb_p, gb * (q4_x - q3_x), 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, 0.0, -self.spool_stiffness / mv, -self.spool_damping / mv],
        ];
        (j, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0 / mv])
    }
}
