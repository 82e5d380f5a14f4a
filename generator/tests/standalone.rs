//! A clone alone works: no code or scene reads `../shared`, every example scene renders from a
//! copy of `scenes/` and `data/` in a folder with nothing beside it, and the commands whose
//! defaults read the example data run on those defaults with `AGR_DATA` unset.

mod common;

use common::{root, scratch};

#[test]
fn no_code_or_scene_reads_beside_the_repository() {
    let out = std::process::Command::new("git").args(["grep", "-n", "-I", "\\.\\./shared", "--", "*.rs", "*.toml", "*.py", "*.tera", "scripts", ".ci"]).current_dir(root()).output().unwrap();
    let hits: Vec<String> = String::from_utf8_lossy(&out.stdout).lines().filter(|l| !l.contains("generator/tests/standalone.rs")).map(str::to_string).collect();
    assert!(hits.is_empty(), "reads beside the repository:\n{}", hits.join("\n"));
}

#[test]
fn every_example_scene_renders_from_a_copy_with_nothing_beside_it() {
    let d = scratch("standalone");
    let repo = d.join("alone").join("repo");
    std::fs::create_dir_all(&repo).unwrap();
    for dir in ["scenes", "data"] {
        let ok = std::process::Command::new("cp").arg("-r").arg(root().join(dir)).arg(repo.join(dir)).status().unwrap();
        assert!(ok.success());
    }
    assert!(!repo.join("../shared").exists());
    let mut scenes: Vec<_> = std::fs::read_dir(repo.join("scenes")).unwrap().map(|e| e.unwrap().path()).collect();
    scenes.sort();
    assert!(scenes.len() >= 8);
    for s in &scenes {
        let out = d.join("out").join(s.file_stem().unwrap());
        let o = common::agr().args(["render", s.to_str().unwrap(), "--frames", "0..1", "--out", out.to_str().unwrap()]).current_dir(&repo).env_remove("AGR_DATA").output().unwrap();
        assert!(o.status.success(), "{}: {}", s.display(), String::from_utf8_lossy(&o.stderr));
        assert!(out.join("frame_0000.png").is_file());
    }
    // The commands whose defaults are example data, from that folder.
    for args in [
        vec!["report", "interp", "--preset", "paper", "--format", "json"],
        vec!["report", "accuracy", "--sweep", "runtime-iters", "--values", "6,8", "--no-synth", "--format", "csv", "--render-width", "64", "--render-height", "48"],
        vec!["verify", "--all", "--list"],
    ] {
        let o = common::agr().args(&args).current_dir(&repo).env_remove("AGR_DATA").output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!o.stdout.is_empty(), "{args:?}");
    }
}
