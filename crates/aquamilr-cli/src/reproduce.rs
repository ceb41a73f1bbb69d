//! `aquamilr reproduce`: the paper's five experiments on the default model and, when there is
//! one, on the calibrated model; their figures and REPORT.md.
//!
//! It runs what is stale: an experiment folder made by this model and complete is reused as it
//! is; one made by another model (its `definition.json` carries another model fingerprint) is
//! cleared and run again, and the claims it gave are kept in `previous.json` so REPORT.md can
//! show what the model change moved. A calibrated experiment made with another calibrated
//! overlay is cleared and run again too. The cost in REPORT.md is what producing the results
//! took, as each sweep folder records it, never the cost of a run that reused them.

use std::path::{Path, PathBuf};
use std::time::Instant;

use aquamilr_files::body_table::sweep_body;
use aquamilr_files::sweep_files::{DEFINITION, clear, fingerprint, is_stale, load_plan, read_journal};
use aquamilr_keys::Key;
use aquamilr_report::paper_report::{
    Calibrated, CommandedShape, ExperimentReport, ModelReport, PreviousClaims, RunCost, read_previous,
    report_markdown, write_previous, write_report,
};
use aquamilr_sweep::calibration::{CalibrationDefinition, Target};
use aquamilr_sweep::claims::{self, ClaimCheck, Finished};
use aquamilr_sweep::{Plan, describe};
use clap::Args;
use serde_json::Value;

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
    /// Output folder (the calibrated model's experiments go to OUT/calibrated/).
    #[arg(long, default_value = "results/paper")]
    out: PathBuf,
    /// Folder of the sweep files.
    #[arg(long, default_value = "scenarios/sweeps")]
    sweeps: PathBuf,
    /// The calibrated model: a partial scenario (the best.json of `aquamilr calibrate`) whose
    /// keys are set in every experiment. Without this file only the default model runs.
    #[arg(long, default_value = "scenarios/calibrated.json")]
    calibrated: PathBuf,
    /// The calibration file the calibrated model came from: its targets say which experiments
    /// were fitted and which held out.
    #[arg(long, default_value = "scenarios/calibration/paper.json")]
    calibration: PathBuf,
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

/// `plan` with the calibrated overlay set on top of its own settings.
fn with_overlay(plan: &Plan, overlay: &[(Key, Value)], file: &Path) -> anyhow::Result<Plan> {
    let mut definition = plan.definition.clone();
    for (key, value) in overlay {
        if definition.grid.contains_key(key) {
            anyhow::bail!("{}: sets {key}, which the experiment {} varies", file.display(), definition.name);
        }
        definition.set.insert(key.clone(), value.clone());
    }
    Plan::new(definition, plan.base.clone()).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))
}

/// The experiments whose claims the calibration file fits (its paper targets not held out).
fn fitted_experiments(calibration: &Path) -> anyhow::Result<Vec<String>> {
    if !calibration.is_file() {
        return Ok(Vec::new());
    }
    // A calibration file that is there but cannot be read must not flag every claim held out.
    let document = aquamilr_files::read_json(calibration)?;
    let definition = CalibrationDefinition::from_value(document)
        .map_err(|e| anyhow::anyhow!("{}: {e}", calibration.display()))?;
    let mut fitted: Vec<String> = definition
        .targets
        .iter()
        .filter_map(|target| match target {
            Target::Paper(paper)
                if !definition.hold_out.contains(&paper.claim) && !paper.experiment.is_empty() =>
            {
                Some(paper.experiment.clone())
            }
            _ => None,
        })
        .collect();
    fitted.sort_by_key(|e| EXPERIMENTS.iter().position(|x| x == e));
    fitted.dedup();
    Ok(fitted)
}

/// Runs (what is stale of) one model's experiments into `dir`, adding to `cost` and `ran`.
fn run_model(
    dir: &Path,
    report_dir: &Path,
    plans: &[Plan],
    jobs: usize,
    cost: &mut RunCost,
    ran: &mut usize,
) -> anyhow::Result<ModelReport> {
    // Stale folders: keep what the previous model gave, then clear them.
    let mut previous: Option<PreviousClaims> = None;
    for (name, plan) in EXPERIMENTS.iter().zip(plans) {
        let folder = dir.join(name);
        if !is_stale(&folder).map_err(|e| UsageError(e.into()))? {
            let definition = folder.join(DEFINITION);
            if definition.exists() && aquamilr_files::read_json(&definition)? != fingerprint(plan) {
                eprintln!(
                    "{name}: {} holds another definition (another calibrated model?): running it again",
                    folder.display()
                );
                clear(&folder)?;
            }
            continue;
        }
        let found = aquamilr_files::read_json(&folder.join(DEFINITION))
            .ok()
            .and_then(|definition| definition["model_fingerprint"].as_str().map(String::from))
            .unwrap_or_else(|| "none".into());
        let old = read_journal(&folder)?;
        let kept =
            previous.get_or_insert_with(|| PreviousClaims { model_fingerprint: found, checks: Vec::new() });
        if old.len() == plan.pairs().len() {
            kept.checks.extend(check(name, &Finished::new(plan, &old)));
        }
        eprintln!("{name}: the results in {} were made by another model: running it again", folder.display());
        clear(&folder)?;
    }
    if let Some(previous) = &previous {
        std::fs::create_dir_all(dir)?;
        write_previous(dir, previous)?;
    }
    let mut experiments = Vec::new();
    for (name, plan) in EXPERIMENTS.iter().zip(plans) {
        let folder = dir.join(name);
        let execution = execute(plan, &folder, jobs)?;
        *ran += execution.ran;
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
            labels: plan.configurations.iter().map(|c| describe(&plan.varied_keys, &c.values)).collect(),
            checks: check(name, &finished),
            figures: figures(&folder, report_dir)?,
            body: sweep_body(&folder, plan)?,
            mean_speed_m_s: finished.summaries.iter().map(|s| s.speed_m_s.0).collect(),
            shape: CommandedShape::of(&plan.configurations[0].scenario),
        });
    }
    Ok(ModelReport { experiments, previous: read_previous(dir) })
}

/// Runs the reproduction.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let jobs = args.jobs.unwrap_or_else(default_jobs);
    if jobs == 0 || args.trials == 0 {
        return Err(UsageError(anyhow::anyhow!("--jobs and --trials must be at least 1")).into());
    }
    // Every sweep, and the calibrated overlay on each, is validated before any trial runs.
    let plans = EXPERIMENTS
        .iter()
        .map(|name| load_plan(&args.sweeps.join(format!("{name}.json")), Some(args.trials), None))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| UsageError(e.into()))?;
    let calibrated = if args.calibrated.is_file() {
        let document = aquamilr_files::read_json(&args.calibrated).map_err(|e| UsageError(e.into()))?;
        let overlay: Vec<(Key, Value)> = Key::leaves(&document)
            .into_iter()
            .filter(|(key, _)| !matches!(key.section(), Some("name" | "description")))
            .collect();
        let plans = plans
            .iter()
            .map(|plan| with_overlay(plan, &overlay, &args.calibrated))
            .collect::<anyhow::Result<Vec<_>>>()
            .map_err(UsageError)?;
        let about = Calibrated {
            file: args.calibrated.display().to_string(),
            overrides: overlay.iter().map(|(k, v)| format!("--set {k}={v}")).collect(),
            calibration: if args.calibration.is_file() {
                args.calibration.display().to_string()
            } else {
                String::new()
            },
            fitted_experiments: fitted_experiments(&args.calibration).map_err(UsageError)?,
            folder: "calibrated".into(),
        };
        Some((plans, about))
    } else {
        eprintln!("no calibrated model ({} is absent): the default model only", args.calibrated.display());
        None
    };
    let started = Instant::now();
    let (mut ran, mut cost) = (0, RunCost { jobs, trials: 0, wall_time_s: 0.0, simulated_s: 0.0 });
    let default = run_model(&args.out, &args.out, &plans, jobs, &mut cost, &mut ran)?;
    let calibrated = match calibrated {
        Some((plans, about)) => {
            let folder = args.out.join(&about.folder);
            Some((run_model(&folder, &args.out, &plans, jobs, &mut cost, &mut ran)?, about))
        }
        None => None,
    };
    let notes = std::fs::read_to_string(args.sweeps.join("REPORT_NOTES.md")).unwrap_or_default();
    let markdown = report_markdown(&default, calibrated.as_ref().map(|(m, a)| (m, a)), &cost, notes.trim());
    write_report(&args.out, &markdown)?;
    let wall_s = started.elapsed().as_secs_f64();
    let models =
        if calibrated.is_some() { "the default and the calibrated model" } else { "the default model" };
    if ran == 0 {
        println!(
            "reproduced {} experiments on {models}: all up to date (model {}), no trial run; REPORT.md rewritten -> {}",
            default.experiments.len(),
            aquamilr_sim::MODEL_FINGERPRINT,
            args.out.join("REPORT.md").display()
        );
    } else {
        println!(
            "reproduced {} experiments on {models}: {ran} trials run in {wall_s:.1} s ({:.1} trials/s) -> {}",
            default.experiments.len(),
            ran as f64 / wall_s.max(1e-9),
            args.out.join("REPORT.md").display()
        );
    }
    Ok(())
}
