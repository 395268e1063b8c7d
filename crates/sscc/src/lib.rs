//! sscc: suction stress characteristic curves of unsaturated granular materials from
//! capillary DEM. The library under the `sscc` command line and the Python bindings:
//! configuration ([`config`]), the experiment protocols ([`experiment`]), the lattice
//! verification ([`lattice_drying`]), drained triaxial tests ([`triaxial`]) and the outputs (CSV, JSON, plots, VTK). It needs no
//! command-line parser; physics in `docs/physics.md`.

pub mod chi_table;
pub mod config;
pub mod error;
pub mod experiment;
pub mod lattice_drying;
pub mod limits;
pub mod memory;
pub mod output;
pub mod pack;
pub mod plot;
pub mod protocol;
pub mod reproduce;
pub mod soil_figures;
pub mod table_io;
pub mod tables;
pub mod triaxial;
pub mod units;
