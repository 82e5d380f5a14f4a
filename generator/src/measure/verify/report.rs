//! Regression output of `agr verify` for CI matrices and cluster array jobs: the report file a
//! run writes ([`VerifyReport`]: its packages, the packages that could not be run, which shard
//! of how large a matrix it was), the split of a matrix into shards ([`select_shard`]), the
//! merge of shard reports into one ([`merge`]), and JUnit XML ([`junit_xml`]), which GitHub,
//! GitLab and Jenkins read.

use std::collections::{BTreeMap, HashMap};

use anyhow::{Context, Result};
use quick_xml::escape::escape;
use serde::{Deserialize, Serialize};

use crate::rtl::emit::GENERATOR;
use testbench::sim::{RunResult, Simulator, SynthReport};

/// Shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

/// A package that could not be verified (generation, a build or a run failed), and why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PackageError {
    pub name: String,
    pub error: String,
}

/// What `agr verify` writes (`verify-all.json`, `verify-report.json`, `--report FILE`) and
/// `agr verify merge` reads.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct VerifyReport {
    /// agr's name and version.
    pub generator: String,
    /// Every package of the matrix this run is part of (all shards), by name, in matrix order.
    pub matrix: Vec<String>,
    /// The shard this run is, or none (the whole matrix).
    pub shard: Option<Shard>,
    /// The packages of this run, in the order they were scheduled.
    pub packages: Vec<PackageReport>,
    pub errors: Vec<PackageError>,
}

/// What a run of several packages found.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Packages run (including those that could not be built or run).
    pub packages: usize,
    /// Vectors checked over all simulators.
    pub vectors: u64,
    pub mismatches: u64,
    /// Packages that failed or could not be run.
    pub failed: usize,
    /// The slowest packages (at most five): name and wall seconds, slowest first.
    pub slowest: Vec<(String, f64)>,
}

impl VerifyReport {
    pub fn new(matrix: Vec<String>, shard: Option<Shard>, packages: Vec<PackageReport>, errors: Vec<PackageError>) -> VerifyReport {
        VerifyReport { generator: GENERATOR.to_string(), matrix, shard, packages, errors }
    }

    /// Read a report, naming the file in every error.
    pub fn read(path: &std::path::Path) -> Result<VerifyReport> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let mut de = serde_json::Deserializer::from_str(&text);
        serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let inner = e.inner();
            let what = inner.to_string();
            let what = what.strip_suffix(&format!(" at line {} column {}", inner.line(), inner.column())).unwrap_or(&what);
            anyhow::anyhow!("{}:{}:{}: not an agr verify report (at `{}`): {what}", path.display(), inner.line(), inner.column(), e.path())
        })
    }

    pub fn summary(&self) -> Summary {
        let runs = || self.packages.iter().flat_map(|r| r.runs.iter());
        let mut slowest: Vec<(String, f64)> = self.packages.iter().map(|r| (r.name.clone(), r.seconds)).collect();
        slowest.sort_by(|a, b| b.1.total_cmp(&a.1));
        slowest.truncate(5);
        Summary {
            packages: self.packages.len() + self.errors.len(),
            vectors: runs().map(|r| r.vectors).sum(),
            mismatches: runs().map(|r| r.mismatches).sum(),
            failed: self.packages.iter().filter(|p| !p.passed()).count() + self.errors.len(),
            slowest,
        }
    }

    /// The packages' wall seconds (name -> seconds).
    pub fn times(&self) -> HashMap<String, f64> {
        self.packages.iter().map(|p| (p.name.clone(), p.seconds)).collect()
    }
}

/// Which of `names` (a matrix, in its order) shard `shard` runs. Without `times` the matrix is
/// dealt round-robin (package i to shard i mod M + 1), which spreads every kind of package
/// over the shards. With `times` (package -> seconds, from an earlier report) the packages go,
/// longest first, each to the shard with the least time so far (a package the times do not
/// know counts as their mean; ties go to the lower shard), so that the shards take about the
/// same wall time. Either way every shard computes the same split from the same inputs, and
/// the shards together run every package exactly once.
pub fn select_shard(names: &[String], shard: Shard, times: Option<&HashMap<String, f64>>) -> Vec<usize> {
    let m = shard.count as usize;
    let k = shard.index as usize - 1;
    let Some(times) = times else {
        return (0..names.len()).filter(|i| i % m == k).collect();
    };
    let known: Vec<f64> = names.iter().filter_map(|n| times.get(n).copied()).collect();
    let mean = if known.is_empty() { 1.0 } else { known.iter().sum::<f64>() / known.len() as f64 };
    let cost = |i: usize| times.get(&names[i]).copied().unwrap_or(mean);
    let mut order: Vec<usize> = (0..names.len()).collect();
    order.sort_by(|&a, &b| cost(b).total_cmp(&cost(a)).then(a.cmp(&b)));
    let mut load = vec![0.0f64; m];
    let mut mine = Vec::new();
    for i in order {
        let s = (0..m).min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b))).unwrap();
        load[s] += cost(i);
        if s == k {
            mine.push(i);
        }
    }
    mine.sort_unstable();
    mine
}

/// One report from the reports of every shard of one matrix: each shard 1..=M exactly once,
/// all of the same matrix, every package of the matrix exactly once. Anything else is an error
/// that names the file (a merge that is not the whole matrix would be a wrong summary).
pub fn merge(reports: &[(std::path::PathBuf, VerifyReport)]) -> Result<VerifyReport> {
    let (first_path, first) = reports.first().context("no reports to merge")?;
    let count = match first.shard {
        Some(s) => s.count,
        None => {
            anyhow::ensure!(reports.len() == 1, "{} is the report of a whole run (no shard): merge takes the shards of one run", first_path.display());
            1
        }
    };
    let mut seen: BTreeMap<u64, &std::path::Path> = BTreeMap::new();
    for (path, r) in reports {
        anyhow::ensure!(
            r.matrix == first.matrix,
            "{} is from another matrix than {} ({} packages against {}; were they made by the same agr version?)",
            path.display(),
            first_path.display(),
            r.matrix.len(),
            first.matrix.len()
        );
        let s = r.shard.unwrap_or(Shard { index: 1, count: 1 });
        anyhow::ensure!(s.count == count, "{} is shard {}/{}, {} is one of {count} shards", path.display(), s.index, s.count, first_path.display());
        if let Some(other) = seen.insert(s.index, path) {
            anyhow::bail!("shard {}/{count} is given twice: {} and {}", s.index, other.display(), path.display());
        }
    }
    let missing: Vec<String> = (1..=count).filter(|k| !seen.contains_key(k)).map(|k| format!("{k}/{count}")).collect();
    anyhow::ensure!(
        missing.is_empty(),
        "shard{} {} {} missing: the merge of the others would not be the whole matrix",
        if missing.len() == 1 { "" } else { "s" },
        missing.join(", "),
        if missing.len() == 1 { "is" } else { "are" }
    );
    let mut packages = Vec::new();
    let mut errors = Vec::new();
    let mut from: HashMap<String, &std::path::Path> = HashMap::new();
    for (path, r) in reports {
        let names = r.packages.iter().map(|p| &p.name).chain(r.errors.iter().map(|e| &e.name));
        for n in names {
            anyhow::ensure!(first.matrix.contains(n), "{}: package {n} is not in the matrix", path.display());
            if let Some(other) = from.insert(n.clone(), path) {
                anyhow::bail!("package {n} is in two reports: {} and {}", other.display(), path.display());
            }
        }
        packages.extend(r.packages.iter().cloned());
        errors.extend(r.errors.iter().cloned());
    }
    let absent: Vec<&String> = first.matrix.iter().filter(|n| !from.contains_key(*n)).collect();
    anyhow::ensure!(
        absent.is_empty(),
        "{} package{} of the matrix {} in no report (a shard that stopped early?): {}",
        absent.len(),
        if absent.len() == 1 { "" } else { "s" },
        if absent.len() == 1 { "is" } else { "are" },
        absent.iter().take(5).map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
    );
    Ok(VerifyReport::new(first.matrix.clone(), None, packages, errors))
}

/// JUnit XML of a report: one `<testsuite>` named `agr verify` (with the shard when it is
/// one), one `<testcase>` per package and simulator (classname `agr.<package>`, name the
/// simulator, time its run's seconds), a `lint` case per linted package and a `yosys` case per
/// synthesized one; a failed run, lint warnings or a short run is a `<failure>` with the
/// simulator's messages, a package that could not be run one `<error>` case.
pub fn junit_xml(r: &VerifyReport) -> String {
    struct Case {
        class: String,
        name: String,
        time: f64,
        failure: Option<(String, String)>,
        error: Option<String>,
    }
    let mut cases = Vec::new();
    for p in &r.packages {
        let class = format!("agr.{}", p.name);
        if p.lint != "skipped" {
            let failure = (!p.lint_warnings.is_empty()).then(|| (format!("{} lint warnings", p.lint_warnings.len()), p.lint_warnings.join("\n")));
            cases.push(Case { class: class.clone(), name: "lint".into(), time: 0.0, failure, error: None });
        }
        if p.synth.is_some() {
            cases.push(Case { class: class.clone(), name: "yosys".into(), time: 0.0, failure: None, error: None });
        }
        for run in &p.runs {
            let want = p.expected(run.sim);
            let failure = if !run.passed {
                Some((format!("{} mismatches of {} vectors", run.mismatches, run.vectors), run.messages.join("\n")))
            } else if run.vectors != want {
                Some((format!("{} vectors checked, {want} expected", run.vectors), run.messages.join("\n")))
            } else {
                None
            };
            cases.push(Case { class: class.clone(), name: run.sim.name().to_string(), time: run.seconds, failure, error: None });
        }
        if p.runs.is_empty() {
            cases.push(Case { class, name: "simulation".into(), time: 0.0, failure: Some(("no simulator ran".into(), String::new())), error: None });
        }
    }
    for e in &r.errors {
        cases.push(Case { class: format!("agr.{}", e.name), name: "verify".into(), time: 0.0, failure: None, error: Some(e.error.clone()) });
    }
    let failures = cases.iter().filter(|c| c.failure.is_some()).count();
    let errors = cases.iter().filter(|c| c.error.is_some()).count();
    let time: f64 = r.packages.iter().map(|p| p.seconds).sum();
    let suite = match r.shard {
        Some(s) => format!("agr verify (shard {}/{})", s.index, s.count),
        None => "agr verify".to_string(),
    };
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x += &format!("<testsuites name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{time:.3}\">\n", escape(&r.generator), cases.len());
    x += &format!("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"0\" time=\"{time:.3}\">\n", escape(&suite), cases.len());
    for c in &cases {
        let open = format!("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\"", escape(&c.class), escape(&c.name), c.time);
        match (&c.failure, &c.error) {
            (Some((msg, text)), _) => x += &format!("{open}>\n      <failure message=\"{}\" type=\"mismatch\">{}</failure>\n    </testcase>\n", escape(msg), escape(text)),
            (None, Some(e)) => {
                let first = e.lines().next().unwrap_or_default();
                x += &format!("{open}>\n      <error message=\"{}\" type=\"error\">{}</error>\n    </testcase>\n", escape(first), escape(e))
            }
            (None, None) => x += &format!("{open}/>\n"),
        }
    }
    x += "  </testsuite>\n</testsuites>\n";
    x
}

/// The outcome for one package.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PackageReport {
    pub name: String,
    pub vectors: u64,
    /// `clean`, `warnings` or `skipped` (`--no-lint`).
    pub lint: String,
    pub lint_warnings: Vec<String>,
    pub synth: Option<SynthReport>,
    pub runs: Vec<RunResult>,
    /// Simulator build seconds (0 when reused), per run.
    pub build_seconds: Vec<f64>,
    /// Vectors Icarus runs (all, or the capped subset).
    pub icarus_vectors: u64,
    /// Wall time of the package's whole verification (generation, vectors, lint, synthesis,
    /// builds, runs), seconds.
    pub seconds: f64,
}

impl PackageReport {
    /// Vectors a simulator should have checked.
    pub fn expected(&self, sim: Simulator) -> u64 {
        match sim {
            Simulator::Icarus => self.icarus_vectors,
            Simulator::Verilator => self.vectors,
        }
    }

    pub fn passed(&self) -> bool {
        self.lint_warnings.is_empty() && !self.runs.is_empty() && self.runs.iter().all(|r| r.passed && r.vectors == self.expected(r.sim))
    }
}

/// What `agr verify` prints for a package: a line with lint and synthesis, one per simulator
/// run, and the first lint warnings and simulator messages.
pub fn report_lines(r: &PackageReport) -> Vec<String> {
    let mut out = Vec::new();
    let lint = match r.lint.as_str() {
        "warnings" => format!("lint: {} warnings", r.lint_warnings.len()),
        other => format!("lint {other}"),
    };
    let synth = match &r.synth {
        Some(s) => format!("yosys: {}", s.summary()),
        None => "yosys skipped".into(),
    };
    out.push(format!("{}: {} vectors; {lint}; {synth}; {:.1} s", r.name, r.vectors, r.seconds));
    for w in r.lint_warnings.iter().take(10) {
        out.push(format!("    {w}"));
    }
    for (run, b) in r.runs.iter().zip(&r.build_seconds) {
        let build = if *b > 0.0 { format!("built in {b:.1} s") } else { "build reused".into() };
        out.push(format!(
            "  {:9} {} {} vectors checked, {} mismatches, {:.0} vectors/s ({build})",
            run.sim.name(),
            if run.passed { "PASS" } else { "FAIL" },
            run.vectors,
            run.mismatches,
            run.vectors_per_second()
        ));
        for m in run.messages.iter().take(10) {
            out.push(format!("    {m}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("p{i}")).collect()
    }

    /// Every split covers the matrix exactly once, with or without times, and the balanced one
    /// is within the longest package of the best possible.
    #[test]
    fn shards_cover_the_matrix_once_and_times_balance_them() {
        let ns = names(23);
        let times: HashMap<String, f64> = ns.iter().enumerate().filter(|(i, _)| i % 7 != 3).map(|(i, n)| (n.clone(), ((i * 37) % 11) as f64 + 0.5)).collect();
        for m in [1u64, 2, 3, 5, 23, 30] {
            for t in [None, Some(&times)] {
                let mut all: Vec<usize> = (1..=m).flat_map(|k| select_shard(&ns, Shard { index: k, count: m }, t)).collect();
                all.sort_unstable();
                assert_eq!(all, (0..23).collect::<Vec<_>>(), "M = {m}, times {}", t.is_some());
            }
        }
        // Round-robin without times.
        assert_eq!(select_shard(&ns, Shard { index: 2, count: 5 }, None), vec![1, 6, 11, 16, 21]);
        // Balanced: each shard's sum is at most the mean share plus the longest package.
        let known: Vec<f64> = times.values().copied().collect();
        let mean = known.iter().sum::<f64>() / known.len() as f64;
        let cost = |i: usize| times.get(&ns[i]).copied().unwrap_or(mean);
        let total: f64 = (0..23).map(cost).sum();
        let longest = (0..23).map(cost).fold(0.0, f64::max);
        for k in 1..=4 {
            let load: f64 = select_shard(&ns, Shard { index: k, count: 4 }, Some(&times)).into_iter().map(cost).sum();
            assert!(load <= total / 4.0 + longest, "shard {k}: {load} of {total}");
        }
    }

    fn report(matrix: &[String], shard: Option<Shard>, packages: &[&str], errors: &[&str]) -> VerifyReport {
        let pkg = |n: &str| PackageReport {
            name: n.into(),
            vectors: 10,
            lint: "clean".into(),
            lint_warnings: vec![],
            synth: None,
            runs: vec![testbench::sim::RunResult { sim: testbench::sim::Simulator::Verilator, passed: true, vectors: 10, mismatches: 0, seconds: 0.5, exit_code: Some(0), messages: vec![] }],
            build_seconds: vec![1.0],
            icarus_vectors: 0,
            seconds: 2.0,
        };
        let errs = errors.iter().map(|n| PackageError { name: n.to_string(), error: "building for verilator: <boom> & \"more\"".into() }).collect();
        VerifyReport::new(matrix.to_vec(), shard, packages.iter().map(|n| pkg(n)).collect(), errs)
    }

    #[test]
    fn merge_takes_every_shard_once_and_refuses_gaps_doubles_and_strangers() {
        let m = names(4);
        let s = |k| Some(Shard { index: k, count: 2 });
        let a = ("a.json".into(), report(&m, s(1), &["p0", "p2"], &[]));
        let b = ("b.json".into(), report(&m, s(2), &["p1"], &["p3"]));
        let merged = merge(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(merged.shard, None);
        let sum = merged.summary();
        assert_eq!((sum.packages, sum.vectors, sum.failed), (4, 30, 1));
        let err = |r: &[(std::path::PathBuf, VerifyReport)]| format!("{:#}", merge(r).unwrap_err());
        assert!(err(std::slice::from_ref(&a)).contains("shard 2/2 is missing"), "{}", err(std::slice::from_ref(&a)));
        assert!(err(&[a.clone(), a.clone()]).contains("shard 1/2 is given twice: a.json and a.json"));
        let other = ("c.json".into(), report(&names(5), s(2), &["p1", "p3"], &[]));
        assert!(err(&[a.clone(), other]).contains("c.json is from another matrix"));
        let short = ("d.json".into(), report(&m, s(2), &["p1"], &[]));
        assert!(err(&[a.clone(), short]).contains("1 package of the matrix is in no report"));
        let double = ("e.json".into(), report(&m, s(2), &["p1", "p2", "p3"], &[]));
        assert!(err(&[a.clone(), double]).contains("package p2 is in two reports: a.json and e.json"));
        let three = ("f.json".into(), report(&m, Some(Shard { index: 3, count: 3 }), &["p1", "p3"], &[]));
        assert!(err(&[a, three]).contains("f.json is shard 3/3, a.json is one of 2 shards"));
    }

    /// The JUnit file parses as XML and counts what the report holds; messages are escaped.
    #[test]
    fn junit_has_a_case_per_package_and_simulator_and_escapes_messages() {
        let m = names(3);
        let mut r = report(&m, Some(Shard { index: 1, count: 1 }), &["p0", "p1"], &["p2"]);
        r.packages[1].runs[0].passed = false;
        r.packages[1].runs[0].mismatches = 3;
        r.packages[1].runs[0].messages = vec!["MISMATCH vector 4: x <got> 1 & want 2".into()];
        let x = junit_xml(&r);
        let mut reader = quick_xml::Reader::from_str(&x);
        let (mut cases, mut failures, mut errors) = (0, 0, 0);
        loop {
            match reader.read_event().unwrap() {
                quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => match e.name().0 {
                    "testcase" => cases += 1,
                    "failure" => failures += 1,
                    "error" => errors += 1,
                    _ => {}
                },
                quick_xml::events::Event::Eof => break,
                _ => {}
            }
        }
        // p0 and p1: lint + verilator each; p2: one error case.
        assert_eq!((cases, failures, errors), (5, 1, 1), "{x}");
        assert!(x.contains("tests=\"5\" failures=\"1\" errors=\"1\""), "{x}");
        assert!(x.contains("name=\"agr verify (shard 1/1)\""));
        assert!(x.contains("x &lt;got&gt; 1 &amp; want 2"), "{x}");
        assert!(!x.contains("<got>") && !x.contains("<boom>"), "unescaped text: {x}");
    }
}
