//! The Python golden module (`python/`, PyO3 + maturin) and its cocotb testbenches, with the
//! real tools: the manual's Python lines (docs/python.md) run as written (the wheel built and installed by pip
//! through maturin, the module used, a cocotb testbench run on Icarus); the module's pytest
//! tests; the module against agr's own command line on the same inputs (the bindings convert
//! nothing differently); the cocotb testbench of each core on packages agr generates (CORDIC
//! pipelined and iterative at several widths, the interpolator, the texture unit with and
//! without the MAC reductions, a CORDIC and an interpolator behind their AXI4-Stream
//! wrappers); and a package whose RTL was broken on purpose fails its testbench. maturin, numpy, cocotb and pytest come from agr's tools environment
//! (scripts/install-python, which scripts/test runs).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use common::{root, run, scratch};

/// agr's tools environment (scripts/install-venv-tool), which must hold the Python tools.
fn venv() -> PathBuf {
    let v = testbench::ecp5::venv_dir();
    for tool in ["python3", "maturin", "cocotb-config", "pytest"] {
        assert!(v.join("bin").join(tool).is_file(), "{}/bin/{tool} is missing: run scripts/install-python (scripts/test does)", v.display());
    }
    v
}

/// A shell command with the tools environment first on PATH (as if activated), in `dir`.
/// The wheel builds with the quick `wheel` profile and the environment's own maturin (the
/// The manual's `pip install ./python` builds the release profile, in an isolated build
/// environment); its cargo build goes to target/python (this test binary's cargo holds no
/// lock there).
fn shell(dir: &Path, line: &str) -> Output {
    let bin = venv().join("bin");
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()))).unwrap();
    let o = Command::new("bash")
        .args(["-c", line])
        .current_dir(dir)
        .env("PATH", path)
        .env("VIRTUAL_ENV", venv())
        .env("MATURIN_PEP517_ARGS", "--profile wheel")
        .env("PIP_NO_BUILD_ISOLATION", "false")
        .env("CARGO_TARGET_DIR", root().join("target/python"))
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .output()
        .unwrap();
    eprintln!("$ {line}\n{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    o
}

fn ok(o: &Output, what: &str) -> String {
    assert!(o.status.success(), "{what} failed ({}):\n{}{}", o.status, String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The shell lines of the manual's Python page (its first `sh` block).
fn readme_lines() -> Vec<String> {
    let readme = std::fs::read_to_string(root().join("docs/python.md")).unwrap();
    let at = readme.find("# Python golden model and cocotb").expect("docs/python.md has the section `# Python golden model and cocotb`");
    let rest = &readme[at..];
    let start = rest.find("```sh\n").expect("the section has a sh block") + 6;
    let end = start + rest[start..].find("```").unwrap();
    rest[start..end].lines().map(|l| l.split(" # ").next().unwrap().trim().to_string()).filter(|l| !l.is_empty()).collect()
}

/// The manual's install line, once per test binary: the module is installed in the tools
/// environment before any test uses it.
fn installed() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        let lines = readme_lines();
        assert!(lines[0].starts_with("pip install "), "the Python section starts with its install line: {lines:?}");
        ok(&shell(&root(), &lines[0]), &lines[0]);
    });
}

/// A Python program's standard output, run by the tools environment's python3.
fn python(program: &str) -> String {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    installed();
    let dir = root().join("target/agr-tests/python-snippets");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join(format!("p{}.py", N.fetch_add(1, Ordering::SeqCst)));
    std::fs::write(&f, program).unwrap();
    ok(&shell(&root(), &format!("python3 {}", f.display())), "python3")
}

#[test]
fn readme_python_lines_run_as_written() {
    installed();
    let lines = readme_lines();
    assert_eq!(lines.len(), 3, "install and use in three lines: {lines:?}");
    // The use line prints a raw (x, y, z) and a bound; the same vector from agr itself.
    let out = ok(&shell(&root(), &lines[1]), &lines[1]);
    let tuple: Vec<i64> = out.trim().trim_start_matches('(').split(')').next().unwrap().split(',').map(|v| v.trim().parse().unwrap()).collect();
    assert_eq!(tuple.len(), 3, "{out}");
    let max = (1i64 << 9) - 1;
    assert!(tuple.iter().all(|v| (-max - 1..=max).contains(v)), "{out}");
    // The cocotb line: the testbench passes on the committed preset.
    let o = shell(&root(), &lines[2]);
    let text = ok(&o, &lines[2]) + &String::from_utf8_lossy(&o.stderr);
    assert!(text.contains("1 cocotb test(s), 0 failed"), "{text}");
    assert!(text.contains("all equal to the golden model"), "{text}");
}

#[test]
fn module_pytest_suite_passes() {
    installed();
    let o = shell(&root(), "python3 -m pytest -q -p no:cacheprovider python/tests");
    let text = ok(&o, "pytest");
    assert!(text.contains(" passed") && !text.contains("failed"), "{text}");
}

/// The module's results equal agr's on the same inputs: radians through both, the CORDIC and
/// the cascade at several iteration counts, and interpolator spans (set-up and vectors).
#[test]
fn module_equals_agr_command_line() {
    let angles: Vec<(f64, f64, u32)> = (0..40).map(|k| (-3.1 + 0.157 * k as f64, -1.5 + 0.075 * k as f64, [6, 8, 10][k % 3])).collect();
    for preset in ["paper", "accurate"] {
        let iters_of = |i: u32| if preset == "paper" { i } else { 10 + i / 2 };
        let lines: String = angles.iter().map(|&(t, p, i)| format!("{{\"theta\": {t}, \"phi\": {p}, \"iters\": {}}}\n", iters_of(i))).collect();
        let o = run(&["eval", "cordic", "--preset", preset], Some(&lines));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let want: Vec<Vec<i64>> = String::from_utf8_lossy(&o.stdout).lines().map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["raw"].as_array().unwrap().iter().map(|v| v.as_i64().unwrap()).collect()).collect();
        let list: String = angles.iter().map(|&(t, p, i)| format!("({t}, {p}, {}),", iters_of(i))).collect();
        let got = python(&format!(
            "import json, agr_golden as agr\nc = agr.Cordic(preset='{preset}')\nfor t, p, i in [{list}]:\n    print(json.dumps(list(c.eval(c.theta_to_raw(t), c.phi_to_raw(p), i))))\n"
        ));
        let got: Vec<Vec<i64>> = got.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(got.len(), angles.len());
        assert_eq!(got, want, "{preset}: agr_golden.Cordic.eval differs from agr eval cordic");
        // The cascade of the same preset, in its modes (the accurate one runs N alone).
        let iters_c = |i: u32| if preset == "paper" { i } else { 18 };
        let lines: String = angles.iter().map(|&(t, p, i)| format!("{{\"theta\": {t}, \"phi\": {p}, \"iters\": {}}}\n", iters_c(i))).collect();
        let o = run(&["eval", "cordic2d-cascade", "--preset", preset], Some(&lines));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let want: Vec<Vec<i64>> = String::from_utf8_lossy(&o.stdout).lines().map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["raw"].as_array().unwrap().iter().map(|v| v.as_i64().unwrap()).collect()).collect();
        let list: String = angles.iter().map(|&(t, p, i)| format!("({t}, {p}, {}),", iters_c(i))).collect();
        let got = python(&format!(
            "import json, agr_golden as agr\nc = agr.Cascade(preset='{preset}')\nfor t, p, i in [{list}]:\n    print(json.dumps(list(c.eval(c.theta_to_raw(t), c.phi_to_raw(p), i))))\n"
        ));
        let got: Vec<Vec<i64>> = got.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(got, want, "{preset}: agr_golden.Cascade.eval differs from agr eval cordic2d-cascade");
    }
    let pairs = [([1.0, 0.0, 0.0], [0.0, 0.6, 0.8], 3), ([0.0, 0.0, 1.0], [0.5, -0.5, 0.1], 7), ([-1.0, 0.05, 0.0], [-1.0, -0.05, 0.0], 11), ([0.3, 0.4, 0.5], [0.3, 0.4, 0.5], 4)];
    let lines: String = pairs.iter().map(|(a, b, n)| format!("{{\"a\": {a:?}, \"b\": {b:?}, \"steps\": {n}}}\n")).collect();
    let o = run(&["eval", "interp", "--preset", "paper", "--iters", "8"], Some(&lines));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want: Vec<(Vec<i64>, Vec<Vec<i64>>)> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            let s = &v["span"];
            let span = ["theta0", "phi0", "dtheta", "dphi", "steps"].iter().map(|k| s[k].as_i64().unwrap()).collect();
            let vecs = v["vectors"].as_array().unwrap().iter().map(|x| x["raw"].as_array().unwrap().iter().map(|c| c.as_i64().unwrap()).collect()).collect();
            (span, vecs)
        })
        .collect();
    let list: String = pairs.iter().map(|(a, b, n)| format!("({a:?}, {b:?}, {n}),")).collect();
    let got = python(&format!(
        "import json, agr_golden as agr\nit = agr.Interp(preset='paper')\nfor a, b, n in [{list}]:\n    s = it.setup(it.to_polar(tuple(a)), it.to_polar(tuple(b)), n)\n    print(json.dumps([list(s), it.span(s, 8).tolist()]))\n"
    ));
    let got: Vec<(Vec<i64>, Vec<Vec<i64>>)> = got.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(got, want, "agr_golden.Interp differs from agr eval interp");
    // The mip-chain sampler: every field of every answer, trilinear and bilinear, an explicit
    // LOD and derivatives, the texture's own format and a converted one.
    let samples = [(0.1, 0.2, "\"lod\": 1.3"), (0.77, 0.05, "\"lod\": -0.4"), (0.5, 0.5, "\"lod\": 9.0"), (0.31, 0.93, "\"ds_dx\": 0.01, \"dt_dx\": 0.002, \"ds_dy\": -0.004, \"dt_dy\": 0.02")];
    let tex = root().join("data").join("brick.png");
    let tex = tex.to_str().unwrap();
    for (filter, flags, kw) in [("trilinear", vec![], ""), ("bilinear", vec!["--preset", "paper-reduced", "--channels", "1"], ", preset='paper-reduced', channels=1")] {
        let lines: String = samples.iter().map(|(s, t, l)| format!("{{\"s\": {s}, \"t\": {t}, {l}}}\n")).collect();
        let mut args = vec!["eval", "sampler", "--texture", tex, "--filter", filter];
        args.extend(flags.iter().copied());
        let o = run(&args, Some(&lines));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let want: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        let calls: String = samples.iter().map(|(s, t, l)| format!("    print(json.dumps(sm.sample({s}, {t}, {})))\n", l.replace("\"", "").replace(": ", "="))).collect();
        let got = python(&format!("import json, agr_golden as agr\nsm = agr.Sampler({tex:?}, filter='{filter}'{kw})\nif True:\n{calls}"));
        let got: Vec<serde_json::Value> = got.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(got, want, "{filter}: agr_golden.Sampler differs from agr eval sampler");
    }
}

/// Generate a package with agr into `dir/name`.
fn generate(dir: &Path, core: &str, name: &str, flags: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec!["generate", core, "--name", name, "--out"];
    let o = out.to_string_lossy().into_owned();
    args.push(&o);
    args.extend_from_slice(flags);
    let r = run(&args, None);
    assert!(r.status.success(), "agr {}: {}", args.join(" "), String::from_utf8_lossy(&r.stderr));
    out
}

/// run.py on a package: (passed, everything it printed).
fn cocotb(pkg: &Path, vectors: u32) -> (bool, String) {
    installed();
    let build = pkg.with_extension("sim");
    let o = shell(&root(), &format!("python3 python/cocotb_tb/run.py {} --vectors {vectors} --seed 3 --build-dir {}", pkg.display(), build.display()));
    (o.status.success(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

#[test]
fn cocotb_testbench_of_each_core_passes() {
    let dir = scratch("python-cocotb");
    let packages = [
        generate(&dir, "cordic", "py_paper_iter_rr", &["--preset", "paper", "--arch", "iterative", "--rom-register"]),
        generate(&dir, "cordic", "py_w8_compressor", &["--width", "8", "--adder", "compressor"]),
        generate(&dir, "cordic", "py_accurate_fs2", &["--preset", "accurate", "--front-steps", "2", "--rom-register"]),
        generate(&dir, "vinterp", "py_vinterp_paper", &["--preset", "paper"]),
        generate(&dir, "texture", "py_tex_reduced", &["--preset", "paper-reduced"]),
        generate(&dir, "texture", "py_tex_lerp8_c3", &["--preset", "lerp8", "--channels", "3", "--texel-bits", "6"]),
        // Behind the AXI4-Stream wrappers: test_axis.py, test_axis_texture.py.
        generate(&dir, "cordic", "py_axis_iter", &["--preset", "paper", "--arch", "iterative", "--interface", "axis"]),
        // The stream options: random aclken, TLAST and user bits checked, no TREADY.
        generate(&dir, "cordic", "py_axis_nb_opts", &["--preset", "paper", "--arch", "pipelined", "--interface", "axis", "--axis-flow", "non-blocking", "--aclken", "--tlast", "--tuser-bits", "5"]),
        generate(&dir, "cordic", "py_axis_iter_opts", &["--preset", "paper", "--arch", "iterative", "--interface", "axis", "--aclken", "--tlast", "--tuser-bits", "3"]),
        generate(&dir, "vinterp", "py_axis_vinterp", &["--preset", "paper", "--interface", "axis"]),
        generate(&dir, "texture", "py_axis_tex_c3", &["--preset", "lerp8", "--channels", "3", "--texel-bits", "6", "--tag-bits", "5", "--interface", "axis"]),
    ];
    for pkg in &packages {
        let (passed, text) = cocotb(pkg, 150);
        assert!(passed, "{}: cocotb failed:\n{text}", pkg.display());
        assert!(text.contains("1 cocotb test(s), 0 failed"), "{text}");
        assert!(text.contains("all equal to the golden model"), "{text}");
    }
}

#[test]
fn cocotb_testbench_fails_on_broken_rtl() {
    let dir = scratch("python-cocotb-broken");
    // The output register of x.
    let text = broken(&dir, "py_broken", &["--preset", "paper"], ".v", "x <= f_x;", "x <= f_x ^ 10'd1;", 20);
    assert!(text.contains("RTL (") && text.contains("golden model ("), "the failure names the vector and both results:\n{text}");
    // An err output that misses the elevations below -pi/2 fails too.
    broken(&dir, "py_broken_err", &["--preset", "paper"], "_range.v", "assign err = above | below;", "assign err = above;", 200);
    // A wrapper whose sideband moves on clocks with aclken low fails: the user bits and TLAST
    // slip away from their vectors.
    let axis = ["--preset", "paper", "--arch", "pipelined", "--interface", "axis", "--aclken", "--tlast", "--tuser-bits", "4"];
    let text = broken(&dir, "py_broken_side", &axis, ".v", "always @(posedge aclk) if (ce) side_d <=", "always @(posedge aclk) side_d <=", 200);
    assert!(text.contains("side ports"), "the failure names the side ports:\n{text}");
}

/// Generate the CORDIC package `name` with `args`, replace `from` (which it must hold) by `to`
/// in its file `<name><file>`, and run its cocotb testbench on `vectors` random vectors, which
/// must fail: what the run printed.
fn broken(dir: &Path, name: &str, args: &[&str], file: &str, from: &str, to: &str, vectors: u32) -> String {
    let pkg = generate(dir, "cordic", name, args);
    let path = pkg.join(format!("{name}{file}"));
    let v = std::fs::read_to_string(&path).unwrap();
    assert!(v.contains(from), "{}: no `{from}`, where the test breaks it", path.display());
    std::fs::write(&path, v.replace(from, to)).unwrap();
    let (passed, text) = cocotb(&pkg, vectors);
    assert!(!passed, "{name} (`{from}` made `{to}`) must fail:\n{text}");
    text
}
