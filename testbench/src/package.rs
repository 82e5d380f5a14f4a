//! What a runner needs to know about a generated package, read from its `params.json`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};

use crate::params::Params;

/// The target of a package written for no device in particular (params.json's `target`).
pub const GENERIC_TARGET: &str = "generic";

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
    pub params: Params,
}

impl Package {
    /// Read `dir/params.json`.
    pub fn open(dir: &Path) -> Result<Package> {
        let params = Params::read(&dir.join("params.json"))?;
        for m in params.modules.iter().chain(&params.sim_models) {
            if !dir.join(m).is_file() {
                bail!("{}: module file {m} listed in params.json is missing", dir.display());
            }
        }
        let p = params.clone();
        Ok(Package { dir: dir.to_path_buf(), name: p.name, top: p.top, core: p.core, arch: p.arch, modules: p.modules, params })
    }

    /// Absolute paths of the module files (what synthesis reads).
    pub fn module_paths(&self) -> Vec<PathBuf> {
        self.modules.iter().map(|m| self.dir.join(m)).collect()
    }

    /// Absolute paths of what simulation and lint read: the models of the vendor primitives
    /// the modules instantiate, then the modules.
    pub fn sim_paths(&self) -> Vec<PathBuf> {
        self.params.sim_models.iter().map(|m| self.dir.join(m)).chain(self.module_paths()).collect()
    }

    /// The device the package's RTL is written for: `generic`, or `ecp5` for a ROM in DP16KD
    /// primitives (which only the ECP5 flows can map).
    pub fn target(&self) -> &str {
        self.params.core_fields.get("target").and_then(|t| t.as_str()).or_else(|| self.params.core_fields.get("cordic").and_then(|c| c.get("target")).and_then(|t| t.as_str())).unwrap_or(GENERIC_TARGET)
    }

    /// Written for no device in particular: every flow (iCE40, the standard cells) maps it.
    pub fn is_generic(&self) -> bool {
        self.target() == GENERIC_TARGET
    }
}
