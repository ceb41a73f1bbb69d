//! AquaMILR's dotted scenario keys, in one place: a [`Key`] (`gait.amplitude_deg`,
//! `compliance.g[2]`) parsed once and used to read and write a scenario document; the
//! [`catalogue`] of every key a settings type has, read from its own JSON schema (the field's
//! doc comment, its `Default`, and the `x-range`, `x-unit` and `x-never-free` it declares);
//! and the [`check`] of every declared range, with errors that name the key and the range.
//!
//! It knows no scenario: the settings types (in `aquamilr-control` and `aquamilr-sim`) declare
//! their keys, this crate reads the declarations. It does no I/O.
//!
//! ```
//! use aquamilr_keys::{Key, catalogue, check, schema_of};
//! use schemars::JsonSchema;
//! use serde::Serialize;
//!
//! /// The gait.
//! #[derive(Serialize, JsonSchema)]
//! struct Gait {
//!     /// omega, Hz.
//!     #[schemars(extend("x-range" = "(0, 5]", "x-unit" = "Hz"))]
//!     temporal_freq_hz: f64,
//! }
//!
//! let error = check(&Gait { temporal_freq_hz: 0.0 }, &Key::parse("gait").unwrap()).unwrap_err();
//! assert_eq!(error.to_string(), "gait.temporal_freq_hz: 0 is out of range: allowed (0, 5] Hz");
//! let keys = catalogue(&schema_of::<Gait>());
//! assert_eq!(keys[0].description, "omega, Hz.");
//!
//! let mut document = serde_json::json!({});
//! Key::parse("gait.temporal_freq_hz").unwrap().set(&mut document, 0.1.into()).unwrap();
//! assert_eq!(document["gait"]["temporal_freq_hz"], 0.1);
//! ```

pub mod catalogue;
pub mod check;
pub mod error;
pub mod key;
pub mod markdown;
pub mod range;

pub use catalogue::{KeyInfo, catalogue, find, schema_of};
pub use check::{check, check_value};
pub use error::KeyError;
pub use key::{Key, Part};
pub use markdown::key_reference;
pub use range::Range;
