//! The host's logger in the C-API tests: fmi-sys's C trampoline (`callback_logger_handler`)
//! formats the FMU's "%s" message and forwards it to the `log` facade (Error/Fatal → Error,
//! Warning → Warn, Discard → Trace); `Capture` keeps every message in a per-thread buffer.
//! (`tests/fuzzing/mod.rs` keeps its own bounded copy: it is also compiled into the libFuzzer
//! target of the separate `fuzz/` workspace.)
#![allow(dead_code)]

use fmi::fmi2::binding as b;
use std::cell::RefCell;

thread_local! {
    static LOG: RefCell<Vec<(log::Level, String)>> = const { RefCell::new(Vec::new()) };
}

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        LOG.with(|l| l.borrow_mut().push((r.level(), r.args().to_string())));
    }
    fn flush(&self) {}
}
static CAPTURE: Capture = Capture;

/// Route the `log` facade into this thread's buffer (idempotent).
pub fn install() {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Trace);
}

/// The messages logged since the last `take` or `clear`, removed from the buffer.
pub fn take() -> Vec<(log::Level, String)> {
    LOG.with(|l| std::mem::take(&mut *l.borrow_mut()))
}

pub fn clear() {
    LOG.with(|l| l.borrow_mut().clear());
}

/// The newest message, kept in the buffer.
pub fn last() -> String {
    LOG.with(|l| l.borrow().last().map(|x| x.1.clone()).unwrap_or_default())
}

/// How many messages of `level` the buffer holds.
pub fn count(level: log::Level) -> usize {
    LOG.with(|l| l.borrow().iter().filter(|(lv, _)| *lv == level).count())
}

/// Callback functions whose logger is the trampoline (no allocator: FMI 2.0 lets the FMU use its own).
pub fn callbacks() -> b::fmi2CallbackFunctions {
    install();
    b::fmi2CallbackFunctions {
        logger: Some(b::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}
