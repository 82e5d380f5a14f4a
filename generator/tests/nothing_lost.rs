//! Nothing lost, nothing silently wrong: regenerating keeps what agr did not write, every
//! `eval` input line gets one output line, vector files stream in bounded memory, a CSV is one
//! table, a package's module names cannot collide, and a derivation reports its real reason.

mod common;

use common::{run, scratch};

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

#[test]
fn regenerating_a_package_keeps_the_files_agr_did_not_write() {
    let d = scratch("keep-user-files");
    let pk = d.join("pk");
    let gen = |extra: &[&str]| {
        let mut args = vec!["generate", "cordic", "--preset", "paper", "--arch", "iterative", "--out", pk.to_str().unwrap()];
        args.extend_from_slice(extra);
        run(&args, None)
    };
    assert!(gen(&[]).status.success());
    // What a user adds: notes, a constraints file in a folder of their own, a link, an empty folder.
    std::fs::write(pk.join("notes.txt"), "mine").unwrap();
    std::fs::create_dir_all(pk.join("constraints")).unwrap();
    std::fs::write(pk.join("constraints/board.pcf"), "set_io clk 21").unwrap();
    std::os::unix::fs::symlink("notes.txt", pk.join("notes.link")).unwrap();
    std::fs::create_dir_all(pk.join("empty")).unwrap();
    let o = gen(&[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("kept 4 files") && out.contains("notes.txt") && out.contains("constraints/board.pcf"), "{out}");
    assert_eq!(std::fs::read_to_string(pk.join("notes.txt")).unwrap(), "mine");
    assert_eq!(std::fs::read_to_string(pk.join("constraints/board.pcf")).unwrap(), "set_io clk 21");
    assert_eq!(std::fs::read_link(pk.join("notes.link")).unwrap(), std::path::Path::new("notes.txt"));
    assert!(pk.join("empty").is_dir());
    // params.json lists the package's own files, and only those.
    let params: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(pk.join("params.json")).unwrap()).unwrap();
    let files: Vec<&str> = params["files"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
    assert!(files.contains(&"params.json") && files.contains(&"cordic_paper_iterative.v") && !files.contains(&"notes.txt"), "{files:?}");
    for f in &files {
        assert!(pk.join(f).is_file(), "{f} listed and written");
    }
    // A file of the user's where the new package writes one: refused, naming it; nothing changed.
    std::fs::write(pk.join("mine.v"), "// the user's").unwrap();
    let before = common::tree(&pk);
    let o = gen(&["--name", "mine"]);
    assert!(!o.status.success());
    let e = text(&o.stderr);
    assert!(e.contains("mine.v") && e.contains("--force") && e.contains("`out`"), "{e}");
    assert_eq!(common::tree(&pk), before, "nothing touched");
    // --force replaces that file only; agr's own files of the old name go, the user's stay.
    let o = gen(&["--name", "mine", "--force"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(std::fs::read_to_string(pk.join("mine.v")).unwrap().contains("module mine"));
    assert!(!pk.join("cordic_paper_iterative.v").exists() && pk.join("notes.txt").is_file() && pk.join("constraints/board.pcf").is_file());
    let hidden: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).filter(|n| n.starts_with('.')).collect();
    assert!(hidden.is_empty(), "no temporaries left: {hidden:?}");
    // `generate all` keeps a user's file in a preset's folder as well.
    let all = d.join("all");
    assert!(run(&["generate", "all", "--out", all.to_str().unwrap()], None).status.success());
    std::fs::write(all.join("texture_paper/wrapper.v"), "// mine").unwrap();
    let o = run(&["generate", "all", "--out", all.to_str().unwrap()], None);
    assert!(o.status.success() && text(&o.stdout).contains("wrapper.v"), "{}", text(&o.stderr));
    assert_eq!(std::fs::read_to_string(all.join("texture_paper/wrapper.v")).unwrap(), "// mine");
}

#[test]
fn every_eval_line_gets_exactly_one_output_line() {
    let brick = common::root().join("data/brick.png");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["eval", "cordic", "--preset", "paper"], r#"{"theta": 0.1, "phi": 0.2}"#),
        (vec!["eval", "cordic2d-cascade", "--preset", "paper"], r#"{"theta": 0.1, "phi": 0.2}"#),
        (vec!["eval", "interp", "--preset", "paper"], r#"{"a": [1, 0, 0], "b": [0, 1, 0], "steps": 3}"#),
        (vec!["eval", "sampler", "--texture", brick.to_str().unwrap()], r#"{"s": 0.3, "t": 0.7, "lod": 1.5}"#),
    ];
    for (args, good) in cases {
        // A good line, one with a byte that is not UTF-8, a blank and a whitespace line, a NaN,
        // an array, a good line ended by CR LF, and a last line without its newline.
        let mut input: Vec<u8> = Vec::new();
        input.extend_from_slice(good.as_bytes());
        input.extend_from_slice(b"\n{\"theta\": 0.1,\xff}\n\n   \n{\"theta\": NaN}\n[1, 2]\n");
        input.extend_from_slice(good.as_bytes());
        input.extend_from_slice(b"\r\n");
        input.extend_from_slice(good.as_bytes());
        let o = {
            use std::io::Write;
            let mut c = common::agr();
            c.args(&args).stdin(std::process::Stdio::piped()).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped());
            let mut child = c.spawn().unwrap();
            child.stdin.take().unwrap().write_all(&input).unwrap();
            child.wait_with_output().unwrap()
        };
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o.stderr));
        let out = text(&o.stdout);
        let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{args:?}: `{l}`: {e}"))).collect();
        assert_eq!(lines.len(), 8, "{args:?}: one output line per input line:\n{out}");
        let errors: Vec<(u64, String)> = lines.iter().filter_map(|v| Some((v.get("line")?.as_u64()?, v.get("error")?.as_str()?.to_string()))).collect();
        assert_eq!(errors.iter().map(|e| e.0).collect::<Vec<_>>(), vec![2, 3, 4, 5, 6], "{args:?}: {errors:?}");
        assert!(errors[0].1.contains("UTF-8") && errors[1].1.contains("empty") && errors[3].1.contains("NaN") && errors[4].1.contains("object"), "{errors:?}");
        // The good lines answer alike, CR LF or not, last line or not.
        assert!(lines[0].get("error").is_none() && lines[0] == lines[6] && lines[6] == lines[7], "{args:?}: {out}");
        let e = text(&o.stderr);
        assert!(e.contains("stdin line 2:") && e.contains("stdin line 6:"), "{e}");
        for internal in ["struct In", "line 1 column"] {
            assert!(!e.contains(internal), "{args:?}: `{internal}` in {e}");
        }
    }
    // A field is named by its name.
    let o = run(&["eval", "cordic", "--preset", "paper"], Some("{\"theta\": 0, \"phi\": 0, \"iters\": -1}\n"));
    assert!(text(&o.stdout).contains("field `iters`"), "{}", text(&o.stdout));
}

/// `agr vectors` holds no vector in memory past a batch: under an address-space limit that
/// the in-memory file of the same count would exceed several times over, it writes the file.
#[test]
fn vector_files_stream_in_bounded_memory() {
    use std::os::unix::process::CommandExt;
    let d = scratch("vectors-memory");
    let out = d.join("v.hex");
    let mut c = common::agr();
    // 10 M vectors: in memory, 24 bytes of input, a 48-byte row and its text each (over 1 GB).
    c.args(["vectors", "cordic", "--preset", "paper", "--count", "10000000", "--out", out.to_str().unwrap()]);
    // SAFETY: between fork and exec only setrlimit, which is async-signal-safe.
    unsafe {
        c.pre_exec(|| {
            let lim = libc::rlimit { rlim_cur: 512 << 20, rlim_max: 512 << 20 };
            libc::setrlimit(libc::RLIMIT_AS, &lim);
            Ok(())
        });
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    // The header's count, the hard cases and the vectors: one line each after the two comments.
    let lines = std::io::BufRead::lines(std::io::BufReader::new(std::fs::File::open(&out).unwrap())).count();
    let head = std::fs::read_to_string(&out).map(|t| t.lines().next().unwrap().to_string()).unwrap();
    let count: u64 = head.split("count=").nth(1).unwrap().split_whitespace().next().unwrap().parse().unwrap();
    assert!(count > 10_000_000 && lines as u64 == count + 3, "{head}: {lines} lines");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_savings_csv_is_one_table_with_no_empty_columns_for_unused_effects() {
    for (scene, textured) in [("scenes/teapot_cordic.toml", false), ("scenes/cube_textured_moving.toml", true)] {
        let o = run(&["report", "savings", common::root().join(scene).to_str().unwrap(), "--frames", "0..1", "--format", "csv"], None);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let out = text(&o.stdout);
        let rows: Vec<Vec<&str>> = out.lines().map(|l| l.split(',').collect()).collect();
        assert_eq!(rows[0][0], "object", "{out}");
        assert!(rows.iter().all(|r| r.len() == rows[0].len()), "every row as wide as the header:\n{out}");
        assert_eq!(rows.iter().filter(|r| r[0] == "object").count(), 1, "one header:\n{out}");
        assert_eq!(rows[0].iter().any(|h| h.contains("bilinear")), textured, "{scene}: {out}");
    }
}

#[test]
fn package_names_that_collide_or_overflow_are_refused_before_anything_is_written() {
    let d = scratch("names");
    for (name, what) in [("tb".to_string(), "testbench"), ("n".repeat(250), "255")] {
        let out = d.join("p");
        let o = run(&["generate", "cordic", "--preset", "paper", "--name", &name, "--out", out.to_str().unwrap()], None);
        let e = text(&o.stderr);
        assert!(!o.status.success() && e.contains("`name`") && e.contains(what), "{e}");
        assert!(!out.exists());
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
}

#[test]
fn a_derivation_reports_the_first_real_reason() {
    for (args, want) in [
        (vec!["--width", "12", "--iterations", "12", "--rom-iterations", "10"], "--force-large-rom"),
        (vec!["--width", "12", "--iterations", "60"], "1..=48"),
        (vec!["--width", "12", "--iterations", "12", "--rom-iterations", "13"], "R = 13 exceeds"),
    ] {
        let mut a = vec!["cordic", "info"];
        a.extend_from_slice(&args);
        let o = run(&a, None);
        let e = text(&o.stderr);
        assert!(!o.status.success() && e.contains(want) && !e.contains("no faithful"), "{args:?}: {e}");
    }
    // A core that cannot be faithful is derived against the bound for radian inputs, the one
    // `cordic info` marks for the row of N, and both bounds are named.
    let o = run(&["cordic", "info", "--width", "12", "--iterations", "12", "--rom-iterations", "3", "--json"], None);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("for radian inputs") && e.contains("for binary-angle inputs"), "{e}");
    let derived: f64 = e.split("for radian inputs: ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    // No guard or angle bits in the search range give a smaller radian bound by more than 0.01.
    for g in [8u32, 10, 12, 16] {
        for a in [13u32, 16, 20, 24] {
            let o = run(&["cordic", "info", "--width", "12", "--iterations", "12", "--rom-iterations", "3", "--guard-bits", &g.to_string(), "--angle-bits", &a.to_string(), "--json"], None);
            let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap_or_else(|e| panic!("{e}: {}", text(&o.stdout)));
            let b = v["modes"].as_array().unwrap().iter().find(|m| m["iters"] == 12).unwrap()["bound"]["radians_ulps"].as_f64().unwrap();
            assert!(b >= derived - 0.01, "G = {g}, A = {a}: {b} < derived {derived}");
        }
    }
}

/// The invocations a package's file list names work as written, from another folder and from
/// inside the package, on Verilator, Icarus and Yosys.
#[test]
fn a_file_list_reads_from_any_folder_as_it_says() {
    let d = scratch("file-list");
    let pkg = d.join("pkg");
    assert!(run(&["generate", "cordic", "--preset", "paper", "--name", "fl", "--out", pkg.to_str().unwrap()], None).status.success());
    let list = std::fs::read_to_string(pkg.join("fl.f")).unwrap();
    let elsewhere = d.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let p = pkg.to_str().unwrap();
    let mut commands = 0;
    for line in list.lines().filter_map(|l| l.strip_prefix("//   ")) {
        let cmd = line.split("  (").next().unwrap().trim().replace("PKG", p);
        let words: Vec<String> = if let Some(script) = cmd.strip_prefix("yosys -p ") {
            vec!["yosys".into(), "-q".into(), "-p".into(), script.trim_matches('\'').to_string()]
        } else {
            cmd.split_whitespace().map(str::to_string).collect()
        };
        let mut c = std::process::Command::new(&words[0]);
        c.args(&words[1..]).current_dir(&elsewhere);
        match words[0].as_str() {
            "verilator" => c.args(["--lint-only", "-Wall", "--top-module", "fl"]),
            "iverilog" => c.args(["-o", "/dev/null"]),
            _ => &mut c,
        };
        let o = c.output().unwrap();
        assert!(o.status.success(), "`{cmd}`: {}{}", text(&o.stdout), text(&o.stderr));
        commands += 1;
    }
    assert_eq!(commands, 3, "{list}");
    for (tool, args) in [("verilator", vec!["--lint-only", "-Wall", "--top-module", "fl", "-f", "fl.f"]), ("iverilog", vec!["-c", "fl.f", "-o", "/dev/null"])] {
        let o = std::process::Command::new(tool).args(&args).current_dir(&pkg).output().unwrap();
        assert!(o.status.success(), "{tool}: {}", text(&o.stderr));
    }
}

/// params.json gives the top module's latency and interval as integers, per runtime mode and at
/// the slowest, and every module's header says the same; an AXI4-Stream wrapper counts its
/// skid register, an iterative core has its formula beside the integers.
#[test]
fn latency_is_the_top_modules_in_integers_per_mode_in_params_and_headers() {
    let d = scratch("latency");
    for (args, axis) in [
        (vec!["--preset", "paper"], false),
        (vec!["--preset", "paper", "--interface", "axis"], true),
        (vec!["--preset", "paper", "--arch", "iterative"], false),
        (vec!["--preset", "paper", "--arch", "iterative", "--interface", "axis"], true),
    ] {
        let out = d.join(args.join("_").replace("--", ""));
        let mut a = vec!["generate", "cordic", "--out", out.to_str().unwrap()];
        a.extend_from_slice(&args);
        assert!(run(&a, None).status.success());
        let p: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("params.json")).unwrap()).unwrap();
        let modes: Vec<u64> = p["config"]["modes"].as_array().unwrap().iter().map(|m| m.as_u64().unwrap()).collect();
        let per: Vec<u64> = modes.iter().map(|m| p["latency_per_mode"][m.to_string()].as_u64().unwrap_or_else(|| panic!("{args:?}: {p}"))).collect();
        let slowest = modes.iter().zip(&per).max_by_key(|(m, _)| **m).map(|(_, l)| *l).unwrap();
        assert_eq!(p["latency"].as_u64(), Some(slowest), "{args:?}");
        assert!(p["cycles_per_vector"].is_u64() && p["cycles_per_vector_per_mode"].is_object(), "{args:?}: {p}");
        // The latency the pipeline picture draws for the top is the same number.
        let svg = std::fs::read_to_string(out.join("pipeline.svg")).unwrap();
        let stages = svg.matches("<rect").count() - 1;
        if args.contains(&"iterative") {
            assert_eq!(p["latency_formula"].as_str().map(|f| f.starts_with("iters - 5 + ")), Some(true), "{p}");
        } else {
            assert_eq!(stages as u64, slowest, "{args:?}");
        }
        // The top's header states the top's latency.
        let top = std::fs::read_to_string(out.join(format!("{}.v", p["top"].as_str().unwrap()))).unwrap();
        let line = top.lines().find(|l| l.starts_with("//   latency ")).unwrap_or_else(|| panic!("{args:?}: no latency line"));
        if per.iter().all(|&l| l == per[0]) {
            assert!(line.ends_with(&format!("= {} cycles in every mode", per[0])), "{line}");
        } else {
            for (m, l) in modes.iter().zip(&per) {
                assert!(line.contains(&format!("{m}: {l}")), "{line}");
            }
        }
        if axis {
            let core = std::fs::read_to_string(out.join(format!("{}.v", p["core_top"].as_str().unwrap()))).unwrap();
            let inner = core.lines().find(|l| l.starts_with("//   latency ")).unwrap();
            let n = |l: &str| l.split('=').nth(1).unwrap().split_whitespace().find_map(|w| w.trim_end_matches(',').parse::<u64>().ok()).unwrap();
            assert!(n(line) > n(inner) || line.contains(':'), "the wrapper's latency counts its skid register: {line} / {inner}");
        }
    }
}

/// A second verify into the same build folder says that it replaced the report there.
#[test]
fn a_verify_that_replaces_a_report_says_so() {
    let b = scratch("verify-twice");
    let run_once = || {
        let o = run(&["verify", "cordic", "--width", "4", "--count", "10", "--no-synth", "--no-lint", "--sim", "icarus", "--build", b.to_str().unwrap()], None);
        assert!(o.status.success(), "{}", text(&o.stderr));
        text(&o.stdout)
    };
    let first = run_once();
    assert!(first.contains("report in ") && !first.contains("replacing"), "{first}");
    let second = run_once();
    assert!(second.contains("(replacing the report that was there)"), "{second}");
}

/// One convention for machine-readable output: every command that prints a result takes
/// `--format md|csv|json` on standard output; its CSV is one table (one header, every row as
/// wide) and its JSON parses. `vectors` and `verify` draw the same number of random vectors
/// when `--count` is not given.
#[test]
fn every_result_command_takes_the_same_format_flag() {
    let commands: [&[&str]; 5] = [
        &["cordic", "info", "--width", "8", "--iterations", "8"],
        &["cordic", "error", "--width", "6", "--iterations", "6", "--samples", "1000"],
        &["hvp", "csf", "--rho", "2", "--velocity", "4"],
        &["hvp", "decide", "--speed", "5", "--distance", "20", "--rho", "4"],
        &["report", "rom", "--width", "8", "--iterations", "8", "--no-synth"],
    ];
    for c in commands {
        for f in ["md", "csv", "json"] {
            let mut args = c.to_vec();
            args.extend_from_slice(&["--format", f]);
            let o = run(&args, None);
            let out = text(&o.stdout);
            assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
            match f {
                "json" => assert!(serde_json::from_str::<serde_json::Value>(&out).is_ok(), "{args:?}: {out}"),
                "csv" => {
                    let lines: Vec<&str> = out.lines().collect();
                    assert!(lines.len() >= 2, "{args:?}: {out}");
                    let width = lines[0].split(',').count();
                    assert!(lines.iter().all(|l| l.split(',').count() == width), "{args:?}: not one table: {out}");
                }
                _ => assert!(!out.trim().is_empty() && serde_json::from_str::<serde_json::Value>(&out).is_err(), "{args:?}"),
            }
        }
    }
    let default_of = |args: &[&str]| -> String {
        let h = text(&run(args, None).stdout);
        let l = h.lines().skip_while(|l| !l.contains("--count")).take(4).collect::<Vec<_>>().join(" ");
        l.split("[default: ").nth(1).and_then(|x| x.split(']').next()).unwrap_or_else(|| panic!("no --count default in {args:?}: {l}")).to_string()
    };
    let v = default_of(&["vectors", "cordic", "--help"]);
    assert_eq!(v, default_of(&["verify", "cordic", "--help"]));
    assert_eq!(v, default_of(&["vectors", "cordic2d-cascade", "--help"]));
    assert_eq!(v, default_of(&["verify", "cordic2d-cascade", "--help"]));
}
