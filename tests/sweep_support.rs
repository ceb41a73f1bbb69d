//! Shared set-up for the sweep tests: a small sweep in a temporary folder and the binary's runs.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// A temporary folder with `sweep.json` (grid over G, `trials` trials of at most `max_time_s`)
/// and its base scenario.
pub fn small_sweep(trials: usize, max_time_s: f64) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("base.json"),
        serde_json::json!({"name": "base", "trial": {"max_time_s": max_time_s}}).to_string(),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("sweep.json"),
        serde_json::json!({
            "name": "small", "base": "base.json", "trials": trials, "seed": 9,
            "grid": {"compliance.g": [0.5, 1.0, 1.5]}
        })
        .to_string(),
    )
    .unwrap();
    dir
}

/// Runs `aquamilr` with `args` in `dir`.
pub fn aquamilr(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aquamilr")).args(args).current_dir(dir).output().unwrap()
}

/// The three sorted outputs of a sweep folder.
pub fn outputs(dir: &Path) -> Vec<(String, String)> {
    ["trials.csv", "summary.csv", "survival.csv"]
        .iter()
        .map(|name| {
            (
                name.to_string(),
                std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}")),
            )
        })
        .collect()
}
