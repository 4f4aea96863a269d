//! Seed 000 hydraulic-drive FMU: the luffing cylinder circuit of Fig. 3 with angle-position
//! control (seed 000, eqs. 19–27).
//!
//! Constant supply pressure p_s and tank pressure p_T; zero-lapped 4/3 servo valve with
//! turbulent flows (eqs. 19–20); spool with second-order dynamics (eq. 23) driven by the PI
//! angle controller (eqs. 21–22) or, with `controller.enabled = false`, by the external
//! normalised command `valve.command`; chamber pressures by continuity with the hydraulic
//! capacities C = V/E (eq. 24); cross-port relief valves s1 (line a to line b) and s2 (b to a);
//! laminar internal leakage across the piston (a to b, a parameter, 0 = the seed's leak-free
//! assumption (3));
//! cylinder force with viscous damping (eq. 27). States: p_a, p_b, x_v, u_v, ξ.
//! Inputs: piston velocity and position (the position is extrapolated with the velocity
//! inside the step), measured and desired boom angle.

use crate::portable_math::PortableMath;
use crate::components::cylinder::Cylinder;
use crate::components::pi_controller::PiController;
use crate::components::relief_valve::ReliefValve;
use crate::components::servo_valve::ZeroLappedValve;
use crate::components::spool_actuator::SpoolActuator;
use crate::components::volume::Volume;
use crate::fmi::model::{Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::{Rosenbrock23, Tolerances};
use nalgebra::SVector;

const V: &[u32] = &[vr::VELOCITY];
const X: &[u32] = &[vr::POSITION];
const CTRL: &[u32] = &[vr::ANGLE, vr::DESIRED, vr::COMMAND];

crate::variables! {
    TIME: time(),
    VELOCITY: input("cylinder.velocity", 0.0, "m/s", "Piston velocity, positive extending; from the mechanics FMU").display("mm/s"),
    POSITION: input("cylinder.position", 0.457, "m", "Piston stroke position (0 = retracted); sets the chamber volumes; from the mechanics FMU").display("mm"),
    ANGLE: input("boom.angle", 0.174_532_925_199_432_95, "rad", "Measured boom angle (feedback of the PI controller); from the mechanics FMU").display("deg"),
    DESIRED: input("boom.desired_angle", 0.174_532_925_199_432_95, "rad", "Desired boom angle w(t) of the PI controller (seed 000, eq. 21); used when controller.enabled").display("deg"),
    COMMAND: input("valve.command", 0.0, "", "External spool command, normalised: +1 = full opening P-a, b-T (raising), -1 = P-b, a-T; used only when controller.enabled = false (third-party controller)").range(-1.0, 1.0).saturating(),
    FORCE: output("cylinder.force", "N", "Cylinder force Fk = pa*Aa - pb*Ab - c*v, positive pushing (seed 000, eq. 27)").display("kN").depends(V),
    PA: output("cylinder.pressure_a", "Pa", "Pressure in chamber a (piston side) and its line").display("MPa"),
    PB: output("cylinder.pressure_b", "Pa", "Pressure in chamber b (rod side) and its line").display("MPa"),
    QA: output("valve.flow_a", "m3/s", "Valve flow Qa into chamber a (seed 000, eq. 19)").display("L/min"),
    QB: output("valve.flow_b", "m3/s", "Valve flow Qb out of chamber b (seed 000, eq. 20)").display("L/min"),
    QR1: output("relief_valve_1.flow", "m3/s", "Flow Qr1 of cross-port relief valve s1 from line a into line b (opens when pa - pb exceeds its setting)").display("L/min"),
    QR2: output("relief_valve_2.flow", "m3/s", "Flow Qr2 of cross-port relief valve s2 from line b into line a (opens when pb - pa exceeds its setting)").display("L/min"),
    XV: output("valve.spool_position", "m", "Spool position xv (positive: P-a, b-T open)").display("mm"),
    UV: output("valve.spool_velocity", "m/s", "Spool velocity uv (seed 000, eq. 23)").display("mm/s"),
    VY: output("controller.command", "m", "Spool command vy after the stroke limit (PI output, eq. 21-22, or the external command)").display("mm").depends(CTRL),
    ERROR: output("controller.error", "rad", "Angle error xd = w - theta").display("deg").depends(CTRL),
    Q_SUPPLY: output("supply.flow", "m3/s", "Flow drawn from the constant-pressure supply").display("L/min"),
    ENERGY: output("oil.energy", "J", "Energy stored in the compressed oil of both chambers, V*E*(exp(p/E) - 1 - p/E) each (exact for the chamber law with constant E)").display("kJ").depends(X),
    PS: param("supply.pressure", 25e6, "Pa", "Constant supply pressure ps (assumption; seed-models.md 1)").display("MPa").positive(),
    PT: param("tank.pressure", 0.0, "Pa", "Tank pressure pT (gauge)").display("MPa").range(0.0, 1e6),
    Q_NOM: param("valve.nominal_flow", 1.795e-3, "m3/s", "Flow of one metering edge at full opening and valve.nominal_pressure_drop; Bv = Q_N/(xv_max*sqrt(dp_N)) = 1.919e-4 m2/(s*sqrt(Pa)) (assumption, seed 002's valve)").display("L/min").positive(),
    DP_NOM: param("valve.nominal_pressure_drop", 3.5e6, "Pa", "Pressure drop per metering edge at which valve.nominal_flow is rated").display("MPa").positive(),
    XV_MAX: param("valve.max_opening", 5e-3, "m", "Spool stroke xv_max (assumption)").display("mm").positive(),
    P_LAM: param("valve.laminar_pressure", 1e5, "Pa", "Pressure drop below which the valve flow is regularised to laminar (numerical assumption)").display("MPa").positive(),
    W_V: param("valve.natural_frequency", 125.7, "rad/s", "Natural frequency of the spool dynamics sqrt(cv/mv) (assumption: mv = 0.1 kg, cv = 1.58 kN/m)").positive(),
    Z_V: param("valve.damping_ratio", 0.7, "", "Damping ratio of the spool dynamics dv/(2*sqrt(cv*mv)) (assumption)").positive(),
    ENABLED: bool_param("controller.enabled", true, "true: PI angle control on boom.desired_angle; false: the spool follows valve.command (third-party controller)"),
    KP: tunable("controller.gain", 0.15, "m/rad", "Proportional gain Kp: spool travel per radian of angle error (seed 000, eq. 21). Default 0.15 m/rad: gain margin about 2 (6 dB) on the lightly damped 1.06 Hz hydraulic-boom mode at 55-60 deg with the default leakage and boom damping (docs/seed000.md)").min(0.0).max(100.0),
    TP: tunable("controller.reset_time", 5.0, "s", "Integral time constant Tp (seed 000, eq. 21)").positive().min(1e-3),
    PR1: param("relief_valve_1.set_pressure", 28e6, "Pa", "Setting of cross-port relief valve s1 (a to b): opening pressure difference pa - pb (assumption: above the supply pressure)").display("MPa").positive(),
    PR2: param("relief_valve_2.set_pressure", 28e6, "Pa", "Setting of cross-port relief valve s2 (b to a): opening pressure difference pb - pa").display("MPa").positive(),
    R_RELIEF: param("relief_valve.resistance", 5.4e8, "Pa.s/m3", "Pressure rise per flow above the setting of s1 and s2 (1/Kr, Kr = 1.85e-9 m3/(s*Pa) from seed 002)").positive(),
    BETA: param("oil.bulk_modulus", 1.6e9, "Pa", "Effective bulk modulus E of oil and hoses (assumption, seed 002)").display("MPa").positive(),
    D_PIS: param("cylinder.piston_diameter", 0.32, "m", "Bore (assumption: Aa = 0.0804 m2)").display("mm").positive(),
    D_ROD: param("cylinder.rod_diameter", 0.22, "m", "Rod diameter (Ab = 0.0424 m2)").display("mm").positive(),
    STROKE: param("cylinder.stroke", 2.8, "m", "Stroke (same as in the mechanics FMU)").positive(),
    VA0: param("cylinder.dead_volume_a", 5e-3, "m3", "Oil volume of chamber a at position 0, including its line (assumption)").display("L").positive(),
    VB0: param("cylinder.dead_volume_b", 5e-3, "m3", "Oil volume of chamber b at full stroke, including its line (assumption)").display("L").positive(),
    DAMPING: param("cylinder.damping", 5e4, "N.s/m", "Viscous damping coefficient c of the cylinder (seed 000, eq. 27; assumption)").min(0.0),
    F0: param("cylinder.initial_force", 1.116e6, "N", "Cylinder force at the start (static holding force; take the mechanics FMU's calculated parameter of the same name): pa0 = (F0 + pb0*Ab)/Aa, or with leakage and the PI on, the valve bridge's rest state pa0 + pb0 = ps + pT").display("kN"),
    PB0: param("cylinder.initial_pressure_b", 1e6, "Pa", "Pressure in chamber b at the start when the circuit is leak-free or the controller is off (assumption: 1 MPa preload); otherwise the rest state follows from the valve bridge").display("MPa").min(0.0),
    RTOL: param("solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    BV: calculated("valve.flow_coefficient", "", "Flow coefficient Bv of eq. 19-20 in m2/(s*sqrt(Pa)) (no FMI unit for square roots)"),
    LEAK: param("cylinder.leakage_coefficient", 1e-11, "m3/(s.Pa)", "Laminar internal leakage between the chambers (piston seal, valve null leakage and cross-port bleed lumped), a to b: Q_L = C_L*(pa - pb). Assumption: 1e-11 = 6 L/min at 10 MPa; the only hydraulic damping of a zero-lapped valve at null, needed for a stable angle loop (docs/seed000.md); 0 = leak-free (seed assumption (3))").display("cm3/(s.bar)").min(0.0).max(1e-8),
    Q_LEAK: output("cylinder.leakage_flow", "m3/s", "Internal leakage flow across the piston from chamber a to chamber b").display("L/min"),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "CraneLuffingDrive",
    identifier: "crane_luffing_drive",
    description: "Seed 000 crane luffing: constant-pressure supply, zero-lapped 4/3 servo valve with spool dynamics, PI angle-position control, cylinder chambers with cross-port relief valves and internal leakage; inputs piston motion and boom angles, output cylinder force",
    source: "seed 000 (Dynamic responses of hydraulic crane during luffing motion), Section 3.3, eqs. 19-27; parameters from shared/seed-models.md section 1",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 80.5, step_size: 1e-3, tolerance: 1e-6 }, // seed 000: the 10 -> 60 deg luff (0.8 deg/s from 1 s) and 15 s of hold
    create: |v| Ok(Box::new(CraneDrive::new(v)?)),
    run_alone: "boom held at its start angle 10° with boom.desired_angle equal to it: the PI controller holds, the chambers keep the static holding force (≈1.1 MN); nothing moves. The luff needs the mechanics FMU and a desired-angle profile.",
    capabilities: crate::fmi::model::Capabilities::BASIC,
    domain: &super::units::DOMAIN,
};

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveInputs {
    pub velocity: f64,
    pub position: f64,
    pub angle: f64,
    pub desired: f64,
    pub command: f64,
}

/// Flows and controller signals at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveFlows {
    pub qa: f64,
    pub qb: f64,
    pub qr1: f64,
    pub qr2: f64,
    pub supply: f64,
    pub vy: f64,
    pub error: f64,
}

#[derive(Clone, Debug)]
pub struct CraneDrive {
    valve: ZeroLappedValve,
    spool: SpoolActuator,
    pi: PiController,
    enabled: bool,
    relief1: ReliefValve,
    relief2: ReliefValve,
    /// Laminar internal leakage coefficient across the piston C_L [m³/(s·Pa)].
    leakage: f64,
    oil: Volume,
    cyl: Cylinder,
    ps: f64,
    pt: f64,
    pa0: f64,
    pb0: f64,
    /// (p_a, p_b, x_v, u_v, ξ)
    x: SVector<f64, 5>,
    solver: Rosenbrock23<5>,
}

impl CraneDrive {
    pub fn new(v: &Values) -> Result<Self, String> {
        let cyl = Cylinder {
            piston_diameter: v.real(vr::D_PIS),
            rod_diameter: v.real(vr::D_ROD),
            stroke: v.real(vr::STROKE),
            cap_dead_volume: v.real(vr::VA0),
            rod_dead_volume: v.real(vr::VB0),
            friction: v.real(vr::DAMPING),
        };
        if cyl.rod_diameter >= cyl.piston_diameter {
            return Err(format!("cylinder.rod_diameter = {} m must be smaller than cylinder.piston_diameter = {} m", cyl.rod_diameter, cyl.piston_diameter));
        }
        let (ps, pt) = (v.real(vr::PS), v.real(vr::PT));
        if pt >= ps {
            return Err(format!("tank.pressure = {} Pa must be below supply.pressure = {} Pa", pt, ps));
        }
        let xv_max = v.real(vr::XV_MAX);
        let bv = v.real(vr::Q_NOM) / (xv_max * v.real(vr::DP_NOM).sqrt());
        let leakage = v.real(vr::LEAK);
        let enabled = v.boolean(vr::ENABLED);
        let f0 = v.real(vr::F0);
        let (aa, ab) = (cyl.cap_area(), cyl.annulus_area());
        // Start at rest. Leak-free: pb is locked at its preload, pa carries the force. With
        // leakage and the PI on, the rest state is the valve bridge's: the spool stays open by
        // xv0 so that both metering edges pass the leakage flow, Bv xv0 √(ps − pa) = Bv xv0 √(pb − pT),
        // i.e. pa + pb = ps + pT, and pa Aa − pb Ab = F0.
        let (pa0, pb0) = if leakage > 0.0 && enabled {
            let pa = (f0 + (ps + pt) * ab) / (aa + ab);
            (pa, ps + pt - pa)
        } else {
            let pb = v.real(vr::PB0);
            ((f0 + pb * ab) / aa, pb)
        };
        if leakage > 0.0 && enabled && !(pa0 > pt && pa0 < ps) {
            return Err(format!("cylinder.initial_force = {} N cannot be held at rest with supply.pressure = {} Pa (needs pa = {:.4e} Pa)", f0, ps, pa0));
        }
        let (pr1, pr2) = (v.real(vr::PR1), v.real(vr::PR2));
        if pa0 < 0.0 || pa0 - pb0 >= pr1 || pb0 - pa0 >= pr2 {
            return Err(format!(
                "cylinder.initial_force = {} N with cylinder.initial_pressure_b = {} Pa needs pa = {:.4e} Pa: negative, or pa - pb not below relief_valve_1.set_pressure = {} Pa",
                v.real(vr::F0),
                pb0,
                pa0,
                pr1
            ));
        }
        let rtol = v.real(vr::RTOL);
        let mut d = CraneDrive {
            valve: ZeroLappedValve { flow_coefficient: bv, max_opening: xv_max, laminar_pressure: v.real(vr::P_LAM) },
            spool: SpoolActuator { natural_frequency: v.real(vr::W_V), damping_ratio: v.real(vr::Z_V), max_command: xv_max },
            pi: PiController { gain: v.real(vr::KP), reset_time: v.real(vr::TP), limit: xv_max },
            enabled: v.boolean(vr::ENABLED),
            relief1: ReliefValve { set_pressure: pr1, resistance: v.real(vr::R_RELIEF) },
            relief2: ReliefValve { set_pressure: pr2, resistance: v.real(vr::R_RELIEF) },
            leakage: v.real(vr::LEAK),
            oil: Volume { bulk_modulus: v.real(vr::BETA), cavitation_pressure: -1e5 },
            cyl,
            ps,
            pt,
            pa0,
            pb0,
            x: SVector::zeros(),
            solver: Rosenbrock23::new(Tolerances::from_nominal(rtol, [1e6, 1e6, 1e-3, 1e-1, 1e-2]), 0.05),
        };
        d.x = d.rest_state();
        Ok(d)
    }

    /// Initial state (p_a, p_b, x_v, u_v, ξ): at rest; with leakage and the PI on, the spool
    /// open by the x_v0 that feeds the leakage, and the integrator holding that command.
    fn rest_state(&self) -> SVector<f64, 5> {
        let (pa, pb) = (self.pa0, self.pb0);
        let ql = self.leakage * (pa - pb);
        if ql == 0.0 || !self.enabled || self.pi.gain <= 0.0 {
            return SVector::<f64, 5>::from([pa, pb, 0.0, 0.0, 0.0]);
        }
        let v = &self.valve;
        let xv = if ql > 0.0 { ql / (v.flow_coefficient * v.root(self.ps - pa)) } else { ql / (v.flow_coefficient * v.root(pa - self.pt)) };
        let xv = xv.clamp(-v.max_opening, v.max_opening);
        SVector::<f64, 5>::from([pa, pb, xv, 0.0, xv * self.pi.reset_time / self.pi.gain])
    }

    pub fn cylinder(&self) -> &Cylinder {
        &self.cyl
    }
    pub fn state(&self) -> SVector<f64, 5> {
        self.x
    }
    pub fn flow_coefficient(&self) -> f64 {
        self.valve.flow_coefficient
    }

    /// Flows and controller output at state `x`.
    pub fn flows(&self, x: &SVector<f64, 5>, inp: &DriveInputs) -> DriveFlows {
        let (pa, pb, xv, xi) = (x[0], x[1], x[2], x[4]);
        let error = inp.desired - inp.angle;
        let vy = if self.enabled { self.pi.command(error, xi) } else { inp.command.clamp(-1.0, 1.0) * self.valve.max_opening };
        let q = self.valve.flows(xv, self.ps, self.pt, pa, pb);
        DriveFlows {
            qa: q.into_a,
            qb: q.out_of_b,
            // Cross-port: s1 opens on pa − pb and discharges into line b, s2 the reverse.
            qr1: self.relief1.flow(pa, pb),
            qr2: self.relief2.flow(pb, pa),
            supply: q.supply,
            vy: vy.clamp(-self.valve.max_opening, self.valve.max_opening),
            error,
        }
    }

    /// State rates; `pos` is the piston position at the evaluation time.
    pub fn rhs(&self, x: &SVector<f64, 5>, inp: &DriveInputs, pos: f64) -> SVector<f64, 5> {
        let q = self.flows(x, inp);
        let v = inp.velocity;
        let (aa, ab) = (self.cyl.cap_area(), self.cyl.annulus_area());
        let (dxv, duv) = self.spool.rates(x[2], x[3], q.vy);
        let dxi = if self.enabled { self.pi.integrator_rate(q.error, x[4]) } else { 0.0 };
        let ql = self.leakage * (x[0] - x[1]);
        SVector::<f64, 5>::from([
            self.oil.pressure_rate(x[0], self.cyl.cap_volume(pos), q.qa - q.qr1 + q.qr2 - ql, aa * v),  // eq. 24, chamber a
            self.oil.pressure_rate(x[1], self.cyl.rod_volume(pos), -q.qb - q.qr2 + q.qr1 + ql, -ab * v), // eq. 24, chamber b
            dxv,
            duv, // eq. 23
            dxi, // eq. 21-22
        ])
    }

    /// Energy of the compressed oil in both chambers at piston position `pos` [J].
    pub fn oil_energy(&self, x: &SVector<f64, 5>, pos: f64) -> f64 {
        let e = self.oil.bulk_modulus;
        let w = |p: f64, vol: f64| vol * e * ((p / e).libm_exp_m1() - p / e);
        w(x[0], self.cyl.cap_volume(pos)) + w(x[1], self.cyl.rod_volume(pos))
    }

    fn inputs(v: &Values) -> DriveInputs {
        DriveInputs { velocity: v.real(vr::VELOCITY), position: v.real(vr::POSITION), angle: v.real(vr::ANGLE), desired: v.real(vr::DESIRED), command: v.real(vr::COMMAND) }
    }

    fn write_outputs(&self, v: &mut Values, inp: &DriveInputs, pos: f64) {
        let q = self.flows(&self.x, inp);
        v.set_real(vr::FORCE, self.cyl.force(self.x[0], self.x[1], inp.velocity)); // eq. 27
        v.set_real(vr::PA, self.x[0]);
        v.set_real(vr::PB, self.x[1]);
        v.set_real(vr::QA, q.qa);
        v.set_real(vr::QB, q.qb);
        v.set_real(vr::QR1, q.qr1);
        v.set_real(vr::QR2, q.qr2);
        v.set_real(vr::XV, self.x[2]);
        v.set_real(vr::UV, self.x[3]);
        v.set_real(vr::VY, q.vy);
        v.set_real(vr::ERROR, q.error);
        v.set_real(vr::Q_SUPPLY, q.supply);
        v.set_real(vr::ENERGY, self.oil_energy(&self.x, pos));
        v.set_real(vr::BV, self.valve.flow_coefficient);
        v.set_real(vr::Q_LEAK, self.leakage * (self.x[0] - self.x[1]));
    }
}

impl Model for CraneDrive {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.x = self.rest_state();
        self.solver.h_next = 0.0;
        let inp = Self::inputs(v);
        self.write_outputs(v, &inp, inp.position);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let inp = Self::inputs(v);
        let mut x = self.x;
        let mut solver = self.solver.clone();
        let this = &*self;
        // The position follows the held velocity inside the step, so the chamber volumes
        // match the piston flow A·v.
        let mut f = |t: f64, x: &SVector<f64, 5>| this.rhs(x, &inp, inp.position + inp.velocity * (t - time));
        let r = solver.integrate(&mut f, time, time + step, &mut x);
        self.solver = solver;
        self.x = x;
        let t_end = match &r {
            Ok(()) => time + step,
            Err((_, t)) => *t,
        };
        self.write_outputs(v, &inp, inp.position + inp.velocity * (t_end - time));
        r.into()
    }

    /// Outputs at the current state and inputs (an input set between steps): the force and
    /// controller outputs follow the inputs directly, the oil energy the chamber volumes at the
    /// given piston position.
    fn evaluate_outputs(&self, _time: f64, v: &mut Values) -> Result<(), String> {
        let inp = Self::inputs(v);
        self.write_outputs(v, &inp, inp.position);
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.x.as_slice());
        out.push(self.solver.h_next);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 6 {
            return Err(format!("drive state has {} numbers, expected 6", d.len()));
        }
        self.x = SVector::<f64, 5>::from_column_slice(&d[..5]);
        self.solver.h_next = d[5];
        Ok(())
    }

    fn parameters_changed(&mut self, v: &Values) -> Result<(), String> {
        self.pi.gain = v.real(vr::KP);
        self.pi.reset_time = v.real(vr::TP);
        Ok(())
    }
}
