//! What the capillary stage of a rank's chunks leaves for the other ranks of a shared
//! sample (`crate::dist`): each chunk's bridges formed and broken and its stress sums.
//! The per-pair caches do not travel: each rank refills the caches it reads
//! ([`Capillary::refresh`]).

use std::ops::Range;

use rayon::prelude::*;

use super::cache::{PairCache, PairTable, locate};
use super::{Capillary, ChunkBridges};
use crate::neighbours::Pairs;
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

impl Capillary {
    /// Bring the caches of the bridged pairs outside `evaluated` (the pairs of the
    /// chunks this rank evaluated), every one or those `listed`, to what the pair stage
    /// of the rank that evaluated them left: filled, and at the s segment of their
    /// distance `dist` (received from that rank). A cache is a pure function of its
    /// pair's radii, the settings and that segment, so every rank's refill gives the
    /// evaluating rank's values, bit for bit (the stage's own [`Capillary::fill`] and
    /// [`Capillary::at_node`]).
    pub(crate) fn refresh(
        &mut self,
        evaluated: Range<usize>,
        radius: &[f64],
        pairs: &Pairs,
        dist: &[f64],
        listed: Option<&[u32]>,
    ) {
        let settings = &self.settings;
        let spec = settings.table.spec();
        let at_contact = spec.segment(0.0);
        let refill = |p: usize, pc: &mut PairCache, pt: &mut PairTable| {
            if pc.rupt.is_nan() {
                let (ri, rj) = (radius[pairs.i[p] as usize], radius[pairs.j[p] as usize]);
                (*pc, *pt) = Capillary::fill(settings, ri, rj);
            }
            let gap = dist[p] - pc.rsum;
            let (node, _) = if gap <= 0.0 {
                at_contact
            } else {
                locate(pc, gap, spec)
            };
            Capillary::at_node(settings, pc, pt, node);
        };
        let n = pairs.len().min(self.cache.len());
        let wanted = |p: usize| p < n && pairs.bridge[p] && !evaluated.contains(&p);
        match listed {
            Some(listed) => {
                for p in listed.iter().map(|&p| p as usize).filter(|&p| wanted(p)) {
                    refill(p, &mut self.cache[p], &mut self.tables[p]);
                }
            }
            None => (&mut self.cache[..n], &mut self.tables[..n])
                .into_par_iter()
                .enumerate()
                .filter(|(p, _)| wanted(*p))
                .for_each(|(p, (pc, pt))| refill(p, pc, pt)),
        }
    }
}
