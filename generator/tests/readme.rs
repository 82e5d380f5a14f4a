//! Every command of README.md and of every page of the manual (docs/*.md) runs as written: each
//! line of their shell blocks that calls `agr` (or `cargo run ... --bin agr --`) runs in a copy
//! of the workspace's layout and must exit 0;
//! a few long ones run with smaller counts (each substitution listed below, with the reason),
//! and the longest ones are parsed by agr's own command line only (listed below, with their
//! time). Inline commands of the prose (`agr ...` in backticks with a flag and without
//! placeholders) must parse, but for arguments they leave out.

mod common;

use std::path::Path;
use std::time::Instant;

use common::{root, scratch};

/// Substitutions that keep a command's path but shrink its work: (command prefix, from, to).
const SMALLER: &[(&str, &str, &str)] = &[
    // Yosys on the paper presets' two ROM cores is a minute of this command; the Yosys path of
    // `agr verify cordic` runs in tests/rtl.rs (axis_wrappers_keep_order_and_rate_under_backpressure).
    ("agr verify cordic --preset paper --count 100000", "--count 100000", "--count 2000 --no-synth"),
    // Every input is 8.4 M vectors (over a minute); 1/16 of the same sweep.
    ("agr verify cordic2d-cascade --preset paper --exhaustive", "--exhaustive", "--exhaustive --shard 1/16"),
    // Icarus simulates this core at about 450 vectors/s: 2000 instead of 20000.
    ("agr verify cordic --preset paper --arch pipelined --interface axis", "--count 20000", "--count 2000"),
    // A 1/4 shard is 18.9 M vectors (minutes); 1/256 is the same sweep's 295 k.
    ("agr verify cordic --width 6 --exhaustive", "--shard 1/4", "--shard 1/256"),
    // Yosys takes over two minutes on each of these two presets; the Yosys path of `agr
    // verify` runs in tests/rtl.rs (vinterp_small_accurate_core_with_yosys,
    // texture_smallest_widths_with_reductions_and_yosys).
    ("agr verify vinterp --preset accurate", "--spans 300", "--spans 20 --no-synth"),
    ("agr verify texture --preset lerp8", "--beats 20000", "--beats 500 --no-synth"),
    ("agr report texture --random-fractions", "1000000", "20000"),
    ("agr report power --package", "--vectors 200", "--vectors 4"),
];

/// Commands only parsed: each takes many minutes (their time is on their page).
const PARSE_ONLY: &[&str] = &[
    "agr verify --all --icarus-max 2000",     // the whole matrix, about half an hour
    "agr report accuracy --plot build/accuracy.png", // N = 6..14 with Yosys, 25 minutes
    "agr report synth",                       // Yosys and nextpnr on every package
    "agr generate all --synth",               // Yosys on every package
    "agr report power",                       // every paper preset through the power flow
    "agr report rom --preset paper",          // Yosys on six ROMs
    "agr report compare",                     // four cores placed on ECP5 and through the power flow
];

/// The commands of the README's shell blocks, comments cut, `cargo run ... --` as `agr`;
/// `echo '...' | agr ...` with its input.
fn block_commands(readme: &str) -> Vec<(usize, String, Option<String>)> {
    block_commands_by_block(readme).into_iter().map(|(_, l, c, i)| (l, c, i)).collect()
}

/// [`block_commands`] with the index of the shell block each is in.
fn block_commands_by_block(readme: &str) -> Vec<(usize, usize, String, Option<String>)> {
    let mut out = Vec::new();
    let mut in_block = false;
    let mut block = 0;
    for (k, line) in readme.lines().enumerate() {
        let t = line.trim();
        if t.starts_with("```") {
            in_block = !in_block && t.len() > 3 && matches!(&t[3..], "sh" | "bash" | "console");
            block += 1;
            continue;
        }
        if !in_block {
            continue;
        }
        let cmd = t.split(" #").next().unwrap().trim();
        let cmd = match cmd.split_once(" --bin agr -- ") {
            Some((cargo, rest)) if cargo.starts_with("cargo run") => format!("agr {rest}"),
            _ => cmd.to_string(),
        };
        if cmd.starts_with("agr ") {
            out.push((block, k + 1, cmd, None));
        } else if let Some((echo, agr)) = cmd.strip_prefix("echo '").and_then(|c| c.split_once("' | ")) {
            if agr.starts_with("agr ") {
                out.push((block, k + 1, agr.to_string(), Some(format!("{echo}\n"))));
            }
        }
    }
    out
}

/// Inline commands of the prose: backticked `agr ...` with a flag and no placeholder
/// (an upper-case word such as SCENE, DIR or P, `[`, `...`).
fn inline_commands(readme: &str) -> Vec<String> {
    let mut prose = String::new();
    let mut in_block = false;
    for line in readme.lines() {
        if line.trim().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if !in_block {
            prose.push_str(line);
            prose.push('\n');
        }
    }
    let mut out = Vec::new();
    for (k, span) in prose.split('`').enumerate() {
        let span = span.split_whitespace().collect::<Vec<_>>().join(" ");
        if k % 2 == 1 && span.starts_with("agr ") && span.contains(" --") {
            let placeholder = span.split(' ').any(|w| {
                let w = w.trim_end_matches(".toml");
                w.len() >= 1 && w.chars().all(|c| c.is_ascii_uppercase()) || w.contains('[') || w.contains("...")
            });
            if !placeholder {
                out.push(span);
            }
        }
    }
    out
}

/// An inline command parses, but for what it leaves out: the prose also names a command with
/// some of its flags (`agr render --adaptive`); what it gives must be right, what it leaves out
/// may be required.
fn inline_parses(cmd: &str) -> Result<(), String> {
    match generator::cli::Cli::parse_args(words(cmd)) {
        Ok(_) => Ok(()),
        Err(e) => {
            let fragment = match e.kind() {
                clap::error::ErrorKind::MissingRequiredArgument => true,
                clap::error::ErrorKind::InvalidValue => cmd.split(' ').next_back().is_some_and(|w| w.starts_with("--")) && e.to_string().contains("a value is required"),
                _ => false,
            };
            if fragment { Ok(()) } else { Err(e.to_string().lines().next().unwrap_or("").to_string()) }
        }
    }
}

fn words(cmd: &str) -> Vec<String> {
    cmd.split_whitespace().map(str::to_string).collect()
}

/// The workspace's layout in `dir`: the inputs linked (the example data among them, and
/// nothing beside the repository), hdl_out copied (a README command regenerates it).
fn layout(dir: &Path) -> std::path::PathBuf {
    let main = dir.join("main");
    std::fs::create_dir_all(&main).unwrap();
    for d in ["scenes", "data", "generator", "golden", "testbench", "scripts"] {
        std::os::unix::fs::symlink(root().join(d), main.join(d)).unwrap();
    }
    let copy = std::process::Command::new("cp").args(["-r"]).arg(root().join("hdl_out")).arg(main.join("hdl_out")).status().unwrap();
    assert!(copy.success());
    main
}

/// README.md and the manual's pages (not the generated reference or the results): name, text.
fn pages() -> Vec<(String, String)> {
    let mut v = vec![("README.md".to_string(), std::fs::read_to_string(root().join("README.md")).unwrap())];
    let mut docs: Vec<_> = std::fs::read_dir(root().join("docs")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "md")).collect();
    docs.sort();
    for d in docs {
        v.push((format!("docs/{}", d.file_name().unwrap().to_string_lossy()), std::fs::read_to_string(&d).unwrap()));
    }
    v
}

/// Run one shell block's commands in order in `main` (parse-only ones skipped, the listed
/// substitutions applied); the failures.
fn run_block(page: &str, block: &[(usize, String, Option<String>)], main: &Path) -> Vec<String> {
    let mut failures = Vec::new();
    for (line, cmd, stdin) in block {
        if PARSE_ONLY.contains(&cmd.as_str()) || generator::cli::Cli::parse_args(words(cmd)).is_err() {
            continue;
        }
        let mut run = cmd.clone();
        for (prefix, from, to) in SMALLER {
            if run.starts_with(prefix) {
                run = run.replacen(from, to, 1);
            }
        }
        let t = Instant::now();
        let o = {
            use std::io::Write;
            use std::process::Stdio;
            let mut child = common::agr().args(&words(&run)[1..]).current_dir(main).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
            let mut input = child.stdin.take().unwrap();
            input.write_all(stdin.as_deref().unwrap_or("").as_bytes()).unwrap();
            drop(input);
            child.wait_with_output().unwrap()
        };
        eprintln!("{page}:{line}: `{run}`: {:?} in {:.1} s", o.status.code(), t.elapsed().as_secs_f64());
        if stdin.is_some() && o.stdout.is_empty() {
            failures.push(format!("{page}:{line}: `{run}` answered nothing"));
        }
        if !o.status.success() {
            let err = String::from_utf8_lossy(&o.stderr);
            failures.push(format!("{page}:{line}: `{run}` failed ({:?}): {}", o.status, err.lines().rev().take(5).collect::<Vec<_>>().join(" | ")));
        }
    }
    failures
}

#[test]
fn every_readme_command_runs_as_written() {
    let pages = pages();
    assert!(pages.len() >= 9, "README.md and the manual's pages: {}", pages.len());
    let cmds: Vec<(String, usize, String, Option<String>)> = pages.iter().flat_map(|(p, text)| block_commands(text).into_iter().map(move |(l, c, i)| (p.clone(), l, c, i))).collect();
    assert!(cmds.len() >= 30, "the shell blocks: {} agr commands", cmds.len());
    // Every listed substitution and parse-only command is still on a page.
    for (prefix, from, _) in SMALLER {
        assert!(cmds.iter().any(|(_, _, c, _)| c.starts_with(prefix) && c.contains(from)), "SMALLER lists `{prefix}` ... `{from}`, which no page has any more");
    }
    for p in PARSE_ONLY {
        assert!(cmds.iter().any(|(_, _, c, _)| c == p), "PARSE_ONLY lists `{p}`, which no page has any more");
    }
    let dir = scratch("readme");
    let main = layout(&dir);
    let mut failures = Vec::new();
    for (page, line, cmd, _) in &cmds {
        if let Err(e) = generator::cli::Cli::parse_args(words(cmd)) {
            failures.push(format!("{page}:{line}: `{cmd}` does not parse: {e}"));
        }
    }
    // A block's commands run in order (one may use what the one before wrote). The blocks
    // that regenerate hdl_out run first, alone; the others then run on two threads (`agr
    // verify` runs that share the build folder wait for each other through its lock).
    let mut blocks: Vec<(String, Vec<(usize, String, Option<String>)>)> = Vec::new();
    for (page, text) in &pages {
        let mut last = usize::MAX;
        for (b, line, cmd, stdin) in block_commands_by_block(text) {
            if b != last {
                blocks.push((page.clone(), Vec::new()));
                last = b;
            }
            blocks.last_mut().unwrap().1.push((line, cmd, stdin));
        }
    }
    let writes_hdl_out = |b: &(String, Vec<(usize, String, Option<String>)>)| b.1.iter().any(|(_, c, _)| c.contains("--out hdl_out"));
    let (first, rest): (Vec<_>, Vec<_>) = blocks.into_iter().partition(writes_hdl_out);
    for (page, b) in &first {
        failures.extend(run_block(page, b, &main));
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let found = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..2 {
            sc.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some((page, b)) = rest.get(k) else { break };
                let f = run_block(page, b, &main);
                found.lock().unwrap().extend(f);
            });
        }
    });
    failures.extend(found.into_inner().unwrap());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every `agr ...` command the prose of README.md and the manual quotes parses.
#[test]
fn every_command_in_the_prose_parses() {
    let mut failures = Vec::new();
    for (page, text) in &pages() {
        for cmd in inline_commands(text) {
            if let Err(e) = inline_parses(&cmd) {
                failures.push(format!("{page} prose: `{cmd}` does not parse: {e}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// README.md and the manual speak of the product only: no issue numbers, no words of the
/// work's history, no commit hashes as narrative; the README
/// stays a front door of at most 250 lines, and every page of docs/ is linked from the
/// manual's index.
#[test]
fn the_readme_and_the_manual_speak_of_the_product() {
    let pages = pages();
    let hash = |w: &str| w.len() >= 7 && w.len() <= 12 && w.chars().all(|c| c.is_ascii_hexdigit()) && w.chars().any(|c| c.is_ascii_digit()) && w.chars().any(|c| c.is_ascii_lowercase());
    let mut found = Vec::new();
    for (page, text) in &pages {
        for (k, line) in text.lines().enumerate() {
            let l = line.to_lowercase();
            let issue = l.split("issue ").skip(1).any(|rest| rest.starts_with(|c: char| c.is_ascii_digit()));
            let words: Vec<&str> = l.split(|c: char| !c.is_ascii_alphanumeric()).collect();
            let history = ["session", "sessions"].iter().any(|w| words.contains(w)) || l.contains("this stop") || l.contains("this machine") || l.contains("hand experiment");
            let commit = l.contains("commit ") && line.split(|c: char| !c.is_ascii_alphanumeric()).any(hash);
            if issue || history || commit {
                found.push(format!("{page}:{}: {line}", k + 1));
            }
        }
    }
    assert!(found.is_empty(), "history in the product's text:\n{}", found.join("\n"));
    let readme = &pages[0].1;
    assert!(readme.lines().count() <= 250, "README.md has {} lines", readme.lines().count());
    let index = std::fs::read_to_string(root().join("docs/README.md")).unwrap();
    for (page, _) in &pages[1..] {
        let name = page.trim_start_matches("docs/");
        assert!(name == "README.md" || index.contains(&format!("]({name})")), "docs/README.md does not link {name}");
    }
}

/// The extraction itself, on a small README.
#[test]
fn readme_commands_are_extracted_from_shell_blocks_and_prose() {
    let text = "Intro `agr render SCENE --out DIR` and `agr cordic info --preset paper`.\n\n```sh\nagr cordic info   # a comment\ncargo run --release -p generator --bin agr -- generate all --out hdl_out\nscripts/test\necho '{\"a\": 1}' | agr eval cordic\n```\n\n```text\nagr not a command\n```\n";
    assert_eq!(block_commands(text), vec![(4, "agr cordic info".to_string(), None), (5, "agr generate all --out hdl_out".to_string(), None), (7, "agr eval cordic".to_string(), Some("{\"a\": 1}\n".to_string()))]);
    assert_eq!(inline_commands(text), vec!["agr cordic info --preset paper".to_string()]);
    for ok in ["agr render --adaptive", "agr render --trace", "agr cordic info --preset paper"] {
        assert_eq!(inline_parses(ok), Ok(()), "{ok}");
    }
    for bad in ["agr render --adaptiv", "agr report accuracy --sweep nonsense", "agr cordic info --preset nope", "agr verify --all --icarus-max many"] {
        assert!(inline_parses(bad).is_err(), "{bad}");
    }
}

/// Where a page of the manual copies a measured result (between `<!-- begin results/NAME.md
/// -->` and `<!-- end results/NAME.md -->`), the copy is that file's text, so every figure
/// there says what measured it; and every results file the index lists exists.
#[test]
fn the_manuals_copies_of_the_results_are_the_results() {
    let mut copies = 0;
    for (page, text) in pages() {
        let mut rest = text.as_str();
        while let Some(at) = rest.find("<!-- begin results/") {
            let name = rest[at + 19..].split(" -->").next().unwrap().to_string();
            let start = at + 19 + name.len() + 5;
            let end_marker = format!("<!-- end results/{name} -->");
            let end = rest.find(&end_marker).unwrap_or_else(|| panic!("{page}: results/{name} is not closed"));
            let copy = rest[start..end].trim_matches('\n');
            let file = std::fs::read_to_string(root().join("docs/results").join(&name)).unwrap_or_else(|_| panic!("{page} copies docs/results/{name}, which is missing"));
            let body = file.split_once('\n').map(|x| x.1).unwrap_or("").trim_matches('\n');
            assert!(copy == body, "{page}: the copy of results/{name} differs from the file: run scripts/results");
            copies += 1;
            rest = &rest[end + end_marker.len()..];
        }
    }
    assert!(copies >= 3, "the manual copies {copies} results");
    let index = std::fs::read_to_string(root().join("docs/results/README.md")).unwrap();
    for link in index.split("](").skip(1).filter_map(|l| l.split(')').next()) {
        assert!(root().join("docs/results").join(link).is_file(), "docs/results/README.md lists {link}, which is missing");
    }
}
