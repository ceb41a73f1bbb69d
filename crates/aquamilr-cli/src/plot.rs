//! `aquamilr plot`: every figure of a sweep folder, redrawn from its CSVs.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::UsageError;

/// Arguments of `aquamilr plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// A sweep folder (with sweep.json, summary.csv, survival.csv).
    dir: PathBuf,
}

/// Draws the figures of `dir`; returns the files written.
pub fn plot(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    Ok(aquamilr_report::figures::plot_sweep(dir).map_err(|e| UsageError(e.into()))?)
}

/// Runs `aquamilr plot`.
pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let written = plot(&args.dir)?;
    println!("{} figures -> {}", written.len(), args.dir.display());
    Ok(())
}
