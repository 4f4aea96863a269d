//! The FMU shared library exports exactly the FMI 2.0 co-simulation API (common and
//! co-simulation functions of fmi2Functions.h) and nothing else: build.rs's version script and
//! `--exclude-libs` keep dependency symbols (fmi-sys's `callback_log`) local.
//! Checked with `nm -D --defined-only` on the cdylib cargo built next to this test.

const FMI2_CS_API: &[&str] = &[
    "fmi2CancelStep", "fmi2DeSerializeFMUstate", "fmi2DoStep", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode",
    "fmi2FreeFMUstate", "fmi2FreeInstance", "fmi2GetBoolean", "fmi2GetBooleanStatus", "fmi2GetDirectionalDerivative",
    "fmi2GetFMUstate", "fmi2GetInteger", "fmi2GetIntegerStatus", "fmi2GetReal", "fmi2GetRealOutputDerivatives",
    "fmi2GetRealStatus", "fmi2GetStatus", "fmi2GetString", "fmi2GetStringStatus", "fmi2GetTypesPlatform", "fmi2GetVersion",
    "fmi2Instantiate", "fmi2Reset", "fmi2SerializeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SetBoolean",
    "fmi2SetDebugLogging", "fmi2SetFMUstate", "fmi2SetInteger", "fmi2SetReal", "fmi2SetRealInputDerivatives",
    "fmi2SetString", "fmi2SetupExperiment", "fmi2Terminate",
];

#[test]
#[cfg(target_os = "linux")]
fn shared_library_exports_exactly_the_fmi2_cs_api() {
    // `cargo test` builds the cdylib next to this test, target/<profile>/deps/libcrane_fmu.so
    // (`cargo build` also copies it up to target/<profile>/; a fresh clone has only the deps one)
    let deps = std::env::current_exe().unwrap().parent().unwrap().to_path_buf();
    let lib = [deps.join("libcrane_fmu.so"), deps.parent().unwrap().join("libcrane_fmu.so")].into_iter().find(|p| p.exists());
    let lib = lib.unwrap_or_else(|| panic!("libcrane_fmu.so not built in {} or its parent", deps.display()));
    let out = std::process::Command::new("nm").args(["-D", "--defined-only"]).arg(&lib).output().expect("nm (binutils) is needed");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    // lines: "<address> <type> <name>"; keep code and data symbols (not the version node)
    let mut names: Vec<&str> = text.lines().filter_map(|l| l.split_whitespace().nth(2)).filter(|n| !n.starts_with("FMI2")).collect();
    names.sort();
    let mut want = FMI2_CS_API.to_vec();
    want.sort();
    assert_eq!(names, want, "exported symbols of {}", lib.display());
}
