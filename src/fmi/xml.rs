//! `modelDescription.xml` generated from a model's variable table with quick-xml.

use super::instance::LOG_CATEGORIES;
use super::model::ModelInfo;
use super::units::Domain;
use super::vars::{Causality, Kind, Start, Var, Variability};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use std::collections::BTreeSet;

/// Numbers as the XML schema wants them (`INF`, shortest round-trip representation).
pub fn fmt_real(x: f64) -> String {
    if x == f64::INFINITY {
        "INF".into()
    } else if x == f64::NEG_INFINITY {
        "-INF".into()
    } else if x.is_nan() {
        "NaN".into()
    } else {
        let s = format!("{:?}", x);
        s
    }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// Does the variable belong to `ModelStructure/InitialUnknowns` (FMI 2.0, section 2.2.8)?
fn is_initial_unknown(v: &Var) -> bool {
    matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
}

/// 1-based index of a value reference in `ModelVariables` (= vr + 1).
fn index(vr: u32) -> String {
    (vr + 1).to_string()
}

/// The XML writer of the generated files (`modelDescription.xml`, and the SSP files of
/// `crate::ssp`, which use the helpers below).
pub(crate) type W = Writer<Vec<u8>>;

/// `<name attrs/>`
pub(crate) fn empty(w: &mut W, name: &str, attrs: &[(&str, String)]) {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Empty(e)).unwrap();
}

/// `<name attrs>`
pub(crate) fn start(w: &mut W, name: &str, attrs: &[(&str, String)]) {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Start(e)).unwrap();
}

/// `</name>`
pub(crate) fn end(w: &mut W, name: &str) {
    w.write_event(Event::End(BytesEnd::new(name))).unwrap();
}

/// The SI exponents of a unit as `BaseUnit` attributes (FMI 2.0 and SSP 1.0 use the same names).
pub(crate) fn base_unit_attrs(domain: &Domain, name: &str) -> Vec<(&'static str, String)> {
    let u = domain.unit(name).expect("unit checked by the table");
    let labels = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    labels.iter().zip(u.exponents).filter(|(_, e)| *e != 0).map(|(l, e)| (*l, e.to_string())).collect()
}

/// The complete `modelDescription.xml` of a model.
pub fn model_description(m: &ModelInfo) -> String {
    m.check_table().expect("variable table is well formed");
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).unwrap();
    start(
        &mut w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", m.model_name.into()),
            ("guid", m.guid()),
            ("description", m.description.into()),
            ("author", env!("CARGO_PKG_NAME").into()),
            ("version", env!("CARGO_PKG_VERSION").into()),
            ("generationTool", format!("{} {} (Rust)", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION"))),
            ("variableNamingConvention", "structured".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    );
    let t = "true".to_string();
    let f = "false".to_string();
    empty(
        &mut w,
        "CoSimulation",
        &[
            ("modelIdentifier", m.identifier.into()),
            ("needsExecutionTool", f.clone()),
            ("canHandleVariableCommunicationStepSize", t.clone()),
            ("canInterpolateInputs", m.capabilities.can_interpolate_inputs.to_string()),
            ("maxOutputDerivativeOrder", m.capabilities.max_output_derivative_order.to_string()),
            ("canRunAsynchronuously", f.clone()),
            ("canBeInstantiatedOnlyOncePerProcess", f.clone()),
            ("canNotUseMemoryManagementFunctions", t.clone()),
            ("canGetAndSetFMUstate", t.clone()),
            ("canSerializeFMUstate", t.clone()),
            ("providesDirectionalDerivative", m.capabilities.provides_directional_derivative.to_string()),
        ],
    );

    // Units used by this model (and the display units defined for them).
    let used: BTreeSet<&str> = m.variables.iter().filter(|v| !v.unit.is_empty()).map(|v| v.unit).collect();
    let used_display: BTreeSet<&str> = m.variables.iter().filter(|v| !v.display_unit.is_empty()).map(|v| v.display_unit).collect();
    start(&mut w, "UnitDefinitions", &[]);
    for name in &used {
        start(&mut w, "Unit", &[("name", (*name).into())]);
        empty(&mut w, "BaseUnit", &base_unit_attrs(m.domain, name));
        for d in m.domain.display_units.iter().filter(|d| d.unit == *name && used_display.contains(d.name)) {
            empty(&mut w, "DisplayUnit", &[("name", d.name.into()), ("factor", fmt_real(d.factor))]);
        }
        end(&mut w, "Unit");
    }
    end(&mut w, "UnitDefinitions");

    start(&mut w, "LogCategories", &[]);
    for (name, desc) in LOG_CATEGORIES {
        // the model says what its discrete events are
        let desc = if *name == "logEvents" { m.domain.events } else { desc };
        empty(&mut w, "Category", &[("name", (*name).into()), ("description", (*desc).into())]);
    }
    end(&mut w, "LogCategories");

    empty(
        &mut w,
        "DefaultExperiment",
        &[
            ("startTime", fmt_real(m.experiment.start_time)),
            ("stopTime", fmt_real(m.experiment.stop_time)),
            ("tolerance", fmt_real(m.experiment.tolerance)),
            ("stepSize", fmt_real(m.experiment.step_size)),
        ],
    );

    start(&mut w, "ModelVariables", &[]);
    for v in m.variables {
        w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(" index {} ", v.vr + 1)))).unwrap();
        let mut attrs: Vec<(&str, String)> = vec![("name", v.name.into()), ("valueReference", v.vr.to_string()), ("description", v.description.into())];
        attrs.push(("causality", causality(v.causality).into()));
        attrs.push(("variability", variability(v.variability).into()));
        if v.causality == Causality::CalculatedParameter {
            attrs.push(("initial", "calculated".into()));
        }
        start(&mut w, "ScalarVariable", &attrs);
        let mut ta: Vec<(&str, String)> = Vec::new();
        let tag = match v.kind {
            Kind::Real => {
                if !v.unit.is_empty() {
                    ta.push(("unit", v.unit.into()));
                }
                if !v.display_unit.is_empty() {
                    debug_assert!(m.domain.display_unit(v.display_unit).is_some());
                    ta.push(("displayUnit", v.display_unit.into()));
                }
                if let Some(lo) = v.min {
                    ta.push(("min", fmt_real(lo)));
                }
                if let Some(hi) = v.max {
                    ta.push(("max", fmt_real(hi)));
                }
                "Real"
            }
            Kind::Integer => {
                if let Some(lo) = v.min {
                    ta.push(("min", format!("{}", lo as i64)));
                }
                if let Some(hi) = v.max {
                    ta.push(("max", format!("{}", hi as i64)));
                }
                "Integer"
            }
            Kind::Boolean => "Boolean",
            Kind::String => "String",
        };
        match v.start {
            Start::Real(x) => ta.push(("start", fmt_real(x))),
            Start::Integer(x) => ta.push(("start", x.to_string())),
            Start::Boolean(x) => ta.push(("start", x.to_string())),
            Start::String(s) => ta.push(("start", s.into())),
            Start::None => {}
        }
        empty(&mut w, tag, &ta);
        end(&mut w, "ScalarVariable");
    }
    end(&mut w, "ModelVariables");

    start(&mut w, "ModelStructure", &[]);
    let outputs: Vec<&Var> = m.variables.iter().filter(|v| v.causality == Causality::Output).collect();
    if !outputs.is_empty() {
        start(&mut w, "Outputs", &[]);
        for v in &outputs {
            let deps: Vec<String> = v.depends_on.iter().map(|d| index(*d)).collect();
            empty(&mut w, "Unknown", &[("index", index(v.vr)), ("dependencies", deps.join(" "))]);
        }
        end(&mut w, "Outputs");
    }
    let initial: Vec<&Var> = m.variables.iter().filter(|v| is_initial_unknown(v)).collect();
    if !initial.is_empty() {
        start(&mut w, "InitialUnknowns", &[]);
        for v in initial {
            // No dependencies attribute: the initial value may depend on every parameter and input.
            empty(&mut w, "Unknown", &[("index", index(v.vr))]);
        }
        end(&mut w, "InitialUnknowns");
    }
    end(&mut w, "ModelStructure");
    end(&mut w, "fmiModelDescription");
    let mut s = String::from_utf8(w.into_inner()).unwrap();
    s.push('\n');
    s
}
