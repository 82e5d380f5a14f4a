//! Energy from switching activity: the VCD of a gate-level run, read streaming, gives every net
//! bit's rising and falling transitions; the liberty gives what each costs.
//!
//! Per transition of a net: 0.5 C V^2 of net switching (C: the input capacitances of the pins it
//! drives, rise or fall; no wire load), the internal energy of the cell that drives it (its
//! output pin's table at that load and at the slew of its inputs, averaged over the arcs since
//! a zero-delay run cannot tell which input caused it), and the internal energy of every input
//! pin it reaches that has a table of its own (flip-flop clock and data pins). Leakage is the
//! cells' leakage times the simulated time. Slews come from the drivers' transition tables at
//! their loads (primary inputs: a given slew), two passes from the inputs on.
//!
//! Categories: clock (nets that reach a clock pin, the cells that drive them and the latches
//! that only feed those, every clock pin's internal energy), flip-flop internal, combinational
//! internal, net switching (the rest), leakage.

use std::collections::HashMap;
use std::io::BufRead;

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::liberty::{Direction, Library, Table};
use super::netlist::Netlist;

pub const CATEGORIES: [&str; 5] = ["clock", "flop_internal", "comb_internal", "net_switching", "leakage"];
const CLOCK: usize = 0;
const FLOP: usize = 1;
const COMB: usize = 2;
const SWITCH: usize = 3;
const LEAK: usize = 4;

/// What one transition of a net bit costs, split by (group, category).
#[derive(Clone, Debug, Default)]
struct Cost {
    rise: Vec<(usize, usize, f64)>,
    fall: Vec<(usize, usize, f64)>,
}

/// The per-transition costs of every net bit of a netlist.
pub struct Model {
    costs: Vec<Cost>,
    /// Leakage power per group, W.
    leakage_w: Vec<f64>,
    pub groups: Vec<(String, bool)>,
    /// Cells, flip-flops (and latches) and area per group.
    pub cells: Vec<(u64, u64, f64)>,
}

fn avg(ts: &[&Table], cap: f64, slew: f64) -> f64 {
    if ts.is_empty() {
        0.0
    } else {
        ts.iter().map(|t| t.at(cap, slew)).sum::<f64>() / ts.len() as f64
    }
}

impl Model {
    pub fn new(nl: &Netlist, lib: &Library, input_slew_ns: f64) -> Result<Model> {
        let n = nl.nets;
        let ng = nl.groups.len();
        // Loads per bit: (instance, pin), capacitance.
        let mut loads: Vec<Vec<(usize, String)>> = vec![Vec::new(); n];
        let mut driver: Vec<Option<(usize, String)>> = vec![None; n];
        let mut cap_r = vec![0.0; n];
        let mut cap_f = vec![0.0; n];
        let mut clock_net = vec![false; n];
        for (i, inst) in nl.instances.iter().enumerate() {
            let cell = &lib.cells[&inst.cell];
            for (pin, bit) in &inst.pins {
                let Some(b) = *bit else { continue };
                let p = cell.pins.get(pin).with_context(|| format!("cell {} ({}) has no pin {pin} in the liberty", inst.name, inst.cell))?;
                if p.direction == Direction::Output {
                    if let Some((j, _)) = &driver[b] {
                        bail!("net {} is driven by {} and {}", nl.bit_name[b], nl.instances[*j].name, inst.name);
                    }
                    driver[b] = Some((i, pin.clone()));
                } else {
                    loads[b].push((i, pin.clone()));
                    cap_r[b] += p.cap_rise * lib.cap_pf;
                    cap_f[b] += p.cap_fall * lib.cap_pf;
                    if p.clock {
                        clock_net[b] = true;
                    }
                }
            }
        }
        // Clock cells: those that drive a clock net, and latches whose outputs feed only those.
        let mut clock_cell = vec![false; nl.instances.len()];
        for b in 0..n {
            if clock_net[b] {
                if let Some((i, _)) = &driver[b] {
                    clock_cell[*i] = true;
                }
            }
        }
        for (i, inst) in nl.instances.iter().enumerate() {
            let cell = &lib.cells[&inst.cell];
            if cell.seq.as_ref().map(|s| s.latch).unwrap_or(false) {
                let outs: Vec<usize> = inst.pins.iter().filter(|(p, _)| cell.pins[p].direction == Direction::Output).filter_map(|(_, b)| *b).collect();
                if !outs.is_empty() && outs.iter().all(|&b| !loads[b].is_empty() && loads[b].iter().all(|(l, _)| clock_cell[*l])) {
                    clock_cell[i] = true;
                }
            }
        }
        // Slews, two passes.
        let mut slew = vec![input_slew_ns; n];
        for _ in 0..2 {
            let prev = slew.clone();
            for b in 0..n {
                let Some((i, pin)) = &driver[b] else { continue };
                let inst = &nl.instances[*i];
                let p = &lib.cells[&inst.cell].pins[pin];
                let ins: Vec<f64> = inst.pins.iter().filter(|(q, _)| q != pin).filter_map(|(_, b)| b.map(|b| prev[b])).collect();
                let s_in = if ins.is_empty() { input_slew_ns } else { ins.iter().sum::<f64>() / ins.len() as f64 };
                if !p.transitions.is_empty() {
                    let r: Vec<&Table> = p.transitions.iter().map(|t| &t.rise).collect();
                    let f: Vec<&Table> = p.transitions.iter().map(|t| &t.fall).collect();
                    slew[b] = 0.5 * (avg(&r, cap_r[b] / lib.cap_pf, s_in) + avg(&f, cap_f[b] / lib.cap_pf, s_in)) * lib.time_ns;
                }
            }
        }
        let v2 = lib.voltage * lib.voltage;
        let mut costs = vec![Cost::default(); n];
        for b in 0..n {
            let mut rise = Vec::new();
            let mut fall = Vec::new();
            // Net switching: the driver's group, or split over the loads for a primary input.
            let cat = if clock_net[b] { CLOCK } else { SWITCH };
            match &driver[b] {
                Some((i, pin)) => {
                    let inst = &nl.instances[*i];
                    let cell = &lib.cells[&inst.cell];
                    let g = inst.group;
                    rise.push((g, cat, 0.5 * cap_r[b] * v2));
                    fall.push((g, cat, 0.5 * cap_f[b] * v2));
                    let p = &cell.pins[pin];
                    let ins: Vec<f64> = inst.pins.iter().filter(|(q, _)| q != pin).filter_map(|(_, b)| b.map(|b| slew[b])).collect();
                    let s_in = if ins.is_empty() { input_slew_ns } else { ins.iter().sum::<f64>() / ins.len() as f64 } / lib.time_ns;
                    let arcs: Vec<_> = p.internal.iter().filter(|ip| ip.related_pin.is_some()).collect();
                    let r: Vec<&Table> = arcs.iter().map(|a| &a.rise).collect();
                    let f: Vec<&Table> = arcs.iter().map(|a| &a.fall).collect();
                    let icat = if clock_cell[*i] { CLOCK } else if cell.is_sequential() { FLOP } else { COMB };
                    rise.push((g, icat, avg(&r, cap_r[b] / lib.cap_pf, s_in) * lib.energy_pj));
                    fall.push((g, icat, avg(&f, cap_f[b] / lib.cap_pf, s_in) * lib.energy_pj));
                }
                None => {
                    let tot_r: f64 = cap_r[b];
                    for (i, pin) in &loads[b] {
                        let inst = &nl.instances[*i];
                        let p = &lib.cells[&inst.cell].pins[pin];
                        if tot_r > 0.0 {
                            rise.push((inst.group, cat, 0.5 * p.cap_rise * lib.cap_pf * v2));
                            fall.push((inst.group, cat, 0.5 * p.cap_fall * lib.cap_pf * v2));
                        }
                    }
                }
            }
            // Input pins with internal energy of their own.
            for (i, pin) in &loads[b] {
                let inst = &nl.instances[*i];
                let cell = &lib.cells[&inst.cell];
                let p = &cell.pins[pin];
                let own: Vec<_> = p.internal.iter().filter(|ip| ip.related_pin.is_none()).collect();
                if own.is_empty() {
                    continue;
                }
                let icat = if p.clock || clock_cell[*i] { CLOCK } else if cell.is_sequential() { FLOP } else { COMB };
                let s = slew[b] / lib.time_ns;
                rise.push((inst.group, icat, own.iter().map(|ip| ip.rise.at(0.0, s)).sum::<f64>() * lib.energy_pj));
                fall.push((inst.group, icat, own.iter().map(|ip| ip.fall.at(0.0, s)).sum::<f64>() * lib.energy_pj));
            }
            costs[b] = Cost { rise, fall };
        }
        let mut leakage_w = vec![0.0; ng];
        let mut cells = vec![(0u64, 0u64, 0.0f64); ng];
        for inst in &nl.instances {
            let c = &lib.cells[&inst.cell];
            leakage_w[inst.group] += c.leakage * lib.leakage_w;
            cells[inst.group].0 += 1;
            if c.is_sequential() {
                cells[inst.group].1 += 1;
            }
            cells[inst.group].2 += c.area;
        }
        Ok(Model { costs, leakage_w, groups: nl.groups.clone(), cells })
    }
}

/// Rising and falling transitions of every net bit, and the simulated time.
#[derive(Clone, Debug, Default)]
pub struct Activity {
    pub rises: Vec<u64>,
    pub falls: Vec<u64>,
    /// Simulated time covered, ns.
    pub time_ns: f64,
}

impl Activity {
    pub fn toggles(&self) -> u64 {
        self.rises.iter().sum::<u64>() + self.falls.iter().sum::<u64>()
    }
}

/// Read a VCD streaming and count the transitions of the netlist's bits. `scope` is the path
/// of the design instance (e.g. `["tb", "dut"]`); variables are matched to the netlist's net
/// names. Transitions from or to x / z are not counted.
pub fn read_vcd(r: impl BufRead, scope: &[&str], nl: &Netlist) -> Result<Activity> {
    let mut p = vcd::Parser::new(r);
    let header = p.parse_header().context("reading the VCD header")?;
    let sc = header.find_scope(scope).with_context(|| format!("the VCD has no scope {}", scope.join(".")))?;
    let (mult, _) = header.timescale.unwrap_or((1, vcd::TimescaleUnit::NS));
    let unit_ns = header.timescale.map(|(_, u)| u.fraction() * 1e9).unwrap_or(1.0) * mult as f64;
    // Id code -> the bits of its value, msb first.
    let mut map: HashMap<vcd::IdCode, Vec<Option<usize>>> = HashMap::new();
    let mut covered = vec![false; nl.nets];
    for item in &sc.items {
        let vcd::ScopeItem::Var(v) = item else { continue };
        // Icarus writes an escaped name with a leading backslash and doubled backslashes.
        let r = v.reference.trim();
        let name = r.strip_prefix('\\').map(|n| n.replace("\\\\", "\\")).unwrap_or_else(|| r.to_string());
        let Some(bits) = nl.net_names.get(&name) else { continue };
        if bits.len() != v.size as usize {
            continue;
        }
        // Netlist bits are lsb first; VCD values msb first.
        let msb_first: Vec<Option<usize>> = bits.iter().rev().copied().collect();
        let e = map.entry(v.code).or_insert_with(|| vec![None; msb_first.len()]);
        for (k, b) in msb_first.iter().enumerate() {
            if let Some(b) = *b {
                if !covered[b] {
                    covered[b] = true;
                    e[k] = Some(b);
                }
            }
        }
    }
    let missing: Vec<&str> = (0..nl.nets).filter(|&b| !covered[b] && !nl.bit_name[b].is_empty()).map(|b| nl.bit_name[b].as_str()).take(5).collect();
    if !missing.is_empty() {
        bail!("the VCD lacks nets of the netlist (e.g. {}): was it dumped from the gate-level run of this netlist?", missing.join(", "));
    }
    let mut state = vec![2u8; nl.nets]; // 0, 1, 2 = x/z
    let mut act = Activity { rises: vec![0; nl.nets], falls: vec![0; nl.nets], time_ns: 0.0 };
    let (mut t_first, mut t_last) = (None, 0u64);
    let apply = |b: usize, v: vcd::Value, state: &mut Vec<u8>, act: &mut Activity| {
        let nv = match v {
            vcd::Value::V0 => 0u8,
            vcd::Value::V1 => 1,
            _ => 2,
        };
        let old = state[b];
        if old != nv {
            if old == 0 && nv == 1 {
                act.rises[b] += 1;
            } else if old == 1 && nv == 0 {
                act.falls[b] += 1;
            }
            state[b] = nv;
        }
    };
    for cmd in p {
        match cmd.context("reading the VCD")? {
            vcd::Command::Timestamp(t) => {
                t_first.get_or_insert(t);
                t_last = t;
            }
            vcd::Command::ChangeScalar(id, v) => {
                if let Some(bits) = map.get(&id) {
                    if let Some(Some(b)) = bits.first() {
                        apply(*b, v, &mut state, &mut act);
                    }
                }
            }
            vcd::Command::ChangeVector(id, vec) => {
                if let Some(bits) = map.get(&id) {
                    // A shorter vector is left-extended (0, or x / z as given).
                    let len = vec.len();
                    let w = bits.len();
                    for (k, b) in bits.iter().enumerate() {
                        let Some(b) = *b else { continue };
                        let v = if k + len >= w {
                            vec.get(k + len - w).unwrap_or(vcd::Value::X)
                        } else {
                            match vec.get(0) {
                                Some(vcd::Value::X) => vcd::Value::X,
                                Some(vcd::Value::Z) => vcd::Value::Z,
                                _ => vcd::Value::V0,
                            }
                        };
                        apply(b, v, &mut state, &mut act);
                    }
                }
            }
            _ => {}
        }
    }
    act.time_ns = (t_last - t_first.unwrap_or(0)) as f64 * unit_ns;
    Ok(act)
}

/// Energy of one run, pJ, by group and category.
#[derive(Clone, Debug, Serialize)]
pub struct Energy {
    pub groups: Vec<String>,
    pub frontend: Vec<bool>,
    /// [group][category], pJ.
    pub by_group: Vec<[f64; 5]>,
    pub toggles: u64,
    pub time_ns: f64,
}

impl Energy {
    pub fn total(&self) -> f64 {
        self.by_group.iter().flatten().sum()
    }
    pub fn category(&self, c: usize) -> f64 {
        self.by_group.iter().map(|g| g[c]).sum()
    }
    pub fn group(&self, g: usize) -> f64 {
        self.by_group[g].iter().sum()
    }
    /// Everything but the groups marked front end.
    pub fn without_frontend(&self) -> f64 {
        (0..self.groups.len()).filter(|&g| !self.frontend[g]).map(|g| self.group(g)).sum()
    }
}

impl Model {
    pub fn energy(&self, act: &Activity) -> Energy {
        let mut by = vec![[0.0f64; 5]; self.groups.len()];
        for (b, c) in self.costs.iter().enumerate() {
            let (r, f) = (act.rises[b] as f64, act.falls[b] as f64);
            if r > 0.0 {
                for &(g, k, e) in &c.rise {
                    by[g][k] += r * e;
                }
            }
            if f > 0.0 {
                for &(g, k, e) in &c.fall {
                    by[g][k] += f * e;
                }
            }
        }
        for (g, l) in self.leakage_w.iter().enumerate() {
            // W x ns = 1e-9 J = 1e3 pJ.
            by[g][LEAK] += l * act.time_ns * 1e3;
        }
        Energy { groups: self.groups.iter().map(|g| g.0.clone()).collect(), frontend: self.groups.iter().map(|g| g.1).collect(), by_group: by, toggles: act.toggles(), time_ns: act.time_ns }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::power::liberty::Library;
    use crate::power::netlist::GroupRule;

    const LIB: &str = r#"library(t) { nom_voltage : 1.8; capacitive_load_unit (1,pf); leakage_power_unit : "1nW";
      cell (INV) { area : 1; cell_leakage_power : 0;
        pin(A) { direction : input; capacitance : 0.01; }
        pin(Y) { direction : output; function : "!A";
          internal_power() { related_pin : "A"; rise_power(scalar) { values ("0.1"); } fall_power(scalar) { values ("0.2"); } } } }
      cell (DFF) { area : 2; cell_leakage_power : 0;
        ff (IQ, IQN) { next_state : "D"; clocked_on : "CLK"; }
        pin(CLK) { direction : input; clock : true; capacitance : 0.02;
          internal_power() { rise_power(scalar) { values ("0.05"); } fall_power(scalar) { values ("0.07"); } } }
        pin(D) { direction : input; capacitance : 0.01; }
        pin(Q) { direction : output; function : "IQ";
          internal_power() { related_pin : "CLK"; rise_power(scalar) { values ("0.03"); } fall_power(scalar) { values ("0.04"); } } } } }"#;

    const NET: &str = r#"{"modules":{"top":{
      "ports":{"a":{"direction":"input","bits":[2]},"clk":{"direction":"input","bits":[3]},"q":{"direction":"output","bits":[5]}},
      "cells":{"u1":{"type":"INV","connections":{"A":[2],"Y":[4]}},"u2":{"type":"DFF","connections":{"CLK":[3],"D":[4],"Q":[5]}}},
      "netnames":{"a":{"hide_name":0,"bits":[2]},"clk":{"hide_name":0,"bits":[3]},"n1":{"hide_name":0,"bits":[4]},"q":{"hide_name":0,"bits":[5]}}}}}"#;

    const VCD: &str = "$timescale 1ns $end\n$scope module tb $end\n$scope module dut $end\n$var wire 1 ! a $end\n$var wire 1 \" clk $end\n$var wire 1 # n1 $end\n$var wire 1 $ q $end\n$upscope $end\n$upscope $end\n$enddefinitions $end\n#0\n0!\n0\"\n1#\n0$\n#10\n1!\n1\"\n0#\n#20\n0!\n0\"\n1#\n1$\n#30\n1!\n1\"\n0#\n#40\n0\"\n";

    /// Every term of a two-cell circuit, worked out by hand from the library above.
    #[test]
    fn energy_of_a_two_cell_circuit_by_hand() {
        let lib = Library::parse(LIB, "t.lib").unwrap();
        let dir = std::env::temp_dir().join(format!("agr-energy-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("n.json");
        std::fs::write(&p, NET).unwrap();
        let rules = vec![
            GroupRule { name: "inv".into(), prefixes: vec!["u1".into()], frontend: true },
            GroupRule { name: "ff".into(), prefixes: vec!["u2".into()], frontend: false },
        ];
        let nl = Netlist::read(&p, "top", &lib, &rules).unwrap();
        let model = Model::new(&nl, &lib, 0.1).unwrap();
        let act = read_vcd(VCD.as_bytes(), &["tb", "dut"], &nl).unwrap();
        // a: 2 rises 1 fall; clk: 2 and 2; n1: 1 and 2; q: 1 rise.
        assert_eq!(act.toggles(), 3 + 4 + 3 + 1);
        assert_eq!(act.time_ns, 40.0);
        let e = model.energy(&act);
        let sw = |c: f64, n: f64| 0.5 * c * 1.8 * 1.8 * n;
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-12, "{a} != {b}");
        // Clock: the clock net's switching into the clock pin, and the pin's own energy.
        close(e.category(CLOCK), sw(0.02, 4.0) + 2.0 * 0.05 + 2.0 * 0.07);
        // Flip-flop internal: Q rose once.
        close(e.category(FLOP), 0.03);
        // Combinational internal: the inverter's output rose once and fell twice.
        close(e.category(COMB), 0.1 + 2.0 * 0.2);
        // Net switching: a (three transitions into A) and n1 (three into D).
        close(e.category(SWITCH), sw(0.01, 3.0) + sw(0.01, 3.0));
        close(e.category(LEAK), 0.0);
        close(e.total(), e.category(CLOCK) + e.category(FLOP) + e.category(COMB) + e.category(SWITCH));
        // By part: the inverter's group has its input net, its output net and its internal
        // energy; the flip-flop's the clock and Q.
        close(e.group(0), sw(0.01, 6.0) + 0.5);
        close(e.group(1), sw(0.02, 4.0) + 0.24 + 0.03);
        close(e.without_frontend(), e.group(1));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
