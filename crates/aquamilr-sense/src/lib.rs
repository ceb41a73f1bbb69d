//! The robot as a probe of its surroundings: a map of where each joint was when the feedback
//! controller had raised its G (G above its base), over a grid of the tank, and where the posts
//! are known (simulation) the map scored against them: per joint and tick, "G raised" (the G
//! above its base as the score) against "a post within r of the joint", as ROC AUC, precision
//! and recall, and against "the body presses a post" anywhere along it; per cell of the
//! lattice's region, raised-G density against post density, as a Spearman correlation, and the
//! dense cells against the sparse; each with a 95 % bootstrap interval over trials.
//!
//! It is not a mapper for the robot's own use (it runs offline, on logs), and it does not
//! localise the robot: on the robot the body comes from a video track of the head.
//!
//! It reads trial folders, sweep folders (their trials simulated again) and robot logs with a
//! head track ([`inputs`]), reduces each trial as it is read ([`trial_stats`]), pools and scores
//! the trials of each scenario ([`analysis`]) and renders the map ([`tables`], [`figure`]). It
//! writes no file: the command writes what [`outputs`] returns.
//!
//! ```
//! use aquamilr_sense::roc::ScoreCounts;
//!
//! // Two G levels; positives only at the higher one: a perfect score.
//! let mut counts = ScoreCounts::new(2);
//! counts.add(0, false);
//! counts.add(1, true);
//! assert_eq!(counts.auc(), 1.0);
//! ```

pub mod analysis;
pub mod error;
pub mod figure;
pub mod grid;
pub mod inputs;
pub mod robot_body;
pub mod roc;
pub mod tables;
pub mod trial_stats;

use std::path::{Path, PathBuf};

pub use analysis::{Analysis, SenseOptions, analyse};
pub use error::SenseError;
use inputs::{InputKind, Progress, input_kind, read_robot_log, read_sweep_folder, read_trial_folder};
use trial_stats::TrialStats;

/// Reads every folder of `inputs` (trial, sweep or robot-log folders), reducing each trial; a
/// sweep's trials are simulated again on `jobs` threads.
pub fn read_inputs(
    inputs: &[PathBuf],
    options: &SenseOptions,
    jobs: usize,
    progress: &dyn Progress,
) -> Result<Vec<TrialStats>, SenseError> {
    let kinds = inputs.iter().map(|dir| input_kind(dir)).collect::<Result<Vec<_>, _>>()?;
    let mut trials = Vec::new();
    for (dir, kind) in inputs.iter().zip(kinds) {
        match kind {
            InputKind::Trial => trials.push(read_trial_folder(dir, options.cell_m, options.radius_m)?),
            InputKind::RobotLog => trials.push(read_robot_log(dir, options.cell_m, options.radius_m)?),
            InputKind::Sweep => {
                trials.extend(read_sweep_folder(dir, options.cell_m, options.radius_m, jobs, progress)?)
            }
        }
    }
    Ok(trials)
}

/// The files of `analysis` for the folder `out`, in memory, sorted by name: `map.csv`,
/// `scores.csv`, `joints.csv`, `summary.txt`, and each group's map as SVG and PNG (`map.svg`
/// and `map.png` for one group, `map-<group>.svg` and `.png` for several).
pub fn outputs(analysis: &Analysis, out: &Path) -> Result<Vec<(PathBuf, Vec<u8>)>, SenseError> {
    let mut files = vec![
        (out.join("map.csv"), tables::map_csv(analysis).into_bytes()),
        (out.join("scores.csv"), tables::scores_csv(analysis).into_bytes()),
        (out.join("joints.csv"), tables::joints_csv(analysis).into_bytes()),
        (out.join("summary.txt"), tables::summary(analysis).into_bytes()),
    ];
    let rasterizer = aquamilr_report::figures::Rasterizer::new();
    for group in &analysis.groups {
        let stem =
            if analysis.groups.len() == 1 { "map".to_string() } else { format!("map-{}", group.index) };
        let svg_path = out.join(format!("{stem}.svg"));
        let png_path = out.join(format!("{stem}.png"));
        let svg = figure::map_svg(group, &analysis.options, &svg_path)?;
        let png = rasterizer
            .png(&svg, &png_path)
            .map_err(|e| SenseError::Draw { path: png_path.clone(), message: e.to_string() })?;
        files.push((svg_path, svg.into_bytes()));
        files.push((png_path, png));
    }
    files.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(files)
}
