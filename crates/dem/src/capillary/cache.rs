//! The per-pair capillary caches: D_rupt, the force scale and the table values at the
//! two s nodes around each pair's gap (docs/physics.md §2.11), carried over neighbour
//! rebuilds and dropped when the suction changes.

use std::ops::Range;

use rayon::prelude::*;

use super::Capillary;
use crate::neighbours::Pairs;

/// How a rank of a shared sample carries the fusion numbers and force factors it keeps
/// (of the old list's pairs, window) to its pairs of a rebuilt list.
pub(crate) type CarryFusion<'a> =
    dyn Fn((&[u32], &[f64], Range<usize>)) -> (Vec<u32>, Vec<f64>) + 'a;

/// The per-step part of a pair's cache: rupture gap, force scale, and F* at the two s
/// nodes bracketing its current gap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PairCache {
    /// D_rupt (m); NaN when the cache is empty.
    pub(super) rupt: f64,
    /// 1/D_rupt (1/m), 0 when D_rupt = 0.
    pub(super) inv_rupt: f64,
    /// r_i + r_j (m).
    pub(super) rsum: f64,
    /// 2πγR2 (N): F = F*·scale.
    pub(super) scale: f64,
    /// Lower s node of the segment, `u32::MAX` when not cached.
    pub(super) node: u32,
    /// F* at nodes `node` and `node + 1`.
    pub(super) force: [f64; 2],
}

pub(super) const EMPTY: PairCache = PairCache {
    rupt: f64::NAN,
    inv_rupt: 0.0,
    rsum: 0.0,
    scale: 0.0,
    node: u32::MAX,
    force: [0.0; 2],
};

/// The rarely used part of a pair's cache: table coordinates and filling angles at the
/// segment's nodes (for fusion recounts and records).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PairTable {
    /// Radius ratio r = R2/R1 and dimensionless suction u*.
    pub(super) r: f64,
    pub(super) u: f64,
    /// Whether sphere i is the smaller one (δ1 lies on it).
    pub(super) i_small: bool,
    /// (δ1, δ2) at nodes `node` and `node + 1`.
    pub(super) delta: [[f64; 2]; 2],
}

pub(super) const NO_TABLE: PairTable = PairTable {
    r: 1.0,
    u: 0.0,
    i_small: true,
    delta: [[0.0; 2]; 2],
};

/// Position of surface gap `gap` (m) on the table's s axis: the segment's lower node
/// and the weight of its upper node.
#[inline]
pub(super) fn locate(pc: &PairCache, gap: f64, spec: &bridge::TableSpec) -> (usize, f64) {
    spec.segment(gap.max(0.0) * pc.inv_rupt)
}

/// Linear interpolation between `v[0]` and `v[1]`.
#[inline]
pub(super) fn lerp(v: [f64; 2], w: f64) -> f64 {
    v[0] + w * (v[1] - v[0])
}

impl Capillary {
    /// Carry the per-pair state over to the rebuilt pair list `pairs`, keeping that of
    /// the pairs `window` (see [`Capillary::begin`]): `origin` gives each new pair's
    /// index in the old list (`u32::MAX` for a new pair, which starts empty, as does one
    /// whose cache this rank did not keep); which sphere is the smaller one is re-read,
    /// as renumbering may swap i, j. The fusion numbers and force factors are history:
    /// on a rank of a shared sample, `carry` brings those of its new pairs from the
    /// ranks that kept them (`dist::carry_fusion`).
    pub(crate) fn remap(
        &mut self,
        origin: &[u32],
        (pairs, radius): (&Pairs, &[f64]),
        window: Range<usize>,
        carry: Option<&CarryFusion>,
    ) {
        let len = self.n_pairs;
        if len == 0 || origin.iter().any(|&o| o != u32::MAX && o as usize >= len) {
            self.invalidate(origin.len(), window);
            return;
        }
        /// `old[o - from]` for each `o` of `origin` in `from..from + old.len()`, `empty`
        /// for any other.
        fn pick<T: Copy + Send + Sync>(old: &[T], from: usize, origin: &[u32], empty: T) -> Vec<T> {
            origin
                .par_iter()
                .map(|&o| match (o as usize).checked_sub(from) {
                    Some(k) if o != u32::MAX && k < old.len() => old[k],
                    _ => empty,
                })
                .collect()
        }
        let (from, mine) = (self.window.start, &origin[window.clone()]);
        self.cache = pick(&self.cache, from, mine, EMPTY);
        self.tables = pick(&self.tables, from, mine, NO_TABLE);
        (self.fusion, self.factor) = match carry {
            Some(carry) => carry((&self.fusion, &self.factor, self.window.clone())),
            None => (
                pick(&self.fusion, from, mine, 0),
                pick(&self.factor, from, mine, 1.0),
            ),
        };
        self.n_pairs = origin.len();
        let (i, j) = (&pairs.i[window.clone()], &pairs.j[window.clone()]);
        (&mut self.tables, i, j)
            .into_par_iter()
            .for_each(|(t, &i, &j)| t.i_small = radius[i as usize] <= radius[j as usize]);
        self.window = window;
    }

    /// Drop the per-pair caches and fusion numbers (new pair list or new suction): for a
    /// list of `n_pairs` pairs, caches kept for the pairs `window`.
    pub(crate) fn invalidate(&mut self, n_pairs: usize, window: Range<usize>) {
        self.cache.clear();
        self.cache.resize(window.len(), EMPTY);
        self.tables.clear();
        self.tables.resize(window.len(), NO_TABLE);
        self.fusion.clear();
        self.fusion.resize(window.len(), 0);
        self.factor.clear();
        self.factor.resize(window.len(), 1.0);
        self.window = window;
        self.n_pairs = n_pairs;
        self.recount = true;
    }

    /// Keep the state of the pairs `window` from now on: that of the pairs it shares
    /// with the last window carried over, the others' caches empty and their fusion
    /// numbers unknown (recounted at the next evaluation; a window only shrinks in a
    /// run, or grows with every pair's fusion numbers, `Capillary::keep_whole`).
    pub(super) fn rewindow(&mut self, window: Range<usize>) {
        /// `v` of the pairs `old` moved to those of `window`, `empty` for the others.
        fn moved<T: Copy>(v: &[T], old: &Range<usize>, window: &Range<usize>, empty: T) -> Vec<T> {
            let mut out = vec![empty; window.len()];
            let both = window.start.max(old.start)..window.end.min(old.end);
            if !both.is_empty() {
                let (new, was) = (both.start - window.start, both.start - old.start);
                out[new..new + both.len()].copy_from_slice(&v[was..was + both.len()]);
            }
            out
        }
        let old = self.window.clone();
        if window.start < old.start || window.end > old.end {
            self.recount = true;
        }
        self.cache = moved(&self.cache, &old, &window, EMPTY);
        self.tables = moved(&self.tables, &old, &window, NO_TABLE);
        self.fusion = moved(&self.fusion, &old, &window, 0);
        self.factor = moved(&self.factor, &old, &window, 1.0);
        self.window = window;
    }

    /// Raw force F (N) and filling angles on i and j of bridged pair `p` at centre
    /// distance `d`, from its cache when `p` is in the window, else from one filled
    /// from its spheres' radii (`radius`): the same values, a cache being a pure
    /// function of the pair's radii, the settings and the s segment of its gap.
    pub(super) fn evaluate(
        &self,
        p: usize,
        d: f64,
        radius: &[f64],
        pairs: &Pairs,
    ) -> (f64, f64, f64) {
        let kept = (p.checked_sub(self.window.start))
            .filter(|&k| k < self.cache.len() && !self.cache[k].rupt.is_nan());
        let (mut pc, mut pt) = match kept {
            Some(k) => (self.cache[k], self.tables[k]),
            None => {
                let (ri, rj) = (radius[pairs.i[p] as usize], radius[pairs.j[p] as usize]);
                Capillary::fill(&self.settings, ri, rj)
            }
        };
        let (node, w) = locate(&pc, d - pc.rsum, self.settings.table.spec());
        Capillary::at_node(&self.settings, &mut pc, &mut pt, node);
        let (d1, d2) = (lerp(pt.delta[0], w), lerp(pt.delta[1], w));
        let f = lerp(pc.force, w) * pc.scale;
        if pt.i_small { (f, d1, d2) } else { (f, d2, d1) }
    }
}
