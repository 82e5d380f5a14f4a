//! The mapped gate-level netlist, read from Yosys's `write_json` of the flattened top module:
//! cells with their library types and pin connections, nets (bits) with their names, the top
//! module's ports. Every cell gets a power group (a part of the design: front end, ROM, an
//! iteration stage, ...) from the package's group rules.

use std::collections::{BTreeMap, HashMap, VecDeque};
use std::path::Path;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::liberty::{Direction, Library};

/// A rule that puts cells into a group by name: a cell whose name, or the name of a net it
/// drives, starts with one of `prefixes` (or equals one without its bit index) belongs to it.
/// Written by the generator into the package's `params.json` (`power.groups`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct GroupRule {
    pub name: String,
    pub prefixes: Vec<String>,
    /// Part of the angle front end and the ROM read (left out of the paper's Table 3 figures).
    #[serde(default)]
    pub frontend: bool,
}

/// One cell instance of the netlist.
#[derive(Clone, Debug)]
pub struct Instance {
    pub name: String,
    pub cell: String,
    /// (pin, net bit) for every connected pin; `None` for a constant.
    pub pins: Vec<(String, Option<usize>)>,
    pub group: usize,
}

#[derive(Clone, Debug)]
pub struct Netlist {
    pub top: String,
    pub instances: Vec<Instance>,
    /// Net bits: 0..nets. Names for the VCD: (net name, bit index in that net) per bit.
    pub nets: usize,
    pub net_names: HashMap<String, Vec<Option<usize>>>,
    /// The best (public when there is one) name of each bit, for reports.
    pub bit_name: Vec<String>,
    pub inputs: Vec<usize>,
    pub outputs: Vec<usize>,
    /// Group names (the rules' plus "control" for what no rule claims) and whether each is
    /// front end.
    pub groups: Vec<(String, bool)>,
}

fn bits(v: &Value) -> Vec<Option<usize>> {
    v.as_array().map(|a| a.iter().map(|b| b.as_u64().map(|n| n as usize)).collect()).unwrap_or_default()
}

/// A name without its escape and the `$flatten\` that Yosys puts before the instance path of
/// a flattened cell or net.
fn strip(name: &str) -> &str {
    let mut n = name.strip_prefix('\\').unwrap_or(name);
    while let Some(r) = n.strip_prefix("$flatten\\") {
        n = r;
    }
    n
}

/// A prefix ending in `_` or `.` matches any name it starts; any other prefix matches the
/// name itself, a bit of it (`name[3]`) or what lies inside it (`name.sub`), so that `run_1`
/// does not claim `run_10`.
fn matches(rule: &GroupRule, name: &str) -> bool {
    let n = strip(name);
    rule.prefixes.iter().any(|p| {
        n.starts_with(p.as_str()) && (p.ends_with(['_', '.']) || n.len() == p.len() || n[p.len()..].starts_with(['[', '.']))
    })
}

/// The first of `rules` that claims a (hierarchical, flattened) cell or net name.
pub fn group_of(rules: &[GroupRule], name: &str) -> Option<usize> {
    rules.iter().position(|r| matches(r, name))
}

impl Netlist {
    /// Read `path` (Yosys JSON), take module `top`, check every cell type against `lib`.
    pub fn read(path: &Path, top: &str, lib: &Library, rules: &[GroupRule]) -> Result<Netlist> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let v: Value = serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
        let m = v.get("modules").and_then(|m| m.get(top)).with_context(|| format!("{}: no module `{top}`", path.display()))?;
        let mut nets = 0usize;
        let mut net_names: HashMap<String, Vec<Option<usize>>> = HashMap::new();
        let mut bit_name: BTreeMap<usize, (bool, String)> = BTreeMap::new();
        if let Some(nn) = m.get("netnames").and_then(Value::as_object) {
            for (name, n) in nn {
                let b = bits(&n["bits"]);
                let public = n.get("hide_name").and_then(Value::as_u64) == Some(0);
                for (k, bit) in b.iter().enumerate() {
                    if let Some(bit) = *bit {
                        nets = nets.max(bit + 1);
                        let label = if b.len() > 1 { format!("{name}[{k}]") } else { name.clone() };
                        let e = bit_name.entry(bit).or_insert((public, label.clone()));
                        if public && !e.0 {
                            *e = (true, label);
                        }
                    }
                }
                net_names.insert(name.clone(), b);
            }
        }
        let mut inputs = Vec::new();
        let mut outputs = Vec::new();
        if let Some(ps) = m.get("ports").and_then(Value::as_object) {
            for p in ps.values() {
                let b: Vec<usize> = bits(&p["bits"]).into_iter().flatten().collect();
                match p.get("direction").and_then(Value::as_str) {
                    Some("input") => inputs.extend(b),
                    _ => outputs.extend(b),
                }
            }
        }
        let mut groups: Vec<(String, bool)> = rules.iter().map(|r| (r.name.clone(), r.frontend)).collect();
        let control = groups.len();
        groups.push(("control".into(), false));
        let mut instances = Vec::new();
        if let Some(cs) = m.get("cells").and_then(Value::as_object) {
            for (name, c) in cs {
                let ty = c.get("type").and_then(Value::as_str).unwrap_or("").to_string();
                if !lib.cells.contains_key(&ty) {
                    bail!("{}: cell {name} has type `{ty}`, which the liberty library does not have (was the design mapped onto it?)", path.display());
                }
                let mut pins = Vec::new();
                if let Some(cn) = c.get("connections").and_then(Value::as_object) {
                    for (pin, b) in cn {
                        let b = bits(b);
                        if b.len() != 1 {
                            bail!("{}: cell {name} pin {pin} has {} bits", path.display(), b.len());
                        }
                        if let Some(bit) = b[0] {
                            nets = nets.max(bit + 1);
                        }
                        pins.push((pin.clone(), b[0]));
                    }
                }
                instances.push(Instance { name: name.clone(), cell: ty, pins, group: usize::MAX });
            }
        }
        let mut names = vec![String::new(); nets];
        for (b, (_, n)) in bit_name {
            names[b] = n;
        }
        let mut nl = Netlist { top: top.to_string(), instances, nets, net_names, bit_name: names, inputs, outputs, groups };
        nl.assign_groups(lib, rules, control);
        Ok(nl)
    }

    /// Groups: by the cell's name, else by the public name of a net it drives, else the group
    /// most of its fan-out cone reaches first (breadth first), else "control".
    fn assign_groups(&mut self, lib: &Library, rules: &[GroupRule], control: usize) {
        let by_name = |n: &str| rules.iter().position(|r| matches(r, n));
        let mut loads: Vec<Vec<usize>> = vec![Vec::new(); self.nets];
        for (i, inst) in self.instances.iter().enumerate() {
            let cell = &lib.cells[&inst.cell];
            for (pin, bit) in &inst.pins {
                if let (Some(b), Some(p)) = (bit, cell.pins.get(pin)) {
                    if p.direction != Direction::Output {
                        loads[*b].push(i);
                    }
                }
            }
        }
        let out_bits = |inst: &Instance| -> Vec<usize> {
            let cell = &lib.cells[&inst.cell];
            inst.pins.iter().filter(|(p, _)| cell.pins.get(p).map(|p| p.direction != Direction::Input).unwrap_or(false)).filter_map(|(_, b)| *b).collect()
        };
        for i in 0..self.instances.len() {
            let inst = &self.instances[i];
            let mut g = by_name(&inst.name);
            if g.is_none() {
                for b in out_bits(inst) {
                    if let Some(k) = by_name(&self.bit_name[b]) {
                        g = Some(k);
                        break;
                    }
                }
            }
            self.instances[i].group = g.unwrap_or(usize::MAX);
        }
        // Which cells got their group by a name (the votes of the fan-out walk below).
        let named: Vec<bool> = self.instances.iter().map(|c| c.group != usize::MAX).collect();
        let out_group: HashMap<usize, usize> = self.outputs.iter().filter_map(|&b| by_name(&self.bit_name[b]).map(|g| (b, g))).collect();
        for i in 0..self.instances.len() {
            if self.instances[i].group != usize::MAX {
                continue;
            }
            let mut seen = vec![false; self.instances.len()];
            let mut q: VecDeque<usize> = VecDeque::from([i]);
            seen[i] = true;
            let mut votes: BTreeMap<usize, usize> = BTreeMap::new();
            while let Some(c) = q.pop_front() {
                for b in out_bits(&self.instances[c]) {
                    if let Some(g) = out_group.get(&b) {
                        *votes.entry(*g).or_default() += 1;
                    }
                    for &l in &loads[b] {
                        if seen[l] {
                            continue;
                        }
                        seen[l] = true;
                        if named[l] {
                            *votes.entry(self.instances[l].group).or_default() += 1;
                        } else {
                            q.push_back(l);
                        }
                    }
                }
                if !votes.is_empty() {
                    break;
                }
            }
            self.instances[i].group = votes.into_iter().max_by_key(|&(g, n)| (n, std::cmp::Reverse(g))).map(|(g, _)| g).unwrap_or(control);
        }
    }
}
