//! Time-step convergence: the same trials, on the same seeds, at the scenario's step and at a
//! finer one, compared by what a sweep reports. Converged means the outcomes agree (the share
//! traversed, and the share of jams and motor failures, each lies inside the other step's
//! Wilson 95 % interval) and the mean load reading agrees within a tolerance, not only the mean
//! speed.

use std::convert::Infallible;

use aquamilr_sim::{Model, Outcome, Sink, TickRecord, ValidScenario, run_trial};
use rayon::prelude::*;

use crate::error::SweepError;
use crate::stats::{Z_95, mcnemar_exact, wilson_interval};

/// Shaft torque, as a fraction of stall torque, above which a tick counts as loaded (the
/// feedback controller's first threshold in the paper).
pub const LOADED_FRACTION: f64 = 0.3;

/// The mean load reading may move by this fraction of itself...
pub const LOAD_TOLERANCE: f64 = 0.10;

/// ...or by this much, whichever is larger: 0.01 of stall, ten of Present Load's 0.1 % units and
/// a thirtieth of the controller's first threshold. Means of a few thousandths are set by a
/// handful of stalls among thirty chaotic trials, and 10 % of them is below the register's
/// resolution.
pub const LOAD_FLOOR: f64 = 0.01;

/// What one trial contributes to an ensemble.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialLoads {
    /// How it ended.
    pub outcome: Outcome,
    /// Mean speed, m/s.
    pub mean_speed_m_s: f64,
    /// Mean over ticks and joints of the load the controller read (the larger of a joint's two
    /// servos), fraction of maximum.
    pub mean_load: f64,
    /// As `mean_load`, over the ticks in which no servo was at stall.
    pub mean_unstalled_load: f64,
    /// Ticks in which some servo's shaft torque was at least [`LOADED_FRACTION`] of stall.
    pub loaded_ticks: usize,
    /// Ticks.
    pub ticks: usize,
}

/// A sink that keeps only the load statistics of a trial.
struct LoadTally {
    stall_torque_nm: f64,
    load_sum: f64,
    load_count: usize,
    unstalled_sum: f64,
    unstalled_count: usize,
    loaded_ticks: usize,
    ticks: usize,
}

impl Sink for LoadTally {
    type Error = Infallible;

    fn record(&mut self, tick: &TickRecord) -> Result<bool, Infallible> {
        let largest = tick.shaft_torque_nm.iter().flat_map(|p| [p.left, p.right]).fold(0.0, f64::max);
        let stalled = largest >= aquamilr_sim::servo::STALL_FRACTION * self.stall_torque_nm;
        for joint in &tick.load {
            let load = joint.left.abs().max(joint.right.abs());
            self.load_sum += load;
            self.load_count += 1;
            if !stalled {
                self.unstalled_sum += load;
                self.unstalled_count += 1;
            }
        }
        if largest >= LOADED_FRACTION * self.stall_torque_nm {
            self.loaded_ticks += 1;
        }
        self.ticks += 1;
        Ok(true)
    }
}

/// Runs one trial of `model` with `seed` and tallies its loads.
pub fn trial_loads(model: &Model, seed: u64) -> Result<TrialLoads, SweepError> {
    let mut tally = LoadTally {
        stall_torque_nm: model.servo.stall_torque_nm,
        load_sum: 0.0,
        load_count: 0,
        unstalled_sum: 0.0,
        unstalled_count: 0,
        loaded_ticks: 0,
        ticks: 0,
    };
    let result = run_trial(model, seed, &mut tally).map_err(|error| SweepError::Trial {
        configuration: 0,
        trial: 0,
        seed,
        error,
    })?;
    Ok(TrialLoads {
        outcome: result.outcome,
        mean_speed_m_s: result.mean_speed_m_s,
        mean_load: tally.load_sum / tally.load_count.max(1) as f64,
        mean_unstalled_load: tally.unstalled_sum / tally.unstalled_count.max(1) as f64,
        loaded_ticks: tally.loaded_ticks,
        ticks: tally.ticks,
    })
}

/// An ensemble of trials of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Ensemble {
    /// The scenario's physics step, s.
    pub dt_s: f64,
    /// Every trial, in seed order.
    pub trials: Vec<TrialLoads>,
}

impl Ensemble {
    /// Runs `scenario` on every seed of `seeds`, in parallel on the current rayon pool.
    pub fn run(scenario: &ValidScenario, seeds: &[u64]) -> Result<Self, SweepError> {
        let model = Model::new(scenario);
        let trials = seeds
            .par_iter()
            .with_max_len(1)
            .map(|&seed| trial_loads(&model, seed))
            .collect::<Result<_, _>>()?;
        Ok(Self { dt_s: model.dt_s(), trials })
    }

    /// Trials.
    pub fn n(&self) -> usize {
        self.trials.len()
    }

    /// Count of each outcome, in [`Outcome::ALL`] order.
    pub fn counts(&self) -> [usize; 4] {
        Outcome::ALL.map(|outcome| self.trials.iter().filter(|t| t.outcome == outcome).count())
    }

    /// Mean over trials of the mean load reading.
    pub fn mean_load(&self) -> f64 {
        self.trials.iter().map(|t| t.mean_load).sum::<f64>() / self.n().max(1) as f64
    }

    /// Mean over trials of the mean load reading outside stalls.
    pub fn mean_unstalled_load(&self) -> f64 {
        self.trials.iter().map(|t| t.mean_unstalled_load).sum::<f64>() / self.n().max(1) as f64
    }

    /// Median over trials of the mean load reading.
    pub fn median_load(&self) -> f64 {
        crate::stats::median(&self.trials.iter().map(|t| t.mean_load).collect::<Vec<_>>())
    }

    /// Mean over trials of the mean speed, m/s.
    pub fn mean_speed_m_s(&self) -> f64 {
        self.trials.iter().map(|t| t.mean_speed_m_s).sum::<f64>() / self.n().max(1) as f64
    }

    /// Share of all ticks in which some servo was loaded to [`LOADED_FRACTION`] of stall.
    pub fn loaded_tick_share(&self) -> f64 {
        let ticks: usize = self.trials.iter().map(|t| t.ticks).sum();
        self.trials.iter().map(|t| t.loaded_ticks).sum::<usize>() as f64 / ticks.max(1) as f64
    }
}

/// One scenario at two steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// What the scenario is.
    pub label: String,
    /// At the scenario's own step.
    pub coarse: Ensemble,
    /// At the finer step.
    pub fine: Ensemble,
}

/// Whether `a` successes of `n` and `b` of `m` each lie inside the other's Wilson 95 % interval.
pub fn shares_agree(a: usize, n: usize, b: usize, m: usize) -> bool {
    let inside = |k: usize, total: usize, (low, high): (f64, f64)| {
        let share = k as f64 / total as f64;
        share >= low - 1e-12 && share <= high + 1e-12
    };
    inside(a, n, wilson_interval(b, m, Z_95)) && inside(b, m, wilson_interval(a, n, Z_95))
}

impl Comparison {
    /// Runs `scenario` on `seeds` at its step and at its step divided by `factor`.
    /// A step that does not divide the scenario's windows is refused, naming the key.
    pub fn run(
        label: &str,
        scenario: &ValidScenario,
        seeds: &[u64],
        factor: usize,
    ) -> Result<Self, SweepError> {
        let mut fine = scenario.scenario().clone();
        fine.sim.dt_s /= factor as f64;
        let fine = fine.validate().map_err(|error| SweepError::Configuration {
            configuration: format!("{label} at dt / {factor}"),
            error,
        })?;
        Ok(Self {
            label: label.to_string(),
            coarse: Ensemble::run(scenario, seeds)?,
            fine: Ensemble::run(&fine, seeds)?,
        })
    }

    /// Whether the outcomes agree within their Wilson intervals: the share traversed (a sweep's
    /// success rate) and the share of events (jams and motor failures, the survival curves'
    /// events), each at one step inside the other step's interval.
    pub fn outcomes_agree(&self) -> bool {
        let (coarse, fine) = (self.coarse.counts(), self.fine.counts());
        let (n, m) = (self.coarse.n(), self.fine.n());
        shares_agree(coarse[0], n, fine[0], m) && shares_agree(coarse[1] + coarse[2], n, fine[1] + fine[2], m)
    }

    /// The exact McNemar p-values of the share traversed and of the share of events (jams and
    /// motor failures), trial by trial on the same seeds at the two steps. The interval rule of
    /// [`Self::outcomes_agree`] flags chance differences often: chaotic trials that touch posts
    /// end independently of the step, and then about one case in five is flagged with nothing
    /// behind it (results/mechanisms/convergence/ladder/). A small p says the step moved the
    /// outcomes, not the sample.
    pub fn paired_p_values(&self) -> (f64, f64) {
        let test = |in_share: &dyn Fn(Outcome) -> bool| {
            let (mut b, mut c) = (0, 0);
            for (coarse, fine) in self.coarse.trials.iter().zip(&self.fine.trials) {
                match (in_share(coarse.outcome), in_share(fine.outcome)) {
                    (true, false) => b += 1,
                    (false, true) => c += 1,
                    _ => {}
                }
            }
            mcnemar_exact(b, c)
        };
        (test(&|o| o == Outcome::Traversed), test(&|o| matches!(o, Outcome::Jammed | Outcome::MotorFailure)))
    }

    /// Whether the mean load reading moved by at most [`LOAD_TOLERANCE`] of the larger, or
    /// [`LOAD_FLOOR`].
    pub fn loads_agree(&self) -> bool {
        let (coarse, fine) = (self.coarse.mean_load(), self.fine.mean_load());
        (coarse - fine).abs() <= (LOAD_TOLERANCE * coarse.abs().max(fine.abs())).max(LOAD_FLOOR)
    }

    /// Relative change of the mean load reading from the coarse to the fine step.
    pub fn load_change(&self) -> f64 {
        let (coarse, fine) = (self.coarse.mean_load(), self.fine.mean_load());
        if coarse == fine { 0.0 } else { (coarse - fine).abs() / fine.abs().max(coarse.abs()) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ensemble(outcomes: &[Outcome]) -> Ensemble {
        let trial = |outcome| TrialLoads {
            outcome,
            mean_speed_m_s: 0.0,
            mean_load: 0.0,
            mean_unstalled_load: 0.0,
            loaded_ticks: 0,
            ticks: 1,
        };
        Ensemble { dt_s: 0.005, trials: outcomes.iter().map(|&o| trial(o)).collect() }
    }

    #[test]
    fn the_paired_test_counts_only_trials_that_changed_and_pairs_them_by_seed() {
        use Outcome::{Jammed, MotorFailure, Timeout, Traversed};
        // Trial by trial: 5 traversals lost to motor failures, 1 jam that became a traversal,
        // 4 unchanged. Traversed: 5 against 1 discordant pairs, p = 2 (1 + 6) / 64.
        let coarse =
            [Traversed; 5].into_iter().chain([Jammed]).chain([Traversed, Timeout, MotorFailure, Jammed]);
        let fine = [MotorFailure; 5].into_iter().chain([Traversed]).chain([
            Traversed,
            Timeout,
            MotorFailure,
            Jammed,
        ]);
        let comparison = Comparison {
            label: "test".into(),
            coarse: ensemble(&coarse.collect::<Vec<_>>()),
            fine: ensemble(&fine.collect::<Vec<_>>()),
        };
        let (traversed, events) = comparison.paired_p_values();
        assert!((traversed - 14.0 / 64.0).abs() < 1e-15, "{traversed}");
        // Events (jams and motor failures): the same 5 against 1 the other way.
        assert!((events - 14.0 / 64.0).abs() < 1e-15, "{events}");
        // The same counts in another order are not the same pairs: 4 traversals at each step
        // but all in different trials is 4 against 4, no evidence of a change.
        let shifted = Comparison {
            label: "test".into(),
            coarse: ensemble(&[Traversed, Traversed, Traversed, Traversed, Jammed, Jammed, Jammed, Jammed]),
            fine: ensemble(&[Jammed, Jammed, Jammed, Jammed, Traversed, Traversed, Traversed, Traversed]),
        };
        assert_eq!(shifted.paired_p_values(), (1.0, 1.0));
        assert!(shifted.outcomes_agree());
    }

    #[test]
    fn equal_shares_agree_and_opposite_ones_do_not() {
        assert!(shares_agree(20, 30, 20, 30));
        assert!(shares_agree(20, 30, 23, 30));
        // Each share must lie inside the other's interval: 2/30 = 0.067 is inside 0/30's (0,
        // 0.114), but 0 is outside 2/30's (0.018, 0.213). The rule is strict at the edges.
        assert!(!shares_agree(0, 30, 2, 30));
        // 0 of 30 against 30 of 30: nowhere near.
        assert!(!shares_agree(0, 30, 30, 30));
        // 10/30 = 0.33 against 25/30 = 0.83: the intervals are (0.19, 0.51) and (0.66, 0.93).
        assert!(!shares_agree(10, 30, 25, 30));
        // 3/16 against 24/30, the feedback case.
        assert!(!shares_agree(3, 16, 24, 30));
    }
}
