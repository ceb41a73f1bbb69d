//! `sweep.json`: the sweep's name, its varied keys, its configurations and the base scenario.

use std::path::Path;

use serde_json::Value;

use crate::error::IoError;
use crate::scenario_file::read_json;

/// One varied key and its value in one configuration (JSON: a number, a boolean, ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The dotted scenario key, e.g. `compliance.g`.
    pub key: String,
    /// Its value.
    pub value: Value,
}

/// One configuration of the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Its index, which names `trajectories/config-<index>.csv`.
    pub index: usize,
    /// The varied keys' values, in the sweep's `varied_keys` order.
    pub settings: Vec<Setting>,
}

/// What the figures need of `sweep.json`.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepManifest {
    /// The sweep's name, for titles.
    pub name: String,
    /// The varied dotted keys, in order.
    pub varied_keys: Vec<String>,
    /// The configurations, sorted by index.
    pub configurations: Vec<Configuration>,
    /// Trials per configuration (0 when the file does not say).
    pub trials: u64,
    /// The scenario every configuration starts from.
    pub base_scenario: Value,
}

/// The settings of a configuration's `values`: an object by dotted key, or an array in
/// `varied_keys` order (missing values read as null).
fn settings_of(varied_keys: &[String], values: &Value) -> Vec<Setting> {
    varied_keys
        .iter()
        .enumerate()
        .map(|(k, key)| {
            let value = match values {
                Value::Array(list) => list.get(k).cloned().unwrap_or(Value::Null),
                object => object[key].clone(),
            };
            Setting { key: key.clone(), value }
        })
        .collect()
}

impl SweepManifest {
    /// Reads `sweep.json` at `path`.
    pub fn read(path: &Path) -> Result<Self, IoError> {
        Ok(Self::from_json(&read_json(path)?))
    }

    /// The manifest of a parsed `sweep.json`; missing fields read as empty.
    pub fn from_json(document: &Value) -> Self {
        let name = document["name"].as_str().unwrap_or("sweep").to_string();
        let varied_keys: Vec<String> = document["varied_keys"]
            .as_array()
            .map(|keys| keys.iter().filter_map(|k| k.as_str().map(str::to_string)).collect())
            .unwrap_or_default();
        let mut configurations: Vec<Configuration> = document["configurations"]
            .as_array()
            .map(|list| {
                list.iter()
                    .enumerate()
                    .map(|(position, entry)| Configuration {
                        index: entry["index"].as_u64().map_or(position, |i| i as usize),
                        settings: settings_of(&varied_keys, &entry["values"]),
                    })
                    .collect()
            })
            .unwrap_or_default();
        configurations.sort_by_key(|c| c.index);
        Self {
            name,
            varied_keys,
            configurations,
            trials: document["trials"].as_u64().unwrap_or(0),
            base_scenario: document["base_scenario"].clone(),
        }
    }

    /// The value of dotted `key` in `configuration`: its own setting, else the base scenario's
    /// (`Value::Null` when neither has it).
    pub fn value_of(&self, configuration: &Configuration, key: &str) -> Value {
        if let Some(setting) = configuration.settings.iter().find(|s| s.key == key && !s.value.is_null()) {
            return setting.value.clone();
        }
        key.split('.').fold(&self.base_scenario, |node, part| &node[part]).clone()
    }

    /// Whether `configuration` runs the feedback controller (`compliance.feedback` true).
    pub fn runs_feedback(&self, configuration: &Configuration) -> bool {
        self.value_of(configuration, "compliance.feedback") == Value::Bool(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn settings_follow_varied_keys_and_fall_back_to_the_base_scenario() {
        let manifest = SweepManifest::from_json(&json!({
            "name": "g_sweep",
            "varied_keys": ["compliance.feedback", "compliance.g"],
            "configurations": [
                {"index": 1, "values": {"compliance.g": 1.0, "compliance.feedback": true}},
                {"index": 0, "values": {"compliance.g": 0.0, "compliance.feedback": false}}
            ],
            "trials": 4,
            "base_scenario": {"compliance": {"feedback": false, "g": 1.0}, "gait": {"spatial_freq": 0.6}}
        }));
        assert_eq!(manifest.configurations[0].index, 0);
        assert_eq!(manifest.configurations[1].settings[0].value, json!(true));
        assert!(manifest.runs_feedback(&manifest.configurations[1]));
        assert!(!manifest.runs_feedback(&manifest.configurations[0]));
        assert_eq!(manifest.value_of(&manifest.configurations[0], "gait.spatial_freq"), json!(0.6));
        assert_eq!(manifest.value_of(&manifest.configurations[0], "gait.missing"), Value::Null);
    }

    #[test]
    fn values_may_also_be_listed_in_varied_key_order() {
        let manifest = SweepManifest::from_json(&json!({
            "varied_keys": ["compliance.g", "gait.spatial_freq"],
            "configurations": [{"index": 0, "values": [0.5, 0.9]}, {"index": 1, "values": [1.0]}]
        }));
        assert_eq!(manifest.name, "sweep");
        assert_eq!(manifest.configurations[0].settings[1].value, json!(0.9));
        assert_eq!(manifest.configurations[1].settings[1].value, Value::Null);
    }
}
