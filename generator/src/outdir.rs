//! The output folder of `agr render`: its frames and report.json are always those of the last
//! run. A folder agr rendered into before (it holds agr's marker `.agr-render` or a report.json
//! agr wrote) loses that run's frames, sheets and report at the start of the next run, and the
//! stale temporaries of runs that were killed; files of other names are never touched. A folder
//! holding frame files agr did not write is refused.

use std::path::Path;

use anyhow::{Context, Result};

/// The marker that says agr renders into this folder.
pub const MARKER: &str = ".agr-render";

/// Is `name` one of the files a render writes (frames, references, sheets, the report)?
fn is_output(name: &str) -> bool {
    let numbered = |prefix: &str| {
        name.strip_prefix(prefix).and_then(|r| r.strip_suffix(".png")).is_some_and(|n| n.len() >= 4 && n.bytes().all(|b| b.is_ascii_digit()))
    };
    name == "report.json" || numbered("frame_") || numbered("reference_") || numbered("sheet_")
}

/// A temporary a render leaves when killed: `*.agr-tmp.png` (a frame being written) or the
/// report's `write_atomic` temporary of a process that no longer runs.
fn is_stale_temporary(name: &str) -> bool {
    name.ends_with(&format!(".{}", golden::render::PNG_TEMP_EXTENSION)) || testbench::files::is_stale_temporary(name, "report.json")
}

/// A report.json that agr's render wrote (it names the scene and lists the frames).
fn is_agr_report(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v.get("scene").is_some() && v.get("frames").is_some_and(|f| f.is_array()))
}

/// Make `dir` ready for a render: created when missing; else the previous run's outputs and
/// stale temporaries removed (see the module doc), or an error naming `out`.
pub fn prepare_render_dir(dir: &Path) -> Result<()> {
    match std::fs::symlink_metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(e).with_context(|| format!("reading {}", dir.display())),
        Ok(m) if !m.is_dir() => anyhow::bail!("invalid parameter `out`: {} is not a folder", dir.display()),
        Ok(_) => {
            let ours = dir.join(MARKER).is_file() || is_agr_report(&dir.join("report.json"));
            let names: Vec<String> = std::fs::read_dir(dir)
                .with_context(|| format!("reading {}", dir.display()))?
                .map(|e| e.map(|e| e.file_name().to_string_lossy().to_string()))
                .collect::<Result<_, _>>()
                .with_context(|| format!("reading {}", dir.display()))?;
            let outputs: Vec<&String> = names.iter().filter(|n| is_output(n)).collect();
            if !ours && !outputs.is_empty() {
                anyhow::bail!(
                    "invalid parameter `out`: {} holds {} (and {} more) that agr did not write; render into an empty folder or one agr rendered into",
                    dir.display(),
                    outputs[0],
                    outputs.len() - 1
                );
            }
            for n in names.iter().filter(|n| is_output(n) || is_stale_temporary(n)) {
                let p = dir.join(n);
                std::fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
            }
        }
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let marker = dir.join(MARKER);
    std::fs::write(&marker, "agr render writes here; a new run replaces its frames and report.json\n").with_context(|| format!("writing {}", marker.display()))?;
    Ok(())
}
