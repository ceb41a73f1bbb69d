//! A sweep's files: the sweep file and its base scenario in; in the output folder, the
//! definition fingerprint, the journal of finished trials (appended and flushed as each
//! finishes, so nothing finished is lost), the trajectories kept for figures, and, when the
//! sweep is complete, trials.csv, summary.csv, survival.csv and sweep.json.

use std::path::{Path, PathBuf};

use aquamilr_sim::{Outcome, TickRecord};
use aquamilr_sweep::{Plan, SweepDefinition, TrialRecord, record, stats::SurvivalPoint};
use serde_json::Value;

use crate::error::IoError;
use crate::jsonl::JsonLines;
use crate::scenario_file::{load_scenario, read_json};
use crate::trajectory;
use crate::trial_output::write_atomically;

/// The journal of finished trials in a sweep folder.
pub const JOURNAL: &str = "journal.jsonl";
/// The definition a sweep folder belongs to.
pub const DEFINITION: &str = "definition.json";

/// Reads a sweep file, applies `trials` and `seed` from the command line, loads its base
/// scenario (relative to the sweep file) and expands the plan, validating every configuration
/// before any trial runs.
pub fn load_plan(path: &Path, trials: Option<usize>, seed: Option<u64>) -> Result<Plan, IoError> {
    let document = read_json(path)?;
    let invalid = |message: String| IoError::Sweep { path: path.to_path_buf(), message };
    let mut definition: SweepDefinition = serde_path_to_json(document).map_err(invalid)?;
    if definition.name.is_empty() {
        definition.name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    }
    if let Some(trials) = trials {
        definition.trials = trials;
    }
    if let Some(seed) = seed {
        definition.seed = seed;
    }
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&definition.base);
    let base =
        load_scenario(&base_path, &[]).map_err(|e| invalid(format!("base = {:?}: {e}", definition.base)))?;
    let base_document = serde_json::to_value(&base.scenario).expect("a scenario always serializes");
    Plan::new(definition, base_document).map_err(|e| invalid(e.to_string()))
}

fn serde_path_to_json(document: Value) -> Result<SweepDefinition, String> {
    serde_path_to_error::deserialize(document).map_err(|error| {
        let key = error.path().to_string();
        format!("{key}: {}", error.into_inner())
    })
}

/// What identifies a sweep: the definition, every resolved configuration, the version and the
/// model fingerprint.
pub fn fingerprint(plan: &Plan) -> Value {
    serde_json::json!({
        "model_fingerprint": aquamilr_sim::MODEL_FINGERPRINT,
        "definition": plan.definition,
        "base_scenario": plan.base,
        "varied_keys": plan.varied_keys,
        "configurations": plan.configurations.iter().map(|c| serde_json::json!({"index": c.index, "values": c.values})).collect::<Vec<_>>(),
        "aquamilr_version": env!("CARGO_PKG_VERSION"),
        "shard": plan.shard,
    })
}

/// Refuses the folder `dir` whose stored definition was made by another model.
pub(crate) fn check_model(dir: &Path, stored: &Value) -> Result<(), IoError> {
    let found = stored["model_fingerprint"].as_str().unwrap_or("none");
    if found == aquamilr_sim::MODEL_FINGERPRINT {
        Ok(())
    } else {
        Err(IoError::StaleModel {
            path: dir.to_path_buf(),
            found: found.to_string(),
            current: aquamilr_sim::MODEL_FINGERPRINT.to_string(),
        })
    }
}

/// Whether the sweep folder `dir` holds trials of another model (false for a folder that is
/// not a sweep folder yet).
pub fn is_stale(dir: &Path) -> Result<bool, IoError> {
    let path = dir.join(DEFINITION);
    if !path.exists() {
        return Ok(false);
    }
    Ok(matches!(check_model(dir, &read_json(&path)?), Err(IoError::StaleModel { .. })))
}

/// The files a sweep folder holds (the definition, the journal, the outputs, the trajectories and
/// the figures): what [`clear`] removes.
fn sweep_file(path: &Path) -> bool {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    [DEFINITION, JOURNAL, "trials.csv", "summary.csv", "survival.csv", "sweep.json"].contains(&name.as_str())
        || path.extension().is_some_and(|e| e == "svg" || e == "png")
}

/// Removes a sweep folder's files (and its trajectories), leaving anything else in it: the
/// way to rerun a stale sweep in place.
pub fn clear(dir: &Path) -> Result<(), IoError> {
    let write_error = |reason| IoError::Write { path: dir.to_path_buf(), reason };
    let trajectories = dir.join("trajectories");
    if trajectories.exists() {
        std::fs::remove_dir_all(&trajectories).map_err(write_error)?;
    }
    for entry in std::fs::read_dir(dir).map_err(write_error)?.flatten() {
        let path = entry.path();
        if path.is_file() && sweep_file(&path) {
            std::fs::remove_file(&path).map_err(write_error)?;
        }
    }
    Ok(())
}

/// The plan a sweep folder was made by, rebuilt from its `definition.json`.
pub fn folder_plan(dir: &Path) -> Result<Plan, IoError> {
    let path = dir.join(DEFINITION);
    if !path.exists() {
        return Err(IoError::Sweep {
            path: dir.to_path_buf(),
            message: "not a sweep folder: it has no definition.json".into(),
        });
    }
    let stored = read_json(&path)?;
    check_model(dir, &stored)?;
    let invalid = |message: String| IoError::Sweep { path: path.clone(), message };
    let definition: SweepDefinition =
        serde_path_to_json(stored["definition"].clone()).map_err(|e| invalid(format!("definition: {e}")))?;
    let mut plan =
        Plan::new(definition, stored["base_scenario"].clone()).map_err(|e| invalid(e.to_string()))?;
    plan.shard =
        serde_json::from_value(stored["shard"].clone()).map_err(|e| invalid(format!("shard: {e}")))?;
    if fingerprint(&plan) != stored {
        return Err(invalid(
            "it does not match what this aquamilr version makes of its definition (another version?)".into(),
        ));
    }
    Ok(plan)
}

/// The plan recorded in a finished sweep folder's `sweep.json`: its definition expanded over
/// its resolved base scenario, for reading the folder back. Unlike [`folder_plan`] it does not
/// ask that this aquamilr version would make the same sweep of it.
pub fn sweep_json_plan(dir: &Path) -> Result<Plan, IoError> {
    let path = dir.join("sweep.json");
    let stored = read_json(&path)?;
    let invalid = |message: String| IoError::Sweep { path: path.clone(), message };
    let definition: SweepDefinition =
        serde_path_to_json(stored["definition"].clone()).map_err(|e| invalid(format!("definition: {e}")))?;
    Plan::new(definition, stored["base_scenario"].clone()).map_err(|e| invalid(e.to_string()))
}

/// The finished trials journalled in `dir` (complete lines only), sorted.
pub fn read_journal(dir: &Path) -> Result<Vec<TrialRecord>, IoError> {
    let mut records = JsonLines::<TrialRecord>::read(&dir.join(JOURNAL))?;
    records.sort_by_key(|r| (r.configuration, r.trial));
    records.dedup_by_key(|r| (r.configuration, r.trial));
    Ok(records)
}

/// Merges finished shard folders of one sweep into `out`, whose trials.csv, summary.csv and
/// survival.csv are then those of the same sweep run on one machine. Refuses, naming the
/// problem, folders of different sweeps, a duplicated or a missing shard, or an unfinished one.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Plan, Vec<TrialRecord>), IoError> {
    let refuse = |message: String| IoError::Sweep { path: out.to_path_buf(), message };
    if dirs.is_empty() {
        return Err(refuse("no shard folders given".into()));
    }
    let mut shards: Vec<(PathBuf, Plan)> = Vec::new();
    for dir in dirs {
        let plan = folder_plan(dir)?;
        if plan.shard.is_none() {
            return Err(refuse(format!(
                "{} is not a shard folder (it was run without --shard)",
                dir.display()
            )));
        }
        shards.push((dir.clone(), plan));
    }
    let whole = |plan: &Plan| {
        let mut value = fingerprint(plan);
        value["shard"] = Value::Null;
        value
    };
    let reference = whole(&shards[0].1);
    for (dir, plan) in &shards[1..] {
        if whole(plan) != reference {
            return Err(refuse(format!(
                "{} and {} hold different sweeps ({})",
                shards[0].0.display(),
                dir.display(),
                first_difference(&whole(plan), &reference, "")
            )));
        }
    }
    let count = shards[0].1.shard.expect("checked").count;
    let mut owner: Vec<Option<&PathBuf>> = vec![None; count];
    for (dir, plan) in &shards {
        let shard = plan.shard.expect("checked");
        if shard.count != count {
            return Err(refuse(format!(
                "{} is shard {}/{}, others are of {count}",
                dir.display(),
                shard.index,
                shard.count
            )));
        }
        if let Some(first) = owner[shard.index] {
            return Err(refuse(format!(
                "shard {}/{count} is given twice: {} and {}",
                shard.index,
                first.display(),
                dir.display()
            )));
        }
        owner[shard.index] = Some(dir);
    }
    let missing: Vec<String> =
        owner.iter().enumerate().filter(|(_, o)| o.is_none()).map(|(k, _)| k.to_string()).collect();
    if !missing.is_empty() {
        return Err(refuse(format!(
            "missing shard{} {} of {count}",
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", ")
        )));
    }
    let mut records = Vec::new();
    for (dir, plan) in &shards {
        let own = read_journal(dir)?;
        let expected = plan.pairs();
        let done: std::collections::BTreeSet<(usize, usize)> =
            own.iter().map(|r| (r.configuration, r.trial)).collect();
        let finished = expected.iter().filter(|p| done.contains(p)).count();
        if finished < expected.len() {
            return Err(refuse(format!(
                "shard {} ({}) is not finished: {finished} of {} trials; run its command again to resume it",
                plan.shard.expect("checked").index,
                dir.display(),
                expected.len()
            )));
        }
        records.extend(own.into_iter().filter(|r| expected.contains(&(r.configuration, r.trial))));
    }
    let mut plan = shards[0].1.clone();
    plan.shard = None;
    let records = aquamilr_sweep::record::sorted(records);
    let (journal, previous) = Journal::open(out, &plan)?;
    for record in records
        .iter()
        .filter(|r| !previous.iter().any(|p| (p.configuration, p.trial) == (r.configuration, r.trial)))
    {
        journal.append(record, None)?;
    }
    for configuration in 0..plan.configurations.len() {
        let first = shards
            .iter()
            .find(|(_, p)| p.shard.is_some_and(|s| s.holds(plan.configurations.len(), configuration, 0)));
        if let Some((dir, _)) = first {
            let from = trajectory_path(dir, configuration);
            if let Ok(bytes) = std::fs::read(&from) {
                write_atomically(&trajectory_path(out, configuration), &bytes)?;
            }
        }
    }
    Ok((plan, records))
}

/// The journal of a sweep folder, open for appending.
pub struct Journal {
    lines: JsonLines<TrialRecord>,
    dir: PathBuf,
}

impl Journal {
    /// Opens (or starts) the sweep folder `dir` for `plan`: refuses a folder holding another
    /// sweep, drops a torn last journal line (a kill mid-write), and returns the journal with
    /// the trials already finished.
    pub fn open(dir: &Path, plan: &Plan) -> Result<(Self, Vec<TrialRecord>), IoError> {
        let write_error = |reason| IoError::Write { path: dir.to_path_buf(), reason };
        std::fs::create_dir_all(dir.join("trajectories")).map_err(write_error)?;
        let wanted = fingerprint(plan);
        let definition_path = dir.join(DEFINITION);
        if definition_path.exists() {
            let found = read_json(&definition_path)?;
            check_model(dir, &found)?;
            if found != wanted {
                return Err(IoError::Sweep {
                    path: dir.to_path_buf(),
                    message: format!(
                        "this folder holds a different sweep ({}); results are never mixed: use another --out or delete the folder",
                        first_difference(&found, &wanted, "")
                    ),
                });
            }
        } else {
            let text = serde_json::to_string_pretty(&wanted).expect("serializes") + "\n";
            write_atomically(&definition_path, text.as_bytes())?;
        }
        // A trial killed mid-write (a torn last line) runs again.
        let (lines, mut records) = JsonLines::<TrialRecord>::open(&dir.join(JOURNAL))?;
        records.retain(|r| r.configuration < plan.configurations.len() && r.trial < plan.definition.trials);
        records.sort_by_key(|r| (r.configuration, r.trial));
        records.dedup_by_key(|r| (r.configuration, r.trial));
        Ok((Self { lines, dir: dir.to_path_buf() }, records))
    }

    /// Records a finished trial: first its trajectory (trial 0 of each configuration), then
    /// its journal line, written and flushed at once.
    pub fn append(&self, record: &TrialRecord, ticks: Option<&[TickRecord]>) -> Result<(), IoError> {
        if let Some(ticks) = ticks {
            write_atomically(&trajectory_path(&self.dir, record.configuration), &trajectory::to_csv(ticks))?;
        }
        self.lines.append(record)
    }
}

/// The trajectory kept for configuration `index`.
pub fn trajectory_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("trajectories").join(format!("config-{index}.csv"))
}

pub(crate) fn first_difference(found: &Value, wanted: &Value, at: &str) -> String {
    match (found, wanted) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for key in keys {
                let path = if at.is_empty() { key.clone() } else { format!("{at}.{key}") };
                match (a.get(key), b.get(key)) {
                    (Some(x), Some(y)) if x == y => continue,
                    (Some(x), Some(y)) => return first_difference(x, y, &path),
                    _ => return format!("{path} differs"),
                }
            }
            format!("{at} differs")
        }
        _ => format!("{at}: {found} there, {wanted} now"),
    }
}

/// The cells of configuration `index`'s varied keys in trials.csv and summary.csv.
/// The varied keys as column names.
fn key_columns(plan: &Plan) -> Vec<String> {
    plan.varied_keys.iter().map(ToString::to_string).collect()
}

/// The varied keys' values of configuration `index`, as CSV cells.
pub fn varied_columns(plan: &Plan, index: usize) -> Vec<String> {
    plan.configurations[index].values.iter().map(|v| v.to_string()).collect()
}

fn csv_bytes(header: Vec<String>, rows: Vec<Vec<String>>) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(header).expect("memory");
    for row in rows {
        writer.write_record(row).expect("memory");
    }
    writer.into_inner().expect("memory")
}

/// trials.csv: varied keys, trial, seed, outcome, distance_m, duration_s, mean_speed_m_s.
pub fn trials_csv(plan: &Plan, records: &[TrialRecord]) -> Vec<u8> {
    let mut header = key_columns(plan);
    header
        .extend(["trial", "seed", "outcome", "distance_m", "duration_s", "mean_speed_m_s"].map(String::from));
    let rows = records
        .iter()
        .map(|r| {
            let mut row = varied_columns(plan, r.configuration);
            row.extend([
                r.trial.to_string(),
                r.seed.to_string(),
                r.outcome.name().to_string(),
                r.distance_m.to_string(),
                r.duration_s.to_string(),
                r.mean_speed_m_s.to_string(),
            ]);
            row
        })
        .collect();
    csv_bytes(header, rows)
}

/// The columns of summary.csv after the varied keys: `n`, a count per outcome, then the
/// statistics.
pub fn summary_columns() -> Vec<String> {
    let mut columns = vec!["n".to_string()];
    columns.extend(Outcome::ALL.map(|o| o.name().to_string()));
    columns.extend(
        [
            "success_rate",
            "success_low_95",
            "success_high_95",
            "median_distance_m",
            "mean_distance_m",
            "sd_distance_m",
            "mean_speed_m_s",
            "sd_speed_m_s",
        ]
        .map(String::from),
    );
    columns
}

/// summary.csv: per configuration, n, a count per outcome, success rate with its Wilson 95 %
/// interval, median and mean +- sd distance, mean speed +- sd.
pub fn summary_csv(plan: &Plan, records: &[TrialRecord]) -> Vec<u8> {
    let mut header = key_columns(plan);
    header.extend(summary_columns());
    let rows = record::summaries(plan, records)
        .into_iter()
        .map(|s| {
            let mut row = varied_columns(plan, s.configuration);
            row.push(s.n.to_string());
            row.extend(s.counts.iter().map(|c| c.to_string()));
            row.extend(
                [
                    s.success_rate,
                    s.success_interval.0,
                    s.success_interval.1,
                    s.median_distance_m,
                    s.distance_m.0,
                    s.distance_m.1,
                    s.speed_m_s.0,
                    s.speed_m_s.1,
                ]
                .map(|v| v.to_string()),
            );
            row
        })
        .collect();
    csv_bytes(header, rows)
}

/// survival.csv: per configuration, the Kaplan-Meier curve against distance.
pub fn survival_csv(plan: &Plan, records: &[TrialRecord]) -> Vec<u8> {
    let mut header = key_columns(plan);
    header.extend(
        ["distance_m", "at_risk", "events", "censored", "survival", "survival_low_95", "survival_high_95"]
            .map(String::from),
    );
    let mut rows = Vec::new();
    for (index, curve) in record::survival(plan, records) {
        for SurvivalPoint { distance_m, at_risk, events, censored, survival, low, high } in curve {
            let mut row = varied_columns(plan, index);
            row.extend([
                distance_m.to_string(),
                at_risk.to_string(),
                events.to_string(),
                censored.to_string(),
                survival.to_string(),
                low.to_string(),
                high.to_string(),
            ]);
            rows.push(row);
        }
    }
    csv_bytes(header, rows)
}

/// What producing a sweep folder's trials cost, summed over every execution that ran some.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepCost {
    /// Trials run.
    pub trials_run: usize,
    /// Wall time of the executions that ran them, s.
    pub wall_time_s: f64,
    /// Simulated time of those trials, s.
    pub simulated_s: f64,
    /// Worker threads of the last execution that ran trials.
    pub jobs: usize,
}

/// The cost recorded in the sweep folder `dir` (zero if it has none).
pub fn recorded_cost(dir: &Path) -> SweepCost {
    read_json(&dir.join("sweep.json"))
        .ok()
        .and_then(|sweep| serde_json::from_value(sweep["cost"].clone()).ok())
        .unwrap_or_default()
}

/// Writes the sorted outputs of a complete sweep into `dir`, each atomically; `cost` is what
/// producing its trials took (see [`SweepCost`]).
pub fn write_outputs(
    dir: &Path,
    plan: &Plan,
    records: &[TrialRecord],
    cost: &SweepCost,
) -> Result<(), IoError> {
    write_atomically(&dir.join("trials.csv"), &trials_csv(plan, records))?;
    write_atomically(&dir.join("summary.csv"), &summary_csv(plan, records))?;
    write_atomically(&dir.join("survival.csv"), &survival_csv(plan, records))?;
    let mut sweep = fingerprint(plan);
    sweep["name"] = Value::String(plan.definition.name.clone());
    sweep["trials_in_folder"] = records.len().into();
    sweep["trials"] = plan.definition.trials.into();
    sweep["seed"] = plan.definition.seed.into();
    sweep["cost"] = serde_json::to_value(cost).expect("serializes");
    let text = serde_json::to_string_pretty(&sweep).expect("serializes") + "\n";
    write_atomically(&dir.join("sweep.json"), text.as_bytes())
}
