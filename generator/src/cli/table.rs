//! Report output shared by the `agr report` commands: Markdown (default), CSV, or JSON.

use clap::{Args, ValueEnum};

/// Output format of a report.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Md,
    Csv,
    Json,
}

/// `--format` of the commands that print one result rather than a report (`cordic info`,
/// `cordic error`, `hvp csf`, `hvp decide`, `hvp calibrate`): the same three formats on
/// standard output as every report.
#[derive(Args, Clone, Copy, Debug)]
pub struct FormatArg {
    /// Standard output as md (text to read), csv (one table) or json.
    #[arg(long, value_enum, default_value = "md")]
    format: Format,
    /// The same as `--format json` (the flag before `--format`).
    #[arg(long, hide = true, conflicts_with = "format")]
    json: bool,
}

impl FormatArg {
    pub fn get(&self) -> Format {
        if self.json {
            Format::Json
        } else {
            self.format
        }
    }
}

/// A table: headers and rows of already formatted cells. Its CSV form holds plain numbers
/// (units in the header): a table whose Markdown cells carry units or combine values (`120 bits
/// (0.1 Kb)`, `4035 / 396 / 940`) has CSV columns of its own ([`Table::with_csv`]).
#[derive(Clone, Debug, Default)]
pub struct Table {
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// The CSV columns and rows, when they differ from the Markdown ones.
    pub csv_headers: Option<Vec<String>>,
    pub csv_rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(headers: &[&str]) -> Table {
        Table { headers: headers.iter().map(|h| h.to_string()).collect(), ..Default::default() }
    }

    /// A table whose CSV has columns of its own; fill it with [`Table::push2`].
    pub fn with_csv(headers: &[&str], csv_headers: &[&str]) -> Table {
        Table { csv_headers: Some(csv_headers.iter().map(|h| h.to_string()).collect()), ..Table::new(headers) }
    }

    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(row.len(), self.headers.len());
        debug_assert!(self.csv_headers.is_none(), "a table with CSV columns of its own takes push2");
        self.rows.push(row);
    }

    /// A row in both forms.
    pub fn push2(&mut self, row: Vec<String>, csv_row: Vec<String>) {
        debug_assert_eq!(row.len(), self.headers.len());
        debug_assert_eq!(Some(csv_row.len()), self.csv_headers.as_ref().map(|h| h.len()));
        self.rows.push(row);
        self.csv_rows.push(csv_row);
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
        let (headers, rows) = match &self.csv_headers {
            Some(h) => (h, &self.csv_rows),
            None => (&self.headers, &self.rows),
        };
        let mut s = String::new();
        for r in std::iter::once(headers).chain(rows) {
            s.push_str(&r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }
}

/// Bits as the reports print them: kilobits under 1,000 Kb, else megabits (decimal, as the
/// paper's Table 2 counts: 122.9 Kb = 122,880 bits).
pub fn kbits(bits: u64) -> String {
    if bits < 1_000_000 {
        format!("{:.1} Kb", bits as f64 / 1e3)
    } else {
        format!("{:.2} Mb", bits as f64 / 1e6)
    }
}

/// A number as the messages print it: fixed-point with `decimals` for ordinary magnitudes,
/// scientific beyond them (1e300 is `1.000e300`, not 301 digits).
pub fn num(v: f64, decimals: usize) -> String {
    if extreme(v) {
        format!("{v:.3e}")
    } else {
        format!("{v:.decimals$}")
    }
}

/// A number the user gave, as they would write it (`4`, `0.25`), scientific when extreme.
pub fn given(v: f64) -> String {
    if extreme(v) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn extreme(v: f64) -> bool {
    v != 0.0 && v.is_finite() && (v.abs() >= 1e9 || v.abs() < 1e-4)
}

/// A progress bar on stderr for a sweep of `len` steps (plain lines when stderr is no
/// terminal: `crate::measure::progress`).
pub fn progress(len: u64, what: &str) -> indicatif::ProgressBar {
    crate::measure::progress::bar(len, 30, what)
}
