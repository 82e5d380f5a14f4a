//! Verification of generated packages against the golden model: a package's vectors (hard
//! cases, then seeded random or exhaustive ones) written into vector files, the package
//! simulated on Verilator and Icarus with its self-checking testbench, linted and synthesized
//! ([`verify_package`]); several packages at a time ([`run_jobs`]), the build folder's lock,
//! and the order of a matrix by its previous times. `agr verify` (cli/verify.rs) parses the
//! flags and prints.

use std::path::Path;

use anyhow::{Context, Result};
use testbench::package::Package;
use testbench::sim::{self, RunResult, Simulator};

use crate::rtl::package::write_package;
use super::report::{report_lines, PackageError, PackageReport, Shard, VerifyReport};
use super::job::*;



/// `f` on every item, on `workers` threads that take the items in order; the results in the
/// items' order.
fn on_workers<T: Sync, R: Send>(items: &[T], workers: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let out: Vec<std::sync::Mutex<Option<R>>> = items.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|sc| {
        for _ in 0..workers.max(1).min(items.len()) {
            sc.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(item) = items.get(k) else { break };
                let r = f(item);
                *out[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
            });
        }
    });
    // Every worker runs until the items are taken, and a worker's panic ends the scope above:
    // each item has its result.
    out.into_iter().map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner()).expect("every item was run")).collect()
}

/// Simulator processes that may run at once (a counting semaphore shared by the packages of
/// one `agr verify`).
#[derive(Debug)]
pub struct Slots {
    free: std::sync::Mutex<usize>,
    freed: std::sync::Condvar,
    count: usize,
}

/// A taken slot, given back when dropped.
pub struct Slot<'a>(&'a Slots);

impl Slots {
    pub fn new(count: usize) -> Slots {
        let count = count.max(1);
        Slots { free: std::sync::Mutex::new(count), freed: std::sync::Condvar::new(), count }
    }

    pub fn count(&self) -> usize {
        self.count
    }

    /// Wait for a free slot and take it.
    pub fn acquire(&self) -> Slot<'_> {
        let mut free = self.free.lock().unwrap_or_else(|e| e.into_inner());
        while *free == 0 {
            free = self.freed.wait(free).unwrap_or_else(|e| e.into_inner());
        }
        *free -= 1;
        Slot(self)
    }
}

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        *self.0.free.lock().unwrap_or_else(|e| e.into_inner()) += 1;
        self.0.freed.notify_one();
    }
}

/// Verify one package: write it, lint, synthesize, simulate every chunk of vectors on every
/// simulator, at most `slots` simulator processes at a time.
pub fn verify_package(job: &Job, opts: &VerifyOptions, slots: &Slots) -> Result<PackageReport> {
    let name = job.name().to_string();
    let root = opts.build.join(&name);
    let pkg_dir = root.join("pkg");
    write_package(&pkg_dir, &job.files()?)?;
    let pkg = Package::open(&pkg_dir)?;
    let lint_warnings = if opts.lint { sim::lint(&pkg)? } else { Vec::new() };
    let synth = if opts.synth {
        let r = sim::synth(&pkg, &root.join("yosys"))?;
        testbench::files::write_atomic(&root.join("synth.json"), serde_json::to_string_pretty(&r)?.as_bytes())?;
        Some(r)
    } else {
        None
    };
    let (total, chunks, icarus_chunks, icarus_vectors) = job.write_vectors(&root, opts.icarus_max)?;
    let extra: Vec<&str> = if opts.nostall { vec!["+nostall"] } else { vec![] };
    let mut built = Vec::new();
    let mut build_seconds = Vec::new();
    for &s in &opts.sims {
        let b = sim::build(&pkg, s, &root).with_context(|| format!("{name}: building for {}", s.name()))?;
        build_seconds.push(b.build_seconds);
        built.push(b);
    }
    // Every (simulator, vector file) run, over as many processes as `slots` allows (shared
    // with the packages verified beside this one), so that a package of many files keeps the
    // cores busy; results are combined in order.
    let tasks: Vec<(usize, &Path)> = built
        .iter()
        .enumerate()
        .flat_map(|(i, b)| if b.sim == Simulator::Icarus { &icarus_chunks } else { &chunks }.iter().map(move |c| (i, c.as_path())))
        .collect();
    let outcomes = on_workers(&tasks, slots.count(), |&(i, file)| {
        let _slot = slots.acquire();
        sim::run(&built[i], file, &extra)
    });
    let mut runs: Vec<Option<RunResult>> = built.iter().map(|_| None).collect();
    for (&(i, _), r) in tasks.iter().zip(outcomes) {
        let r = r?;
        runs[i] = Some(match runs[i].take() {
            None => r,
            Some(mut a) => {
                a.passed &= r.passed;
                a.vectors += r.vectors;
                a.mismatches += r.mismatches;
                a.seconds += r.seconds;
                a.messages.extend(r.messages);
                a
            }
        });
    }
    let runs: Vec<RunResult> = runs.into_iter().flatten().collect();
    let lint = match (opts.lint, lint_warnings.is_empty()) {
        (false, _) => "skipped",
        (true, true) => "clean",
        (true, false) => "warnings",
    };
    Ok(PackageReport { name, vectors: total, lint: lint.into(), lint_warnings, synth, runs, build_seconds, icarus_vectors, seconds: 0.0 })
}

/// The lock file of a build folder: one `agr verify` at a time uses it (two runs sharing the
/// simulator builds broke each other's links).
pub const BUILD_LOCK: &str = ".agr-verify.lock";

/// Take the build folder's lock for the rest of the run (released when the file is dropped),
/// waiting, and saying so, while another run holds it.
pub fn lock_build(build: &Path) -> Result<std::fs::File> {
    std::fs::create_dir_all(build).with_context(|| format!("creating {}", build.display()))?;
    let path = build.join(BUILD_LOCK);
    let f = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(&path).with_context(|| format!("opening {}", path.display()))?;
    match f.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            eprintln!("agr: waiting for another agr verify using {}", build.display());
            f.lock().with_context(|| format!("locking {}", path.display()))?;
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(e).with_context(|| format!("locking {}", path.display())),
    }
    Ok(f)
}

/// Verify `jobs`, `parallel` at a time (each `(job, synthesize)`), with a progress bar; `line`
/// gets each package's report lines as it finishes (or its error). The report holds the
/// packages in the order of `jobs` and the packages that could not be run, with `matrix` the
/// names of the whole matrix `jobs` is (a shard of) and `shard` which shard.
pub fn run_jobs(jobs: Vec<(Job, bool)>, opts: &VerifyOptions, parallel: usize, matrix: Vec<String>, shard: Option<Shard>, line: &(dyn Fn(&str) + Sync)) -> Result<VerifyReport> {
    let _lock = lock_build(&opts.build)?;
    let bar = crate::measure::progress::bar(jobs.len() as u64, 40, "");
    let slots = Slots::new(parallel);
    let results = on_workers(&jobs, parallel, |(job, synth)| {
        bar.set_message(job.name().to_string());
        let o = VerifyOptions { synth: opts.synth && *synth, ..opts.clone() };
        let t = std::time::Instant::now();
        let r = verify_package(job, &o, &slots).with_context(|| job.name().to_string()).map(|mut rep| {
            rep.seconds = t.elapsed().as_secs_f64();
            rep
        });
        match &r {
            Ok(rep) => bar.suspend(|| report_lines(rep).iter().for_each(|l| line(l))),
            Err(e) => bar.suspend(|| line(&format!("{}: ERROR {e:#}", job.name()))),
        }
        bar.inc(1);
        r
    });
    bar.finish_and_clear();
    let mut packages = Vec::new();
    let mut errors = Vec::new();
    for ((job, _), r) in jobs.iter().zip(results) {
        match r {
            Ok(rep) => packages.push(rep),
            Err(e) => errors.push(PackageError { name: job.name().to_string(), error: format!("{e:#}") }),
        }
    }
    Ok(VerifyReport::new(matrix, shard, packages, errors))
}

/// The packages' wall seconds in an earlier report of `agr verify` (name -> seconds); empty
/// when the file is missing or not such a report (a first run). Reads the reports of earlier
/// agr versions too (a bare list of packages).
pub fn previous_times(report: &Path) -> std::collections::HashMap<String, f64> {
    let Ok(text) = std::fs::read_to_string(report) else { return Default::default() };
    let v = match serde_json::from_str::<serde_json::Value>(&text) {
        Ok(serde_json::Value::Object(mut o)) => o.remove("packages").unwrap_or_default(),
        Ok(v) => v,
        Err(_) => return Default::default(),
    };
    let serde_json::Value::Array(v) = v else { return Default::default() };
    v.iter().filter_map(|r| Some((r.get("name")?.as_str()?.to_string(), r.get("seconds")?.as_f64()?))).collect()
}

/// Longest first (the packages an earlier run timed, by its times; those it did not, first of
/// all, in their order), so that the last package to finish is a short one and the workers
/// stay busy to the end.
pub fn longest_first(jobs: &mut [(Job, bool)], previous: &std::collections::HashMap<String, f64>) {
    jobs.sort_by(|a, b| {
        let t = |j: &Job| previous.get(j.name()).copied().unwrap_or(f64::INFINITY);
        t(&b.0).total_cmp(&t(&a.0))
    });
}

#[cfg(test)]
mod tests {
    use super::super::matrix::full_matrix;
    use super::*;

    /// Every item runs once, its result in the item's place, whichever worker finished first.
    #[test]
    fn workers_give_each_result_in_its_items_place() {
        let runs = std::sync::atomic::AtomicUsize::new(0);
        let items: Vec<u64> = (0..40).collect();
        let out = on_workers(&items, 3, |&k| {
            runs.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            std::thread::sleep(std::time::Duration::from_millis((k * 7) % 5));
            k * k
        });
        assert_eq!(out, items.iter().map(|k| k * k).collect::<Vec<_>>());
        assert_eq!(runs.into_inner(), 40);
        assert!(on_workers(&[] as &[u64], 2, |&k| k).is_empty());
    }

    /// A third simulator run waits while two slots of two are taken, and goes once one is
    /// given back.
    #[test]
    fn slots_hold_back_a_run_until_one_is_free() {
        let slots = Slots::new(2);
        let a = slots.acquire();
        let b = slots.acquire();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::scope(|sc| {
            sc.spawn(|| {
                let _c = slots.acquire();
                tx.send(()).unwrap();
            });
            std::thread::sleep(std::time::Duration::from_millis(50));
            assert!(rx.try_recv().is_err(), "a third run started with both slots taken");
            drop(a);
            rx.recv().unwrap();
        });
        drop(b);
        assert_eq!(*slots.free.lock().unwrap(), 2, "every slot given back");
        assert_eq!(Slots::new(0).count(), 1, "at least one process");
    }

    #[test]
    fn jobs_run_longest_first_by_the_previous_times_unknown_ones_first() {
        let mut jobs = full_matrix(Path::new("astronaut.png")).unwrap();
        let names: Vec<String> = jobs.iter().map(|(j, _)| j.name().to_string()).collect();
        // The first three timed 1, 30 and 5 s; the rest unknown.
        let prev: std::collections::HashMap<String, f64> = [(names[0].clone(), 1.0), (names[1].clone(), 30.0), (names[2].clone(), 5.0)].into_iter().collect();
        longest_first(&mut jobs, &prev);
        let got: Vec<&str> = jobs.iter().map(|(j, _)| j.name()).collect();
        let n = got.len();
        assert_eq!(&got[n - 3..], &[names[1].as_str(), names[2].as_str(), names[0].as_str()]);
        assert_eq!(got[..n - 3].iter().map(|s| s.to_string()).collect::<Vec<_>>(), names[3..].to_vec(), "unknown ones first, in their order");
        let dir = std::env::temp_dir().join(format!("agr-prev-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("r.json");
        std::fs::write(&f, r#"[{"name": "a", "seconds": 2.5}, {"name": "b"}]"#).unwrap();
        assert_eq!(previous_times(&f).into_iter().collect::<Vec<_>>(), vec![("a".to_string(), 2.5)]);
        std::fs::write(&f, r#"{"packages": [{"name": "c", "seconds": 1.5}]}"#).unwrap();
        assert_eq!(previous_times(&f).into_iter().collect::<Vec<_>>(), vec![("c".to_string(), 1.5)]);
        std::fs::write(&f, "not json").unwrap();
        assert!(previous_times(&f).is_empty() && previous_times(&dir.join("missing.json")).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

}
