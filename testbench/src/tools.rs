//! The external tools the testbench runs (simulators, Yosys, nextpnr, OpenSTA): whether one is
//! installed, its version, and running one with its output kept in a log.

use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

/// Whether a tool is on PATH.
pub fn has_tool(tool: &str) -> bool {
    require_tool(tool).is_ok()
}

/// Fail with a clear message when a tool is missing.
pub fn require_tool(tool: &str) -> Result<()> {
    let ok = Command::new(tool).arg("-V").output().map(|o| o.status.success() || !o.stdout.is_empty()).unwrap_or(false)
        || Command::new(tool).arg("--version").output().map(|o| o.status.success()).unwrap_or(false);
    if !ok {
        bail!("`{tool}` was not found on PATH: install it (Debian: apt-get install -y verilator iverilog yosys, or run scripts/test)");
    }
    Ok(())
}

/// The first version line of each tool, joined by `; ` (as reports stamp their figures).
pub fn tool_versions(tools: &[&str]) -> String {
    tools.iter().map(|t| tool_version(t)).collect::<Vec<_>>().join("; ")
}

pub(crate) fn tool_version(tool: &str) -> String {
    for flag in ["--version", "-V"] {
        if let Ok(o) = Command::new(tool).arg(flag).output() {
            let s = String::from_utf8_lossy(&o.stdout).lines().next().unwrap_or("").to_string();
            if !s.is_empty() {
                return s;
            }
        }
    }
    "unknown".into()
}

/// Run a tool, keep its output in `log`, and fail with its last lines when it fails.
pub(crate) fn run_tool(cmd: &mut Command, what: &str, log: &Path) -> Result<String> {
    let out = cmd.output().with_context(|| format!("starting {what}"))?;
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::write(log, &text);
    if !out.status.success() {
        let tail: Vec<&str> = text.lines().rev().take(30).collect();
        bail!("{what} failed ({}); log {}:\n{}", out.status, log.display(), tail.into_iter().rev().collect::<Vec<_>>().join("\n"));
    }
    Ok(text)
}
