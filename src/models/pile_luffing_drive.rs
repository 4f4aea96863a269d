//! Seed 001 hydraulic-drive FMU: two actuator channels (front and rear cylinder pairs) on a
//! load-sensing supply (the prototype's system: flow set by the proportional valve opening,
//! independent of load; rated 30 MPa, 90 L/min), each with its cap and rod chambers, a
//! pressure-compensated valve section (meter-in, meter-out orifice) and port relief valves.
//!
//! States: the four chamber pressures (front cap, front rod, rear cap, rear rod) [Pa, gauge],
//! integrated by the L-stable Rosenbrock 2(3). The valve openings follow the retraction motion
//! law (uniform v1, v2 with smooth start and stop, eq. 36–37) sequenced by the `strategy`
//! parameter, or external commands (strategy 0). Inputs: planar piston velocities and stroke
//! positions from the mechanics FMU; outputs: the planar pair forces. Optional dual load-holding
//! (counterbalance) valves per pair ([`LoadHolding`]) lock the chambers in neutral and meter
//! overrunning loads. Capabilities COUPLING: velocity derivatives from the master are used inside
//! the step; pressure and force derivatives are output.

use crate::portable_math::PortableMath;
use crate::components::check_valve::CheckValve;
use crate::components::counterbalance_valve::CounterbalanceValve;
use crate::components::cylinder::Cylinder;
use crate::components::load_holding::LoadHolding;
use crate::components::ls_valve::LsValveSection;
use crate::components::orifice::Orifice;
use crate::components::relief_valve::ReliefValve;
use crate::components::retraction_profile::RetractionProfile;
use crate::components::volume::Volume;
use crate::fmi::model::{Capabilities, Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::fmi::vars::Var;
use crate::solver::{LastEval, Rosenbrock23, Tolerances};
use crate::dual::{self, Real};
use nalgebra::{SMatrix, SVector};

pub mod vr {
    pub const TIME: u32 = 0;
    pub const V1: u32 = 1;
    pub const X1: u32 = 2;
    pub const U1: u32 = 3;
    pub const V2: u32 = 4;
    pub const X2: u32 = 5;
    pub const U2: u32 = 6;
    pub const F1: u32 = 7;
    pub const PC1: u32 = 8;
    pub const PR1: u32 = 9;
    pub const QI1: u32 = 10;
    pub const QO1: u32 = 11;
    pub const QR1: u32 = 12;
    pub const OP1: u32 = 13;
    pub const DONE1: u32 = 14;
    pub const F2: u32 = 15;
    pub const PC2: u32 = 16;
    pub const PR2: u32 = 17;
    pub const QI2: u32 = 18;
    pub const QO2: u32 = 19;
    pub const QR2: u32 = 20;
    pub const OP2: u32 = 21;
    pub const DONE2: u32 = 22;
    pub const QP: u32 = 23;
    pub const DONE: u32 = 24;
    pub const TFIN: u32 = 25;
    pub const STRAT: u32 = 26;
    pub const T0: u32 = 27;
    pub const TAU: u32 = 28;
    pub const VS1: u32 = 29;
    pub const VS2: u32 = 30;
    pub const DP1: u32 = 31;
    pub const DR1: u32 = 32;
    pub const DP2: u32 = 33;
    pub const DR2: u32 = 34;
    pub const S1: u32 = 35;
    pub const S2: u32 = 36;
    pub const GAMMA: u32 = 37;
    pub const VD: u32 = 38;
    pub const RF: u32 = 39;
    pub const BETA: u32 = 40;
    pub const RHO: u32 = 41;
    pub const CD: u32 = 42;
    pub const AO1: u32 = 43;
    pub const AO2: u32 = 44;
    pub const PMAX: u32 = 45;
    pub const PBAND: u32 = 46;
    pub const QMAX: u32 = 47;
    pub const PREL: u32 = 48;
    pub const RREL: u32 = 49;
    pub const PC0: u32 = 50;
    pub const HOLD1: u32 = 51;
    pub const HOLD2: u32 = 52;
    pub const XTOL: u32 = 53;
    pub const RTOL: u32 = 54;
    pub const HV: u32 = 55;
    pub const HCRACK: u32 = 56;
    pub const HPILOT: u32 = 57;
    pub const HBAND: u32 = 58;
    pub const HRES: u32 = 59;
}

const OWN1: &[u32] = &[vr::X1, vr::U1];
const OWN2: &[u32] = &[vr::X2, vr::U2];
/// Meter-in flows share the rated supply: they depend on both sections' openings.
const BOTH: &[u32] = &[vr::X1, vr::U1, vr::X2, vr::U2];

pub static VARIABLES: &[Var] = &[
    Var::time(vr::TIME),
    Var::input(vr::V1, "front.velocity", 0.0, "m/s", "Rate of the planar front length, positive extending; from the mechanics FMU").display("mm/s"),
    Var::input(vr::X1, "front.position", 3.84, "m", "Planar front stroke position, 0 fully retracted; from the mechanics FMU (extrapolated with the velocity inside a step)").display("mm"),
    Var::input(vr::U1, "front.command", 0.0, "", "External opening of the front valve section, positive retracting (used with strategy = 0 only)").range(-1.0, 1.0).saturating(),
    Var::input(vr::V2, "rear.velocity", 0.0, "m/s", "Rate of the planar rear length, positive extending; from the mechanics FMU").display("mm/s"),
    Var::input(vr::X2, "rear.position", 2.17, "m", "Planar rear stroke position, 0 fully retracted; from the mechanics FMU (extrapolated with the velocity inside a step)").display("mm"),
    Var::input(vr::U2, "rear.command", 0.0, "", "External opening of the rear valve section, positive retracting (used with strategy = 0 only)").range(-1.0, 1.0).saturating(),
    Var::output(vr::F1, "front.force", "N", "Planar force of the front cylinder pair, positive pushing (extending): 2c(p_cap A_cap - p_rod A_ann - r_f v), c = cos(gamma)").display("kN").depends(&[vr::V1]),
    Var::output(vr::PC1, "front.cap_pressure", "Pa", "Cap-side pressure of the front pair (gauge)").display("MPa"),
    Var::output(vr::PR1, "front.rod_pressure", "Pa", "Rod-side pressure of the front pair (gauge)").display("MPa"),
    Var::output(vr::QI1, "front.rod_flow", "m3/s", "Valve flow into the front rod chambers (pair)").display("L/min").depends(BOTH),
    Var::output(vr::QO1, "front.cap_flow", "m3/s", "Valve flow into the front cap chambers (pair; negative = meter-out to tank)").display("L/min").depends(BOTH),
    Var::output(vr::QR1, "front.relief_flow", "m3/s", "Flow of the front secondary relief valves to tank").display("L/min"),
    Var::output(vr::OP1, "front.opening", "", "Opening of the front valve section (positive retracting)").depends(OWN1),
    Var::bool_output(vr::DONE1, "front.retracted", "The front pair has completed its retraction (latched at communication points)"),
    Var::output(vr::F2, "rear.force", "N", "Planar force of the rear cylinder pair, positive pushing (extending): 2c(p_cap A_cap - p_rod A_ann - r_f v), c = 1").display("kN").depends(&[vr::V2]),
    Var::output(vr::PC2, "rear.cap_pressure", "Pa", "Cap-side pressure of the rear pair (gauge)").display("MPa"),
    Var::output(vr::PR2, "rear.rod_pressure", "Pa", "Rod-side pressure of the rear pair (gauge)").display("MPa"),
    Var::output(vr::QI2, "rear.rod_flow", "m3/s", "Valve flow into the rear rod chambers (pair)").display("L/min").depends(BOTH),
    Var::output(vr::QO2, "rear.cap_flow", "m3/s", "Valve flow into the rear cap chambers (pair; negative = meter-out to tank)").display("L/min").depends(BOTH),
    Var::output(vr::QR2, "rear.relief_flow", "m3/s", "Flow of the rear secondary relief valves to tank").display("L/min"),
    Var::output(vr::OP2, "rear.opening", "", "Opening of the rear valve section (positive retracting)").depends(OWN2),
    Var::bool_output(vr::DONE2, "rear.retracted", "The rear pair has completed its retraction (latched at communication points)"),
    Var::output(vr::QP, "supply.flow", "m3/s", "Flow delivered by the load-sensing supply (sum of the meter-in flows)").display("L/min").depends(BOTH),
    Var::bool_output(vr::DONE, "luffing.done", "Both pairs have completed their retraction"),
    Var::output(vr::TFIN, "luffing.finish_time", "s", "Time at which luffing completed (0 while running)"),
    Var::int_param(vr::STRAT, "strategy", 2, "Retraction strategy: 1 rear pair fully first, then front; 2 front first, then rear; 3 both at once; 0 external valve commands front.command / rear.command").range(0.0, 3.0),
    Var::param(vr::T0, "start_delay", 1.0, "s", "Time after the start at which the first valve section opens").min(0.0),
    Var::param(vr::TAU, "ramp_time", 2.0, "s", "Smooth start/stop time constant tau of the motion law (eq. 36-37 are lost; assumed 2 s: about 4 periods of the 2.3 Hz mast-on-oil mode, which keeps the start impact near the seed's few per cent)").positive(),
    Var::param(vr::VS1, "front.speed", 0.0468, "m/s", "Uniform retraction speed v1 of the front pair (seed, Section 5.1)").positive(),
    Var::param(vr::VS2, "rear.speed", 0.0426, "m/s", "Uniform retraction speed v2 of the rear pair (seed, Section 5.1)").positive(),
    Var::param(vr::DP1, "front.piston_diameter", 0.14, "m", "Front piston diameter (assumed; Table 1 lost)").positive(),
    Var::param(vr::DR1, "front.rod_diameter", 0.1, "m", "Front rod diameter (assumed)").positive(),
    Var::param(vr::DP2, "rear.piston_diameter", 0.14, "m", "Rear piston diameter (assumed, as the front; with the fitted geometry the rear pair holds at most about 300 kN quasi-statically, 20 MPa rod side)").positive(),
    Var::param(vr::DR2, "rear.rod_diameter", 0.1, "m", "Rear rod diameter (assumed)").positive(),
    Var::param(vr::S1, "front.stroke", 3.84, "m", "Front planar stroke (derived from 82 s x v1)").positive(),
    Var::param(vr::S2, "rear.stroke", 2.17, "m", "Rear planar stroke (derived from 51 s x v2)").positive(),
    Var::param(vr::GAMMA, "front.angle_to_plane", 0.0873, "rad", "Angle gamma of each front cylinder to the longitudinal plane (assumed 5 deg): real stroke rate = cos(gamma) x planar rate").range(0.0, 0.5).display("deg"),
    Var::param(vr::VD, "cylinder.dead_volume", 0.01, "m3", "Dead volume of each chamber incl. hose (per cylinder, assumed: about 20 m of 1 inch hose up a 30 m mast; with 3 L the nearly empty, locked cap chambers at the end of luffing make a mode too stiff for the 5 ms explicit coupling)").positive().display("L"),
    Var::param(vr::RF, "cylinder.friction", 20000.0, "N.s/m", "Viscous friction per cylinder (assumed)").min(0.0),
    Var::param(vr::BETA, "oil.bulk_modulus", 1200000000.0, "Pa", "Effective bulk modulus of oil and hoses (assumed)").positive().display("MPa"),
    Var::param(vr::RHO, "oil.density", 870.0, "kg/m3", "Oil density").positive(),
    Var::param(vr::CD, "valve.discharge_coefficient", 0.67, "", "Discharge coefficient of the meter-out orifices").positive().max(1.0),
    Var::param(vr::AO1, "front.meter_out_area", 5e-05, "m2", "Meter-out orifice area at full opening, front section (assumed: about 1 MPa at the nominal cap flow)").positive().display("mm2"),
    Var::param(vr::AO2, "rear.meter_out_area", 5e-05, "m2", "Meter-out orifice area at full opening, rear section (assumed)").positive().display("mm2"),
    Var::param(vr::PMAX, "supply.max_pressure", 30000000.0, "Pa", "Maximum pressure of the load-sensing supply (seed: rated 30 MPa)").positive().display("MPa"),
    Var::param(vr::PBAND, "supply.pressure_band", 500000.0, "Pa", "Pressure band over which the meter-in flow fades out below the maximum pressure").positive().display("MPa"),
    Var::param(vr::QMAX, "supply.rated_flow", 0.0015, "m3/s", "Rated flow of the load-sensing supply (seed: 90 L/min); the sections share it when they ask for more").positive().display("L/min"),
    Var::param(vr::PREL, "relief.set_pressure", 32000000.0, "Pa", "Setting of the secondary (port) relief valves of every chamber (assumed)").positive().display("MPa"),
    Var::param(vr::RREL, "relief.resistance", 10000000000.0, "Pa.s/m3", "Flow resistance of the port relief valves above their setting (assumed)").positive(),
    Var::param(vr::PC0, "initial_cap_pressure", 500000.0, "Pa", "Initial pressure of the low-pressure chambers (assumed)").min(0.0).display("MPa"),
    Var::param(vr::HOLD1, "front.holding_force", -368210.0, "N", "Initial planar front force (the mechanics' calculated holding force; sets the initial rod pressure)").display("kN"),
    Var::param(vr::HOLD2, "rear.holding_force", -294994.0, "N", "Initial planar rear force (the mechanics' calculated holding force)").display("kN"),
    Var::param(vr::XTOL, "done_tolerance", 0.001, "m", "Remaining stroke below which a pair counts as fully retracted").positive(),
    Var::param(vr::RTOL, "solver.relative_tolerance", 1e-06, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    Var::bool_param(vr::HV, "holding_valves", true, "Dual load-holding (counterbalance) valves on both lines of each pair, each piloted from the opposite line (assumed circuit; the seed does not document its valves). false: the section's meter-out orifice alone restrains an overrunning load"),
    Var::param(vr::HCRACK, "holding.crack_pressure", 29000000.0, "Pa", "Crack (spring) setting of the holding valves: about 1.2 x the highest holding pressure of the luffing (24 MPa front rod side), below the 32 MPa port reliefs").positive().display("MPa"),
    Var::param(vr::HPILOT, "holding.pilot_ratio", 4.0, "", "Pilot area ratio of the holding valves (typical 3-8)").positive(),
    Var::param(vr::HBAND, "holding.opening_band", 6000000.0, "Pa", "Pressure rise from closed to fully open of the holding valves (6 MPa: with 2 MPa the rear valve chatters while it meters the rear pair near vertical)").positive().display("MPa"),
    Var::param(vr::HRES, "holding.resistance", 250000000.0, "Pa.s/m3", "Laminar resistance of the two holding valves of a pair (in parallel) when fully open: 0.35 MPa at 84 L/min").positive(),
];

pub static INFO: ModelInfo = ModelInfo {
    model_name: "PileLuffingDrive",
    identifier: "pile_luffing_drive",
    description: "Seed 001 pile driver: load-sensing hydraulic drive of the front and rear luffing cylinder pairs with the three retraction strategies; inputs piston motion, outputs the planar pair forces",
    source: "seed 001 (Dynamic modelling of 2-DOF luffing mechanism with serial closed kinematic chains), Sections 5.1, 5.3 and 6, eq. 36-37",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 140.0, step_size: 5e-3, tolerance: 1e-6 },
    create: |v| Ok(Box::new(PileDrive::new(v)?)),
    equations_html: "<p><b>Run alone</b> (default experiment, inputs at their start values): pistons blocked at the start posture (fully extended): strategy 2 opens the front section at 1 s and its rod pressure rises to the supply limit against the blocked piston; the rear section keeps its holding pressure. The luffing needs the mechanics FMU.</p>\
<p>States p<sub>cap,i</sub>, p<sub>rod,i</sub> (i = front, rear). p' = &beta;<sub>eff</sub>/V (&Sigma;Q &minus; V'), V<sub>cap</sub> = 2(V<sub>0</sub> + A<sub>cap</sub>c x), V<sub>rod</sub> = 2(V<sub>0</sub> + A<sub>ann</sub>c(S &minus; x)), c = cos&gamma; (front), 1 (rear).</p>\
<p>Retracting (u &gt; 0): Q<sub>rod</sub> = u Q<sub>nom</sub> s &phi;(p<sub>max</sub> &minus; p<sub>rod</sub>), Q<sub>nom</sub> = 2A<sub>ann</sub>c v<sub>i</sub>; Q<sub>cap</sub> = &minus;C<sub>d</sub>uA<sub>out</sub>&radic;(2p<sub>cap</sub>/&rho;); s = min(1, Q<sub>rated</sub>/&Sigma;demand).</p>\
<p>F<sub>i</sub> = 2c(p<sub>cap</sub>A<sub>cap</sub> &minus; p<sub>rod</sub>A<sub>ann</sub> &minus; r<sub>f</sub>c v).</p>\
<p>Opening: smoothstep start over &tau;, stop u = &radic;(x/(v&tau;)) (uniform deceleration). Strategy 1: rear, then front; 2: front, then rear; 3: both; 0: external.</p>\
<p>Holding valves (optional): on each line a counterbalance valve piloted from the other line, x = clamp((p<sub>load</sub> + a p<sub>pilot</sub> &minus; p<sub>crack</sub>)/&Delta;p), draining flow x(p &minus; p<sub>m</sub>)/R = C<sub>d</sub>A&radic;(2p<sub>m</sub>/&rho;) through the meter-out orifice; neutral: pilots vented, chambers locked.</p>",
    capabilities: Capabilities::COUPLING,
};

#[derive(Clone, Copy, Debug, Default)]
pub struct DriveInputs {
    pub velocity: [f64; 2],
    pub position: [f64; 2],
    pub command: [f64; 2],
}

#[derive(Clone, Copy, Debug, Default)]
pub struct DriveFlows<T = f64> {
    /// Valve flow into cap and rod of each pair, relief flows (cap + rod) [m³/s].
    pub cap: [T; 2],
    pub rod: [T; 2],
    pub relief_cap: [T; 2],
    pub relief_rod: [T; 2],
    pub opening: [T; 2],
    pub supply: T,
}

mod jacobian;

#[derive(Clone, Debug)]
pub struct PileDrive {
    pub cyl: [Cylinder; 2],
    pub cos: [f64; 2],
    pub valve: [LsValveSection; 2],
    pub profile: [RetractionProfile; 2],
    /// Load-holding valves (the same on both pairs), `None` when disabled.
    pub holding: Option<LoadHolding>,
    relief: ReliefValve,
    oil: Volume,
    rated_flow: f64,
    strategy: i32,
    delay: f64,
    done_tol: f64,
    hold: [f64; 2],
    p_cap0: f64,
    // discrete state
    start_time: f64,
    t_start: [f64; 2],
    done: [bool; 2],
    finish_time: f64,
    p: SVector<f64, 4>,
    solver: Rosenbrock23<4>,
}

impl PileDrive {
    pub fn new(v: &Values) -> Result<Self, String> {
        let strategy = v.integer(vr::STRAT);
        if !(0..=3).contains(&strategy) {
            return Err(format!("strategy = {} must be 0 (external), 1, 2 or 3", strategy));
        }
        let g = |i: u32| v.real(i);
        let mk = |dp: u32, dr: u32, s: u32, c: f64| -> Result<Cylinder, String> {
            if g(dr) >= g(dp) {
                return Err(format!("rod diameter {} m must be smaller than piston diameter {} m", g(dr), g(dp)));
            }
            Ok(Cylinder { piston_diameter: g(dp), rod_diameter: g(dr), stroke: g(s) * c, cap_dead_volume: g(vr::VD), rod_dead_volume: g(vr::VD), friction: g(vr::RF) })
        };
        let cos = [g(vr::GAMMA).libm_cos(), 1.0];
        let cyl = [mk(vr::DP1, vr::DR1, vr::S1, cos[0])?, mk(vr::DP2, vr::DR2, vr::S2, cos[1])?];
        let orifice = Orifice { discharge_coefficient: g(vr::CD), density: g(vr::RHO), laminar_pressure: 1e4 };
        let speed = [g(vr::VS1), g(vr::VS2)];
        let area_out = [g(vr::AO1), g(vr::AO2)];
        let valve = [0, 1].map(|i| {
            let c = &cyl[i];
            LsValveSection {
                nominal_flow_retract: 2.0 * c.annulus_area() * cos[i] * speed[i],
                nominal_flow_extend: 2.0 * c.cap_area() * cos[i] * speed[i],
                meter_out_area_retract: area_out[i],
                meter_out_area_extend: area_out[i] * c.annulus_area() / c.cap_area(),
                orifice,
                max_pressure: g(vr::PMAX),
                pressure_band: g(vr::PBAND),
            }
        });
        let tau = g(vr::TAU);
        let cb = CounterbalanceValve {
            crack_pressure: g(vr::HCRACK),
            pilot_ratio: g(vr::HPILOT),
            opening_band: g(vr::HBAND),
            resistance: g(vr::HRES),
            // free flow into the chamber is modelled by the meter-in flow itself
            check: CheckValve { cracking_pressure: 1e12, resistance: 1.0 },
        };
        let holding = if v.boolean(vr::HV) { Some(LoadHolding { cap: cb, rod: cb }) } else { None };
        let mut d = PileDrive {
            holding,
            cyl,
            cos,
            valve,
            profile: [RetractionProfile { ramp_time: tau, speed: speed[0] }, RetractionProfile { ramp_time: tau, speed: speed[1] }],
            relief: ReliefValve { set_pressure: g(vr::PREL), resistance: g(vr::RREL) },
            oil: Volume { bulk_modulus: g(vr::BETA), cavitation_pressure: -1e5 },
            rated_flow: g(vr::QMAX),
            strategy,
            delay: g(vr::T0),
            done_tol: g(vr::XTOL),
            hold: [g(vr::HOLD1), g(vr::HOLD2)],
            p_cap0: g(vr::PC0),
            start_time: 0.0,
            t_start: [f64::NAN; 2],
            done: [false; 2],
            finish_time: 0.0,
            p: SVector::<f64, 4>::zeros(),
            solver: Rosenbrock23::new(Tolerances::from_nominal(g(vr::RTOL), [1e6; 4]), 0.05),
        };
        d.p = d.initial_pressures();
        Ok(d)
    }

    /// Pressures that give the holding forces: the low-pressure side at `p_cap0`.
    pub fn initial_pressures(&self) -> SVector<f64, 4> {
        let mut p = SVector::<f64, 4>::zeros();
        for i in 0..2 {
            let c = &self.cyl[i];
            let k = 2.0 * self.cos[i];
            let f = self.hold[i] / k; // per real cylinder
            let (pc, pr) = if f <= self.p_cap0 * (c.cap_area() - c.annulus_area()) {
                (self.p_cap0, (self.p_cap0 * c.cap_area() - f) / c.annulus_area())
            } else {
                ((f + self.p_cap0 * c.annulus_area()) / c.cap_area(), self.p_cap0)
            };
            p[2 * i] = pc;
            p[2 * i + 1] = pr;
        }
        p
    }

    pub fn pressures(&self) -> SVector<f64, 4> {
        self.p
    }
    pub fn is_done(&self) -> [bool; 2] {
        self.done
    }

    /// Integrator statistics since creation: (accepted steps, rejected steps, rhs evaluations).
    pub fn solver_stats(&self) -> (u64, u64, u64) {
        (self.solver.n_steps, self.solver.n_rejected, self.solver.n_rhs)
    }

    /// Latches at a communication point: pairs that finished, pairs that start next.
    pub fn update_schedule(&mut self, t: f64, inp: &DriveInputs) {
        if self.strategy == 0 {
            return;
        }
        let t0 = self.start_time + self.delay;
        for i in 0..2 {
            if !self.t_start[i].is_nan() && !self.done[i] && t > self.t_start[i] && inp.position[i] <= self.done_tol {
                self.done[i] = true;
            }
        }
        // Channel order: 1 rear then front, 2 front then rear, 3 both.
        let (first, second): (&[usize], &[usize]) = match self.strategy {
            1 => (&[1], &[0]),
            2 => (&[0], &[1]),
            _ => (&[0, 1], &[]),
        };
        // The schedule is looked at only at communication points, and the FMU's time is the sum of
        // the master's step sizes: 2000 steps of 0.5 ms add up to 1 - 5.5e-14 s, libcosim's steps
        // (differences of integer-ns times) to 1 s exactly. A start on a communication point must
        // latch there in every master, not one step later; the tolerance is far below any step.
        if t >= t0 - 1e-9 * t0.abs().max(1.0) {
            for &i in first {
                if self.t_start[i].is_nan() {
                    self.t_start[i] = t.max(t0);
                }
            }
        }
        if first.iter().all(|&i| self.done[i]) {
            for &i in second {
                if self.t_start[i].is_nan() {
                    self.t_start[i] = t;
                }
            }
        }
        if self.done[0] && self.done[1] && self.finish_time == 0.0 {
            self.finish_time = t;
        }
    }

    /// Valve openings at time `t` with stroke positions `x`.
    pub fn openings<T: Real>(&self, t: T, inp: &DriveInputs, x: [T; 2]) -> [T; 2] {
        if self.strategy == 0 {
            return [T::c(inp.command[0].clamp(-1.0, 1.0)), T::c(inp.command[1].clamp(-1.0, 1.0))];
        }
        // Aim the stop half the done tolerance short of the end stop, so the pair comes to rest on
        // oil, not on its mechanical stop.
        [0, 1].map(|i| if self.done[i] { T::c(0.0) } else { self.profile[i].opening(t, self.t_start[i], x[i] - 0.5 * self.done_tol) })
    }

    pub fn flows<T: Real>(&self, t: T, p: &SVector<T, 4>, inp: &DriveInputs, x: [T; 2]) -> DriveFlows<T> {
        let u = self.openings(t, inp, x);
        let demand = self.valve[0].demand(u[0]) + self.valve[1].demand(u[1]);
        let share = if demand > self.rated_flow { T::c(self.rated_flow) / demand } else { T::c(1.0) };
        let z = T::c(0.0);
        let mut q = DriveFlows { cap: [z; 2], rod: [z; 2], relief_cap: [z; 2], relief_rod: [z; 2], opening: u, supply: z };
        for i in 0..2 {
            let (qc, qr) = match &self.holding {
                Some(h) => h.flows(&self.valve[i], u[i], share, p[2 * i], p[2 * i + 1]),
                None => self.valve[i].flows(u[i], share, p[2 * i], p[2 * i + 1]),
            };
            q.cap[i] = qc;
            q.rod[i] = qr;
            q.supply += qc.max(0.0) + qr.max(0.0);
            q.relief_cap[i] = self.relief.flow(p[2 * i], z) * 2.0;
            q.relief_rod[i] = self.relief.flow(p[2 * i + 1], z) * 2.0;
        }
        q
    }

    /// Pressure rates; `x` are the planar stroke positions at `t`, `vel` the planar velocities.
    pub fn rhs<T: Real>(&self, t: T, p: &SVector<T, 4>, inp: &DriveInputs, x: [T; 2], vel: [T; 2]) -> SVector<T, 4> {
        self.rates(&self.flows(t, p, inp, x), p, x, vel)
    }

    /// Pressure rates from the valve flows `q` at pressures `p` ([`rhs`](Self::rhs)).
    fn rates<T: Real>(&self, q: &DriveFlows<T>, p: &SVector<T, 4>, x: [T; 2], vel: [T; 2]) -> SVector<T, 4> {
        let mut dp = SVector::<T, 4>::from_element(T::c(0.0));
        for i in 0..2 {
            let c = &self.cyl[i];
            let xr = x[i] * self.cos[i];
            let vr_ = vel[i] * self.cos[i];
            dp[2 * i] = self.oil.pressure_rate(p[2 * i], c.cap_volume(xr) * 2.0, q.cap[i] - q.relief_cap[i], vr_ * (2.0 * c.cap_area()));
            dp[2 * i + 1] = self.oil.pressure_rate(p[2 * i + 1], c.rod_volume(xr) * 2.0, q.rod[i] - q.relief_rod[i], vr_ * (-2.0 * c.annulus_area()));
        }
        dp
    }

    /// Planar pair forces, positive pushing.
    pub fn forces(&self, p: &SVector<f64, 4>, vel: [f64; 2]) -> [f64; 2] {
        [0, 1].map(|i| 2.0 * self.cos[i] * self.cyl[i].force(p[2 * i], p[2 * i + 1], self.cos[i] * vel[i]))
    }

    fn inputs(v: &Values) -> DriveInputs {
        DriveInputs { velocity: [v.real(vr::V1), v.real(vr::V2)], position: [v.real(vr::X1), v.real(vr::X2)], command: [v.real(vr::U1), v.real(vr::U2)] }
    }

    fn write_outputs(&self, t: f64, v: &mut Values, inp: &DriveInputs, x: [f64; 2]) {
        self.write_outputs_from(&self.flows(t, &self.p, inp, x), v, inp);
    }

    /// Outputs from the valve flows `q` at the current pressures.
    fn write_outputs_from(&self, q: &DriveFlows, v: &mut Values, inp: &DriveInputs) {
        let f = self.forces(&self.p, inp.velocity);
        let ids = [[vr::F1, vr::PC1, vr::PR1, vr::QI1, vr::QO1, vr::QR1, vr::OP1], [vr::F2, vr::PC2, vr::PR2, vr::QI2, vr::QO2, vr::QR2, vr::OP2]];
        for i in 0..2 {
            let id = ids[i];
            v.set_real(id[0], f[i]);
            v.set_real(id[1], self.p[2 * i]);
            v.set_real(id[2], self.p[2 * i + 1]);
            v.set_real(id[3], q.rod[i]);
            v.set_real(id[4], q.cap[i]);
            v.set_real(id[5], q.relief_cap[i] + q.relief_rod[i]);
            v.set_real(id[6], q.opening[i]);
        }
        v.set_boolean(vr::DONE1, self.done[0]);
        v.set_boolean(vr::DONE2, self.done[1]);
        v.set_boolean(vr::DONE, self.done[0] && self.done[1]);
        v.set_real(vr::QP, q.supply);
        v.set_real(vr::TFIN, self.finish_time);
    }
}

impl Model for PileDrive {
    fn initialize(&mut self, time: f64, v: &mut Values) -> Result<(), String> {
        self.hold = [v.real(vr::HOLD1), v.real(vr::HOLD2)];
        self.p = self.initial_pressures();
        self.start_time = time;
        self.t_start = [f64::NAN; 2];
        self.done = [false; 2];
        self.finish_time = 0.0;
        let inp = Self::inputs(v);
        self.write_outputs(time, v, &inp, inp.position);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let inp = Self::inputs(v);
        let dv = [v.real_derivative(vr::V1), v.real_derivative(vr::V2)];
        self.update_schedule(time, &inp);
        let mut p = self.p;
        let mut solver = self.solver.clone();
        let this = &*self;
        // Positions follow the velocities inside the step (chamber volumes consistent with the
        // piston flows); the velocities are held or extrapolated with their derivatives.
        let motion = move |tau: f64| {
            let vel = [inp.velocity[0] + dv[0] * tau, inp.velocity[1] + dv[1] * tau];
            let x = [0, 1].map(|i| inp.position[i] + inp.velocity[i] * tau + 0.5 * dv[i] * tau * tau);
            (x, vel)
        };
        // The valve flows of the latest right-hand side (the solver evaluates the Jacobian at the
        // point of its latest evaluation, and ends on the step's end point, where the outputs
        // are written): reused when time and pressures match bit for bit.
        let last = LastEval::<(f64, SVector<f64, 4>), DriveFlows>::new();
        let flows_at = |t: f64, p: &SVector<f64, 4>, x: [f64; 2]| last.get_or((t, *p), || this.flows(t, p, &inp, x));
        let mut f = |t: f64, p: &SVector<f64, 4>| {
            let (x, vel) = motion(t - time);
            this.rates(&flows_at(t, p, x), p, x, vel)
        };
        // Analytic ∂ṗ/∂p and ∂ṗ/∂t (valve opening law, piston motion); hand-written because it
        // pays, see `jacobian`.
        let mut jac = |_: &mut _, t: f64, p: &SVector<f64, 4>, _: &SVector<f64, 4>, _: f64| {
            let (x, vel) = motion(t - time);
            this.derivatives_at(&flows_at(t, p, x), t, p, x, vel, dv)
        };
        let r = solver.integrate_with_jacobian(&mut f, &mut jac, time, time + step, &mut p);
        let t_end = match &r {
            Ok(()) => time + step,
            Err((_, t)) => *t,
        };
        let (x, vel) = motion(t_end - time);
        let q = flows_at(t_end, &p, x);
        self.solver = solver;
        self.p = p;
        self.write_outputs_from(&q, v, &DriveInputs { velocity: vel, ..inp });
        r.into()
    }

    fn evaluate_outputs(&self, time: f64, v: &mut Values) -> Result<(), String> {
        let inp = Self::inputs(v);
        self.write_outputs(time, v, &inp, inp.position);
        Ok(())
    }

    /// First time derivatives of the pressures (the state equations) and of the pair forces:
    /// dF_i/dt = 2c(A_cap p'_cap − A_ann p'_rod − r_f c v'_i), v'_i from the input derivative.
    fn output_derivative(&self, time: f64, v: &Values, id: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(format!("derivative order {} not available", order));
        }
        let inp = Self::inputs(v);
        let dp = self.rhs(time, &self.p, &inp, inp.position, inp.velocity);
        let force_rate = |i: usize, vd: u32| {
            let c = &self.cyl[i];
            2.0 * self.cos[i] * (c.cap_area() * dp[2 * i] - c.annulus_area() * dp[2 * i + 1] - c.friction * self.cos[i] * v.real_derivative(vd))
        };
        Ok(match id {
            vr::PC1 => dp[0],
            vr::PR1 => dp[1],
            vr::PC2 => dp[2],
            vr::PR2 => dp[3],
            vr::F1 => force_rate(0, vr::V1),
            vr::F2 => force_rate(1, vr::V2),
            _ => return Err(format!("no output derivative for {}", VARIABLES[id as usize].name)),
        })
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.p.as_slice());
        out.push(self.solver.h_next);
        out.push(self.start_time);
        out.extend_from_slice(&self.t_start);
        out.push(self.done[0] as u8 as f64);
        out.push(self.done[1] as u8 as f64);
        out.push(self.finish_time);
        out.extend_from_slice(&self.hold);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 13 {
            return Err(format!("drive state has {} numbers, expected 13", d.len()));
        }
        self.p = SVector::<f64, 4>::from_column_slice(&d[..4]);
        self.solver.h_next = d[4];
        self.start_time = d[5];
        self.t_start = [d[6], d[7]];
        self.done = [d[8] != 0.0, d[9] != 0.0];
        self.finish_time = d[10];
        self.hold = [d[11], d[12]];
        Ok(())
    }
}
