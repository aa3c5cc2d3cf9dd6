//! The subcommands, one file each; `main.rs` holds the argument types and the dispatch.

pub mod calibrate;
pub mod check;
pub mod estimate;
pub mod plot;
pub mod run;
pub mod sweep;
