//! Writing files so that a reader never sees half of one: write a temporary file beside the
//! target, then rename it over the target.

use std::path::Path;

use anyhow::{Context, Result};

/// Write `contents` to `path`. A regular file (or a missing one) is replaced atomically: a
/// temporary file in the same folder, then a rename over it (a failed write removes the
/// temporary). A symbolic link is followed: its target is replaced the same way, the link
/// stays. Anything else that is not a folder (a device, a FIFO) and `-` (standard output) is
/// written as a stream, never replaced. Every error names `path`.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_through(path, contents, 0)
}

fn write_through(path: &Path, contents: &[u8], links: u32) -> Result<()> {
    use std::io::Write;
    if path.as_os_str() == "-" {
        let mut out = std::io::stdout().lock();
        return out.write_all(contents).and_then(|_| out.flush()).context("writing standard output");
    }
    let target = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            anyhow::ensure!(links < 40, "{}: too many levels of symbolic links", path.display());
            // Follow the link (relative links are relative to the link's folder).
            let t = std::fs::read_link(path).with_context(|| format!("reading the link {}", path.display()))?;
            let base = path.parent().unwrap_or(Path::new("."));
            let t = if t.is_absolute() { t } else { base.join(t) };
            return write_through(&t, contents, links + 1).with_context(|| format!("writing {} (a link to {})", path.display(), t.display()));
        }
        Ok(m) if m.is_dir() => anyhow::bail!("{} is a folder, not a file", path.display()),
        Ok(m) if !m.is_file() => {
            // A device or a FIFO: write into it.
            let mut f = std::fs::OpenOptions::new().write(true).open(path).with_context(|| format!("opening {}", path.display()))?;
            return f.write_all(contents).and_then(|_| f.flush()).with_context(|| format!("writing {}", path.display()));
        }
        _ => path,
    };
    let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating folder {}", dir.display()))?;
    let name = target.file_name().with_context(|| format!("{} is not a file path", target.display()))?;
    let tmp = dir.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
    if let Err(e) = std::fs::write(&tmp, contents) {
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
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).with_context(|| format!("creating folder {}", parent.display()))?;
    let name = dir.file_name().with_context(|| format!("{} is not a folder path", dir.display()))?.to_string_lossy().to_string();
    let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let old = parent.join(format!(".{name}.old-{}", std::process::id()));
    remove_stale(parent, &name);
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    if let Err(e) = fill(&tmp) {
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
