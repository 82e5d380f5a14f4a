//! The layout of the workspace's sources: no import circle between the files of a crate (a
//! file naming `crate::a::b`, `super::c` or `self::d` depends on the file that defines that
//! module), no source file or template over 600 lines, and at most 10 files at the top of
//! generator/src. A `lib.rs` or `mod.rs` that holds only module declarations, re-exports and
//! comments is a facade: edges through it lead to the files it re-exports from, not to it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, ext, out);
        } else if p.to_string_lossy().ends_with(ext) {
            out.push(p);
        }
    }
}

/// The module path of a source file under `src`: lib.rs is the root, a/mod.rs and a.rs are `a`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap();
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().to_string()).collect();
    let last = parts.pop().unwrap();
    match last.as_str() {
        "lib.rs" | "main.rs" | "mod.rs" => {}
        l => parts.push(l.trim_end_matches(".rs").to_string()),
    }
    parts
}

/// The code of a file: comments and the test modules left out (a test module may reach
/// anywhere in its own crate).
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut depth_at_test: Option<usize> = None;
    let mut depth = 0usize;
    let mut cfg_test = false;
    for line in text.lines() {
        let l = line.split("//").next().unwrap();
        let t = l.trim();
        if t == "#[cfg(test)]" {
            cfg_test = true;
            continue;
        }
        if cfg_test && t.starts_with("mod ") && t.ends_with('{') && depth_at_test.is_none() {
            depth_at_test = Some(depth);
        }
        cfg_test = false;
        let opens = l.matches('{').count();
        let closes = l.matches('}').count();
        if depth_at_test.is_none() {
            out.push_str(l);
            out.push('\n');
        }
        depth = (depth + opens).saturating_sub(closes);
        if let Some(d) = depth_at_test {
            if depth <= d && closes > 0 {
                depth_at_test = None;
            }
        }
    }
    out
}

/// Expand `a::{b, c::{d, e}}` into its paths.
fn expand(prefix: &str, rest: &str, out: &mut Vec<String>) {
    let rest = rest.trim();
    if let Some(inner) = rest.strip_prefix('{') {
        let inner = &inner[..inner.rfind('}').unwrap_or(inner.len())];
        let (mut depth, mut start) = (0, 0);
        let bytes: Vec<char> = inner.chars().collect();
        for (i, ch) in bytes.iter().enumerate() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    let item: String = bytes[start..i].iter().collect();
                    expand(prefix, &item, out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        let item: String = bytes[start..].iter().collect();
        if !item.trim().is_empty() {
            expand(prefix, &item, out);
        }
    } else if let Some(k) = rest.find("::{") {
        expand(&format!("{prefix}::{}", &rest[..k]), &rest[k + 2..], out);
    } else if !rest.is_empty() {
        let p = rest.split_whitespace().next().unwrap_or("");
        out.push(format!("{prefix}::{p}"));
    }
}

/// Every `crate::`, `super::` and `self::` path a piece of code names.
fn paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let s = code;
    for start in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(k) = s[from..].find(start) {
            let at = from + k;
            from = at + start.len();
            if at > 0 && (s.as_bytes()[at - 1].is_ascii_alphanumeric() || s.as_bytes()[at - 1] == b'_' || s.as_bytes()[at - 1] == b':') {
                continue;
            }
            // The path: identifiers, `::`, and one brace group.
            let rest = &s[at..];
            let mut end = 0;
            let mut depth = 0;
            for (i, ch) in rest.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth > 0 => depth -= 1,
                    c if depth > 0 || c.is_alphanumeric() || c == '_' || c == ':' || c == '*' => {}
                    _ if depth > 0 => {}
                    _ => break,
                }
                end = i + ch.len_utf8();
                if depth == 0 && ch == '}' {
                    break;
                }
            }
            let text = &rest[..end];
            let (head, tail) = text.split_at(start.len() - 2);
            let mut v = Vec::new();
            expand(head, tail.trim_start_matches("::"), &mut v);
            out.extend(v);
        }
    }
    out
}

/// The paths that start at a child module by its bare name (`calibrate::run()` in cli/mod.rs),
/// as `self::` paths; the ones that are no child are dropped when resolved.
fn child_paths(code: &str) -> Vec<String> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let starts = (c.is_ascii_lowercase() || c == b'_') && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b':'));
        if starts {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            let word = &code[i..j];
            if code[j..].starts_with("::") && !["crate", "super", "self", "std", "core"].contains(&word) {
                out.push(format!("self::{word}::x"));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The public items a module's code defines (functions, types, constants, macros).
fn defined_items(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let words: Vec<&str> = code.split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '!')).filter(|w| !w.is_empty()).collect();
    for w in words.windows(2) {
        if ["fn", "struct", "enum", "const", "static", "trait", "type", "macro_rules!"].contains(&w[0]) {
            out.insert(w[1].to_string());
        }
    }
    out
}

/// A facade holds only `mod`, `use` and comments.
fn facade(text: &str) -> bool {
    let c = code(text);
    let mut in_use = false;
    for l in c.lines() {
        let t = l.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        if in_use {
            in_use = !t.ends_with(';');
            continue;
        }
        let t2 = t.trim_start_matches("pub(crate) ").trim_start_matches("pub ");
        if t2.starts_with("mod ") && t2.ends_with(';') {
            continue;
        }
        if t2.starts_with("use ") {
            in_use = !t2.ends_with(';');
            continue;
        }
        return false;
    }
    true
}

struct Crate {
    /// Module path -> the file's code (comments and test modules left out), and whether the
    /// file is a facade.
    modules: BTreeMap<Vec<String>, (String, bool)>,
    /// Facade re-exports: facade module -> (item name or `*`, the module the item comes from).
    reexports: BTreeMap<Vec<String>, Vec<(String, Vec<String>)>>,
    /// The public items each module defines.
    items: BTreeMap<Vec<String>, BTreeSet<String>>,
}

impl Crate {
    fn load(src: &Path) -> Crate {
        let mut fs = Vec::new();
        files(src, ".rs", &mut fs);
        let mut modules = BTreeMap::new();
        for f in &fs {
            if f.file_name().unwrap() == "main.rs" && src.join("lib.rs").exists() {
                continue;
            }
            let text = std::fs::read_to_string(f).unwrap();
            modules.insert(module_of(src, f), (code(&text), facade(&text)));
        }
        let mut c = Crate { modules, reexports: BTreeMap::new(), items: BTreeMap::new() };
        for (m, (code, _)) in &c.modules {
            c.items.insert(m.clone(), defined_items(code));
        }
        let facades: Vec<_> = c.modules.iter().filter(|(_, (_, fa))| *fa).map(|(m, (code, _))| (m.clone(), code.clone())).collect();
        for (m, code) in facades {
            let mut v = Vec::new();
            for l in code.split(';') {
                let l = l.trim();
                let Some(u) = l.strip_prefix("pub use ").or_else(|| l.strip_prefix("pub(crate) use ")) else { continue };
                let mut ps = Vec::new();
                expand("self", u, &mut ps);
                for p in ps {
                    let item = p.rsplit("::").next().unwrap().to_string();
                    let module = p.rsplit_once("::").unwrap().0;
                    if let Some(target) = c.resolve(&m, &format!("{module}::x")) {
                        v.push((item, target));
                    }
                }
            }
            c.reexports.insert(m, v);
        }
        c
    }

    /// The module a path names from module `at` (the deepest known module on it).
    fn resolve(&self, at: &[String], path: &str) -> Option<Vec<String>> {
        self.resolve_item(at, path).map(|(m, _)| m)
    }

    /// The module a path names and the item after it on the path, if any.
    fn resolve_item(&self, at: &[String], path: &str) -> Option<(Vec<String>, Option<String>)> {
        let segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
        let (mut base, rest): (Vec<String>, &[&str]) = match segs.first() {
            Some(&"crate") => (Vec::new(), &segs[1..]),
            Some(&"self") => (at.to_vec(), &segs[1..]),
            Some(&"super") => {
                let mut b = at.to_vec();
                let mut k = 0;
                while segs.get(k) == Some(&"super") {
                    b.pop();
                    k += 1;
                }
                (b, &segs[k..])
            }
            _ => return None,
        };
        if segs.first() == Some(&"self") && segs.len() > 1 {
            let mut child = base.clone();
            child.push(segs[1].to_string());
            if !self.modules.contains_key(&child) {
                return None;
            }
        }
        let mut item = None;
        for s in rest {
            let mut next = base.clone();
            next.push(s.to_string());
            if self.modules.contains_key(&next) {
                base = next;
            } else {
                item = Some(s.to_string());
                break;
            }
        }
        Some((base, item))
    }

    /// The files a path into module `m` depends on: `m` itself, or through a facade the module
    /// its item is re-exported from (every module it re-exports from when the item is not
    /// named or not found).
    fn targets(&self, m: &[String], item: Option<&str>, seen: &mut BTreeSet<Vec<String>>) -> Vec<Vec<String>> {
        if !seen.insert(m.to_vec()) {
            return Vec::new();
        }
        match self.modules.get(m) {
            Some((_, true)) => {
                let re = self.reexports.get(m).cloned().unwrap_or_default();
                let named: Vec<_> = re.iter().filter(|(i, t)| item.is_some_and(|it| i == it || (i == "*" && self.items.get(t).is_some_and(|s| s.contains(it))))).collect();
                let pick: Vec<_> = if named.is_empty() { re.iter().collect() } else { named };
                pick.into_iter().flat_map(|(i, t)| self.targets(t, if i == "*" { item } else { Some(i.as_str()) }, seen)).collect()
            }
            Some((_, false)) => vec![m.to_vec()],
            None => Vec::new(),
        }
    }

    fn edges(&self) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
        let mut g: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
        for (m, (code, fa)) in &self.modules {
            if *fa {
                continue;
            }
            for p in paths(code).into_iter().chain(child_paths(code)) {
                let Some((t, item)) = self.resolve_item(m, &p) else { continue };
                for t in self.targets(&t, item.as_deref(), &mut BTreeSet::new()) {
                    if t != *m {
                        g.entry(m.clone()).or_default().insert(t);
                    }
                }
            }
        }
        g
    }
}

/// The strongly connected components with more than one file (Tarjan).
fn circles(g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<Vec<String>>> {
    struct S<'a> {
        g: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<Vec<String>, usize>,
        low: BTreeMap<Vec<String>, usize>,
        stack: Vec<Vec<String>>,
        on: BTreeSet<Vec<String>>,
        n: usize,
        out: Vec<Vec<Vec<String>>>,
    }
    fn visit(s: &mut S, v: &Vec<String>) {
        s.index.insert(v.clone(), s.n);
        s.low.insert(v.clone(), s.n);
        s.n += 1;
        s.stack.push(v.clone());
        s.on.insert(v.clone());
        let next: Vec<Vec<String>> = s.g.get(v).map(|e| e.iter().cloned().collect()).unwrap_or_default();
        for w in next {
            if !s.index.contains_key(&w) {
                visit(s, &w);
                let l = s.low[v].min(s.low[&w]);
                s.low.insert(v.clone(), l);
            } else if s.on.contains(&w) {
                let l = s.low[v].min(s.index[&w]);
                s.low.insert(v.clone(), l);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on.remove(&w);
                let done = w == *v;
                comp.push(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                s.out.push(comp);
            }
        }
    }
    let mut s = S { g, index: BTreeMap::new(), low: BTreeMap::new(), stack: Vec::new(), on: BTreeSet::new(), n: 0, out: Vec::new() };
    let nodes: Vec<Vec<String>> = g.keys().cloned().collect();
    for v in nodes {
        if !s.index.contains_key(&v) {
            visit(&mut s, &v);
        }
    }
    s.out
}

const CRATES: &[&str] = &["golden", "generator", "testbench", "python"];

#[test]
fn no_crate_has_an_import_circle_between_its_files() {
    let mut found = Vec::new();
    for c in CRATES {
        let cr = Crate::load(&root().join(c).join("src"));
        for comp in circles(&cr.edges()) {
            let names: Vec<String> = comp.iter().map(|m| if m.is_empty() { "lib".to_string() } else { m.join("::") }).collect();
            found.push(format!("{c}: {}", names.join(" <-> ")));
        }
    }
    assert!(found.is_empty(), "import circles:\n{}", found.join("\n"));
}

#[test]
fn the_circle_check_sees_a_circle_and_reads_paths() {
    let mut v = Vec::new();
    expand("crate", "a::{b, c::{d, e}}", &mut v);
    assert_eq!(v, ["crate::a::b", "crate::a::c::d", "crate::a::c::e"]);
    let p = paths("use super::x::Y;\nfn f() { crate::z::w(); }\n");
    assert_eq!(p, ["crate::z::w", "super::x::Y"]);
    let mut g: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    let m = |s: &str| vec![s.to_string()];
    g.entry(m("a")).or_default().insert(m("b"));
    g.entry(m("b")).or_default().insert(m("c"));
    g.entry(m("c")).or_default().insert(m("a"));
    g.entry(m("c")).or_default().insert(m("d"));
    let c = circles(&g);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].len(), 3);
    assert!(facade("//! doc\npub mod a;\npub use a::*;\n") && !facade("pub mod a;\nfn f() {}\n"));
    let t = code("fn f() {}\n#[cfg(test)]\nmod tests {\n    use crate::x::y;\n}\nfn g() {}\n");
    assert!(!t.contains("crate::x") && t.contains("fn g"));
}

#[test]
fn no_source_file_or_template_is_over_600_lines() {
    let mut long = Vec::new();
    for c in CRATES {
        let mut fs = Vec::new();
        files(&root().join(c).join("src"), ".rs", &mut fs);
        if c == &"generator" {
            files(&root().join(c).join("templates"), ".tera", &mut fs);
        }
        for f in fs {
            let n = std::fs::read_to_string(&f).unwrap().lines().count();
            if n > 600 {
                long.push(format!("{}: {n} lines", f.strip_prefix(root()).unwrap().display()));
            }
        }
    }
    assert!(long.is_empty(), "{long:#?}");
}

#[test]
fn generator_src_has_at_most_ten_files_at_its_top() {
    let n = std::fs::read_dir(root().join("generator/src")).unwrap().filter(|e| e.as_ref().unwrap().path().is_file()).count();
    assert!(n <= 10, "generator/src has {n} files at its top");
}
