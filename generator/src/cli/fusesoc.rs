//! `agr generate fusesoc INPUT.yml`: agr as a FuseSoC generator. FuseSoC runs the generator
//! of agr's own core (`fusesoc/agr.core`, command `fusesoc/agr-generate`) in a folder of its
//! own with the generator input file (GAPI 1.0: `files_root`, `parameters`, `vlnv`); the
//! parameters are agr's `generate` flags (`core: cordic`, `preset: paper`, `rom-register:
//! true`, `modes: [6, 8, 10]`, ...), parsed by the same command line as `agr generate`, and
//! the package is written into `package/` of that folder with a generated-core `.core` (the
//! rtl and constraints filesets in its default target), which FuseSoC picks up and adds to
//! the requesting core's dependencies.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// The generator input FuseSoC writes.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Gapi {
    gapi: String,
    #[allow(dead_code)]
    files_root: Option<PathBuf>,
    #[serde(default)]
    parameters: BTreeMap<String, serde_norway::Value>,
    vlnv: String,
}

/// The cores agr generates, by the `core` parameter.
const CORES: &[&str] = &["cordic", "cordic2d-cascade", "vinterp", "texture"];

/// The `agr generate` command line of a generator input's parameters.
fn command_line(file: &Path, g: &Gapi) -> Result<Vec<String>> {
    anyhow::ensure!(g.gapi == "1.0", "{}: generator API `{}`; agr reads GAPI 1.0", file.display(), g.gapi);
    let core = match g.parameters.get("core") {
        Some(serde_norway::Value::String(c)) if CORES.contains(&c.as_str()) => c.clone(),
        Some(v) => anyhow::bail!("{}: parameter `core`: {v:?} is not one of {}", file.display(), CORES.join(", ")),
        None => anyhow::bail!("{}: parameter `core` is missing (one of {})", file.display(), CORES.join(", ")),
    };
    let mut args = vec!["agr".to_string(), "generate".to_string(), core];
    for (key, value) in g.parameters.iter().filter(|(k, _)| k.as_str() != "core") {
        let flag = key.replace('_', "-");
        anyhow::ensure!(!["out", "force", "fusesoc-generated"].contains(&flag.as_str()), "{}: parameter `{key}` is the generator's to set", file.display());
        let scalar = |v: &serde_norway::Value| -> Result<String> {
            Ok(match v {
                serde_norway::Value::String(s) => s.clone(),
                serde_norway::Value::Number(n) => n.to_string(),
                serde_norway::Value::Bool(b) => b.to_string(),
                other => anyhow::bail!("{}: parameter `{key}`: {other:?} is not a number, a name or a list of them", file.display()),
            })
        };
        match value {
            serde_norway::Value::Bool(true) => args.push(format!("--{flag}")),
            serde_norway::Value::Bool(false) | serde_norway::Value::Null => {}
            serde_norway::Value::Sequence(items) => {
                let items = items.iter().map(scalar).collect::<Result<Vec<_>>>()?;
                args.push(format!("--{flag}"));
                args.push(items.join(","));
            }
            v => {
                args.push(format!("--{flag}"));
                args.push(scalar(v)?);
            }
        }
    }
    Ok(args)
}

/// The `agr generate` command line a FuseSoC generator input asks for (the input's own
/// parameters as flags, the package into `package/` of the folder FuseSoC runs the generator
/// in), and the core's VLNV; `agr generate fusesoc` parses and runs it.
pub fn generate_args(input: &Path) -> Result<(Vec<String>, String)> {
    let text = std::fs::read_to_string(input).with_context(|| format!("reading {}", input.display()))?;
    let g: Gapi = serde_norway::from_str(&text).map_err(|e| match e.location() {
        Some(l) => anyhow::anyhow!("{}:{}:{}: not a FuseSoC generator input: {e}", input.display(), l.line(), l.column()),
        None => anyhow::anyhow!("{}: not a FuseSoC generator input: {e}", input.display()),
    })?;
    let mut args = command_line(input, &g)?;
    // FuseSoC runs the generator in the folder the generated core goes to.
    let out = std::env::current_dir()?.join("package");
    args.extend(["--out".to_string(), out.display().to_string(), "--fusesoc-generated".to_string()]);
    Ok((args, g.vlnv))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gapi(params: &str) -> Gapi {
        serde_norway::from_str(&format!("files_root: /x\ngapi: '1.0'\nvlnv: u:l:top-c:1.0\nparameters:\n{params}")).unwrap()
    }

    #[test]
    fn parameters_become_generate_flags_and_bad_ones_are_named() {
        let f = Path::new("in.yml");
        let args = command_line(f, &gapi("  core: cordic\n  preset: paper\n  rom_register: true\n  resolve: null\n  modes: [6, 8, 10]\n  clock-mhz: 125.5\n  force-large-rom: false\n")).unwrap();
        assert_eq!(args, ["agr", "generate", "cordic", "--clock-mhz", "125.5", "--modes", "6,8,10", "--preset", "paper", "--rom-register"]);
        let err = |p: &str| format!("{:#}", command_line(f, &gapi(p)).unwrap_err());
        assert!(err("  preset: paper\n").contains("parameter `core` is missing"));
        assert!(err("  core: gpu\n").contains("parameter `core`") && err("  core: gpu\n").contains("cordic, cordic2d-cascade, vinterp, texture"));
        assert!(err("  core: cordic\n  out: /tmp\n").contains("parameter `out` is the generator's"));
        assert!(err("  core: cordic\n  width: {a: 1}\n").contains("parameter `width`"));
    }
}
