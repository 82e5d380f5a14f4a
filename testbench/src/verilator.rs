//! Building a testbench with Verilator 5: the C++ model generated (`--main --exe --timing`,
//! what `--binary` does without its build step), then compiled by the make file Verilator
//! wrote. About two thirds of that compile is Verilator's runtime library (verilated.o,
//! verilated_timing.o, verilated_threads.o), the same for every testbench built by the same
//! Verilator with the same options: it is compiled once into a cache folder
//! (`$AGR_CACHE_DIR`, else `$XDG_CACHE_HOME/agr`, else `~/.cache/agr`) and copied into each
//! build, which make then takes as up to date. A build uses the cache only when its make
//! files say the same options as the cached build's (the runtime's signature, below);
//! otherwise, or without a cache folder, make compiles the runtime itself.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use anyhow::{Context, Result};
use sha2::{Digest, Sha256};

use crate::tools::run_tool;

/// Verilator's options for a testbench (the model's name is `Vtb`, the binary `sim`).
const OPTIONS: &[&str] = &["--main", "--exe", "--timing", "-O3", "--x-assign", "fast", "--x-initial", "fast", "-Wno-fatal", "--top-module", "tb", "-o", "sim"];
/// make's variables: the model's optimization (the runtime keeps Verilator's -Os).
const MAKE_VARS: &[&str] = &["OPT_FAST=-O2", "OPT_SLOW=-O1"];
/// Make jobs per build.
const MAKE_JOBS: &str = "2";

/// Generate and compile the testbench `tb` of `sources` (with `defines`) into `dir/obj/sim`;
/// the logs go to `dir/build.log` (Verilator) and `dir/make.log` (the compile).
pub fn build(dir: &Path, sources: &[PathBuf], defines: &[(String, String)]) -> Result<()> {
    let obj = dir.join("obj");
    generate(&obj, sources, defines, &dir.join("build.log"))?;
    if let Some(rt) = runtime() {
        seed(&obj, &rt);
    }
    make(&obj, &dir.join("make.log"))
}

fn generate(obj: &Path, sources: &[PathBuf], defines: &[(String, String)], log: &Path) -> Result<()> {
    let mut c = Command::new("verilator");
    c.args(OPTIONS).arg("--Mdir").arg(obj);
    for (k, v) in defines {
        c.arg(format!("-D{k}={v}"));
    }
    c.args(sources);
    run_tool(&mut c, "verilator build", log).map(|_| ())
}

fn make(obj: &Path, log: &Path) -> Result<()> {
    let mut c = Command::new("make");
    c.arg("-C").arg(obj).args(["-f", "Vtb.mk", "-j", MAKE_JOBS]).args(MAKE_VARS);
    run_tool(&mut c, "verilator build (make)", log).map(|_| ())
}

/// What decides the runtime objects of a generated model in `obj`: the top make file (the
/// C++ flags, the model's prefix) and the option lines of the classes make file (timing,
/// tracing, coverage, the runtime files it links), without the model's own class lists.
fn signature(obj: &Path) -> Result<String> {
    let top = std::fs::read_to_string(obj.join("Vtb.mk")).with_context(|| format!("reading {}", obj.join("Vtb.mk").display()))?;
    let classes = std::fs::read_to_string(obj.join("Vtb_classes.mk")).with_context(|| format!("reading {}", obj.join("Vtb_classes.mk").display()))?;
    let mut sig = top;
    // Whether the lines of the list being continued are kept.
    let mut list: Option<bool> = None;
    for line in classes.lines() {
        let l = line.trim();
        let keep = match list {
            Some(k) => k,
            None if l.starts_with('#') => false,
            // A list: keep the runtime's (VM_GLOBAL_*), not the model's classes.
            None => l.split_once("+=").map(|(name, _)| name.trim().starts_with("VM_GLOBAL")).unwrap_or(true),
        };
        if keep && !l.is_empty() {
            sig.push_str(l);
            sig.push('\n');
        }
        list = l.ends_with('\\').then_some(keep);
    }
    Ok(sig)
}

/// The folder holding agr's caches, if there is one to use.
fn cache_root() -> Option<PathBuf> {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    var("AGR_CACHE_DIR").or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("agr"))).or_else(|| var("HOME").map(|h| h.join(".cache").join("agr")))
}

/// The cached runtime's folder (its `obj` holds the objects and the make files they were
/// built from), found or built once per process (other threads wait meanwhile); None when
/// there is no cache folder or the build failed (then each testbench compiles its own
/// runtime, as before).
fn runtime() -> Option<PathBuf> {
    static RUNTIME: OnceLock<Option<PathBuf>> = OnceLock::new();
    RUNTIME.get_or_init(find_or_build_runtime).clone()
}

fn find_or_build_runtime() -> Option<PathBuf> {
    let root = cache_root()?;
    let mut h = Sha256::new();
    h.update(crate::tools::tool_version("verilator"));
    for o in OPTIONS.iter().chain(MAKE_VARS) {
        h.update(o);
        h.update([0]);
    }
    let key: String = h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect();
    let dir = root.join(format!("verilator-runtime-{key}"));
    let done = |d: &Path| d.join("ok").is_file();
    if done(&dir) {
        return Some(dir);
    }
    std::fs::create_dir_all(&root).ok()?;
    // Built beside, then renamed into place: another process may be doing the same.
    let tmp = root.join(format!(".verilator-runtime-{key}.{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let built = (|| -> Result<()> {
        std::fs::create_dir_all(&tmp)?;
        let tb = tmp.join("tb.v");
        // A delay, so that the model uses timing as a testbench does.
        std::fs::write(&tb, "`timescale 1ns / 1ps\nmodule tb;\n    initial #1 $finish;\nendmodule\n")?;
        let obj = tmp.join("obj");
        generate(&obj, &[tb], &[], &tmp.join("build.log"))?;
        make(&obj, &tmp.join("make.log"))?;
        std::fs::write(tmp.join("ok"), "")?;
        Ok(())
    })();
    if built.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
        return None;
    }
    if std::fs::rename(&tmp, &dir).is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    done(&dir).then_some(dir)
}

/// Copy the cached runtime objects into a generated model's `obj` (after Verilator wrote its
/// make files, so that the copies are newer and make keeps them), when its signature is the
/// cache's. Anything that fails leaves the build to compile the runtime itself.
fn seed(obj: &Path, rt: &Path) {
    let cached = rt.join("obj");
    match (signature(obj), signature(&cached)) {
        (Ok(a), Ok(b)) if a == b => {}
        _ => return,
    }
    let Ok(entries) = std::fs::read_dir(&cached) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let n = name.to_string_lossy();
        if n.starts_with("verilated") && (n.ends_with(".o") || n.ends_with(".d")) && std::fs::copy(e.path(), obj.join(&name)).is_err() {
            // A partial copy: make rebuilds what is missing or older.
            let _ = std::fs::remove_file(obj.join(&name));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The signature keeps the options and the runtime's files and drops the model's classes.
    #[test]
    fn signature_keeps_options_and_runtime_and_drops_classes() {
        let d = std::env::temp_dir().join(format!("agr-vsig-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("Vtb.mk"), "VM_PREFIX = Vtb\nVM_USER_CFLAGS = \\\n\t-DVL_TIME_CONTEXT \\\n").unwrap();
        let classes = |trace: u32, class: &str| format!("# comment\nVM_TIMING = 1\nVM_TRACE = {trace}\n\nVM_CLASSES_FAST += \\\n\t{class} \\\n\nVM_GLOBAL_FAST += \\\n\tverilated \\\n\tverilated_timing \\\n");
        std::fs::write(d.join("Vtb_classes.mk"), classes(0, "Vtb__a")).unwrap();
        let a = signature(&d).unwrap();
        std::fs::write(d.join("Vtb_classes.mk"), classes(0, "Vtb__b")).unwrap();
        assert_eq!(signature(&d).unwrap(), a, "another model's classes, the same runtime");
        std::fs::write(d.join("Vtb_classes.mk"), classes(1, "Vtb__a")).unwrap();
        assert_ne!(signature(&d).unwrap(), a, "tracing changes the runtime's flags");
        assert!(a.contains("verilated_timing") && !a.contains("Vtb__a"), "{a}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
