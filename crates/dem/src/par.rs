//! Fixed-size work chunks: the unit of parallel work and of ordered reduction.
//!
//! Partial sums are computed per chunk and added in chunk order, so results do not
//! depend on the number of threads or on work stealing.

/// Number of pairs or spheres per parallel chunk.
pub(crate) const CHUNK: usize = 1024;
