//! The rotation cores' AXI4-Stream options (`--axis-flow`, `--aclken`, `--tlast`,
//! `--tuser-bits`) on both simulators: the 3D CORDIC (both architectures) and the cascade,
//! with random valid, ready and aclken, and with none of them stalled (the latency checked);
//! the ports, the stream layout and the latency a package states; the refusals; and mutants
//! of the sideband, the clock enable and the non-blocking handshake that the testbench must
//! catch.

mod common;
use common::{mutant, run, scratch, verify};

#[test]
fn the_stream_options_on_both_simulators() {
    let cases: &[&[&str]] = &[
        &["cordic", "--preset", "paper", "--interface", "axis", "--axis-flow", "non-blocking", "--aclken", "--tlast", "--tuser-bits", "5"],
        &["cordic", "--preset", "paper", "--interface", "axis", "--aclken", "--tlast", "--tuser-bits", "7"],
        &["cordic", "--preset", "paper", "--arch", "iterative", "--front-steps", "2", "--rom-register", "--interface", "axis", "--axis-flow", "non-blocking", "--tlast", "--tuser-bits", "2"],
        &["cordic", "--preset", "accurate", "--arch", "pipelined", "--phi-range", "unchecked", "--interface", "axis", "--tuser-bits", "1"],
        &["cordic2d-cascade", "--preset", "paper", "--interface", "axis", "--axis-flow", "non-blocking", "--aclken", "--tlast", "--tuser-bits", "4"],
        &["cordic2d-cascade", "--preset", "paper", "--interface", "axis", "--aclken", "--tlast"],
        // No runtime modes and no range flag: the user bits are all of TUSER, both ways.
        &["cordic2d-cascade", "--width", "6", "--iterations", "4", "--guard-bits", "2", "--angle-bits", "6", "--phi-range", "unchecked", "--interface", "axis", "--tuser-bits", "3"],
    ];
    for (k, args) in cases.iter().enumerate() {
        let mut a = args.to_vec();
        a.extend_from_slice(&["--count", "4000", "--no-synth"]);
        verify(&a, &format!("axis-opt{k}"));
    }
    // Nothing stalled: a beat per clock in, and each result the stated latency after its
    // input (the core's alone without the skid buffer).
    for (k, args) in [
        &["--axis-flow", "non-blocking", "--aclken", "--tlast", "--tuser-bits", "3"][..],
        &["--aclken", "--tlast", "--tuser-bits", "3"][..],
    ]
    .iter()
    .enumerate()
    {
        let mut a = vec!["cordic", "--preset", "paper", "--arch", "pipelined", "--interface", "axis", "--nostall", "--count", "4000", "--no-synth"];
        a.extend_from_slice(args);
        verify(&a, &format!("axis-nostall{k}"));
    }
}

fn params(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("params.json")).unwrap()).unwrap()
}

fn generate(dir: &std::path::Path, args: &[&str]) -> serde_json::Value {
    let mut a = vec!["generate"];
    a.extend_from_slice(args);
    a.extend_from_slice(&["--out", dir.to_str().unwrap()]);
    let o = run(&a, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    params(dir)
}

#[test]
fn the_ports_layout_and_latency_follow_the_options() {
    let base = scratch("axis-ports");
    let paper = ["cordic", "--preset", "paper"];
    let with = |more: &[&'static str]| -> Vec<&'static str> { paper.iter().copied().chain(more.iter().copied()).collect() };
    let core = generate(&base.join("ce"), &with(&["--arch", "pipelined"]));
    let plain = generate(&base.join("plain"), &with(&["--arch", "pipelined", "--interface", "axis"]));
    let nb = generate(&base.join("nb"), &with(&["--arch", "pipelined", "--interface", "axis", "--axis-flow", "non-blocking", "--aclken", "--tlast", "--tuser-bits", "6"]));
    let nbi = generate(&base.join("nbi"), &with(&["--arch", "iterative", "--interface", "axis", "--axis-flow", "non-blocking"]));
    let lat = |p: &serde_json::Value| p["latency"].as_u64().unwrap();
    // The skid buffer's register, or none.
    assert_eq!(lat(&plain), lat(&core) + 1);
    assert_eq!(lat(&nb), lat(&core));
    assert_eq!(nb["interface"]["extra_latency"], 0);
    let ports = |p: &serde_json::Value, side: &str| p["ports"][side].as_object().unwrap().clone();
    let (ins, outs) = (ports(&nb, "inputs"), ports(&nb, "outputs"));
    for p in ["aclken", "s_axis_tlast", "s_axis_tuser"] {
        assert!(ins.contains_key(p), "{p}: {ins:?}");
    }
    assert!(!ins.contains_key("m_axis_tready") && !outs.contains_key("s_axis_tready"), "{ins:?} {outs:?}");
    assert!(outs.contains_key("m_axis_tlast"));
    // TUSER: iters then the user bits in; err then the user bits out.
    let iters = core["ports"]["inputs"]["iters"].as_u64().unwrap();
    assert_eq!(ins["s_axis_tuser"].as_u64().unwrap(), iters + 6);
    assert_eq!(outs["m_axis_tuser"].as_u64().unwrap(), 1 + 6);
    let user = |stream: &str| nb["interface"][stream].as_array().unwrap().iter().find(|f| f["name"] == "user").unwrap().clone();
    assert_eq!(user("s_axis_tuser")["lsb"].as_u64().unwrap(), iters);
    assert_eq!(user("m_axis_tuser")["lsb"], 1);
    // The iterative core keeps s_axis_tready (it cannot take a vector per clock).
    assert!(ports(&nbi, "outputs").contains_key("s_axis_tready") && !ports(&nbi, "inputs").contains_key("m_axis_tready"));
    // The wrapper's header states its latency and its options; the datasheet explains the
    // new ports.
    let top = nb["top"].as_str().unwrap();
    let v = std::fs::read_to_string(base.join("nb").join(format!("{top}.v"))).unwrap();
    assert!(v.lines().any(|l| l.starts_with("//   latency ") && l.contains(&format!("= {} cycles", lat(&nb)))), "{}", &v[..2000.min(v.len())]);
    for p in ["axis_flow", "aclken", "tlast", "tuser_bits"] {
        assert!(v.lines().any(|l| l.starts_with(&format!("//   {p} "))), "{p}");
    }
    let sheet = std::fs::read_to_string(base.join("nb").join("datasheet.md")).unwrap();
    assert!(sheet.contains("`aclken`") && sheet.contains("the sink must take it"), "{sheet}");
    // A plain wrapper's header lists no stream options.
    let top = plain["top"].as_str().unwrap();
    let v = std::fs::read_to_string(base.join("plain").join(format!("{top}.v"))).unwrap();
    assert!(!v.contains("axis_flow"));
}

#[test]
fn the_stream_options_need_the_stream_interface() {
    let base = scratch("axis-refused");
    for (args, flag) in [
        (&["cordic", "--preset", "paper", "--aclken"][..], "`aclken`"),
        (&["cordic2d-cascade", "--preset", "paper", "--axis-flow", "non-blocking"][..], "`axis-flow`"),
        (&["cordic", "--preset", "paper", "--tlast"][..], "`tlast`"),
        (&["cordic", "--preset", "paper", "--interface", "axis", "--tuser-bits", "65"][..], "`tuser-bits`"),
    ] {
        let dir = base.join(flag.trim_matches('`'));
        let mut a = vec!["generate"];
        a.extend_from_slice(args);
        a.extend_from_slice(&["--out", dir.to_str().unwrap()]);
        let o = run(&a, None);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(flag), "{err}");
        assert!(!dir.exists(), "nothing written for a refused configuration");
    }
}

#[test]
fn mutants_of_the_sideband_the_clock_enable_and_the_handshake_are_caught() {
    use testbench::vectors::cordic as vc;
    let core = golden::cordic::Cordic::preset(golden::cordic::Preset::Paper);
    let inputs = vc::inputs(&core, 2000, 3, false).unwrap();
    let file = vc::file(&core, &inputs, 3);
    let with = |more: &[&'static str]| -> Vec<&'static str> { ["cordic", "--preset", "paper", "--interface", "axis"].into_iter().chain(more.iter().copied()).collect() };
    // The sideband shifting on every clock instead of with the core: it slips under stalls.
    mutant("axis-mutant-side", &with(&["--arch", "pipelined", "--tlast", "--tuser-bits", "4"]), "_axis_last_u4.v", "always @(posedge aclk) if (ce) side_d <=", "always @(posedge aclk) side_d <=", &file, |_| true);
    // A result leaving on an edge with aclken low: results are lost.
    mutant("axis-mutant-pop", &with(&["--arch", "pipelined", "--aclken"]), "_axis_ken.v", "wire pop = aclken & m_axis_tvalid & m_axis_tready;", "wire pop = m_axis_tvalid & m_axis_tready;", &file, |_| true);
    // The iterative core's sideband FIFO never read on: every other result has the wrong one.
    mutant("axis-mutant-fifo", &with(&["--arch", "iterative", "--tuser-bits", "3"]), "_axis_u3.v", "if (push) side_rp <= ~side_rp;", "if (1'b0) side_rp <= ~side_rp;", &file, |_| true);
    // Non-blocking iterative wrapper ready while the core is busy: the beats it takes then are
    // lost.
    mutant("axis-mutant-ready", &with(&["--arch", "iterative", "--axis-flow", "non-blocking"]), "_axis_nb.v", "assign s_axis_tready = aresetn & ~busy;", "assign s_axis_tready = aresetn;", &file, |_| true);
}
