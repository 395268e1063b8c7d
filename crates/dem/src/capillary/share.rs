//! What the capillary stage of a rank's chunks leaves for the other ranks of a shared
//! sample (`crate::dist`): each chunk's bridges formed and broken and its stress sums.
//! The per-pair caches do not travel: each rank keeps those of the pairs it evaluates
//! and fills any other it reads (`Capillary::evaluate`).

use super::ChunkBridges;
use crate::wire::{Reader, Wire};

impl ChunkBridges {
    /// Write the bridges formed and broken and the stress sums of one chunk.
    pub(crate) fn put(&self, out: &mut Wire) {
        out.list(&self.formed);
        out.list(&self.broken);
        out.sums(&self.sums);
    }

    /// Read what [`ChunkBridges::put`] wrote.
    pub(crate) fn get(r: &mut Reader) -> Self {
        ChunkBridges {
            formed: r.list(),
            broken: r.list(),
            sums: r.sums(),
        }
    }

    /// The pairs whose bridge formed in this chunk.
    pub(crate) fn formed(&self) -> &[u32] {
        &self.formed
    }

    /// The pairs whose bridge broke in this chunk.
    pub(crate) fn broken(&self) -> &[u32] {
        &self.broken
    }
}
