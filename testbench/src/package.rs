//! What a runner needs to know about a generated package, read from its `params.json`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde_json::Value;

/// A generated package on disk.
#[derive(Clone, Debug)]
pub struct Package {
    pub dir: PathBuf,
    pub name: String,
    pub top: String,
    pub core: String,
    pub arch: String,
    /// The module files, leaves first, top last (paths inside `dir`).
    pub modules: Vec<String>,
    pub params: Value,
}

impl Package {
    /// Read `dir/params.json`.
    pub fn open(dir: &Path) -> Result<Package> {
        let p = dir.join("params.json");
        let text = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
        let params: Value = serde_json::from_str(&text).with_context(|| format!("{}: not valid JSON", p.display()))?;
        let s = |k: &str| -> Result<String> {
            params.get(k).and_then(Value::as_str).map(str::to_string).with_context(|| format!("{}: no string `{k}`", p.display()))
        };
        let modules: Vec<String> = params
            .get("modules")
            .and_then(Value::as_array)
            .with_context(|| format!("{}: no `modules` list", p.display()))?
            .iter()
            .map(|m| m.as_str().map(str::to_string).with_context(|| format!("{}: bad module entry", p.display())))
            .collect::<Result<_>>()?;
        for m in &modules {
            if !dir.join(m).is_file() {
                bail!("{}: module file {m} listed in params.json is missing", dir.display());
            }
        }
        Ok(Package { dir: dir.to_path_buf(), name: s("name")?, top: s("top")?, core: s("core")?, arch: s("arch")?, modules, params })
    }

    /// A number from params.json by a path of keys, e.g. `["config", "width"]`.
    pub fn num(&self, path: &[&str]) -> Result<u64> {
        let mut v = &self.params;
        for k in path {
            v = v.get(k).with_context(|| format!("{}/params.json: no `{}`", self.dir.display(), path.join(".")))?;
        }
        v.as_u64().with_context(|| format!("{}/params.json: `{}` is not a number", self.dir.display(), path.join(".")))
    }

    /// Absolute paths of the module files.
    pub fn module_paths(&self) -> Vec<PathBuf> {
        self.modules.iter().map(|m| self.dir.join(m)).collect()
    }
}
