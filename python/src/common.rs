//! What the classes share: the exceptions, conversions between Python values and serde
//! types, and a configuration from keyword arguments or a package's params.json.

use std::path::Path;

use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use serde::Serialize;

use golden::cordic::{CordicConfig, CordicParams};

create_exception!(agr_golden, ConfigError, PyValueError, "A configuration agr does not accept; the message names the parameter.");
create_exception!(agr_golden, InputError, PyValueError, "An input the core does not accept; the message names the field.");


pub(crate) fn config_err(e: golden::ConfigError) -> PyErr {
    ConfigError::new_err(e.to_string())
}

pub(crate) fn input_err(e: golden::InputError) -> PyErr {
    InputError::new_err(e.to_string())
}

/// A Rust value as the Python value of its JSON (dicts, lists, numbers, strings).
pub(crate) fn to_py<'py, T: Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let s = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (s,))
}

/// A Python value (a dict as in params.json) as a Rust configuration.
pub(crate) fn from_py<T: DeserializeOwned>(py: Python<'_>, what: &str, v: &Bound<'_, PyAny>) -> PyResult<T> {
    let s: String = py.import("json")?.call_method1("dumps", (v,))?.extract()?;
    serde_json::from_str(&s).map_err(|e| ConfigError::new_err(format!("invalid {what}: {e}")))
}

/// The configuration of a generated package: `params.json` in `dir`, whose `core` must be one
/// of `cores`; returns its `config`.
pub(crate) fn package_config<T: DeserializeOwned>(dir: &Path, cores: &[&str]) -> PyResult<T> {
    let path = dir.join("params.json");
    let text = std::fs::read_to_string(&path).map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| ConfigError::new_err(format!("{}:{}: {e}", path.display(), e.line())))?;
    let core = v.get("core").and_then(|c| c.as_str()).unwrap_or("");
    if !cores.contains(&core) {
        return Err(ConfigError::new_err(format!("{}: the package is a `{core}` core, not {}", path.display(), cores.join(" or "))));
    }
    let config = v.get("config").ok_or_else(|| ConfigError::new_err(format!("{}: no `config`", path.display())))?;
    serde_json::from_value(config.clone()).map_err(|e| ConfigError::new_err(format!("{}: `config`: {e}", path.display())))
}

/// Keyword arguments as a configuration's parameters (`CordicParams`, `TextureParams`): the
/// command line's flag names with `_` for `-`, deserialized by the parameters' own serde
/// definition (an unknown keyword or a value of the wrong type is an error naming it).
pub(crate) fn params_of<T: DeserializeOwned + serde::Serialize + Default>(py: Python<'_>, preset: Option<&str>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<T> {
    let json = py.import("json")?;
    let mut map = serde_json::Map::new();
    if let Some(p) = preset {
        map.insert("preset".into(), serde_json::Value::String(p.into()));
    }
    for (k, v) in kwargs.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        let text: String = json.call_method1("dumps", (v,))?.extract()?;
        let value = serde_json::from_str(&text).map_err(|e| ConfigError::new_err(format!("invalid parameter `{key}`: {e}")))?;
        map.insert(key.replace('_', "-"), value);
    }
    serde_path_to_error::deserialize(serde_json::Value::Object(map.clone())).map_err(|e| {
        let mut at = e.path().to_string();
        if at == "." {
            // Fields flattened in from another type lose their path: the keyword that fails
            // alone is the one (every field may be left out, so the others pass alone).
            let alone = |k: &String, v: &serde_json::Value| serde_json::from_value::<T>(serde_json::Value::Object([(k.clone(), v.clone())].into_iter().collect())).is_err();
            if let Some((k, _)) = map.iter().find(|(k, v)| alone(k, v)) {
                at = k.clone();
            }
        }
        let mut msg = e.into_inner().to_string();
        if msg.starts_with("unknown field") {
            if !msg.contains("expected") {
                // A type with fields of another flattened into it names no list: every field
                // it takes, as its default serializes them.
                if let Ok(serde_json::Value::Object(fields)) = serde_json::to_value(T::default()) {
                    msg = format!("{msg}, expected one of {}", fields.keys().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", "));
                }
            }
            // The fields as Python spells them.
            msg = msg.replace('-', "_");
        }
        ConfigError::new_err(if at == "." { format!("invalid parameters: {msg}") } else { format!("invalid parameter `{}`: {msg}", at.replace('-', "_")) })
    })
}

/// A CORDIC configuration from `agr generate cordic`'s flags as keywords.
pub(crate) fn cordic_config(py: Python<'_>, preset: Option<&str>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<CordicConfig> {
    let p: CordicParams = params_of(py, preset, kwargs)?;
    if p.rotation.preset.is_none() && p.rotation.width.is_none() {
        return Err(ConfigError::new_err("give a preset or a width (as `agr` needs --preset or --width)"));
    }
    Ok(p.resolve().map_err(config_err)?.0)
}

/// An integer argument as i64: a Python or numpy integer; anything else (a float, a bool, a
/// string) or an integer beyond 64 bits raises InputError naming `name`.
pub(crate) fn int_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<i64> {
    let is_int = !v.is_instance_of::<pyo3::types::PyBool>() && (v.is_instance_of::<pyo3::types::PyInt>() || v.hasattr("__index__")?) && !v.is_instance_of::<pyo3::types::PyFloat>();
    if !is_int {
        return Err(InputError::new_err(format!("invalid input `{name}`: an integer is needed (got {})", v.repr()?)));
    }
    let i = v.call_method0("__index__")?;
    i.extract::<i64>().map_err(|_| InputError::new_err(format!("invalid input `{name}`: {i} is outside the 64-bit integers")))
}

/// [`int_arg`] for a count: 0..=u32::MAX, else InputError naming `name`.
pub(crate) fn count_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<u32> {
    let i = int_arg(name, v)?;
    u32::try_from(i).map_err(|_| InputError::new_err(format!("invalid input `{name}`: {i} is negative or too large")))
}

/// Any integer array or sequence (a numpy array of any integer dtype, a list, a tuple) with
/// `ndim` dimensions as an int64 numpy array; floats, objects, the wrong number of dimensions
/// or unsigned values beyond int64 raise InputError naming `name`.
pub(crate) fn int_array<'py>(py: Python<'py>, name: &str, v: &Bound<'py, PyAny>, ndim: usize) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let a = np.call_method1("asarray", (v,)).map_err(|e| InputError::new_err(format!("invalid input `{name}`: not an array of integers ({e})")))?;
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    if kind != "i" && kind != "u" {
        let dtype = a.getattr("dtype")?.str()?.to_string();
        return Err(InputError::new_err(format!("invalid input `{name}`: integers are needed (an array of dtype {dtype})")));
    }
    let dims: usize = a.getattr("ndim")?.extract()?;
    if dims != ndim {
        let shape = a.getattr("shape")?.repr()?.to_string();
        return Err(InputError::new_err(format!("invalid input `{name}`: {ndim} dimension(s) are needed (shape {shape})")));
    }
    let size: usize = a.getattr("size")?.extract()?;
    if kind == "u" && size > 0 {
        let max: u64 = a.call_method0("max")?.extract()?;
        if max > i64::MAX as u64 {
            return Err(InputError::new_err(format!("invalid input `{name}`: {max} is outside the 64-bit integers")));
        }
    }
    a.call_method1("astype", ("int64",))
}

/// Any real array or sequence (floats or integers, one dimension) as f64 values; anything else
/// raises InputError naming `name`.
pub(crate) fn float_values(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let a = np.call_method1("asarray", (v,)).map_err(|e| InputError::new_err(format!("invalid input `{name}`: not an array of numbers ({e})")))?;
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    let dims: usize = a.getattr("ndim")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") || dims != 1 {
        return Err(InputError::new_err(format!("invalid input `{name}`: a one-dimensional array of numbers is needed")));
    }
    let f: numpy::PyReadonlyArray1<'_, f64> = a.call_method1("astype", ("float64",))?.extract()?;
    Ok(f.as_array().to_vec())
}
