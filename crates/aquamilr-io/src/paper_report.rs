//! `REPORT.md` of a reproduction: for each of the paper's experiments, its claims with the
//! paper's words beside the simulator's numbers, a verdict and its reason, and the figures.

use std::fmt::Write;
use std::path::Path;

use aquamilr_sweep::claims::{ClaimCheck, Verdict};

/// One experiment of the reproduction.
pub struct ExperimentReport {
    /// Sweep name (its folder).
    pub name: String,
    /// The sweep's description.
    pub description: String,
    /// Trials per configuration.
    pub trials: usize,
    /// Configurations.
    pub configurations: usize,
    /// The claims checked.
    pub checks: Vec<ClaimCheck>,
    /// Figure files (PNG), relative to the report.
    pub figures: Vec<String>,
}

/// What producing the results cost: the trials run by every execution that ran some (recorded
/// in each sweep folder's `sweep.json`), not only by the last one.
pub struct RunCost {
    /// Worker threads.
    pub jobs: usize,
    /// Trials run.
    pub trials: usize,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Simulated time, s.
    pub simulated_s: f64,
}

/// The claims as a previous model gave them, kept when its results went stale
/// (`previous.json` beside the report), to show what the model change moved.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PreviousClaims {
    /// That model's fingerprint.
    pub model_fingerprint: String,
    /// Its claims, in report order.
    pub checks: Vec<ClaimCheck>,
}

/// The file that keeps [`PreviousClaims`].
pub const PREVIOUS: &str = "previous.json";

/// The previous model's claims kept in `dir`, if any.
pub fn read_previous(dir: &Path) -> Option<PreviousClaims> {
    let text = std::fs::read_to_string(dir.join(PREVIOUS)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Keeps `previous` in `dir`.
pub fn write_previous(dir: &Path, previous: &PreviousClaims) -> Result<(), crate::IoError> {
    let text = serde_json::to_string_pretty(previous).expect("serializes") + "\n";
    crate::write_atomically(&dir.join(PREVIOUS), text.as_bytes())
}

fn escape(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The markdown text of the report; `previous`, if given, adds a table of every claim under
/// the previous model and this one.
pub fn report_markdown(
    experiments: &[ExperimentReport],
    cost: &RunCost,
    notes: &str,
    previous: Option<&PreviousClaims>,
) -> String {
    let mut out = String::new();
    let count = |v: Verdict| experiments.iter().flat_map(|e| &e.checks).filter(|c| c.verdict == v).count();
    let _ = writeln!(out, "# AquaMILR in simulation: the paper's claims, checked\n");
    let _ = writeln!(
        out,
        "Written by `aquamilr reproduce` (aquamilr {}, model fingerprint `{}`). Every number below comes from the sweep folders beside this file \
         (`<experiment>/summary.csv`, `trials.csv`, `survival.csv`); the figures are redrawn from them by `aquamilr plot`.\n",
        env!("CARGO_PKG_VERSION"),
        aquamilr_sim::MODEL_FINGERPRINT
    );
    let _ = writeln!(
        out,
        "**Verdicts:** {} reproduced, {} partly, {} not reproduced.\n",
        count(Verdict::Reproduced),
        count(Verdict::Partly),
        count(Verdict::NotReproduced)
    );
    let _ = writeln!(
        out,
        "**Cost:** {} trials on {} worker threads in {:.1} s of wall time: {:.1} trials/s, {:.0} simulated seconds per wall second.\n",
        cost.trials,
        cost.jobs,
        cost.wall_time_s,
        cost.trials as f64 / cost.wall_time_s,
        cost.simulated_s / cost.wall_time_s
    );
    if !notes.is_empty() {
        let _ = writeln!(out, "{notes}\n");
    }
    if let Some(previous) = previous {
        let _ = writeln!(
            out,
            "## Every claim, under the previous model (`{}`) and this one\n",
            previous.model_fingerprint
        );
        let _ = writeln!(
            out,
            "| experiment | the paper says | previous model | verdict | this model | verdict |\n| --- | --- | --- | --- | --- | --- |"
        );
        for check in experiments.iter().flat_map(|e| &e.checks) {
            let before =
                previous.checks.iter().find(|c| c.experiment == check.experiment && c.paper == check.paper);
            let (before_text, before_verdict) = before
                .map(|c| (escape(&c.simulator), c.verdict.word()))
                .unwrap_or(("(not checked)".into(), "-"));
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | **{}** |",
                check.experiment,
                escape(&check.paper),
                before_text,
                before_verdict,
                escape(&check.simulator),
                check.verdict.word()
            );
        }
        let _ = writeln!(out);
    }
    for experiment in experiments {
        let _ = writeln!(out, "## {}\n", experiment.name);
        let _ = writeln!(
            out,
            "{} ({} configurations, {} trials each.)\n",
            experiment.description, experiment.configurations, experiment.trials
        );
        let _ = writeln!(
            out,
            "| the paper says | the simulator gives | verdict | why |\n| --- | --- | --- | --- |"
        );
        for check in &experiment.checks {
            let _ = writeln!(
                out,
                "| {} | {} | **{}** | {} |",
                escape(&check.paper),
                escape(&check.simulator),
                check.verdict.word(),
                escape(&check.reason)
            );
        }
        let _ = writeln!(out);
        for figure in &experiment.figures {
            let _ = writeln!(out, "![{figure}]({figure})\n");
        }
    }
    out
}

/// Writes `REPORT.md` into `dir`.
pub fn write_report(dir: &Path, markdown: &str) -> Result<(), crate::IoError> {
    crate::write_atomically(&dir.join("REPORT.md"), markdown.as_bytes())
}
