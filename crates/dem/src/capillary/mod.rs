//! Capillary interaction: liquid bridges in the DEM step.
//!
//! A bridge forms at contact (gap ≤ 0), or, with `form_within_rupture` (the first
//! state of a drying path), at every listed pair within its rupture gap. It persists
//! while its gap stays within D_rupt at the current suction and breaks beyond it.
//! Overlapping spheres are evaluated at D = 0. The force F = F*·2πγR2 from the bridge
//! table acts attractively along the branch, reduced by fusion to F' = F·rule(m).
//!
//! Lookups are cached per pair: at a fixed suction each pair's (r, u*) is fixed, and the
//! table is piecewise linear in s = √(1 − D/D_rupt) between its s nodes, so each pair
//! keeps D_rupt and the values at the two s nodes around its current gap; the cache is
//! refreshed only when the gap crosses a node. The result equals the table's lookup.

pub mod fusion;
pub mod water;

use std::sync::Arc;

use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::contact::{PairBuffers, touching};
use crate::neighbours::Pairs;
use crate::par::CHUNK;
use crate::state::State;
use crate::stress::{PairSums, outer};
use fusion::{BridgeGeom, FusionRule, FusionWorkspace};

/// Capillary parameters of a simulation.
#[derive(Debug, Clone)]
pub struct CapillarySettings {
    /// Bridge table covering the packing's radius ratios and dimensionless suctions.
    pub table: Arc<bridge::Table>,
    /// Surface tension γ (N/m).
    pub gamma: f64,
    /// Suction Su = u_a − u_w (Pa), ≥ 0.
    pub suction: f64,
    /// Force reduction by fusion.
    pub rule: FusionRule,
    /// Form bridges at every pair within its rupture gap (drying initialisation).
    pub form_within_rupture: bool,
}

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

/// Table values at the two s nodes bracketing a pair's gap.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    /// Lower node index, `u32::MAX` when not cached.
    node: u32,
    /// (F*, δ1, δ2) at nodes `node` and `node + 1`.
    lo: [f64; 3],
    hi: [f64; 3],
}

const NO_SEGMENT: Segment = Segment {
    node: u32::MAX,
    lo: [0.0; 3],
    hi: [0.0; 3],
};

/// Dimensionless coordinates of a pair: r = R2/R1 ≥ 1, R2, u* = Su·R2/γ.
#[inline]
fn pair_coords(ri: f64, rj: f64, suction: f64, gamma: f64) -> (f64, f64, f64) {
    let (r1, r2) = if ri <= rj { (ri, rj) } else { (rj, ri) };
    (r2 / r1, r2, suction * r2 / gamma)
}

/// Per-pair capillary state: settings, per-pair caches (valid for one suction and one
/// pair list) and the fusion workspace.
#[derive(Debug)]
pub(crate) struct Capillary {
    settings: CapillarySettings,
    /// D_rupt per pair (m); NaN when not computed.
    rupture: Vec<f64>,
    segment: Vec<Segment>,
    /// Raw force F (N) and filling angles on i and j, per pair (valid where bridged).
    raw: Vec<[f64; 3]>,
    /// Bridge slot per pair (index into `geoms`), `u32::MAX` when none.
    slot: Vec<u32>,
    geoms: Vec<BridgeGeom>,
    fusion: Vec<u32>,
    workspace: FusionWorkspace,
}

impl Clone for Capillary {
    /// A copy with a fresh fusion workspace (its buffers are scratch space).
    fn clone(&self) -> Self {
        Capillary {
            settings: self.settings.clone(),
            rupture: self.rupture.clone(),
            segment: self.segment.clone(),
            raw: self.raw.clone(),
            slot: self.slot.clone(),
            geoms: self.geoms.clone(),
            fusion: self.fusion.clone(),
            workspace: FusionWorkspace::new(),
        }
    }
}

impl Capillary {
    pub(crate) fn new(settings: CapillarySettings) -> Self {
        Capillary {
            settings,
            rupture: Vec::new(),
            segment: Vec::new(),
            raw: Vec::new(),
            slot: Vec::new(),
            geoms: Vec::new(),
            fusion: Vec::new(),
            workspace: FusionWorkspace::new(),
        }
    }

    pub(crate) fn settings(&self) -> &CapillarySettings {
        &self.settings
    }

    /// Replace the settings; the per-pair caches are dropped.
    pub(crate) fn set_settings(&mut self, settings: CapillarySettings) {
        self.settings = settings;
        self.invalidate(self.rupture.len());
    }

    pub(crate) fn set_suction(&mut self, suction: f64) {
        self.settings.suction = suction;
        self.invalidate(self.rupture.len());
    }

    pub(crate) fn set_form_within_rupture(&mut self, on: bool) {
        self.settings.form_within_rupture = on;
    }

    /// Drop the per-pair caches (new pair list or new suction).
    pub(crate) fn invalidate(&mut self, n_pairs: usize) {
        self.rupture.clear();
        self.rupture.resize(n_pairs, f64::NAN);
        self.segment.clear();
        self.segment.resize(n_pairs, NO_SEGMENT);
        self.raw.resize(n_pairs, [0.0; 3]);
        self.slot.resize(n_pairs, u32::MAX);
    }

    /// Largest rupture gap (m) between spheres with radii in [r_min, r_max] at the
    /// current suction, from a 24×24 grid of radius pairs plus 5 %: the interaction
    /// range the neighbour list must cover.
    pub(crate) fn interaction_range(&self, r_min: f64, r_max: f64) -> f64 {
        const N: usize = 24;
        let s = &self.settings;
        let radius = |k: usize| r_min + (r_max - r_min) * k as f64 / (N - 1) as f64;
        let mut d: f64 = 0.0;
        for a in 0..N {
            for b in a..N {
                let (r, r2, u) = pair_coords(radius(a), radius(b), s.suction, s.gamma);
                d = d.max(s.table.rupture_gap_star(r, u) * r2);
            }
        }
        1.05 * d
    }

    /// The capillary stage: form, keep or break bridges, evaluate forces, count fusion,
    /// add F' (attractive, along −n on j) to the pair forces, and return the sums of the
    /// capillary stress (1/V) Σ F'·|l| n⊗n (positive for attraction).
    pub(crate) fn stage(
        &mut self,
        state: &State,
        pairs: &mut Pairs,
        buf: &mut PairBuffers,
    ) -> PairSums {
        let n_pairs = pairs.len();
        if self.rupture.len() != n_pairs {
            self.invalidate(n_pairs);
        }
        let settings = &self.settings;
        let table = &*settings.table;
        let n_s = table.spec().n_s;
        let (pi, pj) = (&pairs.i, &pairs.j);
        let (normal, dist) = (&buf.normal, &buf.dist);
        let radius = &state.radius;
        // Bridges of each chunk, in pair order.
        let found: Vec<Vec<(u32, BridgeGeom)>> = (
            pairs.bridge.par_chunks_mut(CHUNK),
            self.rupture.par_chunks_mut(CHUNK),
            self.segment.par_chunks_mut(CHUNK),
            self.raw.par_chunks_mut(CHUNK),
        )
            .into_par_iter()
            .enumerate()
            .map(|(c, (bridge, rupture, segment, raw))| {
                let base = c * CHUNK;
                let mut out = Vec::new();
                for k in 0..bridge.len() {
                    let p = base + k;
                    let (i, j) = (pi[p] as usize, pj[p] as usize);
                    let (ri, rj) = (radius[i], radius[j]);
                    let d = dist[p];
                    let gap = d - ri - rj;
                    let contact = touching(ri, rj, d);
                    if !(bridge[k] || contact || settings.form_within_rupture) {
                        continue;
                    }
                    let (r, r2, u) = pair_coords(ri, rj, settings.suction, settings.gamma);
                    if rupture[k].is_nan() {
                        rupture[k] = table.rupture_gap_star(r, u) * r2;
                    }
                    let d_rupt = rupture[k];
                    bridge[k] = (bridge[k] || contact || settings.form_within_rupture)
                        && (contact || gap <= d_rupt);
                    if !bridge[k] {
                        continue;
                    }
                    // Position in the table's s axis and the bracketing nodes.
                    let xi = if d_rupt > 0.0 {
                        (gap.max(0.0) / d_rupt).min(1.0)
                    } else {
                        0.0
                    };
                    let t = (1.0 - xi).sqrt() * (n_s - 1) as f64;
                    let node = (t.floor() as usize).min(n_s - 2);
                    if segment[k].node != node as u32 {
                        let at = |m: usize| -> [f64; 3] {
                            let s = m as f64 / (n_s - 1) as f64;
                            let gap_star = d_rupt / r2 * (1.0 - s * s);
                            let b = table
                                .lookup(r, u, gap_star)
                                .unwrap_or_else(|| table.rupture_state(r, u));
                            [b.force_star, b.delta1, b.delta2]
                        };
                        segment[k] = Segment {
                            node: node as u32,
                            lo: at(node),
                            hi: at(node + 1),
                        };
                    }
                    let sg = &segment[k];
                    let w = t - node as f64;
                    let v = [0, 1, 2].map(|q| sg.lo[q] + w * (sg.hi[q] - sg.lo[q]));
                    let force = v[0] * std::f64::consts::TAU * settings.gamma * r2;
                    // δ1 lies on the smaller sphere.
                    let (delta_i, delta_j) = if ri <= rj { (v[1], v[2]) } else { (v[2], v[1]) };
                    raw[k] = [force, delta_i, delta_j];
                    out.push((
                        p as u32,
                        BridgeGeom {
                            i: i as u32,
                            j: j as u32,
                            normal: normal[p],
                            delta_i,
                            delta_j,
                        },
                    ));
                }
                out
            })
            .collect();
        self.slot.fill(u32::MAX);
        self.geoms.clear();
        for (p, g) in found.into_iter().flatten() {
            self.slot[p as usize] = self.geoms.len() as u32;
            self.geoms.push(g);
        }
        self.fusion.clear();
        self.fusion
            .extend_from_slice(self.workspace.compute(state.len(), &self.geoms));
        let (slot, fusion, raw, rule) = (&self.slot, &self.fusion, &self.raw, settings.rule);
        let sums: Vec<PairSums> = buf
            .force
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, force)| {
                let base = c * CHUNK;
                let mut acc = PairSums::default();
                for (k, f) in force.iter_mut().enumerate() {
                    let p = base + k;
                    if slot[p] == u32::MAX {
                        continue;
                    }
                    let fp = raw[p][0] * rule.factor(fusion[slot[p] as usize]);
                    let (n, d) = (normal[p], dist[p]);
                    *f -= n * fp;
                    acc.tensor += outer(n * fp, n * d);
                    acc.count += 1;
                    acc.force_sum += fp;
                }
                acc
            })
            .collect();
        PairSums::total(&sums)
    }

    /// Records of the current bridges (volumes looked up from the table).
    pub(crate) fn records(
        &self,
        state: &State,
        pairs: &Pairs,
        buf: &PairBuffers,
    ) -> Vec<BridgeRecord> {
        let s = &self.settings;
        (0..pairs.len().min(self.slot.len()))
            .filter(|&p| self.slot[p] != u32::MAX)
            .map(|p| {
                let (i, j) = (pairs.i[p], pairs.j[p]);
                let (ri, rj) = (state.radius[i as usize], state.radius[j as usize]);
                let d = buf.dist[p];
                let (r, r2, u) = pair_coords(ri, rj, s.suction, s.gamma);
                let volume = s
                    .table
                    .lookup(r, u, (d - ri - rj).max(0.0) / r2)
                    .map_or(0.0, |b| b.volume_star * r2 * r2 * r2);
                let m = self.fusion[self.slot[p] as usize];
                let [force_raw, delta_i, delta_j] = self.raw[p];
                BridgeRecord {
                    i,
                    j,
                    normal: buf.normal[p],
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
