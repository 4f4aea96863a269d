//! The seed-001 drive's Jacobian and time rate: hand-written (they pay, see
//! [`PileDrive::jacobian`]) and their exact check by dual numbers through the same `rhs`.

use super::*;

impl PileDrive {
    /// Analytic ∂ṗ/∂p of [`rhs`](Self::rhs) (block diagonal: each pair's valves see only its
    /// own two chambers; the supply share depends on the openings alone). Checked against
    /// central differences over every valve branch in tests/jacobians.rs, and against the
    /// dual-number derivatives of `rhs` ([`jacobian_and_time_rate_derived`]) in
    /// tests/dual_jacobians.rs.
    ///
    /// Kept by hand because it pays (issue 19): the dual-number Jacobian agrees with it to
    /// 3e-14 (normwise, 24,000 sampled states over both circuits and all strategies) but costs
    /// 2.3× its time per call (1377 vs 599 ns) and made the FMU's doStep about 1.5× as
    /// expensive (`bench --quick`, 1 ms: 37–48 vs 27–35 × PassThrough; the limit is 1.3×).
    ///
    /// [`jacobian_and_time_rate_derived`]: Self::jacobian_and_time_rate_derived
    pub fn jacobian(&self, t: f64, p: &SVector<f64, 4>, inp: &DriveInputs, x: [f64; 2], vel: [f64; 2]) -> SMatrix<f64, 4, 4> {
        self.derivatives_at(&self.flows(t, p, inp, x), t, p, x, vel, [0.0; 2]).0
    }

    /// [`jacobian`](Self::jacobian) and the time rate ∂ṗ/∂t along the piston motion
    /// `x' = vel`, `vel' = acc` (the valve opening law, the supply share, the chamber volumes
    /// and their rates), at fixed pressures.
    #[allow(clippy::too_many_arguments)]
    pub fn jacobian_and_time_rate(&self, t: f64, p: &SVector<f64, 4>, inp: &DriveInputs, x: [f64; 2], vel: [f64; 2], acc: [f64; 2]) -> (SMatrix<f64, 4, 4>, SVector<f64, 4>) {
        self.derivatives_at(&self.flows(t, p, inp, x), t, p, x, vel, acc)
    }

    /// [`jacobian_and_time_rate`](Self::jacobian_and_time_rate) from the valve flows `q` at `(t, p)`.
    pub(super) fn derivatives_at(&self, q: &DriveFlows, t: f64, p: &SVector<f64, 4>, x: [f64; 2], vel: [f64; 2], acc: [f64; 2]) -> (SMatrix<f64, 4, 4>, SVector<f64, 4>) {
        let u = q.opening;
        let du = self.opening_rates(t, x, vel);
        let demand = self.valve[0].demand(u[0]) + self.valve[1].demand(u[1]);
        let (share, dshare) = if demand > self.rated_flow {
            let ddemand = self.valve[0].demand_rate(u[0], du[0]) + self.valve[1].demand_rate(u[1], du[1]);
            (self.rated_flow / demand, -self.rated_flow / (demand * demand) * ddemand)
        } else {
            (1.0, 0.0)
        };
        let mut j = SMatrix::<f64, 4, 4>::zeros();
        let mut ft = SVector::<f64, 4>::zeros();
        for i in 0..2 {
            let (ic, ir) = (2 * i, 2 * i + 1);
            let (pc, pr) = (p[ic], p[ir]);
            let (dq, (dqc_t, dqr_t)) = match &self.holding {
                Some(h) => h.flow_derivatives(&self.valve[i], u[i], du[i], share, dshare, pc, pr),
                None => (self.valve[i].flow_slopes(u[i], share, pc, pr), self.valve[i].flow_rates(u[i], du[i], share, dshare, pc, pr)),
            };
            let drelief = |pp: f64| 2.0 * crate::components::smooth_ramp_slope(pp - self.relief.set_pressure, 1e3) / self.relief.resistance;
            let c = &self.cyl[i];
            let xr = self.cos[i] * x[i];
            let vr_ = self.cos[i] * vel[i];
            let (vc, vrod) = (2.0 * c.cap_volume(xr), 2.0 * c.rod_volume(xr));
            let (dvc_dt, dvr_dt) = (2.0 * c.cap_area() * vr_, -2.0 * c.annulus_area() * vr_);
            let (qc_net, qr_net) = (q.cap[i] - q.relief_cap[i], q.rod[i] - q.relief_rod[i]);
            let (sq_c, sp_c) = self.oil.pressure_rate_slopes(pc, vc, qc_net, dvc_dt);
            let (sq_r, sp_r) = self.oil.pressure_rate_slopes(pr, vrod, qr_net, dvr_dt);
            j[(ic, ic)] = sq_c * (dq[0][0] - drelief(pc)) + sp_c;
            j[(ic, ir)] = sq_c * dq[0][1];
            j[(ir, ic)] = sq_r * dq[1][0];
            j[(ir, ir)] = sq_r * (dq[1][1] - drelief(pr)) + sp_r;
            // ṗ = β/V·(q − V'): d/dt = β/V·(q̇ − V'' − (q − V')·V'/V) with V' = ±2A·c·vel
            // inside the stroke (the clamped volume is constant outside), V'' = ±2A·c·acc.
            let inside = xr > 0.0 && xr < c.stroke;
            let (vc_rate, vr_rate) = if inside { (dvc_dt, dvr_dt) } else { (0.0, 0.0) };
            let ac = self.cos[i] * acc[i];
            ft[ic] = sq_c * (dqc_t - 2.0 * c.cap_area() * ac - (qc_net - dvc_dt) * vc_rate / vc);
            ft[ir] = sq_r * (dqr_t + 2.0 * c.annulus_area() * ac - (qr_net - dvr_dt) * vr_rate / vrod);
        }
        (j, ft)
    }

    /// [`jacobian_and_time_rate`](Self::jacobian_and_time_rate) by forward-mode dual numbers
    /// through the same equations as [`rhs`](Self::rhs) (5 directions: 4 pressures, time): the
    /// exact check of the hand-written one.
    #[allow(clippy::too_many_arguments)]
    pub fn jacobian_and_time_rate_derived(&self, t: f64, p: &SVector<f64, 4>, inp: &DriveInputs, x: [f64; 2], vel: [f64; 2], acc: [f64; 2]) -> (SMatrix<f64, 4, 4>, SVector<f64, 4>) {
        let td = dual::var::<5>(t, 4);
        let tau = td - t;
        let xd = [0, 1].map(|i| tau * vel[i] + x[i]);
        let vd = [0, 1].map(|i| tau * acc[i] + vel[i]);
        dual::split_time(&self.rhs(td, &dual::seed::<4, 5>(p), inp, xd, vd))
    }

    /// Time rates of the valve openings ([`openings`](Self::openings)) when the stroke
    /// positions change at the planar velocities `vel`.
    pub fn opening_rates(&self, t: f64, x: [f64; 2], vel: [f64; 2]) -> [f64; 2] {
        if self.strategy == 0 {
            return [0.0; 2];
        }
        [0, 1].map(|i| if self.done[i] { 0.0 } else { self.profile[i].opening_rate(t, self.t_start[i], x[i] - 0.5 * self.done_tol, vel[i]) })
    }

}
