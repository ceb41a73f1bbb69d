//! Figures of a sweep folder, redrawn from its CSVs: survival curves, success rates, speeds,
//! and the feedback controller's G over time; each as SVG and PNG.
//!
//! [`plot_sweep`] reads `sweep.json`, `summary.csv`, `survival.csv` and
//! `trajectories/config-<index>.csv` of a folder written by the sweep runner and writes, into
//! the same folder, each figure as `<name>.svg` and `<name>.png`:
//!
//! - `survival`: Kaplan–Meier survival against distance, one step line and Greenwood band per
//!   configuration (the paper's Fig. 4A);
//! - `success_<key>` and `speed_<key>` for each varied key whose values are numbers (the
//!   dotted key kept as is, e.g. `success_gait.spatial_freq`): success rate with its Wilson
//!   interval and mean speed ± sd against the key, one series per value of the other varied
//!   keys (Figs. 5, 6);
//! - `g_timeline_<index>` and `g_average_<index>` for each configuration that runs the
//!   feedback controller and has a trajectory: G of each joint over time and its time average
//!   per joint (Figs. 8C, 8D).
//!
//! Figures without data (no curve, no numeric key, no trajectory) are left out, not drawn
//! empty.

mod canvas;
mod g_average_figure;
mod g_timeline_figure;
mod joint_g_record;
pub mod labels;
mod legend;
mod markers;
mod objective_figure;
mod palette;
mod parameter_figure;
mod rasterize;
mod style;
mod survival_figure;
mod sweep_tables;

use std::path::{Path, PathBuf};

use aquamilr_files::sweep_manifest::{Configuration, SweepManifest};
pub use canvas::Figure;
pub use objective_figure::objective_figure;
pub use rasterize::Rasterizer;

use crate::error::ReportError;
use aquamilr_files::write_atomically;
use g_average_figure::g_average_figure;
use g_timeline_figure::g_timeline_figure;
use joint_g_record::JointGRecord;
use labels::settings_text;
use parameter_figure::{Measure, numeric_keys, parameter_figure};
use survival_figure::survival_figure;
use sweep_tables::{read_summary, read_survival};

/// Draws every figure of the sweep folder `dir` and writes each into `dir` as `<name>.svg`
/// and `<name>.png` (twice the SVG's size), atomically; returns the written paths, sorted.
///
/// Text in the PNGs is set in the system's sans-serif font (DejaVu Sans when present); on a
/// machine without fonts the PNGs are written without text rather than not at all.
pub fn plot_sweep(dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let figures = sweep_figures(dir)?;
    let rasterizer = Rasterizer::new();
    let mut written = Vec::with_capacity(2 * figures.len());
    for figure in &figures {
        let svg_path = dir.join(format!("{}.svg", figure.name));
        let png_path = dir.join(format!("{}.png", figure.name));
        let png = rasterizer.png(&figure.svg, &png_path)?;
        write_atomically(&svg_path, figure.svg.as_bytes())?;
        write_atomically(&png_path, &png)?;
        written.extend([svg_path, png_path]);
    }
    written.sort();
    Ok(written)
}

/// The figures of the sweep folder `dir`, drawn in memory as SVG, sorted by name.
pub fn sweep_figures(dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let manifest = SweepManifest::read(&dir.join("sweep.json"))?;
    let svg_path = |name: &str| dir.join(format!("{name}.svg"));
    let mut figures = Vec::new();
    let curves = read_survival(&dir.join("survival.csv"), &manifest.varied_keys)?;
    figures.extend(survival_figure(&manifest, &curves, &svg_path("survival"))?);
    let rows = read_summary(&dir.join("summary.csv"), &manifest.varied_keys)?;
    for key in numeric_keys(&manifest, &rows) {
        for measure in [Measure::Success, Measure::Speed] {
            let name = format!("{}_{key}", measure.file_prefix());
            figures.extend(parameter_figure(&manifest, &rows, &key, measure, &svg_path(&name))?);
        }
    }
    for configuration in manifest.configurations.iter().filter(|c| manifest.runs_feedback(c)) {
        figures.extend(feedback_figures(dir, &manifest, configuration)?);
    }
    figures.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(figures)
}

/// `g_timeline_<index>` and `g_average_<index>` of a feedback configuration; none when its
/// trajectory file is absent.
fn feedback_figures(
    dir: &Path,
    manifest: &SweepManifest,
    configuration: &Configuration,
) -> Result<Vec<Figure>, ReportError> {
    let index = configuration.index;
    let trajectory = dir.join("trajectories").join(format!("config-{index}.csv"));
    if !trajectory.is_file() {
        return Ok(Vec::new());
    }
    let record = JointGRecord::read(&trajectory)?;
    let joints = record.g.len();
    let base_g: Vec<f64> = match manifest.value_of(configuration, "compliance.g") {
        serde_json::Value::Number(g) => vec![g.as_f64().unwrap_or(f64::NAN); joints],
        serde_json::Value::Array(list) => list.iter().map(|g| g.as_f64().unwrap_or(f64::NAN)).collect(),
        _ => Vec::new(),
    };
    let about =
        format!("configuration {index} ({})", settings_text(&configuration.settings, "base scenario"));
    let timeline_title = format!("{}: G of each joint over time, {about}, trial 0", manifest.name);
    let average_title = format!("{}: time-averaged G per joint, {about}", manifest.name);
    let mut figures = Vec::new();
    let timeline_path = dir.join(format!("g_timeline_{index}.svg"));
    figures.extend(g_timeline_figure(&timeline_title, index, &record, &base_g, &timeline_path)?);
    let average_path = dir.join(format!("g_average_{index}.svg"));
    figures.extend(g_average_figure(&average_title, index, &record.time_average(), &base_g, &average_path)?);
    Ok(figures)
}
