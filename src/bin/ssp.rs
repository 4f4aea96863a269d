//! `cargo run --release --bin ssp [-- --fmus DIR] [--out DIR]`
//!
//! Writes `dist/<System>.ssp` (SSP 1.0) for every seed system of the crate: the `.ssd`
//! generated from the FMUs' variable tables, one `.ssv` per scenario, and the FMUs of
//! `dist/` (`cargo run --release --bin package` writes them) under `resources/`.

use crane_fmu::ssp::{systems, write_ssp};
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str, default: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(PathBuf::from).unwrap_or_else(|| PathBuf::from(default));
    let fmus = arg("--fmus", "dist");
    let out = arg("--out", "dist");
    for sys in systems() {
        match write_ssp(&sys, &fmus, &out) {
            Ok(p) => println!("{}  ({} components, {} connections, {} parameter sets: {})", p.display(), sys.components.len(), sys.connections().len(), sys.scenarios.len(), sys.scenarios.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")),
            Err(e) => {
                eprintln!("error: {}: {}", sys.name, e);
                std::process::exit(1);
            }
        }
    }
}
