//! What every package gives a user's design besides its modules: the instantiation template
//! `<name>_inst.v` compiles and lints with the package (Verilator -Wall, Icarus) and wires
//! each of the top's ports to a signal of its name; the VHDL component `<name>_component.vhd`
//! declares the same ports with the same directions and widths as params.json states them.

mod common;

use std::collections::BTreeMap;
use std::process::Command;

use common::root;
use serde_json::Value;

/// The ports of a VHDL component declaration: name -> (direction, bits).
fn vhdl_ports(text: &str) -> BTreeMap<String, (String, u32)> {
    let mut out = BTreeMap::new();
    let body = text.split_once("port (").expect("a port clause").1.split_once("\n    );").expect("the port clause ends").0;
    for decl in body.split(';') {
        let decl = decl.trim();
        if decl.is_empty() {
            continue;
        }
        let (name, rest) = decl.split_once(':').unwrap_or_else(|| panic!("`{decl}` is no port"));
        let mut words = rest.split_whitespace();
        let dir = words.next().unwrap().to_string();
        let ty: String = words.collect::<Vec<_>>().join(" ");
        let bits = if ty == "std_logic" {
            1
        } else {
            let range = ty.strip_prefix("std_logic_vector(").and_then(|r| r.strip_suffix(')')).unwrap_or_else(|| panic!("type `{ty}`"));
            let parts: Vec<&str> = range.split_whitespace().collect();
            assert_eq!(parts.len(), 3, "{range}");
            let (m, l): (u32, u32) = (parts[0].parse().unwrap(), parts[2].parse().unwrap());
            m.abs_diff(l) + 1
        };
        out.insert(name.trim().to_string(), (dir, bits));
    }
    out
}

#[test]
fn every_preset_package_has_a_template_that_lints_and_a_component_with_its_ports() {
    let hdl = root().join("hdl_out");
    let mut checked = 0;
    for entry in std::fs::read_dir(&hdl).unwrap() {
        let dir = entry.unwrap().path();
        let Ok(text) = std::fs::read_to_string(dir.join("params.json")) else { continue };
        let p: Value = serde_json::from_str(&text).unwrap();
        let name = p["name"].as_str().unwrap();
        let files: Vec<&str> = p["files"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
        for f in [format!("{name}_inst.v"), format!("{name}_component.vhd")] {
            assert!(files.contains(&f.as_str()) && dir.join(&f).is_file(), "{name}: {f}");
        }
        let modules: Vec<String> = p["modules"].as_array().unwrap().iter().map(|m| dir.join(m.as_str().unwrap()).display().to_string()).collect();
        let inst = dir.join(format!("{name}_inst.v")).display().to_string();
        let lint = Command::new("verilator").args(["--lint-only", "-Wall", "--top-module", &format!("{name}_inst")]).args(&modules).arg(&inst).output().expect("verilator runs");
        assert!(lint.status.success() && lint.stderr.is_empty(), "{name}_inst.v: {}", String::from_utf8_lossy(&lint.stderr));
        let ic = Command::new("iverilog").args(["-g2005", "-s", &format!("{name}_inst"), "-o", "/dev/null"]).args(&modules).arg(&inst).output().expect("iverilog runs");
        assert!(ic.status.success(), "{name}_inst.v: {}", String::from_utf8_lossy(&ic.stderr));
        let inst_text = std::fs::read_to_string(&inst).unwrap();
        assert!(inst_text.contains(&format!("    {name} u_{name} (")), "{name}: the template instantiates the top");
        let vhdl = vhdl_ports(&std::fs::read_to_string(dir.join(format!("{name}_component.vhd"))).unwrap());
        if let Some(ports) = p.get("ports").filter(|v| !v.is_null()) {
            let mut want = BTreeMap::new();
            for (dir, key) in [("in", "inputs"), ("out", "outputs")] {
                for (n, b) in ports[key].as_object().unwrap() {
                    want.insert(n.clone(), (dir.to_string(), b.as_u64().unwrap() as u32));
                    // The template wires the port to the signal of its name.
                    assert!(inst_text.contains(&format!(".{n}({n})")), "{name}: port {n}");
                }
            }
            assert_eq!(vhdl, want, "{name}: the component's ports are the top's");
        } else {
            assert!(!vhdl.is_empty(), "{name}");
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} packages in hdl_out");
}
