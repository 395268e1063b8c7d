//! Discrete element engine for capillary DEM of unsaturated granular materials.
//!
//! Spheres in a periodic cuboid cell driven by a homogeneous (diagonal) velocity
//! gradient, the paper's linear contact law with Cundall local damping, leapfrog
//! integration, stress control of the cell, Love–Weber stress tensors, and the
//! capillary (liquid bridge) interaction.
//!
//! One [`Simulation::step`] runs the named stages of [`Stage`] in order:
//! neighbours → contact geometry → contact forces → capillary forces → cell control →
//! integration. Per-pair work is done in parallel into pair arrays and gathered per
//! sphere over a CSR adjacency list, with fixed-size chunks reduced in order, so a run
//! is bit-for-bit reproducible for a given input, whatever the number of threads.

pub mod capillary;
pub mod cell;
pub mod contact;
pub mod damping;
pub mod generate;
pub mod integrator;
pub mod lattice;
pub mod material;
pub mod neighbours;
pub mod packing_io;
mod par;
pub mod psd;
pub mod servo;
pub mod simulation;
pub mod state;
pub mod stress;
pub mod timers;

pub use material::Material;
pub use packing_io::{Packing, PackingError};
pub use servo::{Control, ServoParams};
pub use simulation::{
    ContactRecord, Equilibrium, EquilibriumReport, Progress, SimError, SimParams, Simulation,
};
pub use stress::StressReport;
pub use timers::{Stage, Timers};
