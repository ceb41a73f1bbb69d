//! Calibration: the uncertain physics (friction, drag, added mass, the servo's loaded speed,
//! ...) fitted to the paper's numbers or to a robot's own trials.
//!
//! A calibration file names the free scenario keys with their ranges and the targets;
//! [`Calibration::new`] validates it all before any trial runs. [`calibrate`] then runs CMA-ES
//! over the free parameters, each candidate simulated on the same seeds (common random
//! numbers), and reports every evaluation to an [`EvaluationSink`]; a journal of earlier
//! evaluations is replayed, so a killed calibration resumes where it stopped. No I/O here: the
//! I/O crate reads the files and robot folders and writes the results.

pub mod definition;
pub mod measure;
pub mod objective;
pub mod optimizer;
pub mod robot;

pub use definition::{
    Calibration, CalibrationDefinition, CalibrationInputs, FreeParameter, PaperTarget, Side, Target,
    TargetConfiguration, Term, TermKind, TrialsTarget,
};
pub use measure::{Measure, MetricsSink, ShapeStats, TrialMetrics};
pub use objective::{EvaluationRecord, RecordedTerm, Stage, evaluate};
pub use optimizer::{CalibrationRun, EvaluationSink, calibrate};
pub use robot::{RobotTrial, TrackedHead, tracked_outcome};
