//! Bad physics input, over every FMU of `crane_fmu::models::ALL` where a case applies (found from
//! the variable tables by name, never per model): NaN/±inf and extreme finite values on every
//! input, out-of-range and non-finite values on every parameter with a range, a boom driven past
//! its end stops, a cylinder at and beyond full stroke, valve commands beyond ±1, pressures driven
//! to cavitation and a relief valve that opens at once. The answer must be fmi2Error/fmi2Discard
//! with a logged message, or a saturation the FMU documents (warning on set, end stops,
//! cavitation limit), and never fmi2OK with NaN/inf in any output: all real outputs are read after
//! every step. Each test writes its rows of the table to `target/hardening/`;
//! `scripts/hardening_table.sh` assembles them into `docs/hardening.md`.

use crane_fmu::fmi::instance::{Instance, Logger, Mode, Status};
use crane_fmu::fmi::model::ModelInfo;
use crane_fmu::fmi::vars::{Causality, Kind, OutOfRange, Var};
use crane_fmu::models::ALL;
use std::sync::{Arc, Mutex};

type Log = Arc<Mutex<Vec<(Status, String)>>>;

const H: f64 = 1e-3;
/// Absolute zero as gauge pressure: the cavitation limit of the oil volumes (components/volume.rs).
const CAVITATION_PRESSURE: f64 = -1e5;

/// FMUs allowed below the cavitation limit (reported as a finding in docs/hardening.md; only
/// finiteness is asserted for them). Empty: the seed-002 closed loop has the limit too since
/// components/hydrostatic_loop.rs got it.
const NO_CAVITATION_LIMIT: &[&str] = &[];

/// Check the lowest pressure of a run; returns a FINDING note for the FMUs without the limit.
fn check_cavitation(info: &ModelInfo, pmin: f64, what: &str) -> String {
    if pmin >= CAVITATION_PRESSURE - 1.0 {
        return String::new();
    }
    assert!(NO_CAVITATION_LIMIT.contains(&info.model_name), "{}: {} = {} Pa below absolute zero", info.model_name, what, pmin);
    format!(" — FINDING: {} = {} Pa is below absolute zero (no cavitation limit in this FMU)", what, fmt(pmin))
}

fn instance(info: &'static ModelInfo) -> (Instance, Log) {
    let log: Log = Arc::new(Mutex::new(Vec::new()));
    let l = log.clone();
    let logger = Logger::Rust(Box::new(move |s, _c, m| l.lock().unwrap().push((s, m.to_string()))));
    (Instance::new(info, "bad_input", logger, false).unwrap(), log)
}

fn initialized(info: &'static ModelInfo) -> (Instance, Log) {
    let (mut i, log) = instance(info);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    (i, log)
}

fn last_message(log: &Log, at_least: Status) -> Option<String> {
    log.lock().unwrap().iter().rev().find(|(s, _)| *s >= at_least).map(|x| x.1.clone())
}

fn real_outputs(info: &ModelInfo) -> Vec<&'static Var> {
    info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Output).collect()
}

fn outputs(i: &mut Instance) -> Vec<f64> {
    let vrs: Vec<u32> = real_outputs(i.info).iter().map(|v| v.vr).collect();
    let mut y = vec![0.0; vrs.len()];
    // fmi2Warning: an output is outside its declared physical range (the values are finite)
    assert!(i.get_real(&vrs, &mut y) <= Status::Warning, "{}: outputs must stay readable", i.info.model_name);
    y
}

fn get(i: &mut Instance, v: &Var) -> f64 {
    let mut y = [0.0];
    assert_eq!(i.get_real(&[v.vr], &mut y), Status::Ok);
    y[0]
}

fn fmt(x: f64) -> String {
    if x.is_finite() && x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{:.3e}", x)
    } else {
        format!("{}", x)
    }
}

fn short(m: &str) -> String {
    let m = m.replace('|', "/");
    if m.len() > 110 {
        format!("{}…", &m[..m.char_indices().nth(110).map(|c| c.0).unwrap_or(m.len())])
    } else {
        m
    }
}

/// What `n` steps gave: all fmi2OK with finite outputs, or the first non-OK answer and its message.
/// Panics if a step answers fmi2OK with a non-finite output, or a refusal without a message.
struct Run {
    status: Status,
    steps: usize,
    message: String,
    /// min/max of each real output over the run
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// outputs after the last successful step
    last: Vec<f64>,
}

fn run(i: &mut Instance, log: &Log, n: usize) -> Run {
    let outs = real_outputs(i.info);
    let mut lo = vec![f64::INFINITY; outs.len()];
    let mut hi = vec![f64::NEG_INFINITY; outs.len()];
    let mut last = vec![f64::NAN; outs.len()];
    let mut warned: Option<(usize, String)> = None;
    for k in 0..n {
        let t = i.time();
        let s = i.do_step(t, H);
        if s == Status::Warning && warned.is_none() {
            let m = last_message(log, Status::Warning).unwrap_or_else(|| panic!("{}: step answered fmi2Warning without a message", i.info.model_name));
            assert!(m.starts_with("fmi2DoStep: output outside its physical range"), "{}", m);
            warned = Some((k, m));
        }
        let y = outputs(i);
        if s <= Status::Warning {
            for ((v, x), (l, h)) in outs.iter().zip(&y).zip(lo.iter_mut().zip(hi.iter_mut())) {
                assert!(x.is_finite(), "{}: fmi2DoStep answered {:?} with {} = {} at t = {}", i.info.model_name, s, v.name, x, i.time());
                *l = l.min(*x);
                *h = h.max(*x);
            }
            last = y;
        } else {
            let m = last_message(log, Status::Discard).unwrap_or_else(|| panic!("{}: step answered {:?} without a message", i.info.model_name, s));
            assert!(m.starts_with("fmi2DoStep: ") && m.len() > 14, "{}", m);
            if s == Status::Discard {
                assert_eq!(i.mode(), Mode::StepFailed);
            }
            return Run { status: s, steps: k, message: m, lo, hi, last };
        }
    }
    match warned {
        // every step completed, but some answered fmi2Warning (an output left its physical range)
        Some((k, m)) => Run { status: Status::Warning, steps: k, message: m, lo, hi, last },
        None => Run { status: Status::Ok, steps: n, message: String::new(), lo, hi, last },
    }
}

fn out_index(info: &ModelInfo, name: &str) -> Option<usize> {
    real_outputs(info).iter().position(|v| v.name == name)
}

/// Rows of the table, written to target/hardening/<file>.md.
struct Table {
    file: &'static str,
    title: &'static str,
    rows: Vec<[String; 5]>,
}
impl Table {
    fn new(file: &'static str, title: &'static str) -> Table {
        Table { file, title, rows: Vec::new() }
    }
    fn row(&mut self, fmu: &str, var: &str, value: String, answer: String, message: &str) {
        self.rows.push([fmu.to_string(), format!("`{}`", var), value, answer, short(message)]);
    }
    fn write(self) {
        assert!(!self.rows.is_empty(), "{}: the case applies to no FMU", self.title);
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/hardening");
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = format!("## {}\n\n| FMU | variable | value | answer | logged message |\n|---|---|---|---|---|\n", self.title);
        for r in &self.rows {
            s += &format!("| {} |\n", r.join(" | "));
        }
        std::fs::write(dir.join(format!("{}.md", self.file)), s + "\n").unwrap();
    }
}

fn refused(i: &Instance, log: &Log, s: Status, var: &Var) -> String {
    let m = last_message(log, Status::Error).unwrap_or_default();
    assert_eq!(s, Status::Error, "{}: {}", i.info.model_name, var.name);
    assert!(m.contains(var.name), "{}: message must name {}: {}", i.info.model_name, var.name, m);
    m
}

fn answer(r: &Run, n: usize) -> String {
    match r.status {
        Status::Ok => format!("fmi2OK, {} steps, outputs finite", n),
        Status::Warning => format!("{} steps completed, fmi2Warning from step {} on (output outside its physical range)", n, r.steps + 1),
        s => format!("fmi2{:?} at step {}", s, r.steps + 1),
    }
}

#[test]
fn nan_and_infinite_inputs_are_refused_and_change_nothing() {
    let mut t = Table::new("1_nonfinite_inputs", "NaN and ±inf on every input (set after 20 steps)");
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Input) {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let (mut i, log) = initialized(info);
                let r = run(&mut i, &log, 20);
                assert_eq!(r.status, Status::Ok);
                let before = outputs(&mut i);
                let s = i.set_real(&[v.vr], &[bad]);
                let m = refused(&i, &log, s, v);
                assert_eq!(outputs(&mut i), before, "a refused input changes no output");
                assert_eq!(i.do_step(i.time(), H), Status::Error, "error state: no more steps");
                t.row(info.model_name, v.name, fmt(bad), "fmi2Error, outputs unchanged".into(), &m);
            }
        }
    }
    t.write();
}

#[test]
fn extreme_finite_inputs_never_give_ok_with_garbage() {
    let mut t = Table::new("2_extreme_inputs", "Extreme finite values (±1e30) on every input, then 50 steps");
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Input) {
            for x in [1e30, -1e30] {
                let (mut i, log) = initialized(info);
                let s = i.set_real(&[v.vr], &[x]);
                let (value, ans, msg) = match s {
                    Status::Error => {
                        let m = refused(&i, &log, s, v);
                        (fmt(x), "fmi2Error on set".to_string(), m)
                    }
                    Status::Warning => {
                        let held = get(&mut i, v);
                        assert!(held == v.min.unwrap() || held == v.max.unwrap(), "saturated to a limit");
                        let r = run(&mut i, &log, 50);
                        (fmt(x), format!("fmi2Warning, saturated to {}; then {}", fmt(held), answer(&r, 50)), last_message(&log, Status::Warning).unwrap())
                    }
                    _ => {
                        assert_eq!(s, Status::Ok);
                        let r = run(&mut i, &log, 50);
                        (fmt(x), answer(&r, 50), r.message.clone())
                    }
                };
                t.row(info.model_name, v.name, value, ans, &msg);
            }
        }
    }
    t.write();
}

#[test]
fn parameters_outside_their_range_are_refused_by_name() {
    let mut t = Table::new("3_parameters", "Every real parameter with a range: out-of-range values and NaN (set before initialisation)");
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.kind == Kind::Real && v.causality == Causality::Parameter && (v.min.is_some() || v.max.is_some())) {
            let mut bad = vec![f64::NAN];
            if let Some(lo) = v.min {
                bad.push(if v.min_exclusive { lo } else { lo - 1.0 - lo.abs() });
                bad.push(-1e30);
            }
            if let Some(hi) = v.max {
                bad.push(hi + 1.0 + hi.abs());
            }
            let mut answers = Vec::new();
            let mut msg = String::new();
            for &x in &bad {
                let (mut i, log) = instance(info);
                let s = i.set_real(&[v.vr], &[x]);
                msg = refused(&i, &log, s, v);
                if x.is_finite() {
                    assert!(msg.contains("physical range"), "{}", msg);
                }
                answers.push(fmt(x));
            }
            t.row(info.model_name, v.name, answers.join(", "), "fmi2Error each".into(), &msg);
        }
    }
    t.write();
}

/// Inputs whose name says they are a force on a cylinder with end stops: `<x>.force` with an
/// output `<x>.position` and a parameter `<x>.stroke` (mechanics FMUs).
fn end_stop_cases(info: &ModelInfo) -> Vec<(&'static Var, &'static Var, f64)> {
    info.variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.kind == Kind::Real && v.name.ends_with(".force"))
        .filter_map(|f| {
            let prefix = f.name.trim_end_matches(".force");
            let pos = info.var_by_name(&format!("{}.position", prefix)).filter(|p| p.causality == Causality::Output)?;
            let stroke = info.var_by_name(&format!("{}.stroke", prefix))?;
            let stroke = match stroke.start {
                crane_fmu::fmi::vars::Start::Real(x) => x,
                _ => return None,
            };
            Some((f, pos, stroke))
        })
        .collect()
}

fn param_start(info: &ModelInfo, pred: impl Fn(&Var) -> bool) -> Option<f64> {
    info.variables.iter().find(|v| v.causality == Causality::Parameter && pred(v)).and_then(|v| match v.start {
        crane_fmu::fmi::vars::Start::Real(x) => Some(x),
        _ => None,
    })
}

#[test]
fn boom_driven_past_its_end_stops_saturates_at_the_stops() {
    let mut t = Table::new("4_end_stops", "Boom driven past its end stops: ±2 MN (several times the working load) on a cylinder for 1 s");
    const F: f64 = 2e6;
    let mut n_cases = 0;
    for info in ALL {
        // end-stop stiffness from the table (cylinder.end_stop_stiffness / end_stop.stiffness)
        let k_stop = param_start(info, |v| v.name.contains("end_stop") && v.name.ends_with("stiffness")).unwrap_or(1e8);
        for (force, pos, stroke) in end_stop_cases(info) {
            for sign in [1.0, -1.0] {
                n_cases += 1;
                let (mut i, log) = initialized(info);
                assert_eq!(i.set_real(&[force.vr], &[sign * F]), Status::Ok);
                let r = run(&mut i, &log, 1000);
                let k = out_index(info, pos.name).unwrap();
                // The stops are stiff spring-dampers (components/end_stop.rs): the static penetration
                // under the full force is F/k, an impact penetrates further; bound: 10 % of the stroke.
                let tol = 0.1 * stroke;
                let ans = if r.status == Status::Ok {
                    assert!(r.lo[k] >= -tol && r.hi[k] <= stroke + tol, "{}: {} left [0, {}] by more than {} m: [{}, {}]", info.model_name, pos.name, stroke, tol, r.lo[k], r.hi[k]);
                    let beyond = if sign > 0.0 { r.hi[k] - stroke } else { -r.lo[k] };
                    let hit = beyond > -1e-3;
                    format!(
                        "fmi2OK, {}: {} in [{}, {}] m, {} m at the end (stroke {} m; static penetration F/k = {} m)",
                        if hit { format!("held by the {} stop, peak penetration {} m", if sign > 0.0 { "outer" } else { "inner" }, fmt(beyond.max(0.0))) } else { "stop not reached in 1 s".to_string() },
                        pos.name,
                        fmt(r.lo[k]),
                        fmt(r.hi[k]),
                        fmt(r.last[k]),
                        stroke,
                        fmt(F / k_stop)
                    )
                } else {
                    answer(&r, 1000)
                };
                t.row(info.model_name, force.name, fmt(sign * F), ans, &r.message);
            }
        }
    }
    assert!(n_cases >= 4, "end-stop cases found from the tables: {}", n_cases);
    t.write();
}

/// Drive FMUs: a position input `<x>.position` with a stroke parameter `<x>.stroke`.
fn stroke_cases(info: &ModelInfo) -> Vec<(&'static Var, f64)> {
    info.variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.kind == Kind::Real && v.name.ends_with(".position"))
        .filter_map(|p| {
            let prefix = p.name.trim_end_matches(".position");
            let stroke = param_start(info, |v| v.name == format!("{}.stroke", prefix))?;
            Some((p, stroke))
        })
        .collect()
}

fn pressure_outputs(info: &ModelInfo) -> Vec<usize> {
    real_outputs(info).iter().enumerate().filter(|(_, v)| v.unit == "Pa").map(|(k, _)| k).collect()
}

#[test]
fn cylinder_at_and_beyond_full_stroke() {
    let mut t = Table::new("5_full_stroke", "Cylinder position input at 0, at full stroke and beyond it (drive FMUs), 200 steps");
    let mut n_cases = 0;
    for info in ALL {
        for (pos, stroke) in stroke_cases(info) {
            for x in [0.0, stroke, 1.5 * stroke, -0.5 * stroke] {
                n_cases += 1;
                let (mut i, log) = initialized(info);
                let s = i.set_real(&[pos.vr], &[x]);
                let (ans, msg) = if s == Status::Error {
                    (format!("fmi2Error on set"), refused(&i, &log, s, pos))
                } else {
                    let r = run(&mut i, &log, 200);
                    let mut note = String::new();
                    if r.status == Status::Ok {
                        let pmin = pressure_outputs(info).iter().map(|&k| r.lo[k]).fold(f64::INFINITY, f64::min);
                        note = check_cavitation(info, pmin, "lowest pressure");
                    }
                    (answer(&r, 200) + &note, r.message.clone())
                };
                t.row(info.model_name, pos.name, format!("{} (stroke {})", fmt(x), stroke), ans, &msg);
            }
        }
    }
    assert!(n_cases >= 8, "{}", n_cases);
    t.write();
}

#[test]
fn commands_beyond_plus_minus_one_saturate_or_are_refused() {
    let mut t = Table::new("6_commands", "Valve commands and set points beyond ±1 (every input with range [-1, 1]), then 100 steps");
    let mut n_cases = 0;
    for info in ALL {
        for v in info.variables.iter().filter(|v| v.causality == Causality::Input && v.min == Some(-1.0) && v.max == Some(1.0)) {
            for x in [1.5, -7.0, 1.0 + 1e-12, 1e30] {
                n_cases += 1;
                let (mut i, log) = initialized(info);
                let s = i.set_real(&[v.vr], &[x]);
                let (ans, msg) = if v.out_of_range == OutOfRange::Saturate {
                    assert_eq!(s, Status::Warning, "{}: {} is documented as saturating", info.model_name, v.name);
                    let held = get(&mut i, v);
                    assert_eq!(held, x.clamp(-1.0, 1.0));
                    let m = last_message(&log, Status::Warning).unwrap();
                    assert!(m.contains(v.name) && m.contains("saturated"), "{}", m);
                    let r = run(&mut i, &log, 100);
                    assert_eq!(r.status, Status::Ok, "{}: a saturated command must step: {}", info.model_name, r.message);
                    (format!("fmi2Warning, saturated to {}; then {}", held, answer(&r, 100)), m)
                } else {
                    (format!("fmi2Error (not a saturating input)"), refused(&i, &log, s, v))
                };
                t.row(info.model_name, v.name, fmt(x), ans, &msg);
            }
        }
    }
    assert!(n_cases >= 4 * 4, "{}", n_cases);
    t.write();
}

#[test]
fn pressures_driven_to_cavitation_saturate_at_absolute_zero() {
    let mut t = Table::new("7_cavitation", "Pressures driven to cavitation: piston/motor pulled at ±1 m/s (±1000 rad/s) with the valve closed, 300 steps");
    let mut n_cases = 0;
    for info in ALL {
        let press = pressure_outputs(info);
        if press.is_empty() {
            continue;
        }
        let speed_inputs: Vec<&Var> = info.variables.iter().filter(|v| v.causality == Causality::Input && v.kind == Kind::Real && (v.unit == "m/s" || v.unit == "rad/s")).collect();
        for v in speed_inputs {
            let mag = if v.unit == "m/s" { 1.0 } else { 1000.0 };
            for sign in [1.0, -1.0] {
                n_cases += 1;
                let (mut i, log) = initialized(info);
                for c in info.variables.iter().filter(|c| c.causality == Causality::Input && c.name.ends_with("command")) {
                    assert_eq!(i.set_real(&[c.vr], &[0.0]), Status::Ok);
                }
                let s = i.set_real(&[v.vr], &[sign * mag]);
                if s == Status::Error {
                    let m = refused(&i, &log, s, v);
                    t.row(info.model_name, v.name, format!("{} {}", fmt(sign * mag), v.unit), "fmi2Error on set".into(), &m);
                    continue;
                }
                let r = run(&mut i, &log, 300);
                let (kmin, pmin) = press.iter().map(|&k| (k, r.lo[k])).fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
                let ans = if r.status == Status::Ok {
                    let note = check_cavitation(info, pmin, real_outputs(info)[kmin].name);
                    format!("fmi2OK, lowest pressure {} Pa ({}), limit {} Pa{}", fmt(pmin), real_outputs(info)[kmin].name, fmt(CAVITATION_PRESSURE), note)
                } else {
                    answer(&r, 300)
                };
                t.row(info.model_name, v.name, format!("{} {}", fmt(sign * mag), v.unit), ans, &r.message);
            }
        }
    }
    assert!(n_cases >= 6, "{}", n_cases);
    t.write();
}

#[test]
fn relief_valve_that_opens_at_once() {
    let mut t = Table::new("8_relief", "Relief/unloading valve set to 1 bar (opens at once), 300 steps with the actuator pushed");
    let mut n_cases = 0;
    for info in ALL {
        let reliefs: Vec<&Var> = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.kind == Kind::Real && v.unit == "Pa" && (v.name.contains("relief") || v.name.contains("unloading")))
            .collect();
        for v in reliefs {
            n_cases += 1;
            let (mut i, log) = instance(info);
            assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
            let s = i.set_real(&[v.vr], &[1e5]);
            assert_eq!(s, Status::Ok, "{}: 1 bar is a legal setting of {}", info.model_name, v.name);
            assert_eq!(i.enter_initialization_mode(), Status::Ok);
            let s = i.exit_initialization_mode();
            if s != Status::Ok {
                let m = last_message(&log, Status::Error).unwrap();
                t.row(info.model_name, v.name, "1e5 Pa".into(), "fmi2Error at initialisation".into(), &m);
                continue;
            }
            // push the actuator so the relief has to carry flow
            for u in info.variables.iter().filter(|u| u.causality == Causality::Input && (u.unit == "m/s" || u.unit == "rad/s")) {
                assert_eq!(i.set_real(&[u.vr], &[if u.unit == "m/s" { -0.05 } else { 10.0 }]), Status::Ok);
            }
            let r = run(&mut i, &log, 300);
            let press = pressure_outputs(info);
            let pmax = press.iter().map(|&k| r.hi[k]).fold(f64::NEG_INFINITY, f64::max);
            let pmin = press.iter().map(|&k| r.lo[k]).fold(f64::INFINITY, f64::min);
            let ans = if r.status == Status::Ok {
                let note = check_cavitation(info, pmin, "lowest pressure");
                format!("fmi2OK, pressures within [{}, {}] Pa{}", fmt(pmin), fmt(pmax), note)
            } else {
                answer(&r, 300)
            };
            t.row(info.model_name, v.name, "1e5 Pa".into(), ans, &r.message);
        }
    }
    assert!(n_cases >= 4, "{}", n_cases);
    t.write();
}
