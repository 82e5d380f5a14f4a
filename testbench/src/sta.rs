//! Static timing of a package against its own timing constraints: OpenSTA (Debian `opensta`,
//! the `sta` command) reads the package's SDC (`<name>.sdc`, named in `params.json`) and the
//! package's gate-level netlist on a Liberty library (the power flow's mapping,
//! [`crate::power::map`]), checks that the constraints cover the design (`check_setup`: no
//! unclocked register, no unconstrained endpoint, no combinational loop) and reports, per path
//! group (one per clock, and the asynchronous resets' recovery checks), the worst setup slack
//! and its path.
//!
//! Limits, as for any pre-layout timing: ideal clocks (no clock tree), no wire loads, and no
//! buffering of high-fanout nets (Yosys' `abc` maps without sizing), so the slacks compare
//! designs and clocks rather than promise silicon.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use crate::package::Package;

/// The OpenSTA command.
pub const TOOL: &str = "sta";

/// The worst path of one path group.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct GroupTiming {
    /// The clock, or `**async_default**` (asynchronous set/reset recovery and removal).
    pub group: String,
    /// The clock's period, ns (none for the asynchronous group).
    pub period_ns: Option<f64>,
    pub slack_ns: f64,
    pub arrival_ns: f64,
    pub required_ns: f64,
    /// The path's start: the RTL register (`u_ap.r[14]`) or input port.
    pub from: String,
    /// Its end: the RTL register or output port.
    pub to: String,
    /// The flip-flop cell's netlist name where `from` names the register it holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_cell: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_cell: Option<String>,
}

/// What OpenSTA found for one package.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct StaReport {
    /// `sta -version`.
    pub tool: String,
    pub liberty: String,
    /// The constraints file, relative to the package.
    pub sdc: String,
    /// Clocks the SDC defines: name and period, ns.
    pub clocks: Vec<(String, f64)>,
    pub groups: Vec<GroupTiming>,
    /// `check_setup`'s findings (unclocked registers, unconstrained endpoints, loops, ...),
    /// one line each; registers that more than one clock reaches (a clock multiplexer's) are
    /// counted apart.
    pub problems: Vec<String>,
    /// Registers more than one clock reaches (through a clock multiplexer).
    pub multi_clock_registers: u64,
    /// Endpoints with no path because a constant drives them (a register whose input is
    /// tied, which no constraint can time): not a gap in the constraints.
    #[serde(default)]
    pub constant_endpoints: Vec<String>,
}

impl StaReport {
    /// Move the unconstrained endpoints that a constant drives (in `netlist`, the pin's
    /// connection is a literal) out of the problems into `constant_endpoints`.
    fn set_aside_constant_endpoints(&mut self, log: &str, netlist: &str) {
        let mut lines = log.lines().skip_while(|l| !l.contains("agr: check_setup"));
        let mut listed = Vec::new();
        while let Some(l) = lines.next() {
            if l.contains("unconstrained endpoint") {
                for e in lines.by_ref() {
                    let Some(name) = e.strip_prefix("  ") else { break };
                    listed.push(name.trim().to_string());
                }
                break;
            }
        }
        let constant = |endpoint: &str| -> bool {
            let Some((inst, pin)) = endpoint.rsplit_once('/') else { return false };
            let Some(block) = instance_block(netlist, inst) else { return false };
            block.lines().any(|l| {
                let l = l.trim();
                l.starts_with(&format!(".{pin}(")) && ["1'h0)", "1'h1)", "1'b0)", "1'b1)"].iter().any(|c| l.trim_end_matches(',').ends_with(c))
            })
        };
        let (tied, open): (Vec<String>, Vec<String>) = listed.into_iter().partition(|e| constant(e));
        if !tied.is_empty() {
            self.problems.retain(|p| !p.contains("unconstrained endpoint"));
            if !open.is_empty() {
                self.problems.push(format!("{} unconstrained endpoint{}: {}", open.len(), if open.len() == 1 { "" } else { "s" }, open.join(", ")));
            }
            self.constant_endpoints = tied;
        }
    }

    /// Name each path's ends and each listed endpoint by the RTL register the flip-flop holds
    /// (the net its `Q` drives, e.g. `u_ap.r[14]`) instead of the cell name Yosys gave it
    /// (`$auto$ff.cc:266:slice$3667`); the cell's own name stays in `from_cell` / `to_cell`.
    /// A port, or a cell whose output net kept no RTL name, keeps its name.
    fn name_registers(&mut self, netlist: &str) {
        for g in &mut self.groups {
            if let Some(r) = register_of(netlist, &g.from) {
                g.from_cell = Some(std::mem::replace(&mut g.from, r));
            }
            if let Some(r) = register_of(netlist, &g.to) {
                g.to_cell = Some(std::mem::replace(&mut g.to, r));
            }
        }
        let rename = |endpoint: &str| -> String {
            match endpoint.rsplit_once('/') {
                Some((inst, pin)) => match register_of(netlist, inst) {
                    Some(r) => format!("{r} ({inst}/{pin})"),
                    None => endpoint.to_string(),
                },
                None => endpoint.to_string(),
            }
        };
        for e in &mut self.constant_endpoints {
            *e = rename(e);
        }
        for p in &mut self.problems {
            if let Some((head, list)) = p.split_once(": ") {
                if head.contains("unconstrained endpoint") {
                    *p = format!("{head}: {}", list.split(", ").map(rename).collect::<Vec<_>>().join(", "));
                }
            }
        }
    }

    /// The worst slack over every group.
    pub fn worst_slack_ns(&self) -> Option<f64> {
        self.groups.iter().map(|g| g.slack_ns).min_by(f64::total_cmp)
    }

    /// The critical path (ns): over the path groups of a clock (the recovery and gating checks
    /// aside), the period less the worst setup slack. None when no clocked path was timed.
    pub fn critical_path_ns(&self) -> Option<f64> {
        self.groups.iter().filter_map(|g| g.period_ns.map(|p| p - g.slack_ns)).max_by(f64::total_cmp).filter(|c| *c > 0.0)
    }

    /// Every constraint met and nothing left unconstrained.
    pub fn met(&self) -> bool {
        self.problems.is_empty() && self.groups.iter().all(|g| g.slack_ns >= 0.0)
    }
}

/// The text of instance `inst` (as OpenSTA prints it) in Yosys' structural netlist, from its
/// name to its `);`.
fn instance_block<'a>(netlist: &'a str, inst: &str) -> Option<&'a str> {
    // OpenSTA doubles the backslash inside a flattened name (`$flatten\\u_cg.$auto...`); the
    // netlist has it once.
    let inst = inst.replace("\\\\", "\\");
    // `\name  (` opens an escaped-identifier instance, ` name (` a plain one.
    let at = netlist.find(&format!("\\{inst} ")).or_else(|| netlist.find(&format!(" {inst} (")))?;
    Some(&netlist[at..netlist[at..].find(");").map(|e| at + e).unwrap_or(netlist.len())])
}

/// The RTL register that flip-flop instance `inst` holds: the net its `Q` pin drives, without
/// Verilog's escape (`\u_ap.r [14]` reads `u_ap.r[14]`). None for a port or a name Yosys made
/// up (`$...`, `_123_`).
fn register_of(netlist: &str, inst: &str) -> Option<String> {
    if !inst.starts_with('$') {
        return None;
    }
    let block = instance_block(netlist, inst)?;
    // A flip-flop's or latch's Q, else a gate's Y (a clock gate's output).
    let pin = |p: &str| block.lines().find_map(|l| l.trim().strip_prefix(p).map(|r| r.trim_end_matches(',').trim_end_matches(')').trim().to_string()));
    let q = pin(".Q(").or_else(|| pin(".Y("))?;
    let name: String = q.trim_start_matches('\\').split_whitespace().collect();
    (!name.is_empty() && !name.starts_with('$') && !name.starts_with('_') && !name.contains('\'')).then_some(name)
}

/// The package's constraints file (`params.json` `timing.sdc`).
pub fn sdc_of(pkg: &Package) -> Result<PathBuf> {
    let f = pkg.params.timing.as_ref().map(|t| t.sdc.as_str()).with_context(|| format!("{}/params.json: no `timing.sdc` (generated by an older agr?)", pkg.dir.display()))?;
    let p = pkg.dir.join(f);
    anyhow::ensure!(p.is_file(), "{}: the constraints file params.json names is missing", p.display());
    Ok(p)
}

/// Run OpenSTA on `netlist_v` (top `pkg.top`, cells of `liberty`) with the package's SDC; the
/// script and log go to `work`.
pub fn run(pkg: &Package, netlist_v: &Path, liberty: &Path, work: &Path) -> Result<StaReport> {
    let version = Command::new(TOOL).arg("-version").output().ok().filter(|o| o.status.success()).map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let Some(version) = version else { bail!("`{TOOL}` (OpenSTA) was not found on PATH: install it (Debian: apt-get install -y opensta, or run scripts/test)") };
    let sdc = sdc_of(pkg)?;
    std::fs::create_dir_all(work).with_context(|| format!("creating {}", work.display()))?;
    let abs = |p: &Path| std::fs::canonicalize(p).with_context(|| format!("{}", p.display()));
    let script = format!(
        "read_liberty {lib}\nread_verilog {net}\nlink_design {top}\nread_sdc {sdc}\nputs \"agr: check_setup\"\ncheck_setup -verbose -no_clock -unconstrained_endpoints -loops -generated_clocks -multiple_clock\nputs \"agr: clocks\"\nreport_clock_properties\nputs \"agr: paths\"\nreport_checks -path_delay max -group_count 1 -digits 3\nputs \"agr: end\"\n",
        lib = abs(liberty)?.display(),
        net = abs(netlist_v)?.display(),
        top = pkg.top,
        sdc = abs(&sdc)?.display()
    );
    let script_path = work.join(format!("{}-sta.tcl", pkg.name));
    std::fs::write(&script_path, &script).with_context(|| format!("writing {}", script_path.display()))?;
    let log = work.join(format!("{}-sta.log", pkg.name));
    let text = crate::tools::run_tool(Command::new(TOOL).arg("-no_splash").arg("-exit").arg(&script_path), "OpenSTA", &log)?;
    let mut r = parse(&text).with_context(|| format!("reading OpenSTA's report ({})", log.display()))?;
    let netlist = std::fs::read_to_string(netlist_v).with_context(|| format!("reading {}", netlist_v.display()))?;
    r.set_aside_constant_endpoints(&text, &netlist);
    r.name_registers(&netlist);
    r.tool = format!("OpenSTA {version}");
    r.liberty = liberty.display().to_string();
    r.sdc = sdc.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default();
    Ok(r)
}

/// Read the log of the script [`run`] writes.
pub fn parse(text: &str) -> Result<StaReport> {
    if let Some(e) = text.lines().find(|l| l.starts_with("Error")) {
        bail!("OpenSTA: {e}");
    }
    anyhow::ensure!(text.contains("agr: end"), "OpenSTA stopped before the end of the script");
    let section = |from: &str, to: &str| -> &str {
        let a = text.find(from).map(|i| i + from.len()).unwrap_or(text.len());
        let b = text[a..].find(to).map(|i| a + i).unwrap_or(text.len());
        &text[a..b]
    };
    let mut problems = Vec::new();
    let mut multi = 0u64;
    for l in section("agr: check_setup", "agr: clocks").lines().filter(|l| l.starts_with("Warning")) {
        // "Warning: There are 12 register/latch pins with multiple clocks."
        if l.contains("with multiple clocks") {
            multi = l.split_whitespace().find_map(|w| w.parse().ok()).unwrap_or(0);
        } else {
            problems.push(l.trim_start_matches("Warning: ").to_string());
        }
    }
    let mut clocks = Vec::new();
    for l in section("agr: clocks", "agr: paths").lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.len() >= 2 && w[0] != "Clock" && !w[0].starts_with('-') {
            if let Ok(p) = w[1].parse::<f64>() {
                clocks.push((w[0].to_string(), p));
            }
        }
    }
    let mut groups = Vec::new();
    for block in section("agr: paths", "agr: end").split("Startpoint: ").skip(1) {
        let line_after = |key: &str| block.lines().find_map(|l| l.trim().strip_prefix(key).map(|s| s.trim().to_string()));
        let value_of = |label: &str| -> Option<f64> { block.lines().find(|l| l.trim_end().ends_with(label)).and_then(|l| l.split_whitespace().next()?.parse().ok()) };
        let from = block.lines().next().unwrap_or_default().split(" (").next().unwrap_or_default().trim().to_string();
        let to = line_after("Endpoint:").unwrap_or_default().split(" (").next().unwrap_or_default().to_string();
        let group = line_after("Path Group:").context("a path without a group")?;
        let slack = block.lines().find(|l| l.contains("slack (")).and_then(|l| l.split_whitespace().next()?.parse().ok()).context("a path without a slack")?;
        let period_ns = clocks.iter().find(|c| c.0 == group).map(|c| c.1);
        groups.push(GroupTiming {
            group,
            period_ns,
            slack_ns: slack,
            arrival_ns: value_of("data arrival time").context("a path without its arrival time")?,
            required_ns: value_of("data required time").context("a path without its required time")?,
            from,
            to,
            from_cell: None,
            to_cell: None,
        });
    }
    anyhow::ensure!(!clocks.is_empty(), "the constraints define no clock");
    Ok(StaReport { tool: String::new(), liberty: String::new(), sdc: String::new(), clocks, groups, problems, multi_clock_registers: multi, constant_endpoints: Vec::new() })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log in OpenSTA 2.0's format: the clocks, one group's worst path, a finding.
    #[test]
    fn reads_clocks_paths_and_findings() {
        let log = "agr: check_setup\nWarning: There are 3 unconstrained endpoints.\n  x[0]\nWarning: There are 12 register/latch pins with multiple clocks.\nagr: clocks\nClock   Period   Waveform\n----------------------------------------------------\nclk     10.000     0.000   5.000\nagr: paths\nStartpoint: $auto$ff.cc:266:slice$2146\n            (rising edge-triggered flip-flop clocked by clk)\nEndpoint: $auto$ff.cc:266:slice$2058\n          (rising edge-triggered flip-flop clocked by clk)\nPath Group: clk\nPath Type: max\n\n   Delay     Time   Description\n-----\n            6.473   data arrival time\n\n           9.818   data required time\n           -6.473   data arrival time\n-----\n            3.344   slack (MET)\n\nagr: end\n";
        let r = parse(log).unwrap();
        assert_eq!(r.clocks, vec![("clk".to_string(), 10.0)]);
        assert_eq!(r.groups.len(), 1);
        let g = &r.groups[0];
        assert_eq!((g.group.as_str(), g.period_ns, g.slack_ns, g.arrival_ns, g.required_ns), ("clk", Some(10.0), 3.344, 6.473, 9.818));
        assert_eq!((g.from.as_str(), g.to.as_str()), ("$auto$ff.cc:266:slice$2146", "$auto$ff.cc:266:slice$2058"));
        assert_eq!(r.problems, vec!["There are 3 unconstrained endpoints.".to_string()]);
        assert_eq!(r.multi_clock_registers, 12);
        assert!(!r.met());
        assert!(parse("Error: c.sdc, 1 unknown command\nagr: end\n").unwrap_err().to_string().contains("unknown command"));
        // Endpoints a constant drives are set aside; the others stay a problem.
        let mut r2 = r.clone();
        let log2 = "agr: check_setup\nWarning: There are 2 unconstrained endpoints.\n  $auto$ff.cc:1:slice$5/D\n  $auto$ff.cc:1:slice$6/D\nagr: clocks\n";
        let net = "  DFFPOSX1 \\$auto$ff.cc:1:slice$5  (\n    .CLK(clk),\n    .D(1'h1),\n    .Q(q)\n  );\n  DFFPOSX1 \\$auto$ff.cc:1:slice$6  (\n    .CLK(clk),\n    .D(n1),\n    .Q(q2)\n  );\n";
        r2.problems = vec!["There are 2 unconstrained endpoints.".into()];
        r2.set_aside_constant_endpoints(log2, net);
        assert_eq!(r2.constant_endpoints, vec!["$auto$ff.cc:1:slice$5/D".to_string()]);
        assert_eq!(r2.problems, vec!["1 unconstrained endpoint: $auto$ff.cc:1:slice$6/D".to_string()]);
        assert!(parse("agr: check_setup\n").is_err());
        // Path ends and endpoints read as the registers the cells hold.
        let mut r3 = r.clone();
        let net3 = "  DFFPOSX1 \\$auto$ff.cc:266:slice$2146  (\n    .CLK(clk),\n    .D(n1),\n    .Q(\\u_ap.r [14])\n  );\n  DFFPOSX1 \\$auto$ff.cc:266:slice$2058  (\n    .CLK(clk),\n    .D(n2),\n    .Q(_07_)\n  );\n";
        r3.problems = vec!["1 unconstrained endpoint: $auto$ff.cc:266:slice$2146/D".into()];
        r3.name_registers(net3);
        let g3 = &r3.groups[0];
        assert_eq!((g3.from.as_str(), g3.from_cell.as_deref()), ("u_ap.r[14]", Some("$auto$ff.cc:266:slice$2146")));
        assert_eq!((g3.to.as_str(), g3.to_cell.as_deref()), ("$auto$ff.cc:266:slice$2058", None), "a made-up output net keeps the cell name");
        assert_eq!(r3.problems, vec!["1 unconstrained endpoint: u_ap.r[14] ($auto$ff.cc:266:slice$2146/D)".to_string()]);
        // A clock gate inside a flattened instance: OpenSTA doubles its backslash; the latch is
        // named by its Q, the AND gate by its Y.
        let net4 = "  AND2X2 \\$flatten\\u_cg.$abc$1$auto$blifparse.cc:386:parse_blif$9  (\n    .A(clk),\n    .B(\\u_cg.en_l ),\n    .Y(\\u_cg.gclk )\n  );\n  LATCH \\$flatten\\u_cg.$auto$ff.cc:266:slice$8  (\n    .CLK(n1),\n    .D(\\u_cg.en ),\n    .Q(\\u_cg.en_l )\n  );\n";
        assert_eq!(register_of(net4, "$flatten\\\\u_cg.$auto$ff.cc:266:slice$8").as_deref(), Some("u_cg.en_l"));
        assert_eq!(register_of(net4, "$flatten\\\\u_cg.$abc$1$auto$blifparse.cc:386:parse_blif$9").as_deref(), Some("u_cg.gclk"));
    }
}
