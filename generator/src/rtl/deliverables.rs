//! What a package gives a user besides its modules: an instantiation template
//! (`<name>_inst.v`, the top instantiated with each port wired to a signal of its name) and a
//! VHDL component declaration (`<name>_component.vhd`) for mixed-language designs, both from
//! the top module's own port list.

use anyhow::{Context, Result};

use crate::rtl::emit::GeneratedFile;

/// One port of a top module, as its declaration gives it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Port {
    pub input: bool,
    pub name: String,
    /// The declared range `[msb:lsb]`, none for a one-bit port.
    pub range: Option<(u32, u32)>,
}

impl Port {
    /// Bits of the port.
    pub fn bits(&self) -> u32 {
        self.range.map_or(1, |(m, l)| m.abs_diff(l) + 1)
    }
}

/// The ports of module `top` in `text`, in order (each declared on a line of its own, as agr
/// writes its tops).
pub fn top_ports(text: &str, top: &str) -> Result<Vec<Port>> {
    let start = text.find(&format!("module {top} (")).with_context(|| format!("module {top} not found in its file"))?;
    let mut ports = Vec::new();
    for line in text[start..].lines().skip(1) {
        let l = line.trim();
        if l.starts_with(");") {
            return Ok(ports);
        }
        let (input, rest) = match l.split_once(char::is_whitespace) {
            Some(("input", r)) => (true, r),
            Some(("output", r)) => (false, r),
            _ => continue,
        };
        let rest = rest.trim_end_matches(',');
        let name = rest.split_whitespace().last().unwrap_or_default();
        anyhow::ensure!(name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && !name.is_empty(), "module {top}: cannot read the port of `{l}`");
        let range = match (rest.find('['), rest.find(']')) {
            (Some(a), Some(b)) if a < b => {
                let (m, n) = rest[a + 1..b].split_once(':').with_context(|| format!("module {top}: cannot read the range of `{l}`"))?;
                let num = |s: &str| s.trim().parse::<u32>().with_context(|| format!("module {top}: the range of `{l}` is not numeric"));
                Some((num(m)?, num(n)?))
            }
            _ => None,
        };
        ports.push(Port { input, name: name.to_string(), range });
    }
    anyhow::bail!("module {top}: the port list does not end")
}

/// `<name>_inst.v`: a module of the top's ports that instantiates the top with each port
/// wired to the signal of its name: the instance to copy into a design, and a file that
/// lints with the package.
pub fn instantiation_template(name: &str, header: &str, ports: &[Port]) -> GeneratedFile {
    let module = format!("{name}_inst");
    let decl: Vec<String> = ports
        .iter()
        .map(|p| format!("    {} wire {}{}", if p.input { "input " } else { "output" }, p.range.map(|(m, l)| format!("[{m}:{l}] ")).unwrap_or_default(), p.name))
        .collect();
    let conn: Vec<String> = ports.iter().map(|p| format!("        .{n}({n})", n = p.name)).collect();
    let text = format!(
        "{header}\n// Instantiation template of {name}: the instance below, each port wired to a signal of its\n// name, is the one to copy into a design (this module only passes the ports through, so\n// that the template compiles and lints with the package).\nmodule {module} (\n{}\n);\n    {name} u_{name} (\n{}\n    );\nendmodule\n{}\n",
        decl.join(",\n"),
        conn.join(",\n"),
        crate::rtl::emit::VERILOG_FOOTER
    );
    GeneratedFile { path: format!("{module}.v"), contents: text }
}

/// `<name>_component.vhd`: the top as a VHDL component in a package `<name>_pkg`
/// (`std_logic` and `std_logic_vector`, the Verilog ranges kept), for a VHDL design that
/// instantiates the Verilog core.
pub fn vhdl_component(name: &str, header_lines: &str, ports: &[Port]) -> GeneratedFile {
    let width = ports.iter().map(|p| p.name.len()).max().unwrap_or(0);
    let decl: Vec<String> = ports
        .iter()
        .map(|p| {
            let ty = match p.range {
                None => "std_logic".to_string(),
                Some((m, l)) => format!("std_logic_vector({m} {} {l})", if m >= l { "downto" } else { "to" }),
            };
            format!("      {:width$} : {} {ty}", p.name, if p.input { "in " } else { "out" })
        })
        .collect();
    let comments: String = header_lines.lines().map(|l| format!("--{}\n", l.strip_prefix("//").unwrap_or(l))).collect();
    let text = format!(
        "{comments}-- The component declaration of the Verilog module {name}, for VHDL designs: analyse this\n-- package, then instantiate {name} as a component (the simulator or synthesis tool binds\n-- it to the Verilog module).\nlibrary ieee;\nuse ieee.std_logic_1164.all;\n\npackage {name}_pkg is\n  component {name} is\n    port (\n{}\n    );\n  end component {name};\nend package {name}_pkg;\n",
        decl.join(";\n")
    );
    GeneratedFile { path: format!("{name}_component.vhd"), contents: text }
}

/// The instantiation template and the VHDL component of the package `name`, from its top
/// module among `modules` (its header, naming the generator and every parameter, heads both).
pub fn for_top(name: &str, modules: &[GeneratedFile]) -> Result<Vec<GeneratedFile>> {
    let top = modules.iter().find(|m| m.path == format!("{name}.v")).with_context(|| format!("{name}.v is not among the modules"))?;
    let ports = top_ports(&top.contents, name)?;
    let end = top.contents.find("`default_nettype none").with_context(|| format!("{name}.v has no header"))? + "`default_nettype none".len();
    let header = top.contents[..end].replacen(&format!("// Module {name} of"), &format!("// Module {name}_inst of"), 1);
    let comments: String = top.contents[..end]
        .lines()
        .filter(|l| l.starts_with("//"))
        .map(|l| l.replacen(&format!("// Module {name} of"), &format!("// The component {name} of"), 1) + "\n")
        .collect();
    Ok(vec![instantiation_template(name, &header, &ports), vhdl_component(name, &comments, &ports)])
}
