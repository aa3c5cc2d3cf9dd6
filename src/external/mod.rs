//! External forces in the PostForce stage: constant loads on particles ([`loads`]) and
//! global viscous damping ([`damping`]). (Particles moved at a given velocity whatever the
//! forces are `Motion::Driven`, handled by the integrator.)

pub mod damping;
pub mod loads;

pub use damping::{apply_damping, Damping, DampingPlugin};
pub use loads::{apply_loads, ExternalLoads, LoadPlugin};
