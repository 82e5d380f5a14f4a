//! Each package's datasheet, as vendor IP has its product guide: the ports with their widths
//! and meaning, the top's own statement of its reset, enable, handshake and timing, the
//! latency and issue interval of every runtime mode, the error bound and the error measured
//! against the f64 reference per mode (from the golden model), the ROM, and a WaveDrom
//! waveform of one vector through the core. `datasheet.md` is for reading; the same content
//! is in params.json (`datasheet`) for tools. Everything comes from the package's params.json
//! and its top module: nothing is typed twice.

use std::fmt::Write as _;

use anyhow::{bail, Context, Result};
use golden::cordic::AnglePorts;
use serde::{Deserialize, Serialize};
use testbench::params::Params;

use crate::rtl::deliverables::{top_ports, Port};
use crate::rtl::emit::GeneratedFile;

/// Seeded random inputs (after the hard cases) of the measured error when a mode's input space
/// is too large to measure whole.
pub const SAMPLES: u64 = 100_000;
/// Their seed.
pub const SEED: u64 = 1;
/// The waveform's file in a package.
pub const WAVEFORM: &str = "waveform.json";

/// What a datasheet holds (params.json's `datasheet`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Datasheet {
    pub ports: Vec<PortRow>,
    /// The top module's own description of its ports, handshake and timing, line by line.
    pub interface: Vec<String>,
    pub modes: Vec<ModeRow>,
    /// How the measured error was measured.
    pub error_measured: String,
    /// The waveform file (WaveDrom JSON), when the core has one drawn.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub waveform: Option<String>,
}

/// One port of the top.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PortRow {
    pub name: String,
    pub direction: String,
    pub bits: u32,
    pub meaning: String,
}

/// One runtime mode: its cycles, its error bound and its measured error (output ulps).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ModeRow {
    pub mode: String,
    pub latency_cycles: u32,
    pub interval_cycles: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bound_ulps: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured_ulps: Option<f64>,
}

/// The rotation core behind a package's params (the 3D CORDIC of an interpolator).
enum Rotation {
    Cordic(golden::cordic::Cordic),
    Cascade(golden::cascade::Cascade),
}

fn rotation(params: &Params) -> Result<Option<Rotation>> {
    Ok(match params.core.as_str() {
        "cordic" => Some(Rotation::Cordic(golden::cordic::Cordic::new(serde_json::from_value(params.config.clone()).context("params: `config`")?)?)),
        "vinterp" => Some(Rotation::Cordic(golden::cordic::Cordic::new(serde_json::from_value(params.config["cordic"].clone()).context("params: `config.cordic`")?)?)),
        "cascade" => Some(Rotation::Cascade(golden::cascade::Cascade::new(serde_json::from_value(params.config.clone()).context("params: `config`")?)?)),
        _ => None,
    })
}

/// The meaning of a port of the top, from the core's configuration; an unknown port is an
/// error (every port a template declares has its line here).
fn meaning(params: &Params, rot: Option<&Rotation>, p: &Port) -> Result<String> {
    let iterative = params.arch == "iterative";
    let non_blocking = params.interface.as_ref().and_then(|i| i["flow"].as_str()) == Some("non-blocking");
    let (a, w, range) = match rot {
        Some(Rotation::Cordic(c)) => (c.angle_bits(), c.width(), c.phi_range()),
        Some(Rotation::Cascade(c)) => (c.angle_bits(), c.width(), c.phi_range()),
        None => (0, 0, golden::cordic::PhiRange::Unchecked),
    };
    let iters = match rot {
        Some(Rotation::Cordic(c)) => format!("runtime iterations, {}..{} (below acts as {0}, above as {1}); the modes measured: {}", c.config().rom_iterations, c.config().iterations, join(&c.config().modes)),
        Some(Rotation::Cascade(c)) => format!("iterations each 2D core runs, 1..{} (0 acts as 1, above as {0}); the modes measured: {}", c.config().iterations, join(&c.modes())),
        None => String::new(),
    };
    let field = |stream: &str| -> Result<String> {
        let fields = params.interface.as_ref().and_then(|i| i.get(stream)).and_then(|f| f.as_array()).with_context(|| format!("params.json: no `interface.{stream}` for port {}", p.name))?;
        let mut parts = Vec::new();
        for f in fields {
            let (name, lsb, bits) = (f["name"].as_str().unwrap_or("?"), f["lsb"].as_u64().unwrap_or(0), f["bits"].as_u64().unwrap_or(0));
            parts.push(format!("`{name}` [{}:{lsb}]", lsb + bits - 1));
        }
        Ok(format!("the fields {} (each sign-extended or zero-padded to whole bytes; params.json `interface.{stream}`)", parts.join(", ")))
    };
    Ok(match p.name.as_str() {
        "clk" => "clock; everything happens on its rising edge".into(),
        "rst" => "synchronous reset, active high; acts whatever ce is".into(),
        "ce" => "clock enable: low holds every register but the reset's".into(),
        "in_valid" if params.core == "texture" => "a beat is offered (taken on a clk_core edge with in_ready)".into(),
        "in_valid" => "an input vector is present on theta, phi (and iters); sampled with ce high".into(),
        "theta" => format!("azimuth, {a}-bit two's complement binary angle, full scale pi"),
        "phi" if range.has_err() => format!("elevation, {a}-bit two's complement binary angle; beyond [-pi/2, pi/2] it is {}ed and err is raised (--phi-range {range})", range),
        "phi" => format!("elevation, {a}-bit two's complement binary angle, in [-pi/2, pi/2]; beyond it the result is unspecified (--phi-range unchecked)"),
        "err" => crate::rtl::range::err_meaning(range),
        "iters" => iters,
        "out_valid" if params.core == "vinterp" => "x, y, z hold the next vector of the span".into(),
        "out_valid" => "x, y, z hold a result".into(),
        "done" => "x, y, z hold a new result (high for one ce-cycle); they keep it until the next done".into(),
        "busy" if params.core == "vinterp" => "the span's steps are being issued; the next start is taken when it is low".into(),
        "busy" => "the core holds a vector; a start is taken only when it is low".into(),
        "start" if params.core == "vinterp" => "take a span (theta0, phi0, dtheta, dphi, steps, iters) with ce high and busy low".into(),
        "start" if iterative => "take theta, phi and iters with ce high and busy low".into(),
        "x" => format!("cos phi cos theta, {w}-bit Q1.{}, saturated to [-1, 1 - 2^-{0}]", w - 1),
        "y" => format!("cos phi sin theta, {w}-bit Q1.{}, saturated", w - 1),
        "z" => format!("sin phi, {w}-bit Q1.{}, saturated", w - 1),
        "theta0" => format!("azimuth of the span's first vector, {a}-bit binary angle"),
        "phi0" => format!("elevation of the span's first vector, {a}-bit binary angle"),
        "dtheta" => "signed azimuth increment per step, with the DDA's extra fraction bits".into(),
        "dphi" => "signed elevation increment per step, with the DDA's extra fraction bits".into(),
        "steps" => "vectors in the span, 1..2^S - 1 (0 is ignored)".into(),
        "clk_full" => "the full-rate clock (trilinear mode)".into(),
        "clk_half" => "the half-rate clock (bilinear mode, the lower supply)".into(),
        "clk_core" => "the clock the filter runs on: clk_full or clk_half, as the mode selects".into(),
        "mode_req" => "the mode asked for: 0 trilinear, 1 bilinear (DVS)".into(),
        "mode" => "the mode in force: 0 trilinear, 1 bilinear".into(),
        "vdd_sel" => "the supply select for the voltage regulator: 1 the lower supply".into(),
        "in_ready" => "a beat is taken (low while a mode switch is pending)".into(),
        "in_pair" => "bilinear mode: unit B filters a second pixel in the same beat".into(),
        "tag_a" | "tag_b" => "a tag that travels with the pixel, returned on out_tag_a/b".into(),
        "texels_a" | "texels_b" => "the 2 x 2 texels of unit A (B), channels packed".into(),
        "xf_a" | "xf_b" | "yf_a" | "yf_b" => "the bilinear weight's fraction in x (y) of unit A (B)".into(),
        "lod_frac" => "trilinear mode: the blend weight between the two levels".into(),
        "out_valid_a" | "out_valid_b" => "texel_a (texel_b) holds a filtered pixel".into(),
        "texel_a" | "texel_b" => "a filtered pixel, channels packed".into(),
        "out_tag_a" | "out_tag_b" => "the tag that came in with the pixel".into(),
        "aclk" => "the streams' clock".into(),
        "aclken" => "clock enable of the streams and the core: beats transfer and registers move only on edges with it high".into(),
        "aresetn" => "synchronous reset, active low".into(),
        "s_axis_tvalid" => "the input beat is valid".into(),
        "s_axis_tready" if non_blocking => "the core takes the input beat: low while it holds a vector (from registers only)".into(),
        "s_axis_tready" => "the wrapper takes the input beat (from registers only)".into(),
        "s_axis_tdata" | "s_axis_tuser" | "m_axis_tdata" | "m_axis_tuser" => field(&p.name)?,
        "s_axis_tlast" => params.interface.as_ref().and_then(|i| i["s_axis_tlast"].as_str()).unwrap_or("the last beat of a packet").to_string(),
        "m_axis_tvalid" if non_blocking => "the output beat is valid, for one enabled clock: the sink must take it (non-blocking, no m_axis_tready)".into(),
        "m_axis_tvalid" => "the output beat is valid (from registers only)".into(),
        "m_axis_tready" => "the sink takes the output beat".into(),
        "m_axis_tlast" => params.interface.as_ref().and_then(|i| i["m_axis_tlast"].as_str()).unwrap_or("the last beat of a packet").to_string(),
        other => bail!("{}: the datasheet has no meaning for port `{other}`", params.name),
    })
}

fn join(v: &[u32]) -> String {
    v.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
}

/// The comment block the top module opens with (after the header): its own statement of the
/// ports, handshake and timing.
fn interface_text(top: &str, name: &str) -> Result<Vec<String>> {
    let start = top.find("`default_nettype none").with_context(|| format!("{name}.v has no header"))?;
    let end = top.find(&format!("module {name} (")).with_context(|| format!("module {name} not found"))?;
    Ok(top[start..end].lines().skip(1).filter_map(|l| l.strip_prefix("//")).map(|l| l.strip_prefix(' ').unwrap_or(l).to_string()).collect())
}

/// The modes: each with its cycles (params.json's) and, for a rotation core, its bound and
/// measured error.
fn modes(params: &Params, rot: Option<&Rotation>) -> Vec<ModeRow> {
    let cyc = params.cycles.as_ref();
    let at = |m: u32| -> (u32, u32) {
        let key = m.to_string();
        let lat = cyc.and_then(|c| c.latency_per_mode.get(&key).copied()).unwrap_or(params.latency);
        let per = cyc.map(|c| c.cycles_per_vector_per_mode.get(&key).copied().unwrap_or(c.cycles_per_vector)).unwrap_or(1);
        (lat, per)
    };
    match rot {
        Some(Rotation::Cordic(c)) => c
            .config()
            .modes
            .iter()
            .rev()
            .map(|&m| {
                let (lat, per) = at(m);
                let (st, _) = crate::measure::error::measure(c, m, SAMPLES, SEED);
                ModeRow { mode: format!("{m} iterations"), latency_cycles: lat, interval_cycles: per, bound_ulps: Some(c.bound(m).ulps), measured_ulps: Some(st.max) }
            })
            .collect(),
        Some(Rotation::Cascade(c)) => c
            .modes()
            .into_iter()
            .rev()
            .map(|m| {
                let (lat, per) = at(m);
                let (measured, _) = crate::measure::error::measure_cascade(c, m, SAMPLES, SEED);
                ModeRow { mode: format!("{m} + {m} iterations"), latency_cycles: lat, interval_cycles: per, bound_ulps: Some(c.bound_at(m).ulps), measured_ulps: Some(measured) }
            })
            .collect(),
        // The texture filter: its two modes, a beat per clk_core cycle and the same latency
        // in each (the testbench checks it across switches).
        None => {
            vec![
                ModeRow { mode: "trilinear (clk_full, one pixel per beat)".into(), latency_cycles: params.latency, interval_cycles: 1, bound_ulps: None, measured_ulps: None },
                ModeRow { mode: "bilinear, DVS (clk_half, up to two pixels per beat)".into(), latency_cycles: params.latency, interval_cycles: 1, bound_ulps: None, measured_ulps: None },
            ]
        }
    }
}

/// How the error was measured, for the datasheet's note.
fn error_note(params: &Params, rot: Option<&Rotation>) -> String {
    let exhaustive = |a: u32| crate::measure::error::angle_pairs(a) <= crate::measure::error::EXHAUSTIVE_MAX;
    match rot {
        Some(r) => {
            let (a, range) = match r {
                Rotation::Cordic(c) => (c.angle_bits(), c.phi_range()),
                Rotation::Cascade(c) => (c.angle_bits(), c.phi_range()),
            };
            let over = if exhaustive(a) { "every input with phi in [-pi/2, pi/2]".to_string() } else { format!("the hard cases and {SAMPLES} seeded random inputs (seed {SEED})") };
            let what = if params.core == "vinterp" { "of the CORDIC inside, at the angles the DDA gives it, " } else { "" };
            format!("largest component error {what}in ulps of the output against the f64 unit vector at the binary input angles, over {over} (the golden model, bit-exact with the RTL); the bound is the deterministic worst case{}", if range.has_err() { format!("; a phi beyond +-pi/2 is {range}ed to in-range words first, whose result it then has bit for bit") } else { String::new() })
        }
        None => {
            let b = |k: &str| params.derived.get(k).and_then(|v| v.as_f64()).map(|v| format!("{v:.4}")).unwrap_or_else(|| "-".into());
            format!("the filter's bounds against the f64 filter of the same texels are {} texel units bilinear and {} trilinear (no reductions); `agr report texture` measures it on real textures", b("bilinear_bound"), b("trilinear_bound"))
        }
    }
}

/// The WaveDrom waveform of one vector (theta 0.5 rad, phi 0.3 rad, every iteration) through a
/// rotation core, with the golden model's values ([`crate::rtl::waveform`]).
fn waveform(params: &Params, rot: Option<&Rotation>, ports: &[Port]) -> Result<Option<String>> {
    let (theta_rad, phi_rad) = (0.5, 0.3);
    let v = match rot {
        Some(Rotation::Cordic(c)) => {
            let (t, p) = (c.theta_to_raw(theta_rad)?, c.phi_to_raw(phi_rad)?);
            let n = c.config().iterations;
            crate::rtl::waveform::OneVector { theta: t, phi: p, theta_rad, phi_rad, iters: Some(n), out: c.emulate(t, p, n), err: c.range_input(t, p).2 }
        }
        Some(Rotation::Cascade(c)) => {
            let (t, p) = (c.theta_to_raw(theta_rad)?, c.phi_to_raw(phi_rad)?);
            let n = c.config().iterations;
            crate::rtl::waveform::OneVector { theta: t, phi: p, theta_rad, phi_rad, iters: c.has_iters().then_some(n), out: c.emulate_at(t, p, n), err: c.range_input(t, p).2 }
        }
        None => return Ok(None),
    };
    let names: Vec<&str> = ports.iter().map(|p| p.name.as_str()).collect();
    crate::rtl::waveform::draw(params, &v, &names)
}

/// The datasheet of a package and its files (`datasheet.md`, and the waveform when drawn).
pub fn build(params: &Params, modules: &[GeneratedFile]) -> Result<(Datasheet, Vec<GeneratedFile>)> {
    let name = &params.name;
    let top = modules.iter().find(|m| m.path == format!("{name}.v")).with_context(|| format!("{name}.v is not among the modules"))?;
    let ports = top_ports(&top.contents, name)?;
    let rot = rotation(params)?;
    let mut rows = Vec::new();
    for p in &ports {
        rows.push(PortRow { name: p.name.clone(), direction: if p.input { "in" } else { "out" }.to_string(), bits: p.bits(), meaning: meaning(params, rot.as_ref(), p)? });
    }
    let wave = waveform(params, rot.as_ref(), &ports)?;
    let ds = Datasheet {
        ports: rows,
        interface: interface_text(&top.contents, name)?,
        modes: modes(params, rot.as_ref()),
        error_measured: error_note(params, rot.as_ref()),
        waveform: wave.as_ref().map(|_| WAVEFORM.to_string()),
    };
    let mut files = vec![GeneratedFile { path: "datasheet.md".into(), contents: markdown(params, &ds, None) }];
    if let Some(w) = wave {
        files.push(GeneratedFile { path: WAVEFORM.into(), contents: w });
    }
    Ok((ds, files))
}

/// `datasheet.md`; `measured`: the section `agr report datasheet` measured, in place of the
/// commands that measure the package.
pub fn markdown(params: &Params, ds: &Datasheet, measured: Option<&str>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# {}: datasheet\n", params.name);
    let _ = writeln!(s, "Generated by {} from the package's params.json and its top module (`agr generate` writes it again; do not edit).\n", params.generator);
    let _ = writeln!(s, "- core: `{}`, architecture `{}`{}", params.core, params.arch, params.interface.as_ref().map(|_| ", AXI4-Stream interface").unwrap_or(""));
    if let Some(h) = params.core_fields.get("config_hash").and_then(|v| v.as_str()) {
        let _ = writeln!(s, "- configuration hash: `{h}`");
    }
    if let Some(cfg) = params.config.as_object() {
        let parts: Vec<String> = cfg.iter().map(|(k, v)| format!("{k} {}", v.to_string().trim_matches('"'))).collect();
        let _ = writeln!(s, "- configuration: {}", parts.join(", "));
    }
    if let Some(rom) = params.core_fields.get("rom").or_else(|| params.core_fields.get("cordic").and_then(|c| c.get("rom"))) {
        let n = |k: &str| rom.get(k).and_then(|v| v.as_u64()).unwrap_or(0);
        let _ = writeln!(s, "- first-iterations ROM: {} entries of {} words x {} bits = {} bits ({} bits packed)", n("entries"), n("words"), n("word_bits"), n("bits"), n("packed_bits"));
    }
    if let Some(t) = &params.timing {
        let clocks: Vec<String> = t.clock_mhz.iter().map(|(c, f)| format!("{c} {f} MHz")).collect();
        let _ = writeln!(s, "- constraints: `{}` ({})", t.sdc, clocks.join(", "));
    }
    let _ = writeln!(s, "\n## Ports\n\n| port | direction | bits | meaning |\n|---|---|---|---|");
    for p in &ds.ports {
        let _ = writeln!(s, "| `{}` | {} | {} | {} |", p.name, p.direction, p.bits, p.meaning);
    }
    let _ = writeln!(s, "\n## Reset, enable, handshake and timing\n\nAs the top module states it:\n\n```text");
    for l in &ds.interface {
        let _ = writeln!(s, "{l}");
    }
    let _ = writeln!(s, "```\n\n## Modes: latency, interval and error\n");
    let _ = writeln!(s, "| mode | latency (cycles) | issue interval (cycles) | error bound (ulps) | measured max (ulps) |\n|---|---|---|---|---|");
    for m in &ds.modes {
        let f = |v: Option<f64>| v.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into());
        let _ = writeln!(s, "| {} | {} | {} | {} | {} |", m.mode, m.latency_cycles, m.interval_cycles, f(m.bound_ulps), f(m.measured_ulps));
    }
    let _ = writeln!(s, "\nError: {}.", ds.error_measured);
    if let Some(w) = &ds.waveform {
        let _ = writeln!(s, "\n## Waveform\n\n`{w}` (WaveDrom JSON: paste it into wavedrom.com/editor.html, or render it with `wavedrom-cli`): one vector through the core with the golden model's values.");
    }
    match measured {
        Some(m) => s.push_str(m),
        None => {
            let _ = writeln!(s, "\n## Measured on the tools\n\n`agr report datasheet --package DIR` measures this package (iCE40 and ECP5 resources and Fmax, the gate-level energy per mode on the OSU 0.18 um cells) and writes the figures here, with the tool versions; `agr report timing --package DIR` gives its critical path on those cells.");
        }
    }
    s
}
