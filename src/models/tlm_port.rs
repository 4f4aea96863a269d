//! The TLM port block of a variable table, written once for the drive end and once for the
//! mechanics end of a cylinder coupled through a delay line
//! ([`TlmLine`](crate::components::tlm_interface::TlmLine)). Each block is five variables with
//! consecutive value references, in this order: `interface.mode`, `tlm.impedance`, the wave
//! received, the wave sent, and the coupling quantity the model actually uses. A model splices
//! one in as a single [`variables!`](crate::variables) entry:
//!
//! ```ignore
//! [MODE, TLM_ZC, WAVE_IN, WAVE_OUT, INTERFACE_VELOCITY]: tlm_port::drive(P),
//! ```
//!
//! `depends` lists the inputs the wave sent and the coupling quantity depend on directly: the
//! plain coupling input and the wave received.

use crate::fmi::vars::Var;

/// Default characteristic impedance `Zc` [N·s/m]; both ends must use the same value.
const IMPEDANCE: f64 = 3e6;

/// Drive end (the piston): receives `tlm.wave_to_drive`, sends `tlm.wave_to_mechanics`, and
/// reports the piston velocity it uses as `interface.velocity`.
pub const fn drive(first: u32, depends: &'static [u32]) -> [Var; 5] {
    [
        Var::int_param(first, "interface.mode", 0, "Coupling ports: 0 = force/velocity (input cylinder.velocity; tlm.wave_to_drive is ignored), 1 = TLM delay line (input tlm.wave_to_drive, piston velocity from the line; cylinder.velocity is ignored)").range(0.0, 1.0),
        Var::param(first + 1, "tlm.impedance", IMPEDANCE, "N.s/m", "Characteristic impedance Zc of the TLM line (interface.mode = 1); must equal the mechanics'").positive(),
        Var::input(first + 2, "tlm.wave_to_drive", 0.0, "N", "TLM wave c_d = F_m - Zc*v_m sent by the mechanics, delayed by the master (used in interface.mode = 1)").display("kN"),
        Var::output(first + 3, "tlm.wave_to_mechanics", "N", "TLM wave a = F_d + Zc*v_d sent towards the mechanics (v_d: interface.velocity)").display("kN").depends(depends),
        Var::output(first + 4, "interface.velocity", "m/s", "Piston velocity the drive actually uses: cylinder.velocity (mode 0) or (A_cap*p3 - A_ann*p4 - tlm.wave_to_drive)/(Zc + r_f) (mode 1)").display("mm/s").depends(depends),
    ]
}

/// Mechanics end (the cylinder eye): receives `tlm.wave_to_mechanics`, sends
/// `tlm.wave_to_drive`, and reports the cylinder force it is driven with as `interface.force`.
pub const fn mechanics(first: u32, depends: &'static [u32]) -> [Var; 5] {
    [
        Var::int_param(first, "interface.mode", 0, "Coupling ports: 0 = force/velocity (input cylinder.force; tlm.wave_to_mechanics is ignored), 1 = TLM delay line (input tlm.wave_to_mechanics, force = wave - Zc*velocity; cylinder.force is ignored)").range(0.0, 1.0),
        Var::param(first + 1, "tlm.impedance", IMPEDANCE, "N.s/m", "Characteristic impedance Zc of the TLM line (interface.mode = 1); must equal the drive's").positive(),
        Var::input(first + 2, "tlm.wave_to_mechanics", 0.0, "N", "TLM wave c_m = F_d + Zc*v_d sent by the drive, delayed by the master (used in interface.mode = 1)").display("kN"),
        Var::output(first + 3, "tlm.wave_to_drive", "N", "TLM wave b = F_m - Zc*v_m sent towards the drive (F_m: interface.force)").display("kN").depends(depends),
        Var::output(first + 4, "interface.force", "N", "Cylinder force the boom is actually driven with: cylinder.force (mode 0) or tlm.wave_to_mechanics - Zc*cylinder.velocity (mode 1)").display("kN").depends(depends),
    ]
}
