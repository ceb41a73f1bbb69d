//! The robot's `trajectory.csv`: the simulator's columns, filled wherever the robot measures the
//! quantity (poses and contact forces stay empty), plus the loop's own `overrun_s` and
//! `missed_reads`. Written and flushed tick by tick, so a crash keeps every tick before it.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::Path;

use anyhow::Context;
use aquamilr_control::dynamixel::{LogSink, TickLog};
use aquamilr_control::{JOINT_COUNT, Side};
use aquamilr_io::trajectory;

use super::stop::StopRequest;

/// Columns the robot adds after the simulator's.
pub const ROBOT_COLUMNS: [&str; 2] = ["overrun_s", "missed_reads"];

/// A [`LogSink`] writing the CSV; it asks the loop to stop on Ctrl-C or if the file fails.
pub struct RobotLog {
    writer: csv::Writer<File>,
    columns: Vec<String>,
    stop: StopRequest,
    /// The first write error, if any (the run was stopped on it).
    pub error: Option<csv::Error>,
    /// Rows written.
    pub rows: u64,
}

impl RobotLog {
    /// Creates `path` (refusing to replace a file) and writes the header.
    pub fn create(path: &Path, stop: StopRequest) -> anyhow::Result<Self> {
        let file = File::create_new(path).with_context(|| format!("creating {}", path.display()))?;
        let mut columns = trajectory::header();
        columns.extend(ROBOT_COLUMNS.map(String::from));
        let mut writer = csv::Writer::from_writer(file);
        writer.write_record(&columns)?;
        writer.flush()?;
        Ok(Self { writer, columns, stop, error: None, rows: 0 })
    }

    fn write(&mut self, log: &TickLog) -> Result<(), csv::Error> {
        let values = values(log);
        let row = self
            .columns
            .iter()
            .map(|column| values.get(column.as_str()).map(f64::to_string).unwrap_or_default());
        self.writer.write_record(row)?;
        self.writer.flush()?;
        Ok(())
    }
}

/// The quantities of one tick by column name (trajectory.csv's units: deg, mm, N m); a NaN
/// (an angle neither cable bounds) is left out, so its cell stays empty.
fn values(log: &TickLog) -> BTreeMap<String, f64> {
    let mut values = BTreeMap::new();
    values.insert("t_s".to_string(), log.t_s);
    for joint in 0..JOINT_COUNT {
        let number = joint + 1;
        values.insert(format!("alpha_suggested_deg_{number}"), log.alpha_suggested_rad[joint].to_degrees());
        values.insert(format!("alpha_deg_{number}"), log.alpha_rad[joint].to_degrees());
        values.insert(format!("g_{number}"), log.g[joint]);
        values.insert(format!("g_held_{number}"), if log.g_held[joint] { 1.0 } else { 0.0 });
        for side in Side::BOTH {
            let name = side.name();
            values.insert(format!("torque_{name}_nm_{number}"), *log.shaft_torque_nm[joint].get(side));
            values.insert(format!("goal_{name}_mm_{number}"), log.goal_m[joint].get(side) * 1e3);
            values.insert(format!("cable_{name}_mm_{number}"), log.cable_m[joint].get(side) * 1e3);
            values.insert(format!("load_{name}_{number}"), *log.load[joint].get(side));
        }
    }
    values.insert("overrun_s".to_string(), log.overrun_s);
    let missed = log.missed_reads.iter().flat_map(|pair| [pair.left, pair.right]).max().unwrap_or(0);
    values.insert("missed_reads".to_string(), f64::from(missed));
    values.retain(|_, value| !value.is_nan());
    values
}

impl LogSink for RobotLog {
    fn record(&mut self, log: &TickLog) {
        if self.error.is_some() {
            return;
        }
        match self.write(log) {
            Ok(()) => self.rows += 1,
            Err(error) => self.error = Some(error),
        }
    }

    fn stop_requested(&self) -> bool {
        self.error.is_some() || self.stop.is_requested()
    }
}
