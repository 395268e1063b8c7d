//! Discrete element engine for capillary DEM of unsaturated granular materials.
//!
//! Spheres in a periodic cuboid cell driven by a homogeneous (diagonal) velocity
//! gradient, the paper's linear contact law with Cundall local damping, leapfrog
//! integration, stress control of the cell, Love–Weber stress tensors, and the
//! capillary (liquid bridge) interaction.
//!
//! One [`Simulation::step`] runs the named stages of [`Stage`] in order:
//! neighbours → contact (geometry, contact law and, in a wet step, the bridges, in one
//! pass) → capillary (fusion counts) → cell control → integration. Per-pair work is done in parallel into pair arrays and gathered per
//! sphere over a CSR adjacency list, with fixed-size chunks reduced in order, so a run
//! is bit-for-bit reproducible for a given input, whatever the number of threads.
//!
//! Numerical choices (docs/physics.md §3.4, §5, §7.3, §8.1):
//! - time step 0.3·min_i √(m_i/(2E·r_i)) (2E·r_i bounds k_n of any pair of sphere i);
//!   optional density scaling m_i ∝ r_i;
//! - spheres count as touching when their gap is below 1e-9·(r_i + r_j), so exactly
//!   touching lattices keep their contacts (and bridges form there) despite rounding;
//! - the tangential spring is projected onto the new tangent plane each step, without
//!   re-normalisation (the loss is second order in the per-step rotation);
//! - lever arms are the radii; no rolling resistance;
//! - the servo moves each axis by gain·(σ − σ*)/K per step, K the contact stiffness
//!   estimate (1/V)Σ k_n n_k² l_k², limited to 2e-4 strain per step;
//! - the unbalanced-force ratio divides the mean resultant on spheres by the mean force
//!   over pairs carrying any (contact or capillary) force;
//! - fusion numbers are recounted every `SimParams::fusion_interval` (50) steps and at
//!   every `update_interactions`; a new bridge's and those of the bridges sharing one of
//!   its spheres are counted when it forms.

pub mod capillary;
pub mod cell;
pub mod contact;
pub mod damping;
pub mod dist;
pub mod equilibrium;
pub mod generate;
pub mod integrator;
#[cfg(target_arch = "x86_64")]
mod lanes;
pub mod lattice;
pub mod material;
pub mod neighbours;
pub mod observe;
pub mod order;
pub mod packing_io;
mod par;
mod prefetch;
pub mod psd;
pub mod servo;
pub mod simulation;
pub mod snapshot;
pub mod state;
pub mod stress;
pub mod timers;
mod wire;

pub use equilibrium::{Equilibrium, EquilibriumReport, Progress};
pub use material::Material;

/// Volume 4/3·π·r³ of a sphere of radius `r` (m³).
#[inline]
pub fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}
pub use observe::ContactRecord;
pub use packing_io::{Packing, PackingError};
pub use servo::{Control, ServoParams};
pub use simulation::{SimError, SimParams, Simulation};
pub use snapshot::{Snapshot, SnapshotError};
pub use stress::StressReport;
pub use timers::{Stage, Timers};
