//! `aquamilr`: parse the command line, build a plan, dispatch. No physics lives here.

mod calibrate;
mod hardware;
mod keys;
mod merge;
mod plot;
mod progress;
mod reproduce;
mod run;
mod slurm;
mod sweep;
mod validate;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Simulator and controller stack for AquaMILR, the cable-driven snake robot that swims on the
/// water through a lattice of posts.
#[derive(Parser)]
#[command(name = "aquamilr", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one trial and write trial.json, trajectory.csv, trial.svg and trial.html.
    Run(run::RunArgs),
    /// Run a sweep file: many trials per configuration, in parallel, resumable.
    Sweep(sweep::SweepArgs),
    /// Merge the shard folders of one sweep into one sweep folder.
    Merge(merge::MergeArgs),
    /// Write (and with --submit, submit) a sweep as a Slurm job array plus a merge job.
    Slurm(slurm::SlurmArgs),
    /// Redraw every figure of a sweep folder from its CSVs (SVG and PNG).
    Plot(plot::PlotArgs),
    /// Run the paper's five experiments, draw their figures and write REPORT.md.
    Reproduce(reproduce::ReproduceArgs),
    /// Fit the uncertain physics to the paper's numbers or the robot's trials (CMA-ES, resumable).
    Calibrate(calibrate::CalibrateArgs),
    /// The robot's servos: a virtual bus to rehearse on, scan, calibrate, run a scenario.
    Hardware(hardware::HardwareArgs),
    /// Check a controller configuration in simulation before it runs on the servos (PASS/FAIL).
    Validate(validate::ValidateArgs),
    /// Write the replay pages of a trial folder, a sweep folder (index.html) or a robot log.
    View(view::ViewArgs),
    /// List every scenario key (default, allowed values, doc); --markdown for docs/scenario-keys.md.
    Keys(keys::KeysArgs),
}

/// An error the user caused (bad input): exit code 2. Anything else exits with 1.
#[derive(Debug)]
pub struct UsageError(pub anyhow::Error);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#}", self.0)
    }
}

impl std::error::Error for UsageError {}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Run(args) => run::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Slurm(args) => slurm::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Calibrate(args) => calibrate::run(args),
        Command::Hardware(args) => hardware::run(args),
        Command::Validate(args) => validate::run(args),
        Command::View(args) => view::run(args),
        Command::Keys(args) => keys::run(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            if error.downcast_ref::<UsageError>().is_some() { ExitCode::from(2) } else { ExitCode::from(1) }
        }
    }
}
