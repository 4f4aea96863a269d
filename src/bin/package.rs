//! `cargo run --release --bin package [-- --update-xml] [--out DIR]`
//!
//! Writes `dist/<modelName>.fmu` for every model in the crate, with the shared library built
//! alongside this binary. `--update-xml` also refreshes the committed `modelDescription/`
//! files (a test fails when they are stale).

use crane_fmu::fmi::xml::model_description;
use crane_fmu::models::ALL;
use crane_fmu::package::write_fmu;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let update_xml = args.iter().any(|a| a == "--update-xml");
    let out = args.iter().position(|a| a == "--out").and_then(|i| args.get(i + 1)).map(PathBuf::from).unwrap_or_else(|| PathBuf::from("dist"));
    let exe = std::env::current_exe().expect("own path");
    let dir = exe.parent().expect("target dir");
    let lib_name = if cfg!(target_os = "windows") { "crane_fmu.dll" } else if cfg!(target_os = "macos") { "libcrane_fmu.dylib" } else { "libcrane_fmu.so" };
    let lib = dir.join(lib_name);
    // `cargo run --bin package` builds the rlib this binary links, not the cdylib: build it.
    if !args.iter().any(|a| a == "--no-build") {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let release = dir.file_name().map(|n| n == "release").unwrap_or(false);
        let mut cmd = std::process::Command::new(cargo);
        cmd.args(["build", "--lib"]);
        if release {
            cmd.arg("--release");
        }
        match cmd.status() {
            Ok(s) if s.success() => {}
            other => {
                eprintln!("error: building the FMU library failed: {:?}", other);
                std::process::exit(1);
            }
        }
    }
    if !lib.exists() {
        eprintln!("error: {} not found; build the library first (cargo build --release)", lib.display());
        std::process::exit(1);
    }
    for m in ALL {
        let p = write_fmu(m, &lib, &out).unwrap_or_else(|e| {
            eprintln!("error: writing {}: {}", m.model_name, e);
            std::process::exit(1)
        });
        println!("{}  ({} variables, GUID {})", p.display(), m.variables.len(), m.guid());
        if update_xml {
            let x = PathBuf::from("modelDescription").join(format!("{}.xml", m.model_name));
            std::fs::create_dir_all("modelDescription").unwrap();
            std::fs::write(&x, model_description(m)).unwrap();
            println!("  updated {}", x.display());
        }
    }
}
