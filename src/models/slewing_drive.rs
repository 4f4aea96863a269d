//! Seed 002 hydraulic-drive FMU: hydrostatic closed loop with variable pump, fixed motor and
//! cross-port reliefs (eq. 25–32), regulator unit with 4/3 control valve and spring-centred
//! regulator cylinder (eq. 35–40), and PID speed controller (eq. 44–46), Table 2 defaults.
//!
//! Inputs: motor speed (from the mechanics FMU; the controller measures the slewing speed
//! motor.speed / i), the desired slewing speed, and an external regulating force used when the
//! controller is switched off. Output: motor torque (to the mechanics FMU), pressures, pump
//! setting, flows.
//!
//! States: `[p_A, p_B, xs, ẋs, pa, pb, xv, ẋv, xi, z]` (loop lines, regulator stroke and speed,
//! regulator chambers, spool position and speed, PID integral, derivative filter).
//! Options (parameters): the seed's unclamped regulator or a swash-plate stop at x1max
//! (`pump.clamp_displacement`, with anti-windup of the integral); the two-line loop with
//! boost/flushing at p0 or the literal one-pressure eq. 28/32 (`loop.literal_eq28`); the error
//! gain k that fixes the unknown unit of the speed error (`controller.error_gain`).

use crate::portable_math::PortableMath;
use crate::components::end_stop::EndStop;
use crate::components::hydrostatic_loop::{HydrostaticLoop, LoopFlows, LoopForm};
use crate::components::pid_controller::PidController;
use crate::components::regulator_unit::{RegulatorFlows, RegulatorUnit};
use crate::fmi::model::{Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::{Rosenbrock23, Tolerances};
use crate::dual::{self, Real};
use nalgebra::{SMatrix, SVector};

/// Direct feedthrough (ModelStructure/Outputs): the PID output fR depends on the speed error
/// and its filtered derivative (eq. 44-46), or on the external force with the controller off.
const FORCE_DEPS: &[u32] = &[vr::MOTOR_SPEED, vr::SETPOINT, vr::EXT_FORCE];
const ERROR_DEPS: &[u32] = &[vr::MOTOR_SPEED, vr::SETPOINT];
const SPEED_DEPS: &[u32] = &[vr::MOTOR_SPEED];

const RPM: f64 = std::f64::consts::PI / 30.0;
const REV: f64 = 1.0 / (2.0 * std::f64::consts::PI);

crate::variables! {
    TIME: time(),
    MOTOR_SPEED: input("motor.speed", 0.0, "rad/s", "Hydraulic-motor shaft speed from the mechanics FMU (= i x slewing speed)").display("rpm"),
    SETPOINT: input("controller.setpoint", 0.5 * RPM, "rad/s", "Desired slewing speed w of the superstructure (seed eq. 51: 0.5 rpm for 0 <= t < 10 s, then 0; the master sets it)").display("rpm").range(-1.0, 1.0),
    EXT_FORCE: input("controller.external_force", 0.0, "N", "Regulating force on the control-valve spool used instead of the PID output when controller.enabled is false").range(-1e4, 1e4),
    TORQUE: output("motor.torque", "N.m", "Hydraulic-motor torque M2 = dp V2 (eq. 31), positive driving positive slewing (to the mechanics FMU)"),
    P_A: output("loop.pressure_a", "Pa", "Pressure of loop line A (pump outlet for positive pump setting; p_h in the literal form)").display("bar"),
    P_B: output("loop.pressure_b", "Pa", "Pressure of loop line B (p0 in the literal form)").display("bar"),
    P_HIGH: output("loop.high_pressure", "Pa", "High-side pressure p_h: the higher line (two-line form) or p_h (literal form)").display("bar"),
    REG_PA: output("regulator.pressure_a", "Pa", "Pressure in chamber a of the regulator cylinder (seed Fig. 12)").display("bar"),
    REG_PB: output("regulator.pressure_b", "Pa", "Pressure in chamber b of the regulator cylinder (seed Fig. 12)").display("bar"),
    STROKE: output("pump.setting", "m", "Regulator stroke xs = pump setting (x1max = full displacement)").display("mm"),
    DISP_FRAC: output("pump.displacement_fraction", "", "Pump displacement relative to V1max, xs/x1max (exceeds 1 with the seed's unclamped regulator)"),
    SPOOL: output("valve.position", "m", "Control-valve spool position xv").display("mm"),
    FORCE_R: output("controller.force", "N", "Regulating force fR on the spool (PID output, eq. 46, or the external force)").depends(FORCE_DEPS),
    ERROR: output("controller.error", "", "Speed error xd = k (w - Omega) in controller units (deg/s with the seed preset)").depends(ERROR_DEPS),
    SPEED_MEAS: output("controller.measured_speed", "rad/s", "Slewing speed seen by the controller, motor.speed / i").display("rpm").depends(SPEED_DEPS),
    Q_PUMP: output("pump.flow", "m3/s", "Pump flow Q_in (eq. 29)").display("L/min"),
    Q_MOTOR: output("motor.flow", "m3/s", "Motor flow Q_m = n2 V2 (eq. 30)").display("L/min").depends(SPEED_DEPS),
    Q_RELIEF: output("relief.flow", "m3/s", "Flow through the cross-port relief valves (eq. 28)").display("L/min"),
    Q_BOOST: output("boost.flow", "m3/s", "Net flow from the boost/flushing circuit into the loop (two-line form)").display("L/min"),
    INTEGRAL: output("controller.integral", "", "PID integral state xi (controller units x s)"),
    N1: param("pump.speed", 1680.0 * RPM, "rad/s", "Pump shaft speed n1 (seed 002, Table 2: 1680 rpm), constant").display("rpm").positive(),
    V1: param("pump.max_displacement", 71e-6 * REV, "m3/rad", "Maximum pump displacement V1max (Table 2: 71 cm3)").display("ml/rev").positive(),
    X1MAX: param("pump.max_stroke", 43.62e-3, "m", "Regulator stroke at full displacement x1max (Table 2)").display("mm").positive(),
    V2: param("motor.displacement", 90e-6 * REV, "m3/rad", "Motor displacement V2 (Table 2: 90 cm3)").display("ml/rev").positive(),
    GEAR: param("gear.ratio", 3500.0, "", "Slewing-gear ratio i (Table 2); same value as in the mechanics FMU").positive(),
    CH: param("loop.capacity", 8.125e-13, "m3/Pa", "Hydraulic capacity Ch of a loop line (Table 2: 0.08125 cm3/bar)").display("cm3/bar").positive(),
    KR: param("relief.coefficient", 1.85e-9, "m3/(s.Pa)", "Relief-valve coefficient Kr (Table 2: 185 cm3/bar, read per second)").display("cm3/(s.bar)").positive(),
    PSET: param("relief.pressure", 3e7, "Pa", "Relief setting |p_set| (Table 2: 300 bar)").display("bar").positive(),
    P0: param("loop.low_pressure", 2e6, "Pa", "Constant low (boost) pressure p0 (Table 2: 20 bar)").display("bar").min(0.0),
    GB: param("boost.conductance", 8e-10, "m3/(s.Pa)", "Conductance of the boost/flushing path holding the low line at p0 (assumption: 1 ms time constant with Ch)").display("cm3/(s.bar)").positive(),
    LITERAL: bool_param("loop.literal_eq28", false, "Use the seed's one-pressure loop (eq. 28/32 literally: p_h may fall below p0 when braking) instead of the two-line loop with boost at p0"),
    CLAMP: bool_param("pump.clamp_displacement", false, "Physical swash-plate stop at xs = +-x1max (false = the seed's unclamped regulator, which needs 132 % of V1max for 0.5 rpm)"),
    PS: param("regulator.supply_pressure", 1e7, "Pa", "Supply pressure ps of the control valve (Table 2: 100 bar)").display("bar").positive(),
    BV: param("valve.flow_coefficient", 1.919_046e-4, "", "Flow coefficient Bv of the control valve in m2/(s.Pa^0.5), flow = Bv x opening x sqrt(dp) (Table 2: 3.641 L/(min.bar^0.5.mm))").positive(),
    X0: param("valve.lap", 1e-3, "m", "Lap x0 of the control valve (Table 2: 1 mm; read as underlap, which gives pa = pb = ps/2 at neutral as in Fig. 12)").display("mm").positive(),
    MV: param("valve.spool_mass", 0.1, "kg", "Control-valve piston mass mv (Table 2)").positive(),
    CV: param("valve.spring_stiffness", 3e5, "N/m", "Control-valve spring constant cv (Table 2: 300 N/mm)").display("N/mm").positive(),
    DV: param("valve.damping", 29.709, "N.s/m", "Control-valve damping dv (Table 2: 0.029709 N s/mm)").min(0.0),
    AK: param("regulator.piston_area", 1.3e-4, "m2", "Regulator-cylinder piston area Ak (Table 2: 1.3 cm2)").display("cm2").positive(),
    VM: param("regulator.chamber_volume", 7e-5, "m3", "Chamber volume at xs = 0, va = vb = vm (Table 2: 70 cm3)").display("cm3").positive(),
    MK: param("regulator.piston_mass", 1.0, "kg", "Regulator piston mass mk (Table 2)").positive(),
    CK: param("regulator.spring_stiffness", 1.9e4, "N/m", "Centring-spring constant ck (Table 2: 19 N/mm)").display("N/mm").positive(),
    F0: param("regulator.spring_preload", 66.424, "N", "Initial spring force f0 (Table 2), acting against the stroke in either direction").min(0.0),
    DK: param("regulator.damping", 42.272, "N.s/m", "Regulator damping dk (Table 2: 0.042272 N s/mm)").min(0.0),
    EOL: param("oil.bulk_modulus", 1.6e9, "Pa", "Effective bulk modulus Eol (Table 2: 16000 bar)").display("bar").positive(),
    KP: tunable("controller.kp", 5.0, "N", "Proportional gain Kp: fR per unit of error xd (seed rotary 1/2/3: 5, 10, 25)").min(0.0),
    TP: tunable("controller.tp", 0.10, "s", "Integral time constant Tp (seed rotary 1/2/3: 0.10, 0.12, 0.128 s)").positive().min(1e-3),
    TV: tunable("controller.tv", 0.4, "s", "Derivative time constant Tv (seed: 0.4 s)").min(0.0),
    KERR: param("controller.error_gain", 57.295_779_513_082_32, "s/rad", "Error gain k: xd = k (w - Omega). The seed does not state the unit of xd; seed preset 180/pi (error in deg/s), 60/(2 pi) = 9.549 reads it in rpm").positive(),
    TF: param("controller.filter_time", 0.01, "s", "Time constant of the derivative filter (assumption: the drive sees only the motor speed, so its rate is a filtered difference)").positive(),
    ENABLED: bool_param("controller.enabled", true, "PID active; false: fR = controller.external_force"),
    D_ON_ERR: bool_param("controller.derivative_on_error", false, "Differentiate the whole error (kick at command steps) instead of the measured speed only"),
    ANTI_WINDUP: bool_param("controller.anti_windup", true, "Freeze the integral while the pump is at its stop pushing further (only with pump.clamp_displacement)"),
    RTOL: param("solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    TORQUE_LIMIT: calculated("relief.torque_limit", "N.m", "Motor torque at the relief setting, (p_set - p0) V2"),
    STROKE_05: calculated("pump.stroke_for_setpoint", "m", "Regulator stroke that the initial setpoint needs at steady state, i w V2 x1max / (n1 V1max)"),
    Q_REG_IN: output("regulator.supply_flow", "m3/s", "Flow drawn by the control valve from the ps supply (Q1 + Q4)").display("L/min"),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "SlewingCraneDrive",
    identifier: "slewing_crane_drive",
    description: "Seed 002 mobile crane slewing drive: hydrostatic closed loop (variable pump, fixed motor, cross-port reliefs, boost at p0), regulator unit (4/3 control valve, spring-centred cylinder) and PID speed control; input motor speed and desired slewing speed, output motor torque",
    source: "seed 002 (Sun & Kleeberger 2003), Section 4, eq. 25-46, Table 2",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 40.0, step_size: 2e-3, tolerance: 1e-6 },
    create: |v| Ok(Box::new(SlewingDrive::new(v)?)),
    run_alone: "motor blocked (motor.speed = 0) with the 0.5 rpm setpoint: the PID strokes the pump out, the high-pressure side rises to the relief setting (≈32 MPa) and the pump flow goes over the relief valve. The slewing needs the mechanics FMU.",
    capabilities: crate::fmi::model::Capabilities::BASIC,
    domain: &super::units::DOMAIN,
};

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveInputs {
    pub motor_speed: f64,
    pub setpoint: f64,
    pub external_force: f64,
}

/// Everything the equations give at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveEval<T = f64> {
    pub loop_flows: LoopFlows<T>,
    pub reg: RegulatorFlows<T>,
    pub force: T,
    pub error: f64,
    pub gate: T,
}

#[derive(Clone, Debug)]
pub struct SlewingDrive {
    pub hyd: HydrostaticLoop,
    pub reg: RegulatorUnit,
    pub pid: PidController,
    gear: f64,
    enabled: bool,
    clamp: bool,
    anti_windup: bool,
    s: SVector<f64, 10>,
    solver: Rosenbrock23<10>,
}

impl SlewingDrive {
    pub fn new(v: &Values) -> Result<Self, String> {
        let x1max = v.real(vr::X1MAX);
        let clamp = v.boolean(vr::CLAMP);
        let vm = v.real(vr::VM);
        let ak = v.real(vr::AK);
        let free_stroke = (v.real(vr::PS) * ak) / v.real(vr::CK);
        let lim = if clamp { x1max } else { free_stroke };
        if ak * lim >= vm {
            return Err(format!("regulator.chamber_volume = {} m3 is smaller than the swept volume {} m3", vm, ak * lim));
        }
        let hyd = HydrostaticLoop {
            form: if v.boolean(vr::LITERAL) { LoopForm::Literal } else { LoopForm::TwoLine },
            pump_speed: v.real(vr::N1),
            pump_displacement: v.real(vr::V1),
            max_stroke: x1max,
            motor_displacement: v.real(vr::V2),
            capacity: v.real(vr::CH),
            relief_coefficient: v.real(vr::KR),
            relief_pressure: v.real(vr::PSET),
            low_pressure: v.real(vr::P0),
            boost_conductance: v.real(vr::GB),
        };
        if hyd.relief_pressure <= hyd.low_pressure {
            return Err(format!("relief.pressure = {} Pa must exceed loop.low_pressure = {} Pa", hyd.relief_pressure, hyd.low_pressure));
        }
        let mk = v.real(vr::MK);
        let stop = EndStop { stiffness: 1e7, damping: 2.0 * 0.7 * (1e7 * mk).sqrt() };
        let reg = RegulatorUnit {
            supply_pressure: v.real(vr::PS),
            flow_coefficient: v.real(vr::BV),
            lap: v.real(vr::X0),
            spool_mass: v.real(vr::MV),
            spool_stiffness: v.real(vr::CV),
            spool_damping: v.real(vr::DV),
            piston_area: ak,
            chamber_volume: vm,
            piston_mass: mk,
            spring_stiffness: v.real(vr::CK),
            spring_preload: v.real(vr::F0),
            piston_damping: v.real(vr::DK),
            bulk_modulus: v.real(vr::EOL),
            stop: if clamp { Some((x1max, stop)) } else { None },
        };
        let nominal = Self::nominal(&reg);
        let mut d = SlewingDrive {
            hyd,
            reg,
            pid: Self::controller(v),
            gear: v.real(vr::GEAR),
            enabled: v.boolean(vr::ENABLED),
            clamp,
            anti_windup: v.boolean(vr::ANTI_WINDUP),
            s: SVector::zeros(),
            solver: Rosenbrock23::new(Tolerances::from_nominal(v.real(vr::RTOL), nominal), 0.05),
        };
        d.s = d.initial_state(&Self::inputs(v));
        Ok(d)
    }

    /// Nominal magnitudes of the states for the error norm (absolute tolerance = rtol × nominal):
    /// 1 bar for the four pressures, 0.1 mm for the regulator stroke, the valve lap x0 for the
    /// spool (the valve flows go with x0 ± xv, eq. 36, so an error rtol·x0 is a relative flow
    /// error rtol at neutral), 1 for the PID states. The two velocities get the nominal of
    /// their position times the natural frequency of their oscillator (spool √(cv/mv), eq. 35;
    /// regulator piston on its spring and the oil of both chambers, √((ck + 2E·Ak²/vm)/mk),
    /// eq. 37–39), so a velocity error is weighed by the position error it swings into.
    /// (Before: 1 µm and 1 mm/s for the spool, 1 mm/s for the piston: the spool's ringing after
    /// every input jump at a communication point was resolved to 10⁻¹² m, see
    /// docs/benchmarks_profile.md.)
    pub fn nominal(reg: &RegulatorUnit) -> [f64; 10] {
        let stroke = 1e-4;
        let spool = reg.lap;
        let w_spool = (reg.spool_stiffness / reg.spool_mass).sqrt();
        let oil = 2.0 * reg.bulk_modulus * reg.piston_area * reg.piston_area / reg.chamber_volume;
        let w_piston = ((reg.spring_stiffness + oil) / reg.piston_mass).sqrt();
        [1e5, 1e5, stroke, w_piston * stroke, 1e5, 1e5, spool, w_spool * spool, 1.0, 1.0]
    }

    fn controller(v: &Values) -> PidController {
        PidController {
            kp: v.real(vr::KP),
            tp: v.real(vr::TP),
            tv: v.real(vr::TV),
            error_gain: v.real(vr::KERR),
            filter_time: v.real(vr::TF),
            derivative_on_error: v.boolean(vr::D_ON_ERR),
        }
    }

    fn inputs(v: &Values) -> DriveInputs {
        DriveInputs { motor_speed: v.real(vr::MOTOR_SPEED), setpoint: v.real(vr::SETPOINT), external_force: v.real(vr::EXT_FORCE) }
    }

    /// Rest: loop at p0, regulator centred with both chambers at ps/2, integral 0, filter on
    /// the current signal (no derivative kick at t = 0).
    pub fn initial_state(&self, inp: &DriveInputs) -> SVector<f64, 10> {
        let p0 = self.hyd.low_pressure;
        let pn = self.reg.neutral_pressure();
        let z = self.pid.derivative_signal(inp.setpoint, inp.motor_speed / self.gear);
        SVector::<f64, 10>::from([p0, p0, 0.0, 0.0, pn, pn, 0.0, 0.0, 0.0, z])
    }

    pub fn state(&self) -> SVector<f64, 10> {
        self.s
    }

    /// Integrator statistics since creation: (accepted steps, rejected steps, rhs evaluations).
    pub fn solver_stats(&self) -> (u64, u64, u64) {
        (self.solver.n_steps, self.solver.n_rejected, self.solver.n_rhs)
    }

    /// Equations at state `s`.
    pub fn evaluate<T: Real>(&self, s: &SVector<T, 10>, inp: &DriveInputs) -> (SVector<T, 10>, DriveEval<T>) {
        let omega = inp.motor_speed / self.gear;
        let rs = [s[2], s[3], s[4], s[5], s[6], s[7]];
        let error = self.pid.error(inp.setpoint, omega);
        // anti-windup gate: stop integrating while the pump sits on its stop and the error
        // pushes it further
        let gate = if self.clamp && self.anti_windup && s[2] * error > 0.0 {
            let x1 = self.hyd.max_stroke;
            let r = (s[2].abs() - 0.99 * x1) / (0.005 * x1);
            T::c(0.5) - r.libm_tanh() * 0.5
        } else {
            T::c(1.0)
        };
        let (f_pid, xi_dot, z_dot) = self.pid.evaluate(inp.setpoint, omega, s[8], s[9], gate);
        let force = if self.enabled { f_pid } else { T::c(inp.external_force) };
        let rr = self.reg.rates(&rs, force);
        let lf = self.hyd.flows(s[0], s[1], s[2], inp.motor_speed);
        let ds = SVector::<T, 10>::from([lf.dpa, lf.dpb, rr[0], rr[1], rr[2], rr[3], rr[4], rr[5], xi_dot, z_dot]);
        (ds, DriveEval { loop_flows: lf, reg: self.reg.flows(&rs), force, error, gate })
    }

    /// Analytic Jacobian ∂f/∂s of [`evaluate`](Self::evaluate) at state `s` (inputs held, so
    /// f has no explicit time dependence). Replaces the 11 extra evaluations per integrator
    /// step of the forward-difference Jacobian.
    ///
    /// Kept by hand because it pays (issue 19): the dual-number Jacobian
    /// [`jacobian_derived`](Self::jacobian_derived) agrees with it to 6e-16 (row-normwise over
    /// 20,000 sampled states, both loop forms, clamp on and off; tests/dual_jacobians.rs
    /// asserts 1e-12) but costs 4.4× its time per call (2722 vs 615 ns) and made the FMU's
    /// doStep at least 1.5× as expensive (`bench --quick`: 64–167 vs 41–44 × PassThrough;
    /// the limit is 1.3×).
    pub fn jacobian(&self, s: &SVector<f64, 10>, inp: &DriveInputs) -> SMatrix<f64, 10, 10> {
        let mut j = SMatrix::<f64, 10, 10>::zeros();
        let omega = inp.motor_speed / self.gear;
        // loop rows 0, 1 over p_A, p_B, xs
        let l = self.hyd.rate_slopes(s[0], s[1], s[2], inp.motor_speed);
        for r in 0..2 {
            j[(r, 0)] = l[r][0];
            j[(r, 1)] = l[r][1];
            j[(r, 2)] = l[r][2];
        }
        // regulator rows 2..8 over states 2..8, spool row through fR(xi, z)
        let rs = [s[2], s[3], s[4], s[5], s[6], s[7]];
        let (g, g_f) = self.reg.rates_jacobian(&rs);
        for r in 0..6 {
            for c in 0..6 {
                j[(2 + r, 2 + c)] = g[r][c];
            }
        }
        if self.enabled {
            let pid = &self.pid;
            j[(7, 8)] = g_f[5] * pid.kp / pid.tp;
            j[(7, 9)] = -g_f[5] * pid.kp * pid.tv / pid.filter_time;
        }
        // PID: ẋi = xd·gate(xs), ż = (signal − z)/T_f
        let error = self.pid.error(inp.setpoint, omega);
        if self.clamp && self.anti_windup && error * s[2] > 0.0 {
            let x1 = self.hyd.max_stroke;
            let th = ((s[2].abs() - 0.99 * x1) / (0.005 * x1)).libm_tanh();
            j[(8, 2)] = error * (-0.5 * (1.0 - th * th) * s[2].signum() / (0.005 * x1));
        }
        j[(9, 9)] = -1.0 / self.pid.filter_time;
        j
    }

    /// [`jacobian`](Self::jacobian) by forward-mode dual numbers through the same equations as
    /// [`evaluate`](Self::evaluate) (10 directions): the exact check of the hand-written one.
    pub fn jacobian_derived(&self, s: &SVector<f64, 10>, inp: &DriveInputs) -> SMatrix<f64, 10, 10> {
        dual::derivatives(&self.evaluate(&dual::seed::<10, 10>(s), inp).0)
    }

    fn write_outputs(&self, v: &mut Values, inp: &DriveInputs) {
        let s = &self.s;
        let (_, e) = self.evaluate(s, inp);
        v.set_real(vr::TORQUE, self.hyd.torque(s[0], s[1]));
        v.set_real(vr::P_A, s[0]);
        v.set_real(vr::P_B, if self.hyd.form == LoopForm::Literal { self.hyd.low_pressure } else { s[1] });
        v.set_real(vr::P_HIGH, self.hyd.high_pressure(s[0], s[1]));
        v.set_real(vr::REG_PA, s[4]);
        v.set_real(vr::REG_PB, s[5]);
        v.set_real(vr::STROKE, s[2]);
        v.set_real(vr::DISP_FRAC, s[2] / self.hyd.max_stroke);
        v.set_real(vr::SPOOL, s[6]);
        v.set_real(vr::FORCE_R, e.force);
        v.set_real(vr::ERROR, e.error);
        v.set_real(vr::SPEED_MEAS, inp.motor_speed / self.gear);
        v.set_real(vr::Q_PUMP, e.loop_flows.pump);
        v.set_real(vr::Q_MOTOR, e.loop_flows.motor);
        v.set_real(vr::Q_RELIEF, e.loop_flows.relief);
        v.set_real(vr::Q_BOOST, e.loop_flows.boost);
        v.set_real(vr::INTEGRAL, s[8]);
        v.set_real(vr::Q_REG_IN, e.reg.q1 + e.reg.q4);
    }

    /// Calculated parameters: fixed after initialisation (the stroke for the *initial* setpoint).
    fn write_calculated(&self, v: &mut Values) {
        v.set_real(vr::TORQUE_LIMIT, (self.hyd.relief_pressure - self.hyd.low_pressure) * self.hyd.motor_displacement);
        let w = v.real(vr::SETPOINT);
        v.set_real(vr::STROKE_05, self.gear * w * self.hyd.motor_displacement * self.hyd.max_stroke / (self.hyd.pump_speed * self.hyd.pump_displacement));
    }
}

impl Model for SlewingDrive {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        let inp = Self::inputs(v);
        self.s = self.initial_state(&inp);
        self.solver.h_next = 0.0;
        self.write_outputs(v, &inp);
        self.write_calculated(v);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let inp = Self::inputs(v);
        let mut s = self.s;
        let mut solver = self.solver.clone();
        let this = &*self;
        let mut f = |_t: f64, s: &SVector<f64, 10>| this.evaluate(s, &inp).0;
        // analytic Jacobian; ∂f/∂t = 0 (inputs held over the step)
        let mut jac = |_f: &mut _, _t: f64, s: &SVector<f64, 10>, _f0: &SVector<f64, 10>, _h: f64| (this.jacobian(s, &inp), SVector::<f64, 10>::zeros());
        let r = solver.integrate_with_jacobian(&mut f, &mut jac, time, time + step, &mut s);
        self.solver = solver;
        self.s = s;
        self.write_outputs(v, &inp);
        r.into()
    }

    /// Outputs at the current state and the inputs set since the step (fR, error, measured
    /// speed and motor flow follow the inputs directly; everything else is a state).
    fn evaluate_outputs(&self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.write_outputs(v, &Self::inputs(v));
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.s.as_slice());
        out.push(self.solver.h_next);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 11 {
            return Err(format!("drive state has {} numbers, expected 11", d.len()));
        }
        self.s = SVector::<f64, 10>::from_column_slice(&d[..10]);
        self.solver.h_next = d[10];
        Ok(())
    }

    fn parameters_changed(&mut self, v: &Values) -> Result<(), String> {
        self.pid = Self::controller(v);
        Ok(())
    }
}
