//! AquaMILR in a rapier2d world: the six-segment body on a multibody chain, a one-sided,
//! rate- and force-limited cable servo pair on each joint, resistive drag and added mass of the
//! water, fixed posts, and the paper's trial protocol.
//!
//! It is not a CLI and does no I/O: scenarios arrive as JSON values, results leave as typed
//! records ([`TickRecord`] to a [`Sink`], [`TrialResult`]). The controller it runs is
//! `aquamilr-control`'s, through the same actuator trait the robot's servos implement.
//!
//! Model, state, step: a [`Scenario`] is checked once into a [`ValidScenario`]; [`Model`] is
//! compiled from it; [`World`] holds all that changes; [`World::step`] advances it.
//! [`run_trial`] runs the protocol, judged by the [`TrialRules`].
//!
//! ```
//! use aquamilr_sim::{Model, Scenario, run_trial, record::Discard};
//!
//! let scenario = Scenario::from_value(serde_json::json!({
//!     "lattice": {"layout": "none"},
//!     "trial": {"max_time_s": 2.0}
//! })).unwrap();
//! let model = Model::new(&scenario);
//! let result = run_trial(&model, 7, &mut Discard).unwrap();
//! assert_eq!(result.duration_s, 2.0);
//! ```

pub mod body;
pub mod contacts;
pub mod error;
pub mod fluid;
pub mod hull;
pub mod keys;
pub mod lattice;
pub mod model;
pub mod record;
pub mod rules;
pub mod scenario;
pub mod seed;
pub mod servo;
pub mod trial;
pub mod valid;
pub mod world;

/// A hash of the physics and controller code, the vendored rapier's patch and the versions of
/// rapier and parry (see `build.rs`): it changes whenever the model or a default does, so that
/// results made by another model are recognised as stale.
pub const MODEL_FINGERPRINT: &str = env!("AQUAMILR_MODEL_FINGERPRINT");

pub use body::Pose2;
pub use contacts::PostForce;
pub use error::SimError;
pub use hull::SegmentHull;
pub use model::{Model, segment_hull};
pub use record::{BodyRecord, Discard, Outcome, Sink, TickRecord, TrialResult};
pub use rules::{Moment, TrialRules};
pub use scenario::Scenario;
pub use trial::{Judge, SimRobot, Start, controller, place, run_trial, servo_reading, start_world};
pub use valid::ValidScenario;
pub use world::World;
