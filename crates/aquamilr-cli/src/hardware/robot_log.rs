//! The robot's `trajectory.csv`: the one tick-record writer of `aquamilr-io`
//! ([`CsvSink`], layout [`Layout::RobotLog`]: the simulator's columns, filled wherever the
//! robot measures the quantity, then `overrun_s` and `missed_reads`), flushed tick by tick so a
//! crash keeps every tick before it, and stopping the run on Ctrl-C.

use std::fs::File;
use std::path::Path;

use anyhow::Context;
use aquamilr_control::{Sink, TickRecord};
use aquamilr_io::trajectory::{CsvSink, Layout};

use super::stop::StopRequest;

/// A [`Sink`] writing the CSV; it ends the run on Ctrl-C, and fails it if the file fails.
pub struct RobotLog {
    csv: CsvSink<File>,
    stop: StopRequest,
}

impl RobotLog {
    /// Creates `path` (refusing to replace a file) and writes the header.
    pub fn create(path: &Path, stop: StopRequest) -> anyhow::Result<Self> {
        let file = File::create_new(path).with_context(|| format!("creating {}", path.display()))?;
        let csv = CsvSink::new(file, Layout::RobotLog, true)?;
        Ok(Self { csv, stop })
    }
}

impl Sink for RobotLog {
    type Error = csv::Error;

    fn record(&mut self, tick: &TickRecord) -> Result<bool, csv::Error> {
        self.csv.write(tick)?;
        Ok(!self.stop.is_requested())
    }
}
