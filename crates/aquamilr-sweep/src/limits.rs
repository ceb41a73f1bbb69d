//! The counts a sweep or a calibration may ask for, each bounded by what this kind of machine
//! holds and runs (2 cores, 24 GiB; about 30 trials a second of the paper's protocol): every
//! one allocates, and runs, per count, so a count past its bound would exhaust memory or never
//! finish. The sweep file's and the calibration file's keys and the command line's options are
//! checked against the same numbers, before anything is written.

use crate::error::SweepError;

/// The bound of one count: its allowed values `low..=high`, and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CountLimit {
    /// The least allowed.
    pub low: u64,
    /// The most allowed.
    pub high: u64,
    /// Why the bound is what it is.
    pub why: &'static str,
}

impl CountLimit {
    /// Refuses `value` outside the bound, naming `field` (a file's key, or an option).
    pub fn check(&self, field: &str, value: u64) -> Result<(), SweepError> {
        if (self.low..=self.high).contains(&value) {
            return Ok(());
        }
        Err(SweepError::Definition { field: field.into(), message: self.refusal(value) })
    }

    /// "N is out of range: allowed LOW..=HIGH (why)".
    pub fn refusal(&self, value: impl std::fmt::Display) -> String {
        format!("{value} is out of range: allowed {}..={} ({})", self.low, self.high, self.why)
    }
}

/// Trials per configuration of a sweep (`trials`, `--trials`).
pub const SWEEP_TRIALS: CountLimit =
    CountLimit { low: 1, high: 1_000_000, why: "a sweep holds at most 1,000,000 trials in all" };

/// Configurations of a sweep: the product of its grid's list lengths.
pub const SWEEP_CONFIGURATIONS: CountLimit = CountLimit {
    low: 1,
    high: 10_000,
    why: "each configuration is a validated scenario and a compiled model held in memory, and a row of definition.json",
};

/// Trials of a whole sweep: configurations x trials.
pub const SWEEP_TOTAL_TRIALS: CountLimit = CountLimit {
    low: 1,
    high: 1_000_000,
    why: "about 10 hours of a 2-core machine; its journal (~200 MiB), trials.csv (~100 MiB) and records are held and read whole",
};

/// Shards of a sweep (`--shard K/N`, `--shards N`).
pub const SHARDS: CountLimit = CountLimit {
    low: 1,
    high: 10_000,
    why: "one folder and one Slurm array task each; Slurm's own array limit is lower still by default",
};

/// Worker threads (`--jobs`, `--cpus-per-task`).
pub const JOBS: CountLimit = CountLimit {
    low: 1,
    high: 1024,
    why: "one thread and its stack each; more threads than cores only share them",
};

/// Simulated trials per configuration of a calibration, at every evaluation (`trials`).
pub const CALIBRATION_TRIALS: CountLimit = CountLimit {
    low: 1,
    high: 1000,
    why: "every evaluation runs them for every target configuration: 1000 trials of 7 configurations are about 4 minutes of a 2-core machine per evaluation",
};

/// Trials per lattice of a tuning, at every evaluation (`trials`) and for each controller
/// judged (`held_out.trials`).
pub const TUNING_TRIALS: CountLimit = CountLimit {
    low: 1,
    high: 1000,
    why: "every evaluation runs them on every lattice of the family: 1000 trials of 20 lattices are about 10 minutes of a 2-core machine per evaluation",
};

/// Lattices of a tuning's family (`lattices`).
pub const TUNING_LATTICES: CountLimit =
    CountLimit { low: 1, high: 20, why: "each is a compiled model simulated at every evaluation" };

/// Targets of a calibration (`targets`): each is a term of the objective and may add a
/// configuration simulated at every evaluation.
pub const CALIBRATION_TARGETS: CountLimit = CountLimit {
    low: 1,
    high: 1000,
    why: "each target is a term of the objective and may add a configuration simulated at every evaluation",
};

/// Fitted evaluations of a calibration (`--budget`).
pub const CALIBRATION_BUDGET: CountLimit = CountLimit {
    low: 1,
    high: 10_000,
    why: "the paper's calibration runs about 100 evaluations in 10 minutes; 10,000 are days",
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_out_of_bounds_is_refused_naming_the_field_and_the_bound() {
        assert!(SWEEP_TRIALS.check("trials", 1).is_ok());
        assert!(SWEEP_TRIALS.check("trials", 1_000_000).is_ok());
        let error = SWEEP_TRIALS.check("--trials", u64::MAX).unwrap_err().to_string();
        assert!(
            error.starts_with("--trials: 18446744073709551615 is out of range: allowed 1..=1000000"),
            "{error}"
        );
        assert!(JOBS.check("--jobs", 0).is_err());
    }
}
