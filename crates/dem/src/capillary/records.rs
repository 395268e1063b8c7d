//! Records of the current bridges, for outputs (VTK, bridge lists, water).

use glam::DVec3;
use serde::Serialize;

use super::Capillary;
use crate::neighbours::Pairs;
use crate::state::State;

/// One liquid bridge, for outputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BridgeRecord {
    /// First sphere.
    pub i: u32,
    /// Second sphere.
    pub j: u32,
    /// Unit branch vector from i to j.
    pub normal: DVec3,
    /// Centre distance |l| (m).
    pub branch_length: f64,
    /// Surface gap (m), < 0 when overlapping.
    pub gap: f64,
    /// Attractive force after fusion, F' (N).
    pub force: f64,
    /// Attractive force before fusion, F (N).
    pub force_raw: f64,
    /// Liquid volume (m³).
    pub volume: f64,
    /// Fusion number m.
    pub fusion: u32,
    /// Filling angle on sphere i (rad).
    pub delta_i: f64,
    /// Filling angle on sphere j (rad).
    pub delta_j: f64,
}

impl Capillary {
    /// Number of current bridges: the length of [`Capillary::records`].
    pub(crate) fn count(&self, pairs: &Pairs) -> usize {
        let n = pairs.len().min(self.n_pairs);
        pairs.bridge[..n].iter().filter(|&&b| b).count()
    }

    /// Records of the current bridges (volumes looked up from the table), from every
    /// pair's `normal`, `dist` and fusion number (`fusion`).
    pub(crate) fn records(
        &self,
        state: &State,
        pairs: &Pairs,
        (normal, dist, fusion): (&[DVec3], &[f64], &[u32]),
    ) -> Vec<BridgeRecord> {
        let s = &self.settings;
        (0..pairs.len().min(self.n_pairs))
            .filter(|&p| pairs.bridge[p])
            .map(|p| {
                let (i, j) = (pairs.i[p], pairs.j[p]);
                let (ri, rj) = (state.radius[i as usize], state.radius[j as usize]);
                let d = dist[p];
                let sc = s.scale(ri, rj);
                let volume = s
                    .table
                    .lookup(sc.r, sc.u_star, sc.length_star((d - ri - rj).max(0.0)))
                    .map_or(0.0, |b| sc.volume(b.volume_star));
                let m = fusion[p];
                let (force_raw, delta_i, delta_j) = self.evaluate(p, d, &state.radius, pairs);
                BridgeRecord {
                    i,
                    j,
                    normal: normal[p],
                    branch_length: d,
                    gap: d - ri - rj,
                    force: force_raw * s.rule.factor(m),
                    force_raw,
                    volume,
                    fusion: m,
                    delta_i,
                    delta_j,
                }
            })
            .collect()
    }
}
