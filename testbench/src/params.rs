//! A package's `params.json`, typed: what every package states (its core, its top and modules,
//! its ports, its latency and interval per runtime mode, its timing constraints, its power
//! groups, the streams' layout behind the AXI4-Stream wrapper), written by the generator and
//! read by the runners through this one type. What only one core has (the CORDIC's ROM and
//! pipelining, the filter's tag bits, the error bounds) stays under its own key in
//! [`Params::core_fields`]. docs/package-format.md lists every field.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::power::netlist::GroupRule;

/// The folder of a package's simulation models (see [`Params::sim_models`]).
pub const SIM_MODEL_DIR: &str = "sim/";

/// The whole of a package's `params.json`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Params {
    /// The generator and its version, `agr <version>`.
    pub generator: String,
    /// The core: `cordic`, `cascade`, `vinterp` or `texture`.
    pub core: String,
    /// The package's name, which its top module has too.
    pub name: String,
    pub top: String,
    /// Behind the AXI4-Stream wrapper: the core's own top inside it (`<name>_core`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub core_top: Option<String>,
    /// The architecture: `pipelined` or `iterative` (the filter's `dual-bilinear`).
    pub arch: String,
    /// The core's validated configuration, as its golden config type writes it.
    pub config: Value,
    /// Values the configuration implies (widths, constants) that the RTL uses.
    pub derived: Value,
    /// The top's ports and their widths in bits (absent for the cores whose ports
    /// docs/package-format.md lists instead).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ports: Option<Ports>,
    /// The module files, leaves first, the top last (paths inside the package).
    pub modules: Vec<String>,
    /// Behavioural models of vendor primitives the modules instantiate (the DP16KD block RAM
    /// of `--target ecp5`), under `sim/`: simulation reads them before the modules, synthesis
    /// takes the tools' own primitives instead.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sim_models: Vec<String>,
    /// Every file agr wrote into the package: a later `agr generate` into the folder replaces
    /// these and keeps every other.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub files: Vec<String>,
    /// Cycles from an input to its result (at the most iterations, where that varies).
    pub latency: u32,
    /// The latency and the interval in each runtime mode (the cores with runtime iterations).
    #[serde(flatten)]
    pub cycles: Option<Cycles>,
    /// The clocks the constraints give and the constraints file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingSpec>,
    /// What the gate-level power flow keeps apart and how it groups the cells.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power: Option<PowerSpec>,
    /// Behind the AXI4-Stream wrapper: the streams' fields and the wrapper's buffers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interface: Option<Value>,
    /// The fields of one core only, under their own keys.
    #[serde(flatten)]
    pub core_fields: BTreeMap<String, Value>,
}

/// The ports of a top module: name to width in bits.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Ports {
    pub inputs: BTreeMap<String, u32>,
    pub outputs: BTreeMap<String, u32>,
}

/// A core's timing in cycles per runtime mode, keyed by the mode's iterations.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Cycles {
    pub latency_per_mode: BTreeMap<String, u32>,
    /// Cycles between inputs at the most iterations, and per mode.
    pub cycles_per_vector: u32,
    pub cycles_per_vector_per_mode: BTreeMap<String, u32>,
    /// An iterative core's latency and interval as formulas in `iters` (null for a fixed
    /// latency).
    pub latency_formula: Option<String>,
    pub cycles_per_vector_formula: Option<String>,
}

/// The package's timing constraints: each clock input's frequency and the SDC file.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct TimingSpec {
    pub clock_mhz: BTreeMap<String, f64>,
    pub sdc: String,
}

/// The power section of a package's `params.json`: which modules stay apart through mapping,
/// and the group rules.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PowerSpec {
    /// Modules kept as hierarchy until mapping is done.
    pub keep: Vec<String>,
    pub groups: Vec<GroupRule>,
    /// What one vector of the testbench is ("vector", "pixel", "step").
    pub unit: String,
}

impl Params {
    /// Set the module list and the simulation models from the package's Verilog files (the
    /// models are those under [`SIM_MODEL_DIR`]).
    pub fn set_modules(&mut self, paths: impl IntoIterator<Item = String>) {
        let (sim, modules): (Vec<String>, Vec<String>) = paths.into_iter().partition(|p| p.starts_with(SIM_MODEL_DIR));
        self.modules = modules;
        self.sim_models = sim;
    }

    /// Read and check `path` (a package's `params.json`).
    pub fn read(path: &Path) -> Result<Params> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Params::parse(&text).with_context(|| path.display().to_string())
    }

    /// Parse the text of a `params.json`.
    pub fn parse(text: &str) -> Result<Params> {
        let v: Value = serde_json::from_str(text).context("not valid JSON")?;
        Params::from_value(v)
    }

    /// The typed form of a `params.json` value; an error names the field that is missing or
    /// has the wrong type.
    pub fn from_value(v: Value) -> Result<Params> {
        serde_path_to_error::deserialize(v).map_err(|e| anyhow::anyhow!("params.json: `{}`: {}", e.path(), e.inner()))
    }

    /// The text agr writes: every field, keys in alphabetical order at every level, two-space
    /// indentation, a final newline (byte for byte the same for the same package).
    pub fn to_text(&self) -> Result<String> {
        let mut text = serde_json::to_string_pretty(&serde_json::to_value(self)?)?;
        text.push('\n');
        Ok(text)
    }

    /// A number of the configuration by its path of keys, e.g. `["cordic", "width"]`.
    pub fn config_num(&self, path: &[&str]) -> Result<u64> {
        num_at(&self.config, path).with_context(|| format!("params.json: no number at `config.{}`", path.join(".")))
    }

    /// A number of the derived values by its key.
    pub fn derived_num(&self, key: &str) -> Result<u64> {
        num_at(&self.derived, &[key]).with_context(|| format!("params.json: no number at `derived.{key}`"))
    }

    /// A field of one core's (`core_fields`) as a boolean.
    pub fn flag(&self, key: &str) -> Result<bool> {
        self.core_fields.get(key).and_then(Value::as_bool).with_context(|| format!("params.json: no `{key}` (true or false)"))
    }

    /// A field of one core's as a number.
    pub fn core_num(&self, key: &str) -> Result<u64> {
        self.core_fields.get(key).and_then(Value::as_u64).with_context(|| format!("params.json: no number `{key}`"))
    }

    /// A field of one core's as a string.
    pub fn core_str(&self, key: &str) -> Option<&str> {
        self.core_fields.get(key).and_then(Value::as_str)
    }

    /// The interval between inputs at the most iterations (1 for a core without runtime modes).
    pub fn cycles_per_vector(&self) -> u32 {
        self.cycles.as_ref().map_or(1, |c| c.cycles_per_vector)
    }
}

fn num_at(v: &Value, path: &[&str]) -> Option<u64> {
    path.iter().try_fold(v, |v, k| v.get(k))?.as_u64()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field a package states survives the typed form unchanged, and a field of the
    /// wrong type is named in the error.
    #[test]
    fn the_typed_form_keeps_every_field_and_names_a_wrong_one() {
        let text = r#"{
  "arch": "iterative",
  "config": {"width": 10},
  "core": "cordic",
  "cycles_per_vector": 8,
  "cycles_per_vector_formula": "iters - 5 + 3",
  "cycles_per_vector_per_mode": {"10": 8, "6": 4},
  "derived": {"iters_bits": 4},
  "error_bound": [1, 2],
  "generator": "agr 0.1.0",
  "latency": 9,
  "latency_formula": "iters - 5 + 4",
  "latency_per_mode": {"10": 9, "6": 5},
  "modules": ["a.v", "b.v"],
  "name": "b",
  "rom_register": false,
  "top": "b"
}"#;
        let p = Params::parse(text).unwrap();
        assert_eq!(p.cycles.as_ref().unwrap().latency_per_mode["6"], 5);
        assert!(!p.flag("rom_register").unwrap());
        assert_eq!(p.config_num(&["width"]).unwrap(), 10);
        let back: Value = serde_json::from_str(&p.to_text().unwrap()).unwrap();
        assert_eq!(back, serde_json::from_str::<Value>(text).unwrap());
        let e = Params::parse(&text.replace("\"latency\": 9", "\"latency\": \"nine\"")).unwrap_err();
        assert!(format!("{e:#}").contains("latency"), "{e:#}");
    }
}
