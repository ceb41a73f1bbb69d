//! The controller crate's one error type.

use aquamilr_keys::KeyError;

/// Why a controller could not be built.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum ControlError {
    /// A setting outside the range the controller's math supports, named by its scenario key.
    #[error(transparent)]
    Setting(#[from] KeyError),
}
