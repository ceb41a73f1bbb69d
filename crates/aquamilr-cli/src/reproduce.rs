//! `aquamilr reproduce`: the paper's five experiments, their figures and REPORT.md.
//!
//! It runs what is stale: an experiment folder made by this model and complete is reused as it
//! is; one made by another model (its `definition.json` carries another model fingerprint) is
//! cleared and run again, and the claims it gave are kept in `previous.json` so REPORT.md can
//! show what the model change moved. The cost in REPORT.md is what producing the results took,
//! as each sweep folder records it, never the cost of a run that reused them.

use std::path::{Path, PathBuf};
use std::time::Instant;

use aquamilr_io::paper_report::{
    ExperimentReport, PreviousClaims, RunCost, read_previous, report_markdown, write_previous, write_report,
};
use aquamilr_io::sweep_files::{clear, is_stale, load_plan, read_journal};
use aquamilr_sweep::claims::{self, ClaimCheck, Finished};
use clap::Args;

use crate::UsageError;
use crate::sweep::{default_jobs, execute};

/// The experiments, in the paper's order, named as their sweep files.
pub const EXPERIMENTS: [&str; 5] = ["g_sweep", "xi_sweep", "amplitude_sweep", "omega_sweep", "controller"];

/// Arguments of `aquamilr reproduce`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// Trials per configuration.
    #[arg(long, default_value_t = 30)]
    trials: usize,
    /// Worker threads [default: every core].
    #[arg(long)]
    jobs: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "results/paper")]
    out: PathBuf,
    /// Folder of the sweep files.
    #[arg(long, default_value = "scenarios/sweeps")]
    sweeps: PathBuf,
}

fn check(name: &str, finished: &Finished) -> Vec<ClaimCheck> {
    match name {
        "g_sweep" => claims::g_sweep(finished),
        "xi_sweep" => claims::xi_sweep(finished),
        "amplitude_sweep" => claims::amplitude_sweep(finished),
        "omega_sweep" => claims::omega_sweep(finished),
        "controller" => claims::controller(finished),
        _ => Vec::new(),
    }
}

/// The PNG figures of a sweep folder, relative to `base`.
fn figures(dir: &Path, base: &Path) -> anyhow::Result<Vec<String>> {
    let written = crate::plot::plot(dir)?;
    Ok(written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .filter_map(|p| p.strip_prefix(base).ok().map(|r| r.to_string_lossy().into_owned()))
        .collect())
}

/// Runs the reproduction.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let jobs = args.jobs.unwrap_or_else(default_jobs);
    if jobs == 0 || args.trials == 0 {
        return Err(UsageError(anyhow::anyhow!("--jobs and --trials must be at least 1")).into());
    }
    // Every sweep is validated before any trial runs.
    let plans = EXPERIMENTS
        .iter()
        .map(|name| load_plan(&args.sweeps.join(format!("{name}.json")), Some(args.trials), None))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| UsageError(e.into()))?;
    let started = Instant::now();
    // Stale folders: keep what the previous model gave, then clear them.
    let mut previous: Option<PreviousClaims> = None;
    for (name, plan) in EXPERIMENTS.iter().zip(&plans) {
        let dir = args.out.join(name);
        if !is_stale(&dir).map_err(|e| UsageError(e.into()))? {
            continue;
        }
        let found = aquamilr_io::read_json(&dir.join(aquamilr_io::sweep_files::DEFINITION))
            .ok()
            .and_then(|definition| definition["model_fingerprint"].as_str().map(String::from))
            .unwrap_or_else(|| "none".into());
        let old = read_journal(&dir)?;
        let kept =
            previous.get_or_insert_with(|| PreviousClaims { model_fingerprint: found, checks: Vec::new() });
        if old.len() == plan.pairs().len() {
            kept.checks.extend(check(name, &Finished::new(plan, &old)));
        }
        eprintln!("{name}: the results in {} were made by another model: running it again", dir.display());
        clear(&dir)?;
    }
    if let Some(previous) = &previous {
        write_previous(&args.out, previous)?;
    }
    let (mut ran, mut cost) = (0, RunCost { jobs, trials: 0, wall_time_s: 0.0, simulated_s: 0.0 });
    let mut experiments = Vec::new();
    for (name, plan) in EXPERIMENTS.iter().zip(&plans) {
        let dir = args.out.join(name);
        let execution = execute(plan, &dir, jobs)?;
        ran += execution.ran;
        cost.trials += execution.cost.trials_run;
        cost.wall_time_s += execution.cost.wall_time_s;
        cost.simulated_s += execution.cost.simulated_s;
        cost.jobs = execution.cost.jobs.max(1);
        let finished = Finished::new(plan, &execution.records);
        experiments.push(ExperimentReport {
            name: name.to_string(),
            description: plan.definition.description.clone(),
            trials: plan.definition.trials,
            configurations: plan.configurations.len(),
            checks: check(name, &finished),
            figures: figures(&dir, &args.out)?,
        });
    }
    let notes = std::fs::read_to_string(args.sweeps.join("REPORT_NOTES.md")).unwrap_or_default();
    let previous = read_previous(&args.out);
    write_report(&args.out, &report_markdown(&experiments, &cost, notes.trim(), previous.as_ref()))?;
    let wall_s = started.elapsed().as_secs_f64();
    if ran == 0 {
        println!(
            "reproduced {} experiments: all up to date (model {}), no trial run; REPORT.md rewritten -> {}",
            experiments.len(),
            aquamilr_sim::MODEL_FINGERPRINT,
            args.out.join("REPORT.md").display()
        );
    } else {
        println!(
            "reproduced {} experiments: {ran} trials run in {wall_s:.1} s ({:.1} trials/s) -> {}",
            experiments.len(),
            ran as f64 / wall_s.max(1e-9),
            args.out.join("REPORT.md").display()
        );
    }
    Ok(())
}
