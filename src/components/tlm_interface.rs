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
    /// The coupling of `interface.mode`: 0 = force/velocity ports (no line), 1 = TLM ports
    /// through a line of impedance `Zc`.
    pub fn for_mode(mode: i32, impedance: f64) -> Result<Option<TlmLine>, String> {
        match mode {
            0 => Ok(None),
            1 => Ok(Some(TlmLine { impedance })),
            m => Err(format!("interface.mode = {} is not 0 (force/velocity) or 1 (TLM)", m)),
        }
    }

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
