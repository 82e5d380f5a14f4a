//! A Liberty (`.lib`) reader for what the power flow needs: units, operating voltage, and per
//! cell its area, leakage, pin directions and capacitances, logic functions (for the
//! gate-level simulation models), sequential groups, and the internal-energy and
//! output-transition tables.
//!
//! The syntax is parsed generically (groups, simple and complex attributes, comments, line
//! continuations) into a tree, then the library model is read from the tree. Written here
//! because the one Rust Liberty crate on crates.io is AGPL-licensed, which agr cannot take.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};

/// One Liberty group, `kind (args) { ... }`, with its attributes in file order.
#[derive(Clone, Debug, Default)]
pub struct Group {
    pub kind: String,
    pub args: Vec<String>,
    /// Simple (`name : value ;`) and complex (`name (a, b) ;`) attributes.
    pub attrs: Vec<(String, Vec<String>)>,
    pub groups: Vec<Group>,
    /// The line the group starts on.
    pub line: usize,
}

impl Group {
    /// The first value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).and_then(|(_, v)| v.first()).map(String::as_str)
    }
    fn num(&self, name: &str) -> Option<f64> {
        self.attr(name).and_then(|v| v.trim().parse().ok())
    }
    fn subgroups<'a>(&'a self, kind: &'a str) -> impl Iterator<Item = &'a Group> + 'a {
        self.groups.iter().filter(move |g| g.kind == kind)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Word(String),
    Str(String),
    Punct(char),
}

fn tokenize(text: &str) -> Result<Vec<(Tok, usize)>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    while i < b.len() {
        let c = b[i] as char;
        match c {
            '\n' => {
                line += 1;
                i += 1;
            }
            // ASCII white space only: a byte of a multi-byte character (0x85, 0xA0) is none.
            c if c.is_ascii_whitespace() => i += 1,
            '\\' => i += 1, // line continuation
            '/' if b.get(i + 1) == Some(&b'*') => {
                let end = text[i + 2..].find("*/").with_context(|| format!("line {line}: comment never closed"))?;
                line += text[i..i + 2 + end].matches('\n').count();
                i += end + 4;
            }
            '/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            '"' => {
                let end = text[i + 1..].find('"').with_context(|| format!("line {line}: string never closed"))?;
                let s = &text[i + 1..i + 1 + end];
                out.push((Tok::Str(s.replace("\\\n", " ").replace('\n', " ")), line));
                line += s.matches('\n').count();
                i += end + 2;
            }
            '(' | ')' | '{' | '}' | ':' | ';' | ',' => {
                out.push((Tok::Punct(c), line));
                i += 1;
            }
            _ => {
                let start = i;
                while i < b.len() && !b[i].is_ascii_whitespace() && !b"(){}:;,\"".contains(&b[i]) {
                    i += 1;
                }
                out.push((Tok::Word(text[start..i].to_string()), line));
            }
        }
    }
    Ok(out)
}

struct P<'a> {
    t: &'a [(Tok, usize)],
    i: usize,
    file: String,
}

impl P<'_> {
    fn line(&self) -> usize {
        self.t.get(self.i).or(self.t.last()).map(|x| x.1).unwrap_or(0)
    }
    fn err<T>(&self, what: &str) -> Result<T> {
        bail!("{}:{}: {what}", self.file, self.line())
    }
    fn peek(&self) -> Option<&Tok> {
        self.t.get(self.i).map(|x| &x.0)
    }
    fn punct(&mut self, c: char) -> bool {
        if self.peek() == Some(&Tok::Punct(c)) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn value(&mut self) -> Result<String> {
        match self.t.get(self.i) {
            Some((Tok::Word(w), _)) | Some((Tok::Str(w), _)) => {
                self.i += 1;
                Ok(w.clone())
            }
            _ => self.err("expected a value"),
        }
    }
    /// The statements of a group body, up to its closing brace (or the end at top level).
    fn body(&mut self, g: &mut Group, top: bool) -> Result<()> {
        loop {
            match self.peek() {
                None if top => return Ok(()),
                None => return self.err(&format!("group `{}` never closed", g.kind)),
                Some(Tok::Punct('}')) if !top => {
                    self.i += 1;
                    return Ok(());
                }
                Some(Tok::Punct(';')) => self.i += 1,
                Some(Tok::Word(_)) => {
                    let line = self.line();
                    let name = self.value()?;
                    if self.punct(':') {
                        let mut v = self.value()?;
                        // Unquoted expressions may span several words up to the semicolon.
                        while let Some(Tok::Word(w)) = self.peek() {
                            v.push(' ');
                            v.push_str(w);
                            self.i += 1;
                        }
                        g.attrs.push((name, vec![v]));
                        self.punct(';');
                    } else if self.punct('(') {
                        let mut args = Vec::new();
                        while !self.punct(')') {
                            if self.punct(',') {
                                continue;
                            }
                            if self.peek().is_none() {
                                return self.err("`(` never closed");
                            }
                            args.push(self.value()?);
                        }
                        if self.punct('{') {
                            let mut sub = Group { kind: name, args, line, ..Group::default() };
                            self.body(&mut sub, false)?;
                            g.groups.push(sub);
                        } else {
                            g.attrs.push((name, args));
                            self.punct(';');
                        }
                    } else {
                        return self.err(&format!("expected `:` or `(` after `{name}`"));
                    }
                }
                _ => return self.err("unexpected token"),
            }
        }
    }
}

/// Parse Liberty text into its top-level groups (normally one `library`).
pub fn parse(text: &str, file: &str) -> Result<Vec<Group>> {
    let t = tokenize(text).with_context(|| file.to_string())?;
    let mut p = P { t: &t, i: 0, file: file.to_string() };
    let mut root = Group::default();
    p.body(&mut root, true)?;
    Ok(root.groups)
}

/// A lookup table over one or two variables.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// The template's variable names, in index order.
    pub vars: Vec<String>,
    pub index: Vec<Vec<f64>>,
    /// Row-major over index[0] x index[1].
    pub values: Vec<f64>,
}

fn nums(s: &str) -> Result<Vec<f64>> {
    s.split(',').map(|v| v.trim()).filter(|v| !v.is_empty()).map(|v| v.parse::<f64>().with_context(|| format!("`{v}` is not a number"))).collect()
}

/// Linear interpolation of `ys` over `xs` at `x`, clamped to the index range: the index pair
/// and weight. (Clamped, not extrapolated: the netlists have no buffer trees, so a clock gate
/// drives every flip-flop of its group, far past the largest load a table was characterized
/// for, where a linear extrapolation has no physical meaning.)
fn bracket(xs: &[f64], x: f64) -> (usize, usize, f64) {
    if xs.len() < 2 {
        return (0, 0, 0.0);
    }
    let x = x.clamp(xs[0], xs[xs.len() - 1]);
    let mut k = 0;
    while k + 2 < xs.len() && x > xs[k + 1] {
        k += 1;
    }
    let t = (x - xs[k]) / (xs[k + 1] - xs[k]);
    (k, k + 1, t)
}

impl Table {
    /// The value at output load `cap` (pF) and input transition `slew` (ns), by the
    /// template's variable names; bilinear, clamped to the index range.
    pub fn at(&self, cap: f64, slew: f64) -> f64 {
        let var = |k: usize| -> f64 {
            match self.vars.get(k).map(String::as_str) {
                Some("total_output_net_capacitance") => cap,
                _ => slew,
            }
        };
        match self.index.len() {
            0 => self.values.first().copied().unwrap_or(0.0),
            1 => {
                let (a, b, t) = bracket(&self.index[0], var(0));
                self.values[a] + t * (self.values[b] - self.values[a])
            }
            _ => {
                let n2 = self.index[1].len();
                let (a, b, t) = bracket(&self.index[0], var(0));
                let (c, d, u) = bracket(&self.index[1], var(1));
                let v = |i: usize, j: usize| self.values[i * n2 + j];
                let r0 = v(a, c) + u * (v(a, d) - v(a, c));
                let r1 = v(b, c) + u * (v(b, d) - v(b, c));
                r0 + t * (r1 - r0)
            }
        }
    }
}

/// Internal energy of a pin, per rising and falling transition (of the output pin for an
/// output, of the pin itself for an input), pJ-scaled by [`Library::energy_pj`].
#[derive(Clone, Debug, Default)]
pub struct InternalPower {
    pub related_pin: Option<String>,
    pub rise: Table,
    pub fall: Table,
}

/// Output transition tables of one timing arc.
#[derive(Clone, Debug, Default)]
pub struct Transition {
    pub rise: Table,
    pub fall: Table,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Input,
    Output,
    Inout,
}

#[derive(Clone, Debug)]
pub struct Pin {
    pub name: String,
    pub direction: Direction,
    /// Input capacitance, rise and fall, pF.
    pub cap_rise: f64,
    pub cap_fall: f64,
    pub clock: bool,
    pub function: Option<String>,
    pub three_state: Option<String>,
    pub internal: Vec<InternalPower>,
    pub transitions: Vec<Transition>,
}

/// A flip-flop or latch group: `ff (IQ, IQN) { next_state; clocked_on; clear; preset }` or
/// `latch (IQ, IQN) { data_in; enable; clear; preset }`.
#[derive(Clone, Debug)]
pub struct Sequential {
    pub latch: bool,
    pub state: String,
    pub state_n: String,
    /// next_state (ff) or data_in (latch).
    pub data: String,
    /// clocked_on (ff) or enable (latch).
    pub clock: String,
    pub clear: Option<String>,
    pub preset: Option<String>,
}

#[derive(Clone, Debug)]
pub struct Cell {
    pub name: String,
    pub area: f64,
    /// Leakage power, in the library's leakage unit (see [`Library::leakage_w`]).
    pub leakage: f64,
    pub pins: BTreeMap<String, Pin>,
    pub seq: Option<Sequential>,
}

impl Cell {
    pub fn is_sequential(&self) -> bool {
        self.seq.is_some()
    }
    pub fn inputs(&self) -> impl Iterator<Item = &Pin> {
        self.pins.values().filter(|p| p.direction != Direction::Output)
    }
    pub fn outputs(&self) -> impl Iterator<Item = &Pin> {
        self.pins.values().filter(|p| p.direction != Direction::Input)
    }
}

/// The parts of a Liberty library the power flow uses.
#[derive(Clone, Debug)]
pub struct Library {
    pub name: String,
    /// Operating (nominal) supply voltage, V.
    pub voltage: f64,
    /// One capacitance unit in pF.
    pub cap_pf: f64,
    /// One leakage unit in W.
    pub leakage_w: f64,
    /// One time unit in ns.
    pub time_ns: f64,
    /// One internal-energy table unit in pJ (capacitance unit x voltage unit squared).
    pub energy_pj: f64,
    pub cells: BTreeMap<String, Cell>,
}

fn unit_scale(s: &str, base: &[(&str, f64)], what: &str) -> Result<f64> {
    let s = s.trim().trim_matches('"');
    let split = s.find(|c: char| c.is_ascii_alphabetic()).with_context(|| format!("unit `{s}` of {what} has no unit name"))?;
    let (n, u) = s.split_at(split);
    let n: f64 = if n.trim().is_empty() { 1.0 } else { n.trim().parse().with_context(|| format!("unit `{s}` of {what}"))? };
    let (_, f) = base.iter().find(|(name, _)| name.eq_ignore_ascii_case(u)).with_context(|| format!("unit `{s}` of {what} is not one agr knows"))?;
    Ok(n * f)
}

fn table(g: &Group, templates: &BTreeMap<String, Group>) -> Result<Table> {
    let tpl = g.args.first().and_then(|t| templates.get(t));
    let mut vars = Vec::new();
    let mut index = Vec::new();
    for k in 1..=3 {
        let var = g.attr(&format!("variable_{k}")).or_else(|| tpl.and_then(|t| t.attr(&format!("variable_{k}"))));
        let idx = g.attrs.iter().find(|(n, _)| *n == format!("index_{k}")).or_else(|| tpl.and_then(|t| t.attrs.iter().find(|(n, _)| *n == format!("index_{k}"))));
        match (var, idx) {
            (Some(v), Some((_, i))) => {
                vars.push(v.to_string());
                index.push(nums(&i.join(","))?);
            }
            (None, None) => break,
            _ => bail!("line {}: table `{}` has a variable without an index", g.line, g.kind),
        }
    }
    let values = g.attrs.iter().find(|(n, _)| n == "values").with_context(|| format!("line {}: table `{}` has no values", g.line, g.kind))?;
    let values = nums(&values.1.join(",")).with_context(|| format!("line {}", g.line))?;
    let want: usize = index.iter().map(Vec::len).product::<usize>().max(1);
    if values.len() != want {
        bail!("line {}: table `{}` has {} values, its index {want}", g.line, g.kind, values.len());
    }
    Ok(Table { vars, index, values })
}

impl Library {
    /// Read a Liberty file.
    pub fn read(path: &Path) -> Result<Library> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading the liberty file {}", path.display()))?;
        Library::parse(&text, &path.display().to_string())
    }

    /// Parse a Liberty file's `text`; every error names `file`.
    pub fn parse(text: &str, file: &str) -> Result<Library> {
        Library::parse_named(text, file).map_err(|e| if format!("{e:#}").contains(file) { e } else { e.context(file.to_string()) })
    }

    fn parse_named(text: &str, file: &str) -> Result<Library> {
        let groups = parse(text, file)?;
        let lib = groups.iter().find(|g| g.kind == "library").with_context(|| format!("{file}: no `library` group"))?;
        let at = |line: usize| format!("{file}:{line}");
        let voltage = lib.num("nom_voltage").with_context(|| format!("{file}: no `nom_voltage`"))?;
        let time_ns = unit_scale(lib.attr("time_unit").unwrap_or("1ns"), &[("ns", 1.0), ("ps", 1e-3), ("us", 1e3)], "time_unit")?;
        let leakage_w = unit_scale(lib.attr("leakage_power_unit").unwrap_or("1nW"), &[("W", 1.0), ("mW", 1e-3), ("uW", 1e-6), ("nW", 1e-9), ("pW", 1e-12), ("fW", 1e-15)], "leakage_power_unit")?;
        let cap_pf = match lib.attrs.iter().find(|(n, _)| n == "capacitive_load_unit") {
            Some((_, v)) if v.len() == 2 => {
                let n: f64 = v[0].trim().parse().with_context(|| format!("{file}: capacitive_load_unit"))?;
                n * match v[1].trim().to_ascii_lowercase().as_str() {
                    "pf" => 1.0,
                    "ff" => 1e-3,
                    u => bail!("{file}: capacitive_load_unit `{u}` is not one agr knows"),
                }
            }
            _ => 1.0,
        };
        let voltage_unit = unit_scale(lib.attr("voltage_unit").unwrap_or("1V"), &[("V", 1.0), ("mV", 1e-3)], "voltage_unit")?;
        let energy_pj = cap_pf * voltage_unit * voltage_unit;
        let mut templates = BTreeMap::new();
        for g in &lib.groups {
            if g.kind.ends_with("_template") {
                if let Some(n) = g.args.first() {
                    templates.insert(n.clone(), g.clone());
                }
            }
        }
        let mut cells = BTreeMap::new();
        for c in lib.subgroups("cell") {
            let name = c.args.first().with_context(|| at(c.line) + ": cell without a name")?.clone();
            let mut pins = BTreeMap::new();
            for p in c.subgroups("pin") {
                let pname = p.args.first().with_context(|| at(p.line) + ": pin without a name")?.clone();
                let direction = match p.attr("direction") {
                    Some("input") => Direction::Input,
                    Some("output") => Direction::Output,
                    Some("inout") => Direction::Inout,
                    d => bail!("{}: pin {name}.{pname} has direction {d:?}", at(p.line)),
                };
                let cap = p.num("capacitance").unwrap_or(0.0);
                let mut internal = Vec::new();
                for ip in p.subgroups("internal_power") {
                    let rise = ip.subgroups("rise_power").next().or_else(|| ip.subgroups("power").next());
                    let fall = ip.subgroups("fall_power").next().or_else(|| ip.subgroups("power").next());
                    let t = |g: Option<&Group>| -> Result<Table> { g.map(|g| table(g, &templates)).transpose().map(Option::unwrap_or_default) };
                    internal.push(InternalPower {
                        related_pin: ip.attr("related_pin").map(str::to_string),
                        rise: t(rise).with_context(|| format!("{file}: cell {name} pin {pname}"))?,
                        fall: t(fall).with_context(|| format!("{file}: cell {name} pin {pname}"))?,
                    });
                }
                let mut transitions = Vec::new();
                for tg in p.subgroups("timing") {
                    if let (Some(r), Some(f)) = (tg.subgroups("rise_transition").next(), tg.subgroups("fall_transition").next()) {
                        transitions.push(Transition { rise: table(r, &templates)?, fall: table(f, &templates)? });
                    }
                }
                pins.insert(
                    pname.clone(),
                    Pin {
                        name: pname,
                        direction,
                        cap_rise: p.num("rise_capacitance").unwrap_or(cap),
                        cap_fall: p.num("fall_capacitance").unwrap_or(cap),
                        clock: p.attr("clock") == Some("true"),
                        function: p.attr("function").map(str::to_string),
                        three_state: p.attr("three_state").map(str::to_string),
                        internal,
                        transitions,
                    },
                );
            }
            let mut seq = None;
            for (kind, latch) in [("ff", false), ("latch", true)] {
                if let Some(g) = c.subgroups(kind).next() {
                    let need = |k: &str| g.attr(k).map(str::to_string).with_context(|| format!("{}: cell {name}: `{kind}` without `{k}`", at(g.line)));
                    seq = Some(Sequential {
                        latch,
                        state: g.args.first().cloned().unwrap_or_else(|| "IQ".into()),
                        state_n: g.args.get(1).cloned().unwrap_or_else(|| "IQN".into()),
                        data: need(if latch { "data_in" } else { "next_state" })?,
                        clock: need(if latch { "enable" } else { "clocked_on" })?,
                        clear: g.attr("clear").map(str::to_string),
                        preset: g.attr("preset").map(str::to_string),
                    });
                }
            }
            cells.insert(name.clone(), Cell { name, area: c.num("area").unwrap_or(0.0), leakage: c.num("cell_leakage_power").unwrap_or(0.0), pins, seq });
        }
        if cells.is_empty() {
            bail!("{file}: the library has no cells");
        }
        Ok(Library { name: lib.args.first().cloned().unwrap_or_default(), voltage, cap_pf, leakage_w, time_ns, energy_pj, cells })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIB: &str = r#"
/* a tiny library */
library(tiny) {
  time_unit : "1ns"; voltage_unit : "1V"; leakage_power_unit : "1nW";
  capacitive_load_unit (1,pf);
  nom_voltage : 1.8;
  power_lut_template(e2) { variable_1 : total_output_net_capacitance; variable_2 : input_transition_time;
    index_1 ("1000, 1001"); index_2 ("1000, 1001"); }
  cell (NAND2X1) {
    area : 16; cell_leakage_power : 0.5;
    pin(A) { direction : input; capacitance : 0.01; }
    pin(B) { direction : input; capacitance : 0.02; rise_capacitance : 0.021; }
    pin(Y) { direction : output; function : "(!(A B))";
      internal_power() { related_pin : "A";
        rise_power(e2) { index_1 ("0.0, 0.1"); index_2 ("0.0, 1.0"); values ( \
          "1.0, 2.0", \
          "3.0, 4.0"); }
        fall_power(e2) { index_1 ("0.0, 0.1"); index_2 ("0.0, 1.0"); values ("0, 0", "0, 0"); } } }
  }
  cell (DFF) { area : 96;
    ff (IQ, IQN) { next_state : "D"; clocked_on : "CLK"; }
    pin(CLK) { direction : input; clock : true; capacitance : 0.03; }
    pin(D) { direction : input; capacitance : 0.01; }
    pin(Q) { direction : output; function : "IQ"; }
  }
}
"#;

    #[test]
    fn reads_units_cells_tables() {
        let l = Library::parse(LIB, "tiny.lib").unwrap();
        assert_eq!(l.voltage, 1.8);
        assert_eq!((l.cap_pf, l.energy_pj, l.time_ns), (1.0, 1.0, 1.0));
        assert!((l.leakage_w - 1e-9).abs() < 1e-24);
        let n = &l.cells["NAND2X1"];
        assert_eq!(n.pins["B"].cap_rise, 0.021);
        assert_eq!(n.pins["B"].cap_fall, 0.02);
        assert_eq!(n.pins["Y"].function.as_deref(), Some("(!(A B))"));
        let t = &n.pins["Y"].internal[0].rise;
        assert_eq!(t.at(0.0, 0.0), 1.0);
        assert_eq!(t.at(0.1, 1.0), 4.0);
        assert!((t.at(0.05, 0.5) - 2.5).abs() < 1e-12);
        // Clamped to the index range.
        assert_eq!(t.at(0.2, 0.0), 3.0);
        assert_eq!(t.at(-1.0, 5.0), 2.0);
        let d = &l.cells["DFF"];
        let s = d.seq.as_ref().unwrap();
        assert_eq!((s.data.as_str(), s.clock.as_str(), s.latch), ("D", "CLK", false));
        assert!(d.pins["CLK"].clock);
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = Library::parse("library(x) {\n cell (A) {\n pin(Y) { direction : sideways; }\n }\n nom_voltage : 1;\n}", "bad.lib").unwrap_err();
        assert!(format!("{e:#}").contains("bad.lib:3"), "{e:#}");
        let e = Library::parse("library(x) {\n nom_voltage : 1;\n cell (A) {\n", "open.lib").unwrap_err();
        assert!(format!("{e:#}").contains("open.lib:"), "{e:#}");
    }
}
