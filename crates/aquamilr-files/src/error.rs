//! The files crate's one error type.

use std::path::PathBuf;

use aquamilr_sim::SimError;

/// Why a file could not be read or written. [`IoError::is_unwritable_output`] tells an output
/// that could not be written (exit code 1 in the CLI) from input that is refused (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// A file could not be read.
    #[error("cannot read {path}: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        reason: std::io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The OS error.
        reason: std::io::Error,
    },
    /// A sweep folder whose trials another model made (the physics code or a default changed).
    #[error(
        "{path} holds trials made by model {found}, but this aquamilr's model is {current} (the physics code or a default changed): its results are stale and are never mixed with new ones; use another --out or delete the folder"
    )]
    StaleModel {
        /// The folder.
        path: PathBuf,
        /// The fingerprint in its definition.json (`none` for a folder from before fingerprints).
        found: String,
        /// This build's [`aquamilr_sim::MODEL_FINGERPRINT`].
        current: String,
    },
    /// A file is not valid JSON.
    #[error("{path} is not valid JSON: {reason}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's error, with line and column.
        reason: serde_json::Error,
    },
    /// A `--set KEY=VALUE` that cannot be applied.
    #[error("--set {text}: {message}")]
    Set {
        /// The argument as given.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// A CSV file of post centres is malformed.
    #[error("{path}, line {line}: {message}")]
    Posts {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// The scenario itself is invalid (the key is in the message).
    #[error("{path}: {reason}")]
    Scenario {
        /// The scenario file.
        path: PathBuf,
        /// The simulator's validation error.
        reason: SimError,
    },
    /// A CSV record could not be written.
    #[error("cannot write CSV {path}: {reason}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The CSV error.
        reason: csv::Error,
    },
    /// A sweep file, or a sweep folder, that cannot be used.
    #[error("{path}: {message}")]
    Sweep {
        /// The sweep file or folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A calibration file, a robot-trial folder it names, or a calibration folder that cannot
    /// be used (the file's key is in the message).
    #[error("{path}: {message}")]
    Calibration {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A tuning file, or a tuning folder that cannot be used (the file's key is in the
    /// message).
    #[error("{path}: {message}")]
    Tuning {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A file to read that is not a regular file (a FIFO, a device, a socket, a folder): refused
    /// before it is opened, so that reading it can neither block nor run without end.
    #[error("cannot read {path}: it is {kind}, not a regular file")]
    NotRegular {
        /// The path as given.
        path: PathBuf,
        /// What it is instead, with its article ("a FIFO", "a folder").
        kind: &'static str,
    },
    /// A file to read that is larger than any file of its kind this program writes.
    #[error("cannot read {path}: it holds more than {limit_mib} MiB, the most {what} may hold ({reason})")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What kind of file it should be ("a JSON document", "a CSV table").
        what: &'static str,
        /// The bound, MiB.
        limit_mib: u64,
        /// Why the bound is what it is.
        reason: &'static str,
    },
    /// An output folder another process holds (its lock file is locked).
    #[error(
        "{path} is in use by another aquamilr process ({holder}): two processes never write one folder; wait for it to finish, or use another folder"
    )]
    Locked {
        /// The folder.
        path: PathBuf,
        /// "PID 1234", as its lock file says.
        holder: String,
    },
    /// A file that is valid JSON but not what it should hold (the field is in the message).
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// The field and what is wrong with it.
        message: String,
    },
}

impl IoError {
    /// Whether this is an output that could not be written (a full disk, a read-only or missing
    /// folder, no permission): the run failed, whatever the cause. Every other error is about
    /// input: a file, a key or a folder the user can fix or choose.
    pub fn is_unwritable_output(&self) -> bool {
        matches!(self, IoError::Write { .. } | IoError::Csv { .. })
    }
}
