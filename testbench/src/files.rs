//! Writing files so that a reader never sees half of one: write a temporary file beside the
//! target, then rename it over the target.

use std::path::Path;

use anyhow::{Context, Result};

/// Refuse an output file (`flag`, at `out`) that is one of the command's own inputs (`inputs`:
/// each flag or argument name and its path), whatever way the two paths spell it (through a
/// link, `..`, or a hard link): writing it would replace what the command reads.
pub fn refuse_input_as_output(flag: &str, out: &Path, inputs: &[(&str, &Path)]) -> Result<()> {
    if out.as_os_str() == "-" {
        return Ok(());
    }
    let Ok(o) = std::fs::metadata(out) else { return Ok(()) };
    for (name, p) in inputs {
        let Ok(i) = std::fs::metadata(p) else { continue };
        if same_file(&o, &i) {
            anyhow::bail!("invalid parameter `{flag}`: {} is the command's input `{name}` ({}); give another file", out.display(), p.display());
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    false
}

/// Write `contents` to `path`. A regular file (or a missing one) is replaced atomically: a
/// temporary file in the same folder, then a rename over it (a failed write removes the
/// temporary). A symbolic link is followed: its target is replaced the same way, the link
/// stays. Anything else that is not a folder (a device, a FIFO) and `-` (standard output) is
/// written as a stream, never replaced. Every error names `path`.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_atomic_with(path, &mut |w| Ok(w.write_all(contents)?))
}

/// [`write_atomic`] of what `fill` writes (once) into the writer it is given, streamed through
/// a buffer: the contents are never all in memory.
pub fn write_atomic_with(path: &Path, fill: &mut dyn FnMut(&mut dyn Write) -> Result<()>) -> Result<()> {
    write_through(path, fill, 0)
}

use std::io::Write;

/// `fill` into `w` through a buffer, flushed.
fn stream_into(w: impl Write, fill: &mut dyn FnMut(&mut dyn Write) -> Result<()>) -> Result<()> {
    let mut b = std::io::BufWriter::with_capacity(1 << 20, w);
    fill(&mut b)?;
    b.flush()?;
    Ok(())
}

fn write_through(path: &Path, fill: &mut dyn FnMut(&mut dyn Write) -> Result<()>, links: u32) -> Result<()> {
    if path.as_os_str() == "-" {
        return stream_into(std::io::stdout().lock(), fill).context("writing standard output");
    }
    let target = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            anyhow::ensure!(links < 40, "{}: too many levels of symbolic links", path.display());
            // Follow the link (relative links are relative to the link's folder).
            let t = std::fs::read_link(path).with_context(|| format!("reading the link {}", path.display()))?;
            let base = path.parent().unwrap_or(Path::new("."));
            let t = if t.is_absolute() { t } else { base.join(t) };
            return write_through(&t, fill, links + 1).with_context(|| format!("writing {} (a link to {})", path.display(), t.display()));
        }
        Ok(m) if m.is_dir() => anyhow::bail!("{} is a folder, not a file", path.display()),
        Ok(m) if !m.is_file() => {
            // A device or a FIFO: write into it.
            let f = std::fs::OpenOptions::new().write(true).open(path).with_context(|| format!("opening {}", path.display()))?;
            return stream_into(f, fill).with_context(|| format!("writing {}", path.display()));
        }
        _ => path,
    };
    let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating folder {}", dir.display()))?;
    let name = target.file_name().with_context(|| format!("{} is not a file path", target.display()))?;
    let tmp = dir.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
    let written = std::fs::File::create(&tmp).map_err(anyhow::Error::from).and_then(|f| stream_into(f, fill));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("writing {} (through {})", target.display(), tmp.display()));
    }
    std::fs::rename(&tmp, target).with_context(|| format!("renaming {} to {}", tmp.display(), target.display()))?;
    Ok(())
}

/// Is `entry` a temporary that a killed run left for `name` (`.name.tmp-PID`, the temporary of
/// [`write_atomic`] and [`replace_dir`], or `.name.old-PID`), its process no longer running?
pub fn is_stale_temporary(entry: &str, name: &str) -> bool {
    let pid = [".tmp-", ".old-"].iter().find_map(|k| entry.strip_prefix(&format!(".{name}{k}"))).and_then(|p| p.parse::<u32>().ok());
    pid.is_some_and(|pid| pid != std::process::id() && !Path::new("/proc").join(pid.to_string()).exists())
}

/// Remove what killed runs left beside `parent/name` ([`is_stale_temporary`]), folders or files.
fn remove_stale(parent: &Path, name: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for e in entries.flatten() {
        if is_stale_temporary(&e.file_name().to_string_lossy(), name) {
            let p = e.path();
            let _ = if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) };
        }
    }
}

/// Replace the folder `dir` by a new one filled by `fill`, atomically from a reader's point of
/// view: the new folder is built beside it and renamed into place.
pub fn replace_dir(dir: &Path, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    replace_dir_keeping(dir, &[], fill)
}

/// The entries below `dir` (paths relative to it, `/`-separated, sorted): files, symbolic links
/// (not followed), devices and FIFOs, and empty folders; a folder with entries is listed by
/// them. `dir` itself must be a folder.
pub fn list_tree(dir: &Path) -> Result<Vec<String>> {
    fn walk(base: &Path, rel: &str, out: &mut Vec<String>) -> Result<()> {
        let here = if rel.is_empty() { base.to_path_buf() } else { base.join(rel) };
        let mut names: Vec<String> = Vec::new();
        for e in std::fs::read_dir(&here).with_context(|| format!("reading {}", here.display()))? {
            let e = e.with_context(|| format!("reading {}", here.display()))?;
            names.push(e.file_name().to_string_lossy().to_string());
        }
        names.sort();
        if names.is_empty() && !rel.is_empty() {
            out.push(rel.to_string());
        }
        for n in names {
            let r = if rel.is_empty() { n } else { format!("{rel}/{n}") };
            let m = std::fs::symlink_metadata(base.join(&r)).with_context(|| format!("reading {}", base.join(&r).display()))?;
            if m.is_dir() {
                walk(base, &r, out)?;
            } else {
                out.push(r);
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, "", &mut out)?;
    Ok(out)
}

/// Bring the entry `rel` of `from` into `to` without copying data and without touching the
/// original: a file (or a FIFO, a device) as a hard link to it (a copy where the file system has
/// no hard links), a symbolic link as the same link, an empty folder as an empty folder.
fn carry_over(from: &Path, to: &Path, rel: &str) -> Result<()> {
    let src = from.join(rel);
    let dst = to.join(rel);
    if let Some(p) = dst.parent() {
        std::fs::create_dir_all(p).with_context(|| format!("creating {}", p.display()))?;
    }
    let m = std::fs::symlink_metadata(&src).with_context(|| format!("reading {}", src.display()))?;
    if m.file_type().is_symlink() {
        let t = std::fs::read_link(&src).with_context(|| format!("reading the link {}", src.display()))?;
        std::os::unix::fs::symlink(&t, &dst).with_context(|| format!("keeping the link {}", src.display()))?;
    } else if m.is_dir() {
        std::fs::create_dir_all(&dst).with_context(|| format!("keeping the folder {}", src.display()))?;
    } else if std::fs::hard_link(&src, &dst).is_err() {
        anyhow::ensure!(m.is_file(), "{}: cannot keep it (no hard link possible, and it is no regular file)", src.display());
        std::fs::copy(&src, &dst).with_context(|| format!("keeping {}", src.display()))?;
    }
    Ok(())
}

/// [`replace_dir`] that keeps the entries `keep` of the folder it replaces (paths as
/// [`list_tree`] gives them): each is carried into the new folder before it is renamed into
/// place ([`carry_over`]: a hard link, so that the original stays in the old folder until the
/// new one is in place, and a run killed at any point loses nothing). `fill` must not write
/// a path of `keep`.
pub fn replace_dir_keeping(dir: &Path, keep: &[String], fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).with_context(|| format!("creating folder {}", parent.display()))?;
    let name = dir.file_name().with_context(|| format!("{} is not a folder path", dir.display()))?.to_string_lossy().to_string();
    let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let old = parent.join(format!(".{name}.old-{}", std::process::id()));
    remove_stale(parent, &name);
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let filled = fill(&tmp).and_then(|_| {
        for k in keep {
            anyhow::ensure!(std::fs::symlink_metadata(tmp.join(k)).is_err(), "{}: the new folder writes {k}, which is to be kept", dir.display());
            carry_over(dir, &tmp, k)?;
        }
        Ok(())
    });
    if let Err(e) = filled {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if dir.exists() {
        std::fs::rename(dir, &old).with_context(|| format!("moving {} aside", dir.display()))?;
    }
    std::fs::rename(&tmp, dir).with_context(|| format!("renaming {} to {}", tmp.display(), dir.display()))?;
    // What was there: a folder, or (replaced on purpose) a file or a symbolic link.
    match std::fs::symlink_metadata(&old) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(&old).with_context(|| format!("removing {}", old.display()))?,
        Ok(_) => std::fs::remove_file(&old).with_context(|| format!("removing {}", old.display()))?,
        Err(_) => {}
    }
    Ok(())
}

/// The marker of a simulator build folder agr made (`<build>/<package>-<simulator>`).
pub const BUILD_MARKER: &str = ".agr-build";

/// Make `dir` an empty build folder of agr's: created when missing; emptied when agr made it
/// (it holds [`BUILD_MARKER`], or the `stamp` of a finished build); refused, naming it, when it is anything else (a folder of the
/// user's that happens to have the name, a file, a link). The marker is written first.
pub fn clear_build_dir(dir: &Path) -> Result<()> {
    match std::fs::symlink_metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(e).with_context(|| format!("reading {}", dir.display())),
        Ok(m) if m.is_dir() && (dir.join(BUILD_MARKER).is_file() || dir.join("stamp").is_file()) => std::fs::remove_dir_all(dir).with_context(|| format!("removing the build folder {}", dir.display()))?,
        Ok(m) if m.is_dir() && std::fs::read_dir(dir).map(|mut d| d.next().is_none()).unwrap_or(false) => {}
        Ok(_) => anyhow::bail!("invalid parameter `build`: {} is in the way of a build folder and agr did not make it (choose another --build folder, or move it)", dir.display()),
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let marker = dir.join(BUILD_MARKER);
    std::fs::write(&marker, "agr builds here and clears this folder before each build\n").with_context(|| format!("writing {}", marker.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("agr-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_link_is_followed_and_a_fifo_is_written_as_a_stream() {
        let d = scratch("links");
        // A regular file is replaced; no temporary is left.
        let f = d.join("a.txt");
        std::fs::write(&f, "old").unwrap();
        write_atomic(&f, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "new");
        // A (relative) link stays a link; its target gets the contents.
        let link = d.join("link.txt");
        std::os::unix::fs::symlink("a.txt", &link).unwrap();
        write_atomic(&link, b"through the link").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "through the link");
        // A dangling link creates its target.
        let dangling = d.join("dangling.txt");
        std::os::unix::fs::symlink("made.txt", &dangling).unwrap();
        write_atomic(&dangling, b"made").unwrap();
        assert_eq!(std::fs::read_to_string(d.join("made.txt")).unwrap(), "made");
        // A FIFO is written into, not replaced.
        let fifo = d.join("pipe");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(&fifo).unwrap())
        };
        write_atomic(&fifo, b"streamed").unwrap();
        assert_eq!(reader.join().unwrap(), b"streamed");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        // A folder is an error naming it; a link loop is an error, not a stack overflow.
        assert!(write_atomic(&d, b"x").unwrap_err().to_string().contains("is a folder"));
        std::os::unix::fs::symlink("loop2", d.join("loop1")).unwrap();
        std::os::unix::fs::symlink("loop1", d.join("loop2")).unwrap();
        assert!(format!("{:#}", write_atomic(&d.join("loop1"), b"x").unwrap_err()).contains("too many levels"));
        let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
        assert!(names.iter().all(|n| !n.starts_with('.')), "no temporaries left: {names:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn replacing_a_folder_removes_what_killed_runs_left() {
        let d = scratch("stale");
        // A killed run's half-built folder and moved-aside one (a PID that does not run), and a
        // live process's (this one's parent is running: keep it).
        std::fs::create_dir_all(d.join(".pkg.tmp-4000001/sub")).unwrap();
        std::fs::create_dir_all(d.join(".pkg.old-4000002")).unwrap();
        let live = format!(".pkg.tmp-{}", std::os::unix::process::parent_id());
        std::fs::create_dir_all(d.join(&live)).unwrap();
        replace_dir(&d.join("pkg"), |t| Ok(std::fs::write(t.join("f"), "x")?)).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
        names.sort();
        let mut want = vec![live, "pkg".to_string()];
        want.sort();
        assert_eq!(names, want);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
