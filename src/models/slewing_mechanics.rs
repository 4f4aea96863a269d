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

use crate::portable_math::PortableMath;
use crate::components::rope_spring::RopeSpring;
use crate::components::slew_profile::TrapezoidProfile;
use crate::components::tied_boom::{InPlaneState, TiedBoom};
use crate::components::timoshenko_beam::{lowest_frequency, BandCholesky, BandMatrix, BeamSection, Cantilever};
use crate::fmi::model::{Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::fmi::vars::Var;
use crate::solver::{Rosenbrock23Dyn, StructuredJacobian};
use nalgebra::{DMatrix, DVector, Matrix4, Vector4};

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
    equations_html: "<p><b>Run alone</b> (default experiment, inputs at their start values): motor.torque = 0: the superstructure stays at rest, the boom in its static in-plane state under the load; the slewing needs the drive FMU (seed scenario: rotary 1, 40 s, 2 ms).</p>\
<p>Coordinates (eq. 50): slewing angle &phi;, lateral boom nodal displacements q (n Timoshenko elements, clamped foot), load (x, y, z) in the body frame.</p>\
<p>T = &frac12;J<sub>s</sub>&Omega;&sup2; + &frac12;q'<sup>T</sup>Mq' + &Omega;c<sup>T</sup>q' + &frac12;&Omega;&sup2;(J<sub>b</sub> + q<sup>T</sup>Mq) + &frac12;m[(x'&minus;&Omega;y)&sup2; + (y'+&Omega;x)&sup2; + z'&sup2;], V = &frac12;q<sup>T</sup>Kq + mgz + V<sub>rope</sub>.</p>\
<ul><li>M q'' + c&alpha; = &minus;Kq + &Omega;&sup2;Mq + f<sub>rope</sub></li>\
<li>m(x'' &minus; &alpha;y &minus; 2&Omega;y' &minus; &Omega;&sup2;x) = F<sub>x</sub>, m(y'' + &alpha;x + 2&Omega;x' &minus; &Omega;&sup2;y) = F<sub>y</sub>, mz'' = F<sub>z</sub> &minus; mg</li>\
<li>(J<sub>s</sub> + J<sub>b</sub> + q<sup>T</sup>Mq + m(x&sup2;+y&sup2;))&alpha; + c<sup>T</sup>q'' + m(xy'' &minus; yx'') + 2&Omega;(q<sup>T</sup>Mq' + m(xx'+yy')) = i&middot;M<sub>2</sub></li>\
<li>rope: T = max(0, EA/l<sub>0</sub>&middot;(l &minus; l<sub>0</sub>) + d&middot;l'); motor speed n<sub>2</sub> = i&middot;&Omega;</li></ul>",
    capabilities: crate::fmi::model::Capabilities::BASIC,
    domain: &super::units::DOMAIN,
};

/// Parameters and precomputed matrices (immutable during a run).
#[derive(Clone, Debug)]
pub struct System {
    pub beam: Cantilever,
    chol: BandCholesky,
    /// M⁻¹c.
    g: Vec<f64>,
    /// J_s + J_b − cᵀM⁻¹c: inertia about the axis that is not carried by the boom DOFs.
    j_eff0: f64,
    pub j_super: f64,
    pub mass: f64,
    pub rope: RopeSpring,
    pub gear: f64,
    pub gravity: f64,
    pub tip_radius: f64,
    pub tip_height: f64,
    pub damping: f64,
    pub forcing: Option<TrapezoidProfile>,
    /// In-plane tied boom and its static state (solved before the run; sets the tip position
    /// and the deflected radius profile of the lateral problem).
    pub inplane: TiedBoom,
    pub inplane_state: InPlaneState,
    pub boom_angle: f64,
    pub axial_foot: f64,
    pub inplane_frequency: f64,
    pub lateral_frequency: f64,
}

/// Preallocated work vectors of the right-hand side.
#[derive(Clone, Debug)]
struct Scratch {
    rq: Vec<f64>,
    u: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
}

/// Diagnostics of one right-hand-side evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Diag {
    pub alpha: f64,
    pub rope_force: f64,
    pub required_torque: f64,
}

/// The state `y = [φ, q, x, y, z | ω, q̇, ẋ, ẏ, ż]` by name (slewing angle, boom modal
/// coordinates, load position; then their rates).
struct StateView<'a> {
    q: &'a [f64],
    x: f64,
    yy: f64,
    z: f64,
    om: f64,
    qd: &'a [f64],
    xd: f64,
    yd: f64,
    zd: f64,
    vel: &'a [f64],
}

impl System {
    #[inline]
    fn view<'a>(&self, y: &'a [f64]) -> StateView<'a> {
        let nq = self.nq();
        let (pos, vel) = y.split_at(self.npos());
        StateView {
            q: &pos[1..1 + nq],
            x: pos[1 + nq],
            yy: pos[2 + nq],
            z: pos[3 + nq],
            om: vel[0],
            qd: &vel[1..1 + nq],
            xd: vel[1 + nq],
            yd: vel[2 + nq],
            zd: vel[3 + nq],
            vel,
        }
    }

    pub fn nq(&self) -> usize {
        self.beam.dofs()
    }
    /// Number of positions (φ, q, x, y, z).
    pub fn npos(&self) -> usize {
        self.nq() + 4
    }

    /// Right-hand side `ẏ = f(t, y)` for motor torque `torque` and tip force `f_tip`.
    fn rhs(&self, sc: &mut Scratch, t: f64, y: &[f64], torque: f64, f_tip: f64, out: &mut [f64]) -> Diag {
        let nq = self.nq();
        let np = self.npos();
        let StateView { q, x, yy, z, om, qd, xd, yd, zd, vel } = self.view(y);
        let m = self.mass;
        let tip = self.beam.tip();
        // rope between the tip (R, w_tip, H) and the load
        let d = [x - self.tip_radius, yy - q[tip], z - self.tip_height];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let e = [d[0] / l, d[1] / l, d[2] / l];
        let ldot = e[0] * xd + e[1] * (yd - qd[tip]) + e[2] * zd;
        let tension = self.rope.tension(l, ldot);
        let f = [-tension * e[0], -tension * e[1], -tension * e[2]];
        // boom generalised forces: R_q = −Kq − βKq̇ + Ω²Mq + f
        BandMatrix::mul_pair_into(&self.beam.stiffness, &self.beam.mass, q, &mut sc.tmp, &mut sc.tmp2);
        for i in 0..nq {
            sc.rq[i] = -sc.tmp[i] + om * om * sc.tmp2[i];
        }
        if self.damping > 0.0 {
            self.beam.stiffness.mul_into(qd, &mut sc.tmp);
            for i in 0..nq {
                sc.rq[i] -= self.damping * sc.tmp[i];
            }
        }
        sc.rq[tip] += tension * e[1] + f_tip;
        let rx = m * (2.0 * om * yd + om * om * x) + f[0];
        let ry = m * (-2.0 * om * xd + om * om * yy) + f[1];
        let rz = f[2] - m * self.gravity;
        let (qmqd, qmq) = self.beam.mass.quad2(q, qd, q, q);
        let gyro = 2.0 * om * (qmqd + m * (x * xd + yy * yd));
        sc.u.copy_from_slice(&sc.rq);
        self.chol.solve(&mut sc.u);
        let cu: f64 = self.beam.coupling.iter().zip(&sc.u).map(|(a, b)| a * b).sum();
        let coef = self.j_eff0 + qmq;
        let rest = cu + x * ry - yy * rx + gyro;
        let (om_dot, alpha, req) = match &self.forcing {
            Some(p) => {
                let (_, a) = p.at(t);
                (a, a, (a * coef + rest) / self.gear)
            }
            None => {
                let a = (self.gear * torque - rest) / coef;
                (a, a, torque)
            }
        };
        out[..np].copy_from_slice(vel);
        out[np] = om_dot;
        for i in 0..nq {
            out[np + 1 + i] = sc.u[i] - alpha * self.g[i];
        }
        out[np + 1 + nq] = (rx + m * yy * alpha) / m;
        out[np + 2 + nq] = (ry - m * x * alpha) / m;
        out[np + 3 + nq] = rz / m;
        Diag { alpha, rope_force: tension, required_torque: req }
    }

    /// Rope force on the load for `d = p_load − p_tip` and its rate.
    fn rope_force(&self, d: [f64; 3], dd: [f64; 3]) -> [f64; 3] {
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let e = [d[0] / l, d[1] / l, d[2] / l];
        let ldot = e[0] * dd[0] + e[1] * dd[1] + e[2] * dd[2];
        let t = self.rope.tension(l, ldot);
        [-t * e[0], -t * e[1], -t * e[2]]
    }

    /// `∂F/∂d` and `∂F/∂ḋ` of the rope force (central differences of a closed-form function).
    fn rope_jacobian(&self, d: [f64; 3], dd: [f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let (mut jd, mut jv) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let hp = 1e-6 * l.max(1e-3);
        let hv = 1e-6;
        for j in 0..3 {
            let (mut a, mut b) = (d, d);
            a[j] += hp;
            b[j] -= hp;
            let (fa, fb) = (self.rope_force(a, dd), self.rope_force(b, dd));
            let (mut av, mut bv) = (dd, dd);
            av[j] += hv;
            bv[j] -= hv;
            let (ga, gb) = (self.rope_force(d, av), self.rope_force(d, bv));
            for i in 0..3 {
                jd[i][j] = (fa[i] - fb[i]) / (2.0 * hp);
                jv[i][j] = (ga[i] - gb[i]) / (2.0 * hv);
            }
        }
        (jd, jv)
    }

    /// Energy and angular momentum about the slewing axis.
    pub fn invariants(&self, y: &[f64]) -> (f64, f64) {
        let StateView { q, x, yy, z, om, qd, xd, yd, zd, .. } = self.view(y);
        let m = self.mass;
        let b = &self.beam;
        let cqd: f64 = b.coupling.iter().zip(qd).map(|(a, c)| a * c).sum();
        let qmq = b.mass.quad(q, q);
        let kin = 0.5 * self.j_super * om * om + 0.5 * b.mass.quad(qd, qd) + om * cqd + 0.5 * om * om * (b.slew_inertia + qmq) + 0.5 * m * ((xd - om * yy).powi(2) + (yd + om * x).powi(2) + zd * zd);
        let tip = b.tip();
        let d = [x - self.tip_radius, yy - q[tip], z - self.tip_height];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let stretch = (l - self.rope.length).max(0.0);
        let pot = 0.5 * b.stiffness.quad(q, q) + m * self.gravity * z + 0.5 * self.rope.stiffness * stretch * stretch;
        let h = (self.j_super + b.slew_inertia + qmq + m * (x * x + yy * yy)) * om + cqd + m * (x * yd - yy * xd);
        (kin + pot, h)
    }
}

/// Structured iteration matrix of the Rosenbrock step. In mass form `r(p, v, a) = 𝓜(p)·a −
/// F(p, v) = 0` the exact Jacobian is `J = −𝓜⁻¹·∂r/∂(p, v)` (at the current accelerations), so
/// the second-order Schur system becomes `H·k_v = 𝓜·b_v − hd·(∂r/∂p)·b_p` with
/// `H = 𝓜 + hd·∂r/∂v + hd²·∂r/∂p`. H is the banded boom block `M + hd·βK + hd²(K − Ω²M)` (plus
/// the rope at the tip DOF) bordered by four rows and columns (φ, x, y, z): φ couples to every
/// node, the load only to the tip. Block elimination on the border: five band solves to
/// factorise, one per solve, a 4×4 Schur complement, i.e. O(n) work and no allocation.
#[derive(Clone, Debug)]
struct JacWs {
    b: BandMatrix,
    chol: BandCholesky,
    /// Border columns of H in the q rows (φ dense; x, y, z only at the tip), and B⁻¹ of them.
    e_phi: Vec<f64>,
    e_tip: [f64; 3],
    y_cols: [Vec<f64>; 4],
    /// Border row φ of H in the q columns, and the load rows' tip entries.
    f_phi: Vec<f64>,
    f_tip: [f64; 3],
    s4_inv: Matrix4<f64>,
    /// ∂r/∂p pieces for the right-hand side: row φ (q part, x, y), load rows [x, y, z, q_tip],
    /// tip row [x, y, z, q_tip] (on top of K − Ω²M).
    rp_phi_q: Vec<f64>,
    rp_phi_xy: [f64; 2],
    rp_load: [[f64; 4]; 3],
    rp_tip: [f64; 4],
    om2: f64,
    j_phi: f64,
    xy: [f64; 2],
    forcing: bool,
    /// `hd = h·d` of the last factorisation (the solves need it).
    hd: f64,
    w: Vec<f64>,
    t1: Vec<f64>,
    t2: Vec<f64>,
}

impl JacWs {
    fn new(sys: &System) -> Result<Self, String> {
        let nq = sys.nq();
        let z = || vec![0.0; nq];
        Ok(JacWs {
            b: sys.beam.mass.clone(),
            chol: BandCholesky::new(&sys.beam.mass)?,
            e_phi: z(),
            e_tip: [0.0; 3],
            y_cols: [z(), z(), z(), z()],
            f_phi: z(),
            f_tip: [0.0; 3],
            s4_inv: Matrix4::identity(),
            rp_phi_q: z(),
            rp_phi_xy: [0.0; 2],
            rp_load: [[0.0; 4]; 3],
            rp_tip: [0.0; 4],
            om2: 0.0,
            j_phi: 0.0,
            xy: [0.0; 2],
            forcing: false,
            hd: 0.0,
            w: z(),
            t1: z(),
            t2: z(),
        })
    }
}

/// The model's [`StructuredJacobian`] for one step: the system (immutable) and the workspace.
struct Structured<'a> {
    sys: &'a System,
    ws: &'a mut JacWs,
}

impl StructuredJacobian for Structured<'_> {
    /// Without kinematic forcing f does not depend on t (the torque is held over the
    /// communication step), so ∂f/∂t = 0 exactly and is not differenced (one right-hand side
    /// per step fewer; the forward difference would give exactly 0 too).
    fn autonomous(&self) -> bool {
        self.sys.forcing.is_none()
    }

    fn factor(&mut self, _t: f64, y: &DVector<f64>, f0: &DVector<f64>, hd: f64) -> bool {
        let s = self.sys;
        let ws = &mut *self.ws;
        ws.hd = hd;
        let nq = s.nq();
        let np = s.npos();
        let tip = s.beam.tip();
        let StateView { q, x, yy, z, om, qd, xd, yd, zd, .. } = s.view(y.as_slice());
        let acc = &f0.as_slice()[np..];
        let (alpha, ax, ay) = (acc[0], acc[1 + nq], acc[2 + nq]);
        let m = s.mass;
        let forcing = s.forcing.is_some();
        ws.forcing = forcing;
        ws.om2 = om * om;
        ws.xy = [x, yy];
        // Mq in t1, Mq̇ in t2
        s.beam.mass.mul_into2(q, &mut ws.t1, qd, &mut ws.t2);
        let qmq: f64 = q.iter().zip(&ws.t1).map(|(a, b)| a * b).sum();
        let qmqd: f64 = q.iter().zip(&ws.t2).map(|(a, b)| a * b).sum();
        ws.j_phi = s.j_super + s.beam.slew_inertia + qmq + m * (x * x + yy * yy);
        // rope Jacobians
        let d = [x - s.tip_radius, yy - q[tip], z - s.tip_height];
        let dd = [xd, yd - qd[tip], zd];
        let (jd, jv) = s.rope_jacobian(d, dd);
        // ∂r/∂p and ∂r/∂v on the border
        let fz = if forcing { 0.0 } else { 1.0 };
        for i in 0..nq {
            ws.rp_phi_q[i] = fz * (2.0 * alpha * ws.t1[i] + 2.0 * om * ws.t2[i]);
            ws.f_phi[i] = fz * (s.beam.coupling[i] + hd * 2.0 * om * ws.t1[i]) + hd * hd * ws.rp_phi_q[i];
            ws.e_phi[i] = s.beam.coupling[i] - hd * 2.0 * om * ws.t1[i];
        }
        ws.rp_phi_xy = [fz * (2.0 * m * x * alpha + m * ay + 2.0 * m * om * xd), fz * (2.0 * m * yy * alpha - m * ax + 2.0 * m * om * yd)];
        let rv_phi_om = fz * 2.0 * (qmqd + m * (x * xd + yy * yd));
        let rv_phi_xy = [fz * 2.0 * m * om * x, fz * 2.0 * m * om * yy];
        let mut rv_load = [[0.0; 4]; 3];
        let mut rv_load_om = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                ws.rp_load[i][j] = -jd[i][j];
                rv_load[i][j] = -jv[i][j];
            }
            ws.rp_load[i][3] = jd[i][1];
            rv_load[i][3] = jv[i][1];
        }
        ws.rp_load[0][0] -= m * om * om;
        ws.rp_load[1][1] -= m * om * om;
        ws.rp_load[0][1] -= m * alpha;
        ws.rp_load[1][0] += m * alpha;
        rv_load[0][1] -= 2.0 * m * om;
        rv_load[1][0] += 2.0 * m * om;
        rv_load_om[0] = -m * (2.0 * yd + 2.0 * om * x);
        rv_load_om[1] = -m * (-2.0 * xd + 2.0 * om * yy);
        let mut rv_tip = [0.0; 4];
        for j in 0..3 {
            ws.rp_tip[j] = jd[1][j];
            rv_tip[j] = jv[1][j];
        }
        ws.rp_tip[3] = -jd[1][1];
        rv_tip[3] = -jv[1][1];
        // banded block B = M + hd βK + hd²(K − Ω²M) + tip rope terms
        let (mb, kb) = (&s.beam.mass.band, &s.beam.stiffness.band);
        let (c1, c2) = (hd * s.damping + hd * hd, 1.0 - hd * hd * om * om);
        for (k, bk) in ws.b.band.iter_mut().enumerate() {
            *bk = c2 * mb[k] + c1 * kb[k];
        }
        ws.b.band[tip * (crate::components::timoshenko_beam::BAND + 1)] += hd * rv_tip[3] + hd * hd * ws.rp_tip[3];
        if ws.chol.refactor(&ws.b).is_err() {
            return false;
        }
        for j in 0..3 {
            ws.e_tip[j] = hd * rv_tip[j] + hd * hd * ws.rp_tip[j];
            ws.f_tip[j] = hd * rv_load[j][3] + hd * hd * ws.rp_load[j][3];
        }
        // Y = B⁻¹E
        ws.y_cols[0].copy_from_slice(&ws.e_phi);
        ws.chol.solve(&mut ws.y_cols[0]);
        for j in 0..3 {
            let col = &mut ws.y_cols[j + 1];
            col.iter_mut().for_each(|v| *v = 0.0);
            col[tip] = ws.e_tip[j];
            ws.chol.solve(col);
        }
        // D4 (border-border block of H)
        let mut d4 = Matrix4::zeros();
        if forcing {
            d4[(0, 0)] = 1.0;
        } else {
            d4[(0, 0)] = ws.j_phi + hd * rv_phi_om;
            d4[(0, 1)] = -m * yy + hd * rv_phi_xy[0] + hd * hd * ws.rp_phi_xy[0];
            d4[(0, 2)] = m * x + hd * rv_phi_xy[1] + hd * hd * ws.rp_phi_xy[1];
        }
        let m_load_phi = [-m * yy, m * x, 0.0];
        for i in 0..3 {
            d4[(i + 1, 0)] = m_load_phi[i] + hd * rv_load_om[i];
            for j in 0..3 {
                d4[(i + 1, j + 1)] = if i == j { m } else { 0.0 } + hd * rv_load[i][j] + hd * hd * ws.rp_load[i][j];
            }
        }
        // S4 = D4 − F·Y
        for k in 0..4 {
            let fy: f64 = ws.f_phi.iter().zip(&ws.y_cols[k]).map(|(a, b)| a * b).sum();
            d4[(0, k)] -= fy;
            for i in 0..3 {
                d4[(i + 1, k)] -= ws.f_tip[i] * ws.y_cols[k][tip];
            }
        }
        match d4.try_inverse() {
            Some(inv) if inv.iter().all(|v| v.is_finite()) => {
                ws.s4_inv = inv;
                true
            }
            _ => false,
        }
    }

    fn solve(&mut self, xv: &mut DVector<f64>) {
        let s = self.sys;
        let ws = &mut *self.ws;
        let hd = ws.hd;
        let nq = s.nq();
        let np = s.npos();
        let tip = s.beam.tip();
        let m = s.mass;
        let x = xv.as_mut_slice();
        let (bp, bv) = x.split_at_mut(np);
        let (bpq, bvq) = (&bp[1..1 + nq], &bv[1..1 + nq]);
        let bpl = [bp[1 + nq], bp[2 + nq], bp[3 + nq], bpq[tip]];
        let bvl = [bv[1 + nq], bv[2 + nq], bv[3 + nq]];
        let [xx, yy] = ws.xy;
        // q part of 𝓜 b_v − hd (∂r/∂p) b_p: c bv_φ + M bv_q − hd[(K − Ω²M) bp_q + tip terms]
        s.beam.mass.mul_into(bvq, &mut ws.w);
        BandMatrix::mul_pair_into(&s.beam.stiffness, &s.beam.mass, bpq, &mut ws.t1, &mut ws.t2);
        for i in 0..nq {
            ws.w[i] += s.beam.coupling[i] * bv[0] - hd * (ws.t1[i] - ws.om2 * ws.t2[i]);
        }
        ws.w[tip] -= hd * (ws.rp_tip[0] * bpl[0] + ws.rp_tip[1] * bpl[1] + ws.rp_tip[2] * bpl[2] + ws.rp_tip[3] * bpl[3]);
        // border part
        let mut rb = Vector4::zeros();
        if ws.forcing {
            rb[0] = bv[0];
        } else {
            let cb: f64 = s.beam.coupling.iter().zip(bvq).map(|(a, b)| a * b).sum();
            let rpq: f64 = ws.rp_phi_q.iter().zip(bpq).map(|(a, b)| a * b).sum();
            rb[0] = ws.j_phi * bv[0] + cb - m * yy * bvl[0] + m * xx * bvl[1] - hd * (rpq + ws.rp_phi_xy[0] * bpl[0] + ws.rp_phi_xy[1] * bpl[1]);
        }
        let m_load_phi = [-m * yy, m * xx, 0.0];
        for i in 0..3 {
            let rp: f64 = (0..4).map(|j| ws.rp_load[i][j] * bpl[j]).sum();
            rb[i + 1] = m_load_phi[i] * bv[0] + m * bvl[i] - hd * rp;
        }
        // block elimination: w ← B⁻¹ r_q, z_b = S4⁻¹ (r_b − F w), z_q = w − Y z_b
        ws.chol.solve(&mut ws.w);
        let fw: f64 = ws.f_phi.iter().zip(&ws.w).map(|(a, b)| a * b).sum();
        rb[0] -= fw;
        for i in 0..3 {
            rb[i + 1] -= ws.f_tip[i] * ws.w[tip];
        }
        let zb = ws.s4_inv * rb;
        for i in 0..nq {
            ws.w[i] -= ws.y_cols[0][i] * zb[0] + ws.y_cols[1][i] * zb[1] + ws.y_cols[2][i] * zb[2] + ws.y_cols[3][i] * zb[3];
        }
        bv[0] = zb[0];
        bv[1..1 + nq].copy_from_slice(&ws.w);
        bv[1 + nq] = zb[1];
        bv[2 + nq] = zb[2];
        bv[3 + nq] = zb[3];
        for i in 0..np {
            bp[i] += hd * bv[i];
        }
    }
}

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
    pub fn new(v: &Values) -> Result<Self, String> {
        let n_el = v.integer(vr::ELEMENTS);
        if !(1..=64).contains(&n_el) {
            return Err(format!("boom.elements = {} is outside its range [1, 64]", n_el));
        }
        let length = v.real(vr::BOOM_LENGTH);
        let foot_r = v.real(vr::FOOT_R);
        let radius = v.real(vr::LOAD_RADIUS);
        let reach = radius - foot_r;
        if !(reach > 0.0 && reach < length) {
            return Err(format!("load.radius = {} m must lie between boom.foot_radius = {} m and foot radius + boom.length = {} m", radius, foot_r, foot_r + length));
        }
        let section = BeamSection {
            youngs_modulus: v.real(vr::BOOM_E),
            shear_modulus: v.real(vr::BOOM_G),
            second_moment: v.real(vr::BOOM_I),
            shear_area: v.real(vr::BOOM_AS),
            mass_per_length: v.real(vr::BOOM_MU),
        };
        let section_in = BeamSection { second_moment: v.real(vr::BOOM_I_IN), shear_area: v.real(vr::BOOM_AS_IN), ..section };
        let gravity = v.real(vr::GRAVITY);
        let weight = (v.real(vr::LOAD_M) + v.real(vr::HOOK_M)) * gravity;
        let foot = [foot_r, v.real(vr::FOOT_H)];
        let mast = [v.real(vr::MAST_R), v.real(vr::MAST_H)];
        // In-plane static state: the boom angle is iterated so that the deflected tip (boom
        // weight, load hanging vertically, tie and axial elasticity) lies at load.radius.
        let mut reach = reach;
        let mut solved = None;
        for _ in 0..50 {
            if !(reach > 0.0 && reach < length) {
                return Err(format!("no boom angle puts the loaded tip at load.radius = {} m", radius));
            }
            let tb = TiedBoom::new(section_in, length, n_el as usize, reach / length, foot, mast, v.real(vr::TIE_A), v.real(vr::TIE_E), v.real(vr::BOOM_A));
            let st = tb.static_state(gravity, [0.0, -weight])?;
            let err = radius - (foot_r + reach + st.tip_displacement[0]);
            let done = err.abs() < 1e-10 * radius;
            solved = Some((tb, st));
            if done {
                break;
            }
            reach += err;
        }
        let (inplane, inplane_state) = solved.ok_or("in-plane static state not solved")?;
        if !(inplane_state.tie_force > 0.0) {
            return Err(format!("the ties would be in compression ({:.0} N): move mast.head_radius/head_height behind and above the boom", inplane_state.tie_force));
        }
        let (a_tie, _) = inplane.tie_projections();
        if a_tie.abs() < 1e-3 {
            return Err("the ties run along the boom axis and cannot hold it".into());
        }
        let cos_b = reach / length;
        let sin_b = (1.0 - cos_b * cos_b).sqrt();
        let boom_angle = sin_b.libm_atan2(cos_b);
        let mut beam = Cantilever::with_radius_profile(section, length, n_el as usize, &inplane.radius_profile(foot_r, &inplane_state));
        // static axial compression along the boom: at the tip −(T t̂ + (0, −W))·ê, growing with
        // the boom's own weight towards the foot
        let t_dir = inplane.tie_dir;
        let n_tip = -(inplane_state.tie_force * (t_dir[0] * cos_b + t_dir[1] * sin_b)) + weight * sin_b;
        let mu_g = v.real(vr::BOOM_MU) * gravity * sin_b;
        let le = length / n_el as f64;
        let axial_foot = n_tip + mu_g * length;
        if v.boolean(vr::GEOM) {
            let comp: Vec<f64> = (0..n_el as usize).map(|e| n_tip + mu_g * (length - (e as f64 + 0.5) * le)).collect();
            beam.add_geometric_stiffness(&comp, inplane_state.tie_force / inplane.tie_length);
        }
        let inplane_frequency = inplane.first_frequency()?;
        let lateral_frequency = lowest_frequency(&beam.stiffness, &beam.mass)?;
        let chol = BandCholesky::new(&beam.mass)?;
        let mut g = beam.coupling.clone();
        chol.solve(&mut g);
        let cg: f64 = beam.coupling.iter().zip(&g).map(|(a, b)| a * b).sum();
        let j_super = v.real(vr::SUPER_M) * v.real(vr::SUPER_RG).powi(2) + v.real(vr::CW_M) * v.real(vr::CW_R).powi(2);
        let j_eff0 = j_super + beam.slew_inertia - cg;
        if !(j_eff0 > 0.0) {
            return Err("superstructure.mass and radius_of_gyration give no rigid slewing inertia".into());
        }
        let l0 = v.real(vr::ROPE_L);
        let rope = RopeSpring { length: l0, stiffness: v.real(vr::ROPE_E) * v.real(vr::ROPE_A) / l0, damping: v.real(vr::ROPE_D) };
        let forcing = if v.boolean(vr::FORCING) {
            Some(TrapezoidProfile { speed: v.real(vr::F_SPEED), ramp: v.real(vr::F_RAMP), start: v.real(vr::F_START), brake: v.real(vr::F_BRAKE) })
        } else {
            None
        };
        let nq = beam.dofs();
        let sys = System {
            chol,
            g,
            j_eff0,
            j_super,
            mass: v.real(vr::LOAD_M) + v.real(vr::HOOK_M),
            rope,
            gear: v.real(vr::GEAR),
            gravity,
            tip_radius: radius,
            tip_height: v.real(vr::FOOT_H) + length * sin_b + inplane_state.tip_displacement[1],
            damping: v.real(vr::BOOM_DAMP),
            forcing,
            beam,
            inplane,
            inplane_state,
            boom_angle,
            axial_foot,
            inplane_frequency,
            lateral_frequency,
        };
        // tolerance scales: φ 1 rad, w 10 mm, θ 1 mrad, load 0.1 m; rates 0.01
        let mut nominal = vec![1.0];
        for _ in 0..n_el {
            nominal.extend_from_slice(&[0.01, 1e-3]);
        }
        nominal.extend_from_slice(&[0.1, 0.1, 0.1]);
        let nominal_v: Vec<f64> = nominal.iter().map(|x| x * 0.1).collect();
        nominal.extend(nominal_v);
        let n = nominal.len();
        let solver = Rosenbrock23Dyn::new(v.real(vr::RTOL), &nominal, 0.05).with_second_order(n / 2);
        let jac = JacWs::new(&sys)?;
        let mut me = SlewingMechanics {
            jac,
            structured: v.boolean(vr::STRUCTURED),
            out: DVector::zeros(n),
            sc: Scratch { rq: vec![0.0; nq], u: vec![0.0; nq], tmp: vec![0.0; nq], tmp2: vec![0.0; nq] },
            y: DVector::zeros(n),
            solver,
            offsets: (v.real(vr::OFFSET_R), v.real(vr::OFFSET_T)),
            sys,
        };
        me.y = me.static_state(v.real(vr::TIP_FORCE))?;
        Ok(me)
    }

    pub fn state(&self) -> &DVector<f64> {
        &self.y
    }
    /// Integrator statistics (accepted steps, rejected steps, rhs evaluations).
    pub fn stats(&self) -> (u64, u64, u64) {
        (self.solver.n_steps, self.solver.n_rejected, self.solver.n_rhs)
    }

    /// Static equilibrium at rest under gravity, load and the tip force (Newton, numerical
    /// Jacobian), then the initial load offsets.
    pub fn static_state(&mut self, f_tip: f64) -> Result<DVector<f64>, String> {
        let np = self.sys.npos();
        let n = 2 * np;
        let nq = self.sys.nq();
        let mut y = DVector::zeros(n);
        let w = self.sys.mass * self.sys.gravity;
        y[1 + nq] = self.sys.tip_radius;
        y[3 + nq] = self.sys.tip_height - self.sys.rope.static_length(w);
        // unknowns: q and the load position (φ is free: no static stiffness)
        let m = nq + 3;
        let mut out = vec![0.0; n];
        let mut sc = self.sc.clone();
        let mut sys = self.sys.clone();
        sys.forcing = None;
        let resid = |y: &DVector<f64>, r: &mut DVector<f64>, sc: &mut Scratch, out: &mut Vec<f64>| {
            // residual = accelerations of q and load with the mass matrix applied back: use the
            // forces directly (R_q and load forces at rest)
            let _ = sys.rhs(sc, 0.0, y.as_slice(), 0.0, f_tip, out);
            for i in 0..nq {
                r[i] = sc.rq[i];
            }
            for k in 0..3 {
                r[nq + k] = out[np + 1 + nq + k] * sys.mass;
            }
        };
        let mut r = DVector::zeros(m);
        let mut rp = DVector::zeros(m);
        for _ in 0..30 {
            resid(&y, &mut r, &mut sc, &mut out);
            let scale = w.max(1.0);
            if r.amax() < 1e-9 * scale {
                break;
            }
            let mut jac = DMatrix::zeros(m, m);
            for j in 0..m {
                let idx = 1 + j;
                let h = 1e-7 * y[idx].abs().max(1e-3);
                let keep = y[idx];
                y[idx] = keep + h;
                resid(&y, &mut rp, &mut sc, &mut out);
                y[idx] = keep;
                jac.set_column(j, &((&rp - &r) / h));
            }
            let dx = jac.lu().solve(&r).ok_or("static equilibrium: singular Jacobian")?;
            for j in 0..m {
                y[1 + j] -= dx[j];
            }
        }
        resid(&y, &mut r, &mut sc, &mut out);
        if !(r.amax() < 1e-6 * w.max(1.0)) {
            return Err(format!("static equilibrium not found (residual {:e} N)", r.amax()));
        }
        y[1 + nq] += self.offsets.0;
        y[2 + nq] += self.offsets.1;
        Ok(y)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The structured solve of W·k = b equals a dense solve with the Jacobian differenced
    /// column by column, on a moving, swinging, deflected state (driven and forced).
    #[test]
    fn structured_solve_matches_the_differenced_dense_jacobian() {
        for (forcing, hd) in [(false, 0.003), (false, 0.1), (true, 0.003), (true, 0.1)] {
            let mut v = Values::from_table(VARIABLES);
            v.set_boolean(vr::FORCING, forcing);
            let mut me = SlewingMechanics::new(&v).unwrap();
            let n = me.y.len();
            let np = n / 2;
            let nq = me.sys.nq();
            let mut y = me.y.clone();
            for i in 0..n {
                y[i] += 1e-2 * ((i as f64) * 0.77).sin() * if i < np { 1.0 } else { 0.3 };
            }
            y[np] = 0.05; // Ω
            y[1 + nq] += 0.8; // radial swing
            let (torque, t) = (120.0, 3.0);
            let sys = me.sys.clone();
            let mut sc = me.sc.clone();
            let mut f0 = DVector::zeros(n);
            sys.rhs(&mut sc, t, y.as_slice(), torque, 0.0, f0.as_mut_slice());
            let mut jac = DMatrix::zeros(n, n);
            let mut fp = DVector::zeros(n);
            let mut fm = DVector::zeros(n);
            for j in 0..n {
                let h = 1e-4 * y[j].abs().max(1e-3); // central: truncation ~1e-8, round-off small
                let mut yp = y.clone();
                yp[j] += h;
                sys.rhs(&mut sc, t, yp.as_slice(), torque, 0.0, fp.as_mut_slice());
                yp[j] -= 2.0 * h;
                sys.rhs(&mut sc, t, yp.as_slice(), torque, 0.0, fm.as_mut_slice());
                jac.set_column(j, &((&fp - &fm) / (2.0 * h)));
            }
            let w = DMatrix::identity(n, n) - &jac * hd;
            let b = DVector::from_iterator(n, (0..n).map(|i| ((i as f64) * 1.3).cos()));
            let dense = w.lu().solve(&b).unwrap();
            let mut lin = Structured { sys: &sys, ws: &mut me.jac };
            assert!(lin.factor(t, &y, &f0, hd));
            let mut k = b.clone();
            lin.solve(&mut k);
            let err = (&k - &dense).amax() / dense.amax();
            assert!(err < 1e-6, "forcing {}: structured vs dense relative error {:e}", forcing, err);
        }
    }
}
