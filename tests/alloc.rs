//! Zero heap allocations inside fmi2DoStep in steady operation (a counting global allocator
//! in this test binary). Reported and asserted for every FMU (`KNOWN` lists FMUs allowed to
//! allocate, as a visible open item; it is empty).

use crane_fmu::fmi::instance::{Instance, Logger, Status};
use crane_fmu::fmi::vars::Causality;
use crane_fmu::models::ALL;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
static BYTES: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only allocations of the thread that steps the FMUs count: libtest's monitor thread
    // allocates when it reports a test running for over 60 s on a loaded machine.
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count(size: usize) {
    if COUNTING.try_with(|c| c.get()).unwrap_or(false) {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(size, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count(l.size());
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count(n);
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn do_step_does_not_allocate_in_steady_operation() {
    COUNTING.with(|c| c.set(true));
    let mut report = Vec::new();
    for info in ALL {
        let mut i = Instance::new(info, "alloc", Logger::Rust(Box::new(|_, _, _| {})), false).unwrap();
        i.setup_experiment(None, 0.0, None);
        i.enter_initialization_mode();
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        for (n, x) in [("cylinder.force", 3.0e5), ("cylinder.velocity", 0.005), ("motor.speed", 10.0), ("motor.torque", 50.0)] {
            if let Some(v) = info.var_by_name(n).filter(|v| v.causality == Causality::Input) {
                i.set_real(&[v.vr], &[x]);
            }
        }
        let mut t = 0.0;
        for _ in 0..200 {
            assert_eq!(i.do_step(t, 1e-3), Status::Ok);
            t += 1e-3;
        }
        let (a0, b0) = (ALLOCS.load(Ordering::Relaxed), BYTES.load(Ordering::Relaxed));
        let n = 1000;
        for _ in 0..n {
            assert_eq!(i.do_step(t, 1e-3), Status::Ok);
            t += 1e-3;
        }
        let (a1, b1) = (ALLOCS.load(Ordering::Relaxed), BYTES.load(Ordering::Relaxed));
        report.push((info.model_name, (a1 - a0) as f64 / n as f64, (b1 - b0) as f64 / n as f64));
    }
    for (m, a, b) in &report {
        println!("{:24} {:8.2} allocations and {:10.1} bytes per fmi2DoStep", m, a, b);
    }
    const KNOWN: &[&str] = &[];
    for (m, a, _) in &report {
        if KNOWN.contains(m) {
            assert!(*a < 20.0, "{} allocates {} times per fmi2DoStep (more than before)", m, a);
        } else {
            assert!(*a == 0.0, "{} allocates {} times per fmi2DoStep", m, a);
        }
    }
}
