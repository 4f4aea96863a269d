//! Build script: restrict the symbols exported by the FMU shared library to the FMI 2.0 API.
//!
//! A Rust cdylib exports every `#[no_mangle]` function of every linked crate; the `fmi` crate
//! links `fmi-sys`, whose logger helpers would otherwise leak into the FMU. The version script
//! keeps exactly the `fmi2*` functions global.

use std::io::Write;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=DEBUG");
    // Release builds without debug info: strip the symbol table of the FMU library as well
    // (profile `strip = "debuginfo"` keeps it; the `profiling` profile has debug info and keeps it).
    if std::env::var("DEBUG").as_deref() == Ok("false") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--strip-all");
    }
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap());
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if target_os == "linux" {
        let script = out.join("fmi2_exports.map");
        let mut f = std::fs::File::create(&script).unwrap();
        writeln!(f, "{{\n  global: fmi2*;\n  local: *;\n}};").unwrap();
        println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={}", script.display());
        // rustc's own version script lists every `#[no_mangle]` function of every linked crate
        // as global (fmi-sys's `callback_log`), and the linker takes the union of both scripts.
        // Symbols that come from dependency archives (rlibs, C static libraries) are hidden here;
        // this crate's own objects (the fmi2* functions) are not archives and stay exported.
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    } else if target_os == "windows" && std::env::var("CARGO_CFG_TARGET_ENV").as_deref() == Ok("gnu") {
        // rustc's own .def file exports every `#[no_mangle]` function of every linked crate:
        // scripts/mingw-link.sh (the linker, .cargo/config.toml) drops fmi-sys's callback_log.
        // no libgcc_s / libwinpthread DLL beside the FMU: link the GNU runtime statically
        println!("cargo:rustc-cdylib-link-arg=-static-libgcc");
    }
}
