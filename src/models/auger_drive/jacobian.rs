//! The seed-003 drive's Jacobian: hand-written (it pays, see [`AugerDrive::jacobian`]) and
//! its exact check by dual numbers through the same `rhs`.

use super::*;
use crate::components::{smooth_ramp_slope, smooth_unit_slope};

/// Partial derivatives of the pressure rates ([`AugerDrive::jacobian`], by dual numbers).
#[derive(Clone, Copy, Debug)]
pub struct DriveJacobian {
    /// ∂ṗ/∂p
    pub dp: SMatrix<f64, 6, 6>,
    /// ∂ṗ/∂(piston velocity)
    pub dv: SVector<f64, 6>,
    /// ∂ṗ/∂(piston position)
    pub dx: SVector<f64, 6>,
    /// ∂ṗ/∂t at fixed pressures, velocity and position: the directional valve's opening and
    /// closing ramps (zero outside them).
    pub dt: SVector<f64, 6>,
}

impl AugerDrive {
    /// d/dt of [`close_factor`](Self::close_factor) (one-sided at the ramp ends, like a
    /// forward difference), for the hand-written [`jacobian`](Self::jacobian).
    fn close_factor_rate(&self, t: f64) -> f64 {
        let (open, open_rate) = if self.open_time > 0.0 {
            let s = (t - self.start_time) / self.open_time;
            if (0.0..1.0).contains(&s) { (s, 1.0 / self.open_time) } else { (s.clamp(0.0, 1.0), 0.0) }
        } else {
            (1.0, 0.0)
        };
        if self.close_start.is_nan() {
            return open_rate;
        }
        let s = (t - self.close_start) / self.close_time;
        let (close, close_rate) = if (0.0..1.0).contains(&s) { (1.0 - s, -1.0 / self.close_time) } else { (1.0 - s.clamp(0.0, 1.0), 0.0) };
        open_rate * close + open * close_rate
    }
    /// Analytic partial derivatives of [`rhs`](Self::rhs) with respect to the oil states at
    /// time `t` (eq. 16–22 differentiated flow by flow; no finite differences).
    ///
    /// Kept by hand because it pays (issue 19): the dual-number Jacobian
    /// [`jacobian_derived`](Self::jacobian_derived) of the same `rhs` agrees with it to
    /// 4e-15 (largest entry-wise relative difference over 20,000 sampled states, all valve
    /// regimes; tests/dual_jacobians.rs asserts 1e-12), but costs 2–4× its time per call (644
    /// vs 340 ns) and made the FMU's doStep 1.5× as expensive (`bench --quick`: 48.5 vs 24–35 ×
    /// PassThrough, the limit is 1.3×).
    pub fn jacobian(&self, t: f64, psi: &SVector<f64, 6>, inp: &DriveInputs, x: f64) -> DriveJacobian {
        let q = self.flows(t, psi, inp);
        let p = &self.pressures_of(psi);
        let sp = self.pressure_slopes(psi);
        let o = q.opening;
        let (up, un) = (o.max(0.0), (-o).max(0.0));
        let orf = &self.valve.orifice;
        let g_in = orf.flow_slope(self.valve.inlet_area * up, p[0] - p[1]);
        let g_out = orf.flow_slope(self.valve.outlet_area * up, p[4] - p[5]);
        let g_pb = orf.flow_slope(self.valve.inlet_area * un, p[0] - p[4]);
        let g_at = orf.flow_slope(self.valve.outlet_area * un, p[1] - p[5]);
        let g_leak = 1.0 / self.pump.leakage_resistance;
        let g_rel = smooth_ramp_slope(p[0] - self.unloading.set_pressure, 1e3) / self.unloading.resistance;
        let g_cv = smooth_ramp_slope(p[1] - p[2] - self.check.cracking_pressure, 1e3) / self.check.resistance;
        // counterbalance valve: x(p4 + a·p2)·(p4 − p5)/R − check(p5 → p4)
        let cbv = &self.cbv;
        let z = (p[3] + cbv.pilot_ratio * p[1] - cbv.crack_pressure) / cbv.opening_band;
        let xo = cbv.opening(p[3], p[1]);
        let dxo = smooth_unit_slope(z, 0.02) / cbv.opening_band;
        let g_cbck = smooth_ramp_slope(p[4] - p[3] - cbv.check.cracking_pressure, 1e3) / cbv.check.resistance;
        let d_cbv_p4 = dxo * (p[3] - p[4]) / cbv.resistance + xo / cbv.resistance + g_cbck;
        let d_cbv_p5 = -xo / cbv.resistance - g_cbck;
        let d_cbv_p2 = cbv.pilot_ratio * dxo * (p[3] - p[4]) / cbv.resistance;
        let g_fil = 1.0 / self.filter_resistance;
        // ∂(net flow into volume i)/∂p_j
        let mut gq = SMatrix::<f64, 6, 6>::zeros();
        gq[(0, 0)] = -g_leak - g_rel - g_in - g_pb;
        gq[(0, 1)] = g_in;
        gq[(0, 4)] = g_pb;
        gq[(1, 0)] = g_in;
        gq[(1, 1)] = -g_in - g_cv - g_at;
        gq[(1, 2)] = g_cv;
        gq[(1, 5)] = g_at;
        gq[(2, 1)] = g_cv;
        gq[(2, 2)] = -g_cv;
        gq[(3, 1)] = -d_cbv_p2;
        gq[(3, 3)] = -d_cbv_p4;
        gq[(3, 4)] = -d_cbv_p5;
        gq[(4, 0)] = g_pb;
        gq[(4, 1)] = d_cbv_p2;
        gq[(4, 3)] = d_cbv_p4;
        gq[(4, 4)] = d_cbv_p5 - g_out - g_pb;
        gq[(4, 5)] = g_out;
        gq[(5, 1)] = g_at;
        gq[(5, 4)] = g_out;
        gq[(5, 5)] = -g_out - g_at - g_fil;
        let v = inp.velocity;
        let [v1, v2, v5, v6] = self.pipe_volumes;
        let a_cap = self.cyl.cap_area();
        let a_ann = self.cyl.annulus_area();
        let (vcap, vrod) = (self.cyl.cap_volume(x), self.cyl.rod_volume(x));
        let vols = [v1, v2, vcap, vrod, v5, v6];
        let net = [
            q.pump - q.leakage - q.relief - q.inlet - q.p_to_b,
            q.inlet - q.check - q.a_to_t,
            q.check,
            -q.counterbalance,
            q.counterbalance - q.outlet + q.p_to_b,
            q.outlet + q.a_to_t - q.filter,
        ];
        let dvdt = [0.0, 0.0, a_cap * v, -a_ann * v, 0.0, 0.0];
        let mut dp = SMatrix::<f64, 6, 6>::zeros();
        let mut dv = SVector::<f64, 6>::zeros();
        let mut dx = SVector::<f64, 6>::zeros();
        let mut dt = SVector::<f64, 6>::zeros();
        // Opening ramp (u > 0 only): the orifice flows are proportional to the area, so
        // ∂(P→A)/∂opening = Q(full inlet area), ∂(B→T)/∂opening = Q(full outlet area).
        let u = inp.command.clamp(-1.0, 1.0);
        let opening_rate = if u > 0.0 { u * self.close_factor_rate(t) } else { 0.0 };
        let dnet_dt = if opening_rate != 0.0 {
            let q_in = orf.flow(self.valve.inlet_area, p[0] - p[1]) * opening_rate;
            let q_out = orf.flow(self.valve.outlet_area, p[4] - p[5]) * opening_rate;
            [-q_in, q_in, 0.0, 0.0, -q_out, q_out]
        } else {
            [0.0; 6]
        };
        let inside = x > 0.0 && x < self.cyl.stroke;
        for i in 0..6 {
            let (a, b) = self.oil.state_rate_slopes(psi[i], vols[i], net[i], dvdt[i]);
            dt[i] = a * dnet_dt[i];
            for j in 0..6 {
                dp[(i, j)] = a * gq[(i, j)] * sp[j];
            }
            dp[(i, i)] += b;
            // ∂/∂V of β·s/V·(ΣQ − V') (the cavity part does not depend on V)
            let dvol = -self.oil.bulk_modulus * sp[i] / (vols[i] * vols[i]) * (net[i] - dvdt[i]);
            if i == 2 {
                dv[i] = -a * a_cap;
                if inside {
                    dx[i] = dvol * a_cap;
                }
            } else if i == 3 {
                dv[i] = a * a_ann;
                if inside {
                    dx[i] = -dvol * a_ann;
                }
            }
        }
        DriveJacobian { dp, dv, dx, dt }
    }

    /// Partial derivatives of [`rhs`](Self::rhs) by the oil states, the piston velocity and
    /// position and time, at time `t` (forward-mode dual numbers through the same equations):
    /// the exact check of the hand-written [`jacobian`](Self::jacobian).
    pub fn jacobian_derived(&self, t: f64, psi: &SVector<f64, 6>, inp: &DriveInputs, x: f64) -> DriveJacobian {
        let r = self.rhs_with(dual::var::<9>(t, 8), &dual::seed::<6, 9>(psi), dual::var(inp.velocity, 6), dual::var(x, 7), inp);
        let d = dual::derivatives(&r);
        DriveJacobian { dp: d.fixed_view::<6, 6>(0, 0).into_owned(), dv: d.column(6).into_owned(), dx: d.column(7).into_owned(), dt: d.column(8).into_owned() }
    }

}
