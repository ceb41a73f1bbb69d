//! AquaMILR's files: loading a scenario (JSON, `--set` overrides by dotted key, a CSV of post
//! centres), and writing a trial out (`trial.json`, `trajectory.csv`, `trial.svg`, and the
//! self-contained replay `trial.html` of [`viewer`]).
//!
//! It holds no physics and runs no trial: `aquamilr-sim` produces typed records, this crate
//! formats them. Files are written through a temporary name and a rename, so an interrupted
//! run leaves no half-written file behind.
//!
//! ```
//! use aquamilr_io::{Override, trajectory};
//!
//! let set = Override::parse("gait.amplitude_deg=40").unwrap();
//! let mut document = serde_json::json!({});
//! set.apply(&mut document).unwrap();
//! assert_eq!(document["gait"]["amplitude_deg"], 40);
//! assert_eq!(trajectory::header()[0], "t_s");
//! ```

pub mod body_table;
pub mod calibration_files;
pub mod calibration_report;
pub mod error;
pub mod figures;
pub mod jsonl;
pub mod paper_report;
pub mod scenario_file;
pub mod slurm;
pub mod sweep_files;
pub mod trajectory;
pub mod trial_output;
pub mod trial_picture;
pub mod viewer;

pub use error::IoError;
pub use figures::csv_table::CsvTable;
pub use scenario_file::{LoadedScenario, Override, load_scenario, read_json, read_posts};
pub use trial_output::{TrialFiles, TrialReport, summary_line, write_atomically};
pub use trial_picture::trial_svg;
