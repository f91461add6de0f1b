//! Simulated trials (a ship's motion, several sensors and targets, with known biases
//! and noise) and the validation studies that run the method on many of them.

pub mod simulate;
pub mod simulate_geo;
pub mod simulate_large;
pub mod simulate_outliers;
pub mod simulation;
pub mod validate;
pub mod validate_outliers;
