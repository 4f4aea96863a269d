//! Seed 003 hydraulic-drive FMU: the luffing circuit of Fig. 8–9 (eq. 16–23).
//!
//! Fixed pump (with leakage) → pipe 1 (unloading valve to tank) → 4/3 DCV P→A (meter-in) →
//! pipe 2 → check valve → pipe 3 + cap chamber; rod chamber + pipe 4 → counterbalance valve
//! (piloted from pipe 2, the supply line upstream of the check valve) → pipe 5 → DCV B→T (meter-out) → pipe 6 → filter → tank.
//! States: the oil states of the six volumes: the pipe pressures p1..p6 [Pa, gauge] while
//! the oil is liquid; below the cavitation pressure (−1 bar gauge) the state stores the cavity
//! volume, which refills before the pressure rises again (mass-conserving, `Volume::state_rate`). Inputs: piston velocity and position
//! from the mechanics FMU (the position is extrapolated with the velocity inside the step),
//! boom angle (the DCV closes at the target angle) and valve command.

use crate::components::check_valve::CheckValve;
use crate::components::counterbalance_valve::CounterbalanceValve;
use crate::components::cylinder::Cylinder;
use crate::components::directional_valve::DirectionalValve43;
use crate::components::orifice::Orifice;
use crate::components::pump::FixedPump;
use crate::components::relief_valve::ReliefValve;
use crate::components::tlm_interface::TlmLine;
use crate::models::tlm_port;
use crate::components::volume::Volume;
use crate::fmi::model::{Capabilities, Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::{Rosenbrock23, Tolerances};
use crate::dual::{self, Real};
use nalgebra::{SMatrix, SVector};

const P: &[u32] = &[vr::VELOCITY, vr::WAVE_IN];
const U: &[u32] = &[vr::COMMAND];
/// dF/dt follows the chamber flows: piston motion (velocity, volumes) and valve opening.
const RATE: &[u32] = &[vr::VELOCITY, vr::POSITION, vr::COMMAND, vr::WAVE_IN];

crate::variables! {
    TIME: time(),
    VELOCITY: input("cylinder.velocity", 0.0, "m/s", "Piston velocity, positive extending; from the mechanics FMU").display("mm/s"),
    POSITION: input("cylinder.position", 0.0, "m", "Piston stroke position, 0 = boom horizontal; from the mechanics FMU").display("mm"),
    ANGLE: input("boom.angle", 0.0, "rad", "Boom angle; the directional valve closes when it reaches valve.close_angle").display("deg"),
    COMMAND: input("valve.command", 1.0, "", "Directional valve command: +1 raise (P-A, B-T open), 0 closed, -1 P-B, A-T").range(-1.0, 1.0).saturating(),
    FORCE: output("cylinder.force", "N", "Force of the cylinder on its eyes, positive pushing: p3*A_cap - p4*A_ann - r_f*v (seed 003, eq. 19)").display("kN").depends(P),
    P1: output("pump.pressure", "Pa", "Pressure in pipe 1 (pump outlet)").display("MPa"),
    P2: output("pipe2.pressure", "Pa", "Pressure in pipe 2 (between directional and check valve; pilot of the counterbalance valve)").display("MPa"),
    P3: output("cylinder.cap_pressure", "Pa", "Pressure in pipe 3 and the piston (cap) chamber").display("MPa"),
    P4: output("cylinder.rod_pressure", "Pa", "Pressure in pipe 4 and the rod chamber").display("MPa"),
    P5: output("pipe5.pressure", "Pa", "Pressure in pipe 5 (between counterbalance and directional valve)").display("MPa"),
    P6: output("pipe6.pressure", "Pa", "Pressure in pipe 6 (before the filter)").display("MPa"),
    Q_PUMP: output("pump.flow", "m3/s", "Geometric pump flow omega*Dp").display("L/min"),
    Q_LEAK: output("pump.leakage_flow", "m3/s", "Pump leakage p1/R_lk").display("L/min"),
    Q_RELIEF: output("unloading_valve.flow", "m3/s", "Flow over the unloading valve to tank").display("L/min"),
    Q_INLET: output("valve.inlet_flow", "m3/s", "Flow through the directional valve P-A (meter-in)").display("L/min").depends(U),
    Q_CHECK: output("check_valve.flow", "m3/s", "Flow through the check valve into pipe 3").display("L/min"),
    Q_CBV: output("counterbalance_valve.flow", "m3/s", "Flow from the rod side through the counterbalance valve").display("L/min"),
    Q_OUTLET: output("valve.outlet_flow", "m3/s", "Flow through the directional valve B-T (meter-out)").display("L/min").depends(U),
    Q_FILTER: output("filter.flow", "m3/s", "Flow through the return filter to tank").display("L/min"),
    OPENING: output("valve.opening", "", "Effective directional valve opening (command times closing ramp)").depends(U),
    CLOSED: bool_output("valve.closed", "True once the boom reached valve.close_angle and the valve closed"),
    PUMP_SPEED: param("pump.speed", 151.843_644_923_506_8, "rad/s", "Pump shaft speed (seed 003, Table 1: 1450 rpm)").display("rpm").positive(),
    PUMP_DISP: param("pump.displacement", 1.702_958_8e-5, "m3/rad", "Pump displacement (seed 003, Table 1: 107 ml/rev)").display("ml/rev").positive(),
    PUMP_RLK: param("pump.leakage_resistance", 1e12, "Pa.s/m3", "Pump leakage resistance R_lk (assumption)").positive(),
    PSET: param("unloading_valve.set_pressure", 2.5e7, "Pa", "Setting of the unloading valve (seed 003, Table 1: 25 MPa)").display("MPa").positive(),
    RRL: param("unloading_valve.resistance", 1e8, "Pa.s/m3", "Resistance of the unloading valve above its setting R_rl (assumption)").positive(),
    BETA: param("oil.bulk_modulus", 7e8, "Pa", "Bulk modulus of the oil (seed 003, Table 1)").display("MPa").positive(),
    RHO: param("oil.density", 870.0, "kg/m3", "Oil density (assumption)").positive(),
    CD: param("valve.discharge_coefficient", 0.7, "", "Discharge coefficient of the directional valve orifices (assumption)").positive().max(1.0),
    A_IN: param("valve.inlet_area", 1.86e-6, "m2", "Meter-in opening P-A at full command (assumption: sets the 232 s luffing time)").display("mm2").positive(),
    A_OUT: param("valve.outlet_area", 8e-6, "m2", "Meter-out opening B-T at full command (assumption)").display("mm2").positive(),
    CLOSE_ANGLE: param("valve.close_angle", std::f64::consts::FRAC_PI_2, "rad", "Boom angle at which the directional valve closes (seed 003: vertical)").display("deg"),
    CLOSE_TIME: param("valve.close_time", 0.5, "s", "Closing ramp of the directional valve (assumption: the seed closes it 'immediately' but notes the real valve's operation delay; 0.5 s gives the measured cap pressure of about 0 after closing)").positive(),
    AUTO_CLOSE: bool_param("valve.auto_close", true, "Close the directional valve when boom.angle reaches valve.close_angle"),
    CV_CRACK: param("check_valve.cracking_pressure", 1e5, "Pa", "Cracking pressure of the check valve (assumption)").display("MPa").min(0.0),
    CV_R: param("check_valve.resistance", 3e8, "Pa.s/m3", "Resistance of the open check valve (assumption)").positive(),
    CBV_CRACK: param("counterbalance_valve.crack_pressure", 3.5e6, "Pa", "Spring setting of the counterbalance valve (assumption: about 1.7 x the 2 MPa holding pressure)").display("MPa").positive(),
    CBV_RATIO: param("counterbalance_valve.pilot_ratio", 5.0, "", "Pilot area ratio of the counterbalance valve, piloted from pipe 2 (the supply line upstream of the check valve; assumption: the seed gives no pilot line or ratio)").min(0.0),
    CBV_BAND: param("counterbalance_valve.opening_band", 1e6, "Pa", "Pressure rise from closed to fully open (assumption)").display("MPa").positive(),
    CBV_R: param("counterbalance_valve.resistance", 2.4e9, "Pa.s/m3", "Resistance of the open counterbalance valve (assumption: 0.3 MPa at 7.5 L/min)").positive(),
    R_FILTER: param("filter.resistance", 2e8, "Pa.s/m3", "Return filter resistance (assumption: 0.1 MPa at 30 L/min)").positive(),
    V1: param("pipe1.volume", 2e-3, "m3", "Volume of pipe 1 (assumption)").display("L").positive(),
    V2: param("pipe2.volume", 1e-3, "m3", "Volume of pipe 2 (assumption)").display("L").positive(),
    V5: param("pipe5.volume", 1e-3, "m3", "Volume of pipe 5 (assumption)").display("L").positive(),
    V6: param("pipe6.volume", 1e-3, "m3", "Volume of pipe 6 (assumption)").display("L").positive(),
    V_CAP: param("cylinder.cap_dead_volume", 0.5e-3, "m3", "Cap-side dead volume incl. pipe 3 (assumption)").display("L").positive(),
    V_ROD: param("cylinder.rod_dead_volume", 0.5e-3, "m3", "Rod-side dead volume incl. pipe 4 at full stroke (assumption)").display("L").positive(),
    D_PIS: param("cylinder.piston_diameter", 0.18, "m", "Piston diameter (seed 003, Table 1)").display("mm").positive(),
    D_ROD: param("cylinder.rod_diameter", 0.125, "m", "Rod diameter (seed 003, Table 1)").display("mm").positive(),
    STROKE: param("cylinder.stroke", 2.25, "m", "Usable stroke: set it to the mechanics FMU's calculated cylinder.stroke (the masters and the SSP parameter sets copy it by name; 2.25 m with seed 003's Table 1)").positive(),
    FRICTION: param("cylinder.friction", 1.5e5, "N.s/m", "Viscous piston friction r_f (seed 003, eq. 19; assumption: calibrated to the measured 30 s settling after closure)").min(0.0),
    P_INIT: param("initial_pressure", 0.0, "Pa", "Initial gauge pressure of all pipes and chambers").display("MPa").range(-1e5, 1e8),
    RTOL: param("solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    Q_CAP: output("cylinder.cap_flow", "m3/s", "Flow into the cap chamber (= check valve flow)").display("L/min"),
    OPEN_TIME: param("valve.open_time", 2.0, "s", "Opening ramp of the directional valve at the start of the run (assumption: operator / proportional valve; the measured pressures show no start-up spike)").min(0.0),
    FORCE_RATE: output("cylinder.force_rate", "N/s", "dF/dt with the inputs held: A_cap*p3' - A_ann*p4' (mode 0), Zc/(Zc + r_f) times that (mode 1); its directional derivative by cylinder.velocity is minus the hydraulic stiffness").depends(RATE),
    // TLM interface (src/components/tlm_interface.rs)
    [MODE, TLM_ZC, WAVE_IN, WAVE_OUT, INTERFACE_VELOCITY]: tlm_port::drive(P),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "AugerLuffingDrive",
    identifier: "auger_luffing_drive",
    description: "Seed 003 auger driller: hydraulic luffing drive (fixed pump, unloading valve, 4/3 directional valve, check and counterbalance valves, pipes 1-6, cylinder chambers); inputs piston motion, boom angle and valve command, output cylinder force",
    source: "seed 003 (Dynamic analysis of auger driller during luffing motion by bond graph), Section 3, eq. 16-23, Table 1",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 300.0, step_size: 1e-3, tolerance: 1e-6 }, // seed 003: the 0 -> 90 deg luffing and the hold after closing
    create: |v| Ok(Box::new(AugerDrive::new(v)?)),
    run_alone: "piston blocked (velocity 0), boom at 0°, valve.command = 1: the valve opens over 2 s and the pump fills the cap chamber up to the unloading setting (≈25 MPa, force ≈640 kN); nothing moves. The luffing needs the mechanics FMU.",
    capabilities: Capabilities::COUPLING,
    domain: &super::units::DOMAIN,
};

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveInputs {
    pub velocity: f64,
    pub position: f64,
    pub command: f64,
}

/// All flows [m³/s] at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveFlows<T = f64> {
    pub pump: T,
    pub leakage: T,
    pub relief: T,
    pub inlet: T,
    pub check: T,
    pub counterbalance: T,
    pub outlet: T,
    pub filter: T,
    /// DCV P→B and A→T (negative command).
    pub p_to_b: T,
    pub a_to_t: T,
    pub opening: T,
}

/// What one communication step holds fixed: the inputs at its start, their rates from the
/// master, and the piston velocity at the start (TLM mode).
#[derive(Clone, Copy, Debug)]
struct StepInputs {
    time: f64,
    inp: DriveInputs,
    dv: f64,
    wave: f64,
    dwave: f64,
    v_start: f64,
}

mod jacobian;
pub use jacobian::DriveJacobian;

#[derive(Clone, Debug)]
pub struct AugerDrive {
    pump: FixedPump,
    unloading: ReliefValve,
    valve: DirectionalValve43,
    check: CheckValve,
    cbv: CounterbalanceValve,
    filter_resistance: f64,
    oil: Volume,
    cyl: Cylinder,
    pipe_volumes: [f64; 4], // V1, V2, V5, V6
    close_angle: f64,
    close_time: f64,
    open_time: f64,
    /// Start of the run: the valve opening ramp begins here.
    start_time: f64,
    auto_close: bool,
    /// Time at which the valve started closing (NaN: not yet).
    close_start: f64,
    /// Oil states ψ of pipes 1, 2, cap, rod, pipes 5, 6 (pressure while liquid, cavity
    /// volume below the cavitation pressure: `Volume::state_rate`).
    p: SVector<f64, 6>,
    solver: Rosenbrock23<6>,
    /// `Some` in interface.mode 1 (TLM ports), `None` with force/velocity ports.
    tlm: Option<TlmLine>,
}

impl AugerDrive {
    pub fn new(v: &Values) -> Result<Self, String> {
        let cyl = Cylinder {
            piston_diameter: v.real(vr::D_PIS),
            rod_diameter: v.real(vr::D_ROD),
            stroke: v.real(vr::STROKE),
            cap_dead_volume: v.real(vr::V_CAP),
            rod_dead_volume: v.real(vr::V_ROD),
            friction: v.real(vr::FRICTION),
        };
        if cyl.rod_diameter >= cyl.piston_diameter {
            return Err(format!("cylinder.rod_diameter = {} m must be smaller than cylinder.piston_diameter = {} m", cyl.rod_diameter, cyl.piston_diameter));
        }
        let orifice = Orifice { discharge_coefficient: v.real(vr::CD), density: v.real(vr::RHO), laminar_pressure: 1e4 };
        let rtol = v.real(vr::RTOL);
        let p0 = v.real(vr::P_INIT);
        let tlm = TlmLine::for_mode(v.integer(vr::MODE), v.real(vr::TLM_ZC))?;
        Ok(AugerDrive {
            pump: FixedPump { displacement: v.real(vr::PUMP_DISP), speed: v.real(vr::PUMP_SPEED), leakage_resistance: v.real(vr::PUMP_RLK) },
            unloading: ReliefValve { set_pressure: v.real(vr::PSET), resistance: v.real(vr::RRL) },
            valve: DirectionalValve43 { orifice, inlet_area: v.real(vr::A_IN), outlet_area: v.real(vr::A_OUT) },
            check: CheckValve { cracking_pressure: v.real(vr::CV_CRACK), resistance: v.real(vr::CV_R) },
            cbv: CounterbalanceValve {
                crack_pressure: v.real(vr::CBV_CRACK),
                pilot_ratio: v.real(vr::CBV_RATIO),
                opening_band: v.real(vr::CBV_BAND),
                resistance: v.real(vr::CBV_R),
                check: CheckValve { cracking_pressure: v.real(vr::CV_CRACK), resistance: v.real(vr::CV_R) },
            },
            filter_resistance: v.real(vr::R_FILTER),
            oil: Volume { bulk_modulus: v.real(vr::BETA), cavitation_pressure: -1e5 },
            cyl,
            pipe_volumes: [v.real(vr::V1), v.real(vr::V2), v.real(vr::V5), v.real(vr::V6)],
            close_angle: v.real(vr::CLOSE_ANGLE),
            close_time: v.real(vr::CLOSE_TIME),
            open_time: v.real(vr::OPEN_TIME),
            start_time: 0.0,
            auto_close: v.boolean(vr::AUTO_CLOSE),
            close_start: f64::NAN,
            p: SVector::<f64, 6>::repeat(p0),
            solver: Rosenbrock23::new(Tolerances::from_nominal(rtol, [1e6; 6]), 0.05),
            tlm,
        })
    }

    pub fn cylinder(&self) -> &Cylinder {
        &self.cyl
    }
    /// Gauge pressures p1..p6 [Pa] of the current state.
    pub fn pressures(&self) -> SVector<f64, 6> {
        self.pressures_of(&self.p)
    }
    /// Oil states ψ1..ψ6 (the integrated states; equal to the pressures while no volume
    /// cavitates).
    pub fn oil_states(&self) -> SVector<f64, 6> {
        self.p
    }
    pub fn set_oil_states(&mut self, psi: SVector<f64, 6>) {
        self.p = psi;
    }
    /// Gauge pressures of the oil states `psi`.
    #[inline]
    pub fn pressures_of<T: Real>(&self, psi: &SVector<T, 6>) -> SVector<T, 6> {
        psi.map(|x| self.oil.pressure(x))
    }
    /// dp/dψ of each volume (1 liquid, 0 cavitating).
    #[inline]
    pub fn pressure_slopes(&self, psi: &SVector<f64, 6>) -> SVector<f64, 6> {
        psi.map(|x| self.oil.pressure_slope(x))
    }
    /// Cavity volumes [m³] of pipes 1, 2, cap, rod, pipes 5, 6.
    pub fn cavity_volumes(&self) -> SVector<f64, 6> {
        self.p.map(|x| self.oil.cavity_volume(x))
    }

    /// Closing factor of the directional valve at time `t` (1 open .. 0 closed). Its time
    /// rate is one-sided at the ramp ends like a forward difference (the ramps run over
    /// 0 <= s < 1).
    fn close_factor<T: Real>(&self, t: T) -> T {
        // s.clamp(0, 1), with the ramp's slope at s = 0
        let ramp = |s: T| if s < 0.0 { T::c(0.0) } else if s >= 1.0 { T::c(1.0) } else { s };
        let open = if self.open_time > 0.0 { ramp((t - self.start_time) / self.open_time) } else { T::c(1.0) };
        if self.close_start.is_nan() {
            open
        } else {
            open * (T::c(1.0) - ramp((t - self.close_start) / self.close_time))
        }
    }

    /// Latch the valve closure when the boom reaches the target angle (checked at
    /// communication points).
    pub fn update_latch(&mut self, t: f64, angle: f64) {
        if self.auto_close && self.close_start.is_nan() && angle >= self.close_angle {
            self.close_start = t;
        }
    }

    /// The valve has been closed at the target angle (latched and its closing ramp finished).
    pub fn is_closed(&self, t: f64) -> bool {
        !self.close_start.is_nan() && t >= self.close_start + self.close_time
    }

    /// Flows at time `t`, oil states `psi` (seed 003, eq. 16–22).
    pub fn flows<T: Real>(&self, t: T, psi: &SVector<T, 6>, inp: &DriveInputs) -> DriveFlows<T> {
        let p = &self.pressures_of(psi);
        let u = inp.command.clamp(-1.0, 1.0);
        let opening = if u > 0.0 { self.close_factor(t) * u } else { T::c(u) };
        let dcv = self.valve.flows(opening, p[0], p[1], p[4], p[5]);
        DriveFlows {
            pump: T::c(self.pump.ideal_flow()),
            leakage: self.pump.leakage(p[0]),
            relief: self.unloading.flow(p[0], T::c(0.0)),
            inlet: dcv.p_to_a,
            check: self.check.flow(p[1], p[2]),
            counterbalance: self.cbv.flow(p[3], p[4], p[1]),
            outlet: dcv.b_to_t,
            filter: p[5] / self.filter_resistance,
            p_to_b: dcv.p_to_b,
            a_to_t: dcv.a_to_t,
            opening,
        }
    }

    /// Oil-state rates at time `t`; `x` is the piston position at `t`.
    pub fn rhs(&self, t: f64, p: &SVector<f64, 6>, inp: &DriveInputs, x: f64) -> SVector<f64, 6> {
        self.rhs_with(t, p, inp.velocity, x, inp)
    }

    /// [`rhs`](Self::rhs) in any scalar, piston velocity `v` and position `x` (the command
    /// from `inp`): with dual numbers it gives the Jacobian ([`jacobian`](Self::jacobian)).
    #[inline]
    pub fn rhs_with<T: Real>(&self, t: T, p: &SVector<T, 6>, v: T, x: T, inp: &DriveInputs) -> SVector<T, 6> {
        self.rates(&self.flows(t, p, inp), p, v, x)
    }

    /// Oil-state rates from the flows `q` at oil states `p`, piston velocity `v` and position `x`.
    #[inline]
    fn rates<T: Real>(&self, q: &DriveFlows<T>, p: &SVector<T, 6>, v: T, x: T) -> SVector<T, 6> {
        let [v1, v2, v5, v6] = self.pipe_volumes.map(T::c);
        let a_cap = self.cyl.cap_area();
        let a_ann = self.cyl.annulus_area();
        let zero = T::c(0.0);
        SVector::<T, 6>::from([
            self.oil.state_rate(p[0], v1, q.pump - q.leakage - q.relief - q.inlet - q.p_to_b, zero), // eq. 16
            self.oil.state_rate(p[1], v2, q.inlet - q.check - q.a_to_t, zero),                       // eq. 17
            self.oil.state_rate(p[2], self.cyl.cap_volume(x), q.check, v * a_cap),                   // eq. 18
            self.oil.state_rate(p[3], self.cyl.rod_volume(x), -q.counterbalance, v * -a_ann),        // eq. 20
            self.oil.state_rate(p[4], v5, q.counterbalance - q.outlet + q.p_to_b, zero),             // eq. 21
            self.oil.state_rate(p[5], v6, q.outlet + q.a_to_t - q.filter, zero),                     // eq. 22
        ])
    }

    /// The oil-state rates inside the step `s` at time `t`: the piston position follows the
    /// velocity, so chamber volumes match the piston flow A·v (no volume drift between
    /// communication points); the velocity is held or extrapolated with its derivative from
    /// the master. In TLM mode the velocity comes from the line at these pressures (the line's
    /// damper acts implicitly) and the chamber volumes follow the velocity of the step start.
    #[inline]
    fn step_rhs<T: Real>(&self, s: &StepInputs, t: T, p: &SVector<T, 6>) -> SVector<T, 6> {
        let tau = t - s.time;
        if self.tlm.is_some() {
            let v = self.piston_velocity(p, T::c(0.0), T::c(s.wave) + tau * s.dwave);
            return self.rhs_with(t, p, v, T::c(s.inp.position) + tau * s.v_start, &s.inp);
        }
        let v = T::c(s.inp.velocity) + tau * s.dv;
        self.rhs_with(t, p, v, T::c(s.inp.position) + tau * s.inp.velocity + tau * (0.5 * s.dv) * tau, &s.inp)
    }

    /// Cylinder force at oil states `psi` (eq. 19).
    pub fn force<T: Real>(&self, psi: &SVector<T, 6>, velocity: T) -> T {
        self.cyl.force(self.oil.pressure(psi[2]), self.oil.pressure(psi[3]), velocity) // eq. 19
    }

    /// Piston velocity at pressures `p`: the velocity input (mode 0), or the TLM line's
    /// massless-piston balance `(A_cap·p3 − A_ann·p4 − c_d)/(Zc + r_f)` (mode 1).
    #[inline]
    fn piston_velocity<T: Real>(&self, p: &SVector<T, 6>, velocity_in: T, wave: T) -> T {
        match &self.tlm {
            None => velocity_in,
            Some(l) => l.drive_velocity(self.force(p, T::c(0.0)), self.cyl.friction, wave),
        }
    }

    /// dF/dt with the inputs held (cylinder.force_rate).
    fn force_rate(&self, q: &DriveFlows, inp: &DriveInputs) -> f64 {
        let dpsi = self.rates(q, &self.p, inp.velocity, inp.position);
        let sp = self.pressure_slopes(&self.p);
        let rate = self.cyl.cap_area() * sp[2] * dpsi[2] - self.cyl.annulus_area() * sp[3] * dpsi[3];
        match &self.tlm {
            None => rate,
            Some(l) => l.impedance / (l.impedance + self.cyl.friction) * rate,
        }
    }

    fn inputs(v: &Values) -> DriveInputs {
        DriveInputs { velocity: v.real(vr::VELOCITY), position: v.real(vr::POSITION), command: v.real(vr::COMMAND) }
    }

    fn write_outputs(&self, t: f64, v: &mut Values, inp: &DriveInputs, wave: f64) {
        let inp = &DriveInputs { velocity: self.piston_velocity(&self.p, inp.velocity, wave), ..*inp };
        let q = self.flows(t, &self.p, inp);
        let force = self.force(&self.p, inp.velocity);
        v.set_real(vr::FORCE, force);
        v.set_real(vr::FORCE_RATE, self.force_rate(&q, inp));
        v.set_real(vr::INTERFACE_VELOCITY, inp.velocity);
        v.set_real(vr::WAVE_OUT, TlmLine { impedance: v.real(vr::TLM_ZC) }.wave_from_drive(force, inp.velocity));
        let p = self.pressures();
        for (k, id) in [vr::P1, vr::P2, vr::P3, vr::P4, vr::P5, vr::P6].iter().enumerate() {
            v.set_real(*id, p[k]);
        }
        v.set_real(vr::Q_PUMP, q.pump);
        v.set_real(vr::Q_LEAK, q.leakage);
        v.set_real(vr::Q_RELIEF, q.relief);
        v.set_real(vr::Q_INLET, q.inlet);
        v.set_real(vr::Q_CHECK, q.check);
        v.set_real(vr::Q_CAP, q.check);
        v.set_real(vr::Q_CBV, q.counterbalance);
        v.set_real(vr::Q_OUTLET, q.outlet);
        v.set_real(vr::Q_FILTER, q.filter);
        v.set_real(vr::OPENING, q.opening);
        v.set_boolean(vr::CLOSED, self.is_closed(t));
    }
}

impl Model for AugerDrive {
    fn initialize(&mut self, time: f64, v: &mut Values) -> Result<(), String> {
        self.p = SVector::<f64, 6>::repeat(v.real(vr::P_INIT));
        self.close_start = f64::NAN;
        self.start_time = time;
        self.update_latch(time, v.real(vr::ANGLE));
        let inp = Self::inputs(v);
        self.write_outputs(time, v, &inp, v.real(vr::WAVE_IN));
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let inp = Self::inputs(v);
        let dv = v.real_derivative(vr::VELOCITY);
        let (wave, dwave) = (v.real(vr::WAVE_IN), v.real_derivative(vr::WAVE_IN));
        // TLM mode: the chamber volumes follow the piston velocity of the step start.
        let v_start = self.piston_velocity(&self.p, inp.velocity, wave);
        self.update_latch(time, v.real(vr::ANGLE));
        let mut p = self.p;
        let mut solver = self.solver.clone();
        let this = &*self;
        let s = StepInputs { time, inp, dv, wave, dwave, v_start };
        let mut f = |t: f64, p: &SVector<f64, 6>| this.step_rhs(&s, t, p);
        // Analytic ∂ṗ/∂p and ∂ṗ/∂t (valve ramps, velocity ramp and piston motion:
        // ∂ṗ/∂t + ∂ṗ/∂v·v̇ + ∂ṗ/∂x·v); in TLM mode ∂ṗ/∂t by one forward difference. (The
        // dual-number Jacobian of `step_rhs` in 7 directions gives the same to rounding, and
        // ∂ṗ/∂t exactly in TLM mode, but costs 1.5× per doStep: see `jacobian`.)
        let mut jac = |f: &mut _, t: f64, p: &SVector<f64, 6>, f0: &SVector<f64, 6>, h: f64| {
            let tau = t - time;
            if let Some(l) = &this.tlm {
                // TLM: v_d = (A_cap·p3 − A_ann·p4 − c)/(Zc + r_f) depends on p3, p4
                let inp_t = DriveInputs { velocity: this.piston_velocity(p, 0.0, wave + dwave * tau), ..inp };
                let j = this.jacobian(t, p, &inp_t, inp.position + v_start * tau);
                let g = 1.0 / (l.impedance + this.cyl.friction);
                let sp = this.pressure_slopes(p);
                let mut dp = j.dp;
                for i in 0..6 {
                    dp[(i, 2)] += j.dv[i] * this.cyl.cap_area() * sp[2] * g;
                    dp[(i, 3)] -= j.dv[i] * this.cyl.annulus_area() * sp[3] * g;
                }
                return (dp, Rosenbrock23::<6>::time_derivative_fd(f, t, p, f0, h));
            }
            let inp_t = DriveInputs { velocity: inp.velocity + dv * tau, ..inp };
            let j = this.jacobian(t, p, &inp_t, inp.position + inp.velocity * tau + 0.5 * dv * tau * tau);
            (j.dp, j.dt + j.dv * dv + j.dx * inp_t.velocity)
        };
        let r = solver.integrate_with_jacobian(&mut f, &mut jac, time, time + step, &mut p);
        self.solver = solver;
        self.p = p;
        let t_end = match &r {
            Ok(()) => time + step,
            Err((_, t)) => *t,
        };
        let inp_end = DriveInputs { velocity: inp.velocity + dv * (t_end - time), ..inp };
        self.write_outputs(t_end, v, &inp_end, wave + dwave * (t_end - time));
        r.into()
    }

    fn evaluate_outputs(&self, time: f64, v: &mut Values) -> Result<(), String> {
        let inp = Self::inputs(v);
        self.write_outputs(time, v, &inp, v.real(vr::WAVE_IN));
        Ok(())
    }

    fn output_derivative(&self, time: f64, v: &Values, id: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(format!("derivative order {} not available", order));
        }
        let inp = Self::inputs(v);
        let inp = DriveInputs { velocity: self.piston_velocity(&self.p, inp.velocity, v.real(vr::WAVE_IN)), ..inp };
        let dp = self.rhs(time, &self.p, &inp, inp.position).component_mul(&self.pressure_slopes(&self.p));
        let k = match id {
            vr::P1 => 0,
            vr::P2 => 1,
            vr::P3 => 2,
            vr::P4 => 3,
            vr::P5 => 4,
            vr::P6 => 5,
            // dF/dt = A_cap·p3' − A_ann·p4' − r_f·v' (eq. 19; v' from the input derivative)
            vr::FORCE => {
                let chamber_rate = self.cyl.cap_area() * dp[2] - self.cyl.annulus_area() * dp[3];
                return Ok(match &self.tlm {
                    None => chamber_rate - self.cyl.friction * v.real_derivative(vr::VELOCITY),
                    // F_d = c + Zc·v_d, v_d = (F_ch − c)/(Zc + r_f): F_d = (r_f·c + Zc·F_ch)/(Zc + r_f)
                    Some(l) => (self.cyl.friction * v.real_derivative(vr::WAVE_IN) + l.impedance * chamber_rate) / (l.impedance + self.cyl.friction),
                });
            }
            _ => return Err(format!("no output derivative for {}", VARIABLES[id as usize].name)),
        };
        Ok(dp[k])
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.p.as_slice());
        out.push(self.close_start);
        out.push(self.solver.h_next);
        out.push(self.start_time);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 9 {
            return Err(format!("drive state has {} numbers, expected 9", d.len()));
        }
        self.p = SVector::<f64, 6>::from_column_slice(&d[..6]);
        self.close_start = d[6];
        self.solver.h_next = d[7];
        self.start_time = d[8];
        Ok(())
    }
}

