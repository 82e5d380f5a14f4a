//! The `agr` command: see `agr --help`. All the work is in the `generator` library.

fn main() -> std::process::ExitCode {
    // Rust ignores SIGPIPE, so that printing into a closed pipe (`agr cordic info | head -1`)
    // fails and `println!` panics; restore the default, which ends the process quietly as other
    // Unix tools do.
    #[cfg(unix)]
    // SAFETY: called first thing, before any thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    generator::cli::run()
}
