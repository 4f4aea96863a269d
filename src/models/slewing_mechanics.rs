//! Seed 002 mechanics FMU: slewing superstructure of a hydraulic mobile crane with a flexible
//! 96 m boom and a load swinging on the hoist rope (Sun & Kleeberger 2003, Sections 3 and 6,
//! Table 1). Input: hydraulic-motor torque; output: motor speed (gear ratio i).
//!
//! Generalised coordinates in the floating frame of the superstructure (seed eq. 50): slewing
//! angle φ; lateral (out-of-luffing-plane, body yy) nodal displacements q of the boom, a
//! cantilever of n Timoshenko elements clamped at the boom foot; the load position (x, y, z) in
//! the body frame (x radial, y tangential = yy, z up). Lagrange's equations (seed eq. 22) from
//!
//! `T = ½J_sΩ² + ½q̇ᵀMq̇ + Ω·cᵀq̇ + ½Ω²(J_b + qᵀMq) + ½m[(ẋ−Ωy)² + (ẏ+Ωx)² + ż²]`,
//! `V = ½qᵀKq + m·g·z + V_rope(|p_load − p_tip(q)|)`,
//!
//! with `c = ∫μ·r·N ds` and `J_b = ∫μ·r² ds` (r = distance of the boom axis from the slewing
//! axis), give
//!
//! * `M·q̈ + c·α = −Kq + Ω²Mq + f_rope`,
//! * `m(ẍ − αy − 2Ωẏ − Ω²x) = F_x`, `m(ÿ + αx + 2Ωẋ − Ω²y) = F_y`, `m·z̈ = F_z − m·g`,
//! * `(J_s + J_b + qᵀMq + m(x²+y²))·α + cᵀq̈ + m(xÿ − yẍ) + 2Ω(qᵀMq̇ + m(xẋ + yẏ)) = i·M2`.
//!
//! The load rows and the boom rows are eliminated analytically, so each right-hand side needs
//! one banded solve with the (constant) mass matrix. The boom's in-plane (luffing-plane)
//! deflection decouples from slewing in this linear theory: its static state (pinned foot, one
//! tie truss to the mast head, boom weight and load; `components::tied_boom`) is solved before
//! the run and sets the boom angle for the loaded radius, the tip position and the deflected
//! radius profile of the lateral problem; the in-plane DOFs are not integrated. Optional:
//! geometric stiffness of the static boom compression and the tie's string stiffness in the
//! lateral problem. Damping is neglected as in the seed (optional stiffness-proportional boom
//! damping). The integrator uses an analytic Jacobian with a bordered-banded solve (`JacWs`).
//!
//! Kinematic forcing (seed Fig. 7–9): with `forcing.enabled` the slewing motion follows a
//! trapezoidal speed profile instead of the motor torque, and `slewing.required_torque` reports
//! the motor torque that this motion needs.
//!
//! Layout: this file holds the variable table, the FMU description, the state, the outputs and
//! the FMI step; the physics is in `slewing_mechanics/`: `equations.rs` (superstructure, lateral
//! boom and load on the rope: the right-hand side and the invariants), `setup.rs` (in-plane tied
//! boom statics, lateral cantilever, inertias, rope; the initial equilibrium), `jacobian.rs`
//! (structured Jacobian with the bordered-banded solve).

use crate::portable_math::PortableMath;
use crate::fmi::model::{Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::fmi::vars::Var;
use crate::solver::Rosenbrock23Dyn;
use nalgebra::DVector;

mod equations;
mod jacobian;
mod setup;

pub use equations::{Diag, System};
use equations::Scratch;
use jacobian::{JacWs, Structured};

pub mod vr {
    pub const TIME: u32 = 0;
    pub const TORQUE: u32 = 1;
    pub const TIP_FORCE: u32 = 2;
    pub const MOTOR_SPEED: u32 = 3;
    pub const ANGLE: u32 = 4;
    pub const SPEED: u32 = 5;
    pub const ACCEL: u32 = 6;
    pub const TIP_DISP: u32 = 7;
    pub const TIP_VEL: u32 = 8;
    pub const SWING_T: u32 = 9;
    pub const SWING_R: u32 = 10;
    pub const SWING_ANGLE_T: u32 = 11;
    pub const SWING_ANGLE_R: u32 = 12;
    pub const ROPE_FORCE: u32 = 13;
    pub const REQ_TORQUE: u32 = 14;
    pub const ENERGY: u32 = 15;
    pub const MOMENTUM: u32 = 16;
    pub const LOAD_HEIGHT: u32 = 17;
    pub const BOOM_LENGTH: u32 = 18;
    pub const BOOM_MU: u32 = 19;
    pub const BOOM_I: u32 = 20;
    pub const BOOM_AS: u32 = 21;
    pub const BOOM_E: u32 = 22;
    pub const BOOM_G: u32 = 23;
    pub const ELEMENTS: u32 = 24;
    pub const FOOT_R: u32 = 25;
    pub const FOOT_H: u32 = 26;
    pub const LOAD_RADIUS: u32 = 27;
    pub const BOOM_DAMP: u32 = 28;
    pub const SUPER_M: u32 = 29;
    pub const SUPER_RG: u32 = 30;
    pub const CW_M: u32 = 31;
    pub const CW_R: u32 = 32;
    pub const LOAD_M: u32 = 33;
    pub const HOOK_M: u32 = 34;
    pub const ROPE_L: u32 = 35;
    pub const ROPE_A: u32 = 36;
    pub const ROPE_E: u32 = 37;
    pub const ROPE_D: u32 = 38;
    pub const GEAR: u32 = 39;
    pub const GRAVITY: u32 = 40;
    pub const OFFSET_R: u32 = 41;
    pub const OFFSET_T: u32 = 42;
    pub const FORCING: u32 = 43;
    pub const F_SPEED: u32 = 44;
    pub const F_RAMP: u32 = 45;
    pub const F_START: u32 = 46;
    pub const F_BRAKE: u32 = 47;
    pub const RTOL: u32 = 48;
    pub const J_SUPER: u32 = 49;
    pub const J_BOOM: u32 = 50;
    pub const PEND_L: u32 = 51;
    pub const TIP_H: u32 = 52;
    pub const J_TOTAL: u32 = 53;
    pub const BOOM_I_IN: u32 = 54;
    pub const BOOM_AS_IN: u32 = 55;
    pub const BOOM_A: u32 = 56;
    pub const TIE_A: u32 = 57;
    pub const TIE_E: u32 = 58;
    pub const MAST_R: u32 = 59;
    pub const MAST_H: u32 = 60;
    pub const TIE_F: u32 = 61;
    pub const TIE_L: u32 = 62;
    pub const INPLANE_TIP: u32 = 63;
    pub const BOOM_ANGLE: u32 = 64;
    pub const INPLANE_FREQ: u32 = 65;
    pub const LATERAL_FREQ: u32 = 66;
    pub const TIP_R_STATIC: u32 = 67;
    pub const STRUCTURED: u32 = 68;
    pub const GEOM: u32 = 69;
    pub const BOOM_N_FOOT: u32 = 70;
}

/// Direct feedthrough of the loads (through the accelerations of the right-hand side).
const LOADS: &[u32] = &[vr::TORQUE, vr::TIP_FORCE];

pub static VARIABLES: &[Var] = &[
    Var::time(vr::TIME),
    Var::input(vr::TORQUE, "motor.torque", 0.0, "N.m", "Torque of the hydraulic slewing motor on its shaft, positive driving the slewing angle positive; from the drive FMU (acts on the superstructure as i times this, gear efficiency 1)"),
    Var::input(vr::TIP_FORCE, "boom.tip_force", 0.0, "N", "External lateral force at the boom tip in body direction yy (e.g. wind; 0 in the seed scenario; used by the static-deflection test)").display("kN"),
    Var::output(vr::MOTOR_SPEED, "motor.speed", "rad/s", "Hydraulic-motor shaft speed = i x slewing speed (to the drive FMU)").display("rpm"),
    Var::output(vr::ANGLE, "slewing.angle", "rad", "Slewing angle of the superstructure about the vertical axis").display("deg"),
    Var::output(vr::SPEED, "slewing.speed", "rad/s", "Slewing speed of the superstructure").display("rpm"),
    Var::output(vr::ACCEL, "slewing.acceleration", "rad/s2", "Slewing acceleration of the superstructure").depends(LOADS),
    Var::output(vr::TIP_DISP, "boom.tip_displacement", "m", "Elastic lateral displacement of the boom tip in body direction yy (seed Fig. 8 quantity), positive in the slewing direction").display("mm"),
    Var::output(vr::TIP_VEL, "boom.tip_velocity", "m/s", "Rate of the elastic lateral tip displacement").display("mm/s"),
    Var::output(vr::SWING_T, "load.swing_tangential", "m", "Horizontal offset of the load from the boom tip in body direction yy (tangential swing)").display("mm"),
    Var::output(vr::SWING_R, "load.swing_radial", "m", "Horizontal offset of the load from the boom tip in body direction xx (radial swing, outwards positive)").display("mm"),
    Var::output(vr::SWING_ANGLE_T, "load.swing_angle_tangential", "rad", "Tangential rope angle from the vertical").display("deg"),
    Var::output(vr::SWING_ANGLE_R, "load.swing_angle_radial", "rad", "Radial rope angle from the vertical").display("deg"),
    Var::output(vr::ROPE_FORCE, "rope.force", "N", "Hoist-rope tension").display("kN"),
    Var::output(vr::REQ_TORQUE, "slewing.required_torque", "N.m", "Motor torque that the current motion needs (kinematic forcing: the torque the imposed profile requires; driven: equals motor.torque)").depends(LOADS),
    Var::output(vr::ENERGY, "mechanics.energy", "J", "Kinetic plus potential energy (elastic, rope, load gravity relative to z = 0)").display("kJ"),
    Var::output(vr::MOMENTUM, "mechanics.angular_momentum", "N.m.s", "Angular momentum of superstructure, boom and load about the slewing axis"),
    Var::output(vr::LOAD_HEIGHT, "load.height", "m", "Height of the load above the boom-foot reference (z)"),
    Var::param(vr::BOOM_LENGTH, "boom.length", 96.0, "m", "Boom length (seed 002, Table 1)").positive(),
    Var::param(vr::BOOM_MU, "boom.mass_per_length", 550.0, "kg/m", "Boom mass per length (seed 002, Table 1)").positive(),
    Var::param(vr::BOOM_I, "boom.second_moment", 0.0665, "m4", "Effective second moment of area for lateral bending (seed 002, Table 1: about the element zz axis)").positive(),
    Var::param(vr::BOOM_AS, "boom.shear_area", 0.0032, "m2", "Reduced shear area for lateral bending (seed 002, Table 1: about zz)").positive(),
    Var::param(vr::BOOM_E, "boom.youngs_modulus", 1.08e11, "Pa", "Young's modulus of the boom (seed 002, Table 1)").display("MPa").positive(),
    Var::param(vr::BOOM_G, "boom.shear_modulus", 4.153_846_153_846_154e10, "Pa", "Shear modulus (assumption: G = E/2.6, steel with nu = 0.3)").display("MPa").positive(),
    Var::int_param(vr::ELEMENTS, "boom.elements", 8, "Number of Timoshenko elements of the boom (seed: 8; 1..64); the state has 4n+8 components").range(1.0, 64.0),
    Var::param(vr::FOOT_R, "boom.foot_radius", 1.5, "m", "Horizontal distance of the boom foot from the slewing axis (assumption, not in the seed)").min(0.0),
    Var::param(vr::FOOT_H, "boom.foot_height", 2.5, "m", "Height of the boom foot (assumption; sets only the load height output)"),
    Var::param(vr::LOAD_RADIUS, "load.radius", 12.0, "m", "Load radius = horizontal distance of the boom tip from the slewing axis (seed 002, Table 1); sets the boom angle").positive(),
    Var::param(vr::BOOM_DAMP, "boom.stiffness_damping", 1e-3, "s", "Stiffness-proportional (Rayleigh) damping coefficient of the boom, C = beta K (assumption: 1e-3 s gives the first mode 0.07 % damping, i.e. the seed's undamped boom over the run, and damps the high element modes that would otherwise force tiny integrator steps; 0 = undamped)").min(0.0).max(1.0),
    Var::param(vr::SUPER_M, "superstructure.mass", 53e3, "kg", "Superstructure mass (seed 002, Table 1)").positive(),
    Var::param(vr::SUPER_RG, "superstructure.radius_of_gyration", 2.5, "m", "Radius of gyration of the superstructure about the slewing axis (assumption)").min(0.0),
    Var::param(vr::CW_M, "counterweight.mass", 150e3, "kg", "Counterweight mass (seed 002, Table 1)").min(0.0),
    Var::param(vr::CW_R, "counterweight.radius", 6.0, "m", "Radius of the counterweight's centre of mass (assumption; point mass)").min(0.0),
    Var::param(vr::LOAD_M, "load.mass", 55e3, "kg", "Load mass (seed 002, Table 1), a point mass with the hook").positive(),
    Var::param(vr::HOOK_M, "hook.mass", 5526.0, "kg", "Load-hook mass (seed 002, Table 1), lumped with the load").min(0.0),
    Var::param(vr::ROPE_L, "rope.length", 71.51, "m", "Unstretched hoist-rope length from the boom tip to the load (seed 002, Table 1; assumption: one fall)").positive(),
    Var::param(vr::ROPE_A, "rope.area", 4e-4, "m2", "Rope metallic area (seed 002, Table 1)").display("mm2").positive(),
    Var::param(vr::ROPE_E, "rope.youngs_modulus", 1.08e11, "Pa", "Rope modulus (assumption: Table 1's E)").display("MPa").positive(),
    Var::param(vr::ROPE_D, "rope.damping", 0.0, "N.s/m", "Axial rope damping (seed: neglected)").min(0.0),
    Var::param(vr::GEAR, "gear.ratio", 3500.0, "", "Slewing-gear ratio i = motor speed / slewing speed (seed 002, Table 2); same value in the drive FMU").positive(),
    Var::param(vr::GRAVITY, "gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    Var::param(vr::OFFSET_R, "load.initial_offset_radial", 0.0, "m", "Initial radial displacement of the load from its static position (0 in the seed; for swing tests)").range(-10.0, 10.0),
    Var::param(vr::OFFSET_T, "load.initial_offset_tangential", 0.0, "m", "Initial tangential displacement of the load from its static position (0 in the seed; for swing tests)").range(-10.0, 10.0),
    Var::bool_param(vr::FORCING, "forcing.enabled", false, "Kinematic forcing: impose the trapezoidal slewing-speed profile (seed Fig. 7) instead of the motor torque"),
    Var::param(vr::F_SPEED, "forcing.speed", 0.052_359_877_559_829_89, "rad/s", "Plateau speed of the imposed profile (seed: 0.5 rpm)").display("rpm").range(-1.0, 1.0),
    Var::param(vr::F_RAMP, "forcing.ramp_time", 4.0, "s", "Acceleration = deceleration time of the imposed profile (seed: 2.0 s and 4.0 s)").positive(),
    Var::param(vr::F_START, "forcing.start_time", 0.0, "s", "Start of the acceleration ramp").min(0.0),
    Var::param(vr::F_BRAKE, "forcing.brake_time", 10.0, "s", "Start of the deceleration ramp (seed: the command drops at 10 s)").min(0.0),
    Var::param(vr::RTOL, "solver.relative_tolerance", 1e-5, "", "Relative tolerance of the internal Rosenbrock integrator (1e-5: peak tip displacement agrees with 1e-6 to 6 digits at a third of the cost)").positive().max(1e-2),
    Var::calculated(vr::J_SUPER, "superstructure.inertia", "kg.m2", "J_s = m_s r_g^2 + m_cw r_cw^2 (rigid part)"),
    Var::calculated(vr::J_BOOM, "boom.slew_inertia", "kg.m2", "Boom moment of inertia about the slewing axis, integral of mu r^2"),
    Var::calculated(vr::PEND_L, "load.pendulum_length", "m", "Static (stretched) rope length = pendulum length"),
    Var::calculated(vr::TIP_H, "boom.tip_height", "m", "Height of the boom tip"),
    Var::calculated(vr::J_TOTAL, "slewing.total_inertia", "kg.m2", "J_s + J_boom + (load + hook) x radius^2 (load carried rigidly)"),
    Var::param(vr::BOOM_I_IN, "boom.second_moment_inplane", 0.0838, "m4", "Effective second moment of area for in-plane (luffing-plane) bending (seed 002, Table 1: about the element yy axis)").positive(),
    Var::param(vr::BOOM_AS_IN, "boom.shear_area_inplane", 0.0034, "m2", "Reduced shear area for in-plane bending (seed 002, Table 1: about yy)").positive(),
    Var::param(vr::BOOM_A, "boom.axial_area", 0.0443, "m2", "Effective area of the boom for its axial stiffness (seed 002, Table 1)").positive(),
    Var::param(vr::TIE_A, "ties.area", 0.0084, "m2", "Area of the suspension ties, one truss element from the boom tip to the mast head (seed 002, Table 1)").display("cm2").positive(),
    Var::param(vr::TIE_E, "ties.youngs_modulus", 1.08e11, "Pa", "Young's modulus of the ties (seed 002, Table 1's E)").display("MPa").positive(),
    Var::param(vr::MAST_R, "mast.head_radius", -10.0, "m", "Horizontal position of the mast head (tie anchor) from the slewing axis, negative = behind the axis (assumption, not in the seed: a rigid luffing mast)").range(-50.0, 50.0),
    Var::param(vr::MAST_H, "mast.head_height", 30.0, "m", "Height of the mast head (assumption, not in the seed; same reference as boom.foot_height)").range(-10.0, 200.0),
    Var::calculated(vr::TIE_F, "ties.force", "N", "Static tie tension under boom weight and load (linear theory)").display("kN"),
    Var::calculated(vr::TIE_L, "ties.length", "m", "Length of the ties from the boom tip to the mast head (unloaded geometry)"),
    Var::calculated(vr::INPLANE_TIP, "boom.inplane_tip_deflection", "m", "Static in-plane tip deflection normal to the boom axis, forwards/down positive (boom weight + load, tie and boom elasticity)").display("mm"),
    Var::calculated(vr::BOOM_ANGLE, "boom.angle", "rad", "Unloaded boom angle from the horizontal, chosen so that the statically deflected tip lies at load.radius").display("deg"),
    Var::calculated(vr::INPLANE_FREQ, "boom.inplane_frequency", "Hz", "Lowest natural frequency of the unloaded tied boom in the luffing plane"),
    Var::calculated(vr::LATERAL_FREQ, "boom.lateral_frequency", "Hz", "Lowest natural frequency of the unloaded boom out of plane (cantilever on a fixed superstructure)"),
    Var::calculated(vr::TIP_R_STATIC, "boom.tip_radius_unloaded", "m", "Horizontal distance of the tip from the slewing axis in the unloaded geometry (load.radius minus the static in-plane drift)"),
    Var::bool_param(vr::STRUCTURED, "solver.structured_jacobian", true, "Analytic Jacobian with the bordered-banded solve of the iteration matrix (cost linear in the element count); false = the Jacobian differenced column by column with a dense solve (reference path)"),
    Var::bool_param(vr::GEOM, "boom.geometric_stiffness", false, "Lateral problem with the static axial forces: geometric (P-Delta) stiffness of the boom compression from the in-plane state (softening) and the string stiffness T/l of the tensioned ties at the tip (stiffening); false = linear theory as in the seed-002 equations"),
    Var::calculated(vr::BOOM_N_FOOT, "boom.axial_force_foot", "N", "Static axial compression of the boom at the foot (tie + load + boom weight)").display("kN"),
];

pub static INFO: ModelInfo = ModelInfo {
    model_name: "SlewingCraneMechanics",
    identifier: "slewing_crane_mechanics",
    description: "Seed 002 mobile crane slewing: rigid superstructure, flexible 96 m boom (Timoshenko elements, floating frame), load swinging on the elastic hoist rope; input motor torque, output motor speed, tip displacement, load swing, rope force",
    source: "seed 002 (Sun & Kleeberger 2003, Dynamic responses of hydraulic mobile crane with consideration of the drive system), Sections 3 and 6, eq. 5-24 and 50, Table 1",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 40.0, step_size: 2e-3, tolerance: 1e-5 },
    create: |v| Ok(Box::new(SlewingMechanics::new(v)?)),
    run_alone: "motor.torque = 0: the superstructure stays at rest, the boom in its static in-plane state under the load; the slewing needs the drive FMU (seed scenario: rotary 1, 40 s, 2 ms).",
    capabilities: crate::fmi::model::Capabilities::BASIC,
};

#[derive(Clone, Debug)]
pub struct SlewingMechanics {
    pub sys: System,
    sc: Scratch,
    y: DVector<f64>,
    solver: Rosenbrock23Dyn,
    offsets: (f64, f64),
    jac: JacWs,
    structured: bool,
    out: DVector<f64>,
}

impl SlewingMechanics {
    pub fn state(&self) -> &DVector<f64> {
        &self.y
    }
    /// Integrator statistics (accepted steps, rejected steps, rhs evaluations).
    pub fn stats(&self) -> (u64, u64, u64) {
        (self.solver.n_steps, self.solver.n_rejected, self.solver.n_rhs)
    }

    fn write_outputs(&mut self, t: f64, v: &mut Values) {
        let d = self.sys.rhs(&mut self.sc, t, self.y.as_slice(), v.real(vr::TORQUE), v.real(vr::TIP_FORCE), self.out.as_mut_slice());
        self.write_outputs_with(d, v);
    }

    /// Outputs from the state and the accelerations `d` of the right-hand side at it.
    fn write_outputs_with(&self, d: Diag, v: &mut Values) {
        let s = &self.sys;
        let nq = s.nq();
        let np = s.npos();
        let y = &self.y;
        let tip = s.beam.tip();
        let (x, yy, z) = (y[1 + nq], y[2 + nq], y[3 + nq]);
        let om = y[np];
        let (dr, dt) = (x - s.tip_radius, yy - y[1 + tip]);
        let dz = s.tip_height - z;
        v.set_real(vr::MOTOR_SPEED, s.gear * om);
        v.set_real(vr::ANGLE, y[0]);
        v.set_real(vr::SPEED, om);
        v.set_real(vr::ACCEL, d.alpha);
        v.set_real(vr::TIP_DISP, y[1 + tip]);
        v.set_real(vr::TIP_VEL, y[np + 1 + tip]);
        v.set_real(vr::SWING_T, dt);
        v.set_real(vr::SWING_R, dr);
        v.set_real(vr::SWING_ANGLE_T, dt.libm_atan2(dz));
        v.set_real(vr::SWING_ANGLE_R, dr.libm_atan2(dz));
        v.set_real(vr::ROPE_FORCE, d.rope_force);
        v.set_real(vr::REQ_TORQUE, d.required_torque);
        let (e, h) = s.invariants(y.as_slice());
        v.set_real(vr::ENERGY, e);
        v.set_real(vr::MOMENTUM, h);
        v.set_real(vr::LOAD_HEIGHT, z);
        v.set_real(vr::J_SUPER, s.j_super);
        v.set_real(vr::J_BOOM, s.beam.slew_inertia);
        v.set_real(vr::PEND_L, s.rope.static_length(s.mass * s.gravity));
        v.set_real(vr::TIP_H, s.tip_height);
        v.set_real(vr::J_TOTAL, s.j_super + s.beam.slew_inertia + s.mass * s.tip_radius * s.tip_radius);
        v.set_real(vr::TIE_F, s.inplane_state.tie_force);
        v.set_real(vr::TIE_L, s.inplane.tie_length);
        v.set_real(vr::INPLANE_TIP, s.inplane_state.x[s.inplane.tip_transverse()]);
        v.set_real(vr::BOOM_ANGLE, s.boom_angle);
        v.set_real(vr::BOOM_N_FOOT, s.axial_foot);
        v.set_real(vr::INPLANE_FREQ, s.inplane_frequency);
        v.set_real(vr::LATERAL_FREQ, s.lateral_frequency);
        v.set_real(vr::TIP_R_STATIC, s.tip_radius - s.inplane_state.tip_displacement[0]);
    }
}

impl Model for SlewingMechanics {
    fn initialize(&mut self, time: f64, v: &mut Values) -> Result<(), String> {
        self.y = self.static_state(v.real(vr::TIP_FORCE))?;
        self.solver.h_next = 0.0;
        self.write_outputs(time, v);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let torque = v.real(vr::TORQUE);
        let f_tip = v.real(vr::TIP_FORCE);
        let sys = &self.sys;
        let sc = &mut self.sc;
        let mut f = |t: f64, y: &DVector<f64>, out: &mut DVector<f64>| {
            sys.rhs(sc, t, y.as_slice(), torque, f_tip, out.as_mut_slice());
        };
        let r = if self.structured {
            let mut lin = Structured { sys, ws: &mut self.jac };
            self.solver.integrate_structured(&mut f, &mut lin, time, time + step, &mut self.y)
        } else {
            self.solver.integrate(&mut f, time, time + step, &mut self.y)
        };
        let t_end = match &r {
            Ok(()) => time + step,
            Err((_, t)) => *t,
        };
        self.write_outputs(t_end, v);
        r.into()
    }

    /// Outputs at the current state with the inputs set since the step: the slewing
    /// acceleration and the required torque follow motor.torque and boom.tip_force directly
    /// (right-hand side with scratch copies; only on a get after a set, never in fmi2DoStep).
    fn evaluate_outputs(&self, time: f64, v: &mut Values) -> Result<(), String> {
        let (mut sc, mut out) = (self.sc.clone(), self.out.clone());
        let d = self.sys.rhs(&mut sc, time, self.y.as_slice(), v.real(vr::TORQUE), v.real(vr::TIP_FORCE), out.as_mut_slice());
        self.write_outputs_with(d, v);
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        self.solver.save_state(&self.y, out);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        self.solver.restore_state(&mut self.y, d)
    }
}

