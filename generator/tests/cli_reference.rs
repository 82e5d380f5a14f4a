//! The checked-in command reference is what agr prints: `agr help-markdown` equals
//! docs/reference/cli.md, and it names every command `--help` lists.

mod common;

use common::{root, run};

#[test]
fn the_checked_in_cli_reference_is_what_agr_prints() {
    let o = run(&["help-markdown"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let printed = String::from_utf8(o.stdout).unwrap();
    let path = root().join("docs/reference/cli.md");
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        printed == checked_in,
        "{} is stale: regenerate it with `cargo run --release -p generator --bin agr -- help-markdown > docs/reference/cli.md`",
        path.display()
    );
    // Every subcommand `agr --help` lists has its section, and every flag of one of them.
    let help = String::from_utf8(run(&["--help"], None).stdout).unwrap();
    let listed: Vec<&str> = help.lines().skip_while(|l| !l.starts_with("Commands:")).skip(1).take_while(|l| l.starts_with("  ")).filter_map(|l| l.split_whitespace().next()).filter(|c| *c != "help").collect();
    assert!(listed.len() >= 8, "{help}");
    for c in listed {
        assert!(printed.contains(&format!("## `agr {c}`")), "no section for `agr {c}`");
    }
    let render = String::from_utf8(run(&["render", "--help"], None).stdout).unwrap();
    let flags: Vec<&str> = render.lines().map(str::trim_start).filter(|l| l.starts_with('-')).filter_map(|l| l.split_whitespace().find(|w| w.starts_with("--"))).map(|w| w.trim_end_matches(',')).collect();
    assert!(flags.len() >= 5, "{render}");
    for flag in flags {
        if flag != "--help" {
            assert!(printed.contains(&format!("`{flag}")), "`agr render {flag}` is not in the reference");
        }
    }
}
