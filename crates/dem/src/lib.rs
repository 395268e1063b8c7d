//! placeholder

pub mod capillary;
