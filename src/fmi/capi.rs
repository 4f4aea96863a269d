//! The FMI 2.0 C API: every common and co-simulation function of `fmi2Functions.h`, exported
//! under its C name. Each one checks its pointers, catches panics (a panic never crosses the C
//! boundary: it becomes `fmi2Fatal` with a logged message) and forwards to [`Instance`].
//! Signatures are checked at compile time against the `fmi` crate's bindgen output of the
//! official headers (`const _: fmi2XTYPE = Some(fmi2X);`).

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::instance::{mask, Instance, Logger, SavedState, Status};
#[allow(unused_imports)]
use super::model::Capabilities;
use super::model::ModelInfo;
use fmi::fmi2::binding as b;
use std::ffi::{c_char, c_void, CStr, CString};
use std::collections::{BTreeMap, BTreeSet};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::RwLock;

/// Instance handle behind `fmi2Component`: a magic word guards against stale or foreign pointers.
struct Handle {
    magic: u64,
    inst: Instance,
}
const HANDLE_MAGIC: u64 = 0x4352_414e_4546_4d55; // "CRANEFMU", the library's tag (its crate name)
const STATE_MAGIC: u64 = 0x4352_414e_4553_5441; // "CRANESTA" (the same tag)
/// Largest serialized state `fmi2DeSerializeFMUstate` reads (the states of these FMUs are a few
/// kilobytes: the values of all variables plus the model's integrator states).
pub const MAX_STATE_BYTES: usize = 16 << 20;

struct Saved {
    magic: u64,
    state: SavedState,
}

// Registries of the live instances and FMU states (their addresses). A handle or state pointer
// is dereferenced only if it is registered, so a call with a freed, stale or foreign pointer is
// refused without reading freed memory (the magic words alone would have to read it). Each
// state belongs to the instance that created it and is freed with it by fmi2FreeInstance
// (FMI 2.0: fmi2FreeInstance frees all memory allocated through the FMU interface).
static LIVE_INSTANCES: RwLock<BTreeSet<usize>> = RwLock::new(BTreeSet::new());
static LIVE_STATES: RwLock<BTreeMap<usize, usize>> = RwLock::new(BTreeMap::new());

fn instance_is_live(h: *const Handle) -> bool {
    !h.is_null() && LIVE_INSTANCES.read().unwrap_or_else(|e| e.into_inner()).contains(&(h as usize))
}
fn state_is_live(s: *const Saved) -> bool {
    !s.is_null() && LIVE_STATES.read().unwrap_or_else(|e| e.into_inner()).contains_key(&(s as usize))
}
/// Allocate a registered state owned by instance `c`.
fn new_state(c: b::fmi2Component, bytes: Vec<u8>) -> b::fmi2FMUstate {
    let p = Box::into_raw(Box::new(Saved { magic: STATE_MAGIC, state: SavedState { bytes } }));
    LIVE_STATES.write().unwrap_or_else(|e| e.into_inner()).insert(p as usize, c as usize);
    p as b::fmi2FMUstate
}
/// Unregister and free one state (it must be live).
unsafe fn drop_state(s: *mut Saved) {
    let mut states = LIVE_STATES.write().unwrap_or_else(|e| e.into_inner());
    states.remove(&(s as usize));
    if states.is_empty() {
        // An emptied B-tree keeps its root node; drop it, or it is lost when the host unloads
        // the library (valgrind: "definitely lost" after dlclose).
        drop(std::mem::take(&mut *states));
    }
    drop(states);
    (*s).magic = 0;
    drop(Box::from_raw(s));
}

/// The host's logger and environment pointer. The FMI standard lets the FMU call the logger
/// from whatever thread calls the FMU, so it may move between threads with the instance.
struct CLogger {
    f: unsafe extern "C" fn(b::fmi2ComponentEnvironment, b::fmi2String, b::fmi2Status, b::fmi2String, b::fmi2String, ...),
    env: b::fmi2ComponentEnvironment,
    name: CString,
}
unsafe impl Send for CLogger {}

fn cstring_lossy(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl CLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let cat = cstring_lossy(category);
        let msg = cstring_lossy(message);
        // The message is passed as the argument of "%s": a '%' in it cannot crash the host.
        unsafe { (self.f)(self.env, self.name.as_ptr(), status as b::fmi2Status, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr()) }
    }
}

/// File stem of the shared library this code was loaded from (`dladdr`), which FMI 2.0 makes
/// equal to the `modelIdentifier` of the FMU it was unpacked from.
#[cfg(not(windows))]
fn library_stem() -> Option<String> {
    unsafe {
        let mut info: libc::Dl_info = std::mem::zeroed();
        if libc::dladdr(fmi2GetVersion as *const c_void, &mut info) == 0 || info.dli_fname.is_null() {
            return None;
        }
        let path = CStr::from_ptr(info.dli_fname).to_string_lossy().into_owned();
        std::path::Path::new(&path).file_stem().map(|s| s.to_string_lossy().into_owned())
    }
}

/// Windows: the module that contains this function (`GetModuleHandleExW` from an address) and
/// its file name (`GetModuleFileNameW`); both in KERNEL32, declared here (no extra crate).
#[cfg(windows)]
fn library_stem() -> Option<String> {
    use std::os::windows::ffi::OsStringExt;
    type Hmodule = *mut c_void;
    #[link(name = "kernel32")]
    extern "system" {
        fn GetModuleHandleExW(flags: u32, name: *const u16, module: *mut Hmodule) -> i32;
        fn GetModuleFileNameW(module: Hmodule, name: *mut u16, size: u32) -> u32;
    }
    const FROM_ADDRESS: u32 = 0x4; // GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS
    const UNCHANGED_REFCOUNT: u32 = 0x2; // GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT
    unsafe {
        let mut module: Hmodule = std::ptr::null_mut();
        if GetModuleHandleExW(FROM_ADDRESS | UNCHANGED_REFCOUNT, fmi2GetVersion as *const u16, &mut module) == 0 {
            return None;
        }
        let mut buf = vec![0u16; 32768];
        let n = GetModuleFileNameW(module, buf.as_mut_ptr(), buf.len() as u32) as usize;
        if n == 0 || n >= buf.len() {
            return None;
        }
        let path = std::path::PathBuf::from(std::ffi::OsString::from_wide(&buf[..n]));
        path.file_stem().map(|s| s.to_string_lossy().into_owned())
    }
}

/// Pick the model for a GUID among `models`; `Err` explains why the GUID is refused.
pub fn select_model(models: &[&'static ModelInfo], guid: &str, library: Option<&str>) -> Result<&'static ModelInfo, String> {
    let by_lib = library.and_then(|l| models.iter().find(|m| m.identifier == l));
    match by_lib {
        Some(m) if m.guid() == guid => Ok(m),
        Some(m) => Err(format!("wrong GUID {}: this is FMU {} with GUID {}", guid, m.identifier, m.guid())),
        None => models
            .iter()
            .find(|m| m.guid() == guid)
            .copied()
            .ok_or_else(|| format!("wrong GUID {}: no FMU in this library has it", guid)),
    }
}

unsafe fn str_arg<'a>(p: b::fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

/// Run `f` on the instance behind `c`, catching panics.
unsafe fn with<F>(c: b::fmi2Component, function: &str, f: F) -> b::fmi2Status
where
    F: FnOnce(&mut Instance) -> Status,
{
    let h = c as *mut Handle;
    if !instance_is_live(h) || (*h).magic != HANDLE_MAGIC {
        return Status::Error as b::fmi2Status;
    }
    let inst = &mut (*h).inst;
    match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
        Ok(s) => s as b::fmi2Status,
        Err(p) => {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "panic".into());
            let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(function, &msg)));
            Status::Fatal as b::fmi2Status
        }
    }
}

/// Turn (pointer, length) into a slice; a null pointer with n > 0 is an error.
unsafe fn slice<'a, T>(inst: &mut Instance, function: &str, what: &str, p: *const T, n: usize) -> Result<&'a [T], Status> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(inst.fail(function, &format!("{} is a null pointer but nvr = {}", what, n)));
    }
    let limit = 16 * inst.info.variables.len() + 1024;
    if n > limit {
        return Err(inst.fail(function, &format!("nvr = {} is implausible for an FMU with {} variables", n, inst.info.variables.len())));
    }
    Ok(std::slice::from_raw_parts(p, n))
}

unsafe fn slice_mut<'a, T>(inst: &mut Instance, function: &str, what: &str, p: *mut T, n: usize) -> Result<&'a mut [T], Status> {
    slice(inst, function, what, p as *const T, n)?;
    if n == 0 {
        return Ok(&mut []);
    }
    Ok(std::slice::from_raw_parts_mut(p, n))
}

macro_rules! tryst {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(s) => return s,
        }
    };
}

// ------------------------------------------------------------------ common functions

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}
const _: b::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}
const _: b::fmi2GetVersionTYPE = Some(fmi2GetVersion);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(c: b::fmi2Component, logging_on: b::fmi2Boolean, n: usize, categories: *const b::fmi2String) -> b::fmi2Status {
    with(c, "fmi2SetDebugLogging", |i| {
        let cats = tryst!(slice(i, "fmi2SetDebugLogging", "categories", categories, n));
        let mut names = Vec::with_capacity(n);
        for &p in cats {
            match str_arg(p) {
                Some(s) => names.push(s),
                None => return i.fail("fmi2SetDebugLogging", "a category is a null pointer or not UTF-8"),
            }
        }
        i.set_debug_logging(logging_on != 0, &names)
    })
}
const _: b::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);

/// `fmi2Instantiate` over the library's `models`: the exported C function is generated in the
/// library's root by [`export_models!`](crate::export_models), so this layer names no model.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate(
    models: &'static [&'static ModelInfo],
    instance_name: b::fmi2String,
    fmu_type: b::fmi2Type,
    guid: b::fmi2String,
    _resource_location: b::fmi2String,
    functions: *const b::fmi2CallbackFunctions,
    _visible: b::fmi2Boolean,
    logging_on: b::fmi2Boolean,
) -> b::fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let cb = &*functions;
        // Without a logger the FMU could not report anything: refuse (FMI 2.0 makes it mandatory).
        let Some(f) = cb.logger else { return std::ptr::null_mut() };
        let name = if instance_name.is_null() { String::new() } else { CStr::from_ptr(instance_name).to_string_lossy().into_owned() };
        let logger = CLogger { f, env: cb.componentEnvironment, name: cstring_lossy(&name) };
        let refuse = |msg: String| {
            logger.log(Status::Error, "logStatusError", &format!("fmi2Instantiate: {}", msg));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is null or empty".into());
        }
        if fmu_type != b::fmi2Type_fmi2CoSimulation {
            return refuse(format!("fmuType = {} is not supported: these FMUs are co-simulation only", fmu_type));
        }
        let Some(guid) = str_arg(guid) else { return refuse("fmuGUID is null or not UTF-8".into()) };
        let info = match select_model(models, guid, library_stem().as_deref()) {
            Ok(m) => m,
            Err(e) => return refuse(e),
        };
        if let Err(e) = info.check_table() {
            return refuse(e);
        }
        register(info, &name, logger, logging_on)
    }));
    match r {
        Ok(c) => c,
        Err(p) => {
            let msg = p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned()).unwrap_or_default();
            if !functions.is_null() {
                if let Some(f) = (*functions).logger {
                    let l = CLogger { f, env: (*functions).componentEnvironment, name: cstring_lossy("") };
                    l.log(Status::Fatal, "logStatusFatal", &format!("fmi2Instantiate: internal failure: {}", msg));
                }
            }
            std::ptr::null_mut()
        }
    }
}

/// Create and register the instance of a selected model.
fn register(info: &'static ModelInfo, name: &str, logger: CLogger, logging_on: b::fmi2Boolean) -> b::fmi2Component {
    let l = Logger::C(Box::new(move |s, cat, msg| logger.log(s, cat, msg)));
    match Instance::new(info, name, l, logging_on != 0) {
        Ok(inst) => {
            let h = Box::into_raw(Box::new(Handle { magic: HANDLE_MAGIC, inst }));
            LIVE_INSTANCES.write().unwrap_or_else(|e| e.into_inner()).insert(h as usize);
            h as b::fmi2Component
        }
        Err(_) => std::ptr::null_mut(),
    }
}

/// Instantiate a model that is not among the exported ones (a Rust-only entry, not exported to
/// C): lets tests drive a test-only model, e.g. one that panics, through the exported
/// functions above. Returns NULL when `functions` has no logger.
#[doc(hidden)]
pub unsafe fn instantiate_model_for_tests(info: &'static ModelInfo, instance_name: &str, functions: *const b::fmi2CallbackFunctions) -> b::fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let Some(f) = (*functions).logger else { return std::ptr::null_mut() };
    let logger = CLogger { f, env: (*functions).componentEnvironment, name: cstring_lossy(instance_name) };
    catch_unwind(AssertUnwindSafe(|| register(info, instance_name, logger, 0))).unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: b::fmi2Component) {
    // Everything, the drop of the instance's FMU states included, runs inside catch_unwind: a
    // panicking drop (of a model that failed with fmi2Fatal, say) must not unwind into the host.
    let _ = catch_unwind(AssertUnwindSafe(|| free_instance(c)));
}
const _: b::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);

unsafe fn free_instance(c: b::fmi2Component) {
    let h = c as *mut Handle;
    if !instance_is_live(h) || (*h).magic != HANDLE_MAGIC {
        return;
    }
    {
        let mut live = LIVE_INSTANCES.write().unwrap_or_else(|e| e.into_inner());
        live.remove(&(h as usize));
        if live.is_empty() {
            drop(std::mem::take(&mut *live)); // see drop_state
        }
    }
    let owned: Vec<usize> = {
        let states = LIVE_STATES.read().unwrap_or_else(|e| e.into_inner());
        states.iter().filter(|(_, &owner)| owner == h as usize).map(|(&s, _)| s).collect()
    };
    for s in owned {
        drop_state(s as *mut Saved);
    }
    (*h).magic = 0;
    drop(Box::from_raw(h));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(c: b::fmi2Component, tolerance_defined: b::fmi2Boolean, tolerance: b::fmi2Real, start: b::fmi2Real, stop_defined: b::fmi2Boolean, stop: b::fmi2Real) -> b::fmi2Status {
    with(c, "fmi2SetupExperiment", |i| {
        i.setup_experiment(if tolerance_defined != 0 { Some(tolerance) } else { None }, start, if stop_defined != 0 { Some(stop) } else { None })
    })
}
const _: b::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: b::fmi2Component) -> b::fmi2Status {
    with(c, "fmi2EnterInitializationMode", |i| i.enter_initialization_mode())
}
const _: b::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: b::fmi2Component) -> b::fmi2Status {
    with(c, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())
}
const _: b::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: b::fmi2Component) -> b::fmi2Status {
    with(c, "fmi2Terminate", |i| i.terminate())
}
const _: b::fmi2TerminateTYPE = Some(fmi2Terminate);

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: b::fmi2Component) -> b::fmi2Status {
    with(c, "fmi2Reset", |i| i.reset())
}
const _: b::fmi2ResetTYPE = Some(fmi2Reset);

// ------------------------------------------------------------------ get / set

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *mut b::fmi2Real) -> b::fmi2Status {
    with(c, "fmi2GetReal", |i| {
        let vrs = tryst!(slice(i, "fmi2GetReal", "vr", vr, n));
        let out = tryst!(slice_mut(i, "fmi2GetReal", "value", value, n));
        i.get_real(vrs, out)
    })
}
const _: b::fmi2GetRealTYPE = Some(fmi2GetReal);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *mut b::fmi2Integer) -> b::fmi2Status {
    with(c, "fmi2GetInteger", |i| {
        let vrs = tryst!(slice(i, "fmi2GetInteger", "vr", vr, n));
        let out = tryst!(slice_mut(i, "fmi2GetInteger", "value", value, n));
        i.get_integer(vrs, out)
    })
}
const _: b::fmi2GetIntegerTYPE = Some(fmi2GetInteger);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *mut b::fmi2Boolean) -> b::fmi2Status {
    with(c, "fmi2GetBoolean", |i| {
        let vrs = tryst!(slice(i, "fmi2GetBoolean", "vr", vr, n));
        let out = tryst!(slice_mut(i, "fmi2GetBoolean", "value", value, n));
        let mut tmp = vec![false; n];
        let s = i.get_boolean(vrs, &mut tmp);
        if s <= Status::Warning {
            for (o, t) in out.iter_mut().zip(tmp) {
                *o = t as b::fmi2Boolean;
            }
        }
        s
    })
}
const _: b::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *mut b::fmi2String) -> b::fmi2Status {
    with(c, "fmi2GetString", |i| {
        let vrs = tryst!(slice(i, "fmi2GetString", "vr", vr, n));
        let out = tryst!(slice_mut(i, "fmi2GetString", "value", value, n));
        let strings = tryst!(i.get_string(vrs));
        i.string_cache = strings.iter().map(|s| cstring_lossy(s)).collect();
        for (o, s) in out.iter_mut().zip(&i.string_cache) {
            *o = s.as_ptr();
        }
        Status::Ok
    })
}
const _: b::fmi2GetStringTYPE = Some(fmi2GetString);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *const b::fmi2Real) -> b::fmi2Status {
    with(c, "fmi2SetReal", |i| {
        let vrs = tryst!(slice(i, "fmi2SetReal", "vr", vr, n));
        let vals = tryst!(slice(i, "fmi2SetReal", "value", value, n));
        i.set_real(vrs, vals)
    })
}
const _: b::fmi2SetRealTYPE = Some(fmi2SetReal);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *const b::fmi2Integer) -> b::fmi2Status {
    with(c, "fmi2SetInteger", |i| {
        let vrs = tryst!(slice(i, "fmi2SetInteger", "vr", vr, n));
        let vals = tryst!(slice(i, "fmi2SetInteger", "value", value, n));
        i.set_integer(vrs, vals)
    })
}
const _: b::fmi2SetIntegerTYPE = Some(fmi2SetInteger);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *const b::fmi2Boolean) -> b::fmi2Status {
    with(c, "fmi2SetBoolean", |i| {
        let vrs = tryst!(slice(i, "fmi2SetBoolean", "vr", vr, n));
        let vals = tryst!(slice(i, "fmi2SetBoolean", "value", value, n));
        let vals: Vec<bool> = vals.iter().map(|&x| x != 0).collect();
        i.set_boolean(vrs, &vals)
    })
}
const _: b::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, value: *const b::fmi2String) -> b::fmi2Status {
    with(c, "fmi2SetString", |i| {
        let vrs = tryst!(slice(i, "fmi2SetString", "vr", vr, n));
        let vals = tryst!(slice(i, "fmi2SetString", "value", value, n));
        let mut strs = Vec::with_capacity(n);
        for (k, &p) in vals.iter().enumerate() {
            if p.is_null() {
                return i.fail("fmi2SetString", &format!("value[{}] is a null pointer", k));
            }
            match CStr::from_ptr(p).to_str() {
                Ok(s) => strs.push(s),
                Err(_) => return i.fail("fmi2SetString", &format!("value[{}] is not valid UTF-8", k)),
            }
        }
        i.set_string(vrs, &strs)
    })
}
const _: b::fmi2SetStringTYPE = Some(fmi2SetString);

// ------------------------------------------------------------------ FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: b::fmi2Component, state: *mut b::fmi2FMUstate) -> b::fmi2Status {
    with(c, "fmi2GetFMUstate", |i| {
        if state.is_null() {
            return i.fail("fmi2GetFMUstate", "FMUstate is a null pointer");
        }
        let bytes = tryst!(i.serialize("fmi2GetFMUstate"));
        let existing = *state as *mut Saved;
        if state_is_live(existing) && (*existing).magic == STATE_MAGIC {
            (*existing).state.bytes = bytes;
        } else {
            *state = new_state(c, bytes);
        }
        Status::Ok
    })
}
const _: b::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);

unsafe fn saved<'a>(i: &mut Instance, function: &str, state: b::fmi2FMUstate) -> Result<&'a Saved, Status> {
    let s = state as *const Saved;
    if s.is_null() {
        return Err(i.fail(function, "FMUstate is a null pointer"));
    }
    if !state_is_live(s) || (*s).magic != STATE_MAGIC {
        return Err(i.fail(function, "FMUstate was not created by fmi2GetFMUstate of this library (or was freed)"));
    }
    Ok(&*s)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: b::fmi2Component, state: b::fmi2FMUstate) -> b::fmi2Status {
    with(c, "fmi2SetFMUstate", |i| {
        let s = tryst!(saved(i, "fmi2SetFMUstate", state));
        let bytes = s.state.bytes.clone();
        i.deserialize("fmi2SetFMUstate", &bytes)
    })
}
const _: b::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: b::fmi2Component, state: *mut b::fmi2FMUstate) -> b::fmi2Status {
    with(c, "fmi2FreeFMUstate", |i| {
        if state.is_null() {
            return i.fail("fmi2FreeFMUstate", "FMUstate is a null pointer");
        }
        let s = *state as *mut Saved;
        if s.is_null() {
            return Status::Ok; // freeing nothing is allowed
        }
        if !state_is_live(s) || (*s).magic != STATE_MAGIC {
            return i.fail("fmi2FreeFMUstate", "FMUstate was not created by fmi2GetFMUstate of this library (or was freed)");
        }
        drop_state(s);
        *state = std::ptr::null_mut();
        Status::Ok
    })
}
const _: b::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: b::fmi2Component, state: b::fmi2FMUstate, size: *mut usize) -> b::fmi2Status {
    with(c, "fmi2SerializedFMUstateSize", |i| {
        if size.is_null() {
            return i.fail("fmi2SerializedFMUstateSize", "size is a null pointer");
        }
        let s = tryst!(saved(i, "fmi2SerializedFMUstateSize", state));
        *size = s.state.bytes.len();
        Status::Ok
    })
}
const _: b::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(c: b::fmi2Component, state: b::fmi2FMUstate, out: *mut b::fmi2Byte, size: usize) -> b::fmi2Status {
    with(c, "fmi2SerializeFMUstate", |i| {
        let s = tryst!(saved(i, "fmi2SerializeFMUstate", state));
        let n = s.state.bytes.len();
        if out.is_null() {
            return i.fail("fmi2SerializeFMUstate", "serializedState is a null pointer");
        }
        if size < n {
            return i.fail("fmi2SerializeFMUstate", &format!("buffer of {} bytes is smaller than the state ({} bytes)", size, n));
        }
        std::ptr::copy_nonoverlapping(s.state.bytes.as_ptr(), out as *mut u8, n);
        Status::Ok
    })
}
const _: b::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: b::fmi2Component, data: *const b::fmi2Byte, size: usize, state: *mut b::fmi2FMUstate) -> b::fmi2Status {
    with(c, "fmi2DeSerializeFMUstate", |i| {
        if data.is_null() || state.is_null() {
            return i.fail("fmi2DeSerializeFMUstate", "serializedState or FMUstate is a null pointer");
        }
        if let Err(s) = i.check_fmu_state_call("fmi2DeSerializeFMUstate") {
            return s;
        }
        // Bound the size before reading: a wrong `size` must not make us read (or copy)
        // gigabytes beyond the host's buffer, and from_raw_parts needs size <= isize::MAX.
        if size > MAX_STATE_BYTES {
            return i.fail("fmi2DeSerializeFMUstate", &format!("size = {} bytes is larger than any state of this FMU can be (at most {} bytes)", size, MAX_STATE_BYTES));
        }
        let bytes = std::slice::from_raw_parts(data as *const u8, size).to_vec();
        if let Err(e) = i.validate_state(&bytes) {
            return i.fail("fmi2DeSerializeFMUstate", &e);
        }
        let existing = *state as *mut Saved;
        if state_is_live(existing) && (*existing).magic == STATE_MAGIC {
            (*existing).state.bytes = bytes;
        } else {
            *state = new_state(c, bytes);
        }
        Status::Ok
    })
}
const _: b::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);

// ------------------------------------------------------------------ derivatives

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: b::fmi2Component,
    unknown: *const b::fmi2ValueReference,
    n_unknown: usize,
    known: *const b::fmi2ValueReference,
    n_known: usize,
    dv_known: *const b::fmi2Real,
    dv_unknown: *mut b::fmi2Real,
) -> b::fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    with(c, F, |i| {
        let u = tryst!(slice(i, F, "vUnknown_ref", unknown, n_unknown));
        let k = tryst!(slice(i, F, "vKnown_ref", known, n_known));
        let dk = tryst!(slice(i, F, "dvKnown", dv_known, n_known));
        let du = tryst!(slice_mut(i, F, "dvUnknown", dv_unknown, n_unknown));
        i.get_directional_derivative(u, k, dk, du)
    })
}
const _: b::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, order: *const b::fmi2Integer, value: *const b::fmi2Real) -> b::fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    with(c, F, |i| {
        let vrs = tryst!(slice(i, F, "vr", vr, n));
        let ord = tryst!(slice(i, F, "order", order, n));
        let vals = tryst!(slice(i, F, "value", value, n));
        i.set_real_input_derivatives(vrs, ord, vals)
    })
}
const _: b::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: b::fmi2Component, vr: *const b::fmi2ValueReference, n: usize, order: *const b::fmi2Integer, value: *mut b::fmi2Real) -> b::fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    with(c, F, |i| {
        let vrs = tryst!(slice(i, F, "vr", vr, n));
        let ord = tryst!(slice(i, F, "order", order, n));
        let out = tryst!(slice_mut(i, F, "value", value, n));
        i.get_real_output_derivatives(vrs, ord, out)
    })
}
const _: b::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);

// ------------------------------------------------------------------ stepping and status

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(c: b::fmi2Component, t: b::fmi2Real, h: b::fmi2Real, _no_set_prior: b::fmi2Boolean) -> b::fmi2Status {
    with(c, "fmi2DoStep", |i| i.do_step(t, h))
}
const _: b::fmi2DoStepTYPE = Some(fmi2DoStep);

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: b::fmi2Component) -> b::fmi2Status {
    with(c, "fmi2CancelStep", |i| i.unsupported("fmi2CancelStep", mask::CANCEL_STEP, "no asynchronous step to cancel"))
}
const _: b::fmi2CancelStepTYPE = Some(fmi2CancelStep);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: b::fmi2Component, kind: b::fmi2StatusKind, value: *mut b::fmi2Status) -> b::fmi2Status {
    with(c, "fmi2GetStatus", |i| {
        tryst!(i.check_status_call("fmi2GetStatus"));
        if value.is_null() {
            return i.fail("fmi2GetStatus", "value is a null pointer");
        }
        let _ = kind;
        // fmi2DoStepStatus is only defined after fmi2Pending, which is never returned.
        Status::Discard
    })
}
const _: b::fmi2GetStatusTYPE = Some(fmi2GetStatus);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: b::fmi2Component, kind: b::fmi2StatusKind, value: *mut b::fmi2Real) -> b::fmi2Status {
    with(c, "fmi2GetRealStatus", |i| {
        if value.is_null() {
            return i.fail("fmi2GetRealStatus", "value is a null pointer");
        }
        if kind != b::fmi2StatusKind_fmi2LastSuccessfulTime {
            tryst!(i.check_status_call("fmi2GetRealStatus"));
            return Status::Discard;
        }
        *value = tryst!(i.last_successful_time());
        Status::Ok
    })
}
const _: b::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: b::fmi2Component, _kind: b::fmi2StatusKind, value: *mut b::fmi2Integer) -> b::fmi2Status {
    with(c, "fmi2GetIntegerStatus", |i| {
        tryst!(i.check_status_call("fmi2GetIntegerStatus"));
        if value.is_null() {
            return i.fail("fmi2GetIntegerStatus", "value is a null pointer");
        }
        Status::Discard
    })
}
const _: b::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: b::fmi2Component, kind: b::fmi2StatusKind, value: *mut b::fmi2Boolean) -> b::fmi2Status {
    with(c, "fmi2GetBooleanStatus", |i| {
        tryst!(i.check_status_call("fmi2GetBooleanStatus"));
        if value.is_null() {
            return i.fail("fmi2GetBooleanStatus", "value is a null pointer");
        }
        if kind == b::fmi2StatusKind_fmi2Terminated {
            *value = 0; // the FMU never asks to end the simulation
            return Status::Ok;
        }
        Status::Discard
    })
}
const _: b::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: b::fmi2Component, _kind: b::fmi2StatusKind, value: *mut b::fmi2String) -> b::fmi2Status {
    with(c, "fmi2GetStringStatus", |i| {
        tryst!(i.check_status_call("fmi2GetStringStatus"));
        if value.is_null() {
            return i.fail("fmi2GetStringStatus", "value is a null pointer");
        }
        Status::Discard
    })
}
const _: b::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
