//! Worked example of docs/adding_a_model.md: a one-cylinder lift. A mass m sits on a
//! single-acting hydraulic cylinder (rod side vented to tank); a fixed pump feeds a supply line
//! with a relief valve, and a 4/3 closed-centre valve (command u) connects the line to the cap
//! chamber (u > 0, lift) or the cap chamber to tank (u < 0, lower). Built only from existing
//! components (seed 003 laws, eqs. 16–19):
//!
//! * pump and relief (eq. 16): `Q_s = ω·D_p − p_s/R_lk − max(0, p_s − p_set)/R_rl − Q_PA − Q_PB`;
//! * valve: turbulent orifices `Q = C_d·A·|u|·√(2Δp/ρ)` (P→A, A→T; P→B spills to tank);
//! * volumes (eqs. 16–23): `p_s' = β/V_s·Q_s`, `p_a' = β/V_a(x)·(Q_PA − Q_AT − A·v)`;
//! * piston (eq. 19 with p_rod = 0): `m·v' = p_a·A − r_f·v − m·g + F_stop`, `x' = v`.
//!
//! States y = (x, v, p_s, p_a). The run starts in static equilibrium: the load held at
//! `p_a = m·g/A`, the pump flow over the relief valve.

use crate::components::cylinder::Cylinder;
use crate::components::directional_valve::DirectionalValve43;
use crate::components::end_stop::EndStop;
use crate::components::orifice::Orifice;
use crate::components::pump::FixedPump;
use crate::components::relief_valve::ReliefValve;
use crate::components::volume::Volume;
use crate::fmi::model::{Capabilities, Experiment, Model, ModelInfo, StepOutcome, Values};
use crate::solver::{Rosenbrock23, Tolerances};
use nalgebra::SVector;

crate::variables! {
    TIME: time(),
    COMMAND: input("valve.command", 0.0, "", "Valve command: +1 lift (P-A open), 0 closed, -1 lower (A-T open)").range(-1.0, 1.0).saturating(),
    POSITION: output("cylinder.position", "m", "Piston position above its lower end stop").display("mm"),
    VELOCITY: output("cylinder.velocity", "m/s", "Piston velocity, positive lifting").display("mm/s"),
    P_SUPPLY: output("supply.pressure", "Pa", "Pressure of the supply line between pump, relief valve and valve port P").display("bar"),
    P_CAP: output("cylinder.cap_pressure", "Pa", "Cap-chamber pressure").display("bar"),
    RELIEF_FLOW: output("relief.flow", "m3/s", "Flow over the relief valve to tank"),
    MASS: param("load.mass", 2000.0, "kg", "Lifted mass including the piston (assumption: a workshop lift)").positive(),
    GRAVITY: param("gravity", 9.81, "m/s2", "Gravitational acceleration").positive(),
    PISTON_D: param("cylinder.piston_diameter", 0.08, "m", "Piston diameter (cap area pi/4 d^2)").positive(),
    STROKE: param("cylinder.stroke", 1.0, "m", "Stroke between the end stops").positive(),
    DEAD_V: param("cylinder.dead_volume", 1e-4, "m3", "Cap-side volume at position 0, with its hose").positive(),
    FRICTION: param("cylinder.friction", 2e4, "N.s/m", "Viscous friction of piston and guides (assumption: damps the oil-column mode to about 5 % of critical)").min(0.0),
    X0: param("cylinder.initial_position", 0.8, "m", "Piston position at the start (held at rest)").min(0.0),
    DISPLACEMENT: param("pump.displacement", 1.6e-6, "m3/rad", "Pump displacement (10 cm3/rev)").positive(),
    SPEED: param("pump.speed", 157.0, "rad/s", "Pump shaft speed (1500 rpm)").display("rpm").positive(),
    LEAKAGE: param("pump.leakage_resistance", 1e12, "Pa.s/m3", "Pump leakage resistance (flow p/R to drain)").positive(),
    P_SET: param("relief.set_pressure", 1e7, "Pa", "Relief valve setting").display("bar").positive(),
    R_RELIEF: param("relief.resistance", 1e9, "Pa.s/m3", "Relief valve resistance above its setting").positive(),
    LINE_V: param("supply.volume", 1e-3, "m3", "Oil volume of the supply line").positive(),
    VALVE_A: param("valve.area", 2e-5, "m2", "Opening area of each valve path at |u| = 1").positive(),
    CD: param("valve.discharge_coefficient", 0.7, "", "Discharge coefficient of the valve orifices").positive(),
    RHO: param("oil.density", 870.0, "kg/m3", "Oil density").positive(),
    BETA: param("oil.bulk_modulus", 1.4e9, "Pa", "Oil bulk modulus").display("MPa").positive(),
    STOP_K: param("cylinder.end_stop_stiffness", 1e8, "N/m", "Stiffness of the end stops").positive(),
    STOP_D: param("cylinder.end_stop_damping", 1e5, "N.s/m", "Damping of the end stops").min(0.0),
    RTOL: param("solver.relative_tolerance", 1e-6, "", "Relative tolerance of the internal Rosenbrock integrator").positive().max(1e-2),
    P_HOLD: calculated("cylinder.holding_pressure", "Pa", "Static holding pressure m*g/A of the load").display("bar"),
}

pub static INFO: ModelInfo = ModelInfo {
    model_name: "CylinderLift",
    identifier: "cylinder_lift",
    description: "Worked example (docs/adding_a_model.md): a mass lifted by one single-acting hydraulic cylinder fed by a fixed pump, a relief valve and a 4/3 valve; input valve command, outputs piston motion and pressures",
    source: "example built from the components of seed 003 (pump, relief valve, directional valve, volume, cylinder: eqs. 16-19)",
    variables: VARIABLES,
    experiment: Experiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3, tolerance: 1e-6 },
    create: |v| Ok(Box::new(CylinderLift::new(v)?)),
    run_alone: "valve.command = 0: the valve is closed, the load hangs still on the oil column at the holding pressure m·g/A (39 bar) and the whole pump flow goes over the relief valve at its setting (about 102 bar); nothing moves. Set valve.command = 1 to lift at about 49 mm/s, -1 to lower.",
    capabilities: Capabilities::BASIC,
    domain: &super::units::DOMAIN,
};

#[derive(Clone, Debug)]
pub struct CylinderLift {
    cylinder: Cylinder,
    pump: FixedPump,
    relief: ReliefValve,
    valve: DirectionalValve43,
    oil: Volume,
    stop: EndStop,
    mass: f64,
    gravity: f64,
    line_volume: f64,
    /// State (x, v, p_s, p_a).
    y: SVector<f64, 4>,
    solver: Rosenbrock23<4>,
}

impl CylinderLift {
    pub fn new(v: &Values) -> Result<Self, String> {
        let (stroke, x0) = (v.real(vr::STROKE), v.real(vr::X0));
        if x0 > stroke {
            return Err(format!("cylinder.initial_position = {} m is beyond cylinder.stroke = {} m", x0, stroke));
        }
        let cylinder = Cylinder { piston_diameter: v.real(vr::PISTON_D), rod_diameter: 0.0, stroke, cap_dead_volume: v.real(vr::DEAD_V), rod_dead_volume: 0.0, friction: v.real(vr::FRICTION) };
        let orifice = Orifice { discharge_coefficient: v.real(vr::CD), density: v.real(vr::RHO), laminar_pressure: 1e4 };
        let area = v.real(vr::VALVE_A);
        let mut m = CylinderLift {
            cylinder,
            pump: FixedPump { displacement: v.real(vr::DISPLACEMENT), speed: v.real(vr::SPEED), leakage_resistance: v.real(vr::LEAKAGE) },
            relief: ReliefValve { set_pressure: v.real(vr::P_SET), resistance: v.real(vr::R_RELIEF) },
            valve: DirectionalValve43 { orifice, inlet_area: area, outlet_area: area },
            oil: Volume { bulk_modulus: v.real(vr::BETA), cavitation_pressure: -1e5 },
            stop: EndStop { stiffness: v.real(vr::STOP_K), damping: v.real(vr::STOP_D) },
            mass: v.real(vr::MASS),
            gravity: v.real(vr::GRAVITY),
            line_volume: v.real(vr::LINE_V),
            y: SVector::zeros(),
            solver: Rosenbrock23::new(Tolerances::from_nominal(v.real(vr::RTOL), [0.1, 0.01, 1e6, 1e6]), 0.05),
        };
        m.y = m.static_state(x0);
        Ok(m)
    }

    /// Rest at position `x0` with the valve closed: the cap chamber carries the load,
    /// `p_a = m·g/A`, and the pump flow goes over the relief valve,
    /// `ω·D_p − p_s/R_lk = (p_s − p_set)/R_rl` (eq. 16).
    fn static_state(&self, x0: f64) -> SVector<f64, 4> {
        let (p, r) = (&self.pump, &self.relief);
        let p_s = (p.ideal_flow() + r.set_pressure / r.resistance) / (1.0 / p.leakage_resistance + 1.0 / r.resistance);
        SVector::<f64, 4>::new(x0, 0.0, p_s, self.holding_pressure())
    }

    pub fn holding_pressure(&self) -> f64 {
        self.mass * self.gravity / self.cylinder.cap_area()
    }

    /// y' = f(y) at valve command `u`.
    fn rhs(&self, y: &SVector<f64, 4>, u: f64) -> SVector<f64, 4> {
        let (x, v, p_s, p_a) = (y[0], y[1], y[2], y[3]);
        let c = &self.cylinder;
        let q = self.valve.flows(u, p_s, p_a, 0.0, 0.0); // port B and T go to tank
        let q_pump = self.pump.ideal_flow() - self.pump.leakage(p_s); // eq. 16
        let q_s = q_pump - self.relief.flow(p_s, 0.0) - q.p_to_a - q.p_to_b;
        let dp_s = self.oil.pressure_rate(p_s, self.line_volume, q_s, 0.0); // eq. 16-23
        let dp_a = self.oil.pressure_rate(p_a, c.cap_volume(x), q.p_to_a - q.a_to_t, c.cap_area() * v);
        let f_stop = self.stop.force(-x, -v) - self.stop.force(x - c.stroke, v);
        let a = (c.force(p_a, 0.0, v) + f_stop - self.mass * self.gravity) / self.mass; // eq. 19
        SVector::<f64, 4>::new(v, a, dp_s, dp_a)
    }

    fn write_outputs(&self, v: &mut Values) {
        v.set_real(vr::POSITION, self.y[0]);
        v.set_real(vr::VELOCITY, self.y[1]);
        v.set_real(vr::P_SUPPLY, self.y[2]);
        v.set_real(vr::P_CAP, self.y[3]);
        v.set_real(vr::RELIEF_FLOW, self.relief.flow(self.y[2], 0.0));
        v.set_real(vr::P_HOLD, self.holding_pressure());
    }
}

impl Model for CylinderLift {
    fn initialize(&mut self, _time: f64, v: &mut Values) -> Result<(), String> {
        self.write_outputs(v);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, v: &mut Values) -> StepOutcome {
        let u = v.real(vr::COMMAND);
        let mut y = self.y;
        let this = &*self;
        let mut f = |_t: f64, y: &SVector<f64, 4>| this.rhs(y, u);
        let mut solver = self.solver.clone();
        let r = solver.integrate(&mut f, time, time + step, &mut y);
        self.solver = solver;
        self.y = y;
        self.write_outputs(v);
        r.into()
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.y.as_slice());
        out.push(self.solver.h_next);
    }

    fn restore_state(&mut self, d: &[f64]) -> Result<(), String> {
        if d.len() != 5 {
            return Err(format!("cylinder lift state has {} numbers, expected 5", d.len()));
        }
        self.y = SVector::<f64, 4>::from_column_slice(&d[..4]);
        self.solver.h_next = d[4];
        Ok(())
    }
}
