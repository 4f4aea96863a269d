//! Packaging: `modelDescription.xml`, documentation and the `.fmu` archive (zip crate).

use crate::fmi::model::ModelInfo;
use crate::fmi::vars::{Causality, Start};
use crate::fmi::xml::{fmt_real, model_description};
use std::io::Write;
use std::path::Path;

/// FMI 2.0 platform folder of the host this was built for.
pub fn platform_folder() -> &'static str {
    if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
        "linux64"
    } else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
        "win64"
    } else if cfg!(target_os = "macos") {
        "darwin64"
    } else {
        "unknown"
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `documentation/index.html`: what a run alone shows, the source of the equations, the
/// variables with units.
pub fn documentation_html(m: &ModelInfo) -> String {
    let mut h = String::new();
    h.push_str(&format!("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}td,th{{border:1px solid #ccc;padding:2px 6px}}table{{border-collapse:collapse}}</style></head><body>\n<h1>{0}</h1>\n<p>{1}</p>\n<p><b>Source:</b> {2}</p>\n<p>GUID {3}, model identifier <code>{4}</code>. FMI 2.0 co-simulation. All values SI; display units in the XML.</p>\n<h2>Run alone</h2>\n<p>Default experiment, inputs at their start values: {5}</p>\n<p>The equations are documented with the model's source code and in the project's documentation pages (see Source above); they are not copied here.</p>\n<h2>Variables</h2>\n<table><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>display</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n",
        esc(m.model_name), esc(m.description), esc(m.source), m.guid(), m.identifier, esc(m.run_alone)));
    for v in m.variables {
        let start = match v.start {
            Start::Real(x) => fmt_real(x),
            Start::Integer(x) => x.to_string(),
            Start::Boolean(x) => x.to_string(),
            Start::String(s) => esc(s),
            Start::None => String::new(),
        };
        let opt = |x: Option<f64>| x.map(fmt_real).unwrap_or_default();
        let mut min = opt(v.min);
        if v.min_exclusive {
            min = format!("&gt; {}", min);
        }
        let deps: Vec<&str> = v.depends_on.iter().map(|d| m.variables[*d as usize].name).collect();
        let desc = if v.causality == Causality::Output && !deps.is_empty() { format!("{} (direct feedthrough from {})", esc(v.description), deps.join(", ")) } else { esc(v.description) };
        h.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.vr, v.name, v.causality, v.variability, v.unit, v.display_unit, start, min, opt(v.max), desc
        ));
    }
    h.push_str("</table>\n</body></html>\n");
    h
}

/// File extension of an FMI 2.0 platform folder's shared libraries.
pub fn library_extension(platform: &str) -> &'static str {
    match platform {
        "win64" | "win32" => "dll",
        "darwin64" => "dylib",
        _ => "so",
    }
}

/// Write `<out_dir>/<modelName>.fmu` with one shared library per platform:
/// `(platform folder, library file)`, stored as `binaries/<platform>/<modelIdentifier>.<ext>`.
pub fn write_fmu(m: &ModelInfo, libraries: &[(&str, &Path)], out_dir: &Path) -> std::io::Result<std::path::PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{}.fmu", m.model_name));
    let file = std::fs::File::create(&path)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", opts)?;
    zip.write_all(model_description(m).as_bytes())?;
    for (platform, library) in libraries {
        zip.start_file(format!("binaries/{}/{}.{}", platform, m.identifier, library_extension(platform)), opts.unix_permissions(0o755))?;
        zip.write_all(&std::fs::read(library)?)?;
    }
    zip.start_file("documentation/index.html", opts)?;
    zip.write_all(documentation_html(m).as_bytes())?;
    zip.finish()?;
    Ok(path)
}
