//! The controller crate's one error type.

/// Why a controller could not be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ControlError {
    /// A parameter outside the range the controller's math supports.
    #[error("{field} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// The parameter, named as in [`ControllerConfig`](crate::ControllerConfig), with its
        /// index for a list (`thresholds[1]`).
        field: String,
        /// The offending value, in the parameter's unit.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
}

/// `Ok` if `ok` and `value` is finite, else the [`ControlError::OutOfRange`] of `field`.
pub(crate) fn check(
    field: impl Into<String>,
    value: f64,
    ok: bool,
    allowed: impl Into<String>,
) -> Result<(), ControlError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ControlError::OutOfRange { field: field.into(), value, allowed: allowed.into() })
    }
}
