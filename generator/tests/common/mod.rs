//! Helpers of the integration tests: run the real `agr` binary.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

pub fn agr() -> Command {
    Command::new(env!("CARGO_BIN_EXE_agr"))
}

/// Run agr with args (and stdin), returning the output.
pub fn run(args: &[&str], stdin: Option<&str>) -> Output {
    use std::io::Write;
    let mut c = agr();
    c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).stdin(Stdio::piped());
    let mut child = c.spawn().expect("agr starts");
    {
        let mut i = child.stdin.take().unwrap();
        if let Some(s) = stdin {
            // A command that stops at a bad flag exits without reading its input: the pipe is
            // then closed, and what the command did is judged by its output and exit status.
            if let Err(e) = i.write_all(s.as_bytes()) {
                assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "writing agr's input: {e}");
            }
        }
    }
    child.wait_with_output().unwrap()
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// A fresh scratch folder under target/.
pub fn scratch(name: &str) -> PathBuf {
    let d = root().join("target").join("agr-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file under `dir`, relative path -> bytes.
pub fn tree(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.strip_prefix(dir).unwrap().display().to_string(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// Run `agr verify` with `args` into the build folder `build` (under target/agr-tests), at
/// most 1500 vectors on Icarus; assert that it passed with 0 mismatches on both simulators,
/// and return its standard output.
pub fn verify(args: &[&str], build: &str) -> String {
    let b = root().join("target").join("agr-tests").join(build);
    let mut all = vec!["verify"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--build", b.to_str().unwrap(), "--icarus-max", "1500"]);
    let o = run(&all, None);
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "agr {}\n{out}\n{err}", all.join(" "));
    assert!(out.contains(" 0 mismatches, 0 failed"), "{out}");
    for l in out.lines().filter(|l| l.starts_with("  ") && l.contains(" vectors checked,")) {
        assert!(l.contains(" PASS ") && l.contains(" 0 mismatches"), "{l}");
    }
    assert_eq!(out.matches("verilator PASS").count(), out.matches("icarus    PASS").count());
    out
}
