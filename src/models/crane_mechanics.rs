//! Seed 000 mechanics FMU: a flexible luffing boom driven by a cylinder force, with a
//! point-mass payload swinging on an elastic rope from the boom tip (seed 000, Fig. 2 and 4,
//! eqs. 5–18, Section 5 assumptions (1)–(2)).
//!
//! Generalised coordinates `g = (θ, q, x_L, y_L)`: boom angle (floating tangent frame at the
//! foot A), 2n elastic coordinates of n Euler–Bernoulli elements (see
//! [`FlexibleBoom`]), payload position. Equations (Lagrange, constant mass matrix):
//! `M·g'' = Q_g + Q_el + Q_cyl + Q_rope`, with
//! * cylinder (virtual work, eqs. 7–18): `Q_cyl = F·∂l/∂g`, l = |P(θ, q) − C| the pin-to-pin
//!   length, P = R(θ)·(s_P − d_P·w'(s_P), d_P + w(s_P)) on the deformed boom;
//! * rope: tip T = R(θ)·(L, w(L)), tension `T = max(0, k(l_r − l_0) + d·l_r')` along the rope,
//!   acting on the tip (through ∂T/∂θ, ∂T/∂w(L)) and on the payload;
//! * gravity on boom and payload; elastic forces −K q; structural (Rayleigh, stiffness-
//!   proportional) damping −βK q̇ with β = 2ζ₁/ω₁; end stops of the cylinder stroke.
//!
//! Integration: Rosenbrock23Dyn's structured path with [`MechJacobian`] (constant band blocks,
//! analytic gravity border, local differences of the cylinder and rope forces, bordered-band
//! solve): O(n) per step in the element count, no allocation in doStep.
//!
//! At initialisation the static equilibrium at `boom.initial_angle` is solved (elastic
//! deflection, rope stretch, payload hanging straight below the tip) together with the
//! cylinder force that holds it (`cylinder.initial_force`, for the drive FMU's start).

use crate::portable_math::PortableMath;
use crate::components::elastic_rope::ElasticRope;
use crate::components::end_stop::EndStop;
use crate::components::flexible_boom::{FlexibleBoom, ShapeAt};
use crate::fmi::model::{Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::fmi::vars::Var;
use crate::solver::bordered_band::{Band, BorderedBand};
use crate::solver::{Rosenbrock23Dyn, StructuredJacobian};
use nalgebra::{DVector, Vector2};

pub mod vr {
    pub const TIME: u32 = 0;
    pub const FORCE: u32 = 1;
    pub const VELOCITY: u32 = 2;
    pub const POSITION: u32 = 3;
    pub const LENGTH: u32 = 4;
    pub const ANGLE: u32 = 5;
    pub const ANGULAR_VELOCITY: u32 = 6;
    pub const ANGULAR_ACCELERATION: u32 = 7;
    pub const TIP_DEFLECTION: u32 = 8;
    pub const ROPE_FORCE: u32 = 9;
    pub const SWING_ANGLE: u32 = 10;
    pub const FOOT_X: u32 = 11;
    pub const FOOT_Y: u32 = 12;
    pub const FOOT: u32 = 13;
    pub const TIP_X: u32 = 14;
    pub const TIP_Y: u32 = 15;
    pub const PAYLOAD_X: u32 = 16;
    pub const PAYLOAD_Y: u32 = 17;
    pub const LEVER_ARM: u32 = 18;
    pub const ENERGY: u32 = 19;
    pub const BASE_X: u32 = 20;
    pub const BASE_Y: u32 = 21;
    pub const EYE_S: u32 = 22;
    pub const EYE_D: u32 = 23;
    pub const BOOM_L: u32 = 24;
    pub const BOOM_M: u32 = 25;
    pub const BOOM_EI: u32 = 26;
    pub const ELEMENTS: u32 = 27;
    pub const ANGLE0: u32 = 28;
    pub const PAYLOAD_M: u32 = 29;
    pub const SWING0: u32 = 30;
    pub const ROPE_L: u32 = 31;
    pub const ROPE_A: u32 = 32;
    pub const ROPE_E: u32 = 33;
    pub const ROPE_D: u32 = 34;
    pub const GRAVITY: u32 = 35;
    pub const L_MIN: u32 = 36;
    pub const STROKE: u32 = 37;
    pub const STOP_K: u32 = 38;
    pub const STOP_D: u32 = 39;
    pub const RTOL: u32 = 40;
    pub const F0: u32 = 41;
    pub const FREQ1: u32 = 42;
    pub const FREQ2: u32 = 43;
    pub const ROPE_K: u32 = 44;
    pub const PEND_L: u32 = 45;
    pub const BOOM_ZETA: u32 = 46;
}

/// Direct feedthrough of the cylinder force (the accelerations and the joint reaction).
const F: &[u32] = &[vr::FORCE];

pub static VARIABLES: &[Var] = &[
    Var::time(vr::TIME),
    Var::input(vr::FORCE, "cylinder.force", 0.0, "N", "Force of the luffing cylinder on its eyes, positive pushing (extending); from the drive FMU").display("kN"),
    Var::output(vr::VELOCITY, "cylinder.velocity", "m/s", "Piston velocity = rate of the pin-to-pin length l, positive extending (seed 000, eq. 25-26)").display("mm/s"),
    Var::output(vr::POSITION, "cylinder.position", "m", "Piston stroke position x = l - cylinder.min_length (seed 000, eq. 7)").display("mm"),
    Var::output(vr::LENGTH, "cylinder.length", "m", "Cylinder pin-to-pin length l between the base C and the eye P on the deformed boom"),
    Var::output(vr::ANGLE, "boom.angle", "rad", "Boom angle above horizontal: angle of the floating (tangent) frame at the foot, as an angle sensor at the foot measures it").display("deg"),
    Var::output(vr::ANGULAR_VELOCITY, "boom.angular_velocity", "rad/s", "Rate of boom.angle").display("deg/s"),
    Var::output(vr::ANGULAR_ACCELERATION, "boom.angular_acceleration", "rad/s2", "Angular acceleration of the floating frame").depends(F),
    Var::output(vr::TIP_DEFLECTION, "boom.tip_deflection", "m", "Elastic bending deflection w(L) of the boom tip normal to the boom frame, positive towards the upper side (negative = sagging)").display("mm"),
    Var::output(vr::ROPE_FORCE, "rope.force", "N", "Rope tension (0 when slack)").display("kN"),
    Var::output(vr::SWING_ANGLE, "payload.swing_angle", "rad", "Angle of the rope from the vertical, positive when the payload is further out (+x) than the tip").display("deg"),
    Var::output(vr::FOOT_X, "foot.force_x", "N", "Force of the foot joint A on the boom, horizontal component").display("kN").depends(F),
    Var::output(vr::FOOT_Y, "foot.force_y", "N", "Force of the foot joint A on the boom, vertical component").display("kN").depends(F),
    Var::output(vr::FOOT, "foot.force", "N", "Magnitude of the joint reaction at the boom foot A").display("kN").depends(F),
    Var::output(vr::TIP_X, "boom.tip_x", "m", "Horizontal position of the deformed boom tip (foot A at the origin)"),
    Var::output(vr::TIP_Y, "boom.tip_y", "m", "Vertical position of the deformed boom tip"),
    Var::output(vr::PAYLOAD_X, "payload.x", "m", "Horizontal payload position"),
    Var::output(vr::PAYLOAD_Y, "payload.y", "m", "Vertical payload position"),
    Var::output(vr::LEVER_ARM, "cylinder.lever_arm", "m", "dl/dtheta: moment arm of the cylinder force about the foot (at the current deflection)"),
    Var::output(vr::ENERGY, "mechanics.energy", "J", "Kinetic + gravitational + elastic (boom bending, rope, end stops) energy of boom and payload; datum y = 0 at the foot").display("kJ"),
    Var::param(vr::BASE_X, "geometry.base_x", 1.0, "m", "Cylinder base C, horizontal position relative to the boom foot A (assumption, seed-models.md 1)"),
    Var::param(vr::BASE_Y, "geometry.base_y", -2.2, "m", "Cylinder base C, vertical position relative to the boom foot A (assumption)"),
    Var::param(vr::EYE_S, "geometry.eye_position", 7.0, "m", "Cylinder eye P on the boom: arc length from the foot along the boom axis (assumption)").positive(),
    Var::param(vr::EYE_D, "geometry.eye_offset", -0.5, "m", "Cylinder eye P: offset normal to the boom axis, negative = below (assumption; rigidly attached to the cross-section)"),
    Var::param(vr::BOOM_L, "boom.length", 30.0, "m", "Boom length L from the foot to the rope sheave at the tip (assumption: mid-size truck crane)").positive(),
    Var::param(vr::BOOM_M, "boom.mass", 8000.0, "kg", "Boom mass, uniformly distributed along L (assumption)").positive(),
    Var::param(vr::BOOM_EI, "boom.bending_stiffness", 8.4e8, "N.m2", "Bending stiffness EI in the luffing plane, uniform (assumption: first clamped bending mode 1.1 Hz)").positive(),
    Var::int_param(vr::ELEMENTS, "boom.elements", 6, "Number of Euler-Bernoulli beam elements (cubic Hermite); 6 resolves the first two bending modes to 0.01 % and 0.2 %").range(1.0, 128.0),
    Var::param(vr::ANGLE0, "boom.initial_angle", 0.174_532_925_199_432_95, "rad", "Boom angle at the start; boom, rope and payload start in static equilibrium there").display("deg").range(-0.3, 1.45),
    Var::param(vr::PAYLOAD_M, "payload.mass", 5300.0, "kg", "Payload point mass including the hook block (assumption)").positive(),
    Var::param(vr::SWING0, "payload.initial_swing_angle", 0.0, "rad", "Initial swing angle of the payload (released at rest; 0 = hanging still)").display("deg").range(-0.5, 0.5),
    Var::param(vr::ROPE_L, "rope.length", 10.0, "m", "Unstretched rope length from the tip to the payload (no hoisting during luffing)").positive(),
    Var::param(vr::ROPE_A, "rope.area", 2e-4, "m2", "Metallic cross-section of the rope (all falls together; assumption)").display("mm2").positive(),
    Var::param(vr::ROPE_E, "rope.youngs_modulus", 1e11, "Pa", "Young's modulus of the wire rope (assumption: 100 GPa for stranded steel rope)").display("MPa").positive(),
    Var::param(vr::ROPE_D, "rope.damping", 2e3, "N.s/m", "Axial rope damping (assumption: about 1 % of critical for the bounce mode)").min(0.0),
    Var::param(vr::GRAVITY, "gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    Var::param(vr::L_MIN, "cylinder.min_length", 6.2, "m", "Pin-to-pin length of the fully retracted cylinder (stroke position 0)").positive(),
    Var::param(vr::STROKE, "cylinder.stroke", 2.8, "m", "Cylinder stroke (end stops at 0 and at the stroke)").positive(),
    Var::param(vr::STOP_K, "cylinder.end_stop_stiffness", 1e9, "N/m", "Stiffness of the cylinder end stops").positive(),
    Var::param(vr::STOP_D, "cylinder.end_stop_damping", 1e6, "N.s/m", "Damping of the cylinder end stops").min(0.0),
    Var::param(vr::RTOL, "solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    Var::calculated(vr::F0, "cylinder.initial_force", "N", "Cylinder force that holds boom and payload in the initial static equilibrium (give it to the drive FMU's parameter of the same name)").display("kN"),
    Var::calculated(vr::FREQ1, "boom.frequency_1", "Hz", "First bending frequency of the boom model clamped at the foot, without payload (FE eigenvalue)"),
    Var::calculated(vr::FREQ2, "boom.frequency_2", "Hz", "Second bending frequency of the boom model clamped at the foot, without payload"),
    Var::calculated(vr::ROPE_K, "rope.stiffness", "N/m", "Rope stiffness E*A/l0"),
    Var::calculated(vr::PEND_L, "payload.pendulum_length", "m", "Statically stretched rope length l0 + m*g/k (pendulum length)"),
    Var::param(vr::BOOM_ZETA, "boom.damping_ratio", 0.015, "", "Structural damping of the boom: ratio of critical damping of its first clamped bending mode, stiffness-proportional (Rayleigh, C = beta*K with beta = 2*zeta/omega_1; higher modes more). Assumption: 1.5 %, typical of welded steel booms; 0 = undamped (seed assumption (2), energy checks)").range(0.0, 0.5),
];

pub static INFO: ModelInfo = ModelInfo {
    model_name: "CraneLuffingMechanics",
    identifier: "crane_luffing_mechanics",
    description: "Seed 000 crane luffing: flexible boom (floating frame, Euler-Bernoulli elements) luffed by a cylinder, point-mass payload on an elastic rope; input cylinder force, outputs piston motion, boom angle, tip deflection, rope force, swing angle, foot reaction",
    source: "seed 000 (Dynamic responses of hydraulic crane during luffing motion), Sections 3 and 5, eqs. 5-18; parameters from shared/seed-models.md section 1",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 80.5, step_size: 1e-3, tolerance: 1e-6 }, // seed 000: the 10 -> 60 deg luff (0.8 deg/s from 1 s) and 15 s of hold
    create: |v| Ok(Box::new(CraneMechanics::new(v)?)),
    equations_html: "<p><b>Run alone</b> (default experiment, inputs at their start values): cylinder.force = 0: nothing holds the boom, it falls from 10&deg; onto the cylinder's retracted end stop and the payload swings. The luff needs the drive FMU and a desired-angle profile (seed scenario: 10&rarr;60&deg; at 0.8&deg;/s from 1 s, 80.5 s).</p>\
<p>Coordinates g = (&theta;, q, x<sub>L</sub>, y<sub>L</sub>): boom angle of the floating frame, 2n nodal bending DOFs (w, w') of n Hermite beam elements clamped in the frame at the foot, payload position.</p>\
<p>M g'' = Q, with constant M = [[J<sub>0</sub>, c<sup>T</sup>, 0], [c, M<sub>ee</sub>, 0], [0, 0, m<sub>L</sub>I]], J<sub>0</sub> = &int;&mu;s&sup2;ds, c = &int;&mu;s&phi;ds (eq. 5-6).</p>\
<ul><li>gravity: V = g(sin&theta;&middot;S<sub>1</sub> + cos&theta;&middot;f<sup>T</sup>q) + m<sub>L</sub>g y<sub>L</sub>; elastic: &minus;Kq</li>\
<li>cylinder (virtual work, eq. 7-18): Q = F&middot;&part;l/&part;g, l = |P &minus; C|, P = R(&theta;)(s<sub>P</sub> &minus; d<sub>P</sub>w'(s<sub>P</sub>), d<sub>P</sub> + w(s<sub>P</sub>))</li>\
<li>rope: T = max(0, k(l<sub>r</sub> &minus; l<sub>0</sub>) + d l<sub>r</sub>'), k = EA/l<sub>0</sub>, between the tip R(&theta;)(L, w(L)) and the payload</li></ul>",
    capabilities: crate::fmi::model::Capabilities::BASIC,
    domain: &super::units::DOMAIN,
};

/// Everything the equations give at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct MechEval {
    pub length: f64,
    pub velocity: f64,
    pub lever_arm: f64,
    pub stop_force: f64,
    pub tip: Vector2<f64>,
    pub tip_velocity: Vector2<f64>,
    pub rope_length: f64,
    pub rope_force: f64,
    pub rope_dir: Vector2<f64>,
    pub swing_angle: f64,
    pub foot: Vector2<f64>,
    pub angular_acceleration: f64,
}

/// Work vectors of one right-hand-side evaluation (no allocation per step).
#[derive(Clone, Debug)]
struct Work {
    qb: DVector<f64>,
    acc: DVector<f64>,
    kq: DVector<f64>,
}

/// Position-dependent quantities of the cylinder and rope forces (see
/// `CraneMechanics::local_geometry`).
#[derive(Clone, Copy, Debug)]
struct LocalGeometry {
    l: f64,
    dl_dth: f64,
    dl_dq: [f64; 4],
    tip: Vector2<f64>,
    e2: Vector2<f64>,
    lr: f64,
    e: Vector2<f64>,
}

/// Most coordinates touched by the cylinder and the rope: θ, 4 eye DOFs, the tip DOF, payload.
const NLOC: usize = 8;

/// Work of the structured Jacobian (allocated once; see [`MechJacobian`]).
#[derive(Clone, Debug)]
struct JacWork {
    /// W's acceleration block S = M − hd·D − hd²·K_Q in the order (q, θ, x_L, y_L).
    s: BorderedBand,
    /// ∂Q_b/∂g_a and ∂Q_b/∂ġ_a of the local (cylinder, end stop, rope) forces.
    kloc: [[f64; NLOC]; NLOC],
    dloc: [[f64; NLOC]; NLOC],
    /// Gravity stiffness: ∂Q_θ/∂θ and g·sin θ (∂Q_θ/∂q = ∂Q_q/∂θ = g sin θ f).
    k_tt: f64,
    g_sin: f64,
    hd: f64,
    ytmp: DVector<f64>,
    r: Vec<f64>,
}

#[derive(Clone, Debug)]
pub struct CraneMechanics {
    boom: FlexibleBoom,
    rope: ElasticRope,
    stop: EndStop,
    base: Vector2<f64>,
    eye_s: f64,
    eye_d: f64,
    eye_shape: ShapeAt,
    payload_mass: f64,
    gravity: f64,
    l_min: f64,
    stroke: f64,
    theta0: f64,
    swing0: f64,
    /// Elastic mass and stiffness matrices in band storage (half bandwidth 3).
    mee: Band,
    kband: Band,
    /// LU of M_ee, X = M_ee⁻¹ c and the Schur complement J0 − cᵀX of the boom mass block
    /// [[J0, cᵀ], [c, M_ee]] (arrow structure: O(n) solve).
    mee_lu: Band,
    x_c: Vec<f64>,
    m_schur: f64,
    /// Generalised coordinates the cylinder and the rope act on (deduplicated), their count,
    /// and the slot of θ, of each eye DOF, of the tip DOF and of the payload (x, y).
    loc: [usize; NLOC],
    nloc: usize,
    eye_slot: [usize; 4],
    tip_slot: usize,
    /// Nominal magnitudes of the states (difference increments of the local Jacobian).
    nominal: Vec<f64>,
    jw: Option<JacWork>,
    /// Number of boom coordinates 1 + 2n.
    nb: usize,
    /// Number of generalised coordinates nb + 2.
    ng: usize,
    initial_force: f64,
    /// Stiffness-proportional structural damping coefficient β [s] (C = β K).
    beta: f64,
    /// Clamped bending frequencies [Hz] (computed once).
    frequencies: Vec<f64>,
    y: DVector<f64>,
    solver: Rosenbrock23Dyn,
    work: Work,
}

#[inline]
fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

#[inline]
fn rot(s: f64, c: f64, v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl CraneMechanics {
    pub fn new(v: &Values) -> Result<Self, String> {
        let n_el = v.integer(vr::ELEMENTS);
        if !(1..=128).contains(&n_el) {
            return Err(format!("boom.elements = {} must be in [1, 128]", n_el));
        }
        let length = v.real(vr::BOOM_L);
        let eye_s = v.real(vr::EYE_S);
        if eye_s >= length {
            return Err(format!("geometry.eye_position = {} m must lie on the boom (< boom.length = {} m)", eye_s, length));
        }
        let boom = FlexibleBoom::new(length, v.real(vr::BOOM_M), v.real(vr::BOOM_EI), n_el as usize);
        let nq = boom.dofs();
        let nb = 1 + nq;
        let ng = nb + 2;
        let mee = Band::from_dense(&boom.mass, 3);
        let kband = Band::from_dense(&boom.stiffness, 3);
        let mut mee_lu = mee.clone();
        if !mee_lu.factor() {
            return Err("boom mass matrix is singular".into());
        }
        let mut x_c: Vec<f64> = boom.coupling.iter().copied().collect();
        mee_lu.solve(&mut x_c);
        let m_schur = boom.inertia_foot - boom.coupling.iter().zip(&x_c).map(|(a, b)| a * b).sum::<f64>();
        if !(m_schur > 0.0) {
            return Err("boom mass matrix is not positive definite".into());
        }
        let rope = ElasticRope { length: v.real(vr::ROPE_L), area: v.real(vr::ROPE_A), youngs_modulus: v.real(vr::ROPE_E), damping: v.real(vr::ROPE_D) };
        let rtol = v.real(vr::RTOL);
        // Nominal magnitudes (absolute tolerance = rel * nominal): angle 1 rad, deflections
        // 1 m, slopes 0.1, payload position 10 m; rates: 0.1 rad/s, 1 m/s, 0.1 1/s, 1 m/s.
        let mut nominal = vec![0.0; 2 * ng];
        nominal[0] = 1.0;
        nominal[ng] = 0.1;
        for i in 0..nq {
            let defl = i % 2 == 0;
            nominal[1 + i] = if defl { 1.0 } else { 0.1 };
            nominal[ng + 1 + i] = if defl { 1.0 } else { 0.1 };
        }
        for k in 0..2 {
            nominal[nb + k] = 10.0;
            nominal[ng + nb + k] = 1.0;
        }
        let eye_shape = boom.shape_at(eye_s);
        // Local coordinates: θ, eye DOFs, tip DOF, payload (deduplicated).
        let mut loc = [0usize; NLOC];
        let mut nloc = 1;
        let slot_of = |g: usize, loc: &mut [usize; NLOC], nloc: &mut usize| -> usize {
            if let Some(k) = loc[..*nloc].iter().position(|&x| x == g) {
                return k;
            }
            loc[*nloc] = g;
            *nloc += 1;
            *nloc - 1
        };
        let mut eye_slot = [usize::MAX; 4];
        for k in 0..4 {
            if let Some(i) = eye_shape.dofs[k] {
                eye_slot[k] = slot_of(1 + i, &mut loc, &mut nloc);
            }
        }
        let tip_slot = slot_of(1 + boom.tip_dof(), &mut loc, &mut nloc);
        slot_of(nb, &mut loc, &mut nloc);
        slot_of(nb + 1, &mut loc, &mut nloc);
        let jw = JacWork {
            s: BorderedBand::zeros(nq, 3, 3),
            kloc: [[0.0; NLOC]; NLOC],
            dloc: [[0.0; NLOC]; NLOC],
            k_tt: 0.0,
            g_sin: 0.0,
            hd: 0.0,
            ytmp: DVector::zeros(2 * ng),
            r: vec![0.0; ng],
        };
        let mut m = CraneMechanics {
            boom,
            rope,
            stop: EndStop { stiffness: v.real(vr::STOP_K), damping: v.real(vr::STOP_D) },
            base: Vector2::new(v.real(vr::BASE_X), v.real(vr::BASE_Y)),
            eye_s,
            eye_d: v.real(vr::EYE_D),
            eye_shape,
            payload_mass: v.real(vr::PAYLOAD_M),
            gravity: v.real(vr::GRAVITY),
            l_min: v.real(vr::L_MIN),
            stroke: v.real(vr::STROKE),
            theta0: v.real(vr::ANGLE0),
            swing0: v.real(vr::SWING0),
            mee,
            kband,
            mee_lu,
            x_c,
            m_schur,
            loc,
            nloc,
            eye_slot,
            tip_slot,
            nominal: nominal.clone(),
            jw: Some(jw),
            nb,
            ng,
            initial_force: 0.0,
            beta: 0.0,
            frequencies: Vec::new(),
            y: DVector::zeros(2 * ng),
            solver: Rosenbrock23Dyn::new(rtol, &nominal, 0.05),
            work: Work { qb: DVector::zeros(nb), acc: DVector::zeros(nb), kq: DVector::zeros(nq) },
        };
        m.frequencies = m.boom.clamped_frequencies();
        // Rayleigh: ζ_k = β ω_k / 2, so β = 2 ζ_1 / ω_1.
        m.beta = 2.0 * v.real(vr::BOOM_ZETA) / (2.0 * std::f64::consts::PI * m.frequencies[0]);
        m.solve_static()?;
        Ok(m)
    }

    pub fn boom(&self) -> &FlexibleBoom {
        &self.boom
    }
    pub fn state(&self) -> &DVector<f64> {
        &self.y
    }
    pub fn initial_force(&self) -> f64 {
        self.initial_force
    }
    /// Integrator statistics (accepted steps, rejected steps, right-hand-side evaluations).
    pub fn solver_stats(&self) -> (u64, u64, u64) {
        (self.solver.n_steps, self.solver.n_rejected, self.solver.n_rhs)
    }

    /// Generalised forces of the cylinder (with its end stops) and of the rope, at the local
    /// coordinates `self.loc` (into `out`, by slot); O(1). Also the geometric quantities.
    fn local_forces(&self, y: &DVector<f64>, force: f64, out: &mut [f64; NLOC]) -> MechEval {
        let g = self.local_geometry(y);
        self.local_forces_at(&g, y, force, out)
    }

    /// The position-dependent part of [`CraneMechanics::local_forces`] (cylinder eye, pin
    /// distance and its gradient, rope direction); it depends on θ, q and the payload position
    /// only, so the velocity columns of the local Jacobian reuse it.
    fn local_geometry(&self, y: &DVector<f64>) -> LocalGeometry {
        let (nb, nq) = (self.nb, self.nb - 1);
        let th = y[0];
        let q = &y.as_slice()[1..1 + nq];
        let (s, c) = th.libm_sin_cos();
        // Cylinder eye on the deformed boom.
        let (wp, dwp) = self.eye_shape.eval(q);
        let p = rot(s, c, Vector2::new(self.eye_s - self.eye_d * dwp, self.eye_d + wp));
        let d = p - self.base;
        let l = d.norm();
        let u = d / l;
        let dl_dth = u.dot(&perp(p));
        let mut dl_dq = [0.0; 4];
        for k in 0..4 {
            if self.eye_shape.dofs[k].is_some() {
                let dv = rot(s, c, Vector2::new(-self.eye_d * self.eye_shape.dphi[k], self.eye_shape.phi[k]));
                dl_dq[k] = u.dot(&dv);
            }
        }
        // Rope between the tip and the payload.
        let it = self.boom.tip_dof();
        let tip = rot(s, c, Vector2::new(self.boom.length, q[it]));
        let e2 = Vector2::new(-s, c);
        let rl = Vector2::new(y[nb], y[nb + 1]);
        let dr = rl - tip;
        let lr = dr.norm();
        let e = dr / lr;
        LocalGeometry { l, dl_dth, dl_dq, tip, e2, lr, e }
    }

    /// [`CraneMechanics::local_forces`] with the geometry `g` of the positions of `y`.
    fn local_forces_at(&self, g: &LocalGeometry, y: &DVector<f64>, force: f64, out: &mut [f64; NLOC]) -> MechEval {
        let (nb, ng, nq) = (self.nb, self.ng, self.nb - 1);
        let om = y[ng];
        let qd = &y.as_slice()[ng + 1..ng + 1 + nq];
        let (l, dl_dth, dl_dq, tip, e2, lr, e) = (g.l, g.dl_dth, g.dl_dq, g.tip, g.e2, g.lr, g.e);
        let mut ldot = dl_dth * om;
        for k in 0..4 {
            if let Some(i) = self.eye_shape.dofs[k] {
                ldot += dl_dq[k] * qd[i];
            }
        }
        let x = l - self.l_min;
        let stop = self.stop.force(-x, -ldot) - self.stop.force(x - self.stroke, ldot);
        let f = force + stop;
        let it = self.boom.tip_dof();
        let tip_v = perp(tip) * om + e2 * qd[it];
        let vl = Vector2::new(y[ng + nb], y[ng + nb + 1]);
        let lr_dot = e.dot(&(vl - tip_v));
        let tension = self.rope.tension(lr, lr_dot);
        let f_tip = e * tension;
        *out = [0.0; NLOC];
        out[0] = f * dl_dth + f_tip.dot(&perp(tip)); // virtual work of cylinder and rope on θ
        for k in 0..4 {
            if self.eye_shape.dofs[k].is_some() {
                out[self.eye_slot[k]] += f * dl_dq[k]; // eq. 7-18: F ∂l/∂q at the eye
            }
        }
        out[self.tip_slot] += f_tip.dot(&e2);
        out[self.nloc - 2] = -f_tip.x;
        out[self.nloc - 1] = -f_tip.y;
        MechEval {
            length: l,
            velocity: ldot,
            lever_arm: dl_dth,
            stop_force: stop,
            tip,
            tip_velocity: tip_v,
            rope_length: lr,
            rope_force: tension,
            rope_dir: e,
            swing_angle: 0.0, // set by evaluate_with (outputs only: no atan2 per right-hand side)
            foot: Vector2::zeros(),
            angular_acceleration: 0.0,
        }
    }

    /// Generalised forces on the boom coordinates (into `w.qb`; `w.kq` = K q + β K q̇) and the
    /// payload force, at state `y` under cylinder force `force`: gravity, elasticity and
    /// structural damping (band, O(n)) plus the local cylinder and rope forces.
    fn forces(&self, y: &DVector<f64>, force: f64, w: &mut Work) -> (MechEval, Vector2<f64>) {
        let (ng, nq) = (self.ng, self.nb - 1);
        let mut loc = [0.0; NLOC];
        let ev = self.local_forces(y, force, &mut loc);
        let q = &y.as_slice()[1..1 + nq];
        let qd = &y.as_slice()[ng + 1..ng + 1 + nq];
        let (s, c) = y[0].libm_sin_cos();
        let g = self.gravity;
        let fq = self.boom.gravity_vector.dot(&y.rows(1, nq));
        w.kq.fill(0.0);
        if self.beta > 0.0 {
            self.kband.mul_add2(1.0, q, self.beta, qd, w.kq.as_mut_slice()); // K q + structural damping β K q̇
        } else {
            self.kband.mul_add(1.0, q, w.kq.as_mut_slice());
        }
        w.qb[0] = -g * self.boom.first_moment * c + g * s * fq;
        for i in 0..nq {
            w.qb[1 + i] = -g * c * self.boom.gravity_vector[i] - w.kq[i];
        }
        for k in 0..self.nloc - 2 {
            w.qb[self.loc[k]] += loc[k];
        }
        let f_payload = Vector2::new(loc[self.nloc - 2], loc[self.nloc - 1] - self.payload_mass * g);
        (ev, f_payload)
    }

    /// Boom accelerations from the boom forces: [[J0, cᵀ], [c, M_ee]] a = Q (arrow solve).
    fn boom_accelerations(&self, w: &mut Work) {
        let nq = self.nb - 1;
        let a = w.acc.as_mut_slice();
        a[1..].copy_from_slice(&w.qb.as_slice()[1..]);
        self.mee_lu.solve(&mut a[1..]);
        let cy: f64 = self.boom.coupling.iter().zip(&a[1..]).map(|(c, y)| c * y).sum();
        let a0 = (w.qb[0] - cy) / self.m_schur;
        a[0] = a0;
        for i in 0..nq {
            a[1 + i] -= self.x_c[i] * a0;
        }
    }

    /// y' = (ġ, M⁻¹Q) into `dy`.
    fn rhs(&self, y: &DVector<f64>, force: f64, dy: &mut DVector<f64>, w: &mut Work) {
        let (nb, ng) = (self.nb, self.ng);
        let (_, fp) = self.forces(y, force, w);
        self.boom_accelerations(w);
        for i in 0..ng {
            dy[i] = y[ng + i];
        }
        for i in 0..nb {
            dy[ng + i] = w.acc[i];
        }
        dy[ng + nb] = fp.x / self.payload_mass;
        dy[ng + nb + 1] = fp.y / self.payload_mass;
    }

    /// State derivative y' at `y` under cylinder force `force` (allocates; for analysis and
    /// monolithic linearisation outside doStep).
    pub fn derivatives(&self, y: &DVector<f64>, force: f64) -> DVector<f64> {
        let mut w = self.work.clone();
        let mut dy = DVector::zeros(y.len());
        self.rhs(y, force, &mut dy, &mut w);
        dy
    }

    /// Full evaluation for outputs: accelerations, foot reaction (allocates a work copy).
    pub fn evaluate(&self, y: &DVector<f64>, force: f64) -> MechEval {
        let mut w = self.work.clone();
        self.evaluate_with(y, force, &mut w)
    }

    fn evaluate_with(&self, y: &DVector<f64>, force: f64, w: &mut Work) -> MechEval {
        let (mut ev, _) = self.forces(y, force, w);
        ev.swing_angle = (y[self.nb] - ev.tip.x).libm_atan2(ev.tip.y - y[self.nb + 1]);
        self.boom_accelerations(w);
        let (ng, nq) = (self.ng, self.nb - 1);
        let th = y[0];
        let om = y[ng];
        let (s, c) = th.libm_sin_cos();
        let al = w.acc[0];
        let f = &self.boom.gravity_vector;
        let (fq, fqd, fqdd) = (f.dot(&y.rows(1, nq)), f.dot(&y.rows(ng + 1, nq)), f.dot(&w.acc.rows(1, nq)));
        // Momentum of the boom: ∫μ r ds = R(θ)(S1, fᵀq); m a_G = its second derivative.
        let rm = rot(s, c, Vector2::new(self.boom.first_moment, fq));
        let rmd = rot(s, c, Vector2::new(0.0, fqd));
        let rmdd = rot(s, c, Vector2::new(0.0, fqdd));
        let ma = -rm * (om * om) + perp(rm) * al + perp(rmd) * (2.0 * om) + rmdd;
        // Cylinder force on the boom at P, along C→P.
        let (wp, dwp) = self.eye_shape.eval(&y.as_slice()[1..1 + nq]);
        let p = rot(s, c, Vector2::new(self.eye_s - self.eye_d * dwp, self.eye_d + wp));
        let u = (p - self.base).normalize();
        let f_cyl = u * (force + ev.stop_force);
        let weight = Vector2::new(0.0, -self.boom.total_mass() * self.gravity);
        ev.foot = ma - f_cyl - ev.rope_dir * ev.rope_force - weight;
        ev.angular_acceleration = al;
        ev
    }

    /// Total mechanical energy [J] (kinetic + gravity + elastic).
    pub fn energy(&self, y: &DVector<f64>) -> f64 {
        let ev = self.evaluate(y, 0.0);
        self.energy_with(y, &ev)
    }

    /// Energy with the geometry `ev` of the same state (no allocation, O(n)).
    fn energy_with(&self, y: &DVector<f64>, ev: &MechEval) -> f64 {
        let (nb, ng, nq) = (self.nb, self.ng, self.nb - 1);
        let quad = |b: &Band, x: &[f64]| -> f64 { b.quad(x) };
        let om = y[ng];
        let qd = &y.as_slice()[ng + 1..ng + 1 + nq];
        let q = &y.as_slice()[1..1 + nq];
        let cqd: f64 = self.boom.coupling.iter().zip(qd).map(|(c, v)| c * v).sum();
        let kin_b = 0.5 * (self.boom.inertia_foot * om * om + 2.0 * om * cqd + quad(&self.mee, qd));
        let vl = Vector2::new(y[ng + nb], y[ng + nb + 1]);
        let kin_l = 0.5 * self.payload_mass * vl.norm_squared();
        let (s, c) = y[0].libm_sin_cos();
        let g = self.gravity;
        let pot_b = g * (s * self.boom.first_moment + c * self.boom.gravity_vector.dot(&y.rows(1, nq)));
        let el = 0.5 * quad(&self.kband, q);
        let rope = self.rope.energy(ev.rope_length);
        let x = ev.length - self.l_min;
        let pen = (-x).max(0.0) + (x - self.stroke).max(0.0);
        let stop = 0.5 * self.stop.stiffness * pen * pen;
        kin_b + kin_l + pot_b + el + rope + stop + self.payload_mass * g * y[nb + 1]
    }

    /// Combined index (q, θ, x_L, y_L) of the bordered-band matrix for coordinate `g`.
    #[inline]
    fn cidx(&self, g: usize) -> usize {
        let nq = self.nb - 1;
        if g == 0 {
            nq
        } else if g < self.nb {
            g - 1
        } else {
            nq + 1 + (g - self.nb)
        }
    }

    /// Static equilibrium at θ0: elastic deflection, rope stretch, payload position and the
    /// holding cylinder force (fixed-point iteration; the geometric coupling of the deflection
    /// into the cylinder and rope terms is weak). With an initial swing angle φ0 the payload is
    /// released at rest: the rope then carries m·g·cos φ0 along its direction, and the boom is
    /// put in equilibrium under that force (so no bending mode is excited at the start).
    fn solve_static(&mut self) -> Result<(), String> {
        let (nb, ng, nq) = (self.nb, self.ng, self.nb - 1);
        let tension = self.payload_mass * self.gravity * self.swing0.libm_cos();
        let lr = self.rope.static_length(tension);
        let (sw, cw) = self.swing0.libm_sin_cos();
        let k_lu = self.boom.stiffness.clone().lu();
        let mut y = DVector::zeros(2 * ng);
        y[0] = self.theta0;
        let mut w = self.work.clone();
        let mut force = 0.0;
        let mut converged = false;
        for _ in 0..100 {
            let it = self.boom.tip_dof();
            let (s, c) = self.theta0.libm_sin_cos();
            let tip = rot(s, c, Vector2::new(self.boom.length, y[1 + it]));
            y[nb] = tip.x + lr * sw;
            y[nb + 1] = tip.y - lr * cw;
            // Forces with F = 0, then F from the moment balance about A.
            let (ev0, _) = self.forces(&y, 0.0, &mut w);
            let f_new = -w.qb[0] / ev0.lever_arm;
            // Elastic: K q = Q_ext(q) + F ∂l/∂q  (w.qb holds Q_ext − K q for F = 0).
            let (_, _) = self.forces(&y, f_new, &mut w);
            let mut rhs = DVector::zeros(nq);
            for i in 0..nq {
                rhs[i] = w.qb[1 + i] + w.kq[i];
            }
            let q_new = k_lu.solve(&rhs).ok_or("boom stiffness matrix is singular")?;
            let dq = (&q_new - y.rows(1, nq)).amax();
            y.rows_mut(1, nq).copy_from(&q_new);
            let df = (f_new - force).abs();
            force = f_new;
            if dq < 1e-14 * (1.0 + q_new.amax()) && df < 1e-12 * force.abs().max(1.0) {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err("static equilibrium of boom and payload did not converge".into());
        }
        let x = self.evaluate(&y, force).length - self.l_min;
        if x < 0.0 || x > self.stroke {
            return Err(format!("boom.initial_angle = {} rad puts the cylinder outside its stroke (position {:.3} m, stroke {} m)", self.theta0, x, self.stroke));
        }
        self.y = y;
        self.initial_force = force;
        Ok(())
    }

    fn write_outputs(&mut self, v: &mut Values, force: f64) {
        let empty = Work { qb: DVector::zeros(0), acc: DVector::zeros(0), kq: DVector::zeros(0) };
        let mut w = std::mem::replace(&mut self.work, empty);
        self.write_outputs_with(v, force, &mut w);
        self.work = w;
    }

    fn write_outputs_with(&self, v: &mut Values, force: f64, w: &mut Work) {
        let ev = self.evaluate_with(&self.y, force, w);
        let energy = self.energy_with(&self.y, &ev);
        let (nb, ng) = (self.nb, self.ng);
        v.set_real(vr::VELOCITY, ev.velocity);
        v.set_real(vr::POSITION, ev.length - self.l_min);
        v.set_real(vr::LENGTH, ev.length);
        v.set_real(vr::ANGLE, self.y[0]);
        v.set_real(vr::ANGULAR_VELOCITY, self.y[ng]);
        v.set_real(vr::ANGULAR_ACCELERATION, ev.angular_acceleration);
        v.set_real(vr::TIP_DEFLECTION, self.y[1 + self.boom.tip_dof()]);
        v.set_real(vr::ROPE_FORCE, ev.rope_force);
        v.set_real(vr::SWING_ANGLE, ev.swing_angle);
        v.set_real(vr::FOOT_X, ev.foot.x);
        v.set_real(vr::FOOT_Y, ev.foot.y);
        v.set_real(vr::FOOT, ev.foot.norm());
        v.set_real(vr::TIP_X, ev.tip.x);
        v.set_real(vr::TIP_Y, ev.tip.y);
        v.set_real(vr::PAYLOAD_X, self.y[nb]);
        v.set_real(vr::PAYLOAD_Y, self.y[nb + 1]);
        v.set_real(vr::LEVER_ARM, ev.lever_arm);
        v.set_real(vr::ENERGY, energy);
        v.set_real(vr::F0, self.initial_force);
        let fr = &self.frequencies;
        v.set_real(vr::FREQ1, fr[0]);
        v.set_real(vr::FREQ2, *fr.get(1).unwrap_or(&f64::NAN));
        v.set_real(vr::ROPE_K, self.rope.stiffness());
        v.set_real(vr::PEND_L, self.rope.static_length(self.payload_mass * self.gravity));
    }
}

impl Model for CraneMechanics {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.solve_static()?;
        self.solver.h_next = 0.0;
        let force = v.real(vr::FORCE);
        self.write_outputs(v, force);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let force = v.real(vr::FORCE);
        // Move the state, integrator and work out of self (zero-size placeholders: no
        // allocation), so that the right-hand side and the Jacobian can borrow the model.
        let mut y = std::mem::replace(&mut self.y, DVector::zeros(0));
        let mut solver = std::mem::replace(&mut self.solver, Rosenbrock23Dyn::new(1.0, &[], 1.0));
        let empty = Work { qb: DVector::zeros(0), acc: DVector::zeros(0), kq: DVector::zeros(0) };
        let mut work = std::mem::replace(&mut self.work, empty);
        let mut jw = self.jw.take().expect("Jacobian work present between steps");
        let r = {
            let this = &*self;
            let mut f = |_t: f64, y: &DVector<f64>, dy: &mut DVector<f64>| this.rhs(y, force, dy, &mut work);
            let mut jac = MechJacobian { m: this, w: &mut jw, force };
            solver.integrate_structured(&mut f, &mut jac, time, time + step, &mut y)
        };
        self.solver = solver;
        self.work = work;
        self.jw = Some(jw);
        self.y = y;
        self.write_outputs(v, force);
        r.into()
    }

    /// Outputs at the current state with the cylinder force set since the step: the angular
    /// acceleration and the foot reaction follow the force directly (eq. 7-18); allocates a
    /// work copy (only on a get after a set, never in fmi2DoStep).
    fn evaluate_outputs(&self, _time: f64, v: &mut Values) -> Result<(), String> {
        let mut w = self.work.clone();
        self.write_outputs_with(v, v.real(vr::FORCE), &mut w);
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        self.solver.save_state(&self.y, out);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        self.solver.restore_state(&mut self.y, d)
    }
}

/// The structured Jacobian of the mechanics: y = (g, ġ), y' = (ġ, M⁻¹Q(g, ġ)), so
/// `W = I − hd·J` reduces to `S kv = M bv + hd K_Q bp`, `kp = bp + hd kv` with
/// `S = M − hd·D_Q − hd²·K_Q` (K_Q = ∂Q/∂g, D_Q = ∂Q/∂ġ). Elasticity, structural damping and
/// the mass matrix are constant (band), gravity couples θ to every node (border row/column,
/// analytic), and only the cylinder, end stops and rope are nonlinear: they act on at most 8
/// coordinates and are differenced there (16 evaluations of O(1)). S is bordered-banded
/// (interior q banded, border θ, x_L, y_L) and solved in O(n).
struct MechJacobian<'a> {
    m: &'a CraneMechanics,
    w: &'a mut JacWork,
    force: f64,
}

impl StructuredJacobian for MechJacobian<'_> {
    fn autonomous(&self) -> bool {
        true // the force is held over the communication step
    }

    fn factor(&mut self, _t: f64, y: &DVector<f64>, _f0: &DVector<f64>, hd: f64) -> bool {
        let (m, w) = (self.m, &mut *self.w);
        let (ng, nq, nl) = (m.ng, m.nb - 1, m.nloc);
        // Local forces: forward differences (increments as in Rosenbrock23Dyn::integrate).
        w.ytmp.copy_from(y);
        let mut base = [0.0; NLOC];
        let mut pert = [0.0; NLOC];
        // the positions are not perturbed in the velocity columns: their geometry is the base's
        let geom = m.local_geometry(&w.ytmp);
        m.local_forces_at(&geom, &w.ytmp, self.force, &mut base);
        for a in 0..nl {
            for vel in [false, true] {
                let k = m.loc[a] + if vel { ng } else { 0 };
                let x0 = w.ytmp[k];
                let d = 1e-7 * x0.abs().max(m.nominal[k] * 1e-2).max(1e-10);
                w.ytmp[k] = x0 + d;
                if vel {
                    m.local_forces_at(&geom, &w.ytmp, self.force, &mut pert);
                } else {
                    m.local_forces(&w.ytmp, self.force, &mut pert);
                }
                w.ytmp[k] = x0;
                for b in 0..nl {
                    let v = (pert[b] - base[b]) / d;
                    if vel {
                        w.dloc[b][a] = v;
                    } else {
                        w.kloc[b][a] = v;
                    }
                }
            }
        }
        // Gravity (analytic): Q_θ = −g S1 cos θ + g sin θ fᵀq, Q_q = −g cos θ f.
        let g = m.gravity;
        let (s, c) = y[0].libm_sin_cos();
        let fq = m.boom.gravity_vector.dot(&y.rows(1, nq));
        w.k_tt = g * m.boom.first_moment * s + g * c * fq;
        w.g_sin = g * s;
        w.hd = hd;
        // S = M − hd D − hd² K_Q: elastic block M_ee + (hd² + hd β) K (band) ...
        let h2 = hd * hd;
        w.s.band.assign_combination(1.0, &m.mee, h2 + hd * m.beta, &m.kband);
        w.s.col.fill(0.0);
        w.s.row.fill(0.0);
        w.s.corner.fill(0.0);
        // ... border θ: J0, c (mass coupling) and gravity ...
        let ct = m.cidx(0);
        w.s.add(ct, ct, m.boom.inertia_foot - h2 * w.k_tt);
        for i in 0..nq {
            let v = m.boom.coupling[i] - h2 * w.g_sin * m.boom.gravity_vector[i];
            w.s.add(i, ct, v);
            w.s.add(ct, i, v);
        }
        // ... payload mass ...
        for k in 0..2 {
            let cp = m.cidx(m.nb + k);
            w.s.add(cp, cp, m.payload_mass);
        }
        // ... and the local cylinder/rope block.
        for b in 0..nl {
            for a in 0..nl {
                let v = -hd * w.dloc[b][a] - h2 * w.kloc[b][a];
                if v != 0.0 {
                    w.s.add(m.cidx(m.loc[b]), m.cidx(m.loc[a]), v);
                }
            }
        }
        w.s.factor()
    }

    fn solve(&mut self, x: &mut DVector<f64>) {
        let (m, w) = (self.m, &mut *self.w);
        let (ng, nb, nq, nl) = (m.ng, m.nb, m.nb - 1, m.nloc);
        let hd = w.hd;
        let xs = x.as_mut_slice();
        {
            let (bp, bv) = xs.split_at(ng);
            let r = &mut w.r;
            // r = M bv + hd K_Q bp, in the combined order (q, θ, x_L, y_L).
            let (rq, rb) = r.split_at_mut(nq);
            rq.fill(0.0);
            Band::mul_add_pair(&m.mee, 1.0, &bv[1..nb], &m.kband, -hd, &bp[1..nb], rq);
            let f = &m.boom.gravity_vector;
            let cvec = &m.boom.coupling;
            let mut rt = m.boom.inertia_foot * bv[0] + hd * w.k_tt * bp[0];
            for i in 0..nq {
                rq[i] += cvec[i] * bv[0] + hd * w.g_sin * f[i] * bp[0];
                rt += cvec[i] * bv[1 + i] + hd * w.g_sin * f[i] * bp[1 + i];
            }
            rb[0] = rt;
            rb[1] = m.payload_mass * bv[nb];
            rb[2] = m.payload_mass * bv[nb + 1];
            for b in 0..nl {
                let mut sum = 0.0;
                for a in 0..nl {
                    sum += w.kloc[b][a] * bp[m.loc[a]];
                }
                r[m.cidx(m.loc[b])] += hd * sum;
            }
        }
        w.s.solve(&mut w.r);
        for g in 0..ng {
            let kv = w.r[m.cidx(g)];
            xs[ng + g] = kv;
            xs[g] += hd * kv;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(n: i32, swing_deg: f64) -> CraneMechanics {
        let mut v = Values::from_table(VARIABLES);
        v.ints[vr::ELEMENTS as usize] = n;
        v.set_real(vr::SWING0, swing_deg.to_radians());
        CraneMechanics::new(&v).unwrap()
    }

    /// The structured Jacobian path (local differences, bordered-band solve) gives the same
    /// trajectory as the dense difference-Jacobian path of Rosenbrock23Dyn::integrate, with
    /// about the same number of steps.
    #[test]
    fn structured_jacobian_matches_the_dense_difference_jacobian() {
        for n in [1, 3, 6] {
            let mut a = model(n, 3.0);
            let mut b = a.clone();
            let force = a.initial_force() * 1.02; // the boom starts to rise and vibrate
            let mut va = Values::from_table(VARIABLES);
            va.set_real(vr::FORCE, force);
            let (mut t, h) = (0.0, 1e-3);
            for _ in 0..1500 {
                assert_eq!(a.do_step(t, h, &mut va), StepOutcome::Ok);
                // dense path on b
                let mut y = b.y.clone();
                let mut w = b.work.clone();
                let this = b.clone();
                let mut f = |_t: f64, y: &DVector<f64>, dy: &mut DVector<f64>| this.rhs(y, force, dy, &mut w);
                b.solver.integrate(&mut f, t, t + h, &mut y).unwrap();
                b.y = y;
                t += h;
            }
            let (sa, sb) = (a.solver_stats(), b.solver_stats());
            let d = (&a.y - &b.y).component_div(&DVector::from_iterator(a.y.len(), a.nominal.iter().copied())).amax();
            eprintln!("n = {}: max scaled difference {:.2e}; steps {:?} vs {:?}", n, d, sa, sb);
            assert!(d < 1e-5, "n = {}: {}", n, d);
            assert!(a.y[0] > a.theta0 + 1e-3, "the boom moved");
            assert!((sa.0 as f64) < 1.2 * sb.0 as f64 + 5.0, "steps {:?} vs {:?}", sa, sb);
        }
    }
}
