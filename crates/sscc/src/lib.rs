//! sscc: suction stress characteristic curves of unsaturated granular materials from
//! capillary DEM; configuration, protocols, outputs and the command line.

pub mod commands;
pub mod config;
pub mod error;
pub mod output;
pub mod plot;
pub mod protocol;
pub mod table_io;
pub mod tables;
pub mod units;
