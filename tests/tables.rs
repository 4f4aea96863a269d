//! Every variable table is well formed, and the committed modelDescription files are current.

use crane_fmu::fmi::declare::{flatten, table_fault};
use crane_fmu::fmi::vars::{Start, Var};
use crane_fmu::fmi::xml::model_description;
use crane_fmu::models::ALL;

#[test]
fn tables_are_well_formed() {
    for m in ALL {
        // the structure is checked at compile time for tables made by `variables!`; this also
        // holds a table written by hand
        assert_eq!(table_fault(m.variables), None, "{}", m.model_name);
        m.check_table().unwrap();
    }
}

#[test]
fn committed_model_descriptions_are_not_stale() {
    for m in ALL {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription").join(format!("{}.xml", m.model_name));
        let committed = std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("{} missing: run `cargo run --release --bin package -- --update-xml`", path.display()));
        assert!(committed == model_description(m), "{} is stale: run `cargo run --release --bin package -- --update-xml`", path.display());
    }
}

#[test]
fn guids_are_distinct_and_stable() {
    let g: Vec<String> = ALL.iter().map(|m| m.guid()).collect();
    for i in 0..g.len() {
        for j in 0..i {
            assert_ne!(g[i], g[j]);
        }
        assert_eq!(g[i], ALL[i].guid());
    }
}

fn well_formed() -> [Var; 4] {
    [Var::time(0), Var::input(1, "u", 0.0, "m", "u"), Var::param(2, "k", 1.0, "", "k").range(0.0, 2.0), Var::output(3, "y", "m", "y").depends(&[1])]
}

#[test]
fn the_compile_time_table_check_finds_each_structural_fault_at_its_variable() {
    assert_eq!(table_fault(&well_formed()), None);
    let faults: [(fn(&mut [Var; 4]), usize, &str); 9] = [
        (|t| t[2].vr = 5, 2, "value reference differs from its position in the table"),
        (|t| t[3].name = "u", 3, "duplicate variable name"),
        (|t| t[1].start = Start::None, 1, "start value presence is wrong for its causality"),
        (|t| t[3].start = Start::Real(0.0), 3, "start value presence is wrong for its causality"),
        (|t| t[2].start = Start::Boolean(true), 2, "start value has the wrong type"),
        (|t| t[2] = t[2].range(2.0, 1.0), 2, "min > max"),
        (|t| t[3].depends_on = &[2], 3, "dependency must be of an output on an input"),
        (|t| t[3].depends_on = &[9], 3, "dependency must be of an output on an input"),
        (|t| t[1].depends_on = &[1], 1, "dependency must be of an output on an input"),
    ];
    for (spoil, at, what) in faults {
        let mut t = well_formed();
        spoil(&mut t);
        assert_eq!(table_fault(&t), Some((at, what)));
    }
}

#[test]
fn variables_blocks_are_spliced_in_order() {
    let t: [Var; 4] = flatten(&[&[Var::time(0)], &[Var::input(1, "u", 0.0, "m", "u"), Var::param(2, "k", 1.0, "", "k")], &[Var::output(3, "y", "m", "y")]]);
    assert_eq!(t.iter().map(|v| v.name).collect::<Vec<_>>(), ["time", "u", "k", "y"]);
    assert_eq!(table_fault(&t), None);
}
