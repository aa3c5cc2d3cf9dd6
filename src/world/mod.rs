//! The floor: what every plugin shares and nothing of the crate beyond it. Particle
//! components and the dense table they form, the step's parameters and clock, materials,
//! the instability report, and the located errors every section's resolution returns. Nothing here imports another module of the crate (checked
//! by `tools/check_structure.py`).

pub mod checked;
pub mod components;
pub mod energy;
pub mod error;
pub mod frames;
pub mod index;
pub mod kicks;
pub mod lanes;
pub mod locate;
pub mod series;
pub mod material;
pub mod run_state;
pub mod stability;
pub mod table;
pub mod time;
