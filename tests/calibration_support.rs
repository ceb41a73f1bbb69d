//! Shared set-up for the calibration tests: small calibrations in a temporary folder (open
//! water or a small lattice, short trials), synthetic robot trials made with `aquamilr run`,
//! and the binary.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

use serde_json::{Value, json};

/// Runs `aquamilr` with `args` in `dir`.
pub fn aquamilr(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aquamilr")).args(args).current_dir(dir).output().unwrap()
}

/// Writes `value` as JSON to `dir/name`.
pub fn write(dir: &Path, name: &str, value: &Value) {
    std::fs::write(dir.join(name), serde_json::to_string_pretty(value).unwrap()).unwrap();
}

/// Open water at 0.15 Hz, 14 s trials: fast enough to lag the servos, so the amplitude the body
/// holds depends on their speed and the speed on the axial drag.
pub fn open_water() -> Value {
    json!({
        "name": "water",
        "gait": {"temporal_freq_hz": 0.15},
        "lattice": {"layout": "none", "region_m": [6.0, 6.0]},
        "trial": {"max_time_s": 14, "start_margin_m": 2.5}
    })
}

/// A small lattice at 0.1 Hz, 10 s trials: trials differ from seed to seed.
pub fn small_lattice() -> Value {
    json!({
        "name": "lattice",
        "gait": {"temporal_freq_hz": 0.1},
        "trial": {"max_time_s": 10}
    })
}

/// Simulated "robot" trials of `scenario` (a file in `dir`) at seeds 1..=`count`, with the
/// overrides `sets`, into `dir/robot/trial-<seed>`, as `aquamilr run` writes them.
pub fn robot_trials(dir: &Path, scenario: &str, count: u64, sets: &[&str]) {
    for seed in 1..=count {
        let seed_text = seed.to_string();
        let out = format!("robot/trial-{seed}");
        let mut args = vec!["run", scenario, "--seed", seed_text.as_str(), "--out", out.as_str()];
        for set in sets {
            args.extend(["--set", set]);
        }
        let output = aquamilr(&args, dir);
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    }
}

/// A calibration of the small lattice with two paper targets on two configurations and one
/// free parameter: for the resume and thread-count tests.
pub fn lattice_calibration(dir: &Path) {
    write(dir, "lattice.json", &small_lattice());
    write(
        dir,
        "calibration.json",
        &json!({
            "name": "small", "base": "lattice.json", "seed": 3, "trials": 3,
            "free": {"lattice.friction": [0.1, 0.65], "fluid.drag_axial": [0.03, 0.5]},
            "targets": [
                {"claim": "fast at G = 1", "set": {"compliance.g": 1.0}, "measure": "mean_speed_m_s",
                 "value": 0.04, "tolerance": 0.005, "source": "a test"},
                {"claim": "slower at G = 0.5", "set": {"compliance.g": 0.5}, "measure": "mean_distance_m",
                 "value": 0.2, "tolerance": 0.05, "side": "at_most", "source": "a test"}
            ]
        }),
    );
}
