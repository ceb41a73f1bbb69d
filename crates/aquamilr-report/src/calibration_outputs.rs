//! The outputs of a calibration: `best.json`, `history.csv`, the objective's figure and
//! `report.md`.

use std::path::{Path, PathBuf};

use aquamilr_files::calibration_files::{best_json, history_csv};
use aquamilr_files::write_atomically;
use aquamilr_sweep::calibration::{Calibration, CalibrationRun};

use crate::calibration_report::report_markdown;
use crate::error::ReportError;
use crate::figures::{Rasterizer, objective_figure};

/// Writes `best.json`, `history.csv`, `objective.svg`/`.png` and `report.md` into `dir`, each
/// atomically; returns their paths.
pub fn write_outputs(
    dir: &Path,
    calibration: &Calibration,
    run: &CalibrationRun,
) -> Result<Vec<PathBuf>, ReportError> {
    let figure = objective_figure(&calibration.definition.name, run, &dir.join("objective.svg"))?;
    let png = Rasterizer::new().png(&figure.svg, &dir.join("objective.png"))?;
    let files: [(&str, Vec<u8>); 5] = [
        ("best.json", best_json(calibration, run).into_bytes()),
        ("history.csv", history_csv(calibration, run)),
        ("objective.svg", figure.svg.into_bytes()),
        ("objective.png", png),
        ("report.md", report_markdown(calibration, run).into_bytes()),
    ];
    write_files(dir, files)
}

/// Writes each of `files` (name, bytes) into `dir` atomically; returns their paths.
pub(crate) fn write_files<const N: usize>(
    dir: &Path,
    files: [(&str, Vec<u8>); N],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut written = Vec::new();
    for (name, bytes) in files {
        let path = dir.join(name);
        write_atomically(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}
