//! Seed 001 mechanics FMU: the planar 2-DOF luffing mechanism of a pile driver (Fig. 4) —
//! mast, luffing frame, front and rear cylinder blocks and rods (six rigid bodies), hinges
//! A–E and two sliding pairs — driven by the planar forces of the front and rear cylinder
//! pairs from the drive FMU.
//!
//! States (α, β, α', β') integrated by the L-stable Rosenbrock 2(3). Reduced equations of
//! motion M(q) q'' + h = Q_g + Jᵀ (F + F_stop) from the six bodies' Newton–Euler equations;
//! after every evaluation the constraint forces of all hinges are recovered body by body
//! (eq. 29–35, see [`crate::components::luffing_2dof`]). End stops (penalty springs) at both
//! stroke ends of each pair. The seed's start posture: both pairs fully extended, mast
//! horizontal. The real per-cylinder forces follow the seed's mapping (F2/2, F1/(2 cos γ)).
//! The default geometry is the fit of scripts/fit_seed001_geometry.py (docs/seed001.md).
//! Capabilities COUPLING: force derivatives from the master are used inside the step; the
//! motion outputs have first time derivatives.

use crate::portable_math::PortableMath;
use crate::components::end_stop::EndStop;
use crate::components::luffing_2dof::{Geometry, HingeForces, MassProperties, Mechanism, Posture};
use crate::fmi::model::{Capabilities, Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::{Rosenbrock23, Tolerances};
use nalgebra::{SVector, Vector2};

const FF: &[u32] = &[vr::F1, vr::F2];

crate::variables! {
    TIME: time(),
    F1: input("front.force", 0.0, "N", "Planar force of the front cylinder pair on its eyes A and E, positive pushing (extending); the mechanism is erected in tension (negative). From the drive FMU").display("kN"),
    F2: input("rear.force", 0.0, "N", "Planar force of the rear cylinder pair on its eyes D and E, positive pushing (extending). From the drive FMU").display("kN"),
    V1: output("front.velocity", "m/s", "Rate of the planar pin-to-pin length d1, positive extending").display("mm/s"),
    X1: output("front.position", "m", "Stroke position d1 - d1_min: 0 fully retracted, the stroke when fully extended").display("mm"),
    L1: output("front.length", "m", "Planar pin-to-pin length d1"),
    V2: output("rear.velocity", "m/s", "Rate of the planar pin-to-pin length d2, positive extending").display("mm/s"),
    X2: output("rear.position", "m", "Stroke position d2 - d2_min: 0 fully retracted, the stroke when fully extended").display("mm"),
    L2: output("rear.length", "m", "Planar pin-to-pin length d2"),
    ALPHA: output("mast.angle", "rad", "Mast angle alpha above horizontal (90 deg = vertical)").display("deg"),
    ALPHA_D: output("mast.angular_velocity", "rad/s", "Mast angular velocity").display("deg/s"),
    BETA: output("frame.angle", "rad", "Angle of the luffing frame axis C-E above horizontal").display("deg"),
    BETA_D: output("frame.angular_velocity", "rad/s", "Frame angular velocity").display("deg/s"),
    ALPHA_DD: output("mast.angular_acceleration", "rad/s2", "Mast angular acceleration").depends(FF),
    BETA_DD: output("frame.angular_acceleration", "rad/s2", "Frame angular acceleration").depends(FF),
    HAX: output("hingeA.force_x", "N", "Force of hinge A on the front cylinder block (from the mast), horizontal component").display("kN").depends(FF),
    HAY: output("hingeA.force_y", "N", "Force of hinge A on the front cylinder block (from the mast), vertical component").display("kN").depends(FF),
    HA: output("hingeA.force", "N", "Magnitude of the force of hinge A on the front cylinder block (from the mast)").display("kN").depends(FF),
    HBX: output("hingeB.force_x", "N", "Force of hinge B on the mast (from the platform), horizontal component").display("kN").depends(FF),
    HBY: output("hingeB.force_y", "N", "Force of hinge B on the mast (from the platform), vertical component").display("kN").depends(FF),
    HB: output("hingeB.force", "N", "Magnitude of the force of hinge B on the mast (from the platform)").display("kN").depends(FF),
    HCX: output("hingeC.force_x", "N", "Force of hinge C on the luffing frame (from the platform), horizontal component").display("kN").depends(FF),
    HCY: output("hingeC.force_y", "N", "Force of hinge C on the luffing frame (from the platform), vertical component").display("kN").depends(FF),
    HC: output("hingeC.force", "N", "Magnitude of the force of hinge C on the luffing frame (from the platform)").display("kN").depends(FF),
    HDX: output("hingeD.force_x", "N", "Force of hinge D on the rear cylinder block (from the platform), horizontal component").display("kN").depends(FF),
    HDY: output("hingeD.force_y", "N", "Force of hinge D on the rear cylinder block (from the platform), vertical component").display("kN").depends(FF),
    HD: output("hingeD.force", "N", "Magnitude of the force of hinge D on the rear cylinder block (from the platform)").display("kN").depends(FF),
    HEX: output("hingeE.force_x", "N", "Force of the compound hinge E on the luffing frame (from both rods), horizontal component").display("kN").depends(FF),
    HEY: output("hingeE.force_y", "N", "Force of the compound hinge E on the luffing frame (from both rods), vertical component").display("kN").depends(FF),
    HE: output("hingeE.force", "N", "Magnitude of the force of the compound hinge E on the luffing frame (from both rods)").display("kN").depends(FF),
    HA_S: output("hingeA.signed_force", "N", "Hinge A force along the front cylinder axis, tension positive (the seed's sign: A = F1 > 0)").display("kN").depends(FF),
    HD_S: output("hingeD.signed_force", "N", "Hinge D force along the rear cylinder axis, tension positive (the seed's sign: D = F2)").display("kN").depends(FF),
    HC_S: output("hingeC.signed_force", "N", "Hinge C force along the frame axis C-E, tension positive, compression negative (assumed to be the seed's sign: C = -239.4 kN at the start)").display("kN").depends(FF),
    DRV1: output("front.driving_force", "N", "Driving force of ONE real front cylinder, tension positive: -F1/(2 cos gamma) (seed Section 4)").display("kN").depends(FF),
    DRV2: output("rear.driving_force", "N", "Driving force of ONE real rear cylinder, tension positive: -F2/2 (seed Section 4)").display("kN").depends(FF),
    RES_M: output("check.mast_moment_residual", "N.m", "Moment balance of the mast about B from the recovered hinge forces (0 when Newton-Euler and the reduced dynamics agree)").depends(FF),
    RES_F: output("check.frame_moment_residual", "N.m", "Moment balance of the luffing frame about C from the recovered hinge forces").depends(FF),
    GROUND_Y: output("check.ground_force_y", "N", "Sum of the vertical forces of hinges B, C, D on the mechanism (= total weight at rest)").display("kN").depends(FF),
    HOLD1: calculated("front.holding_force", "N", "Planar front pair force that holds the initial posture at rest (for the drive's initial pressures)").display("kN"),
    HOLD2: calculated("rear.holding_force", "N", "Planar rear pair force that holds the initial posture at rest").display("kN"),
    ALPHA0: calculated("mast.initial_angle", "rad", "Mast angle of the initial posture").display("deg"),
    BX: param("geometry.B_x", 0.59, "m", "Mast hinge B, horizontal coordinate (C = origin); fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)"),
    BY: param("geometry.B_y", 0.0001, "m", "Mast hinge B, vertical coordinate; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)"),
    DX: param("geometry.D_x", -6.0, "m", "Rear cylinder hinge D, horizontal coordinate; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)"),
    DY: param("geometry.D_y", 1.2326, "m", "Rear cylinder hinge D, vertical coordinate; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)"),
    CE: param("geometry.CE", 3.7817, "m", "Luffing frame length C-E; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)").positive(),
    BA: param("geometry.BA", 17.273, "m", "Distance B-A along the mast axis; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)").positive(),
    D1MAX: param("front.extended_length", 19.7325, "m", "Planar front length d1 fully extended; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)").positive(),
    D2MAX: param("rear.extended_length", 4.9528, "m", "Planar rear length d2 fully extended; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)").positive(),
    S1: param("front.stroke", 3.84, "m", "Front stroke: 82 s x 0.0468 m/s (derived from the seed's luffing time)").positive(),
    S2: param("rear.stroke", 2.17, "m", "Rear stroke: 51 s x 0.0426 m/s (derived from the seed's times)").positive(),
    X10: param("front.initial_retraction", 0.0, "m", "Initial retraction of the front pair from full extension (0 = the seed's start posture)").min(0.0),
    X20: param("rear.initial_retraction", 0.0, "m", "Initial retraction of the rear pair from full extension").min(0.0),
    GAMMA: param("front.angle_to_plane", 0.0873, "rad", "Small angle gamma of each front cylinder to the longitudinal plane (assumed 5 deg; the seed gives no value)").range(0.0, 0.5).display("deg"),
    M1: param("mast.mass", 6635.0943, "kg", "Mast mass m1; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)").positive(),
    I1: param("mast.inertia_B", 1840000.0, "kg.m2", "Mast inertia I1B about B (assumed slender 30 m mast: m1 (r1^2 + L^2/12))").positive(),
    R1: param("mast.cg_distance", 14.2256, "m", "Centroid distance r1 from B along the mast; fitted to the seed's switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)").positive(),
    M2: param("front.block_mass", 1200.0, "kg", "Mass m2 of the two front cylinder blocks (assumed 0.6 t each)").positive(),
    I2: param("front.block_inertia", 6400.0, "kg.m2", "Inertia I2 of the front blocks about their centroid (assumed: 8 m tube)").positive(),
    R2: param("front.block_cg", 4.0, "m", "Centroid distance r2 of the front blocks from A (assumed)").positive(),
    M3: param("front.rod_mass", 600.0, "kg", "Mass m3 of the two front rods (assumed 0.3 t each)").positive(),
    I3: param("front.rod_inertia", 3200.0, "kg.m2", "Inertia I3 of the front rods about their centroid (assumed)").positive(),
    R3: param("front.rod_cg", 4.0, "m", "Centroid distance r3 of the front rods from E (assumed)").positive(),
    M4: param("frame.mass", 1500.0, "kg", "Luffing frame mass m4 (assumed)").positive(),
    I4: param("frame.inertia_C", 7150.0, "kg.m2", "Frame inertia I4C about C (assumed: slender bar m4 CE^2/3)").positive(),
    R4: param("frame.cg_distance", 1.8908, "m", "Centroid distance r4 of the frame from C along C-E (assumed: mid-length)").positive(),
    M5: param("rear.rod_mass", 600.0, "kg", "Mass m5 of the two rear rods (assumed 0.3 t each)").positive(),
    I5: param("rear.rod_inertia", 300.0, "kg.m2", "Inertia I5 of the rear rods about their centroid (assumed)").positive(),
    R5: param("rear.rod_cg", 1.2, "m", "Centroid distance r5 of the rear rods from E (assumed)").positive(),
    M6: param("rear.block_mass", 1200.0, "kg", "Mass m6 of the two rear blocks (assumed 0.6 t each)").positive(),
    I6: param("rear.block_inertia", 600.0, "kg.m2", "Inertia I6 of the rear blocks about their centroid (assumed)").positive(),
    R6: param("rear.block_cg", 1.2, "m", "Centroid distance r6 of the rear blocks from D (assumed)").positive(),
    G: param("gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    STOP_K: param("end_stop.stiffness", 100000000.0, "N/m", "Stiffness of the cylinder end stops at both stroke ends (planar pair)").positive(),
    STOP_D: param("end_stop.damping", 1000000.0, "N.s/m", "Damping of the cylinder end stops").min(0.0),
    RTOL: param("solver.relative_tolerance", 1e-06, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "PileLuffingMechanics",
    identifier: "pile_luffing_mechanics",
    description: "Seed 001 pile driver: planar 2-DOF luffing mechanism (mast, luffing frame, front and rear cylinder pairs, hinges A-E); inputs the two planar cylinder forces, outputs piston motion, mast and frame angles and every hinge force",
    source: "seed 001 (Dynamic modelling of 2-DOF luffing mechanism with serial closed kinematic chains), Sections 2-5, eq. 3-35",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 140.0, step_size: 5e-3, tolerance: 1e-6 },
    create: |v| Ok(Box::new(PileMechanics::new(v)?)),
    run_alone: "front.force = rear.force = 0: the fully extended cylinder pairs rest on their end stops (a few mm) and the hinges carry the weight; nothing luffs. The luffing needs the drive FMU (seed scenario: strategy 2, Gauss-Seidel, 5 ms, 140 s).",
    capabilities: Capabilities::COUPLING,
    domain: &super::units::DOMAIN,
};

/// Everything the equations give at one state.
#[derive(Clone, Copy, Debug)]
pub struct MechState {
    pub qdd: Vector2<f64>,
    pub posture: Posture,
    pub rates: Vector2<f64>,
    pub stop: Vector2<f64>,
    pub hinges: HingeForces,
}

#[derive(Clone, Debug)]
pub struct PileMechanics {
    pub mech: Mechanism,
    stop: EndStop,
    d_min: [f64; 2],
    d_max: [f64; 2],
    cos_gamma: f64,
    y: SVector<f64, 4>,
    solver: Rosenbrock23<4>,
}

impl PileMechanics {
    pub fn new(v: &Values) -> Result<Self, String> {
        let geo = Geometry { b: Vector2::new(v.real(vr::BX), v.real(vr::BY)), d: Vector2::new(v.real(vr::DX), v.real(vr::DY)), ce: v.real(vr::CE), ba: v.real(vr::BA) };
        let g = |i: u32| v.real(i);
        let mass = MassProperties {
            m: [g(vr::M1), g(vr::M2), g(vr::M3), g(vr::M4), g(vr::M5), g(vr::M6)],
            inertia: [g(vr::I1), g(vr::I2), g(vr::I3), g(vr::I4), g(vr::I5), g(vr::I6)],
            r: [g(vr::R1), g(vr::R2), g(vr::R3), g(vr::R4), g(vr::R5), g(vr::R6)],
            gravity: g(vr::G),
        };
        if mass.inertia[0] <= mass.m[0] * mass.r[0] * mass.r[0] {
            return Err(format!("mast.inertia_B = {} kg.m2 must exceed mast.mass * mast.cg_distance^2 = {} kg.m2", mass.inertia[0], mass.m[0] * mass.r[0] * mass.r[0]));
        }
        if mass.inertia[3] <= mass.m[3] * mass.r[3] * mass.r[3] {
            return Err(format!("frame.inertia_C = {} kg.m2 must exceed frame.mass * frame.cg_distance^2", mass.inertia[3]));
        }
        let mech = Mechanism { geo, mass };
        let d_max = [g(vr::D1MAX), g(vr::D2MAX)];
        let d_min = [d_max[0] - g(vr::S1), d_max[1] - g(vr::S2)];
        if d_min[0] <= 0.0 || d_min[1] <= 0.0 {
            return Err("front.stroke / rear.stroke must be shorter than the extended lengths".into());
        }
        for (name, x, s) in [("front.initial_retraction", g(vr::X10), g(vr::S1)), ("rear.initial_retraction", g(vr::X20), g(vr::S2))] {
            if x > s {
                return Err(format!("{} = {} m exceeds the stroke {} m", name, x, s));
            }
        }
        // Every posture of the workspace must be assemblable.
        for &d1 in &[d_min[0], d_max[0]] {
            for &d2 in &[d_min[1], d_max[1]] {
                if mech.angles(d1, d2).is_none() {
                    return Err(format!("geometry does not close at d1 = {:.3} m, d2 = {:.3} m", d1, d2));
                }
            }
        }
        let mut m = PileMechanics {
            mech,
            stop: EndStop { stiffness: g(vr::STOP_K), damping: g(vr::STOP_D) },
            d_min,
            d_max,
            cos_gamma: g(vr::GAMMA).libm_cos(),
            y: SVector::<f64, 4>::zeros(),
            solver: Rosenbrock23::new(Tolerances::from_nominal(g(vr::RTOL), [1.0, 1.0, 0.01, 0.01]), 0.05),
        };
        m.y = m.initial_state(v);
        Ok(m)
    }

    fn initial_state(&self, v: &Values) -> SVector<f64, 4> {
        let d1 = self.d_max[0] - v.real(vr::X10);
        let d2 = self.d_max[1] - v.real(vr::X20);
        let (a, b) = self.mech.angles(d1, d2).unwrap_or((0.0, 0.0));
        SVector::<f64, 4>::new(a, b, 0.0, 0.0)
    }

    pub fn d_min(&self) -> [f64; 2] {
        self.d_min
    }
    pub fn d_max(&self) -> [f64; 2] {
        self.d_max
    }
    pub fn state(&self) -> SVector<f64, 4> {
        self.y
    }

    /// End-stop forces (planar, positive pushing) at lengths `d` and rates `dd`.
    pub fn stop_forces(&self, d: [f64; 2], dd: [f64; 2]) -> Vector2<f64> {
        let mut f = Vector2::zeros();
        for i in 0..2 {
            f[i] = self.stop.force(self.d_min[i] - d[i], -dd[i]) - self.stop.force(d[i] - self.d_max[i], dd[i]);
        }
        f
    }

    /// Equations at state y under planar pair forces `f`.
    pub fn evaluate(&self, y: &SVector<f64, 4>, f: &Vector2<f64>) -> MechState {
        let p = self.mech.posture(y[0], y[1]);
        let qd = Vector2::new(y[2], y[3]);
        let rates = Vector2::new(p.d1.velocity(&qd), p.d2.velocity(&qd));
        let stop = self.stop_forces([p.d1.v, p.d2.v], [rates[0], rates[1]]);
        let ft = f + stop;
        let qdd = self.mech.acceleration(&p, &qd, &ft);
        let hinges = self.mech.hinge_forces(&p, &qd, &qdd, &ft);
        MechState { qdd, posture: p, rates, stop, hinges }
    }

    pub fn rhs(&self, y: &SVector<f64, 4>, f: &Vector2<f64>) -> SVector<f64, 4> {
        let p = self.mech.posture(y[0], y[1]);
        let qd = Vector2::new(y[2], y[3]);
        let rates = [p.d1.velocity(&qd), p.d2.velocity(&qd)];
        let ft = f + self.stop_forces([p.d1.v, p.d2.v], rates);
        let qdd = self.mech.acceleration(&p, &qd, &ft);
        SVector::<f64, 4>::new(y[2], y[3], qdd[0], qdd[1])
    }

    fn forces(v: &Values) -> Vector2<f64> {
        Vector2::new(v.real(vr::F1), v.real(vr::F2))
    }

    fn write_outputs(&self, v: &mut Values, f: &Vector2<f64>) {
        let s = self.evaluate(&self.y, f);
        let p = &s.posture;
        v.set_real(vr::V1, s.rates[0]);
        v.set_real(vr::V2, s.rates[1]);
        v.set_real(vr::X1, p.d1.v - self.d_min[0]);
        v.set_real(vr::X2, p.d2.v - self.d_min[1]);
        v.set_real(vr::L1, p.d1.v);
        v.set_real(vr::L2, p.d2.v);
        v.set_real(vr::ALPHA, self.y[0]);
        v.set_real(vr::BETA, self.y[1]);
        v.set_real(vr::ALPHA_D, self.y[2]);
        v.set_real(vr::BETA_D, self.y[3]);
        v.set_real(vr::ALPHA_DD, s.qdd[0]);
        v.set_real(vr::BETA_DD, s.qdd[1]);
        let h = &s.hinges;
        for (hv, ids) in [(h.a, [vr::HAX, vr::HAY, vr::HA]), (h.b, [vr::HBX, vr::HBY, vr::HB]), (h.c, [vr::HCX, vr::HCY, vr::HC]), (h.d, [vr::HDX, vr::HDY, vr::HD]), (h.e, [vr::HEX, vr::HEY, vr::HE])] {
            v.set_real(ids[0], hv.x);
            v.set_real(ids[1], hv.y);
            v.set_real(ids[2], hv.norm());
        }
        let u1 = Vector2::new(p.phi1.v.libm_cos(), p.phi1.v.libm_sin());
        let u2 = Vector2::new(p.phi2.v.libm_cos(), p.phi2.v.libm_sin());
        let ece = p.e.v / p.e.v.norm();
        v.set_real(vr::HA_S, -h.a.dot(&u1));
        v.set_real(vr::HD_S, -h.d.dot(&u2));
        v.set_real(vr::HC_S, -h.c.dot(&ece));
        let ft = f + s.stop;
        v.set_real(vr::DRV1, -ft[0] / (2.0 * self.cos_gamma));
        v.set_real(vr::DRV2, -ft[1] / 2.0);
        v.set_real(vr::RES_M, h.residual_mast);
        v.set_real(vr::RES_F, h.residual_frame);
        v.set_real(vr::GROUND_Y, h.b.y + h.c.y + h.d.y);
    }
}

impl Model for PileMechanics {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.y = self.initial_state(v);
        let hold = self.mech.static_forces(self.y[0], self.y[1]);
        v.set_real(vr::HOLD1, hold[0]);
        v.set_real(vr::HOLD2, hold[1]);
        v.set_real(vr::ALPHA0, self.y[0]);
        self.write_outputs(v, &Self::forces(v));
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let f = Self::forces(v);
        // Forces held (zero-order hold) or extrapolated with their derivatives from the master.
        let df = Vector2::new(v.real_derivative(vr::F1), v.real_derivative(vr::F2));
        let mut y = self.y;
        let this = &*self;
        let mut rhs = |t: f64, y: &SVector<f64, 4>| this.rhs(y, &(f + df * (t - time)));
        let mut solver = self.solver.clone();
        let r = solver.integrate(&mut rhs, time, time + step, &mut y);
        self.solver = solver;
        self.y = y;
        let t_end = match &r {
            Ok(()) => time + step,
            Err((_, t)) => *t,
        };
        self.write_outputs(v, &(f + df * (t_end - time)));
        r.into()
    }

    fn evaluate_outputs(&self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.write_outputs(v, &Self::forces(v));
        Ok(())
    }

    /// First time derivatives of the motion outputs: d(α)/dt = α', d(α')/dt = α'', d(d_i)/dt = ḋ_i,
    /// d(ḋ_i)/dt = J_i q'' + q'ᵀ H_i q' (eq. 11–20).
    fn output_derivative(&self, _time: f64, v: &Values, id: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(format!("derivative order {} not available", order));
        }
        let s = self.evaluate(&self.y, &Self::forces(v));
        let qd = Vector2::new(self.y[2], self.y[3]);
        let p = &s.posture;
        Ok(match id {
            vr::ALPHA => self.y[2],
            vr::BETA => self.y[3],
            vr::ALPHA_D => s.qdd[0],
            vr::BETA_D => s.qdd[1],
            vr::X1 | vr::L1 => s.rates[0],
            vr::X2 | vr::L2 => s.rates[1],
            vr::V1 => p.d1.velocity(&s.qdd) + p.d1.quadratic(&qd),
            vr::V2 => p.d2.velocity(&s.qdd) + p.d2.quadratic(&qd),
            _ => return Err(format!("no output derivative for {}", VARIABLES[id as usize].name)),
        })
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.y.as_slice());
        out.push(self.solver.h_next);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 5 {
            return Err(format!("mechanics state has {} numbers, expected 5", d.len()));
        }
        self.y = SVector::<f64, 4>::from_column_slice(&d[..4]);
        self.solver.h_next = d[4];
        Ok(())
    }
}
