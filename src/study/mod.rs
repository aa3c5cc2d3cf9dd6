//! Applications of the engine rather than parts of it: the cable calibration (a tension test
//! run to the first break) and the impact-force formulas the study compares against.

pub mod calibrate;
pub mod impact;
