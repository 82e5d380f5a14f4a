//! The crate's three parts depend one way (units <- perception <- render): a unit's source
//! never names the renderer or the perception models, and the perception models never name
//! the renderer (doc comments may point at them).

use std::path::{Path, PathBuf};

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Lines of code (not doc or line comments) under `part` that name one of `forbidden`.
fn uses(part: &str, forbidden: &[&str]) -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(part);
    let mut files = Vec::new();
    sources(&dir, &mut files);
    assert!(!files.is_empty(), "{}: no sources", dir.display());
    let mut hits = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap();
            for m in forbidden {
                if code.contains(&format!("crate::{m}")) || code.contains(&format!("golden::{m}")) {
                    hits.push(format!("{}:{}: {}", f.display(), n + 1, line.trim()));
                }
            }
        }
    }
    hits
}

const RENDER: &[&str] = &["render", "renderer", "scene", "mesh", "raster", "adaptive"];
const PERCEPTION: &[&str] = &["perception", "hvp", "power", "unit_energy"];

#[test]
fn units_use_neither_the_renderer_nor_the_perception_models() {
    let hits = uses("units", &[RENDER, PERCEPTION].concat());
    assert!(hits.is_empty(), "{hits:#?}");
}

#[test]
fn perception_models_do_not_use_the_renderer() {
    let hits = uses("perception", RENDER);
    assert!(hits.is_empty(), "{hits:#?}");
}

#[test]
fn the_check_sees_a_forbidden_use() {
    // The renderer does use the units and the perception models: the same scan finds them.
    assert!(!uses("render", &["cordic", "hvp"]).is_empty());
}
