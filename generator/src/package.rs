//! Writing a package folder: the modules (one per file), `<name>.f`, a FuseSoC CAPI2
//! `<name>.core` (rtl and tb filesets, sim and lint targets; from `templates/package/core.tera`), `params.json`, and the
//! testbench under `tb/`. The folder is built beside the target and renamed into place.

use std::path::Path;

use anyhow::{Context, Result};

use crate::emit::{Emitter, GeneratedFile};

/// The FuseSoC CAPI2 description of a package.
const CORE_TEMPLATE: &str = include_str!("../templates/package/core.tera");

/// Every file of a package, in a fixed order.
pub fn package_files(e: &dyn Emitter, tb: (&str, &str), defines: &[(&str, String)]) -> Result<Vec<GeneratedFile>> {
    let name = e.name();
    let modules = e.modules()?;
    let params = e.params_json()?;
    let kind = params.get("core").and_then(|v| v.as_str()).unwrap_or("core").to_string();
    let what = match kind.as_str() {
        "cordic" => "3D CORDIC",
        "cascade" => "3D rotation by a 2D-CORDIC cascade (the baseline)",
        "vinterp" => "CORDIC vector interpolator",
        "texture" => "dual bilinear texture filter",
        _ => "core",
    };
    let mut files = modules.clone();
    let f_list: String = modules.iter().map(|m| format!("{}\n", m.path)).collect();
    files.push(GeneratedFile { path: format!("{name}.f"), contents: f_list });
    let mut ctx = tera::Context::new();
    ctx.insert("generator", crate::emit::GENERATOR);
    ctx.insert("kind", &kind);
    ctx.insert("name", name);
    ctx.insert("version", env!("CARGO_PKG_VERSION"));
    ctx.insert("what", what);
    ctx.insert("modules", &modules.iter().map(|m| m.path.as_str()).collect::<Vec<_>>());
    ctx.insert("tb", tb.0);
    ctx.insert("defines", defines);
    let t = crate::emit::templates(&[("core", CORE_TEMPLATE)])?;
    let core = crate::emit::render(&t, "core", &ctx)?;
    files.push(GeneratedFile { path: format!("{name}.core"), contents: core });
    let mut params = serde_json::to_string_pretty(&params)?;
    params.push('\n');
    files.push(GeneratedFile { path: "params.json".into(), contents: params });
    files.push(GeneratedFile { path: format!("tb/{}", tb.0), contents: tb.1.to_string() });
    Ok(files)
}

/// Every file of a package with the testbench its `params.json` calls for.
pub fn package_with_testbench(e: &dyn Emitter) -> Result<Vec<GeneratedFile>> {
    let tb = testbench::sim::testbench_for(&e.params_json()?)?;
    let defines: Vec<(&str, String)> = tb.defines.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    package_files(e, (tb.file_name, tb.source), &defines)
}

/// Write files into `dir`, replacing it whole.
/// May a package be written into `dir`, replacing what it holds? Yes when `dir` does not
/// exist, is an empty folder, or is a package agr wrote (a `params.json` whose `generator`
/// is agr's, beside the `.core` of the package it names); anything else (a folder with other
/// files, a file, a device) only with `force`. The error names the folder and the way out.
pub fn check_out_dir(dir: &Path, force: bool) -> Result<()> {
    if force {
        return Ok(());
    }
    let meta = match std::fs::symlink_metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", dir.display())),
        Ok(m) => m,
    };
    let refuse = |what: &str| anyhow::anyhow!("invalid parameter `out`: {} {what}; agr writes a package only into a missing or empty folder or one it wrote before (give --force to replace it)", dir.display());
    if meta.file_type().is_symlink() {
        return Err(refuse("is a symbolic link"));
    }
    if !meta.is_dir() {
        return Err(refuse("is not a folder"));
    }
    let mut entries = std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))?;
    if entries.next().is_none() {
        return Ok(());
    }
    if is_agr_package(dir) {
        Ok(())
    } else {
        Err(refuse("holds files that are not a package agr wrote"))
    }
}

/// A folder agr wrote: its `params.json` names agr as the generator and the `.core` of the
/// package it names is beside it.
fn is_agr_package(dir: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("params.json")) else { return false };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else { return false };
    let by_agr = v.get("generator").and_then(|g| g.as_str()).is_some_and(|g| g.starts_with("agr "));
    let core = v.get("name").and_then(|n| n.as_str()).map(|n| dir.join(format!("{n}.core")));
    by_agr && core.is_some_and(|c| c.is_file())
}

pub fn write_package(dir: &Path, files: &[GeneratedFile]) -> Result<()> {
    testbench::files::replace_dir(dir, |tmp| {
        for f in files {
            let p = tmp.join(&f.path);
            if let Some(parent) = p.parent() {
                std::fs::create_dir_all(parent).with_context(|| format!("creating {}", dir.join(&f.path).parent().unwrap_or(dir).display()))?;
            }
            std::fs::write(&p, &f.contents).with_context(|| format!("writing {}", dir.join(&f.path).display()))?;
        }
        Ok(())
    })
}
