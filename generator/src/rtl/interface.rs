//! A package's interface: the [`Emitter`] trait (a core with its own ports, `own_*`, and the
//! package it makes), the [`Interface`] a package has, and the AXI4-Stream decorator
//! [`Streamed`], which puts any emitter (the core under the name `<name>_core`) inside its
//! wrapper ([`Stream`], one per kind of core in [`crate::rtl::axis`]); the package's top is then
//! the wrapper, `<name>`, and its params.json the core's with the streams' layout.

use std::collections::BTreeMap;

use anyhow::{Context as _, Result};

use testbench::params::{Params, Ports};

use crate::rtl::emit::{Clock, GeneratedFile, Pipeline, Timing};

/// A package's ports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum Interface {
    /// The core's own: a global clock enable, in_valid / out_valid or start / busy / done.
    #[default]
    Ce,
    /// AXI4-Stream valid / ready on the input and the output stream, a skid buffer between.
    Axis,
}

golden::str_enum!(Interface { Ce = "ce", Axis = "axis" });

impl Interface {
    /// The suffix of default package names (none for the clock-enable interface).
    pub fn name_suffix(self) -> &'static str {
        match self {
            Interface::Ce => "",
            Interface::Axis => "_axis",
        }
    }

    /// The clock of a single-clock core with these ports (`clk`, or the wrapper's `aclk`).
    pub fn clocks(self) -> Vec<Clock> {
        match self {
            Interface::Ce => vec![Clock { port: "clk", divide: 1, what: "the core's clock", mux: None }],
            Interface::Axis => vec![Clock { port: "aclk", divide: 1, what: "the streams' and the core's clock", mux: None }],
        }
    }
}

/// An emitter's [`Emitter::name`] and [`Emitter::streamed`], for an emitter struct with a
/// `name` and an `interface` field (and `Clone`): the package name; and for AXI4-Stream the
/// emitter itself with its own ports, named `<name>_core`, inside the wrapper that `$stream`
/// describes (built only then). Written once here, expanded in each core's `impl Emitter`.
macro_rules! name_and_streamed {
    ($self:ident, $stream:expr) => {
        fn name(&$self) -> &str {
            &$self.name
        }

        fn streamed(&$self) -> Option<$crate::rtl::interface::Streamed> {
            let own = |name| Self { name, interface: $crate::rtl::interface::Interface::Ce, ..$self.clone() };
            $crate::rtl::interface::Streamed::when($self.interface, &$self.name, own, || $stream)
        }
    };
}
pub(crate) use name_and_streamed;

/// Something that turns a validated core into files: the RTL modules (one per file, named
/// after the module) and the package metadata. An emitter writes the core with its own ports
/// (`own_*`); a package with the AXI4-Stream interface is the same core inside the wrapper
/// ([`Emitter::streamed`], the decorator of [`crate::rtl::axis`]), and the provided methods
/// give whichever the package is.
pub trait Emitter {
    /// The package (and top module) name.
    fn name(&self) -> &str;
    /// The core's Verilog modules with its own ports, in dependency order (leaves first, the
    /// top last).
    fn own_modules(&self) -> Result<Vec<GeneratedFile>>;
    /// The core's `params.json` with its own ports: every parameter and derived value a tool
    /// needs.
    fn own_params(&self) -> Result<Params>;
    /// The core's pipeline, stage by stage, with its own ports.
    fn own_pipeline(&self) -> Pipeline;
    /// The core's clock inputs (default: one clock, `clk`).
    fn own_clocks(&self) -> Vec<Clock> {
        Interface::Ce.clocks()
    }
    /// The core's outputs that carry a clock (constrained as clocks, not as data).
    fn own_clock_outputs(&self) -> Vec<&'static str> {
        Vec::new()
    }
    /// For a package with the AXI4-Stream interface: the core inside the wrapper (named
    /// `<name>_core`, its own ports) and the wrapper; `None` for the core's own ports.
    fn streamed(&self) -> Option<Streamed> {
        None
    }

    /// The package's Verilog modules, in dependency order (leaves first, the top last).
    fn modules(&self) -> Result<Vec<GeneratedFile>> {
        match self.streamed() {
            Some(s) => s.modules(),
            None => self.own_modules(),
        }
    }
    /// The package's `params.json` (without the timing constraints and the file list, which
    /// the package writer adds).
    fn params(&self) -> Result<Params> {
        match self.streamed() {
            Some(s) => s.params(),
            None => self.own_params(),
        }
    }
    /// The package's clock inputs, for the timing constraints.
    fn clocks(&self) -> Vec<Clock> {
        match self.streamed() {
            Some(s) => s.clocks(),
            None => self.own_clocks(),
        }
    }
    /// The package's outputs that carry a clock.
    fn clock_outputs(&self) -> Vec<&'static str> {
        match self.streamed() {
            Some(_) => Vec::new(),
            None => self.own_clock_outputs(),
        }
    }
    /// The package's pipeline, stage by stage (its `pipeline.svg`).
    fn pipeline(&self) -> Pipeline {
        match self.streamed() {
            Some(s) => s.pipeline(),
            None => self.own_pipeline(),
        }
    }
}

/// What the decorator needs of a core's wrapper: its modules, the streams' layout, and how the
/// wrapper changes the core's timing, pipeline, clocks and ports.
pub trait Stream {
    /// The wrapper's modules around the core's top `inner`, for the package `outer` (the
    /// wrapper's top, named `outer`, last).
    fn files(&self, outer: &str, inner: &str) -> Result<Vec<GeneratedFile>>;
    /// params.json's `interface`: the streams' fields and the wrapper's buffers.
    fn layout(&self) -> serde_json::Value;
    /// The core's timing in cycles, which the wrapper delays by [`Stream::extra_latency`];
    /// `None` where the package's latency is not a number of cycles of one clock.
    fn core_timing(&self) -> Option<Timing>;
    /// The cycles of latency the wrapper adds to its core (default [`EXTRA_LATENCY`], the
    /// skid buffer's output register).
    fn extra_latency(&self) -> u32 {
        EXTRA_LATENCY
    }
    /// The package's pipeline: the core's behind the wrapper's skid buffer.
    fn pipeline(&self, core: Pipeline) -> Pipeline {
        core.behind_skid("m_axis_tvalid")
    }
    /// The package's clocks: `aclk`, the streams' and the core's.
    fn clocks(&self, core: Vec<Clock>) -> Vec<Clock> {
        let _ = core;
        Interface::Axis.clocks()
    }
    /// The core's one-bit inputs and outputs that the wrapper passes through beside the
    /// streams (none).
    fn passed_ports(&self) -> (Vec<&'static str>, Vec<&'static str>) {
        (Vec::new(), Vec::new())
    }
}

/// A package with the AXI4-Stream interface: a core with its own ports inside its wrapper.
pub struct Streamed {
    outer: String,
    core: Box<dyn Emitter>,
    stream: Box<dyn Stream>,
}

impl Streamed {
    /// The package `outer`: `core` (named [`Streamed::core_name`]) inside the wrapper `stream`.
    pub fn new(outer: &str, core: impl Emitter + 'static, stream: impl Stream + 'static) -> Streamed {
        Streamed { outer: outer.to_string(), core: Box::new(core), stream: Box::new(stream) }
    }

    /// The package `outer` of a core with `interface`: `None` for the core's own ports; for
    /// AXI4-Stream, the core (`own`, given its name inside the wrapper) inside `stream`.
    pub fn when<E: Emitter + 'static, S: Stream + 'static>(interface: Interface, outer: &str, own: impl FnOnce(String) -> E, stream: impl FnOnce() -> S) -> Option<Streamed> {
        (interface == Interface::Axis).then(|| Streamed::new(outer, own(Streamed::core_name(outer)), stream()))
    }

    /// The name of the core's top inside the package `outer`'s wrapper.
    pub fn core_name(outer: &str) -> String {
        format!("{outer}_core")
    }

    /// The core's modules, then the wrapper's.
    pub fn modules(&self) -> Result<Vec<GeneratedFile>> {
        let mut files = self.core.modules()?;
        files.extend(self.stream.files(&self.outer, self.core.name())?);
        Ok(files)
    }

    /// The core's params.json with the wrapper as its top.
    pub fn params(&self) -> Result<Params> {
        let modules = self.modules()?.into_iter().map(|f| f.path).collect();
        wrap_params(self.core.params()?, &self.outer, self.core.name(), self.stream.as_ref(), modules)
    }

    /// The core's pipeline behind the wrapper.
    pub fn pipeline(&self) -> Pipeline {
        self.stream.pipeline(self.core.pipeline())
    }

    /// The wrapper's clocks and the core's it passes through.
    pub fn clocks(&self) -> Vec<Clock> {
        self.stream.clocks(self.core.clocks())
    }
}

/// The cycles of latency the AXI4-Stream wrapper adds to its core (the skid buffer's output
/// register).
pub const EXTRA_LATENCY: u32 = 1;

/// The package's params.json with the wrapper as its top: the core's, renamed, its ports the
/// streams' and the ones the wrapper passes through, its modules the package's, the
/// interface's layout, the power groups under the core's instance.
fn wrap_params(mut p: Params, outer: &str, inner: &str, stream: &dyn Stream, modules: Vec<String>) -> Result<Params> {
    // The wrapper's latency: the core's and its skid register, in every mode.
    if let Some(t) = stream.core_timing() {
        let (latency, cycles) = t.delayed(stream.extra_latency()).cycles();
        p.latency = latency;
        p.cycles = Some(cycles);
    }
    p.name = outer.to_string();
    p.top = outer.to_string();
    p.core_top = Some(inner.to_string());
    let layout = stream.layout();
    let bits = |k: &str| -> Result<u32> {
        let n = layout.get(k).and_then(|v| v.as_u64()).with_context(|| format!("the stream layout has no `{k}`"))?;
        Ok(u32::try_from(n)?)
    };
    let mut inputs: BTreeMap<String, u32> = [("aclk", 1), ("aresetn", 1), ("s_axis_tvalid", 1), ("s_axis_tdata", bits("s_axis_tdata_bits")?), ("s_axis_tuser", bits("s_axis_tuser_bits")?), ("m_axis_tready", 1)].map(|(k, b)| (k.to_string(), b)).into();
    let mut outputs: BTreeMap<String, u32> = [("s_axis_tready", 1), ("m_axis_tvalid", 1), ("m_axis_tdata", bits("m_axis_tdata_bits")?)].map(|(k, b)| (k.to_string(), b)).into();
    if layout.get("m_axis_tlast").is_some() {
        outputs.insert("m_axis_tlast".into(), 1);
    }
    // The optional ports the layout names: TLAST in, aclken; and the handshakes a
    // non-blocking wrapper has not.
    if layout.get("s_axis_tlast").is_some() {
        inputs.insert("s_axis_tlast".into(), 1);
    }
    if layout.get("aclken").and_then(|v| v.as_bool()) == Some(true) {
        inputs.insert("aclken".into(), 1);
    }
    if layout.get("s_axis_tready").and_then(|v| v.as_bool()) == Some(false) {
        outputs.remove("s_axis_tready");
    }
    if layout.get("m_axis_tready").and_then(|v| v.as_bool()) == Some(false) {
        inputs.remove("m_axis_tready");
    }
    if layout.get("m_axis_tuser_bits").is_some() {
        outputs.insert("m_axis_tuser".into(), bits("m_axis_tuser_bits")?);
    }
    // A field list with no bits is no port (a cascade without iters has no s_axis_tuser).
    inputs.retain(|_, bits| *bits > 0);
    outputs.retain(|_, bits| *bits > 0);
    let (passed_in, passed_out) = stream.passed_ports();
    inputs.extend(passed_in.into_iter().map(|p| (p.to_string(), 1)));
    outputs.extend(passed_out.into_iter().map(|p| (p.to_string(), 1)));
    p.ports = Some(Ports { inputs, outputs });
    p.interface = Some(layout);
    p.set_modules(modules);
    if let Some(power) = &mut p.power {
        for prefix in power.groups.iter_mut().flat_map(|g| g.prefixes.iter_mut()) {
            *prefix = format!("u_core.{prefix}");
        }
    }
    Ok(p)
}
