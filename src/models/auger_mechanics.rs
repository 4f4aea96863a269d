//! Seed 003 mechanics FMU: the auger driller's rigid boom on joints A, C, P, luffed by the
//! cylinder force from the drive FMU.
//!
//! States θ (boom angle, 0 = horizontal) and ω. Equation of motion about A (seed 003, eq. 6
//! with ideal joints): `J_A·ω' = F·h(θ) + M_g(θ) + M_rest + F_stop·h(θ)`; joint forces from
//! Newton's law for the centre of gravity. The boom starts resting on its transport rest at
//! θ = 0 (an angular end stop) and the cylinder has a hard end stop at full stroke.

use crate::components::end_stop::EndStop;
use crate::components::luffing_boom::{CylinderKinematics, LuffingGeometry, RigidBoom};
use crate::components::tlm_interface::TlmLine;
use crate::models::tlm_port;
use crate::fmi::model::{Capabilities, Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::{LastEval, Rosenbrock23, Tolerances};
use crate::dual::{self, Dual, Real};
use nalgebra::{SMatrix, SVector, Vector2};

const F: &[u32] = &[vr::FORCE, vr::WAVE_IN];

crate::variables! {
    TIME: time(),
    FORCE: input("cylinder.force", 0.0, "N", "Force of the luffing cylinder on its eyes, positive pushing (extending); from the drive FMU").display("kN"),
    VELOCITY: output("cylinder.velocity", "m/s", "Piston velocity = rate of the pin-to-pin length C-P, positive extending").display("mm/s"),
    POSITION: output("cylinder.position", "m", "Piston stroke position, 0 with the boom horizontal").display("mm"),
    LENGTH: output("cylinder.length", "m", "Cylinder pin-to-pin length C-P"),
    ANGLE: output("boom.angle", "rad", "Boom angle above horizontal (luffing angle)").display("deg"),
    ANGULAR_VELOCITY: output("boom.angular_velocity", "rad/s", "Boom angular velocity").display("deg/s"),
    LEVER_ARM: output("cylinder.lever_arm", "m", "Moment arm h of the cylinder force about joint A (h = dl/dtheta)"),
    JOINT_A_X: output("jointA.force_x", "N", "Force of joint A on the boom, horizontal component").display("kN").depends(F),
    JOINT_A_Y: output("jointA.force_y", "N", "Force of joint A on the boom, vertical component").display("kN").depends(F),
    JOINT_A: output("jointA.force", "N", "Magnitude of the constraint force of joint A").display("kN").depends(F),
    JOINT_C_X: output("jointC.force_x", "N", "Force of joint C on the cylinder, horizontal component").display("kN").depends(F),
    JOINT_C_Y: output("jointC.force_y", "N", "Force of joint C on the cylinder, vertical component").display("kN").depends(F),
    JOINT_C: output("jointC.force", "N", "Magnitude of the constraint force of joint C").display("kN").depends(F),
    GRAVITY_MOMENT: output("boom.gravity_moment", "N.m", "Moment of the boom weight about A (positive raising)").display("kN.m"),
    STOP_MOMENT: output("boom.stop_moment", "N.m", "Moment of the transport rest and the cylinder end stop about A").display("kN.m"),
    R1: param("geometry.r1", 1.05, "m", "Distance B-C (seed 003, Table 1; B lies under A)").positive(),
    R3: param("geometry.r3", 3.7, "m", "Distance A-P (seed 003, Table 1)").positive(),
    R4: param("geometry.r4", 1.4, "m", "Distance A-B (seed 003, Table 1)").positive(),
    R2: calculated("geometry.r2", "m", "Distance C-P with the boom horizontal (seed 003, Table 1: 2.997 m)"),
    MASS: param("boom.mass", 9.5e3, "kg", "Boom mass M_L (seed 003, Table 1)").positive(),
    INERTIA: param("boom.inertia", 2.74e4, "kg.m2", "Boom moment of inertia J_L about its centre of gravity (seed 003, Table 1)").positive(),
    CG_X: param("boom.cg_x", 5.8, "m", "Centre of gravity along A-P (assumption: calibrated to the 12.3 MPa peak cap pressure)").positive(),
    CG_Y: param("boom.cg_y", 0.196, "m", "Centre of gravity normal to A-P, upper side (assumption: calibrated so that the rod pressure settles at the measured 2 MPa after closing, with the mass-conserving cavitation of the drive)"),
    GRAVITY: param("gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    STROKE: calculated("cylinder.stroke", "m", "Usable stroke from the horizontal boom to the end stop: the stroke to the vertical boom from r1, r3, r4 plus cylinder.stroke_margin (2.25 m with Table 1); the drive's cylinder.stroke takes this value"),
    STOP_K: param("cylinder.end_stop_stiffness", 1e9, "N/m", "Stiffness of the cylinder end stop at full stroke").positive(),
    STOP_D: param("cylinder.end_stop_damping", 1e6, "N.s/m", "Damping of the cylinder end stop").min(0.0),
    REST_K: param("rest.stiffness", 1e10, "N.m/rad", "Angular stiffness of the transport rest under the horizontal boom").positive(),
    REST_D: param("rest.damping", 6e7, "N.m.s/rad", "Angular damping of the transport rest").min(0.0),
    ANGLE0: param("boom.initial_angle", 0.0, "rad", "Boom angle at the start (0 = resting on the transport rest, solved for static equilibrium)").display("deg").range(0.0, 1.7),
    RTOL: param("solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    ANGULAR_ACCELERATION: output("boom.angular_acceleration", "rad/s2", "Boom angular acceleration").depends(F),
    // TLM interface (src/components/tlm_interface.rs)
    [MODE, TLM_ZC, WAVE_IN, WAVE_OUT, INTERFACE_FORCE]: tlm_port::mechanics(F),
    STROKE_MARGIN: param("cylinder.stroke_margin", STROKE_MARGIN_TABLE1, "m", "Stroke beyond the vertical boom before the end stop (assumption: 2.25 m usable stroke with Table 1, whose stroke to vertical is 2.210 m)").display("mm").range(0.0, 0.5),
}

/// Margin that gives the 2.25 m stroke with the Table 1 geometry: 2.25 m − (l(90°) − l(0)).
const STROKE_MARGIN_TABLE1: f64 = 0.040_115_426_816_207_39;

pub static INFO: ModelInfo = ModelInfo {
    model_name: "AugerLuffingMechanics",
    identifier: "auger_luffing_mechanics",
    description: "Seed 003 auger driller: rigid boom luffed about joint A by a cylinder between C and P; input cylinder force, outputs piston motion, boom angle and joint forces",
    source: "seed 003 (Dynamic analysis of auger driller during luffing motion by bond graph), Sections 2 and 5, Table 1",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 300.0, step_size: 1e-3, tolerance: 1e-6 }, // seed 003: the 0 -> 90 deg luffing and the hold after closing
    create: |v| Ok(Box::new(AugerMechanics::new(v)?)),
    run_alone: "cylinder.force = 0: the boom stays on its transport rest at 0° for the whole 300 s; the rest carries the gravity moment (≈540 kN·m) and joint A the weight (≈93 kN). The luffing needs the drive FMU (seed scenario: both FMUs, Gauss-Seidel, 1 ms).",
    capabilities: Capabilities::COUPLING,
    domain: &super::units::DOMAIN,
};

#[derive(Clone, Debug)]
pub struct AugerMechanics {
    geo: LuffingGeometry,
    boom: RigidBoom,
    inertia_a: f64,
    rest: EndStop,
    stop: EndStop,
    l_min: f64,
    l_max: f64,
    y: SVector<f64, 2>,
    solver: Rosenbrock23<2>,
    /// `Some` in interface.mode 1 (TLM ports), `None` with force/velocity ports.
    tlm: Option<TlmLine>,
}

/// Everything the equations give at one state.
#[derive(Clone, Copy, Debug)]
pub struct MechanicsState {
    pub alpha: f64,
    pub length: f64,
    pub velocity: f64,
    pub lever_arm: f64,
    pub gravity_moment: f64,
    pub stop_moment: f64,
    pub joint_a: Vector2<f64>,
    pub joint_c: Vector2<f64>,
}

/// What one communication step holds fixed: the force (mode 0) or wave (mode 1) at its start
/// and their rates from the master.
#[derive(Clone, Copy, Debug)]
struct StepInputs {
    time: f64,
    force: f64,
    dforce: f64,
    wave: f64,
    dwave: f64,
}

impl AugerMechanics {
    pub fn new(v: &Values) -> Result<Self, String> {
        let geo = LuffingGeometry { r1: v.real(vr::R1), r3: v.real(vr::R3), r4: v.real(vr::R4) };
        let boom = RigidBoom { mass: v.real(vr::MASS), inertia_cg: v.real(vr::INERTIA), cg: Vector2::new(v.real(vr::CG_X), v.real(vr::CG_Y)), gravity: v.real(vr::GRAVITY) };
        let l_min = geo.cylinder(0.0).length;
        // Each geometry gets its own stroke: to the vertical boom plus the same margin (issue 14:
        // the +10 % variants of r1 and r4 need 2.325 m and 2.279 m to reach vertical).
        let stroke = geo.stroke_to_vertical() + v.real(vr::STROKE_MARGIN);
        let l_max = l_min + stroke;
        // The end of stroke must be reachable: l_max below the largest possible length |AC| + r3.
        let ac = (geo.r1 * geo.r1 + geo.r4 * geo.r4).sqrt();
        if l_max >= ac + geo.r3 {
            return Err(format!("cylinder.stroke_margin = {} m gives a stroke of {} m, longer than the geometry allows (max {:.3} m)", v.real(vr::STROKE_MARGIN), stroke, ac + geo.r3 - l_min));
        }
        let rtol = v.real(vr::RTOL);
        let theta0 = v.real(vr::ANGLE0);
        if geo.cylinder(theta0).length > l_max {
            return Err(format!("boom.initial_angle = {} rad is beyond the cylinder's full stroke", theta0));
        }
        let tlm = TlmLine::for_mode(v.integer(vr::MODE), v.real(vr::TLM_ZC))?;
        Ok(AugerMechanics {
            geo,
            boom,
            inertia_a: boom.inertia_a(),
            rest: EndStop { stiffness: v.real(vr::REST_K), damping: v.real(vr::REST_D) },
            stop: EndStop { stiffness: v.real(vr::STOP_K), damping: v.real(vr::STOP_D) },
            l_min,
            l_max,
            y: SVector::<f64, 2>::new(theta0, 0.0),
            solver: Rosenbrock23::new(Tolerances::from_nominal(rtol, [1.0, 0.01]), 0.05),
            tlm,
        })
    }

    pub fn geometry(&self) -> &LuffingGeometry {
        &self.geo
    }
    pub fn retracted_length(&self) -> f64 {
        self.l_min
    }
    /// Usable stroke [m] (the calculated parameter `cylinder.stroke`).
    pub fn stroke(&self) -> f64 {
        self.l_max - self.l_min
    }

    /// Equations at state (θ, ω) under cylinder force `force` (seed 003, eq. 6 and 11).
    pub fn evaluate(&self, theta: f64, omega: f64, force: f64) -> MechanicsState {
        self.evaluate_with(theta, omega, force, &self.geo.cylinder(theta))
    }

    /// [`evaluate`](Self::evaluate) with the cylinder kinematics `k = geometry().cylinder(theta)`.
    pub fn evaluate_with(&self, theta: f64, omega: f64, force: f64, k: &CylinderKinematics) -> MechanicsState {
        let velocity = k.lever_arm * omega;
        let gravity_moment = self.boom.gravity_moment_sc(k.sin_cos);
        let rest_moment = self.rest.force(-theta, -omega);
        let stop_force = -self.stop.force(k.length - self.l_max, velocity);
        let stop_moment = rest_moment + stop_force * k.lever_arm;
        let cyl = force + stop_force;
        let alpha = (cyl * k.lever_arm + gravity_moment + rest_moment) / self.inertia_a;
        let f_p = k.axis * cyl;
        // The rest acts as a joint-limit moment at A, so it adds no force to joint A.
        let joint_a = self.boom.joint_force(k.sin_cos, omega, alpha, f_p);
        MechanicsState { alpha, length: k.length, velocity, lever_arm: k.lever_arm, gravity_moment, stop_moment, joint_a, joint_c: f_p }
    }

    pub fn rhs<T: Real>(&self, y: &SVector<T, 2>, force: T) -> SVector<T, 2> {
        let k = self.geo.cylinder(y[0]);
        SVector::<T, 2>::new(y[1], self.alpha_with(y[0], y[1], force, &k))
    }

    /// The angular acceleration of [`evaluate`](Self::evaluate) alone, with the cylinder
    /// kinematics `k = geometry().cylinder(theta)` given (the integrator's hot path: no joint
    /// forces, one evaluation of the geometry).
    #[inline]
    pub fn alpha_with<T: Real>(&self, theta: T, omega: T, force: T, k: &CylinderKinematics<T>) -> T {
        let velocity = k.lever_arm * omega;
        let gravity_moment = self.boom.gravity_moment_sc(k.sin_cos);
        let rest_moment = self.rest.force(-theta, -omega);
        let stop_force = -self.stop.force(k.length - self.l_max, velocity);
        let cyl = force + stop_force;
        (cyl * k.lever_arm + gravity_moment + rest_moment) / self.inertia_a
    }

    /// Jacobian of [`rhs`](Self::rhs): `(∂f/∂y, ∂f/∂t)` at `y` under the force `force`
    /// changing at the rate `dforce` (forward-mode dual numbers through eq. 6: end stops,
    /// lever arm h(θ), gravity moment).
    pub fn jacobian(&self, y: &SVector<f64, 2>, force: f64, dforce: f64) -> (SMatrix<f64, 2, 2>, SVector<f64, 2>) {
        let yd = dual::seed::<2, 3>(y);
        let f = dual::var::<3>(0.0, 2) * dforce + force;
        dual::split_time(&SVector::<Dual<3>, 2>::new(yd[1], self.alpha_with(yd[0], yd[1], f, &self.geo.cylinder(yd[0]))))
    }

    /// The state rates inside the step `s` at time `t`, with the cylinder kinematics
    /// `k = geometry().cylinder(y[0])`: the force held (zero-order hold) or extrapolated with
    /// its derivative from the master; in TLM mode the wave is, and the line's damper Zc·v
    /// acts on the state (implicitly).
    #[inline]
    fn step_rhs<T: Real>(&self, s: &StepInputs, t: T, y: &SVector<T, 2>, k: &CylinderKinematics<T>) -> SVector<T, 2> {
        let tau = t - s.time;
        let force_t = self.applied_force(y, T::c(s.force) + tau * s.dforce, T::c(s.wave) + tau * s.dwave);
        SVector::<T, 2>::new(y[1], self.alpha_with(y[0], y[1], force_t, k))
    }

    pub fn state(&self) -> SVector<f64, 2> {
        self.y
    }
    pub fn set_state(&mut self, y: SVector<f64, 2>) {
        self.y = y;
    }

    /// Static equilibrium on the transport rest under `force`: the rest's spring carries the net
    /// moment, θ = (F·h + M_g)/k_rest (< 0), refined by Newton on the contact side.
    fn settle_on_rest(&mut self, force: f64) {
        let net = |t: f64| self.evaluate(t, 0.0, force).alpha;
        let m0 = {
            let k = self.geo.cylinder(0.0);
            force * k.lever_arm + self.boom.gravity_moment(0.0)
        };
        if m0 >= 0.0 {
            return; // the cylinder already lifts the boom: it does not rest
        }
        let mut th = m0 / self.rest.stiffness;
        for _ in 0..10 {
            let f0 = net(th);
            let d = th.abs() * 1e-6;
            let df = (net(th + d) - net(th - d)) / (2.0 * d);
            if df == 0.0 || !df.is_finite() {
                break;
            }
            let next = th - f0 / df;
            if !(next < 0.0) {
                break;
            }
            th = next;
        }
        self.y = SVector::<f64, 2>::new(th, 0.0);
    }

    /// Force the boom is driven with at state `y`: the force input (mode 0), or the TLM line's
    /// `c_m − Zc·v` with the piston velocity of this state (mode 1), see tlm_interface.rs.
    #[inline]
    fn applied_force<T: Real>(&self, y: &SVector<T, 2>, force: T, wave: T) -> T {
        match &self.tlm {
            None => force,
            Some(l) => l.mechanics_force(wave, self.geo.cylinder(y[0]).lever_arm * y[1]),
        }
    }

    fn write_outputs(&self, v: &mut Values, force: f64, wave: f64) {
        self.write_outputs_with(v, force, wave, &self.geo.cylinder(self.y[0]));
    }

    /// [`write_outputs`](Self::write_outputs) with `k = geometry().cylinder(self.y[0])`.
    fn write_outputs_with(&self, v: &mut Values, force: f64, wave: f64, k: &CylinderKinematics) {
        let force = self.applied_force(&self.y, force, wave);
        let s = self.evaluate_with(self.y[0], self.y[1], force, k);
        v.set_real(vr::INTERFACE_FORCE, force);
        v.set_real(vr::WAVE_OUT, TlmLine { impedance: v.real(vr::TLM_ZC) }.wave_from_mechanics(force, s.velocity));
        v.set_real(vr::VELOCITY, s.velocity);
        v.set_real(vr::POSITION, s.length - self.l_min);
        v.set_real(vr::LENGTH, s.length);
        v.set_real(vr::ANGLE, self.y[0]);
        v.set_real(vr::ANGULAR_VELOCITY, self.y[1]);
        v.set_real(vr::ANGULAR_ACCELERATION, s.alpha);
        v.set_real(vr::LEVER_ARM, s.lever_arm);
        v.set_real(vr::JOINT_A_X, s.joint_a.x);
        v.set_real(vr::JOINT_A_Y, s.joint_a.y);
        v.set_real(vr::JOINT_A, s.joint_a.norm());
        v.set_real(vr::JOINT_C_X, s.joint_c.x);
        v.set_real(vr::JOINT_C_Y, s.joint_c.y);
        v.set_real(vr::JOINT_C, s.joint_c.norm());
        v.set_real(vr::GRAVITY_MOMENT, s.gravity_moment);
        v.set_real(vr::STOP_MOMENT, s.stop_moment);
        v.set_real(vr::R2, self.l_min);
        v.set_real(vr::STROKE, self.l_max - self.l_min);
    }
}

impl Model for AugerMechanics {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        let (force, wave) = (v.real(vr::FORCE), v.real(vr::WAVE_IN));
        self.y = SVector::<f64, 2>::new(v.real(vr::ANGLE0), 0.0);
        if self.y[0] == 0.0 {
            // at rest (ω = 0) the TLM line pushes with its wave
            self.settle_on_rest(if self.tlm.is_some() { wave } else { force });
        }
        self.write_outputs(v, force, wave);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let force = v.real(vr::FORCE);
        let dforce = v.real_derivative(vr::FORCE);
        let (wave, dwave) = (v.real(vr::WAVE_IN), v.real_derivative(vr::WAVE_IN));
        let mut y = self.y;
        let this = &*self;
        // The kinematics of the last angle evaluated: the Jacobian is taken at the state of the
        // preceding right-hand side and the outputs at that of the last one, so 5 geometry
        // evaluations per step become 3 (same numbers).
        let last = LastEval::<f64, CylinderKinematics>::new();
        let kin = |theta: f64| last.get_or(theta, || this.geo.cylinder(theta));
        let s = StepInputs { time, force, dforce, wave, dwave };
        let mut f = |t: f64, y: &SVector<f64, 2>| this.step_rhs(&s, t, y, &kin(y[0]));
        // ∂f/∂y and ∂f/∂t in one pass of dual numbers with 3 directions (θ, ω, time).
        let mut jac = |_: &mut _, t: f64, y: &SVector<f64, 2>, _: &SVector<f64, 2>, _: f64| {
            let yd = dual::seed::<2, 3>(y);
            dual::split_time(&this.step_rhs(&s, dual::var::<3>(t, 2), &yd, &this.geo.cylinder(yd[0])))
        };
        let mut solver = self.solver.clone();
        let r = solver.integrate_with_jacobian(&mut f, &mut jac, time, time + step, &mut y);
        let k_end = kin(y[0]);
        self.solver = solver;
        self.y = y;
        let t_end = match &r {
            Ok(()) => time + step,
            Err((_, t)) => *t,
        };
        self.write_outputs_with(v, force + dforce * (t_end - time), wave + dwave * (t_end - time), &k_end);
        r.into()
    }

    fn evaluate_outputs(&self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.write_outputs(v, v.real(vr::FORCE), v.real(vr::WAVE_IN));
        Ok(())
    }

    fn output_derivative(&self, _time: f64, v: &Values, id: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(format!("derivative order {} not available", order));
        }
        let (th, om) = (self.y[0], self.y[1]);
        let s = self.evaluate(th, om, self.applied_force(&self.y, v.real(vr::FORCE), v.real(vr::WAVE_IN)));
        Ok(match id {
            vr::ANGLE => om,
            vr::ANGULAR_VELOCITY => s.alpha,
            vr::POSITION | vr::LENGTH => s.velocity,
            vr::VELOCITY => {
                // d/dt (h ω) = h α + (dh/dθ) ω²
                let e = 1e-6;
                let dh = (self.geo.cylinder(th + e).lever_arm - self.geo.cylinder(th - e).lever_arm) / (2.0 * e);
                s.lever_arm * s.alpha + dh * om * om
            }
            _ => return Err(format!("no output derivative for {}", VARIABLES[id as usize].name)),
        })
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.y[0], self.y[1], self.solver.h_next]);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 3 {
            return Err(format!("mechanics state has {} numbers, expected 3", d.len()));
        }
        self.y = SVector::<f64, 2>::new(d[0], d[1]);
        self.solver.h_next = d[2];
        Ok(())
    }
}
