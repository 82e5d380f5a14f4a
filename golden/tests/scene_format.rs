//! The scene-format reference (docs/scene-format.md) lists every key a scene file may have: each
//! field of the scene's serde types, read from their source, under its serde name.

use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The serde names of the fields of `item` (a struct or an enum's variants) in `file`: each
/// `name:` field, or the `rename = "..."` its attribute gives; fields marked `skip` left out.
fn fields(file: &str, item: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    let start = text.find(&format!(" {item} {{")).unwrap_or_else(|| panic!("{item} in {file}"));
    let body = &text[start..start + text[start..].find("\n}\n").unwrap()];
    let mut out = Vec::new();
    let mut rename = None;
    let mut skip = false;
    for line in body.lines().skip(1) {
        let l = line.trim();
        if l.starts_with("#[serde(") {
            if let Some(r) = l.split("rename = \"").nth(1) {
                rename = r.split('"').next().map(str::to_string);
            }
            skip |= l.contains("skip");
            continue;
        }
        if l.starts_with("//") || l.starts_with("#[") {
            continue;
        }
        let l = l.trim_start_matches("pub(super) ").trim_start_matches("pub ");
        if let Some((name, _)) = l.split_once(':') {
            if name.chars().all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit()) && !name.is_empty() && !skip {
                out.push(rename.take().unwrap_or_else(|| name.to_string()));
            }
        }
        rename = None;
        skip = false;
    }
    assert!(!out.is_empty(), "no fields read from {item}");
    out
}

#[test]
fn the_scene_format_page_lists_every_key() {
    let page = std::fs::read_to_string(root().join("docs/scene-format.md")).unwrap();
    let items = [
        ("golden/src/render/scene/spec.rs", "SceneSpec"),
        ("golden/src/render/scene/spec.rs", "CameraSpec"),
        ("golden/src/render/scene/spec.rs", "LightSpec"),
        ("golden/src/render/scene/spec.rs", "CordicSpec"),
        ("golden/src/render/scene/spec.rs", "MaterialSpec"),
        ("golden/src/render/scene/spec.rs", "ObjectSpec"),
        ("golden/src/render/scene/types.rs", "Viewing"),
        ("golden/src/render/scene/types.rs", "Animation"),
        ("golden/src/perception/hvp/rules.rs", "Rules"),
        ("golden/src/perception/hvp/csf.rs", "CsfParams"),
        ("golden/src/perception/hvp/rules.rs", "ControlMap"),
        ("golden/src/perception/hvp/rules.rs", "Overrides"),
        ("golden/src/perception/hvp/energy.rs", "EnergyModel"),
        ("golden/src/perception/shading_cost.rs", "UnitCosts"),
    ];
    let mut missing = Vec::new();
    for (file, item) in items {
        for f in fields(file, item) {
            // The measured unit energies come from the command line, not from a scene file.
            if f == "measured" {
                continue;
            }
            if !page.contains(&format!("`{f}`")) && !page.contains(&format!("{{ {f}")) && !page.contains(&format!(", {f},")) && !page.contains(&format!(", {f} }}")) && !page.contains(&format!("[[{f}")) && !page.contains(&format!("[{f}")) && !page.contains(&format!("{f}`")) && !page.contains(&format!(".{f}]")) {
                missing.push(format!("{item}.{f}"));
            }
        }
    }
    assert!(missing.is_empty(), "docs/scene-format.md does not list: {}", missing.join(", "));
}
