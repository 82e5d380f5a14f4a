//! The `agr` command: see `agr --help`. All the work is in the `generator` library.

fn main() -> std::process::ExitCode {
    generator::cli::run()
}
