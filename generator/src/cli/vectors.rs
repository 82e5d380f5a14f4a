//! `agr vectors cordic` and `agr vectors cordic2d-cascade`: a golden-vector file.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use testbench::vectors::cordic as vec_cordic;

use super::args::{CordicArgs, VectorArgs};


#[derive(Args, Debug)]
pub struct VectorsCordic {
    #[command(flatten)]
    pub cfg: CordicArgs,
    #[command(flatten)]
    pub vectors: VectorArgs,
    /// Output file (replaced atomically; a link is followed; a device or FIFO is written
    /// into; `-` is standard output).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct VectorsCascade {
    #[command(flatten)]
    pub cfg: super::args::CascadeArgs,
    #[command(flatten)]
    pub vectors: VectorArgs,
    /// Output file (replaced atomically; a link is followed; a device or FIFO is written
    /// into; `-` is standard output).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn cordic(v: &VectorsCordic) -> Result<ExitCode> {
    let core = v.cfg.core()?;
    let n = vec_cordic::write_streamed(&core, v.vectors.count, v.vectors.seed, v.vectors.exhaustive, v.vectors.shard, &v.out)?;
    say_written(n, &v.out);
    Ok(ExitCode::SUCCESS)
}

pub fn cascade(v: &VectorsCascade) -> Result<ExitCode> {
    let core = v.cfg.core()?;
    let n = testbench::vectors::cascade::write_streamed(&core, v.vectors.count, v.vectors.seed, v.vectors.exhaustive, v.vectors.shard, &v.out)?;
    say_written(n, &v.out);
    Ok(ExitCode::SUCCESS)
}

/// With `--out -` the vectors are standard output: the note goes to stderr.
fn say_written(n: u64, out: &std::path::Path) {
    eprintln!("agr: wrote {n} vectors to {}", if out.as_os_str() == "-" { "standard output".into() } else { out.display().to_string() });
}
