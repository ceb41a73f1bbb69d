//! The scenario's keys: the catalogue of every key a scenario has (doc comment, default, range,
//! unit, whether a calibration may free it, the paper's symbol), read once from the settings'
//! own declarations, and the keys the paper's experiments vary.

use std::sync::{LazyLock, OnceLock};

use aquamilr_keys::{Key, KeyInfo, catalogue, schema_of};

use crate::scenario::Scenario;

/// Every key of a scenario, sorted.
pub fn scenario_keys() -> &'static [KeyInfo] {
    static KEYS: OnceLock<Vec<KeyInfo>> = OnceLock::new();
    KEYS.get_or_init(|| catalogue(&schema_of::<Scenario>()))
}

/// What the scenario declares of `key` (list indices ignored), if it has the key.
pub fn key_info(key: &Key) -> Option<&'static KeyInfo> {
    aquamilr_keys::find(scenario_keys(), key)
}

fn scenario_key(text: &str) -> Key {
    let key = Key::parse(text).expect("a scenario key");
    assert!(key_info(&key).is_some(), "{text} is not a scenario key");
    key
}

/// `compliance.g`: G.
pub static G: LazyLock<Key> = LazyLock::new(|| scenario_key("compliance.g"));
/// `compliance.feedback`: eq. 4's controller on or off.
pub static FEEDBACK: LazyLock<Key> = LazyLock::new(|| scenario_key("compliance.feedback"));
/// `gait.spatial_freq`: xi.
pub static XI: LazyLock<Key> = LazyLock::new(|| scenario_key("gait.spatial_freq"));
/// `gait.amplitude_deg`: A.
pub static AMPLITUDE: LazyLock<Key> = LazyLock::new(|| scenario_key("gait.amplitude_deg"));
/// `gait.temporal_freq_hz`: omega.
pub static OMEGA: LazyLock<Key> = LazyLock::new(|| scenario_key("gait.temporal_freq_hz"));

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_has_a_doc_and_every_number_a_default() {
        let keys = scenario_keys();
        assert!(keys.len() > 50, "{}", keys.len());
        for info in keys {
            assert!(!info.description.is_empty(), "{} has no doc comment", info.key);
            if info.numeric {
                assert!(info.default.is_some(), "{} has no default", info.key);
            }
        }
    }

    #[test]
    fn the_paper_symbols_name_their_keys() {
        assert_eq!(key_info(&G).unwrap().axis_name(), "G");
        assert_eq!(key_info(&XI).unwrap().axis_name(), "spatial frequency xi");
        assert_eq!(key_info(&AMPLITUDE).unwrap().axis_name(), "amplitude A (deg)");
        assert_eq!(key_info(&OMEGA).unwrap().axis_name(), "temporal frequency omega (Hz)");
        assert_eq!(key_info(&FEEDBACK).unwrap().axis_name(), "feedback controller");
    }

    #[test]
    fn calibration_may_free_physics_but_not_the_experiment_or_the_geometry() {
        let free = |text: &str| key_info(&Key::parse(text).unwrap()).unwrap().freeable();
        for key in
            ["lattice.friction", "fluid.drag_axial", "servo.no_load_speed_rpm", "lattice.perturbation_m"]
        {
            assert!(free(key), "{key}");
        }
        for key in [
            "compliance.g",
            "gait.temporal_freq_hz",
            "cable.lc_mm",
            "servo.pulley_radius_mm",
            "body.joint_range_deg",
            "trial.max_time_s",
            "sim.dt_s",
            "lattice.spacing_m",
            "lattice.seed",
            "control.rate_hz",
            "body.segment_mass_kg",
        ] {
            assert!(!free(key), "{key}");
        }
    }
}
