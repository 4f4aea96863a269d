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
use crate::solver::{LastEval, Rosenbrock23, Tolerances};
use crate::dual::{self, Real};
use nalgebra::{SMatrix, SVector};

const OWN1: &[u32] = &[vr::X1, vr::U1];
const OWN2: &[u32] = &[vr::X2, vr::U2];
/// Meter-in flows share the rated supply: they depend on both sections' openings.
const BOTH: &[u32] = &[vr::X1, vr::U1, vr::X2, vr::U2];

crate::variables! {
    TIME: time(),
    V1: input("front.velocity", 0.0, "m/s", "Rate of the planar front length, positive extending; from the mechanics FMU").display("mm/s"),
    X1: input("front.position", 3.84, "m", "Planar front stroke position, 0 fully retracted; from the mechanics FMU (extrapolated with the velocity inside a step)").display("mm"),
    U1: input("front.command", 0.0, "", "External opening of the front valve section, positive retracting (used with strategy = 0 only)").range(-1.0, 1.0).saturating(),
    V2: input("rear.velocity", 0.0, "m/s", "Rate of the planar rear length, positive extending; from the mechanics FMU").display("mm/s"),
    X2: input("rear.position", 2.17, "m", "Planar rear stroke position, 0 fully retracted; from the mechanics FMU (extrapolated with the velocity inside a step)").display("mm"),
    U2: input("rear.command", 0.0, "", "External opening of the rear valve section, positive retracting (used with strategy = 0 only)").range(-1.0, 1.0).saturating(),
    F1: output("front.force", "N", "Planar force of the front cylinder pair, positive pushing (extending): 2c(p_cap A_cap - p_rod A_ann - r_f v), c = cos(gamma)").display("kN").depends(&[vr::V1]),
    PC1: output("front.cap_pressure", "Pa", "Cap-side pressure of the front pair (gauge)").display("MPa"),
    PR1: output("front.rod_pressure", "Pa", "Rod-side pressure of the front pair (gauge)").display("MPa"),
    QI1: output("front.rod_flow", "m3/s", "Valve flow into the front rod chambers (pair)").display("L/min").depends(BOTH),
    QO1: output("front.cap_flow", "m3/s", "Valve flow into the front cap chambers (pair; negative = meter-out to tank)").display("L/min").depends(BOTH),
    QR1: output("front.relief_flow", "m3/s", "Flow of the front secondary relief valves to tank").display("L/min"),
    OP1: output("front.opening", "", "Opening of the front valve section (positive retracting)").depends(OWN1),
    DONE1: bool_output("front.retracted", "The front pair has completed its retraction (latched at communication points)"),
    F2: output("rear.force", "N", "Planar force of the rear cylinder pair, positive pushing (extending): 2c(p_cap A_cap - p_rod A_ann - r_f v), c = 1").display("kN").depends(&[vr::V2]),
    PC2: output("rear.cap_pressure", "Pa", "Cap-side pressure of the rear pair (gauge)").display("MPa"),
    PR2: output("rear.rod_pressure", "Pa", "Rod-side pressure of the rear pair (gauge)").display("MPa"),
    QI2: output("rear.rod_flow", "m3/s", "Valve flow into the rear rod chambers (pair)").display("L/min").depends(BOTH),
    QO2: output("rear.cap_flow", "m3/s", "Valve flow into the rear cap chambers (pair; negative = meter-out to tank)").display("L/min").depends(BOTH),
    QR2: output("rear.relief_flow", "m3/s", "Flow of the rear secondary relief valves to tank").display("L/min"),
    OP2: output("rear.opening", "", "Opening of the rear valve section (positive retracting)").depends(OWN2),
    DONE2: bool_output("rear.retracted", "The rear pair has completed its retraction (latched at communication points)"),
    QP: output("supply.flow", "m3/s", "Flow delivered by the load-sensing supply (sum of the meter-in flows)").display("L/min").depends(BOTH),
    DONE: bool_output("luffing.done", "Both pairs have completed their retraction"),
    TFIN: output("luffing.finish_time", "s", "Time at which luffing completed (0 while running)"),
    STRAT: int_param("strategy", 2, "Retraction strategy: 1 rear pair fully first, then front; 2 front first, then rear; 3 both at once; 0 external valve commands front.command / rear.command").range(0.0, 3.0),
    T0: param("start_delay", 1.0, "s", "Time after the start at which the first valve section opens").min(0.0),
    TAU: param("ramp_time", 2.0, "s", "Smooth start/stop time constant tau of the motion law (eq. 36-37 are lost; assumed 2 s: about 4 periods of the 2.3 Hz mast-on-oil mode, which keeps the start impact near the seed's few per cent)").positive(),
    VS1: param("front.speed", 0.0468, "m/s", "Uniform retraction speed v1 of the front pair (seed, Section 5.1)").positive(),
    VS2: param("rear.speed", 0.0426, "m/s", "Uniform retraction speed v2 of the rear pair (seed, Section 5.1)").positive(),
    DP1: param("front.piston_diameter", 0.14, "m", "Front piston diameter (assumed; Table 1 lost)").positive(),
    DR1: param("front.rod_diameter", 0.1, "m", "Front rod diameter (assumed)").positive(),
    DP2: param("rear.piston_diameter", 0.14, "m", "Rear piston diameter (assumed, as the front; with the fitted geometry the rear pair holds at most about 300 kN quasi-statically, 20 MPa rod side)").positive(),
    DR2: param("rear.rod_diameter", 0.1, "m", "Rear rod diameter (assumed)").positive(),
    S1: param("front.stroke", 3.84, "m", "Front planar stroke (derived from 82 s x v1)").positive(),
    S2: param("rear.stroke", 2.17, "m", "Rear planar stroke (derived from 51 s x v2)").positive(),
    GAMMA: param("front.angle_to_plane", 0.0873, "rad", "Angle gamma of each front cylinder to the longitudinal plane (assumed 5 deg): real stroke rate = cos(gamma) x planar rate").range(0.0, 0.5).display("deg"),
    VD: param("cylinder.dead_volume", 0.01, "m3", "Dead volume of each chamber incl. hose (per cylinder, assumed: about 20 m of 1 inch hose up a 30 m mast; with 3 L the nearly empty, locked cap chambers at the end of luffing make a mode too stiff for the 5 ms explicit coupling)").positive().display("L"),
    RF: param("cylinder.friction", 20000.0, "N.s/m", "Viscous friction per cylinder (assumed)").min(0.0),
    BETA: param("oil.bulk_modulus", 1200000000.0, "Pa", "Effective bulk modulus of oil and hoses (assumed)").positive().display("MPa"),
    RHO: param("oil.density", 870.0, "kg/m3", "Oil density").positive(),
    CD: param("valve.discharge_coefficient", 0.67, "", "Discharge coefficient of the meter-out orifices").positive().max(1.0),
    AO1: param("front.meter_out_area", 5e-05, "m2", "Meter-out orifice area at full opening, front section (assumed: about 1 MPa at the nominal cap flow)").positive().display("mm2"),
    AO2: param("rear.meter_out_area", 5e-05, "m2", "Meter-out orifice area at full opening, rear section (assumed)").positive().display("mm2"),
    PMAX: param("supply.max_pressure", 30000000.0, "Pa", "Maximum pressure of the load-sensing supply (seed: rated 30 MPa)").positive().display("MPa"),
    PBAND: param("supply.pressure_band", 500000.0, "Pa", "Pressure band over which the meter-in flow fades out below the maximum pressure").positive().display("MPa"),
    QMAX: param("supply.rated_flow", 0.0015, "m3/s", "Rated flow of the load-sensing supply (seed: 90 L/min); the sections share it when they ask for more").positive().display("L/min"),
    PREL: param("relief.set_pressure", 32000000.0, "Pa", "Setting of the secondary (port) relief valves of every chamber (assumed)").positive().display("MPa"),
    RREL: param("relief.resistance", 10000000000.0, "Pa.s/m3", "Flow resistance of the port relief valves above their setting (assumed)").positive(),
    PC0: param("initial_cap_pressure", 500000.0, "Pa", "Initial pressure of the low-pressure chambers (assumed)").min(0.0).display("MPa"),
    HOLD1: param("front.holding_force", -368210.0, "N", "Initial planar front force (the mechanics' calculated holding force; sets the initial rod pressure)").display("kN"),
    HOLD2: param("rear.holding_force", -294994.0, "N", "Initial planar rear force (the mechanics' calculated holding force)").display("kN"),
    XTOL: param("done_tolerance", 0.001, "m", "Remaining stroke below which a pair counts as fully retracted").positive(),
    RTOL: param("solver.relative_tolerance", 1e-06, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    HV: bool_param("holding_valves", true, "Dual load-holding (counterbalance) valves on both lines of each pair, each piloted from the opposite line (assumed circuit; the seed does not document its valves). false: the section's meter-out orifice alone restrains an overrunning load"),
    HCRACK: param("holding.crack_pressure", 29000000.0, "Pa", "Crack (spring) setting of the holding valves: about 1.2 x the highest holding pressure of the luffing (24 MPa front rod side), below the 32 MPa port reliefs").positive().display("MPa"),
    HPILOT: param("holding.pilot_ratio", 4.0, "", "Pilot area ratio of the holding valves (typical 3-8)").positive(),
    HBAND: param("holding.opening_band", 6000000.0, "Pa", "Pressure rise from closed to fully open of the holding valves (6 MPa: with 2 MPa the rear valve chatters while it meters the rear pair near vertical)").positive().display("MPa"),
    HRES: param("holding.resistance", 250000000.0, "Pa.s/m3", "Laminar resistance of the two holding valves of a pair (in parallel) when fully open: 0.35 MPa at 84 L/min").positive(),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "PileLuffingDrive",
    identifier: "pile_luffing_drive",
    description: "Seed 001 pile driver: load-sensing hydraulic drive of the front and rear luffing cylinder pairs with the three retraction strategies; inputs piston motion, outputs the planar pair forces",
    source: "seed 001 (Dynamic modelling of 2-DOF luffing mechanism with serial closed kinematic chains), Sections 5.1, 5.3 and 6, eq. 36-37",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 140.0, step_size: 5e-3, tolerance: 1e-6 },
    create: |v| Ok(Box::new(PileDrive::new(v)?)),
    run_alone: "pistons blocked at the start posture (fully extended): strategy 2 opens the front section at 1 s and its rod pressure rises to the supply limit against the blocked piston; the rear section keeps its holding pressure. The luffing needs the mechanics FMU.",
    capabilities: Capabilities::COUPLING,
    domain: &super::units::DOMAIN,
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
