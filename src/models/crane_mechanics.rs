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
//! Integration: Rosenbrock23Dyn's structured path with `MechJacobian` (constant band blocks,
//! analytic gravity border, local differences of the cylinder and rope forces, bordered-band
//! solve): O(n) per step in the element count, no allocation in doStep.
//!
//! At initialisation the static equilibrium at `boom.initial_angle` is solved (elastic
//! deflection, rope stretch, payload hanging straight below the tip) together with the
//! cylinder force that holds it (`cylinder.initial_force`, for the drive FMU's start).
//!
//! Layout: this file holds the variable table, the FMU description, the state and the FMI
//! step; the physics is in `crane_mechanics/`: `boom.rs` (gravity, elasticity, damping, mass
//! matrix, right-hand side, foot reaction, energy), `cylinder_rope.rs` (cylinder virtual work,
//! end stops, rope), `statics.rs` (initial equilibrium), `jacobian.rs` (structured Jacobian).

use crate::components::elastic_rope::ElasticRope;
use crate::components::end_stop::EndStop;
use crate::components::flexible_boom::{FlexibleBoom, ShapeAt};
use crate::fmi::model::{Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::bordered_band::{Band, BorderedBand};
use crate::solver::Rosenbrock23Dyn;
use nalgebra::{DVector, Vector2};

mod boom;
mod cylinder_rope;
mod jacobian;
mod statics;

use boom::Work;
use cylinder_rope::NLOC;
use jacobian::{JacWork, MechJacobian};

/// Direct feedthrough of the cylinder force (the accelerations and the joint reaction).
const F: &[u32] = &[vr::FORCE];

crate::variables! {
    TIME: time(),
    FORCE: input("cylinder.force", 0.0, "N", "Force of the luffing cylinder on its eyes, positive pushing (extending); from the drive FMU").display("kN"),
    VELOCITY: output("cylinder.velocity", "m/s", "Piston velocity = rate of the pin-to-pin length l, positive extending (seed 000, eq. 25-26)").display("mm/s"),
    POSITION: output("cylinder.position", "m", "Piston stroke position x = l - cylinder.min_length (seed 000, eq. 7)").display("mm"),
    LENGTH: output("cylinder.length", "m", "Cylinder pin-to-pin length l between the base C and the eye P on the deformed boom"),
    ANGLE: output("boom.angle", "rad", "Boom angle above horizontal: angle of the floating (tangent) frame at the foot, as an angle sensor at the foot measures it").display("deg"),
    ANGULAR_VELOCITY: output("boom.angular_velocity", "rad/s", "Rate of boom.angle").display("deg/s"),
    ANGULAR_ACCELERATION: output("boom.angular_acceleration", "rad/s2", "Angular acceleration of the floating frame").depends(F),
    TIP_DEFLECTION: output("boom.tip_deflection", "m", "Elastic bending deflection w(L) of the boom tip normal to the boom frame, positive towards the upper side (negative = sagging)").display("mm"),
    ROPE_FORCE: output("rope.force", "N", "Rope tension (0 when slack)").display("kN"),
    SWING_ANGLE: output("payload.swing_angle", "rad", "Angle of the rope from the vertical, positive when the payload is further out (+x) than the tip").display("deg"),
    FOOT_X: output("foot.force_x", "N", "Force of the foot joint A on the boom, horizontal component").display("kN").depends(F),
    FOOT_Y: output("foot.force_y", "N", "Force of the foot joint A on the boom, vertical component").display("kN").depends(F),
    FOOT: output("foot.force", "N", "Magnitude of the joint reaction at the boom foot A").display("kN").depends(F),
    TIP_X: output("boom.tip_x", "m", "Horizontal position of the deformed boom tip (foot A at the origin)"),
    TIP_Y: output("boom.tip_y", "m", "Vertical position of the deformed boom tip"),
    PAYLOAD_X: output("payload.x", "m", "Horizontal payload position"),
    PAYLOAD_Y: output("payload.y", "m", "Vertical payload position"),
    LEVER_ARM: output("cylinder.lever_arm", "m", "dl/dtheta: moment arm of the cylinder force about the foot (at the current deflection)"),
    ENERGY: output("mechanics.energy", "J", "Kinetic + gravitational + elastic (boom bending, rope, end stops) energy of boom and payload; datum y = 0 at the foot").display("kJ"),
    BASE_X: param("geometry.base_x", 1.0, "m", "Cylinder base C, horizontal position relative to the boom foot A (assumption, seed-models.md 1)"),
    BASE_Y: param("geometry.base_y", -2.2, "m", "Cylinder base C, vertical position relative to the boom foot A (assumption)"),
    EYE_S: param("geometry.eye_position", 7.0, "m", "Cylinder eye P on the boom: arc length from the foot along the boom axis (assumption)").positive(),
    EYE_D: param("geometry.eye_offset", -0.5, "m", "Cylinder eye P: offset normal to the boom axis, negative = below (assumption; rigidly attached to the cross-section)"),
    BOOM_L: param("boom.length", 30.0, "m", "Boom length L from the foot to the rope sheave at the tip (assumption: mid-size truck crane)").positive(),
    BOOM_M: param("boom.mass", 8000.0, "kg", "Boom mass, uniformly distributed along L (assumption)").positive(),
    BOOM_EI: param("boom.bending_stiffness", 8.4e8, "N.m2", "Bending stiffness EI in the luffing plane, uniform (assumption: first clamped bending mode 1.1 Hz)").positive(),
    ELEMENTS: int_param("boom.elements", 6, "Number of Euler-Bernoulli beam elements (cubic Hermite); 6 resolves the first two bending modes to 0.01 % and 0.2 %").range(1.0, 128.0),
    ANGLE0: param("boom.initial_angle", 0.174_532_925_199_432_95, "rad", "Boom angle at the start; boom, rope and payload start in static equilibrium there").display("deg").range(-0.3, 1.45),
    PAYLOAD_M: param("payload.mass", 5300.0, "kg", "Payload point mass including the hook block (assumption)").positive(),
    SWING0: param("payload.initial_swing_angle", 0.0, "rad", "Initial swing angle of the payload (released at rest; 0 = hanging still)").display("deg").range(-0.5, 0.5),
    ROPE_L: param("rope.length", 10.0, "m", "Unstretched rope length from the tip to the payload (no hoisting during luffing)").positive(),
    ROPE_A: param("rope.area", 2e-4, "m2", "Metallic cross-section of the rope (all falls together; assumption)").display("mm2").positive(),
    ROPE_E: param("rope.youngs_modulus", 1e11, "Pa", "Young's modulus of the wire rope (assumption: 100 GPa for stranded steel rope)").display("MPa").positive(),
    ROPE_D: param("rope.damping", 2e3, "N.s/m", "Axial rope damping (assumption: about 1 % of critical for the bounce mode)").min(0.0),
    GRAVITY: param("gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    L_MIN: param("cylinder.min_length", 6.2, "m", "Pin-to-pin length of the fully retracted cylinder (stroke position 0)").positive(),
    STROKE: param("cylinder.stroke", 2.8, "m", "Cylinder stroke (end stops at 0 and at the stroke)").positive(),
    STOP_K: param("cylinder.end_stop_stiffness", 1e9, "N/m", "Stiffness of the cylinder end stops").positive(),
    STOP_D: param("cylinder.end_stop_damping", 1e6, "N.s/m", "Damping of the cylinder end stops").min(0.0),
    RTOL: param("solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    F0: calculated("cylinder.initial_force", "N", "Cylinder force that holds boom and payload in the initial static equilibrium (give it to the drive FMU's parameter of the same name)").display("kN"),
    FREQ1: calculated("boom.frequency_1", "Hz", "First bending frequency of the boom model clamped at the foot, without payload (FE eigenvalue)"),
    FREQ2: calculated("boom.frequency_2", "Hz", "Second bending frequency of the boom model clamped at the foot, without payload"),
    ROPE_K: calculated("rope.stiffness", "N/m", "Rope stiffness E*A/l0"),
    PEND_L: calculated("payload.pendulum_length", "m", "Statically stretched rope length l0 + m*g/k (pendulum length)"),
    BOOM_ZETA: param("boom.damping_ratio", 0.015, "", "Structural damping of the boom: ratio of critical damping of its first clamped bending mode, stiffness-proportional (Rayleigh, C = beta*K with beta = 2*zeta/omega_1; higher modes more). Assumption: 1.5 %, typical of welded steel booms; 0 = undamped (seed assumption (2), energy checks)").range(0.0, 0.5),
    STRUCTURED: bool_param("solver.structured_jacobian", true, "Local Jacobian with the arrow/band solve of the iteration matrix (cost linear in the element count); false = the Jacobian differenced column by column with a dense solve (reference path)"),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "CraneLuffingMechanics",
    identifier: "crane_luffing_mechanics",
    description: "Seed 000 crane luffing: flexible boom (floating frame, Euler-Bernoulli elements) luffed by a cylinder, point-mass payload on an elastic rope; input cylinder force, outputs piston motion, boom angle, tip deflection, rope force, swing angle, foot reaction",
    source: "seed 000 (Dynamic responses of hydraulic crane during luffing motion), Sections 3 and 5, eqs. 5-18; parameters from shared/seed-models.md section 1",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 80.5, step_size: 1e-3, tolerance: 1e-6 }, // seed 000: the 10 -> 60 deg luff (0.8 deg/s from 1 s) and 15 s of hold
    create: |v| Ok(Box::new(CraneMechanics::new(v)?)),
    run_alone: "cylinder.force = 0: nothing holds the boom, it falls from 10° onto the cylinder's retracted end stop and the payload swings. The luff needs the drive FMU and a desired-angle profile (seed scenario: 10→60° at 0.8°/s from 1 s, 80.5 s).",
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
    /// false: the dense difference-Jacobian path of the integrator (reference for the structured one).
    structured: bool,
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
        let rope = ElasticRope::new(v.real(vr::ROPE_L), v.real(vr::ROPE_A), v.real(vr::ROPE_E), v.real(vr::ROPE_D));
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
            structured: v.boolean(vr::STRUCTURED),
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
        v.set_real(vr::ROPE_K, self.rope.stiffness);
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
            if this.structured {
                let mut jac = MechJacobian { m: this, w: &mut jw, force };
                solver.integrate_structured(&mut f, &mut jac, time, time + step, &mut y)
            } else {
                solver.integrate(&mut f, time, time + step, &mut y)
            }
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
