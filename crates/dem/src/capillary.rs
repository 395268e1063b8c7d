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
//! keeps D_rupt and the values at the two s nodes around its current gap (the table's
//! segment API, `TableSpec::segment` and `TableSection::node`); the cache is refreshed
//! only when the gap crosses a node. The result equals the table's lookup to rounding
//! (docs/physics.md §2.11).
//! The stage runs inside the contact pass, pair by pair (`ChunkStage`, through
//! `contact::PairStage`), so a bridge's normal, distance and load are at hand there;
//! `Capillary::finish` then counts fusion numbers.
//! Fusion numbers are recounted every `SimParams::fusion_interval` steps and at every
//! `update_interactions`; when a bridge forms, its own and those of the bridges sharing
//! a sphere with it are counted at once (the only ones it can change).

mod cache;
pub mod fusion;
mod records;
mod share;
pub mod water;
pub mod wet_end;

pub(crate) use cache::CarryFusion;
pub use records::BridgeRecord;

use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use bridge::PairScale;
use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::contact::{Geometry, PairBuffers, PairLoad, PairStage, Slots, gap_touches, touching};
use crate::neighbours::{Adjacency, Pairs};
use crate::par::{fixed_bounds, split_at_bounds, split_window};
use crate::stress::{PairSums, SymmetricSums};
use cache::{EMPTY, NO_TABLE, PairCache, PairTable, lerp, locate};
use fusion::{FusionRule, SphereEnds};

/// Capillary parameters of a simulation. Its `suction` is the one owner of the suction
/// inside the engine: [`Simulation::set_suction`](crate::Simulation::set_suction)
/// changes it between states, and [`CapillarySettings::scale`] turns it into a pair's
/// dimensionless u* = Su·R2/γ, the only form the pair stage uses.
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

impl CapillarySettings {
    /// The dimensionless frame (r, R2, u*, 2πγR2) of the spheres with radii `ra`, `rb`
    /// (m) at the current suction: where the suction meets a pair.
    #[inline]
    pub fn scale(&self, ra: f64, rb: f64) -> PairScale {
        PairScale::new(ra, rb, self.suction, self.gamma)
    }
}

/// Add an attractive bridge force `fp` (N) along the branch (unit normal `n`, centre
/// distance `d`) to the pair's force on j, and its term F'·d n⊗n (symmetric) to the
/// capillary stress sums.
#[inline]
fn apply(load: &mut PairLoad, fp: f64, n: DVec3, d: f64, acc: &mut SymmetricSums) {
    load.force -= n * fp;
    acc.add(n * fp, n * d);
}

/// Per-pair capillary state: settings, per-pair caches (valid for one suction and one
/// pair list) and the recount's list of bridges.
#[derive(Debug)]
pub(crate) struct Capillary {
    settings: CapillarySettings,
    /// Per-pair caches of the pairs `window` (every pair in one process; a rank of a
    /// sample shared over ranks keeps those of the pairs it evaluates, `crate::dist`):
    /// `cache[k]` is pair `window.start + k`'s. Another pair's cache is filled when read.
    cache: Vec<PairCache>,
    tables: Vec<PairTable>,
    window: Range<usize>,
    /// Fusion number and force factor F'/F of the pairs `window` (valid where bridged),
    /// kept as the caches: `fusion[k]` is pair `window.start + k`'s.
    fusion: Vec<u32>,
    factor: Vec<f64>,
    /// The length of the pair list the per-pair state is for.
    n_pairs: usize,
    /// Fusion numbers must be recounted at the next evaluation.
    recount: bool,
    /// The bridged pairs of the last recount, ascending (its counts are kept in this order).
    geom_pairs: Vec<u32>,
}

/// What the capillary stage of one chunk leaves for [`Capillary::finish`]: the bridges
/// formed and broken (pair indices, in order) and the stress sums.
#[derive(Debug)]
pub(crate) struct ChunkBridges {
    formed: Vec<u32>,
    broken: Vec<u32>,
    sums: PairSums,
}

/// The capillary stage on one chunk of the pair list, run pair by pair inside the
/// contact pass (its slices are the chunk's; `base` is the chunk's first pair).
pub(crate) struct ChunkStage<'a> {
    settings: &'a CapillarySettings,
    spec: &'a bridge::TableSpec,
    /// The s segment and weight of D = 0 (`locate` of any gap ≤ 0).
    at_contact: (usize, f64),
    radius: &'a [f64],
    /// Bridges form within the rupture gap (`Geometry::All`): every pair is evaluated.
    all: bool,
    /// Apply the bridge forces (not in a step that recounts fusion numbers first).
    apply: bool,
    base: usize,
    bridge: &'a mut [bool],
    cache: &'a mut [PairCache],
    tables: &'a mut [PairTable],
    factor: &'a [f64],
    normal: &'a mut [DVec3],
    dist: &'a mut [f64],
    formed: Vec<u32>,
    broken: Vec<u32>,
    acc: SymmetricSums,
}

impl ChunkStage<'_> {
    /// What it leaves for [`Capillary::finish`].
    pub(crate) fn done(self) -> ChunkBridges {
        ChunkBridges {
            formed: self.formed,
            broken: self.broken,
            sums: self.acc.to_pair_sums(),
        }
    }
}

impl PairStage for ChunkStage<'_> {
    #[inline(always)]
    fn keeps(&self, k: usize) -> bool {
        self.all || self.bridge[k]
    }

    /// The four flags read as one slice (one bounds check).
    #[inline(always)]
    fn keeps4(&self, k: usize) -> i32 {
        if self.all {
            return 0xF;
        }
        let b: &[bool; 4] = self.bridge[k..k + 4].try_into().unwrap();
        (0..4).fold(0, |m, p| m | (i32::from(b[p]) << p))
    }

    /// Form, keep or break the bridge of pair k (a pair that neither touches nor is
    /// bridged, with formation at contact only, never comes here), keep its geometry,
    /// refresh its cache when its gap crossed an s node, and apply its force.
    #[inline(always)]
    fn pair(&mut self, k: usize, (i, j): (usize, usize), n: DVec3, d: f64, load: &mut PairLoad) {
        let settings = self.settings;
        let was = self.bridge[k];
        let pc = &mut self.cache[k];
        if pc.rupt.is_nan() {
            let (ri, rj) = (self.radius[i], self.radius[j]);
            if !(was || settings.form_within_rupture || touching(ri, rj, d)) {
                return;
            }
            (*pc, self.tables[k]) = Capillary::fill(settings, ri, rj);
        }
        let gap = d - pc.rsum;
        let contact = gap_touches(gap, pc.rsum);
        let now = (was || contact || settings.form_within_rupture) && (contact || gap <= pc.rupt);
        self.bridge[k] = now;
        let p = (self.base + k) as u32;
        if now && !was {
            self.formed.push(p);
        }
        if !now {
            if was {
                self.broken.push(p);
            }
            return;
        }
        (self.normal[k], self.dist[k]) = (n, d);
        // A touching bridge is evaluated at D = 0, the same segment for every pair.
        let (node, w) = if gap <= 0.0 {
            self.at_contact
        } else {
            locate(pc, gap, self.spec)
        };
        Capillary::at_node(settings, pc, &mut self.tables[k], node);
        if self.apply {
            let f = lerp(pc.force, w) * pc.scale;
            apply(load, f * self.factor[k], n, d, &mut self.acc);
        }
    }
}

impl Capillary {
    /// The cache of a pair of spheres with radii `ri`, `rj` (i, j in the pair's
    /// order) at `settings`, before its first segment: a pure function of them.
    #[inline(always)]
    fn fill(settings: &CapillarySettings, ri: f64, rj: f64) -> (PairCache, PairTable) {
        let sc = settings.scale(ri, rj);
        let rupt_star = settings.table.rupture_gap_star(sc.r, sc.u_star);
        let rupt = sc.length(rupt_star);
        let pc = PairCache {
            rupt,
            inv_rupt: if rupt > 0.0 { 1.0 / rupt } else { 0.0 },
            rsum: ri + rj,
            scale: sc.force_unit,
            ..EMPTY
        };
        let pt = PairTable {
            r: sc.r,
            u: sc.u_star,
            i_small: ri <= rj,
            ..NO_TABLE
        };
        (pc, pt)
    }

    /// Bring a filled cache to the s segment whose lower node is `node` (the table
    /// values there, a pure function of the pair's table coordinates and the node).
    #[inline(always)]
    fn at_node(settings: &CapillarySettings, pc: &mut PairCache, pt: &mut PairTable, node: usize) {
        if pc.node != node as u32 {
            let section = settings.table.section(pt.r, pt.u);
            let (lo, hi) = (section.node(node), section.node(node + 1));
            pc.node = node as u32;
            pc.force = [lo.force_star, hi.force_star];
            pt.delta = [[lo.delta1, hi.delta1], [lo.delta2, hi.delta2]];
        }
    }
}

impl Clone for Capillary {
    /// A copy with a fresh list of bridges for the fusion recount (scratch space).
    fn clone(&self) -> Self {
        Capillary {
            settings: self.settings.clone(),
            cache: self.cache.clone(),
            tables: self.tables.clone(),
            window: self.window.clone(),
            fusion: self.fusion.clone(),
            factor: self.factor.clone(),
            n_pairs: self.n_pairs,
            recount: self.recount,
            geom_pairs: Vec::new(),
        }
    }
}

/// What a checkpoint keeps of the capillary state: the settings but the table, and the
/// fusion numbers with their force factors (history: between recounts a bridge applies
/// the factor of its last count; an unbridged pair has m = 0, factor 1). The per-pair table
/// caches are left out: each is a pure function of its pair's radii, the suction and the
/// table, refilled with the same values when its bridge is next evaluated, and an empty
/// cache of an unbridged pair changes no decision of [`Capillary::stage`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct CapillaryHistory {
    gamma: f64,
    suction: f64,
    rule: FusionRule,
    form_within_rupture: bool,
    fusion: Vec<u32>,
    factor: Vec<f64>,
    recount: bool,
}

impl CapillaryHistory {
    /// Number of pairs it holds history for.
    pub(crate) fn len(&self) -> usize {
        self.fusion.len()
    }

    /// Whether its per-pair vectors agree in length.
    pub(crate) fn is_consistent(&self) -> bool {
        self.factor.len() == self.fusion.len()
    }
}

impl Capillary {
    /// The state a checkpoint keeps, with every pair's fusion number and force factor
    /// (`whole`: [`Capillary::kept`] of one process, gathered over the ranks of a
    /// shared sample).
    pub(crate) fn history(&self, (fusion, factor): (&[u32], &[f64])) -> CapillaryHistory {
        let s = &self.settings;
        CapillaryHistory {
            gamma: s.gamma,
            suction: s.suction,
            rule: s.rule,
            form_within_rupture: s.form_within_rupture,
            fusion: fusion.to_vec(),
            factor: factor.to_vec(),
            recount: self.recount,
        }
    }

    /// The fusion numbers and force factors kept here, of the pairs of the window, when
    /// they are those of a list of `n_pairs` pairs.
    pub(crate) fn kept(&self, n_pairs: usize) -> Option<(&[u32], &[f64], Range<usize>)> {
        (self.n_pairs == n_pairs).then(|| (&self.fusion[..], &self.factor[..], self.window.clone()))
    }

    /// Keep every pair's state from now on, with every pair's fusion numbers and force
    /// factors `whole` (a rank of a shared sample going on alone).
    pub(crate) fn keep_whole(&mut self, (fusion, factor): (Vec<u32>, Vec<f64>)) {
        let recount = self.recount;
        self.rewindow(0..self.n_pairs);
        (self.fusion, self.factor, self.recount) = (fusion, factor, recount);
    }

    /// The capillary state of `history` with the bridge table `table` (the one it was
    /// saved with), its caches empty.
    pub(crate) fn from_history(history: CapillaryHistory, table: Arc<bridge::Table>) -> Self {
        let n = history.len();
        Capillary {
            settings: CapillarySettings {
                table,
                gamma: history.gamma,
                suction: history.suction,
                rule: history.rule,
                form_within_rupture: history.form_within_rupture,
            },
            cache: vec![EMPTY; n],
            tables: vec![NO_TABLE; n],
            window: 0..n,
            fusion: history.fusion,
            factor: history.factor,
            n_pairs: n,
            recount: history.recount,
            geom_pairs: Vec::new(),
        }
    }

    pub(crate) fn new(settings: CapillarySettings) -> Self {
        Capillary {
            settings,
            cache: Vec::new(),
            tables: Vec::new(),
            window: 0..0,
            fusion: Vec::new(),
            factor: Vec::new(),
            n_pairs: 0,
            recount: true,
            geom_pairs: Vec::new(),
        }
    }

    pub(crate) fn settings(&self) -> &CapillarySettings {
        &self.settings
    }

    /// Replace the settings. The per-pair caches are dropped when the table, γ or the
    /// suction change (they depend on them); a new fusion rule only asks for a recount,
    /// a new formation rule for nothing.
    pub(crate) fn set_settings(&mut self, settings: CapillarySettings) {
        let old = &self.settings;
        let same_bridges = Arc::ptr_eq(&old.table, &settings.table)
            && old.gamma == settings.gamma
            && old.suction == settings.suction;
        let same_rule = old.rule == settings.rule;
        self.settings = settings;
        if !same_bridges {
            self.invalidate(self.n_pairs, self.window.clone());
        } else if !same_rule {
            self.recount = true;
        }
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
                let sc = s.scale(radius(a), radius(b));
                d = d.max(sc.length(s.table.rupture_gap_star(sc.r, sc.u_star)));
            }
        }
        1.05 * d
    }

    /// Start the capillary stage of a step on a list of `n_pairs` pairs whose pairs
    /// `window` this process evaluates (all of them, but in a sample shared over ranks)
    /// and keeps the caches of (the caches and fusion numbers are dropped when the list
    /// is not theirs); returns whether the fusion numbers are recounted in this step
    /// (`recount`, or caches dropped), in which case the bridge forces are applied by
    /// [`Capillary::finish`], after the count.
    pub(crate) fn begin(&mut self, n_pairs: usize, recount: bool, window: Range<usize>) -> bool {
        if self.n_pairs != n_pairs {
            self.invalidate(n_pairs, window);
        } else if self.window != window {
            self.rewindow(window);
        }
        recount || self.recount
    }

    /// The capillary stage of each chunk of the pair list (`bounds`), to run inside the
    /// contact pass ([`crate::contact::forces`]) on the chunks of the window of
    /// [`Capillary::begin`] (the others get no caches): it forms, keeps or breaks the bridges
    /// of the pairs it is given, keeps their geometry in `normal`, `dist` (those of the
    /// window, in order), and, unless
    /// `exact` (see [`Capillary::begin`]), adds each bridge's F' (attractive, along −n on
    /// j) to its pair's force and its term to the capillary stress sums. Each bridge
    /// applies its last m (a new bridge m = 0, that of every unbridged pair).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn chunk_stages<'a>(
        &'a mut self,
        radius: &'a [f64],
        geometry: Geometry,
        exact: bool,
        bridge: &'a mut [bool],
        bounds: &[u32],
        normal: &'a mut [DVec3],
        dist: &'a mut [f64],
    ) -> Vec<ChunkStage<'a>> {
        let settings = &self.settings;
        let spec = settings.table.spec();
        let factor = &self.factor;
        let at_contact = spec.segment(0.0);
        let parts = split_at_bounds(bridge, bounds)
            .into_iter()
            .zip(split_window(&mut self.cache, bounds, &self.window))
            .zip(split_window(&mut self.tables, bounds, &self.window))
            .zip(split_window(normal, bounds, &self.window))
            .zip(split_window(dist, bounds, &self.window));
        parts
            .zip(bounds.windows(2))
            .map(
                |(((((bridge, cache), tables), normal), dist), w)| ChunkStage {
                    settings,
                    spec,
                    at_contact,
                    radius,
                    all: geometry == Geometry::All,
                    apply: !exact,
                    base: w[0] as usize,
                    bridge,
                    cache,
                    tables,
                    factor: match (w[0] as usize).checked_sub(self.window.start) {
                        Some(a) if (w[1] as usize) <= self.window.end => {
                            &factor[a..a + (w[1] - w[0]) as usize]
                        }
                        _ => &[],
                    },
                    normal,
                    dist,
                    formed: Vec::new(),
                    broken: Vec::new(),
                    acc: SymmetricSums::default(),
                },
            )
            .collect()
    }

    /// End the capillary stage of a step whose chunk stages gave `parts`: a broken
    /// bridge's pair goes back to m = 0; with `exact`, the fusion numbers are recounted
    /// and the bridge forces applied; otherwise the bridges that a new bridge can change
    /// (itself and those sharing one of its spheres, found through `adjacency`) are
    /// counted (a new bridge needs its m; a broken one leaves its neighbours' m one too
    /// high until the next recount). Returns each chunk's sums of the capillary stress
    /// (1/V) Σ F'·|l| n⊗n (positive for attraction); with `exact`, those of the chunks
    /// of the window only (the forces of the others' bridges are not applied: a sample
    /// shared over ranks exchanges them, the others' sums are zero here). The normals and
    /// distances are read from `buf` where `slots` places them; a count shared over
    /// ranks (`shared`) counts the ends on this rank's spheres only.
    pub(crate) fn finish(
        &mut self,
        exact: bool,
        parts: Vec<ChunkBridges>,
        (radius, pairs): (&[f64], &Pairs),
        (buf, slots): (&mut PairBuffers, Slots),
        (adjacency, shared): (&Adjacency, Option<SharedCount>),
    ) -> Vec<PairSums> {
        // An unbridged pair's force factor is 1, whatever its history, so the step of a
        // bridge's formation (which applies the factor before its count) does not
        // depend on how long its pair has been listed (and a trimmed list, which drops
        // unbridged pairs, changes nothing).
        for &p in parts.iter().flat_map(|p| &p.broken) {
            self.set_fusion(p, 0);
        }
        if !exact {
            let formed: Vec<u32> = parts
                .iter()
                .flat_map(|p| p.formed.iter().copied())
                .collect();
            if !formed.is_empty() {
                let geometry = (&buf.normal[..], &buf.dist[..], slots);
                self.count_fusion_near(&formed, (radius, pairs), geometry, (adjacency, shared));
            }
            return parts.into_iter().map(|p| p.sums).collect();
        }
        let geometry = (&buf.normal[..], &buf.dist[..], slots);
        self.count_fusion((radius, pairs), geometry, (adjacency, shared));
        let spec = self.settings.table.spec();
        let (factor, bridge) = (&self.factor, &pairs.bridge);
        let bounds = &pairs.chunk_start;
        let window = &self.window;
        let kept = split_window(&mut self.cache, bounds, window);
        let from = buf.load_from;
        let normal = PairBuffers::window_of(&mut buf.normal, from, window);
        let dist = PairBuffers::window_of(&mut buf.dist, from, window);
        let (normal, dist) = (&*normal, &*dist);
        let load = PairBuffers::window_of(&mut buf.load, from, window);
        (split_window(load, bounds, window), kept)
            .into_par_iter()
            .enumerate()
            .map(|(c, (force, cache))| {
                let base = bounds[c] as usize;
                let mut acc = SymmetricSums::default();
                if base < window.start || bounds[c + 1] as usize > window.end {
                    return acc.to_pair_sums();
                }
                for ((k, f), pc) in force.iter_mut().enumerate().zip(cache.iter()) {
                    let (p, e) = (base + k, base + k - window.start);
                    if bridge[p] {
                        let (_, w) = locate(pc, dist[e] - pc.rsum, spec);
                        let fp = lerp(pc.force, w) * pc.scale;
                        apply(f, fp * factor[e], normal[e], dist[e], &mut acc);
                    }
                }
                debug_assert_eq!(cache.len(), force.len());
                acc.to_pair_sums()
            })
            .collect()
    }

    /// Count the fusion numbers that the bridges `formed` this step can change: their
    /// own and those of every bridge with an end on one of their spheres (m counts
    /// overlaps on a bridge's two spheres only, §3), on their spheres exactly as
    /// [`Capillary::count_fusion`] counts every bridge; the other bridges keep their m
    /// until the next full recount. Shared over ranks, each counts the ends on its
    /// spheres and the counts are added (integers: the same numbers).
    fn count_fusion_near(
        &mut self,
        formed: &[u32],
        (radius, pairs): (&[f64], &Pairs),
        geometry: (&[DVec3], &[f64], Slots),
        (adjacency, shared): (&Adjacency, Option<SharedCount>),
    ) {
        let near = bridges_on_spheres_of(formed, pairs, adjacency);
        let here = |s: &u32| {
            shared
                .as_ref()
                .is_none_or(|c| c.spheres.contains(&(*s as usize)))
        };
        let spheres: Vec<u32> = ends_of(&near, pairs).into_iter().filter(here).collect();
        let sphere = |k: usize| spheres[k] as usize;
        let on: (usize, &(dyn Fn(usize) -> usize + Sync)) = (spheres.len(), &sphere);
        let mut counts = self.count_ends(on, &near, (radius, pairs), geometry, adjacency);
        if let Some(c) = &shared {
            (c.sum)(&mut counts);
        }
        for (&p, m) in near.iter().zip(counts) {
            self.set_fusion(p, m);
        }
    }

    /// The overlaps of the bridge ends on each of `n` spheres (`sphere(k)`, in parallel
    /// over chunks of them), found through `adjacency`, added up for each bridge of
    /// `bridges` (ascending; the other bridges' ends are counted against, not for).
    fn count_ends(
        &self,
        (n, sphere): (usize, &(dyn Fn(usize) -> usize + Sync)),
        bridges: &[u32],
        (radius, pairs): (&[f64], &Pairs),
        (normal, dist, slots): (&[DVec3], &[f64], Slots),
        adjacency: &Adjacency,
    ) -> Vec<u32> {
        let counts: Vec<AtomicU32> = (0..bridges.len()).map(|_| AtomicU32::new(0)).collect();
        fixed_bounds(n).par_windows(2).for_each(|w| {
            let mut on = SphereEnds::default();
            for s in (w[0] as usize..w[1] as usize).map(sphere) {
                on.clear();
                for (p, on_i) in bridges_on(s as u32, pairs, adjacency) {
                    let e = slots.at(p as usize);
                    let (_, delta_i, delta_j) = self.evaluate(p as usize, dist[e], radius, pairs);
                    match on_i {
                        true => on.push(p, normal[e], delta_i),
                        false => on.push(p, -normal[e], delta_j),
                    }
                }
                for (p, fused) in on.count().filter(|&(_, f)| f > 0) {
                    if let Ok(k) = bridges.binary_search(&p) {
                        counts[k].fetch_add(fused, Ordering::Relaxed);
                    }
                }
            }
        });
        counts.into_iter().map(AtomicU32::into_inner).collect()
    }

    /// Set pair `p`'s fusion number `m` and its force factor, when it is kept here.
    fn set_fusion(&mut self, p: u32, m: u32) {
        if let Some(k) = (p as usize).checked_sub(self.window.start)
            && k < self.fusion.len()
        {
            (self.fusion[k], self.factor[k]) = (m, self.settings.rule.factor(m));
        }
    }

    /// The spheres of the bridges whose fusion numbers [`Capillary::finish`] counts when
    /// bridges `formed` (not in a recount step): those with an end on a sphere of a
    /// formed one (sorted). Their bridges' normals and distances are read.
    pub(crate) fn near_spheres(formed: &[u32], pairs: &Pairs, adjacency: &Adjacency) -> Vec<u32> {
        ends_of(&bridges_on_spheres_of(formed, pairs, adjacency), pairs)
    }

    /// Recount the fusion number of every bridge, sphere by sphere
    /// ([`Capillary::count_ends`]). Shared over ranks, each counts the ends on its own
    /// spheres and the integer parts are added.
    fn count_fusion(
        &mut self,
        (radius, pairs): (&[f64], &Pairs),
        geometry: (&[DVec3], &[f64], Slots),
        (adjacency, shared): (&Adjacency, Option<SharedCount>),
    ) {
        let spheres = shared
            .as_ref()
            .map_or(0..radius.len(), |s| s.spheres.clone());
        let mut bridges = std::mem::take(&mut self.geom_pairs);
        bridges.clear();
        bridges.par_extend(
            (0..pairs.len() as u32)
                .into_par_iter()
                .filter(|&p| pairs.bridge[p as usize]),
        );
        let sphere = |k: usize| spheres.start + k;
        let on: (usize, &(dyn Fn(usize) -> usize + Sync)) = (spheres.len(), &sphere);
        let mut counted = self.count_ends(on, &bridges, (radius, pairs), geometry, adjacency);
        if let Some(s) = &shared {
            // Every rank's parts, bridge by bridge in `geom_pairs` order, added.
            (s.sum)(&mut counted);
        }
        for (&p, &m) in bridges.iter().zip(&counted) {
            self.set_fusion(p, m);
        }
        self.geom_pairs = bridges;
        self.recount = false;
    }
}

/// A fusion count shared over the ranks of a sample: this rank counts the bridge ends
/// on its `spheres`, and `sum` adds every rank's counts in place (integers: the same
/// numbers whatever the split).
pub(crate) struct SharedCount<'a> {
    pub(crate) spheres: std::ops::Range<usize>,
    pub(crate) sum: &'a dyn Fn(&mut [u32]),
}

/// The bridged pairs with an end on sphere `s`, with whether it is their sphere i.
fn bridges_on<'a>(
    s: u32,
    pairs: &'a Pairs,
    adjacency: &'a Adjacency,
) -> impl Iterator<Item = (u32, bool)> + 'a {
    let s = s as usize;
    let as_i = adjacency.as_i_start[s]..adjacency.as_i_start[s + 1];
    let as_j =
        &adjacency.as_j[adjacency.as_j_start[s] as usize..adjacency.as_j_start[s + 1] as usize];
    as_i.map(|p| (p, true))
        .chain(as_j.iter().map(|&p| (p, false)))
        .filter(|&(p, _)| pairs.bridge[p as usize])
}

/// The spheres of the pairs `of` (sorted, once each).
fn ends_of(of: &[u32], pairs: &Pairs) -> Vec<u32> {
    let mut spheres: Vec<u32> = of
        .iter()
        .flat_map(|&p| [pairs.i[p as usize], pairs.j[p as usize]])
        .collect();
    spheres.sort_unstable();
    spheres.dedup();
    spheres
}

/// The bridged pairs with an end on a sphere of one of the pairs `of` (sorted, once each).
fn bridges_on_spheres_of(of: &[u32], pairs: &Pairs, adjacency: &Adjacency) -> Vec<u32> {
    let spheres = ends_of(of, pairs);
    let mut near: Vec<u32> = spheres
        .iter()
        .flat_map(|&s| bridges_on(s, pairs, adjacency).map(|(p, _)| p))
        .collect();
    near.sort_unstable();
    near.dedup();
    near
}
