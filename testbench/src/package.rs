//! What a runner needs to know about a generated package, read from its `params.json`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};

use crate::params::Params;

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
        for m in &params.modules {
            if !dir.join(m).is_file() {
                bail!("{}: module file {m} listed in params.json is missing", dir.display());
            }
        }
        let p = params.clone();
        Ok(Package { dir: dir.to_path_buf(), name: p.name, top: p.top, core: p.core, arch: p.arch, modules: p.modules, params })
    }

    /// Absolute paths of the module files.
    pub fn module_paths(&self) -> Vec<PathBuf> {
        self.modules.iter().map(|m| self.dir.join(m)).collect()
    }
}
