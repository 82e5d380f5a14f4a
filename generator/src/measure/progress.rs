//! Progress of long work on stderr: an indicatif bar on a terminal; elsewhere (a pipe, a log
//! file, CI) a plain line every few seconds, since indicatif draws nothing there and a report
//! would look hung for minutes.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Seconds between the plain progress lines (`AGR_PROGRESS_SECONDS` sets it; default 5).
fn interval() -> Duration {
    let s = std::env::var("AGR_PROGRESS_SECONDS").ok().and_then(|v| v.parse::<f64>().ok()).filter(|s| s.is_finite() && *s > 0.0).unwrap_or(5.0);
    Duration::from_secs_f64(s)
}

/// A bar of `len` steps with the `{bar:N}` width `width`, showing `what`.
pub fn bar(len: u64, width: u32, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(&format!("{{bar:{width}}} {{pos}}/{{len}} [{{elapsed_precise}}] {{msg}}")).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(what.to_string());
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
        let b = bar.clone();
        let every = interval();
        std::thread::spawn(move || {
            let t0 = Instant::now();
            loop {
                std::thread::sleep(every);
                if b.is_finished() {
                    break;
                }
                eprintln!("agr: [{:>5.0} s] {}/{} {}", t0.elapsed().as_secs_f64(), b.position(), b.length().unwrap_or(0), b.message());
            }
        });
    }
    bar
}
