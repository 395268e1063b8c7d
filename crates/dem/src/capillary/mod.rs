//! Capillary interaction: liquid bridges in the DEM step.

pub mod fusion;
pub mod water;
