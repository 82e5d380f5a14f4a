//! `agr vectors cordic` and `agr vectors cordic2d-cascade`: a golden-vector file.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use testbench::vectors::cordic as vec_cordic;

use super::args::CordicArgs;

/// Random vectors after the hard cases when `--count` is not given, for `agr vectors` and
/// `agr verify` alike.
pub const DEFAULT_COUNT: u64 = 100_000;

#[derive(Args, Debug)]
pub struct VectorsCordic {
    #[command(flatten)]
    pub cfg: CordicArgs,
    /// Random vectors after the hard cases.
    #[arg(long, default_value_t = DEFAULT_COUNT)]
    pub count: u64,
    /// Seed of the random vectors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Every input (all angle pairs, every iters in R..=N) instead of random ones.
    #[arg(long)]
    pub exhaustive: bool,
    /// Keep shard K of M (K/M, 1-based).
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// Output file (replaced atomically; a link is followed; a device or FIFO is written
    /// into; `-` is standard output).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct VectorsCascade {
    #[command(flatten)]
    pub cfg: super::args::CascadeArgs,
    /// Random vectors after the hard cases.
    #[arg(long, default_value_t = DEFAULT_COUNT)]
    pub count: u64,
    /// Seed of the random vectors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Every input (all angle pairs) instead of random ones.
    #[arg(long)]
    pub exhaustive: bool,
    /// Keep shard K of M (K/M, 1-based).
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// Output file (replaced atomically; `-` is standard output).
    #[arg(long)]
    pub out: PathBuf,
}

/// Parse `K/M` with 1 <= K <= M.
pub fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let (k, m) = s.split_once('/').ok_or_else(|| format!("`{s}` is not K/M"))?;
    let k: u64 = k.parse().map_err(|_| format!("`{s}`: K is not a number"))?;
    let m: u64 = m.parse().map_err(|_| format!("`{s}`: M is not a number"))?;
    if k == 0 || m == 0 || k > m {
        return Err(format!("`{s}`: need 1 <= K <= M"));
    }
    Ok((k, m))
}

pub fn cordic(v: &VectorsCordic) -> Result<ExitCode> {
    let core = v.cfg.core()?;
    let n = vec_cordic::write_streamed(&core, v.count, v.seed, v.exhaustive, v.shard, &v.out)?;
    say_written(n, &v.out);
    Ok(ExitCode::SUCCESS)
}

pub fn cascade(v: &VectorsCascade) -> Result<ExitCode> {
    let core = v.cfg.core()?;
    let n = testbench::vectors::cascade::write_streamed(&core, v.count, v.seed, v.exhaustive, v.shard, &v.out)?;
    say_written(n, &v.out);
    Ok(ExitCode::SUCCESS)
}

/// With `--out -` the vectors are standard output: the note goes to stderr.
fn say_written(n: u64, out: &std::path::Path) {
    eprintln!("agr: wrote {n} vectors to {}", if out.as_os_str() == "-" { "standard output".into() } else { out.display().to_string() });
}
