//! SSP 1.0 packages (System Structure and Parameterization) of the crane systems.
//!
//! For every seed system: `SystemStructure.ssd` with the FMUs as components
//! (`resources/<modelName>.fmu` inside the archive), their connectors with units, the
//! connections matched by name (an output of one component that is an input of the other), the
//! unit definitions, the default experiment, and one parameter set (`resources/<scenario>.ssv`)
//! per scenario of the seed. Everything about the FMUs' interfaces is derived from the same
//! variable tables as `modelDescription.xml` (causality, type, unit, start values); nothing is
//! written by hand.
//!
//! Connectors: every output of a component except the TLM wave ports (`tlm.*`, for a delay-line
//! master only: docs/tools.md says how to connect them on purpose), and the inputs that are
//! connected. Inputs that no
//! other component drives (e.g. `valve.command` of the seed-003 drive, which must keep its start
//! value 1) are deliberately *not* connectors: a fixed-step SSP master such as fmpy's
//! `simulate_ssp` sets every input connector on every step, to 0 when nothing drives it.
//!
//! Parameter sets: every set is bound at one level only, the component level, from
//! `resources/<component>/<scenario>.ssv` (names relative to the component): in
//! `SystemStructure.ssd` the nominal (first) set, and in the SSP variant `<scenario>.ssd` beside it
//! each other set. libcosim reads only component-level bindings; OMSimulator applied inline copies
//! after a chosen set when both levels were bound. `resources/<scenario>.ssv` holds the whole set
//! with `<component>.<variable>` names, unbound, for masters that take one set for the whole
//! system (fmpy.ssp's `simulate_ssp(parameter_set=...)`). Calculated parameters of one component that are
//! parameters of another one (the seed-000 holding force `cylinder.initial_force`) are computed
//! with the model's own initialisation for each scenario and written into the set.

use crate::components::tlm_interface::is_tlm_port;
use crate::fmi::model::{ModelInfo, Values};
use crate::fmi::vars::{Causality, Kind, Start, Var};
use crate::fmi::xml::{base_unit_attrs, empty, end, fmt_real, start, W};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};

pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// OMSimulator's annotation namespace (as its own SSP export writes it).
pub const NS_OMS: &str = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// One FMU of a system, under its instance (element) name.
#[derive(Clone, Copy)]
pub struct Component {
    pub name: &'static str,
    pub model: &'static ModelInfo,
}

/// A value of a parameter set.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One scenario of a seed: parameter values on top of the variable tables' start values.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// (component, variable, value); the variable must be a parameter of that component.
    pub values: Vec<(&'static str, &'static str, Value)>,
}

/// Default experiment of the system (`ssd:DefaultExperiment`); the communication step goes into
/// an annotation (SSP 1.0 has no attribute for it).
#[derive(Clone, Copy, Debug)]
pub struct SystemExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    /// Step for a Jacobi-type fixed-step master (fmpy.ssp, libcosim, OMSimulator's `wc` system):
    /// the `oms:FixedStepMaster` annotation.
    pub jacobi_step_size: f64,
}

pub struct SystemSpec {
    pub name: &'static str,
    pub description: &'static str,
    pub components: Vec<Component>,
    pub experiment: SystemExperiment,
    /// Recommended master for the annotation and the documentation.
    pub master_note: &'static str,
    /// The first scenario is the nominal one and is bound in the `.ssd`.
    pub scenarios: Vec<Scenario>,
}

/// A connection `start (output) -> end (input)` matched by name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    pub start_element: &'static str,
    pub start_connector: &'static str,
    pub end_element: &'static str,
    pub end_connector: &'static str,
}

impl SystemSpec {
    /// Every input of a component that is an output of another one (by name). Panics when two
    /// components output the same name an input needs (ambiguous wiring).
    pub fn connections(&self) -> Vec<Connection> {
        let mut out = Vec::new();
        for dst in &self.components {
            // the TLM wave ports need a delay-line master (interface.mode = 1), not a direct
            // name-matched connection: they are left to the user
            for v in dst.model.variables.iter().filter(|v| v.causality == Causality::Input && !is_tlm_port(v.name)) {
                let src: Vec<&Component> = self.components.iter().filter(|c| c.name != dst.name && c.model.var_by_name(v.name).map(|o| o.causality == Causality::Output).unwrap_or(false)).collect();
                assert!(src.len() <= 1, "{}: input {}.{} is an output of several components", self.name, dst.name, v.name);
                if let Some(s) = src.first() {
                    out.push(Connection { start_element: s.name, start_connector: v.name, end_element: dst.name, end_connector: v.name });
                }
            }
        }
        out
    }

    /// Connectors of a component: all outputs except the TLM wave ports, and the inputs that are
    /// connected.
    pub fn connectors(&self, c: &Component) -> Vec<&'static Var> {
        let con = self.connections();
        c.model
            .variables
            .iter()
            .filter(|v| match v.causality {
                // TLM wave outputs are left out too: a tool that wires same-named connectors
                // (OMSimulator) would otherwise connect them to the other FMU's wave inputs
                Causality::Output => !is_tlm_port(v.name),
                Causality::Input => con.iter().any(|k| k.end_element == c.name && k.end_connector == v.name),
                _ => false,
            })
            .collect()
    }

    fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// The complete parameter values of a scenario: its own values, checked against the tables,
    /// plus the calculated parameters of one component that are parameters of another one,
    /// computed by the model's initialisation with this scenario's parameters.
    pub fn scenario_values(&self, s: &Scenario) -> Result<Vec<(String, Value, &'static str)>, String> {
        let mut out: Vec<(String, Value, &'static str)> = Vec::new();
        for (cn, vn, val) in &s.values {
            let c = self.component(cn).ok_or_else(|| format!("{}: scenario {}: no component {}", self.name, s.name, cn))?;
            let var = c.model.var_by_name(vn).ok_or_else(|| format!("{}: scenario {}: {} has no variable {}", self.name, s.name, c.model.model_name, vn))?;
            if var.causality != Causality::Parameter {
                return Err(format!("{}: scenario {}: {}.{} is not a parameter", self.name, s.name, cn, vn));
            }
            match (var.kind, val) {
                (Kind::Real, Value::Real(x)) => {
                    var.check_value(*x).map_err(|e| format!("{}: scenario {}: {}", self.name, s.name, e))?;
                }
                (Kind::Integer, Value::Integer(_)) | (Kind::Boolean, Value::Boolean(_)) => {}
                _ => return Err(format!("{}: scenario {}: {}.{} has the wrong type", self.name, s.name, cn, vn)),
            }
            out.push((format!("{}.{}", cn, vn), val.clone(), var.unit));
        }
        // calculated parameter of a -> parameter of b (same name)
        for a in &self.components {
            let shared: Vec<(&'static Var, &Component, &'static Var)> = a
                .model
                .variables
                .iter()
                .filter(|v| v.causality == Causality::CalculatedParameter)
                .flat_map(|v| self.components.iter().filter(move |b| b.name != a.name).filter_map(move |b| b.model.var_by_name(v.name).filter(|p| p.causality == Causality::Parameter).map(|p| (v, b, p))))
                .collect();
            if shared.is_empty() {
                continue;
            }
            let mut vals = Values::from_table(a.model.variables);
            for (cn, vn, val) in &s.values {
                if *cn != a.name {
                    continue;
                }
                let vr = a.model.var_by_name(vn).unwrap().vr as usize;
                match val {
                    Value::Real(x) => vals.reals[vr] = *x,
                    Value::Integer(x) => vals.ints[vr] = *x,
                    Value::Boolean(x) => vals.bools[vr] = *x,
                }
            }
            let mut m = (a.model.create)(&vals).map_err(|e| format!("{}: scenario {}: {}: {}", self.name, s.name, a.model.model_name, e))?;
            m.initialize(0.0, &mut vals).map_err(|e| format!("{}: scenario {}: {}: {}", self.name, s.name, a.model.model_name, e))?;
            for (cv, b, p) in shared {
                let key = format!("{}.{}", b.name, p.name);
                if out.iter().any(|(k, _, _)| *k == key) {
                    continue; // the scenario sets it explicitly
                }
                out.push((key, Value::Real(vals.real(cv.vr)), p.unit));
            }
        }
        Ok(out)
    }
}

fn el(w: &mut W, name: &str, attrs: &[(&str, String)], is_empty: bool) {
    if is_empty {
        empty(w, name, attrs)
    } else {
        start(w, name, attrs)
    }
}

/// `<container>` with one `ssc:Unit` per name (SSP 1.0: every unit a `ssc:Real` uses).
fn units<'a>(w: &mut W, container: &str, names: impl IntoIterator<Item = &'a str>) {
    let names: Vec<&str> = names.into_iter().collect();
    if names.is_empty() {
        return;
    }
    start(w, container, &[]);
    for name in names {
        start(w, "ssc:Unit", &[("name", name.into())]);
        empty(w, "ssc:BaseUnit", &base_unit_attrs(&crate::models::units::DOMAIN, name));
        end(w, "ssc:Unit");
    }
    end(w, container);
}

fn finish(w: W) -> String {
    let mut s = String::from_utf8(w.into_inner()).unwrap();
    s.push('\n');
    s
}

fn ssv_path(s: &Scenario) -> String {
    format!("resources/{}.ssv", s.name)
}

/// The part of a parameter set that belongs to one component, names relative to it.
fn component_ssv_path(s: &Scenario, component: &str) -> String {
    format!("resources/{}/{}.ssv", component, s.name)
}

/// File name of the `.ssd` that binds a scenario (the first is the archive's default).
pub fn ssd_name(sys: &SystemSpec, s: &Scenario) -> String {
    if sys.scenarios.first().map(|f| f.name == s.name).unwrap_or(false) {
        "SystemStructure.ssd".into()
    } else {
        format!("{}.ssd", s.name)
    }
}

fn fmu_path(m: &ModelInfo) -> String {
    format!("resources/{}.fmu", m.model_name)
}

fn type_element(w: &mut W, v: &Var) {
    match v.kind {
        Kind::Real => {
            let a: Vec<(&str, String)> = if v.unit.is_empty() { vec![] } else { vec![("unit", v.unit.to_string())] };
            el(w, "ssc:Real", &a, true)
        }
        Kind::Integer => el(w, "ssc:Integer", &[], true),
        Kind::Boolean => el(w, "ssc:Boolean", &[], true),
        Kind::String => el(w, "ssc:String", &[], true),
    }
}

fn causality_kind(c: Causality) -> &'static str {
    match c {
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        _ => "unspecified",
    }
}

/// `SystemStructure.ssd` of a system: the nominal (first) parameter set bound.
pub fn system_structure(sys: &SystemSpec) -> String {
    system_structure_variant(sys, sys.scenarios.first())
}

/// The `.ssd` of a system with parameter set `bound` bound at its components: `SystemStructure.ssd`
/// for the nominal set, `<scenario>.ssd` (an SSP variant beside it in the archive root) for the
/// others.
pub fn system_structure_variant(sys: &SystemSpec, bound: Option<&Scenario>) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).unwrap();
    el(
        &mut w,
        "ssd:SystemStructureDescription",
        &[
            ("xmlns:ssc", NS_SSC.into()),
            ("xmlns:ssd", NS_SSD.into()),
            ("xmlns:ssv", NS_SSV.into()),
            ("xmlns:oms", NS_OMS.into()),
            ("version", "1.0".into()),
            ("name", sys.name.into()),
            ("description", sys.description.into()),
            ("author", "crane_fmu".into()),
            ("generationTool", format!("crane_fmu {} (Rust, src/ssp.rs)", env!("CARGO_PKG_VERSION"))),
        ],
        false,
    );
    el(&mut w, "ssd:System", &[("name", sys.name.into()), ("description", sys.description.into())], false);
    el(&mut w, "ssd:Elements", &[], false);
    for c in &sys.components {
        el(&mut w, "ssd:Component", &[("name", c.name.into()), ("description", c.model.description.into()), ("type", "application/x-fmu-sharedlibrary".into()), ("source", fmu_path(c.model))], false);
        el(&mut w, "ssd:Connectors", &[], false);
        for v in sys.connectors(c) {
            el(&mut w, "ssd:Connector", &[("name", v.name.into()), ("kind", causality_kind(v.causality).into()), ("description", v.description.into())], false);
            type_element(&mut w, v);
            end(&mut w, "ssd:Connector");
        }
        end(&mut w, "ssd:Connectors");
        // The variant's parameter set, bound here at the component level only (no system-level
        // binding, no inline copy): libcosim reads only component bindings, OMSimulator and
        // other SSP tools apply the one binding they find, so the chosen set is the one applied.
        if let Some(s) = bound {
            if sys.scenario_values(s).unwrap_or_default().iter().any(|(n, _, _)| n.starts_with(&format!("{}.", c.name))) {
                start(&mut w, "ssd:ParameterBindings", &[]);
                empty(&mut w, "ssd:ParameterBinding", &[("description", format!("parameter set {}: {}", s.name, s.description)), ("source", component_ssv_path(s, c.name))]);
                end(&mut w, "ssd:ParameterBindings");
            }
        }
        end(&mut w, "ssd:Component");
    }
    end(&mut w, "ssd:Elements");
    el(&mut w, "ssd:Connections", &[], false);
    for k in sys.connections() {
        el(
            &mut w,
            "ssd:Connection",
            &[("startElement", k.start_element.into()), ("startConnector", k.start_connector.into()), ("endElement", k.end_element.into()), ("endConnector", k.end_connector.into())],
            true,
        );
    }
    end(&mut w, "ssd:Connections");
    // OMSimulator decides the system type from its own annotation: without it its command-line
    // importer refuses the system ("[NewSystem] internal error"). A fixed-step master (its weakly
    // coupled `wc` system) at the step recommended for a Jacobi-type master.
    el(&mut w, "ssd:Annotations", &[], false);
    el(&mut w, "ssc:Annotation", &[("type", "org.openmodelica".to_string())], false);
    el(&mut w, "oms:SimulationInformation", &[], false);
    el(&mut w, "oms:FixedStepMaster", &[("description", "oms-ma".to_string()), ("stepSize", fmt_real(sys.experiment.jacobi_step_size))], true);
    end(&mut w, "oms:SimulationInformation");
    end(&mut w, "ssc:Annotation");
    end(&mut w, "ssd:Annotations");
    end(&mut w, "ssd:System");

    // Units of every connector (SSP 1.0: units used by ssc:Real must be defined here).
    let used: BTreeSet<&str> = sys.components.iter().flat_map(|c| sys.connectors(c)).filter(|v| !v.unit.is_empty()).map(|v| v.unit).collect();
    let used: BTreeSet<&str> = used.into_iter().chain(sys.scenarios.iter().flat_map(|s| sys.scenario_values(s).unwrap_or_default()).map(|(_, _, u)| u).filter(|u| !u.is_empty())).collect();
    units(&mut w, "ssd:Units", used);
    let e = sys.experiment;
    el(&mut w, "ssd:DefaultExperiment", &[("startTime", fmt_real(e.start_time)), ("stopTime", fmt_real(e.stop_time))], false);
    el(&mut w, "ssd:Annotations", &[], false);
    el(&mut w, "ssc:Annotation", &[("type", "org.crane-fmu.master".to_string())], false);
    el(&mut w, "master", &[("communicationStepSize", fmt_real(e.step_size)), ("recommendation", sys.master_note.into())], true);
    end(&mut w, "ssc:Annotation");
    end(&mut w, "ssd:Annotations");
    end(&mut w, "ssd:DefaultExperiment");
    end(&mut w, "ssd:SystemStructureDescription");
    finish(w)
}

/// `resources/<scenario>.ssv` of a scenario.
pub fn parameter_set(sys: &SystemSpec, s: &Scenario) -> Result<String, String> {
    let values = sys.scenario_values(s)?;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).unwrap();
    el(&mut w, "ssv:ParameterSet", &[("xmlns:ssc", NS_SSC.into()), ("xmlns:ssv", NS_SSV.into()), ("version", "1.0".into()), ("name", s.name.clone()), ("description", s.description.clone()), ("generationTool", format!("crane_fmu {}", env!("CARGO_PKG_VERSION")))], false);
    parameters(&mut w, values.iter().map(|(n, v, u)| (n.as_str(), v, *u)));
    units(&mut w, "ssv:Units", values.iter().map(|(_, _, u)| *u).filter(|u| !u.is_empty()).collect::<BTreeSet<&str>>());
    end(&mut w, "ssv:ParameterSet");
    Ok(finish(w))
}

/// `resources/<component>/<scenario>.ssv`: the values of a scenario that belong to one component,
/// names relative to it (what a component-level binding applies); `None` if there are none.
pub fn component_parameter_set(sys: &SystemSpec, s: &Scenario, component: &str) -> Result<Option<String>, String> {
    let prefix = format!("{}.", component);
    let values: Vec<(String, Value, &str)> = sys.scenario_values(s)?.into_iter().filter_map(|(n, v, u)| n.strip_prefix(prefix.as_str()).map(|n| (n.to_string(), v, u))).collect();
    if values.is_empty() {
        return Ok(None);
    }
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).unwrap();
    el(&mut w, "ssv:ParameterSet", &[("xmlns:ssc", NS_SSC.into()), ("xmlns:ssv", NS_SSV.into()), ("version", "1.0".into()), ("name", s.name.clone()), ("description", format!("{} ({} only)", s.description, component)), ("generationTool", format!("crane_fmu {}", env!("CARGO_PKG_VERSION")))], false);
    parameters(&mut w, values.iter().map(|(n, v, u)| (n.as_str(), v, *u)));
    units(&mut w, "ssv:Units", values.iter().map(|(_, _, u)| *u).filter(|u| !u.is_empty()).collect::<BTreeSet<&str>>());
    end(&mut w, "ssv:ParameterSet");
    Ok(Some(finish(w)))
}

/// `ssv:Parameters` of (name, value, unit); the unit attribute is left out where it is empty.
fn parameters<'a>(w: &mut W, values: impl Iterator<Item = (&'a str, &'a Value, &'a str)>) {
    start(w, "ssv:Parameters", &[]);
    for (name, val, unit) in values {
        start(w, "ssv:Parameter", &[("name", name.into())]);
        match val {
            Value::Real(x) => {
                let mut a = vec![("value", fmt_real(*x))];
                if !unit.is_empty() {
                    a.push(("unit", unit.to_string()));
                }
                empty(w, "ssv:Real", &a)
            }
            Value::Integer(x) => empty(w, "ssv:Integer", &[("value", x.to_string())]),
            Value::Boolean(x) => empty(w, "ssv:Boolean", &[("value", x.to_string())]),
        }
        end(w, "ssv:Parameter");
    }
    end(w, "ssv:Parameters");
}

/// Start value of a real parameter in a model's table.
pub fn real_start(m: &ModelInfo, name: &str) -> f64 {
    match m.var_by_name(name).map(|v| v.start) {
        Some(Start::Real(x)) => x,
        _ => panic!("{} has no real parameter {}", m.model_name, name),
    }
}

/// The seed systems of this crate.
pub fn systems() -> Vec<SystemSpec> {
    use crate::models::{auger_drive, auger_mechanics, crane_drive, crane_mechanics, pile_luffing_drive, pile_luffing_mechanics, slewing_drive, slewing_mechanics};
    let am = &auger_mechanics::INFO;
    let mut s003 = vec![Scenario { name: "nominal".into(), description: "seed 003 Table 1 geometry (the variable tables' start values)".into(), values: vec![] }];
    for r in ["geometry.r1", "geometry.r3", "geometry.r4"] {
        let x0 = real_start(am, r);
        s003[0].values.push(("mechanics", r, Value::Real(x0)));
        for (tag, f) in [("plus10", 1.1), ("minus10", 0.9)] {
            let short = r.trim_start_matches("geometry.");
            s003.push(Scenario {
                name: format!("{}_{}", short, tag),
                description: format!("seed 003 sensitivity study: {} = {} m ({:+.0} % of Table 1)", r, fmt_real(x0 * f), (f - 1.0) * 100.0),
                values: vec![("mechanics", r, Value::Real(x0 * f))],
            });
        }
    }
    let cm = &crane_mechanics::INFO;
    let s000 = vec![
        Scenario {
            name: "nominal".into(),
            description: "seed 000 defaults: boom at its initial angle in static equilibrium, held there by the built-in PI controller (the drive's initial force computed by the mechanics' initialisation)".into(),
            values: vec![("mechanics", "boom.initial_angle", Value::Real(real_start(cm, "boom.initial_angle"))), ("drive", "controller.enabled", Value::Boolean(true))],
        },
        Scenario {
            name: "pendulum_2deg".into(),
            description: "seed 000 pendulum check: payload released at a 2 deg swing angle, the PI controller holds the boom".into(),
            values: vec![("mechanics", "payload.initial_swing_angle", Value::Real(2f64.to_radians())), ("drive", "controller.enabled", Value::Boolean(true))],
        },
        Scenario {
            name: "valve_closed_undamped".into(),
            description: "seed 000 energy check: built-in controller off (valve.command start 0: spool centred), rope and cylinder damping off, payload released at 5 deg".into(),
            values: vec![
                ("mechanics", "payload.initial_swing_angle", Value::Real(5f64.to_radians())),
                ("mechanics", "rope.damping", Value::Real(0.0)),
                ("drive", "cylinder.damping", Value::Real(0.0)),
                ("drive", "controller.enabled", Value::Boolean(false)),
            ],
        },
    ];
    // Seed 002: the three controller settings of the seed (rotary 1 = the table's defaults).
    let sd = &slewing_drive::INFO;
    let rotary = [(5.0, 0.10, 0.4), (10.0, 0.12, 0.4), (25.0, 0.128, 0.4)];
    let defaults = (real_start(sd, "controller.kp"), real_start(sd, "controller.tp"), real_start(sd, "controller.tv"));
    assert_eq!(defaults, rotary[0], "the slewing drive's default gains are the seed's rotary 1");
    let s002 = rotary
        .iter()
        .enumerate()
        .map(|(i, &(kp, tp, tv))| Scenario {
            name: format!("rotary{}", i + 1),
            description: format!("seed 002 rotary {}: PID Kp = {}, Tp = {} s, Tv = {} s (error gain k and everything else: the tables' defaults)", i + 1, fmt_real(kp), fmt_real(tp), fmt_real(tv)),
            values: vec![("drive", "controller.kp", Value::Real(kp)), ("drive", "controller.tp", Value::Real(tp)), ("drive", "controller.tv", Value::Real(tv))],
        })
        .collect();
    // Seed 001: the three retraction strategies; the table's default strategy first (bound).
    let pd = &pile_luffing_drive::INFO;
    let default_strategy = match pd.var_by_name("strategy").map(|v| v.start) {
        Some(Start::Integer(k)) => k,
        _ => panic!("PileLuffingDrive has no integer parameter strategy"),
    };
    let order: Vec<i32> = std::iter::once(default_strategy).chain((1..=3).filter(|&k| k != default_strategy)).collect();
    let s001 = order
        .iter()
        .map(|&k| Scenario {
            name: format!("strategy{}", k),
            description: format!(
                "seed 001 retraction strategy {}: {} (the drive's initial holding forces computed by the mechanics' initialisation)",
                k,
                match k {
                    1 => "rear pair fully first, then the front pair",
                    2 => "front pair fully first, then the rear pair",
                    _ => "both pairs at once",
                }
            ),
            values: vec![("drive", "strategy", Value::Integer(k))],
        })
        .collect();
    vec![
        SystemSpec {
            name: "AugerLuffingSystem",
            description: "Seed 003 auger driller luffing: rigid boom mechanics FMU + hydraulic drive FMU coupled by cylinder force, piston motion and boom angle",
            components: vec![Component { name: "mechanics", model: am }, Component { name: "drive", model: &auger_drive::INFO }],
            experiment: SystemExperiment { start_time: 0.0, stop_time: 300.0, step_size: 1e-3, jacobi_step_size: 1e-3 },
            master_note: "Gauss-Seidel with the mechanics first: stable to 20 ms; Jacobi: stable only up to about 2 ms (use 1 ms)",
            scenarios: s003,
        },
        SystemSpec {
            name: "CraneLuffingSystem",
            description: "Seed 000 crane luffing: flexible boom with payload on an elastic rope (mechanics FMU) + servo-valve drive with PI angle control (drive FMU)",
            components: vec![Component { name: "mechanics", model: cm }, Component { name: "drive", model: &crane_drive::INFO }],
            experiment: SystemExperiment { start_time: 0.0, stop_time: 20.0, step_size: 5e-4, jacobi_step_size: 5e-4 },
            master_note: "Gauss-Seidel with the mechanics first at 1 ms; Jacobi within 1 % up to 2 ms, diverges at 10 ms (docs/tools.md); the mechanics' calculated cylinder.initial_force is copied to the drive in these parameter sets",
            scenarios: s000,
        },
        SystemSpec {
            name: "SlewingCraneSystem",
            description: "Seed 002 mobile crane slewing: superstructure with flexible boom and pendulum load (mechanics FMU) + hydrostatic slewing drive with PID speed control (drive FMU), coupled by motor torque and motor speed",
            components: vec![Component { name: "mechanics", model: &slewing_mechanics::INFO }, Component { name: "drive", model: sd }],
            experiment: SystemExperiment { start_time: 0.0, stop_time: 40.0, step_size: 2e-3, jacobi_step_size: 2e-3 },
            master_note: "Gauss-Seidel with the mechanics first at 2 ms (docs/seed002.md); Jacobi (e.g. fmpy.ssp, libcosim) adds a step of delay to the stiff speed loop: rotary 1 within 0.5 % of Gauss-Seidel at 2 ms, but rotary 3 (Kp = 25) rings in the motor torque even at 0.5 ms; the desired slewing speed controller.setpoint is not a connector: it keeps its start value 0.5 rpm unless the tool drives it (the seed drops it to 0 at 10 s)",
            scenarios: s002,
        },
        SystemSpec {
            name: "PileLuffingSystem",
            description: "Seed 001 pile driver luffing: 2-DOF mast and luffing-frame mechanism (mechanics FMU) + load-sensing drive of the front and rear cylinder pairs (drive FMU), coupled by the planar pair forces and piston motion",
            components: vec![Component { name: "mechanics", model: &pile_luffing_mechanics::INFO }, Component { name: "drive", model: pd }],
            experiment: SystemExperiment { start_time: 0.0, stop_time: 140.0, step_size: 5e-3, jacobi_step_size: 5e-4 },
            master_note: "Gauss-Seidel with the mechanics first at 5 ms, stable up to 8 ms; 10 ms is unstable (a 29 Hz frame-on-oil mode, docs/seed001.md); Jacobi (e.g. fmpy.ssp, libcosim) needs 0.5 ms for a whole luffing: at 1 ms it diverges after about 87 s; the mechanics' calculated holding forces are copied to the drive in these parameter sets",
            scenarios: s001,
        },
    ]
}

/// Write `<out_dir>/<System>.ssp` with the FMUs taken from `fmu_dir/<modelName>.fmu`.
pub fn write_ssp(sys: &SystemSpec, fmu_dir: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    let io = |e: std::io::Error| e.to_string();
    std::fs::create_dir_all(out_dir).map_err(io)?;
    let path = out_dir.join(format!("{}.ssp", sys.name));
    let file = std::fs::File::create(&path).map_err(io)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("SystemStructure.ssd", opts).map_err(|e| e.to_string())?;
    zip.write_all(system_structure(sys).as_bytes()).map_err(io)?;
    for s in sys.scenarios.iter().skip(1) {
        zip.start_file(ssd_name(sys, s), opts).map_err(|e| e.to_string())?;
        zip.write_all(system_structure_variant(sys, Some(s)).as_bytes()).map_err(io)?;
    }
    for s in &sys.scenarios {
        zip.start_file(ssv_path(s), opts).map_err(|e| e.to_string())?;
        zip.write_all(parameter_set(sys, s)?.as_bytes()).map_err(io)?;
        for c in &sys.components {
            if let Some(x) = component_parameter_set(sys, s, c.name)? {
                zip.start_file(component_ssv_path(s, c.name), opts).map_err(|e| e.to_string())?;
                zip.write_all(x.as_bytes()).map_err(io)?;
            }
        }
    }
    let mut done = BTreeSet::new();
    for c in &sys.components {
        if !done.insert(c.model.model_name) {
            continue;
        }
        let src = fmu_dir.join(format!("{}.fmu", c.model.model_name));
        let bytes = std::fs::read(&src).map_err(|e| format!("{}: {} (run `cargo run --release --bin package` first)", src.display(), e))?;
        // FMUs are zip archives already: store them without recompressing
        zip.start_file(fmu_path(c.model), zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored)).map_err(|e| e.to_string())?;
        zip.write_all(&bytes).map_err(io)?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(path)
}
