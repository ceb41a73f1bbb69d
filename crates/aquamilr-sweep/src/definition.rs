//! A sweep file, and the plan it expands to: every combination of the grid's values is one
//! configuration, each run `trials` times with its own derived seed.

use std::collections::BTreeMap;

use aquamilr_keys::Key;
use aquamilr_sim::{Scenario, ValidScenario};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::SweepError;
use crate::limits::{SHARDS, SWEEP_CONFIGURATIONS, SWEEP_TOTAL_TRIALS, SWEEP_TRIALS};

/// A sweep file: `{"name", "base", "trials", "seed", "set", "grid"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepDefinition {
    /// A name for reports.
    #[serde(default)]
    pub name: String,
    /// Free text: what the sweep is for.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The base scenario file, relative to the sweep file (or absolute).
    pub base: String,
    /// Trials per configuration, 1..=1,000,000 ([`crate::limits::SWEEP_TRIALS`]), and at most
    /// 1,000,000 in the whole sweep ([`crate::limits::SWEEP_TOTAL_TRIALS`]).
    pub trials: usize,
    /// The sweep seed every trial seed derives from.
    pub seed: u64,
    /// Fixed overrides applied to the base, by dotted key.
    #[serde(default)]
    pub set: BTreeMap<Key, Value>,
    /// The swept keys and their values (keys in sorted order, values in the file's order); at
    /// most 10,000 configurations ([`crate::limits::SWEEP_CONFIGURATIONS`]).
    #[serde(default)]
    pub grid: BTreeMap<Key, Vec<Value>>,
}

/// One combination of the grid's values.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Position in the plan (the last grid key varies fastest).
    pub index: usize,
    /// The grid's value for each varied key, in [`Plan::varied_keys`] order.
    pub values: Vec<Value>,
    /// The fully resolved scenario, checked.
    pub scenario: ValidScenario,
}

/// Shard `index` of `count`: a slice of a sweep's (configuration, trial) pairs, for running a
/// sweep on several machines (e.g. a Slurm job array, where `index` is `SLURM_ARRAY_TASK_ID`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// This shard, 0..count.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` (0 <= K < N).
    pub fn parse(text: &str) -> Result<Self, SweepError> {
        let fail = |message: String| SweepError::Definition { field: "--shard".into(), message };
        let (k, n) = text.split_once('/').ok_or_else(|| fail(format!("{text:?}: expected K/N, e.g. 0/4")))?;
        let index: usize =
            k.trim().parse().map_err(|_| fail(format!("{text:?}: K is not a whole number")))?;
        let count: usize =
            n.trim().parse().map_err(|_| fail(format!("{text:?}: N is not a whole number")))?;
        if count == 0 || index >= count {
            return Err(fail(format!("{text:?} is out of range: allowed K/N with 0 <= K < N")));
        }
        Self { index, count }.checked("--shard")
    }

    /// The shard if its count is within [`SHARDS`], else an error naming `field`.
    pub fn checked(self, field: &str) -> Result<Self, SweepError> {
        SHARDS.check(field, self.count as u64).map_err(|_| SweepError::Definition {
            field: field.into(),
            message: SHARDS.refusal(format!("{}/{} (N = {})", self.index, self.count, self.count)),
        })?;
        if self.index >= self.count {
            return Err(SweepError::Definition {
                field: field.into(),
                message: format!(
                    "{}/{} is out of range: allowed K/N with 0 <= K < N",
                    self.index, self.count
                ),
            });
        }
        Ok(self)
    }

    /// Whether the pair at position `position` of the (trial, configuration) order belongs here.
    /// Dealing the pairs round-robin in that order gives every shard (nearly) the same number of
    /// trials of every configuration, so shards take similar time whatever each costs.
    pub fn holds(&self, configurations: usize, configuration: usize, trial: usize) -> bool {
        (trial * configurations + configuration) % self.count == self.index
    }
}

/// A validated sweep: every configuration resolved before any trial runs.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The definition it came from (with any command-line trials and seed applied).
    pub definition: SweepDefinition,
    /// The resolved base scenario document (with `set` applied).
    pub base: Value,
    /// The varied keys, sorted.
    pub varied_keys: Vec<Key>,
    /// Every configuration.
    pub configurations: Vec<Configuration>,
    /// The slice of the sweep this plan runs (`None`: all of it).
    pub shard: Option<Shard>,
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of trial `trial` of configuration `configuration` under sweep seed `sweep_seed`:
/// `mix(mix(mix(sweep_seed) ^ configuration) ^ trial)` with SplitMix64's mixer. It depends on
/// nothing else (not on jobs, order or other configurations); keep it stable.
pub fn trial_seed(sweep_seed: u64, configuration: usize, trial: usize) -> u64 {
    mix(mix(mix(sweep_seed) ^ configuration as u64) ^ trial as u64)
}

/// `key = value, key = value` for messages and labels.
pub fn describe(keys: &[Key], values: &[Value]) -> String {
    if keys.is_empty() {
        return "(base)".into();
    }
    keys.iter().zip(values).map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ")
}

impl Plan {
    /// Expands `definition` over the resolved base scenario document `base`, validating every
    /// configuration's scenario.
    pub fn new(definition: SweepDefinition, mut base: Value) -> Result<Self, SweepError> {
        SWEEP_TRIALS.check("trials", definition.trials as u64)?;
        // Counted before anything is expanded: the product of the lists' lengths.
        let configurations = definition
            .grid
            .values()
            .fold(1u64, |product, values| product.saturating_mul(values.len().max(1) as u64));
        if configurations > SWEEP_CONFIGURATIONS.high {
            return Err(SweepError::Definition {
                field: "grid".into(),
                message: SWEEP_CONFIGURATIONS
                    .refusal(format!("{configurations} configurations (the product of its lists' lengths)")),
            });
        }
        let total = configurations.saturating_mul(definition.trials as u64);
        if total > SWEEP_TOTAL_TRIALS.high {
            return Err(SweepError::Definition {
                field: "trials".into(),
                message: SWEEP_TOTAL_TRIALS.refusal(format!(
                    "{} trials x {configurations} configurations = {total} trials",
                    definition.trials
                )),
            });
        }
        for (key, value) in &definition.set {
            key.set(&mut base, value.clone()).map_err(|e| SweepError::Definition {
                field: format!("set.{key}"),
                message: e.to_string(),
            })?;
        }
        let varied_keys: Vec<Key> = definition.grid.keys().cloned().collect();
        let mut combinations: Vec<Vec<Value>> = vec![vec![]];
        for key in &varied_keys {
            let values = &definition.grid[key];
            if values.is_empty() {
                return Err(SweepError::Definition {
                    field: format!("grid.{key}"),
                    message: "the value list is empty: give at least one value".into(),
                });
            }
            combinations = combinations
                .into_iter()
                .flat_map(|prefix| {
                    values.iter().map(move |value| {
                        let mut next = prefix.clone();
                        next.push(value.clone());
                        next
                    })
                })
                .collect();
        }
        let configurations = combinations
            .into_iter()
            .enumerate()
            .map(|(index, values)| {
                let mut document = base.clone();
                for (key, value) in varied_keys.iter().zip(&values) {
                    key.set(&mut document, value.clone()).map_err(|e| SweepError::Definition {
                        field: format!("grid.{key}"),
                        message: e.to_string(),
                    })?;
                }
                let scenario = Scenario::from_value(document).map_err(|error| SweepError::Configuration {
                    configuration: describe(&varied_keys, &values),
                    error,
                })?;
                Ok(Configuration { index, values, scenario })
            })
            .collect::<Result<Vec<_>, SweepError>>()?;
        Ok(Self { definition, base, varied_keys, configurations, shard: None })
    }

    /// Every (configuration, trial) pair of the whole sweep, in order.
    pub fn all_pairs(&self) -> Vec<(usize, usize)> {
        (0..self.configurations.len())
            .flat_map(|c| (0..self.definition.trials).map(move |t| (c, t)))
            .collect()
    }

    /// The pairs this plan runs: all of them, or its shard's.
    pub fn pairs(&self) -> Vec<(usize, usize)> {
        let configurations = self.configurations.len();
        self.all_pairs()
            .into_iter()
            .filter(|&(c, t)| self.shard.is_none_or(|shard| shard.holds(configurations, c, t)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn definition(grid: Value) -> SweepDefinition {
        serde_json::from_value(json!({"name": "t", "base": "b.json", "trials": 3, "seed": 5, "grid": grid}))
            .unwrap()
    }

    #[test]
    fn grid_expands_to_every_combination_last_key_fastest() {
        let plan = Plan::new(
            definition(json!({"compliance.g": [0, 1], "gait.spatial_freq": [0.3, 0.6, 0.9]})),
            json!({}),
        )
        .unwrap();
        assert_eq!(
            plan.varied_keys.iter().map(Key::to_string).collect::<Vec<_>>(),
            ["compliance.g", "gait.spatial_freq"]
        );
        assert_eq!(plan.configurations.len(), 6);
        assert_eq!(plan.configurations[1].values, [json!(0), json!(0.6)]);
        assert_eq!(plan.configurations[3].scenario.gait.spatial_freq, 0.3);
        assert_eq!(plan.configurations[3].scenario.compliance.g.per_joint(), [1.0; 5]);
        assert_eq!(plan.pairs().len(), 18);
    }

    #[test]
    fn shards_partition_the_pairs_and_balance_configurations() {
        let mut plan = Plan::new(definition(json!({"compliance.g": [0, 0.5, 1, 1.5]})), json!({})).unwrap();
        plan.definition.trials = 10;
        let all = plan.all_pairs();
        let mut seen = Vec::new();
        for index in 0..3 {
            plan.shard = Some(Shard { index, count: 3 });
            let pairs = plan.pairs();
            // 40 pairs over 3 shards: 13 or 14 each; each configuration 3 or 4 times.
            assert!((13..=14).contains(&pairs.len()), "{}", pairs.len());
            for c in 0..4 {
                let n = pairs.iter().filter(|p| p.0 == c).count();
                assert!((3..=4).contains(&n), "shard {index} config {c}: {n}");
            }
            seen.extend(pairs);
        }
        seen.sort();
        assert_eq!(seen, all);
    }

    #[test]
    fn shard_syntax_is_checked() {
        assert_eq!(Shard::parse("2/5").unwrap(), Shard { index: 2, count: 5 });
        for bad in ["5/5", "1", "a/3", "0/0", "-1/3", "0/10001", "0/18446744073709551615"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn seeds_depend_only_on_their_indices() {
        assert_eq!(trial_seed(1, 2, 3), trial_seed(1, 2, 3));
        let seeds: std::collections::BTreeSet<u64> =
            (0..10).flat_map(|c| (0..30).map(move |t| trial_seed(7, c, t))).collect();
        assert_eq!(seeds.len(), 300, "no collisions");
        assert_ne!(trial_seed(7, 0, 1), trial_seed(8, 0, 1));
    }

    #[test]
    fn bad_definitions_name_the_problem() {
        let error =
            Plan::new(definition(json!({"compliance.gg": [0, 1]})), json!({})).unwrap_err().to_string();
        assert!(error.contains("compliance.gg") && error.contains("unknown field"), "{error}");
        let error = Plan::new(definition(json!({"compliance.g": []})), json!({})).unwrap_err().to_string();
        assert!(error.contains("grid.compliance.g") && error.contains("empty"), "{error}");
        let mut zero = definition(json!({}));
        zero.trials = 0;
        assert!(Plan::new(zero, json!({})).unwrap_err().to_string().contains("trials"));
        let mut huge = definition(json!({}));
        huge.trials = usize::MAX;
        let error = Plan::new(huge, json!({})).unwrap_err().to_string();
        assert!(error.contains("trials") && error.contains("1..=1000000"), "{error}");
        let mut many = definition(json!({"compliance.g": [0, 1, 2, 3]}));
        many.trials = 300_000;
        let error = Plan::new(many, json!({})).unwrap_err().to_string();
        assert!(error.contains("300000 trials x 4 configurations = 1200000 trials"), "{error}");
        let values: Vec<Value> = (0..20).map(|k| json!(0.1 * k as f64)).collect();
        let wide = definition(json!({
            "compliance.g": values, "compliance.step": values, "compliance.hold_s": values, "gait.spatial_freq": values
        }));
        let error = Plan::new(wide, json!({})).unwrap_err().to_string();
        assert!(error.starts_with("grid: 160000 configurations"), "{error}");
        let error =
            Plan::new(definition(json!({"compliance.g": [0, -1]})), json!({})).unwrap_err().to_string();
        assert!(error.contains("compliance.g = -1") && error.contains("[0, 10]"), "{error}");
    }
}
