//! The typed result: one [`Check`] per judged figure, and the [`Validation`] they add up to.

use serde::{Deserialize, Serialize};

/// A check's verdict, in rising order of gravity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    /// Within the limit.
    Pass,
    /// The robot runs, but the figure says where to look.
    Warn,
    /// Past the limit: do not deploy.
    Fail,
}

impl Verdict {
    /// `PASS`, `WARN` or `FAIL`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Warn => "WARN",
            Verdict::Fail => "FAIL",
        }
    }

    /// PASS if `pass`, else FAIL.
    pub fn passing(pass: bool) -> Self {
        if pass { Verdict::Pass } else { Verdict::Fail }
    }
}

/// What a check judges. Each variant names the unit of [`Check::value`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// Peak reel-in speed asked of a cable carrying load, between changes of G; value in m/s.
    ReelInSpeed,
    /// Time the worst servo spends at stall; value: its share of the ticks (0..=1).
    PeakTorque,
    /// Time the worst servo spends at or above `threshold` of stall (one of eq. 4's thresholds);
    /// value: its share of the ticks (0..=1).
    TimeAbove {
        /// The threshold, fraction of stall torque.
        threshold: f64,
    },
    /// Trials that ended in an overload shutdown; value: their count.
    MotorFailures,
    /// G inside the range the controller is defined for; value: the highest G.
    GRange,
    /// Every goal converted to Goal Position inside the encoder range; value: the goal farthest
    /// outside it, ticks (0 when every goal fits).
    GoalPositions,
    /// The controller's own time per tick at the 99.9 % quantile; value in s.
    ComputeTime,
    /// Trials that ended jammed; value: their count.
    Jams,
    /// Trials that reached `trial.max_time_s` without traversing or jamming; value: their count.
    Timeouts,
    /// Joint ticks at which a feedback controller's G sat at eq. 4's ceiling; value: their share
    /// (0..=1).
    Saturation,
    /// Trials that traversed the lattice; value: their share (0..=1).
    Traversal,
    /// The traversal rate against the baseline's on the same seeds; value: the baseline's rate
    /// (0..=1).
    Baseline,
}

impl CheckKind {
    /// The check's name in the table (a threshold's is `time above 0.5 T`).
    pub fn name(self) -> String {
        match self {
            CheckKind::ReelInSpeed => "reel-in speed of a pulling cable".into(),
            CheckKind::PeakTorque => "peak servo torque".into(),
            CheckKind::TimeAbove { threshold } => format!("time above {threshold} T"),
            CheckKind::MotorFailures => "motor failures".into(),
            CheckKind::GRange => "G range".into(),
            CheckKind::GoalPositions => "goal positions".into(),
            CheckKind::ComputeTime => "controller compute time".into(),
            CheckKind::Jams => "jams".into(),
            CheckKind::Timeouts => "timeouts".into(),
            CheckKind::Saturation => "G at its ceiling".into(),
            CheckKind::Traversal => "traversal rate".into(),
            CheckKind::Baseline => "traversal against the baseline".into(),
        }
    }
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// What it judges.
    pub kind: CheckKind,
    /// Its name in the table, e.g. `time above 0.5 T`.
    pub name: String,
    /// The judged figure, in words with its units and where it happened.
    pub figure: String,
    /// The judged figure as a number, in the unit its [`CheckKind`] names.
    pub value: f64,
    /// The limit it is judged against, in words.
    pub limit: String,
    /// PASS, WARN or FAIL.
    pub verdict: Verdict,
    /// Why the verdict, in a sentence.
    pub reason: String,
}

impl Check {
    /// The check of `kind` (its name from the kind) with its figure, value, limit and
    /// `(verdict, reason)`.
    pub fn new(
        kind: CheckKind,
        figure: String,
        value: f64,
        limit: String,
        judged: (Verdict, String),
    ) -> Self {
        let (verdict, reason) = judged;
        Self { kind, name: kind.name(), figure, value, limit, verdict, reason }
    }
}

/// A check the validation did not make, and why (e.g. no baseline for a fixed-G controller).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Skipped {
    /// The check not made.
    pub kind: CheckKind,
    /// Its name in the table.
    pub name: String,
    /// Why it was not made.
    pub reason: String,
}

/// How many of a set of trials traversed, with the Wilson 95 % interval of the rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraversalRate {
    /// Trials that traversed.
    pub traversed: u64,
    /// Trials run.
    pub trials: u64,
    /// `traversed / trials`.
    pub rate: f64,
    /// Wilson 95 % interval of the rate, low end.
    pub low: f64,
    /// Wilson 95 % interval of the rate, high end.
    pub high: f64,
}

/// The typed result of a validation: every check, and the verdict they add up to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Validation {
    /// The scenario's name.
    pub scenario: String,
    /// The controller judged, in one line (gait, compliance, rate).
    pub controller: String,
    /// Seed of the first trial; trial k used seed `first_seed + k`.
    pub first_seed: u64,
    /// Simulated trials.
    pub trials: u64,
    /// The controller's traversal rate.
    pub traversal: TraversalRate,
    /// The baseline's traversal rate on the same seeds, if one was run.
    pub baseline: Option<TraversalRate>,
    /// Every check, in table order.
    pub checks: Vec<Check>,
    /// The checks not made, and why.
    pub skipped: Vec<Skipped>,
    /// The gravest verdict of any check: exit 0 unless FAIL.
    pub verdict: Verdict,
    /// The names of the checks that decided the verdict, in table order: the failing ones, or
    /// the warning ones, or (all passed) every check.
    pub deciding: Vec<String>,
}

/// The verdict of `checks` (the gravest) and the names of the checks that decided it.
pub(crate) fn decide(checks: &[Check]) -> (Verdict, Vec<String>) {
    let verdict = checks.iter().map(|check| check.verdict).max().unwrap_or(Verdict::Pass);
    let deciding =
        checks.iter().filter(|check| check.verdict == verdict).map(|check| check.name.clone()).collect();
    (verdict, deciding)
}

impl Validation {
    /// The first check of `kind`, if the validation made one.
    pub fn check(&self, kind: CheckKind) -> Option<&Check> {
        self.checks.iter().find(|check| check.kind == kind)
    }

    /// Whether the configuration may be deployed (no check failed).
    pub fn deployable(&self) -> bool {
        self.verdict != Verdict::Fail
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(name: &str, verdict: Verdict) -> Check {
        Check {
            kind: CheckKind::GRange,
            name: name.into(),
            figure: String::new(),
            value: 0.0,
            limit: String::new(),
            verdict,
            reason: String::new(),
        }
    }

    fn deciding(verdicts: &[Verdict]) -> (Verdict, Vec<String>) {
        let checks: Vec<Check> =
            verdicts.iter().enumerate().map(|(k, &v)| check(&format!("c{k}"), v)).collect();
        decide(&checks)
    }

    #[test]
    fn the_gravest_verdict_decides_and_its_checks_are_named() {
        use Verdict::*;
        assert_eq!(deciding(&[Pass, Pass]), (Pass, vec!["c0".into(), "c1".into()]));
        assert_eq!(deciding(&[Pass, Warn, Pass, Warn]), (Warn, vec!["c1".into(), "c3".into()]));
        assert_eq!(deciding(&[Warn, Fail, Pass, Fail]), (Fail, vec!["c1".into(), "c3".into()]));
    }
}
