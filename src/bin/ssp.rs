//! `cargo run --release --bin ssp [-- --fmus DIR] [--out DIR]`
//!
//! Writes `dist/<System>.ssp` (SSP 1.0) for every seed system of the crate: `SystemStructure.ssd`
//! (nominal parameter set bound) and one SSP variant `<set>.ssd` per other set, generated from the
//! FMUs' variable tables; the parameter sets (`resources/<set>.ssv` for the whole system,
//! `resources/<component>/<set>.ssv` per component, the ones the `.ssd` files bind); and the FMUs
//! of `dist/` (`cargo run --release --bin package` writes them) under `resources/`.

use crane_fmu::ssp::{systems, write_ssp};
use std::path::PathBuf;

const USAGE: &str = "usage: cargo run --release --bin ssp -- [OPTIONS]

Writes OUT/<System>.ssp (SSP 1.0) for every seed system, with the FMUs taken from FMUS/.

options:
  --fmus DIR   folder of the packaged .fmu files (default: dist)
  --out DIR    output folder (default: dist)
  -h, --help   print this help and exit";

fn main() {
    let mut fmus = PathBuf::from("dist");
    let mut out = PathBuf::from("dist");
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let target = match a.as_str() {
            "-h" | "--help" => {
                println!("{}", USAGE);
                return;
            }
            "--fmus" => &mut fmus,
            "--out" => &mut out,
            other => {
                eprintln!("error: unknown argument {:?}\n\n{}", other, USAGE);
                std::process::exit(2);
            }
        };
        match it.next() {
            Some(v) => *target = PathBuf::from(v),
            None => {
                eprintln!("error: {} needs a folder\n\n{}", a, USAGE);
                std::process::exit(2);
            }
        }
    }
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
