//! A simulator killed by a signal is reported as killed, with nothing checked, never as a
//! test that failed; one that exits without its PASS line says its exit code in words.

use std::os::unix::fs::PermissionsExt;

use testbench::sim::{run, Built, Simulator};

/// The tests of this file write an executable and run it; one at a time, since a child that
/// another test thread forks while the file is still open for writing keeps it busy
/// (ETXTBSY) until that child execs.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn fake_simulator(name: &str, script: &str) -> (Built, std::path::PathBuf) {
    let d = std::env::temp_dir().join(format!("agr-killed-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("obj")).unwrap();
    let sim = d.join("obj/sim");
    std::fs::write(&sim, format!("#!/bin/sh\n{script}\n")).unwrap();
    std::fs::set_permissions(&sim, std::fs::Permissions::from_mode(0o755)).unwrap();
    let vectors = d.join("v.hex");
    std::fs::write(&vectors, "0\n").unwrap();
    (Built { sim: Simulator::Verilator, dir: d, rebuilt: false, build_seconds: 0.0 }, vectors)
}

#[test]
fn a_killed_simulator_is_said_to_be_killed() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (built, vectors) = fake_simulator("kill", "echo started; kill -9 $$");
    let e = format!("{:#}", run(&built, &vectors, &[]).unwrap_err());
    assert!(e.contains("killed by signal 9 (SIGKILL)") && e.contains("nothing was checked"), "{e}");
    assert!(!e.contains("Some(") && !e.contains("None"), "{e}");
    std::fs::remove_dir_all(&built.dir).unwrap();
}

#[test]
fn a_simulator_that_ends_without_its_pass_line_names_its_exit_code() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (built, vectors) = fake_simulator("exit", "echo half way; exit 3");
    let r = run(&built, &vectors, &[]).unwrap();
    assert!(!r.passed);
    let m = r.messages.join(" ");
    assert!(m.contains("exit code 3") && m.contains("half way") && !m.contains("Some("), "{m}");
    std::fs::remove_dir_all(&built.dir).unwrap();
}

#[test]
fn a_testbench_that_stops_after_its_fail_line_is_a_failure_not_a_kill() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    // Verilator turns the testbench's `$stop` into SIGABRT after the FAIL line.
    let (built, vectors) = fake_simulator("stop", "echo 'MISMATCH vector 3: x'; echo 'FAIL 1 mismatches in 9 vectors'; kill -6 $$");
    let r = run(&built, &vectors, &[]).unwrap();
    assert!(!r.passed && r.mismatches == 1, "{r:?}");
    std::fs::remove_dir_all(&built.dir).unwrap();
}
