//! Shared by the resume tests (sweeps and calibrations): a run killed with SIGKILL once its
//! journal holds some lines, and the journal's length.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The journal's complete lines.
pub fn journal_lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map(|text| text.lines().count()).unwrap_or(0)
}

/// Runs `aquamilr args` in `dir` until `journal` holds at least `lines` lines (at most 60 s),
/// kills it with SIGKILL and returns the lines journalled by then.
pub fn kill_once_journalled(args: &[&str], dir: &Path, journal: &Path, lines: usize) -> usize {
    let mut child = Command::new(env!("CARGO_BIN_EXE_aquamilr"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while journal_lines(journal) < lines && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    journal_lines(journal)
}
