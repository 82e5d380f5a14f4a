//! Report output shared by the `agr report` commands: Markdown (default), CSV, or JSON.

use clap::ValueEnum;

/// Output format of a report.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Md,
    Csv,
    Json,
}

/// A table: headers and rows of already formatted cells.
#[derive(Clone, Debug, Default)]
pub struct Table {
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(headers: &[&str]) -> Table {
        Table { headers: headers.iter().map(|h| h.to_string()).collect(), rows: Vec::new() }
    }

    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(row.len(), self.headers.len());
        self.rows.push(row);
    }

    /// A Markdown table.
    pub fn md(&self) -> String {
        let mut s = format!("| {} |\n|{}\n", self.headers.join(" | "), "---|".repeat(self.headers.len()));
        for r in &self.rows {
            s.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        s
    }

    /// CSV with a header line; cells holding a comma or a quote are quoted.
    pub fn csv(&self) -> String {
        let cell = |c: &str| if c.contains(',') || c.contains('"') { format!("\"{}\"", c.replace('"', "\"\"")) } else { c.to_string() };
        let mut s = String::new();
        for r in std::iter::once(&self.headers).chain(&self.rows) {
            s.push_str(&r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }
}

/// A progress bar on stderr for a sweep of `len` steps (plain lines when stderr is no
/// terminal: `crate::progress`).
pub fn progress(len: u64, what: &str) -> indicatif::ProgressBar {
    crate::progress::bar(len, 30, what)
}
