//! A calibration's files: the calibration file with its base scenarios and robot-trial folders
//! in; in the output folder, the calibration's identity (`definition.json`), the journal of
//! finished evaluations (`journal.jsonl`, one line each, flushed as each finishes) and, at the
//! end, `best.json`, `history.csv`, the objective figure and `report.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use aquamilr_sim::{Outcome, Scenario};
use aquamilr_sweep::calibration::{
    Calibration, CalibrationDefinition, CalibrationInputs, CalibrationRun, EvaluationRecord, RobotTrial,
    ShapeStats, TrackedHead, tracked_outcome,
};
use serde_json::Value;

use crate::CsvTable;
use crate::body_table::{table_shape, table_shape_until};
use crate::error::IoError;
use crate::jsonl::JsonLines;
use crate::scenario_file::{load_scenario, read_json};
use crate::sweep_files::{check_model, first_difference};
use crate::trial_output::write_atomically;

/// The journal of finished evaluations in a calibration folder.
pub const JOURNAL: &str = "journal.jsonl";
/// The calibration a folder belongs to.
pub const DEFINITION: &str = "definition.json";
/// A hardware run's head track in its trial folder: `t_s,head_x_m,head_y_m` (video tracking).
pub const HEAD_TRACKING: &str = "head_tracking.csv";

fn invalid(path: &Path, message: impl Into<String>) -> IoError {
    IoError::Calibration { path: path.to_path_buf(), message: message.into() }
}

fn scenario_document(path: &Path) -> Result<Value, IoError> {
    let loaded = load_scenario(path, &[])?;
    Ok(serde_json::to_value(&loaded.scenario).expect("a scenario always serializes"))
}

/// Reads a calibration file, loads its base scenarios and robot-trial folders (relative to the
/// file) and validates it all, before any trial runs; every error names the file and the key.
pub fn load_calibration(path: &Path) -> Result<Calibration, IoError> {
    let fail = |e: aquamilr_sweep::SweepError| invalid(path, e.to_string());
    let mut definition = CalibrationDefinition::from_value(read_json(path)?).map_err(fail)?;
    if definition.name.is_empty() {
        definition.name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    }
    let folder = path.parent().unwrap_or(Path::new("."));
    let base = scenario_document(&folder.join(&definition.base))
        .map_err(|e| invalid(path, format!("base = {:?}: {e}", definition.base)))?;
    let mut target_bases = BTreeMap::new();
    for name in definition.target_bases() {
        let document = scenario_document(&folder.join(&name))
            .map_err(|e| invalid(path, format!("a target's base = {name:?}: {e}")))?;
        target_bases.insert(name, document);
    }
    let mut robot_trials = BTreeMap::new();
    for name in definition.trial_folders() {
        let trials = read_robot_trials(&folder.join(&name))
            .map_err(|e| invalid(path, format!("a target's path = {name:?}: {e}")))?;
        robot_trials.insert(name, trials);
    }
    Calibration::new(definition, CalibrationInputs { base, target_bases, robot_trials }).map_err(fail)
}

/// The robot's trials in `dir`, one subfolder each, sorted by name: either a simulated
/// trial's `trial.json` and `trajectory.csv` (as `aquamilr run` writes them), or a hardware
/// run's `run.json` and `trajectory.csv` (as `aquamilr hardware run --log` writes them) with a
/// head track, [`HEAD_TRACKING`].
pub fn read_robot_trials(dir: &Path) -> Result<Vec<RobotTrial>, IoError> {
    let entries =
        std::fs::read_dir(dir).map_err(|reason| IoError::Read { path: dir.to_path_buf(), reason })?;
    let mut folders: Vec<PathBuf> = entries.flatten().map(|e| e.path()).filter(|p| p.is_dir()).collect();
    folders.sort();
    let mut trials = Vec::new();
    for folder in folders {
        let trial = if folder.join("trial.json").is_file() {
            read_simulated_trial(&folder)?
        } else if folder.join("run.json").is_file() {
            read_hardware_trial(&folder)?
        } else {
            return Err(invalid(
                &folder,
                "holds neither trial.json (aquamilr run) nor run.json (aquamilr hardware run)",
            ));
        };
        trials.push(trial);
    }
    if trials.is_empty() {
        return Err(invalid(dir, "holds no trial folder"));
    }
    Ok(trials)
}

fn label(folder: &Path) -> String {
    folder.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

fn resolved_scenario(path: &Path, document: &Value) -> Result<Value, IoError> {
    let scenario = Scenario::from_value(document.clone())
        .map_err(|reason| IoError::Scenario { path: path.to_path_buf(), reason })?;
    Ok(serde_json::to_value(&scenario).expect("a scenario always serializes"))
}

fn read_simulated_trial(folder: &Path) -> Result<RobotTrial, IoError> {
    let path = folder.join("trial.json");
    let report = read_json(&path)?;
    let number = |key: &str| {
        report[key].as_f64().ok_or_else(|| invalid(&path, format!("{key}: missing or not a number")))
    };
    let outcome = report["outcome"].as_str().and_then(Outcome::from_name).ok_or_else(|| {
        invalid(
            &path,
            format!("outcome: {} is not one of traversed, jammed, motor_failure, timeout", report["outcome"]),
        )
    })?;
    Ok(RobotTrial {
        label: label(folder),
        scenario: resolved_scenario(&path, &report["scenario"])?,
        outcome,
        distance_m: number("distance_m")?,
        duration_s: number("duration_s")?,
        mean_speed_m_s: number("mean_speed_m_s")?,
        shape: trajectory_shape(&folder.join("trajectory.csv"))?,
    })
}

fn read_hardware_trial(folder: &Path) -> Result<RobotTrial, IoError> {
    let path = folder.join("run.json");
    let run = read_json(&path)?;
    let mut document = resolved_scenario(&path, &run["scenario"])?;
    let mut scenario = Scenario::from_value(document.clone()).expect("just validated");
    let faulted = run["outcome"]["kind"] == "faulted";
    let overload = faulted && run["outcome"]["cause"].as_str().is_some_and(|c| c.contains("overload"));
    // A run cut short (`--duration`, stopped by hand at a tick, or a fault of the bus or the
    // host) is simulated for as long as it ran: a timeout then means the same for the robot and
    // the simulator. An overload is an outcome, a motor failure: those trials run the protocol.
    let ran_s = match run["outcome"]["kind"].as_str() {
        Some("stopped" | "log_failed") => {
            run["ticks_run"].as_f64().map(|ticks| ticks / scenario.control.rate_hz)
        }
        Some("faulted") if !overload => run["outcome"]["t_s"].as_f64(),
        _ => run["duration_s"].as_f64(),
    };
    if let Some(ran_s) = ran_s.filter(|&s| s > 0.0 && s < scenario.trial.max_time_s) {
        let mut shorter = scenario.into_scenario();
        shorter.trial.max_time_s = ran_s;
        scenario = shorter.validate().map_err(|reason| IoError::Scenario { path: path.clone(), reason })?;
        document = scenario.to_value();
    }
    let track_path = folder.join(HEAD_TRACKING);
    if !track_path.is_file() {
        return Err(invalid(
            folder,
            format!("a hardware run needs the head's track, {HEAD_TRACKING} (t_s,head_x_m,head_y_m)"),
        ));
    }
    let track = read_head_track(&track_path)?;
    let (outcome, distance_m, duration_s) =
        tracked_outcome(&track, &aquamilr_sim::TrialRules::of(&scenario), overload)
            .map_err(|message| invalid(&track_path, message))?;
    // The joint angles and G of the trial only: the track and the log share the run's clock.
    let end_t_s = track[0].t_s + duration_s;
    let shape = table_shape_until(&CsvTable::read(&folder.join("trajectory.csv"))?, end_t_s)?;
    Ok(RobotTrial {
        label: label(folder),
        scenario: document,
        outcome,
        distance_m,
        duration_s,
        mean_speed_m_s: if duration_s > 0.0 { distance_m / duration_s } else { 0.0 },
        shape,
    })
}

/// The joint angles and G of a `trajectory.csv` (the simulator's or the robot's).
pub fn trajectory_shape(path: &Path) -> Result<ShapeStats, IoError> {
    table_shape(&CsvTable::read(path)?)
}

/// A head track: `t_s,head_x_m,head_y_m`, one row per video frame.
pub fn read_head_track(path: &Path) -> Result<Vec<TrackedHead>, IoError> {
    let table = CsvTable::read(path)?;
    let (t, x, y) = (table.column("t_s")?, table.column("head_x_m")?, table.column("head_y_m")?);
    (0..table.len())
        .map(|row| {
            let sample = TrackedHead {
                t_s: table.number(row, t),
                x_m: table.number(row, x),
                y_m: table.number(row, y),
            };
            if sample.t_s.is_finite() && sample.x_m.is_finite() && sample.y_m.is_finite() {
                Ok(sample)
            } else {
                Err(invalid(path, format!("row {}: t_s, head_x_m and head_y_m must be numbers", row + 2)))
            }
        })
        .collect()
}

/// What identifies a calibration: its file, the resolved scenarios and robot trials, the free
/// ranges, the terms, the model fingerprint and the version.
pub fn identity(calibration: &Calibration) -> Value {
    serde_json::json!({
        "model_fingerprint": aquamilr_sim::MODEL_FINGERPRINT,
        "aquamilr_version": env!("CARGO_PKG_VERSION"),
        "definition": calibration.definition,
        "base_scenario": calibration.base,
        "free": calibration.free,
        "configurations": calibration.configurations,
        "terms": calibration.terms,
        "robot_trials": calibration.robot_trials,
    })
}

/// The journal of a calibration folder, open for appending.
pub struct CalibrationJournal {
    lines: JsonLines<EvaluationRecord>,
}

impl CalibrationJournal {
    /// Opens (or starts) the calibration folder `dir` for `calibration`: refuses a folder of
    /// another calibration or of another model, drops a torn last line, and returns the journal
    /// with the evaluations already finished.
    pub fn open(dir: &Path, calibration: &Calibration) -> Result<(Self, Vec<EvaluationRecord>), IoError> {
        std::fs::create_dir_all(dir).map_err(|reason| IoError::Write { path: dir.to_path_buf(), reason })?;
        let wanted = identity(calibration);
        let definition_path = dir.join(DEFINITION);
        if definition_path.exists() {
            let found = read_json(&definition_path)?;
            check_model(dir, &found)?;
            if found != wanted {
                return Err(invalid(
                    dir,
                    format!(
                        "this folder holds a different calibration ({}); results are never mixed: use another --out or delete the folder",
                        first_difference(&found, &wanted, "")
                    ),
                ));
            }
        } else {
            let text = serde_json::to_string_pretty(&wanted).expect("serializes") + "\n";
            write_atomically(&definition_path, text.as_bytes())?;
        }
        let (lines, records) = JsonLines::open(&dir.join(JOURNAL))?;
        Ok((Self { lines }, records))
    }

    /// Records a finished evaluation, flushed at once.
    pub fn append(&self, record: &EvaluationRecord) -> Result<(), IoError> {
        self.lines.append(record)
    }
}

/// `best.json`: the best parameters as a partial scenario (every other key at its default),
/// usable as a scenario file or a sweep's base; its description says where it came from.
pub fn best_json(calibration: &Calibration, run: &CalibrationRun) -> String {
    let best = run.best();
    let mut document = Calibration::overlay(&best.parameters);
    document["description"] = Value::String(format!(
        "Calibrated by aquamilr calibrate ({}): evaluation {} of {}, objective {}; the free parameters only, every other key at its default.",
        calibration.definition.name,
        best.evaluation,
        run.fit.len(),
        best.objective.map_or("not a number".into(), |o| format!("{o:.4}"))
    ));
    serde_json::to_string_pretty(&document).expect("serializes") + "\n"
}

/// `history.csv`: per fitted evaluation, the objective, the best so far, every free parameter
/// (columns by dotted key) and every fitted term's simulated value (`term_<k>`, k as report.md
/// numbers them).
pub fn history_csv(calibration: &Calibration, run: &CalibrationRun) -> Vec<u8> {
    let fitted: Vec<usize> =
        (0..calibration.terms.len()).filter(|&k| !calibration.terms[k].held_out).collect();
    let mut header = vec!["evaluation".to_string(), "objective".into(), "best_objective".into()];
    header.extend(calibration.free.iter().map(|p| p.key.to_string()));
    header.extend(fitted.iter().map(|k| format!("term_{k}")));
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(&header).expect("memory");
    let text = |value: Option<f64>| value.map(|v| v.to_string()).unwrap_or_default();
    let mut best = f64::INFINITY;
    for record in &run.fit {
        best = best.min(record.objective_or_infinite());
        let mut row = vec![
            record.evaluation.to_string(),
            text(record.objective),
            text(best.is_finite().then_some(best)),
        ];
        row.extend(calibration.free.iter().map(|p| record.parameters[&p.key].to_string()));
        row.extend(fitted.iter().map(|&k| text(record.term(k).and_then(|t| t.simulated))));
        writer.write_record(row).expect("memory");
    }
    writer.into_inner().expect("memory")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The head's track: `(t_s, head_x_m)` at y = 1 m.
    fn write_track(dir: &Path, samples: impl Iterator<Item = (f64, f64)>) {
        let rows: String = samples.map(|(t, x)| format!("{t},{x},1.0\n")).collect();
        std::fs::write(dir.join(HEAD_TRACKING), format!("t_s,head_x_m,head_y_m\n{rows}")).unwrap();
    }

    /// A robot log of `ticks` ticks 0.05 s apart, every joint at 10 deg, G = 10.
    fn write_log(dir: &Path, ticks: usize) {
        let joints = |name: &str| (1..=5).map(|j| format!("{name}_{j}")).collect::<Vec<_>>().join(",");
        let header =
            format!("t_s,{},{},{}\n", joints("alpha_deg"), joints("alpha_suggested_deg"), joints("g"));
        let rows: String =
            (0..ticks).map(|k| format!("{},{}\n", k as f64 * 0.05, ["10"; 15].join(","))).collect();
        std::fs::write(dir.join("trajectory.csv"), header + &rows).unwrap();
    }

    /// A hardware-run folder: `run.json` with `outcome` and the planned `duration_s`, a head
    /// track that stays in the region and moves for 8 s, and a one-tick log.
    fn hardware_run(dir: &Path, outcome: Value, duration_s: f64, ticks_run: u64) {
        let scenario = Scenario::from_value(serde_json::json!({})).expect("the defaults are valid");
        let run = serde_json::json!({
            "mode": "live", "outcome": outcome, "duration_s": duration_s, "ticks_run": ticks_run,
            "scenario": serde_json::to_value(&scenario).unwrap(),
        });
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("run.json"), run.to_string()).unwrap();
        write_track(dir, (0..=80).map(|k| (k as f64 * 0.1, 0.6 + 0.002 * k as f64)));
        write_log(dir, 1);
    }

    #[test]
    fn a_hardware_trial_counts_the_joints_up_to_its_tracked_end() {
        // The head leaves the region at 4 s; the log runs to 20 s.
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("run");
        hardware_run(&folder, serde_json::json!({"kind": "completed"}), 20.0, 400);
        write_track(&folder, (0..=20).map(|k| (k as f64, 1.0 + 0.3 * k as f64)));
        write_log(&folder, 401);
        let trial = &read_robot_trials(dir.path()).unwrap()[0];
        assert_eq!((trial.outcome, trial.duration_s), (Outcome::Traversed, 4.0));
        assert_eq!(trial.shape.angle_samples, 81 * 5, "ticks 0 to 4 s, five joints each");
    }

    fn max_time_s(trial: &RobotTrial) -> f64 {
        trial.scenario["trial"]["max_time_s"].as_f64().unwrap()
    }

    #[test]
    fn a_run_cut_short_is_simulated_for_as_long_as_it_ran() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        hardware_run(&root.join("a-duration"), serde_json::json!({"kind": "completed"}), 8.0, 160);
        hardware_run(
            &root.join("b-stopped"),
            serde_json::json!({"kind": "stopped", "tick": 100}),
            240.0,
            100,
        );
        let bus = serde_json::json!({"kind": "faulted", "t_s": 3.5, "cause": "servos [5] missed 10 consecutive reads"});
        hardware_run(&root.join("c-bus-fault"), bus, 240.0, 70);
        let overload = serde_json::json!({"kind": "faulted", "t_s": 3.5, "cause": "hardware error on servo 9: overload (0x20)"});
        hardware_run(&root.join("d-overload"), overload, 240.0, 70);
        hardware_run(&root.join("e-whole"), serde_json::json!({"kind": "completed"}), 240.0, 4800);
        let trials = read_robot_trials(root).unwrap();
        let lengths: Vec<f64> = trials.iter().map(max_time_s).collect();
        // --duration 8; stopped at tick 100 of a 20 Hz loop; a bus fault at 3.5 s; an overload
        // is a motor failure and runs the protocol; a whole run keeps it.
        assert_eq!(lengths, [8.0, 5.0, 3.5, 240.0, 240.0]);
        let outcomes: Vec<Outcome> = trials.iter().map(|t| t.outcome).collect();
        assert_eq!(
            outcomes,
            [Outcome::Timeout, Outcome::Timeout, Outcome::Timeout, Outcome::MotorFailure, Outcome::Timeout]
        );
    }
}
