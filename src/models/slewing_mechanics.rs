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
use crate::solver::Rosenbrock23Dyn;
use nalgebra::DVector;

mod equations;
mod jacobian;
mod setup;

pub use equations::{Diag, System};
use equations::Scratch;
use jacobian::{JacWs, Structured};

/// Direct feedthrough of the loads (through the accelerations of the right-hand side).
const LOADS: &[u32] = &[vr::TORQUE, vr::TIP_FORCE];

crate::variables! {
    TIME: time(),
    TORQUE: input("motor.torque", 0.0, "N.m", "Torque of the hydraulic slewing motor on its shaft, positive driving the slewing angle positive; from the drive FMU (acts on the superstructure as i times this, gear efficiency 1)"),
    TIP_FORCE: input("boom.tip_force", 0.0, "N", "External lateral force at the boom tip in body direction yy (e.g. wind; 0 in the seed scenario; used by the static-deflection test)").display("kN"),
    MOTOR_SPEED: output("motor.speed", "rad/s", "Hydraulic-motor shaft speed = i x slewing speed (to the drive FMU)").display("rpm"),
    ANGLE: output("slewing.angle", "rad", "Slewing angle of the superstructure about the vertical axis").display("deg"),
    SPEED: output("slewing.speed", "rad/s", "Slewing speed of the superstructure").display("rpm"),
    ACCEL: output("slewing.acceleration", "rad/s2", "Slewing acceleration of the superstructure").depends(LOADS),
    TIP_DISP: output("boom.tip_displacement", "m", "Elastic lateral displacement of the boom tip in body direction yy (seed Fig. 8 quantity), positive in the slewing direction").display("mm"),
    TIP_VEL: output("boom.tip_velocity", "m/s", "Rate of the elastic lateral tip displacement").display("mm/s"),
    SWING_T: output("load.swing_tangential", "m", "Horizontal offset of the load from the boom tip in body direction yy (tangential swing)").display("mm"),
    SWING_R: output("load.swing_radial", "m", "Horizontal offset of the load from the boom tip in body direction xx (radial swing, outwards positive)").display("mm"),
    SWING_ANGLE_T: output("load.swing_angle_tangential", "rad", "Tangential rope angle from the vertical").display("deg"),
    SWING_ANGLE_R: output("load.swing_angle_radial", "rad", "Radial rope angle from the vertical").display("deg"),
    ROPE_FORCE: output("rope.force", "N", "Hoist-rope tension").display("kN"),
    REQ_TORQUE: output("slewing.required_torque", "N.m", "Motor torque that the current motion needs (kinematic forcing: the torque the imposed profile requires; driven: equals motor.torque)").depends(LOADS),
    ENERGY: output("mechanics.energy", "J", "Kinetic plus potential energy (elastic, rope, load gravity relative to z = 0)").display("kJ"),
    MOMENTUM: output("mechanics.angular_momentum", "N.m.s", "Angular momentum of superstructure, boom and load about the slewing axis"),
    LOAD_HEIGHT: output("load.height", "m", "Height of the load above the boom-foot reference (z)"),
    BOOM_LENGTH: param("boom.length", 96.0, "m", "Boom length (seed 002, Table 1)").positive(),
    BOOM_MU: param("boom.mass_per_length", 550.0, "kg/m", "Boom mass per length (seed 002, Table 1)").positive(),
    BOOM_I: param("boom.second_moment", 0.0665, "m4", "Effective second moment of area for lateral bending (seed 002, Table 1: about the element zz axis)").positive(),
    BOOM_AS: param("boom.shear_area", 0.0032, "m2", "Reduced shear area for lateral bending (seed 002, Table 1: about zz)").positive(),
    BOOM_E: param("boom.youngs_modulus", 1.08e11, "Pa", "Young's modulus of the boom (seed 002, Table 1)").display("MPa").positive(),
    BOOM_G: param("boom.shear_modulus", 4.153_846_153_846_154e10, "Pa", "Shear modulus (assumption: G = E/2.6, steel with nu = 0.3)").display("MPa").positive(),
    ELEMENTS: int_param("boom.elements", 8, "Number of Timoshenko elements of the boom (seed: 8; 1..64); the state has 4n+8 components").range(1.0, 64.0),
    FOOT_R: param("boom.foot_radius", 1.5, "m", "Horizontal distance of the boom foot from the slewing axis (assumption, not in the seed)").min(0.0),
    FOOT_H: param("boom.foot_height", 2.5, "m", "Height of the boom foot (assumption; sets only the load height output)"),
    LOAD_RADIUS: param("load.radius", 12.0, "m", "Load radius = horizontal distance of the boom tip from the slewing axis (seed 002, Table 1); sets the boom angle").positive(),
    BOOM_DAMP: param("boom.stiffness_damping", 1e-3, "s", "Stiffness-proportional (Rayleigh) damping coefficient of the boom, C = beta K (assumption: 1e-3 s gives the first mode 0.07 % damping, i.e. the seed's undamped boom over the run, and damps the high element modes that would otherwise force tiny integrator steps; 0 = undamped)").min(0.0).max(1.0),
    SUPER_M: param("superstructure.mass", 53e3, "kg", "Superstructure mass (seed 002, Table 1)").positive(),
    SUPER_RG: param("superstructure.radius_of_gyration", 2.5, "m", "Radius of gyration of the superstructure about the slewing axis (assumption)").min(0.0),
    CW_M: param("counterweight.mass", 150e3, "kg", "Counterweight mass (seed 002, Table 1)").min(0.0),
    CW_R: param("counterweight.radius", 6.0, "m", "Radius of the counterweight's centre of mass (assumption; point mass)").min(0.0),
    LOAD_M: param("load.mass", 55e3, "kg", "Load mass (seed 002, Table 1), a point mass with the hook").positive(),
    HOOK_M: param("hook.mass", 5526.0, "kg", "Load-hook mass (seed 002, Table 1), lumped with the load").min(0.0),
    ROPE_L: param("rope.length", 71.51, "m", "Unstretched hoist-rope length from the boom tip to the load (seed 002, Table 1; assumption: one fall)").positive(),
    ROPE_A: param("rope.area", 4e-4, "m2", "Rope metallic area (seed 002, Table 1)").display("mm2").positive(),
    ROPE_E: param("rope.youngs_modulus", 1.08e11, "Pa", "Rope modulus (assumption: Table 1's E)").display("MPa").positive(),
    ROPE_D: param("rope.damping", 0.0, "N.s/m", "Axial rope damping (seed: neglected)").min(0.0),
    GEAR: param("gear.ratio", 3500.0, "", "Slewing-gear ratio i = motor speed / slewing speed (seed 002, Table 2); same value in the drive FMU").positive(),
    GRAVITY: param("gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    OFFSET_R: param("load.initial_offset_radial", 0.0, "m", "Initial radial displacement of the load from its static position (0 in the seed; for swing tests)").range(-10.0, 10.0),
    OFFSET_T: param("load.initial_offset_tangential", 0.0, "m", "Initial tangential displacement of the load from its static position (0 in the seed; for swing tests)").range(-10.0, 10.0),
    FORCING: bool_param("forcing.enabled", false, "Kinematic forcing: impose the trapezoidal slewing-speed profile (seed Fig. 7) instead of the motor torque"),
    F_SPEED: param("forcing.speed", 0.052_359_877_559_829_89, "rad/s", "Plateau speed of the imposed profile (seed: 0.5 rpm)").display("rpm").range(-1.0, 1.0),
    F_RAMP: param("forcing.ramp_time", 4.0, "s", "Acceleration = deceleration time of the imposed profile (seed: 2.0 s and 4.0 s)").positive(),
    F_START: param("forcing.start_time", 0.0, "s", "Start of the acceleration ramp").min(0.0),
    F_BRAKE: param("forcing.brake_time", 10.0, "s", "Start of the deceleration ramp (seed: the command drops at 10 s)").min(0.0),
    RTOL: param("solver.relative_tolerance", 1e-5, "", "Relative tolerance of the internal Rosenbrock integrator (1e-5: peak tip displacement agrees with 1e-6 to 6 digits at a third of the cost)").positive().max(1e-2),
    J_SUPER: calculated("superstructure.inertia", "kg.m2", "J_s = m_s r_g^2 + m_cw r_cw^2 (rigid part)"),
    J_BOOM: calculated("boom.slew_inertia", "kg.m2", "Boom moment of inertia about the slewing axis, integral of mu r^2"),
    PEND_L: calculated("load.pendulum_length", "m", "Static (stretched) rope length = pendulum length"),
    TIP_H: calculated("boom.tip_height", "m", "Height of the boom tip"),
    J_TOTAL: calculated("slewing.total_inertia", "kg.m2", "J_s + J_boom + (load + hook) x radius^2 (load carried rigidly)"),
    BOOM_I_IN: param("boom.second_moment_inplane", 0.0838, "m4", "Effective second moment of area for in-plane (luffing-plane) bending (seed 002, Table 1: about the element yy axis)").positive(),
    BOOM_AS_IN: param("boom.shear_area_inplane", 0.0034, "m2", "Reduced shear area for in-plane bending (seed 002, Table 1: about yy)").positive(),
    BOOM_A: param("boom.axial_area", 0.0443, "m2", "Effective area of the boom for its axial stiffness (seed 002, Table 1)").positive(),
    TIE_A: param("ties.area", 0.0084, "m2", "Area of the suspension ties, one truss element from the boom tip to the mast head (seed 002, Table 1)").display("cm2").positive(),
    TIE_E: param("ties.youngs_modulus", 1.08e11, "Pa", "Young's modulus of the ties (seed 002, Table 1's E)").display("MPa").positive(),
    MAST_R: param("mast.head_radius", -10.0, "m", "Horizontal position of the mast head (tie anchor) from the slewing axis, negative = behind the axis (assumption, not in the seed: a rigid luffing mast)").range(-50.0, 50.0),
    MAST_H: param("mast.head_height", 30.0, "m", "Height of the mast head (assumption, not in the seed; same reference as boom.foot_height)").range(-10.0, 200.0),
    TIE_F: calculated("ties.force", "N", "Static tie tension under boom weight and load (linear theory)").display("kN"),
    TIE_L: calculated("ties.length", "m", "Length of the ties from the boom tip to the mast head (unloaded geometry)"),
    INPLANE_TIP: calculated("boom.inplane_tip_deflection", "m", "Static in-plane tip deflection normal to the boom axis, forwards/down positive (boom weight + load, tie and boom elasticity)").display("mm"),
    BOOM_ANGLE: calculated("boom.angle", "rad", "Unloaded boom angle from the horizontal, chosen so that the statically deflected tip lies at load.radius").display("deg"),
    INPLANE_FREQ: calculated("boom.inplane_frequency", "Hz", "Lowest natural frequency of the unloaded tied boom in the luffing plane"),
    LATERAL_FREQ: calculated("boom.lateral_frequency", "Hz", "Lowest natural frequency of the unloaded boom out of plane (cantilever on a fixed superstructure)"),
    TIP_R_STATIC: calculated("boom.tip_radius_unloaded", "m", "Horizontal distance of the tip from the slewing axis in the unloaded geometry (load.radius minus the static in-plane drift)"),
    STRUCTURED: bool_param("solver.structured_jacobian", true, "Analytic Jacobian with the bordered-banded solve of the iteration matrix (cost linear in the element count); false = the Jacobian differenced column by column with a dense solve (reference path)"),
    GEOM: bool_param("boom.geometric_stiffness", false, "Lateral problem with the static axial forces: geometric (P-Delta) stiffness of the boom compression from the in-plane state (softening) and the string stiffness T/l of the tensioned ties at the tip (stiffening); false = linear theory as in the seed-002 equations"),
    BOOM_N_FOOT: calculated("boom.axial_force_foot", "N", "Static axial compression of the boom at the foot (tie + load + boom weight)").display("kN"),
}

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
    domain: &super::units::DOMAIN,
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

