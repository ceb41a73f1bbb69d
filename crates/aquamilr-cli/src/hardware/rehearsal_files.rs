//! The folder of a rehearsal (`hardware virtual --sim --out DIR`): what `aquamilr run` writes
//! for a trial (trial.json, trajectory.csv, trial.svg, trial.html), trial.json also holding the
//! bus's tallies per servo and the host stalls.

use std::path::Path;

use anyhow::Context;
use aquamilr_io::viewer::{TRIAL_PAGE, replay_html, trial_replay};
use aquamilr_io::{CsvTable, TrialFiles, TrialReport, trajectory, trial_svg};
use aquamilr_servo_bus::ServoTally;
use aquamilr_sim::Model;
use aquamilr_sim_bus::{RehearsalRecord, TrialEnd};
use serde::Serialize;

/// trial.json of a rehearsal: `aquamilr run`'s report, then the rehearsal's own part.
#[derive(Serialize)]
struct RehearsalReport<'a> {
    #[serde(flatten)]
    trial: TrialReport<'a>,
    rehearsal: RehearsalPart,
}

/// How the trial was driven and how the bus fared.
#[derive(Serialize)]
struct RehearsalPart {
    /// `trial_rules` (the judge decided) or `stopped` (Ctrl-C or SIGTERM first: the trial ends
    /// at its last tick as a timeout).
    ended_by: &'static str,
    /// Times the physics fell more than one control period behind the wall clock and caught
    /// up in whole steps, until the trial ended.
    host_stalls: HostStallsPart,
    /// Per servo, sorted by ID, counted from power-up to when this file was written.
    servos: Vec<ServoPart>,
}

#[derive(Serialize)]
struct HostStallsPart {
    count: u64,
    longest_s: f64,
}

#[derive(Serialize)]
struct ServoPart {
    id: u8,
    /// Goal Position writes received.
    goals_received: u64,
    /// Those refused (as the servo would: see docs/rehearsal.md).
    goals_refused: u64,
    /// The e-manual's name of the last refusal, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    last_refusal: Option<String>,
    /// Reads (read, sync read, bulk read) answered.
    reads_answered: u64,
}

/// Writes `record`'s folder into `dir`: the trial of `model` and the bus's `tallies` (ID,
/// tally).
pub fn write(
    dir: &Path,
    model: &Model,
    record: &RehearsalRecord,
    tallies: &[(u8, ServoTally)],
) -> anyhow::Result<()> {
    let mut servos: Vec<ServoPart> = tallies
        .iter()
        .map(|(id, tally)| ServoPart {
            id: *id,
            goals_received: tally.goal_writes,
            goals_refused: tally.goal_refusals,
            last_refusal: tally.last_goal_refusal.map(|refusal| refusal.to_string()),
            reads_answered: tally.reads_answered,
        })
        .collect();
    servos.sort_by_key(|servo| servo.id);
    let report = RehearsalReport {
        trial: TrialReport::new(&model.scenario, &record.result),
        rehearsal: RehearsalPart {
            ended_by: match record.end {
                TrialEnd::Decided => "trial_rules",
                TrialEnd::Stopped => "stopped",
            },
            host_stalls: HostStallsPart { count: record.stalls.count, longest_s: record.stalls.longest_s },
            servos,
        },
    };
    let mut report_json = serde_json::to_string_pretty(&report)?;
    report_json.push('\n');
    let trajectory_csv = trajectory::to_csv(&record.ticks);
    // The replay reads the files just written, exactly as `aquamilr view` reads them from disk.
    let table = CsvTable::from_bytes(&dir.join("trajectory.csv"), &trajectory_csv)?;
    let report_value = serde_json::to_value(&report)?;
    let replay = trial_replay(&report_value, &dir.join("trial.json"), &table)
        .with_context(|| format!("drawing {}", dir.join(TRIAL_PAGE).display()))?;
    let files = TrialFiles {
        report_json,
        picture_svg: trial_svg(model, &record.ticks, &record.result, &dir.join("trial.svg"))?,
        replay_html: replay_html(&replay),
        trajectory_csv,
    };
    files.write(dir).with_context(|| format!("writing the rehearsal to {}", dir.display()))?;
    Ok(())
}
