//! Reader of the machine-readable "calibrated versus predicted" tables in `docs/seed00*.md`.
//!
//! A row is `| `id` | figure | kind | model | paper | basis |`; `kind` is `calibration` (a
//! figure a parameter was fitted to: agreement is by construction) or `prediction` (nothing was
//! tuned to it: judge the model by these). The tests recompute every prediction row.

#![allow(dead_code)]

/// One row: id, kind, the model's value as printed and its printed resolution (half a unit
/// of the last digit).
#[derive(Clone, Debug)]
pub struct Row {
    pub id: String,
    pub kind: String,
    pub model: f64,
    pub resolution: f64,
}

/// All rows of the tables in `docs/<file>` whose first cell is a backticked id.
pub fn rows(file: &str) -> Vec<Row> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs").join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out = Vec::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.trim().trim_matches('|').split('|').map(str::trim).collect();
        if cells.len() < 6 || !cells[0].starts_with('`') {
            continue;
        }
        let kind = cells[2].to_string();
        if kind != "calibration" && kind != "prediction" {
            continue;
        }
        let num = cells[3].trim_start_matches(['≈', '~']).replace('−', "-");
        let num: String = num.chars().take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == '+').collect();
        let model: f64 = num.parse().unwrap_or_else(|_| panic!("{file}: model value `{}` of {} is not a number", cells[3], cells[0]));
        let decimals = num.split('.').nth(1).map_or(0, str::len) as i32;
        out.push(Row { id: cells[0].trim_matches('`').to_string(), kind, model, resolution: 0.5 * 10f64.powi(-decimals) });
    }
    assert!(!out.is_empty(), "{file}: no calibrated-versus-predicted rows");
    out
}

/// Prediction rows only.
pub fn predictions(file: &str) -> Vec<Row> {
    rows(file).into_iter().filter(|r| r.kind == "prediction").collect()
}
