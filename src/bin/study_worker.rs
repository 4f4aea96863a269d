//! Design-study worker (issue 14): runs many cases of a mechanics/drive FMU pair on the native
//! master (`crane_fmu::master::run_case`), each on fresh instances of FMUs that are unpacked and
//! loaded once per process. Started and fed by `python/cranefmu/native.py` (`NativeWorker`).
//!
//! Protocol: one JSON case per line on stdin; per case one JSON header line on stdout
//! `{"id", "status", "message", "n", "names"}`, then `n * (1 + len(names))` little-endian f64
//! (time first, row-major), flushed. Bad input gives status "error" with a message (never a
//! panic), and the worker goes on with the next line.

use crane_fmu::master::{capture_fmu_messages, run_case, CaseResult, CaseSpec, Fmu, Value};
use serde_json::{json, Map, Value as Json};
use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::sync::Arc;

const USAGE: &str = "\
usage: study_worker [MECHANICS.fmu DRIVE.fmu]

Reads design-study cases, one JSON object per line, on stdin and runs each on fresh instances of
the FMU pair (each .fmu is unpacked and loaded once per process; the optional arguments load a
pair up front, used by cases without \"mechanics_fmu\"/\"drive_fmu\").

A case (python/cranefmu/native.py documents it too):
  {\"id\": 3, \"mechanics_fmu\": \"/abs/Mech.fmu\", \"drive_fmu\": \"/abs/Drive.fmu\",
   \"mechanics\": {\"geometry.r1\": 1.1}, \"drive\": {\"valve.open_time\": 2.0},   parameters (float, int, bool)
   \"drive_inputs\": {\"valve.command\": 1.0},                                    constant drive inputs
   \"input_tables\": {\"controller.desired_angle\": [[0, 0.1], [10, 0.5]]},       piecewise linear drive inputs
   \"scheme\": \"gauss-seidel\" | \"jacobi\", \"step\": 0.01, \"stop_time\": 300.0,
   \"record_every\": 0.01, \"record\": [\"boom.angle\", \"cylinder.cap_pressure\"],
   \"limits\": {\"cylinder.cap_pressure\": [null, 4e7]}}                         optional: a recorded value
                                                    outside ends the case as \"diverged\"
For every input line, stdout gets one JSON line
  {\"id\": <the case's id>, \"status\": \"ok\"|\"diverged\"|\"discard\"|\"error\"|\"fatal\", \"message\": \"...\",
   \"n\": rows, \"names\": [recorded channels]}
followed by n*(1+len(names)) little-endian float64: time and the channels, row by row (on a
failure, the rows recorded before it). Blank lines are skipped; end of input ends the worker.
";

fn value(name: &str, v: &Json) -> Result<Value, String> {
    match v {
        Json::Bool(b) => Ok(Value::Bool(*b)),
        Json::Number(n) => Ok(match n.as_i64() {
            Some(i) => Value::Int(i),
            None => Value::Real(n.as_f64().ok_or_else(|| format!("'{}': {} is not a number", name, n))?),
        }),
        _ => Err(format!("'{}': value {} must be a number or a boolean", name, v)),
    }
}

fn values(case: &Map<String, Json>, key: &str) -> Result<Vec<(String, Value)>, String> {
    match case.get(key) {
        None | Some(Json::Null) => Ok(vec![]),
        Some(Json::Object(m)) => m.iter().map(|(k, v)| value(k, v).map(|x| (k.clone(), x)).map_err(|e| format!("{}: {}", key, e))).collect(),
        Some(_) => Err(format!("\"{}\" must be an object {{name: value}}", key)),
    }
}

fn number(case: &Map<String, Json>, key: &str) -> Result<Option<f64>, String> {
    match case.get(key) {
        None | Some(Json::Null) => Ok(None),
        Some(Json::Number(n)) => Ok(n.as_f64()),
        Some(v) => Err(format!("\"{}\" must be a number, not {}", key, v)),
    }
}

fn tables(case: &Map<String, Json>) -> Result<Vec<(String, Vec<(f64, f64)>)>, String> {
    let m = match case.get("input_tables") {
        None | Some(Json::Null) => return Ok(vec![]),
        Some(Json::Object(m)) => m,
        Some(_) => return Err("\"input_tables\" must be an object {name: [[t, value], ...]}".into()),
    };
    let bad = |n: &str| format!("input_tables: '{}' must be a list of [t, value] pairs of numbers", n);
    m.iter()
        .map(|(n, v)| {
            let rows = v.as_array().ok_or_else(|| bad(n))?;
            let pts = rows
                .iter()
                .map(|p| match p.as_array().map(|a| a.as_slice()) {
                    Some([t, x]) => Ok((t.as_f64().ok_or_else(|| bad(n))?, x.as_f64().ok_or_else(|| bad(n))?)),
                    _ => Err(bad(n)),
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok((n.clone(), pts))
        })
        .collect()
}

fn parse(case: &Map<String, Json>) -> Result<CaseSpec, String> {
    let jacobi = match case.get("scheme").and_then(|s| s.as_str()) {
        Some("gauss-seidel") | None => false,
        Some("jacobi") => true,
        Some(s) => return Err(format!("scheme '{}': this path runs \"gauss-seidel\" or \"jacobi\"", s)),
    };
    let record = match case.get("record") {
        None | Some(Json::Null) => vec![],
        Some(Json::Array(a)) => a.iter().map(|x| x.as_str().map(String::from).ok_or_else(|| "\"record\" must be a list of output names".to_string())).collect::<Result<_, _>>()?,
        Some(_) => return Err("\"record\" must be a list of output names".into()),
    };
    Ok(CaseSpec {
        mechanics: values(case, "mechanics")?,
        drive: values(case, "drive")?,
        drive_inputs: values(case, "drive_inputs")?,
        input_tables: tables(case)?,
        jacobi,
        step: number(case, "step")?.ok_or("\"step\" is missing")?,
        stop_time: number(case, "stop_time")?.ok_or("\"stop_time\" is missing")?,
        record_every: number(case, "record_every")?,
        record,
        limits: limits(case)?,
    })
}

fn limits(case: &Map<String, Json>) -> Result<Vec<(String, f64, f64)>, String> {
    let m = match case.get("limits") {
        None | Some(Json::Null) => return Ok(vec![]),
        Some(Json::Object(m)) => m,
        Some(_) => return Err("\"limits\" must be an object {name: [lower, upper]}".into()),
    };
    let bound = |v: &Json, inf: f64| if v.is_null() { Some(inf) } else { v.as_f64() };
    m.iter()
        .map(|(n, v)| match v.as_array().map(|a| a.as_slice()) {
            Some([lo, hi]) => match (bound(lo, f64::NEG_INFINITY), bound(hi, f64::INFINITY)) {
                (Some(lo), Some(hi)) => Ok((n.clone(), lo, hi)),
                _ => Err(format!("limits: '{}' must be [lower, upper] (numbers or null)", n)),
            },
            _ => Err(format!("limits: '{}' must be [lower, upper] (numbers or null)", n)),
        })
        .collect()
}

struct Worker {
    fmus: HashMap<String, Arc<Fmu>>,
    default: Option<(String, String)>,
}

impl Worker {
    fn fmu(&mut self, path: &str) -> Result<Arc<Fmu>, String> {
        if let Some(f) = self.fmus.get(path) {
            return Ok(f.clone());
        }
        let f = Arc::new(Fmu::load(path)?);
        self.fmus.insert(path.to_string(), f.clone());
        Ok(f)
    }

    fn case(&mut self, case: &Map<String, Json>) -> CaseResult {
        self.try_case(case).unwrap_or_else(CaseResult::error)
    }

    fn try_case(&mut self, case: &Map<String, Json>) -> Result<CaseResult, String> {
        let default = self.default.clone();
        let path = |key: &str, i: usize| -> Result<String, String> {
            match (case.get(key), &default) {
                (Some(Json::String(s)), _) => Ok(s.clone()),
                (None | Some(Json::Null), Some(d)) => Ok(if i == 0 { d.0.clone() } else { d.1.clone() }),
                _ => Err(format!("\"{}\" (path of the .fmu) is missing", key)),
            }
        };
        let (pm, pd) = (path("mechanics_fmu", 0)?, path("drive_fmu", 1)?);
        let spec = parse(case)?;
        let (m, d) = (self.fmu(&pm)?, self.fmu(&pd)?);
        Ok(run_case(&m, &d, &spec))
    }
}

fn reply(out: &mut impl Write, id: &Json, r: &CaseResult) -> std::io::Result<()> {
    let head = json!({"id": id, "status": r.status.as_str(), "message": r.message, "n": r.n, "names": r.names});
    writeln!(out, "{}", head)?;
    let mut bytes = Vec::with_capacity(r.rows.len() * 8);
    for x in &r.rows {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    out.write_all(&bytes)?;
    out.flush()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{}", USAGE);
        return;
    }
    if !(args.is_empty() || args.len() == 2) || args.iter().any(|a| a.starts_with('-')) {
        eprint!("{}", USAGE);
        std::process::exit(2);
    }
    capture_fmu_messages();
    let mut w = Worker { fmus: HashMap::new(), default: None };
    if let [m, d] = args.as_slice() {
        for p in [m, d] {
            if let Err(e) = w.fmu(p) {
                eprintln!("study_worker: {}", e);
                std::process::exit(1);
            }
        }
        w.default = Some((m.clone(), d.clone()));
    }
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 20, stdout.lock());
    for line in stdin.lock().lines() {
        let line = match line {
            Ok(l) => l,
            Err(_) => break,
        };
        if line.trim().is_empty() {
            continue;
        }
        let (id, result) = match serde_json::from_str::<Json>(&line) {
            Ok(Json::Object(case)) => {
                let id = case.get("id").cloned().unwrap_or(Json::Null);
                // a panic anywhere below (there should be none) fails this case, not the worker
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| w.case(&case))).unwrap_or_else(|p| {
                    let what = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
                    CaseResult::error(format!("internal error in study_worker: {}", what))
                });
                (id, r)
            }
            Ok(_) => (Json::Null, CaseResult::error("a case must be a JSON object".into())),
            Err(e) => (Json::Null, CaseResult::error(format!("bad case JSON: {}", e))),
        };
        if reply(&mut out, &id, &result).is_err() {
            break; // the reader went away
        }
    }
}
