//! Bilateral delay line (transmission-line modelling, TLM) between the drive's piston and the
//! mechanics' cylinder eye, in the manner of Hopsan's `MechanicInterfaceTLM` (Krus, "Robust
//! modelling using bi-lateral delay lines"): the two FMUs no longer exchange force and velocity,
//! but wave variables that travel through a lossless line with characteristic impedance `Zc`
//! [N·s/m] and delay `T` (the master passes them with a delay of one communication step).
//!
//! Signs. Both ends use the cylinder's convention: force `F` positive pushing, velocity `v`
//! positive extending. Think of the line as a short rod between the piston (end 1, the drive)
//! and the boom eye (end 2, the mechanics). The velocity *into* the line is `+v_d` at the drive
//! end and `−v_m` at the mechanics end, and Hopsan's boundary equation `F = c + Zc·q` (q into
//! the line) gives, with `a` the wave the drive sends and `b` the wave the mechanics sends:
//!
//! * drive end:      `F_d(t) = c_d(t) + Zc·v_d(t)`, `c_d(t) = b(t − T)`, `b = F_m − Zc·v_m`;
//! * mechanics end:  `F_m(t) = c_m(t) − Zc·v_m(t)`, `c_m(t) = a(t − T)`, `a = F_d + Zc·v_d`.
//!
//! In steady motion (`F_d = F_m = F`, `v_d = v_m = v`) both reduce to the same force:
//! `c_m − Zc·v = F + Zc·v − Zc·v = F`. Each side sees the other only through a wave delayed by
//! `T` plus a damper `Zc` of its own: the coupling is passive, hence stable at any step.
//!
//! Energy. The power into the line at the drive end minus the power out at the mechanics end is
//! `F_d·v_d − F_m·v_m = [a(t)² − a(t−T)² + b(t)² − b(t−T)²] / (4·Zc)`, the rate of the energy
//! `E(t) = ∫_{t−T}^{t} (a² + b²) ds / (4·Zc)` travelling in the line: the interface creates no
//! energy, it only stores what is in flight (bounded by `T·max(a² + b²)/(4·Zc)`).
//!
//! Parasitics. A line of impedance `Zc` and delay `T` behaves like a spring of stiffness `Zc/T`
//! in series with the cylinder and a mass `Zc·T` on the rod; with `T` = the communication step
//! both vanish linearly with the step, and `Zc` near `√(k_h·m_eff)` (hydraulic stiffness,
//! boom inertia reduced to the piston) balances them.

/// Prefix of the wave ports (`tlm.wave_to_drive`, `tlm.wave_to_mechanics`, `tlm.impedance`).
use crate::dual::Real;

pub const PORT_PREFIX: &str = "tlm.";

/// Is `name` a TLM port? Such ports are connected through a delay-line master (one step of
/// delay, both FMUs in `interface.mode` 1), never by direct name matching: every name-matching
/// wiring (SSP connections, the native master) leaves them out through this one test.
#[inline]
pub fn is_tlm_port(name: &str) -> bool {
    name.starts_with(PORT_PREFIX)
}

/// The lossless line between the two FMUs.
#[derive(Clone, Copy, Debug)]
pub struct TlmLine {
    /// Characteristic impedance `Zc` [N·s/m].
    pub impedance: f64,
}

impl TlmLine {
    /// Force of the line on the boom eye: `F_m = c_m − Zc·v_m` (the mechanics solves this
    /// together with its equation of motion, implicitly inside its step).
    #[inline]
    pub fn mechanics_force<T: Real>(&self, wave_in: T, velocity: T) -> T {
        wave_in - velocity * self.impedance
    }

    /// Wave the mechanics end sends towards the drive: `b = F_m − Zc·v_m`.
    #[inline]
    pub fn wave_from_mechanics(&self, force: f64, velocity: f64) -> f64 {
        force - self.impedance * velocity
    }

    /// Piston velocity at the drive end. The piston is massless: the chamber force
    /// `A_cap·p3 − A_ann·p4` minus the friction `r_f·v` equals the line force `c_d + Zc·v`, so
    /// `v_d = (F_chamber − c_d) / (Zc + r_f)` (seed 003, eq. 19, with the line as the load).
    #[inline]
    pub fn drive_velocity<T: Real>(&self, chamber_force: T, friction: f64, wave_in: T) -> T {
        (chamber_force - wave_in) / (self.impedance + friction)
    }

    /// Wave the drive end sends towards the mechanics: `a = F_d + Zc·v_d`.
    #[inline]
    pub fn wave_from_drive(&self, force: f64, velocity: f64) -> f64 {
        force + self.impedance * velocity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_motion_passes_force_and_velocity_unchanged() {
        let l = TlmLine { impedance: 3e6 };
        let (f, v, rf) = (2.9e5, 0.008, 1.5e5);
        let a = l.wave_from_drive(f, v);
        assert!((l.mechanics_force(a, v) - f).abs() < 1e-9 * f);
        let b = l.wave_from_mechanics(f, v);
        // the drive's piston with chamber force F + r_f v against the wave b moves at v
        let vd = l.drive_velocity(f + rf * v, rf, b);
        assert!((vd - v).abs() < 1e-12);
        assert!((b + l.impedance * vd - f).abs() < 1e-9 * f);
    }

    #[test]
    fn power_balance_is_the_change_of_the_waves_in_flight() {
        let l = TlmLine { impedance: 2e6 };
        let (fd, vd, fm, vm) = (3.1e5, 0.011, 2.7e5, 0.004);
        let (a_old, b_old) = (l.wave_from_drive(fd, vd), l.wave_from_mechanics(fm, vm));
        // the other ends receive the old waves
        let fd2_c = b_old; // c_d
        let vd2 = 0.009;
        let fd2 = fd2_c + l.impedance * vd2;
        let vm2 = 0.006;
        let fm2 = l.mechanics_force(a_old, vm2);
        let a_new = l.wave_from_drive(fd2, vd2);
        let b_new = l.wave_from_mechanics(fm2, vm2);
        let lhs = fd2 * vd2 - fm2 * vm2;
        let rhs = (a_new * a_new - a_old * a_old + b_new * b_new - b_old * b_old) / (4.0 * l.impedance);
        assert!((lhs - rhs).abs() < 1e-9 * lhs.abs().max(1.0), "{} vs {}", lhs, rhs);
    }
}
