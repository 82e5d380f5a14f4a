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

/// Generate `pkg` into the scratch folder `name` (under target/agr-tests), replace `from` (once
/// in the file ending in `file`) by `to`, and run `vectors` on both simulators: each must fail, and every mismatch must be a
/// vector that `bad` picks (the MISMATCH line names its vector index).
pub fn mutant(name: &str, pkg: &[&str], file: &str, from: &str, to: &str, vectors: &testbench::vectors::VectorFile, bad: impl Fn(usize) -> bool) {
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    let base = root().join("target").join("agr-tests").join(name);
    let pkg_dir = base.join("pkg");
    let _ = std::fs::remove_dir_all(&pkg_dir);
    let mut args = vec!["generate"];
    args.extend_from_slice(pkg);
    args.extend_from_slice(&["--out", pkg_dir.to_str().unwrap()]);
    let o = run(&args, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let path = std::fs::read_dir(&pkg_dir).unwrap().map(|e| e.unwrap().path()).find(|p| p.to_string_lossy().ends_with(file)).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.matches(from).count(), 1, "{name}: `{from}` in {}", path.display());
    std::fs::write(&path, text.replace(from, to)).unwrap();
    let vpath = base.join("v.hex");
    vectors.write(&vpath).unwrap();
    let pkg = Package::open(&pkg_dir).unwrap();
    for s in Simulator::ALL {
        let r = sim::run(&sim::build(&pkg, s, &base.join(s.name())).unwrap(), &vpath, &[]).unwrap();
        assert!(!r.passed, "{name}: {} passed the mutant", s.name());
        let idx: Vec<usize> = r.messages.iter().filter_map(|m| m.strip_prefix("MISMATCH vector ")?.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()).collect();
        assert!(!idx.is_empty(), "{name}: {:?}", r.messages);
        assert!(idx.iter().all(|&k| bad(k)), "{name}: {} flagged a vector the mutant does not touch: {:?}", s.name(), &r.messages[..r.messages.len().min(4)]);
    }
}
