//! JSON lines on standard input and output: the `agr eval` commands answer one record per line.

use std::process::ExitCode;

/// Answer JSON lines from stdin: exactly one output line per input line, in order. Each line
/// is a JSON object read into `T`; `f` turns it into its answer. A bad line (not UTF-8, blank,
/// not JSON, not an object of `T`'s fields, or refused by `f`) gets `{"line": n, "error":
/// "..."}` in its place and the same error on stderr, the lines after it are answered all the
/// same, and the exit code is 1 when any line was bad. A line may end in `\r\n`.
pub fn json_lines<T: serde::de::DeserializeOwned>(f: impl FnMut(T) -> anyhow::Result<serde_json::Value>) -> anyhow::Result<ExitCode> {
    json_lines_from(std::io::stdin().lock(), std::io::stdout().lock(), f)
}

/// Read one input line of [`json_lines`] into `T`. The message says what is wrong in the
/// terms of the input: a field by its name, a position by its column on the line.
pub fn parse_record<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> anyhow::Result<T> {
    let text = std::str::from_utf8(bytes).map_err(|e| anyhow::anyhow!("not valid UTF-8 (byte {} of the line)", e.valid_up_to() + 1))?;
    anyhow::ensure!(!text.trim().is_empty(), "an empty line; expected a JSON object");
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let hint = if ["NaN", "Infinity"].iter().any(|w| text.contains(w)) { " (JSON numbers are finite: it has no NaN or Infinity)" } else { "" };
        anyhow::anyhow!("not valid JSON at column {}: {}{hint}", e.column(), json_error_text(&e))
    })?;
    anyhow::ensure!(value.is_object(), "expected a JSON object of named fields, got {}", json_kind(&value));
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let inner = json_error_text(e.inner());
        if path == "." {
            anyhow::anyhow!("{inner}")
        } else {
            anyhow::anyhow!("field `{path}`: {inner}")
        }
    })
}

/// serde_json's message without its position (which [`parse_record`] gives as a column).
fn json_error_text(e: &serde_json::Error) -> String {
    let t = e.to_string();
    match t.rfind(" at line ") {
        Some(k) => t[..k].to_string(),
        None => t,
    }
}

/// What kind of JSON value `v` is, for a message.
fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// [`json_lines`] from `input` to `output`.
pub fn json_lines_from<T: serde::de::DeserializeOwned>(
    mut input: impl std::io::BufRead,
    output: impl std::io::Write,
    mut f: impl FnMut(T) -> anyhow::Result<serde_json::Value>,
) -> anyhow::Result<ExitCode> {
    use std::io::Write;
    use anyhow::Context;
    let mut out = std::io::BufWriter::new(output);
    let mut bad = 0usize;
    let mut buf = Vec::new();
    for k in 1usize.. {
        buf.clear();
        if input.read_until(b'\n', &mut buf).context("reading standard input")? == 0 {
            break;
        }
        let line = buf.strip_suffix(b"\n").unwrap_or(&buf);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        match parse_record::<T>(line).and_then(&mut f) {
            Ok(v) => writeln!(out, "{v}").context("writing standard output")?,
            Err(e) => {
                bad += 1;
                writeln!(out, "{}", serde_json::json!({"line": k, "error": format!("{e:#}")})).context("writing standard output")?;
                out.flush().context("writing standard output")?;
                eprintln!("agr: stdin line {k}: {e:#}");
            }
        }
    }
    out.flush().context("writing standard output")?;
    Ok(if bad == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

