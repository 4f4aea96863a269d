//! Command lines of the packager and the SSP writer (issue 18): `--help` prints the usage and
//! does nothing else, an unknown argument is an error (exit status 2), and `--update-xml` reports
//! only the files it changed.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("crane_fmu_cli_{}_{}", name, std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn help_prints_usage_and_writes_nothing() {
    for (exe, what) in [(env!("CARGO_BIN_EXE_package"), "--host-only"), (env!("CARGO_BIN_EXE_ssp"), "--fmus")] {
        let dir = scratch("help");
        let out = dir.join("out");
        let o = Command::new(exe).args(["--help", "--out"]).arg(&out).current_dir(&dir).output().unwrap();
        assert!(o.status.success(), "{}: {:?}", exe, o);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.starts_with("usage:") && text.contains(what), "{}: {}", exe, text);
        assert!(!out.exists() && std::fs::read_dir(&dir).unwrap().count() == 0, "{}: --help wrote files", exe);
    }
}

#[test]
fn unknown_arguments_are_errors() {
    for exe in [env!("CARGO_BIN_EXE_package"), env!("CARGO_BIN_EXE_ssp")] {
        let dir = scratch("unknown");
        let o = Command::new(exe).args(["--no-such-flag"]).current_dir(&dir).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{}: {:?}", exe, o);
        assert!(String::from_utf8_lossy(&o.stderr).contains("unknown argument \"--no-such-flag\""));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "{}: an error wrote files", exe);
    }
}

#[test]
fn update_xml_reports_only_the_files_it_changed() {
    // packages the library that `cargo build --release` built (run-tests.sh builds it first)
    let lib = std::path::Path::new(env!("CARGO_BIN_EXE_package")).with_file_name(format!("{}crane_fmu.{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_EXTENSION));
    assert!(lib.exists(), "{} is missing: run `cargo build --release` before this test (./run-tests.sh does)", lib.display());
    let dir = scratch("xml");
    let run = || {
        let o = Command::new(env!("CARGO_BIN_EXE_package")).args(["--host-only", "--no-build", "--update-xml", "--out", "dist"]).current_dir(&dir).output().unwrap();
        assert!(o.status.success(), "{:?}", o);
        String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.trim_start().starts_with("updated ")).map(|l| l.trim().to_string()).collect::<Vec<_>>()
    };
    // fresh folder: every file is new
    let first = run();
    assert_eq!(first.len(), crane_fmu::models::ALL.len(), "{:?}", first);
    // one file changed by hand: only that one is reported and rewritten
    let stale = dir.join("modelDescription/PassThrough.xml");
    std::fs::write(&stale, "stale").unwrap();
    assert_eq!(run(), vec!["updated modelDescription/PassThrough.xml".to_string()]);
    assert_ne!(std::fs::read_to_string(&stale).unwrap(), "stale");
    assert!(run().is_empty());
}
