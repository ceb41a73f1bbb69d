//! The robot's `trajectory.csv`: the one tick-record writer of `aquamilr-files`
//! ([`CsvSink`], layout [`Layout::RobotLog`]: the simulator's columns, filled wherever the
//! robot measures the quantity, then `overrun_s` and `missed_reads`), flushed tick by tick so a
//! crash keeps every tick before it, and stopping the run on Ctrl-C.

use std::fs::File;
use std::path::Path;

use anyhow::Context;
use aquamilr_control::{CablePair, JOINT_COUNT, Side, Sink, TickRecord};
use aquamilr_files::trajectory::{CsvSink, Layout};

use super::stop::StopRequest;

/// A [`Sink`] writing the CSV; it ends the run on Ctrl-C, and fails it if the file fails. It
/// also remembers since when each servo has been missing its reads.
pub struct RobotLog {
    csv: CsvSink<File>,
    stop: StopRequest,
    /// Time of the first read of each servo's current run of missed reads, s.
    missing_since_s: [CablePair<Option<f64>>; JOINT_COUNT],
}

impl RobotLog {
    /// Creates `path` (refusing to replace a file) and writes the header.
    pub fn create(path: &Path, stop: StopRequest) -> anyhow::Result<Self> {
        let file = File::create_new(path).with_context(|| format!("creating {}", path.display()))?;
        let csv = CsvSink::new(file, Layout::RobotLog, true)
            .with_context(|| format!("writing the header of {}", path.display()))?;
        Ok(Self { csv, stop, missing_since_s: Default::default() })
    }

    /// When servo `side` of joint `joint` (0-based) began the run of missed reads it is in at
    /// the last logged tick, s; `None` if its last read was fresh.
    pub fn missing_since_s(&self, joint: usize, side: Side) -> Option<f64> {
        *self.missing_since_s[joint].get(side)
    }
}

impl Sink for RobotLog {
    type Error = csv::Error;

    fn record(&mut self, tick: &TickRecord) -> Result<bool, csv::Error> {
        self.csv.write(tick)?;
        if let Some(bus) = &tick.bus {
            for (since, missed) in self.missing_since_s.iter_mut().zip(&bus.missed_reads) {
                for side in Side::BOTH {
                    let since = since.get_mut(side);
                    *since = match missed.get(side) {
                        0 => None,
                        _ => since.or(Some(tick.t_s)),
                    };
                }
            }
        }
        Ok(!self.stop.is_requested())
    }
}
