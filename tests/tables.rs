//! Every variable table is well formed, and the committed modelDescription files are current.

use crane_fmu::fmi::declare::table_fault;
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
