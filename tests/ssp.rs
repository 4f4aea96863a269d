//! The generated SSP files are well formed: the `.ssd` parses back with quick-xml, every
//! connection joins an output connector to an input connector of the same name with equal
//! units, every connector is a variable of its FMU with the same causality and unit, every unit
//! is defined, and every `.ssv` parameter is a parameter of its component; every parameter set is
//! bound at the component level only (one level), and OMSimulator's system annotation is there.

use crane_fmu::fmi::vars::Causality;
use crane_fmu::ssp::{component_parameter_set, parameter_set, ssd_name, system_structure, system_structure_variant, systems, SystemSpec};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::collections::{BTreeMap, BTreeSet};

#[derive(Debug, Default)]
struct Parsed {
    root: Vec<(String, String)>,
    /// (component, connector) -> (kind, unit or "")
    connectors: BTreeMap<(String, String), (String, String)>,
    /// component -> source
    components: BTreeMap<String, String>,
    connections: Vec<(String, String, String, String)>,
    units: BTreeSet<String>,
    default_experiment: Option<(f64, f64)>,
    /// system-level bindings (sources)
    bindings: Vec<String>,
    /// (component, source) of the component-level bindings
    component_bindings: Vec<(String, String)>,
    /// inline ssv:Parameter elements anywhere in the .ssd
    inline_values: Vec<(String, String)>,
    /// stepSize of OMSimulator's oms:FixedStepMaster annotation of the system
    oms_step: Option<f64>,
}

fn attrs(e: &quick_xml::events::BytesStart) -> BTreeMap<String, String> {
    e.attributes().map(|a| a.expect("well-formed attribute")).map(|a| (String::from_utf8(a.key.as_ref().to_vec()).unwrap(), a.unescape_value().unwrap().into_owned())).collect()
}

fn parse_ssd(xml: &str) -> Parsed {
    let mut r = Reader::from_str(xml);
    r.config_mut().trim_text(true);
    let mut p = Parsed::default();
    let mut stack: Vec<String> = Vec::new();
    let mut component = String::new();
    let mut connector: Option<(String, String)> = None;
    loop {
        let ev = r.read_event().expect("the .ssd is well-formed XML");
        let (e, is_empty) = match &ev {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                assert_eq!(stack.pop().as_deref(), Some(name.as_str()), "unbalanced element");
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let e = e.unwrap();
        let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
        let a = attrs(&e);
        match name.as_str() {
            "ssd:SystemStructureDescription" => {
                assert!(stack.is_empty());
                p.root = a.clone().into_iter().collect();
            }
            "ssd:Component" => {
                component = a["name"].clone();
                p.components.insert(component.clone(), a["source"].clone());
            }
            "ssd:Connector" => {
                assert_eq!(stack.last().map(|s| s.as_str()), Some("ssd:Connectors"));
                let key = (component.clone(), a["name"].clone());
                assert!(!p.connectors.contains_key(&key), "duplicate connector {:?}", key);
                p.connectors.insert(key.clone(), (a["kind"].clone(), String::new()));
                connector = Some(key);
            }
            "ssc:Real" | "ssc:Boolean" | "ssc:Integer" | "ssc:String" if stack.last().map(|s| s.as_str()) == Some("ssd:Connector") => {
                let key = connector.clone().unwrap();
                let u = a.get("unit").cloned().unwrap_or_default();
                p.connectors.get_mut(&key).unwrap().1 = format!("{}|{}", &name[4..], u);
            }
            "ssd:Connection" => p.connections.push((a["startElement"].clone(), a["startConnector"].clone(), a["endElement"].clone(), a["endConnector"].clone())),
            "ssc:Unit" => {
                assert_eq!(stack.last().map(|s| s.as_str()), Some("ssd:Units"));
                p.units.insert(a["name"].clone());
            }
            "ssd:DefaultExperiment" => p.default_experiment = Some((a["startTime"].parse().unwrap(), a["stopTime"].parse().unwrap())),
            "ssd:ParameterBinding" if stack.last().map(|s| s.as_str()) == Some("ssd:ParameterBindings") && stack.iter().any(|s| s == "ssd:Component") => {
                p.component_bindings.push((component.clone(), a.get("source").cloned().unwrap_or_default()));
            }
            "ssd:ParameterBinding" => p.bindings.push(a.get("source").cloned().unwrap_or_default()),
            "ssv:Parameter" => p.inline_values.push((component.clone(), a["name"].clone())),
            "oms:FixedStepMaster" => {
                let path: Vec<&str> = stack.iter().map(|s| s.as_str()).collect();
                assert_eq!(path, ["ssd:SystemStructureDescription", "ssd:System", "ssd:Annotations", "ssc:Annotation", "oms:SimulationInformation"], "where OMSimulator looks for it");
                p.oms_step = Some(a["stepSize"].parse().unwrap());
            }
            "ssc:Annotation" if a.get("type").map(|t| t.as_str()) == Some("org.openmodelica") => {
                assert_eq!(stack.last().map(|s| s.as_str()), Some("ssd:Annotations"));
            }
            _ => {}
        }
        if !is_empty {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed elements {:?}", stack);
    p
}

fn ssv_names(ssv: &str) -> Vec<String> {
    let mut r = Reader::from_str(ssv);
    let mut names = Vec::new();
    loop {
        match r.read_event().expect("the .ssv is well-formed XML") {
            Event::Start(e) | Event::Empty(e) if e.name().as_ref() == b"ssv:Parameter" => names.push(attrs(&e)["name"].clone()),
            Event::Eof => break,
            _ => {}
        }
    }
    names
}

fn check_system(sys: &SystemSpec) {
    let xml = system_structure(sys);
    let p = parse_ssd(&xml);
    let root: BTreeMap<_, _> = p.root.iter().cloned().collect();
    assert_eq!(root["version"], "1.0");
    assert_eq!(root["name"], sys.name);
    assert_eq!(root["xmlns:ssd"], "http://ssp-standard.org/SSP1/SystemStructureDescription");
    assert_eq!(p.components.len(), sys.components.len());
    for c in &sys.components {
        assert_eq!(p.components[c.name], format!("resources/{}.fmu", c.model.model_name));
    }
    // connectors are variables of their FMU, with the same causality, type and unit
    for ((comp, name), (kind, ty)) in &p.connectors {
        let c = sys.components.iter().find(|c| c.name == comp).unwrap();
        let v = c.model.var_by_name(name).unwrap_or_else(|| panic!("{}.{} is not a variable of {}", comp, name, c.model.model_name));
        let want = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            _ => panic!("{}.{}: only inputs and outputs are connectors", comp, name),
        };
        assert_eq!(kind, want, "{}.{}", comp, name);
        let (t, u) = ty.split_once('|').unwrap_or_else(|| panic!("{}.{} has no type", comp, name));
        assert_eq!(t, format!("{:?}", v.kind), "{}.{}", comp, name);
        assert_eq!(u, v.unit, "{}.{}", comp, name);
        if !u.is_empty() {
            assert!(p.units.contains(u), "unit {} of {}.{} is not defined in ssd:Units", u, comp, name);
        }
    }
    // every output is a connector; every input is one exactly when it is connected
    for c in &sys.components {
        for v in c.model.variables {
            let is_con = p.connectors.contains_key(&(c.name.to_string(), v.name.to_string()));
            match v.causality {
                Causality::Output => assert_eq!(is_con, !v.name.starts_with("tlm."), "output {}.{}: every output but the TLM waves", c.name, v.name),
                Causality::Input => assert_eq!(is_con, p.connections.iter().any(|k| k.2 == c.name && k.3 == v.name), "input {}.{}", c.name, v.name),
                _ => assert!(!is_con),
            }
        }
    }
    // connections: output -> input of the same name, equal units, each input driven once
    assert!(!p.connections.is_empty());
    let mut driven = BTreeSet::new();
    for (se, sc, ee, ec) in &p.connections {
        let s = p.connectors.get(&(se.clone(), sc.clone())).unwrap_or_else(|| panic!("start {}.{} is not a connector", se, sc));
        let e = p.connectors.get(&(ee.clone(), ec.clone())).unwrap_or_else(|| panic!("end {}.{} is not a connector", ee, ec));
        assert_eq!(s.0, "output", "{}.{}", se, sc);
        assert_eq!(e.0, "input", "{}.{}", ee, ec);
        assert_eq!(s.1, e.1, "units of {}.{} -> {}.{}", se, sc, ee, ec);
        assert_eq!(sc, ec, "connections are matched by name");
        assert_ne!(se, ee);
        assert!(driven.insert((ee.clone(), ec.clone())), "{}.{} is driven twice", ee, ec);
    }
    let needed: &[&str] = match sys.name {
        "SlewingCraneSystem" => &["motor.torque", "motor.speed"],
        "PileLuffingSystem" => &["front.force", "front.velocity", "front.position", "rear.force", "rear.velocity", "rear.position"],
        _ => &["cylinder.force", "cylinder.velocity", "cylinder.position", "boom.angle"],
    };
    for &needed in needed {
        assert!(p.connections.iter().any(|k| k.1 == needed), "{}: no connection of {}", sys.name, needed);
    }
    let (t0, t1) = p.default_experiment.expect("DefaultExperiment");
    assert_eq!((t0, t1), (sys.experiment.start_time, sys.experiment.stop_time));
    // OMSimulator's system annotation: a fixed-step master at the Jacobi step
    assert_eq!(root["xmlns:oms"], crane_fmu::ssp::NS_OMS);
    assert_eq!(p.oms_step, Some(sys.experiment.jacobi_step_size));
    // each set bound at one level only: the component level, from its component file
    assert!(p.bindings.is_empty(), "{}: system-level binding {:?}", sys.name, p.bindings);
    assert!(p.inline_values.is_empty(), "{}: inline values {:?}", sys.name, p.inline_values);
    for (k, s) in sys.scenarios.iter().enumerate() {
        let xml = if k == 0 { system_structure(sys) } else { system_structure_variant(sys, Some(s)) };
        let v = parse_ssd(&xml);
        assert!(v.bindings.is_empty() && v.inline_values.is_empty());
        let mut want: Vec<(String, String)> = Vec::new();
        for c in &sys.components {
            let mine: Vec<String> = sys.scenario_values(s).unwrap().into_iter().filter_map(|(n, _, _)| n.strip_prefix(&format!("{}.", c.name)).map(|x| x.to_string())).collect();
            let ssv = component_parameter_set(sys, s, c.name).unwrap();
            assert_eq!(ssv.is_some(), !mine.is_empty());
            if let Some(ssv) = ssv {
                want.push((c.name.to_string(), format!("resources/{}/{}.ssv", c.name, s.name)));
                // names relative to the component, the same values as the whole-system set
                let names = ssv_names(&ssv);
                assert_eq!(names, mine, "{} {}", s.name, c.name);
            }
        }
        assert_eq!(v.component_bindings, want, "{} {}", sys.name, s.name);
        assert_eq!(ssd_name(sys, s), if k == 0 { "SystemStructure.ssd".to_string() } else { format!("{}.ssd", s.name) });
    }

    // parameter sets: parse back, every parameter is a parameter of its component
    for s in &sys.scenarios {
        let names = ssv_names(&parameter_set(sys, s).unwrap());
        assert!(!names.is_empty(), "{}: empty parameter set", s.name);
        for n in &names {
            let (comp, var) = n.split_once('.').unwrap();
            let c = sys.components.iter().find(|c| c.name == comp).unwrap_or_else(|| panic!("{}: no component {}", s.name, comp));
            let v = c.model.var_by_name(var).unwrap_or_else(|| panic!("{}: {} is not a variable", s.name, n));
            assert_eq!(v.causality, Causality::Parameter, "{}: {}", s.name, n);
        }
    }
}

#[test]
fn ssd_of_every_system_is_well_formed_and_consistent_with_the_tables() {
    let all = systems();
    assert_eq!(all.iter().map(|s| s.name).collect::<Vec<_>>(), ["AugerLuffingSystem", "CraneLuffingSystem", "SlewingCraneSystem", "PileLuffingSystem"]);
    for sys in &all {
        check_system(sys);
    }
}

#[test]
fn seed003_has_the_nominal_and_the_plus_minus_10_percent_geometry_sets() {
    let sys = &systems()[0];
    let names: Vec<&str> = sys.scenarios.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["nominal", "r1_plus10", "r1_minus10", "r3_plus10", "r3_minus10", "r4_plus10", "r4_minus10"]);
    let r4m = sys.scenario_values(&sys.scenarios[6]).unwrap();
    assert_eq!(r4m.len(), 1);
    assert_eq!(r4m[0].0, "mechanics.geometry.r4");
    match r4m[0].1 {
        crane_fmu::ssp::Value::Real(x) => assert!((x - 0.9 * 1.4).abs() < 1e-12),
        _ => panic!(),
    }
}

#[test]
fn seed000_sets_carry_the_holding_force_computed_by_the_mechanics() {
    let sys = &systems()[1];
    for s in &sys.scenarios {
        let v = sys.scenario_values(s).unwrap();
        let f0 = v.iter().find(|(k, _, _)| k == "drive.cylinder.initial_force").unwrap_or_else(|| panic!("{}: no initial force", s.name));
        match f0.1 {
            // 1.116 MN at 10 deg with the default geometry (docs/seed000.md), a little less with a swing
            crane_fmu::ssp::Value::Real(x) => assert!(x > 1.0e6 && x < 1.2e6, "{}: {}", s.name, x),
            _ => panic!(),
        }
    }
}

#[test]
fn a_scenario_with_a_non_parameter_is_refused() {
    let sys = &systems()[0];
    let bad = crane_fmu::ssp::Scenario { name: "bad".into(), description: String::new(), values: vec![("mechanics", "boom.angle", crane_fmu::ssp::Value::Real(0.1))] };
    assert!(sys.scenario_values(&bad).unwrap_err().contains("not a parameter"));
    let out_of_range = crane_fmu::ssp::Scenario { name: "bad".into(), description: String::new(), values: vec![("mechanics", "geometry.r4", crane_fmu::ssp::Value::Real(-1.0))] };
    assert!(sys.scenario_values(&out_of_range).is_err());
}

#[test]
fn seed002_has_the_three_rotary_controller_settings() {
    let sys = systems().into_iter().find(|s| s.name == "SlewingCraneSystem").unwrap();
    let names: Vec<&str> = sys.scenarios.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["rotary1", "rotary2", "rotary3"]);
    let gains: Vec<Vec<f64>> = sys
        .scenarios
        .iter()
        .map(|s| {
            let v = sys.scenario_values(s).unwrap();
            ["drive.controller.kp", "drive.controller.tp", "drive.controller.tv"]
                .iter()
                .map(|k| match v.iter().find(|(n, _, _)| n == k).unwrap().1 {
                    crane_fmu::ssp::Value::Real(x) => x,
                    _ => panic!(),
                })
                .collect()
        })
        .collect();
    assert_eq!(gains, vec![vec![5.0, 0.10, 0.4], vec![10.0, 0.12, 0.4], vec![25.0, 0.128, 0.4]]);
    // the seed's slewing pair exchanges only torque and speed
    assert_eq!(sys.connections().len(), 2);
}

#[test]
fn seed001_sets_select_the_strategy_and_carry_the_holding_forces() {
    let sys = systems().into_iter().find(|s| s.name == "PileLuffingSystem").unwrap();
    let mut names: Vec<&str> = sys.scenarios.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names[0], "strategy2", "the table's default strategy is bound");
    names.sort();
    assert_eq!(names, ["strategy1", "strategy2", "strategy3"]);
    for s in &sys.scenarios {
        let v = sys.scenario_values(s).unwrap();
        let get = |k: &str| v.iter().find(|(n, _, _)| n == k).unwrap_or_else(|| panic!("{}: no {}", s.name, k)).1.clone();
        assert_eq!(get("drive.strategy"), crane_fmu::ssp::Value::Integer(s.name[8..].parse().unwrap()));
        // both pairs hold the mast in tension at the start; the set carries the mechanics' own
        // holding force, which the drive's table default records rounded to 1 N
        let drive = crane_fmu::models::ALL.iter().find(|m| m.model_name == "PileLuffingDrive").unwrap();
        for k in ["front.holding_force", "rear.holding_force"] {
            let table = match drive.var_by_name(k).unwrap().start {
                crane_fmu::fmi::vars::Start::Real(x) => x,
                _ => panic!("{} has no real start", k),
            };
            match get(&format!("drive.{}", k)) {
                crane_fmu::ssp::Value::Real(x) => assert!(x < -1.0e5 && (x - table).abs() < 1.0, "{}: {} = {} (table {})", s.name, k, x, table),
                _ => panic!(),
            }
        }
    }
}
