//! flexdem: a discrete element method simulator for granular flows hitting flexible and
//! rigid barriers, on bevy_ecs.
//!
//! Read [`schedule`] first: it lists the stages of one step. Each capability is a
//! [`plugin::Plugin`] in its own folder (broad phase, contact, wall, integrate, spawn,
//! diagnostics) that adds its systems only when the scenario needs them.
#![warn(missing_docs)]

pub mod bond;
pub mod broad_phase;
pub mod checkpoint;
pub mod contact;
pub mod diagnostics;
pub mod dissipator;
pub mod dump;
pub mod external;
pub mod integrate;
pub mod interrupt;
pub mod output;
pub mod plot;
pub mod plugin;
#[cfg(feature = "record")]
pub mod record;
pub mod scenario;
pub mod schedule;
pub mod sim;
pub mod spawn;
pub mod study;
pub mod sweep;
pub mod wall;
pub mod world;

pub use scenario::Scene;
pub use sim::{RunError, Simulation};
