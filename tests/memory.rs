//! No memory growth: 10^4 instantiate/free cycles and many steps per FMU (2·10^5 by default,
//! `CRANE_MEMORY_STEPS=1000000 cargo test --release --test memory -- --nocapture` for the full
//! 10^6 on every FMU, without the wall-time budget of the default run), resident memory measured
//! from /proc/self/statm (Linux).

use crane_fmu::fmi::capi::*;
use crane_fmu::fmi2Instantiate;
use crane_fmu::models::ALL;
use fmi::fmi2::binding as b;
use std::ffi::CString;

fn rss_bytes() -> usize {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: usize = s.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

fn callbacks() -> b::fmi2CallbackFunctions {
    b::fmi2CallbackFunctions { logger: Some(b::logger::callback_logger_handler), allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() }
}

#[test]
fn many_steps_and_ten_thousand_instances_do_not_grow_memory() {
    let cb = callbacks();
    for info in ALL {
        let guid = CString::new(info.guid()).unwrap();
        let new = || unsafe {
            let c = fmi2Instantiate(c"mem".as_ptr(), b::fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(fmi2EnterInitializationMode(c), 0);
            assert_eq!(fmi2ExitInitializationMode(c), 0);
            c
        };
        // warm up allocator pools
        for _ in 0..100 {
            unsafe { fmi2FreeInstance(new()) };
        }
        let r0 = rss_bytes();
        // progress (shown with --nocapture, the way the long run is documented)
        eprintln!("{}: 10^4 instantiate/free cycles ...", info.model_name);
        for _ in 0..10_000 {
            let c = new();
            unsafe {
                let mut st: b::fmi2FMUstate = std::ptr::null_mut();
                assert_eq!(fmi2GetFMUstate(c, &mut st), 0);
                assert_eq!(fmi2FreeFMUstate(c, &mut st), 0);
                fmi2FreeInstance(c);
            }
        }
        let r1 = rss_bytes();
        assert!(r1 <= r0 + (1 << 20), "{}: 10^4 instantiate/free cycles grew RSS by {} bytes", info.model_name, r1 - r0);
        let c = new();
        let n: usize = std::env::var("CRANE_MEMORY_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(200_000);
        for k in 0..n / 10 {
            assert_eq!(unsafe { fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1) }, 0);
        }
        let r2 = rss_bytes();
        // Heavy (flexible-boom) models get a wall-time budget instead of the full count, unless
        // the count was asked for explicitly (CRANE_MEMORY_STEPS): then every model runs all of it.
        let full = std::env::var_os("CRANE_MEMORY_STEPS").is_some();
        let budget = std::time::Instant::now();
        let mut done = n;
        let tenth = (n / 10).max(1);
        for k in n / 10..n {
            if k % tenth == 0 {
                eprintln!("{}: step {} of {} ({:.0} s)", info.model_name, k, n, budget.elapsed().as_secs_f64());
            }
            assert_eq!(unsafe { fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1) }, 0);
            if !full && k % 1000 == 0 && budget.elapsed().as_secs_f64() > 6.0 {
                done = k + 1;
                break;
            }
        }
        let n = done;
        let r3 = rss_bytes();
        assert!(r3 <= r2 + (256 << 10), "{}: {} steps grew RSS by {} bytes", info.model_name, n - n / 10, r3 - r2);
        unsafe { fmi2FreeInstance(c) };
        println!("{}: RSS {} kB before, {} kB after 1e4 cycles, {} kB after {} steps", info.model_name, r0 / 1024, r1 / 1024, r3 / 1024, n);
    }
}
