//! `cargo run --release --bin package [-- --host-only] [--update-xml] [--no-build] [--out DIR]`
//!
//! Writes `dist/<modelName>.fmu` for every model in the crate. Each FMU carries
//! `binaries/linux64/<id>.so` and `binaries/win64/<id>.dll`: the host's library is built with
//! `cargo build --lib`, the Windows one cross-compiled (as the cdylib alone, `cargo rustc --crate-type cdylib`) with the `x86_64-pc-windows-gnu` target and
//! MinGW-w64 (`scripts/setup.sh` installs both). `--update-xml` also refreshes the committed
//! `modelDescription/` files (a test fails when they are stale).

use crane_fmu::fmi::xml::model_description;
use crane_fmu::models::ALL;
use crane_fmu::package::{platform_folder, write_fmu};
use std::path::{Path, PathBuf};
use std::process::Command;

const USAGE: &str = "usage: cargo run --release --bin package -- [OPTIONS]

Writes DIR/<modelName>.fmu for every FMU of the crate, with binaries/linux64/<id>.so and
binaries/win64/<id>.dll (cross-compiled for x86_64-pc-windows-gnu with MinGW-w64).

options:
  --host-only     package only the host platform's binary (no cross build)
  --update-xml    also refresh modelDescription/<modelName>.xml (reports the files it changed)
  --no-build      do not run cargo build; use the libraries already built
  --out DIR       output folder (default: dist)
  -h, --help      print this help and exit";

/// The Windows target the packager cross-compiles for.
const WIN_TARGET: &str = "x86_64-pc-windows-gnu";

struct Options {
    host_only: bool,
    update_xml: bool,
    build: bool,
    out: PathBuf,
}

fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options { host_only: false, update_xml: false, build: true, out: PathBuf::from("dist") };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--host-only" => o.host_only = true,
            "--update-xml" => o.update_xml = true,
            "--no-build" => o.build = false,
            "--out" => o.out = PathBuf::from(it.next().ok_or("--out needs a folder")?),
            other => return Err(format!("unknown argument {:?}", other)),
        }
    }
    Ok(Some(o))
}

fn fail(msg: &str) -> ! {
    eprintln!("error: {}", msg);
    std::process::exit(1)
}

fn cargo_build(target: Option<&str>, release: bool) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    // The cross build makes the cdylib alone (`cargo rustc --crate-type cdylib`): built together
    // with the rlib, MinGW's linker keeps every public Rust item of the crate and its dependencies
    // (the import side's zip, zstd, lzma, quick-xml), and the DLL is 5.1 MB instead of 1.7 MB.
    if target.is_some() {
        cmd.args(["rustc", "--lib", "--crate-type", "cdylib"]);
    } else {
        cmd.args(["build", "--lib"]);
    }
    if release {
        cmd.arg("--release");
    }
    if let Some(t) = target {
        cmd.args(["--target", t]);
        // fmi-sys runs bindgen for the target: libclang needs its own headers (mm_malloc.h)
        let var = format!("BINDGEN_EXTRA_CLANG_ARGS_{}", t.replace('-', "_"));
        if std::env::var_os(&var).is_none() {
            if let Some(dir) = clang_resource_dir() {
                cmd.env(var, format!("-resource-dir={}", dir.display()));
            }
        }
    }
    match cmd.status() {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(format!("`cargo {} --lib{}{}` failed ({})", if target.is_some() { "rustc" } else { "build" }, if release { " --release" } else { "" }, target.map(|t| format!(" --target {}", t)).unwrap_or_default(), s)),
        Err(e) => Err(format!("cannot run cargo: {}", e)),
    }
}

/// clang's resource directory (its own headers), from `clang -print-resource-dir` or the newest
/// `/usr/lib/llvm-*/lib/clang/*` that Debian's libclang-dev installs.
fn clang_resource_dir() -> Option<PathBuf> {
    if let Ok(o) = Command::new("clang").arg("-print-resource-dir").output() {
        let p = PathBuf::from(String::from_utf8_lossy(&o.stdout).trim());
        if o.status.success() && p.join("include").is_dir() {
            return Some(p);
        }
    }
    let mut found: Vec<(u32, u32, PathBuf)> = Vec::new();
    for llvm in std::fs::read_dir("/usr/lib").ok()?.flatten() {
        let name = llvm.file_name().to_string_lossy().into_owned();
        let Some(major) = name.strip_prefix("llvm-").and_then(|v| v.parse::<u32>().ok()) else { continue };
        for v in std::fs::read_dir(llvm.path().join("lib/clang")).into_iter().flatten().flatten() {
            let p = v.path();
            if p.join("include/stddef.h").is_file() {
                let minor = v.file_name().to_string_lossy().split('.').next().and_then(|x| x.parse().ok()).unwrap_or(0);
                found.push((major, minor, p));
            }
        }
    }
    found.sort();
    found.pop().map(|(_, _, p)| p)
}

/// Why the win64 library cannot be cross-compiled here, if it cannot.
fn windows_toolchain_missing() -> Option<String> {
    let sysroot = Command::new("rustc").args(["--print", "sysroot"]).output().ok().map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let target_ok = sysroot.map(|s| s.join("lib/rustlib").join(WIN_TARGET).is_dir()).unwrap_or(false);
    let mingw_ok = Command::new(std::env::var("CRANE_FMU_MINGW_GCC").unwrap_or_else(|_| "x86_64-w64-mingw32-gcc".into())).arg("--version").output().map(|o| o.status.success()).unwrap_or(false);
    let mut missing = Vec::new();
    if !target_ok {
        missing.push(format!("the Rust target {} (rustup target add {})", WIN_TARGET, WIN_TARGET));
    }
    if !mingw_ok {
        missing.push("the MinGW-w64 C toolchain x86_64-w64-mingw32-gcc (Debian: apt-get install gcc-mingw-w64-x86-64)".into());
    }
    if missing.is_empty() {
        None
    } else {
        Some(missing.join(" and "))
    }
}

fn host_library(dir: &Path) -> PathBuf {
    let lib_name = if cfg!(target_os = "windows") { "crane_fmu.dll" } else if cfg!(target_os = "macos") { "libcrane_fmu.dylib" } else { "libcrane_fmu.so" };
    dir.join(lib_name)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = match parse(&args) {
        Ok(Some(o)) => o,
        Ok(None) => {
            println!("{}", USAGE);
            return;
        }
        Err(e) => {
            eprintln!("error: {}\n\n{}", e, USAGE);
            std::process::exit(2);
        }
    };
    let exe = std::env::current_exe().expect("own path");
    let dir = exe.parent().expect("target dir").to_path_buf();
    let profile = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "release".into());
    let release = profile == "release";
    let host = platform_folder();
    let cross = !o.host_only && host == "linux64";
    if !o.host_only && host != "linux64" {
        fail(&format!("the win64 cross build is set up for a linux64 host, this is {}; pass --host-only to package {} only", host, host));
    }
    if cross {
        if let Some(why) = windows_toolchain_missing() {
            fail(&format!("cannot build binaries/win64: missing {}. Run scripts/setup.sh, or pass --host-only to package binaries/{} only", why, host));
        }
    }
    // `cargo run --bin package` builds the rlib this binary links, not the cdylib: build it.
    if o.build {
        cargo_build(None, release).unwrap_or_else(|e| fail(&format!("building the FMU library failed: {}", e)));
        if cross {
            cargo_build(Some(WIN_TARGET), release).unwrap_or_else(|e| fail(&format!("cannot build binaries/win64: {}; pass --host-only to package binaries/{} only", e, host)));
        }
    }
    let mut libraries: Vec<(&str, PathBuf)> = vec![(host, host_library(&dir))];
    if cross {
        // target/<profile>/package -> target/x86_64-pc-windows-gnu/<profile>/crane_fmu.dll
        let target_dir = dir.parent().expect("target dir");
        libraries.push(("win64", target_dir.join(WIN_TARGET).join(&profile).join("crane_fmu.dll")));
    }
    for (platform, lib) in &libraries {
        if !lib.exists() {
            fail(&format!("binaries/{}: {} not found; build it first (or drop --no-build)", platform, lib.display()));
        }
    }
    let libs: Vec<(&str, &Path)> = libraries.iter().map(|(p, l)| (*p, l.as_path())).collect();
    for m in ALL {
        let p = write_fmu(m, &libs, &o.out).unwrap_or_else(|e| fail(&format!("writing {}: {}", m.model_name, e)));
        println!("{}  ({} variables, GUID {}, binaries: {})", p.display(), m.variables.len(), m.guid(), libs.iter().map(|(p, _)| *p).collect::<Vec<_>>().join(", "));
        if o.update_xml {
            let x = PathBuf::from("modelDescription").join(format!("{}.xml", m.model_name));
            let new = model_description(m);
            if std::fs::read_to_string(&x).ok().as_deref() != Some(new.as_str()) {
                std::fs::create_dir_all("modelDescription").unwrap_or_else(|e| fail(&format!("modelDescription/: {}", e)));
                std::fs::write(&x, new).unwrap_or_else(|e| fail(&format!("{}: {}", x.display(), e)));
                println!("  updated {}", x.display());
            }
        }
    }
}
