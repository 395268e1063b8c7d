//! Observation of a simulation: stresses, the unbalanced force, contacts, coordination
//! and volumes of the last evaluated interactions (docs/physics.md §6, §8, §9).

use glam::DVec3;
use serde::Serialize;

use crate::contact::{self, PairLoad};
use crate::dist;
use crate::simulation::Simulation;
use crate::stress::StressReport;

/// One touching pair, for outputs and tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactRecord {
    /// First sphere.
    pub i: u32,
    /// Second sphere.
    pub j: u32,
    /// Unit normal from i to j.
    pub normal: DVec3,
    /// Overlap r_i + r_j − |l| (m).
    pub overlap: f64,
    /// Contact force on j (N).
    pub force: DVec3,
}

impl Simulation {
    /// Stress tensors of the last evaluated interactions.
    pub fn stress(&self) -> StressReport {
        self.stress
    }

    /// Unbalanced-force ratio: mean resultant force on spheres over mean interaction
    /// force (pairs carrying contact or capillary force); infinite when none does.
    ///
    /// On a sample shared over ranks, after [`Simulation::advance`], a collective call:
    /// each rank's lengths of its own spheres' resultants and own pairs' forces travel,
    /// and every rank adds them in one process's order (the same bits); after
    /// [`Simulation::complete`] the value it computed so.
    pub fn unbalanced_force_ratio(&self) -> f64 {
        match dist::sample_comm().zip(self.owner.as_ref()) {
            Some(_) if !self.pending => self.unbalanced,
            Some((c, o)) => self.shared_unbalanced(&*c, o),
            None => {
                let n = self.state.len();
                unbalanced_ratio(n, resultants(&self.state.force), carrying(&self.buf.load))
            }
        }
    }

    /// Touching pairs of the last evaluated interactions, by input ids (i < j), sorted
    /// (on a sample shared over ranks a collective call: the loads are gathered).
    pub fn contacts(&self) -> Vec<ContactRecord> {
        self.assert_whole();
        let load = self.whole_loads();
        let mut out: Vec<ContactRecord> = (0..self.pairs.len())
            .filter_map(|p| {
                let (i, j) = (self.pairs.i[p], self.pairs.j[p]);
                let (ri, rj) = (self.state.radius[i as usize], self.state.radius[j as usize]);
                let (normal, d) =
                    contact::branch(&self.state.pos, &self.cell, i, j, self.pairs.shift[p]);
                let (i, j) = (self.ids[i as usize], self.ids[j as usize]);
                let sign = if i < j { 1.0 } else { -1.0 };
                contact::touching(ri, rj, d).then(|| ContactRecord {
                    i: i.min(j),
                    j: i.max(j),
                    normal: normal * sign,
                    overlap: ri + rj - d,
                    force: load[p].force * sign,
                })
            })
            .collect();
        out.sort_by_key(|c| (c.i, c.j));
        out
    }

    /// Coordination number 2·(touching pairs)/(spheres).
    pub fn coordination_number(&self) -> f64 {
        2.0 * self.contact_sums.count as f64 / self.state.len() as f64
    }

    /// Cell volume (m³).
    pub fn cell_volume(&self) -> f64 {
        self.cell.volume()
    }

    /// Solid volume Σ 4/3 π r³ (m³).
    pub fn solid_volume(&self) -> f64 {
        self.state.solid_volume()
    }

    /// Void volume: cell volume − solid volume (m³).
    pub fn void_volume(&self) -> f64 {
        self.cell_volume() - self.solid_volume()
    }

    /// Porosity: void volume / cell volume.
    pub fn porosity(&self) -> f64 {
        self.void_volume() / self.cell_volume()
    }
}

/// Mean of the `n` spheres' resultant lengths over the mean of the carrying pairs'
/// force lengths, each added in order.
pub(crate) fn unbalanced_ratio(
    n: usize,
    resultants: impl Iterator<Item = f64>,
    forces: impl Iterator<Item = f64>,
) -> f64 {
    let resultant = resultants.sum::<f64>() / n as f64;
    let (count, total) = forces.fold((0usize, 0.0), |(c, t), f| (c + 1, t + f));
    if count == 0 || total == 0.0 {
        return f64::INFINITY;
    }
    resultant / (total / count as f64)
}

/// The lengths of the resultants `force`, in order.
pub(crate) fn resultants(force: &[DVec3]) -> impl Iterator<Item = f64> + '_ {
    force.iter().map(|f| f.length())
}

/// The lengths of the forces of the pairs `load` that carry one, in order.
pub(crate) fn carrying(load: &[PairLoad]) -> impl Iterator<Item = f64> + '_ {
    load.iter()
        .map(|l| l.force)
        .filter(|f| *f != DVec3::ZERO)
        .map(DVec3::length)
}
