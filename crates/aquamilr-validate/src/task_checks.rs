//! The checks that the controller does its job, on the same seeds as the servo checks: how the
//! trials ended (traversed, jammed, timed out), the traversal rate against a baseline's, and
//! whether a feedback controller's G is pinned at its ceiling.

use aquamilr_control::JOINT_COUNT;
use aquamilr_sim::{Outcome, TrialResult};
use aquamilr_sweep::stats::{Z_95, wilson_interval};

use crate::check::{Check, CheckKind, TraversalRate, Verdict};
use crate::figures::{Figures, Spec};

/// The share of trials ending jammed (or timed out) above which validate warns: the robot
/// gets stuck (or fails to get through in time) more often than not. Every trial ending that
/// way is a FAIL.
pub const ENDING_WARN_SHARE: f64 = 0.5;

/// How many of `results` ended in `outcome`.
pub(crate) fn count(results: &[TrialResult], outcome: Outcome) -> usize {
    results.iter().filter(|result| result.outcome == outcome).count()
}

/// Every outcome that happened, with its count: `16 traversed, 1 jammed, 3 motor_failure`.
pub(crate) fn outcome_counts(results: &[TrialResult]) -> String {
    let outcomes: Vec<String> = Outcome::ALL
        .iter()
        .filter(|&&outcome| count(results, outcome) > 0)
        .map(|&outcome| format!("{} {}", count(results, outcome), outcome.name()))
        .collect();
    outcomes.join(", ")
}

/// The traversal rate of `results` with its Wilson 95 % interval.
pub(crate) fn traversal_rate(results: &[TrialResult]) -> TraversalRate {
    let (traversed, trials) = (count(results, Outcome::Traversed), results.len());
    let (low, high) = wilson_interval(traversed, trials, Z_95);
    TraversalRate {
        traversed: traversed as u64,
        trials: trials as u64,
        rate: traversed as f64 / trials.max(1) as f64,
        low,
        high,
    }
}

/// `80 % (58..92 %)`: the rate and its Wilson 95 % interval.
fn rate_text(rate: &TraversalRate) -> String {
    format!("{:.0} % ({:.0}..{:.0} %)", 100.0 * rate.rate, 100.0 * rate.low, 100.0 * rate.high)
}

/// The task itself: a controller under which no trial gets through the lattice fails.
pub(crate) fn traversal(rate: &TraversalRate) -> Check {
    Check::new(
        CheckKind::Traversal,
        format!(
            "{} of {} trials = {:.0} %; Wilson 95 % {:.0}..{:.0} %",
            rate.traversed,
            rate.trials,
            100.0 * rate.rate,
            100.0 * rate.low,
            100.0 * rate.high
        ),
        rate.rate,
        ">= 1 trial traverses".into(),
        if rate.traversed > 0 {
            (Verdict::Pass, "the robot gets through the lattice".into())
        } else {
            (Verdict::Fail, "no trial traversed: the controller does not get the robot through".into())
        },
    )
}

/// The price of the controller: a feedback controller whose traversal rate is clearly below
/// the open-loop gait's at its base G (its interval wholly below the baseline's) fails.
pub(crate) fn against_baseline(rate: &TraversalRate, baseline: &TraversalRate, base_g: &str) -> Check {
    let worse = rate.high < baseline.low;
    Check::new(
        CheckKind::Baseline,
        format!("{} vs {} at fixed G {base_g}", rate_text(rate), rate_text(baseline)),
        baseline.rate,
        "interval not wholly below the baseline's".into(),
        if worse {
            (
                Verdict::Fail,
                format!("clearly worse than fixed G {base_g}: its interval lies wholly below the baseline's"),
            )
        } else {
            (Verdict::Pass, format!("not clearly worse than fixed G {base_g}"))
        },
    )
}

/// The share of joint ticks a feedback controller's G spends at eq. 4's ceiling (each joint's
/// base plus a step per threshold), beside the range G took: above `limit` the controller is
/// pinned at its maximum and is no controller.
pub(crate) fn saturation(figures: &Figures, spec: &Spec, limit: f64) -> Check {
    let share = figures.joint_ticks_at_g_ceiling as f64 / (figures.ticks * JOINT_COUNT).max(1) as f64;
    let ceiling = spec.g_ceiling;
    let ceiling_text = if ceiling.iter().all(|&g| g == ceiling[0]) {
        format!("{}", ceiling[0])
    } else {
        format!("{ceiling:?}")
    };
    Check::new(
        CheckKind::Saturation,
        format!(
            "{:.0} % of joint ticks at {ceiling_text}; G {}..{}",
            100.0 * share,
            figures.g_lowest,
            figures.g_highest
        ),
        share,
        format!("<= {:.0} % of joint ticks", 100.0 * limit),
        if share <= limit {
            (Verdict::Pass, "G moves below its ceiling".into())
        } else {
            (
                Verdict::Fail,
                "G is pinned at its ceiling: a controller at its maximum is not a controller".into(),
            )
        },
    )
}

/// Trials ending `outcome` (jammed or timed out) without the task done: every trial so is a
/// FAIL, more than [`ENDING_WARN_SHARE`] of them a WARN.
pub(crate) fn ending(results: &[TrialResult], kind: CheckKind) -> Check {
    let (outcome, every, many) = match kind {
        CheckKind::Jams => (
            Outcome::Jammed,
            "every trial jammed: the robot gets stuck among the posts",
            "more than half the trials jammed: the robot gets stuck more often than not",
        ),
        _ => (
            Outcome::Timeout,
            "every trial timed out: the robot never got through within trial.max_time_s",
            "more than half the trials timed out: the robot rarely gets through in time",
        ),
    };
    let (ended, trials) = (count(results, outcome), results.len());
    let share = ended as f64 / trials.max(1) as f64;
    let judged = if ended == trials {
        (Verdict::Fail, every.to_string())
    } else if share > ENDING_WARN_SHARE {
        (Verdict::Warn, many.to_string())
    } else {
        (Verdict::Pass, format!("{} in at most half the trials", outcome.name()))
    };
    Check::new(
        kind,
        format!("{ended} of {trials} trials"),
        ended as f64,
        format!("WARN above {:.0} % of trials, FAIL if every trial", 100.0 * ENDING_WARN_SHARE),
        judged,
    )
}
