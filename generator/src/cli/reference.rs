//! `agr help-markdown`: the command reference in Markdown, written from the same clap
//! definitions the parser uses (docs/reference/cli.md is this output; a test keeps it so).

use std::fmt::Write;

use clap::Command;

/// The reference of `root` and every subcommand under it, depth first, in the order `--help`
/// lists them.
pub fn markdown(root: &Command) -> String {
    let mut out = String::new();
    let name = root.get_name().to_string();
    let _ = writeln!(out, "# Command reference\n");
    let _ = writeln!(out, "Every command and flag of `{name}` {}, as `{name} <command> --help` prints them. This page is generated: `{name} help-markdown > docs/reference/cli.md`.\n", root.get_version().map(|v| format!("version {v}")).unwrap_or_default());
    let mut toc = String::new();
    let mut body = String::new();
    walk(root, &name, 0, &mut toc, &mut body);
    out.push_str(&toc);
    out.push('\n');
    out.push_str(&body);
    out
}

fn anchor(path: &str) -> String {
    path.chars().filter_map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { Some(c.to_ascii_lowercase()) } else if c == ' ' { Some('-') } else { None }).collect()
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ").replace('|', "\\|")
}

fn walk(cmd: &Command, path: &str, depth: usize, toc: &mut String, body: &mut String) {
    let _ = writeln!(toc, "{}- [`{path}`](#{})", "  ".repeat(depth), anchor(path));
    let _ = writeln!(body, "## `{path}`\n");
    if let Some(about) = cmd.get_long_about().or(cmd.get_about()) {
        let _ = writeln!(body, "{}\n", about.to_string().trim());
    }
    let usage = cmd.clone().bin_name(path).render_usage().to_string();
    let usage = usage.trim_start_matches("Usage: ").trim();
    let _ = writeln!(body, "```text\n{usage}\n```\n");
    let subs: Vec<&Command> = cmd.get_subcommands().filter(|s| !s.is_hide_set() && s.get_name() != "help").collect();
    if !subs.is_empty() {
        let _ = writeln!(body, "| command | what |\n|---|---|");
        for s in &subs {
            let sp = format!("{path} {}", s.get_name());
            let _ = writeln!(body, "| [`{}`](#{}) | {} |", s.get_name(), anchor(&sp), one_line(&s.get_about().map(|a| a.to_string()).unwrap_or_default()));
        }
        body.push('\n');
    }
    let args: Vec<&clap::Arg> = cmd.get_arguments().filter(|a| !a.is_hide_set() && a.get_id() != "help" && a.get_id() != "version").collect();
    if !args.is_empty() {
        let _ = writeln!(body, "| argument | what | default | values |\n|---|---|---|---|");
        for a in args {
            let name = match (a.get_long(), a.is_positional()) {
                (_, true) => format!("`{}`", a.get_value_names().and_then(|v| v.first()).map(|v| v.to_string()).unwrap_or_else(|| a.get_id().to_string().to_uppercase())),
                (Some(l), false) => {
                    let takes = a.get_action().takes_values();
                    let value = a.get_value_names().and_then(|v| v.first()).map(|v| v.to_string()).unwrap_or_else(|| a.get_id().to_string().to_uppercase());
                    if takes { format!("`--{l} <{value}>`") } else { format!("`--{l}`") }
                }
                (None, false) => format!("`-{}`", a.get_short().unwrap_or('?')),
            };
            let help = a.get_long_help().or(a.get_help()).map(|h| one_line(&h.to_string())).unwrap_or_default();
            let heading = a.get_help_heading().map(|h| format!("({h}) ")).unwrap_or_default();
            let default: Vec<String> = a.get_default_values().iter().map(|v| v.to_string_lossy().to_string()).collect();
            let values: Vec<String> = a.get_possible_values().iter().filter(|v| !v.is_hide_set()).map(|v| format!("`{}`", v.get_name())).collect();
            let _ = writeln!(body, "| {name} | {heading}{help} | {} | {} |", if default.is_empty() { String::new() } else { format!("`{}`", default.join(",")) }, values.join(", "));
        }
        body.push('\n');
    }
    for s in subs {
        walk(s, &format!("{path} {}", s.get_name()), depth + 1, toc, body);
    }
}
