//! What a sample shared over ranks (`dist`) adds to [`Simulation`]: bringing the other
//! ranks' spheres and pairs up to date where a whole sample is read, and gathering the
//! per-pair arrays each rank keeps for its own pairs.

use std::borrow::Cow;

use super::*;
use crate::contact::PairLoad;
use crate::observe::{carrying, resultants, unbalanced_ratio};

/// Every pair's fusion number and force factor.
pub(crate) type Fusion<'a> = (Cow<'a, [u32]>, Cow<'a, [f64]>);

impl Simulation {
    /// Give every rank of a shared sample every sphere's motion and resultant and the
    /// unbalanced-force ratio, after [`Simulation::advance`] (a collective call;
    /// nothing to do in one process). The springs, loads, normals and distances stay
    /// with the ranks that keep them: snapshots, contact and bridge records gather them.
    pub fn complete(&mut self) {
        if !std::mem::take(&mut self.pending) {
            return;
        }
        let Some(c) = dist::sample_comm() else {
            return;
        };
        if let Some(o) = &mut self.owner {
            let s = &mut self.state;
            let motion = vec![&mut s.pos[..], &mut s.vel, &mut s.angvel, &mut s.force];
            dist::share_motion(&*c, o, motion);
        }
        if let Some(o) = &self.owner {
            self.unbalanced = self.shared_unbalanced(&*c, o);
        }
    }

    /// Make a simulation shared over ranks whole on this rank, springs included, so
    /// that it can go on alone (a collective call: e.g. the samples of a triaxial
    /// matrix, sheared as independent jobs, one per rank; nothing to do in one process).
    pub fn detach(&mut self) {
        self.complete();
        if self.pairs.springs_window.is_some() {
            self.pairs = self.whole_pairs();
        }
        if self.owner.is_some() {
            if let Some(whole) = self.whole_reference() {
                self.neighbours.set_reference(whole);
            }
            self.buf.load = self.whole_loads().into_owned();
            let (normal, dist) = self.whole_geometry();
            (self.buf.normal, self.buf.dist) = (normal.into_owned(), dist.into_owned());
            let fusion = self
                .whole_fusion()
                .map(|(m, f)| (m.into_owned(), f.into_owned()));
            if let (Some(cap), Some(whole)) = (&mut self.capillary, fusion) {
                cap.keep_whole(whole);
            }
            self.buf.load_from = 0;
            self.owner = None;
        }
    }

    /// The pair list with every pair's spring: on a rank of a shared sample, which keeps
    /// its own pairs' only, gathered from every rank (a collective call).
    pub(crate) fn whole_pairs(&self) -> Pairs {
        let p = &self.pairs;
        match (p.springs_window.as_ref(), dist::sample_comm()) {
            (Some(_), Some(c)) => Pairs {
                i: p.i.clone(),
                j: p.j.clone(),
                shift: p.shift.clone(),
                shear: dist::gather_springs(&*c, &p.chunk_start, &p.shear),
                springs_window: None,
                bridge: p.bridge.clone(),
                chunk_start: p.chunk_start.clone(),
            },
            _ => p.clone(),
        }
    }

    /// The neighbour-list bookkeeping with every sphere's reference positions: on a rank
    /// of a sample shared over ranks, which keeps its own spheres', gathered from every
    /// rank (a collective call).
    pub(crate) fn whole_neighbours(&self) -> Neighbours {
        let mut whole = self.neighbours.clone();
        if let Some(reference) = self.whole_reference() {
            whole.set_reference(reference);
        }
        whole
    }

    /// Every sphere's reference position of the last neighbour build, gathered from
    /// every rank of a sample shared over ranks (a collective call; `None` in one
    /// process, which holds them).
    fn whole_reference(&self) -> Option<Vec<DVec3>> {
        let (c, o) = dist::sample_comm().zip(self.owner.as_ref())?;
        let (reference, _, _) = self.neighbours.reference();
        Some(dist::gather_spheres(&*c, o, reference))
    }

    /// Every pair's load of the last evaluated interactions: on a rank of a sample
    /// shared over ranks, which keeps those on its spheres only, gathered from every
    /// rank (a collective call: [`Simulation::contacts`] too).
    pub(crate) fn whole_loads(&self) -> Cow<'_, [PairLoad]> {
        match dist::sample_comm().zip(self.owner.as_ref()) {
            Some((c, o)) => dist::gather_loads(&*c, o, &self.buf.load).into(),
            None => self.buf.load[..].into(),
        }
    }

    /// Every pair's normal and distance of the last evaluated interactions (bridged
    /// pairs only are current; none when dry): on a rank of a sample shared over
    /// ranks, gathered from the ranks that keep them (a collective call).
    pub(crate) fn whole_geometry(&self) -> (Cow<'_, [DVec3]>, Cow<'_, [f64]>) {
        let geometry = (&self.buf.normal[..], &self.buf.dist[..]);
        match dist::sample_comm().zip(self.owner.as_ref()) {
            Some((c, o)) if self.capillary.is_some() => {
                let (normal, dist) = dist::gather_geometry(&*c, o, geometry);
                (normal.into(), dist.into())
            }
            _ => (geometry.0.into(), geometry.1.into()),
        }
    }

    /// Every pair's fusion number and force factor, when the capillary interaction is on
    /// (empty before it first evaluates the list): on a rank of a sample shared over
    /// ranks, which keeps those of its own pairs, gathered from every rank (a
    /// collective call).
    pub(crate) fn whole_fusion(&self) -> Option<Fusion<'_>> {
        let cap = self.capillary.as_ref()?;
        Some(match (cap.kept(self.pairs.len()), dist::sample_comm()) {
            (Some(kept), Some(c)) => {
                let (m, f) = dist::gather_fusion(&*c, &self.pairs.chunk_start, kept);
                (m.into(), f.into())
            }
            (Some((m, f, _)), None) => (m.into(), f.into()),
            (None, _) => (Cow::Borrowed(&[][..]), Cow::Borrowed(&[][..])),
        })
    }

    /// [`Simulation::unbalanced_force_ratio`] of a sample shared over `comm` (a
    /// collective call).
    pub(crate) fn shared_unbalanced(&self, comm: &dyn dist::Comm, own: &dist::Ownership) -> f64 {
        let (first, end) = own.own_spheres(comm);
        let pairs = dist::owned_pairs(Some(comm), &self.pairs.chunk_start);
        let from = self.buf.load_from;
        let load = &self.buf.load[pairs.start - from..pairs.end - from];
        let spheres = resultants(&self.state.force[first..end]);
        let lengths = dist::gather_lengths(comm, spheres, carrying(load));
        unbalanced_ratio(self.state.len(), lengths.spheres(), lengths.pairs())
    }
}
