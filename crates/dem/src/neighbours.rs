//! Neighbour search: periodic cell lists with a Verlet skin, the pair list and its
//! history, and the per-sphere CSR adjacency used to gather pair forces.
//!
//! A pair (i < j, image shift s) is listed when its centre distance is below
//! r_i + r_j + range + skin, where `range` is the extra interaction range (the largest
//! capillary rupture gap). The list is rebuilt when the largest non-affine displacement
//! and the cell strain since the last build could have used up the skin. History
//! (tangential spring, bridge flag) is carried across rebuilds by matching (i, j, s).
//!
//! **Trimmed list** (bridges forming at contact only, `contact::Geometry::Bridgeable`):
//! a pair unbridged at the build is listed only within contact + skin,
//! |l| < (r_i + r_j)(1 + 2ε_t) + skin (ε_t the touching tolerance), a bridged one
//! within the full cutoff. Exact, by the rebuild check: until the next build no two
//! spheres approach by more than the skin, so an unlisted unbridged pair keeps a gap
//! above 2ε_t(r_i + r_j) and neither touches nor, bridges forming at contact only,
//! forms a bridge; a bridge persists only within its rupture gap, which the full
//! cutoff covers; a pair that bridges between builds was listed and stays listed
//! until the next build, which sees its bridge. Every dropped pair would have carried
//! zero load and been passed over, and the kept pairs keep their order, so each
//! sphere's gathered force is unchanged bit for bit; the stress sums are reduced over
//! the untrimmed list's chunks (`Pairs::chunk_start`), so they are too, and so is the
//! run (docs/physics.md §2.11). When bridges may form within the rupture gap the full
//! list is asked for, and a trimmed one is rebuilt first ([`Neighbours::needs_rebuild`]).

use std::ops::Range;
use std::time::{Duration, Instant};

use glam::{DVec3, IVec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cell::Cell;
use crate::contact::TOUCH_TOLERANCE;
use crate::order;
use crate::par::{self, CHUNK};
use crate::state::State;

/// The pair list in structure-of-arrays form, with the history carried across rebuilds.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Pairs {
    /// First sphere of each pair (the smaller index).
    pub i: Vec<u32>,
    /// Second sphere of each pair.
    pub j: Vec<u32>,
    /// Periodic image of j: branch vector l = x_j + s∘L − x_i.
    pub shift: Vec<[i8; 3]>,
    /// Tangential spring force on j (N), history: every pair's, or on a rank of a
    /// sample shared over ranks only those of the pairs `springs_window` it evaluates
    /// (`shear[k]` is pair `springs_window.start + k`'s).
    pub shear: Vec<DVec3>,
    /// The pairs whose springs `shear` holds when not every pair's (a rank of a shared
    /// sample: its own, carried to its new range at each build, `dist::carry_springs`).
    #[serde(skip)]
    pub(crate) springs_window: Option<Range<usize>>,
    /// Whether the pair holds a liquid bridge, history; empty when no pair can hold one
    /// (no capillary interaction: a dry run keeps no flags, 1 B per pair).
    pub bridge: Vec<bool>,
    /// The reduction chunks of the list (`par` module): the start of each, then the
    /// length. Chunks of `CHUNK` pairs of the untrimmed list, so a trimmed list sums
    /// its pairs in the same groups as the untrimmed one would.
    #[serde(default)]
    pub chunk_start: Vec<u32>,
}

impl Pairs {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// True when the list is empty.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    /// Whether `chunk_start` runs from 0 to the length without going back.
    pub fn chunks_are_consistent(&self) -> bool {
        let c = &self.chunk_start;
        c.first() == Some(&0)
            && c.last() == Some(&(self.len() as u32))
            && c.windows(2).all(|w| w[0] <= w[1])
    }
}

/// The pairs of each sphere, for the gather. The list is sorted by i, so the pairs
/// where sphere k is i are the contiguous range `as_i_start[k]..as_i_start[k + 1]`;
/// those where it is j are listed in compressed sparse rows (`as_j`, rows
/// `as_j_start`), in ascending pair order. All of them come before k's own range
/// (i < j), so "as j, then as i" is ascending pair order: 4 bytes per pair.
#[derive(Debug, Clone, Default)]
pub struct Adjacency {
    /// Start of each sphere's range of pairs as i, one per sphere plus one.
    pub as_i_start: Vec<u32>,
    /// Start of each sphere's row in `as_j`, one per sphere plus one.
    pub as_j_start: Vec<u32>,
    /// Pairs where the sphere is j, row after row.
    pub as_j: Vec<u32>,
}

impl Adjacency {
    /// The adjacency of the list `pairs` over `n` spheres.
    pub(crate) fn build(n: usize, pairs: &Pairs) -> Self {
        let (as_j_start, as_j) = group_by(n, pairs.len(), |p| pairs.j[p] as usize);
        Adjacency {
            as_i_start: group_starts(n, pairs.i.iter().map(|&i| i as usize)),
            as_j_start,
            as_j,
        }
    }
}

/// Row starts of items grouped by key (`groups` + 1 of them, from the keys' counts).
fn group_starts(groups: usize, keys: impl Iterator<Item = usize>) -> Vec<u32> {
    let mut start = vec![0u32; groups + 1];
    for k in keys {
        start[k + 1] += 1;
    }
    for g in 0..groups {
        start[g + 1] += start[g];
    }
    start
}

/// Items `0..len` grouped by `key` (counting sort, ascending within each group): the
/// row starts and the rows. The rows, the larger array, are allocated first (they
/// take the place of a transient of the same size freed before, e.g. a rebuild's
/// `origin`); they are filled from their ends in descending item order with
/// `start[g + 1]` as the cursor of group g, which leaves it at the group's start, so
/// one rotation gives the starts: no key array, no second cursor array.
fn group_by(groups: usize, len: usize, key: impl Fn(usize) -> usize) -> (Vec<u32>, Vec<u32>) {
    let mut rows = vec![0u32; len];
    let mut start = group_starts(groups, (0..len).map(&key));
    for item in (0..len).rev() {
        let end = &mut start[key(item) + 1];
        *end -= 1;
        rows[*end as usize] = item as u32;
    }
    start.rotate_left(1);
    start[groups] = len as u32;
    (start, rows)
}

/// What a rebuild changed, for callers that carry their own per-sphere data (per-pair
/// data follow the list through the `remap` argument of [`Neighbours::rebuild`]).
#[derive(Debug, Clone)]
pub(crate) struct Rebuild {
    /// The spheres' renumbering (new index → old index), when they were re-sorted.
    pub(crate) order: Option<Vec<u32>>,
    /// Wall time of the pair search (with its exchange on a shared sample).
    pub(crate) search: Duration,
}

/// Verlet-list bookkeeping: skin, extra range, reference configuration of the last
/// build, and the adjacency of the current list. A checkpoint stores all of it but the
/// adjacency, a function of the pair list ([`Neighbours::restore_adjacency`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Neighbours {
    skin: f64,
    range: f64,
    r_max: f64,
    /// Positions at the last build of the spheres from `ref_first` on: every sphere's,
    /// but on a rank of a sample shared over ranks, which keeps its own
    /// ([`Neighbours::keep_reference`]; a checkpoint holds every sphere's).
    ref_pos: Vec<DVec3>,
    #[serde(skip)]
    ref_first: usize,
    ref_size: DVec3,
    max_disp2: [f64; 2],
    stale: bool,
    rebuilds: u64,
    /// The last build listed unbridged pairs within contact + skin only.
    #[serde(default)]
    trimmed: bool,
    #[serde(skip)]
    adjacency: Adjacency,
}

impl Neighbours {
    /// Bookkeeping for spheres of largest radius `r_max`, with a Verlet `skin` and an
    /// extra interaction `range` (both in m). The first call to
    /// [`Neighbours::needs_rebuild`] asks for a build.
    pub fn new(skin: f64, range: f64, r_max: f64) -> Self {
        Neighbours {
            skin,
            range,
            r_max,
            ref_pos: Vec::new(),
            ref_first: 0,
            ref_size: DVec3::ONE,
            max_disp2: [0.0; 2],
            stale: true,
            rebuilds: 0,
            trimmed: false,
            adjacency: Adjacency::default(),
        }
    }

    /// Extra interaction range beyond contact (m).
    pub fn range(&self) -> f64 {
        self.range
    }

    /// Set the extra interaction range (m); the list is rebuilt at the next step.
    pub fn set_range(&mut self, range: f64) {
        if range != self.range {
            self.range = range;
            self.stale = true;
        }
    }

    /// Verlet skin (m).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Set the Verlet skin (m); the list is rebuilt at the next step.
    pub fn set_skin(&mut self, skin: f64) {
        if skin != self.skin {
            self.skin = skin;
            self.stale = true;
        }
    }

    /// Number of builds so far.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Rebuild the adjacency of `pairs` over `n` spheres, as the last build made it (for
    /// bookkeeping read back from a checkpoint).
    pub fn restore_adjacency(&mut self, n: usize, pairs: &Pairs) {
        self.adjacency = Adjacency::build(n, pairs);
    }

    /// Adjacency of the current pair list.
    pub fn adjacency(&self) -> &Adjacency {
        &self.adjacency
    }

    /// Reference positions of the last build (for the displacement check), of the
    /// spheres from the one it gives on, and the cell size then.
    pub fn reference(&self) -> (&[DVec3], usize, DVec3) {
        (&self.ref_pos, self.ref_first, self.ref_size)
    }

    /// Keep the reference positions of the spheres `spheres` only (which it holds): a
    /// rank of a shared sample reads those of its own.
    pub(crate) fn keep_reference(&mut self, spheres: Range<usize>) {
        if (self.ref_first, self.ref_pos.len()) != (spheres.start, spheres.len()) {
            let from = spheres.start - self.ref_first;
            self.ref_pos = self.ref_pos[from..from + spheres.len()].to_vec();
            self.ref_first = spheres.start;
        }
    }

    /// Hold every sphere's reference positions, `whole`, from now on.
    pub(crate) fn set_reference(&mut self, whole: Vec<DVec3>) {
        (self.ref_pos, self.ref_first) = (whole, 0);
    }

    /// Record the two largest squared non-affine displacements of distinct spheres
    /// since the last build (largest first).
    pub fn set_max_displacement2(&mut self, d2: [f64; 2]) {
        self.max_disp2 = d2;
    }

    /// Largest pair cutoff distance (m).
    fn cutoff(&self) -> f64 {
        2.0 * self.r_max + self.range + self.skin
    }

    /// Whether the list may miss a pair: the two largest non-affine displacements
    /// (a pair's two spheres approach by at most the sum of theirs) plus the cell
    /// strain times the cutoff exceed the skin, or the list is trimmed and `trim` is
    /// not set (bridges may now form within the rupture gap: every pair is needed).
    pub fn needs_rebuild(&self, cell: &Cell, trim: bool) -> bool {
        if self.stale || (self.trimmed && !trim) {
            return true;
        }
        let strain = (cell.size / self.ref_size - DVec3::ONE).abs().max_element();
        let [a, b] = self.max_disp2;
        a.sqrt() + b.sqrt() + strain * self.cutoff() > self.skin
    }

    /// Wrap positions into the cell, renumber the spheres in Morton order when `sort`
    /// is set (the old pairs follow), search the new pairs (with `shared`, only this
    /// rank's chunks of spheres, then every rank's pairs gathered in rank order: the
    /// same list), rebuild the pair list carrying history over
    /// (trimmed when `trim` is set: only with bridges forming at contact only, see the
    /// module documentation) with bridge flags when `flags` is set (the capillary
    /// interaction is on), and rebuild the adjacency. `remap(origin, pairs, state)`
    /// lets the caller carry its own per-pair data over: `origin` gives, for each new
    /// pair, its index in the old list (`u32::MAX` for a new pair). It is called before
    /// the adjacency is built, so that the adjacency reuses `origin`'s memory rather
    /// than leaving it as a hole in the heap.
    pub(crate) fn rebuild(
        &mut self,
        state: &mut State,
        cell: &Cell,
        pairs: &mut Pairs,
        (sort, trim, flags): (bool, bool, bool),
        shared: Option<SharedSearch>,
        remap: impl FnOnce(&[u32], &Pairs, &State),
    ) -> Rebuild {
        let n = state.len();
        // The old adjacency is not needed here: its memory is free for the new list.
        self.adjacency = Adjacency::default();
        // Wrapped in place; the periods removed from each sphere are kept until the old
        // pairs' shifts are translated.
        let images: Vec<IVec3> = (state.pos.par_iter_mut())
            .map(|x| {
                let (wrapped, images) = cell.wrap(*x);
                *x = wrapped;
                images
            })
            .collect();
        translate_shifts(pairs, &images);
        drop(images);
        let order = sort.then(|| {
            let perm = order::morton_order(&state.pos, cell.size, 2.0 * self.r_max);
            state.permute(&perm);
            renumber(pairs, &order::inverse(&perm));
            perm
        });
        let estimate = pairs.len() + pairs.len() / 16;
        let all = 0..n.div_ceil(CHUNK);
        let searching = Instant::now();
        let mut fresh = match &shared {
            Some(SharedSearch {
                rank, size, gather, ..
            }) => {
                let (rank, size) = (*rank, *size);
                let cut = |r: usize| all.end * r / size;
                let part = cut(rank)..cut(rank + 1);
                gather(self.search(state, cell, estimate / size, trim, part))
            }
            None => self.search(state, cell, estimate, trim, all),
        };
        let search = searching.elapsed();
        let mut origin = match_old(n, pairs, &fresh);
        let chunk_start = trim.then(|| drop_far_unbridged(&mut fresh, &mut origin, &pairs.bridge));
        let old = OldSprings {
            shear: std::mem::take(&mut pairs.shear),
            window: pairs.springs_window.take(),
            bounds: std::mem::take(&mut pairs.chunk_start),
        };
        *pairs = carry_history(pairs, &origin, fresh.into_pairs(chunk_start, flags));
        match shared {
            Some(s) => {
                let (shear, window) = (s.springs)(old, &origin, &pairs.chunk_start);
                (pairs.shear, pairs.springs_window) = (shear, Some(window));
            }
            None => pairs.shear = carry_springs(&old.shear, &origin),
        }
        remap(&origin, pairs, state);
        drop(origin);
        self.adjacency = Adjacency::build(n, pairs);
        self.ref_pos.clone_from(&state.pos);
        self.ref_first = 0;
        self.ref_size = cell.size;
        self.max_disp2 = [0.0; 2];
        self.stale = false;
        self.trimmed = trim;
        self.rebuilds += 1;
        Rebuild { order, search }
    }

    /// All pairs (i < j, shift) within their cutoff of the spheres i of the chunks
    /// `chunks`, sorted by (i, j, shift), as the new list's (i, j, shift) columns; with
    /// `trim`, whether each lies within contact + skin too (`near`, see the module
    /// documentation). Chunks of spheres are searched in parallel in waves, each into a
    /// scratch buffer reused from wave to wave, and appended to the columns in order:
    /// the output grows in place (no per-chunk vectors left on the heap, no
    /// concatenated copy).
    fn search(
        &self,
        state: &State,
        cell: &Cell,
        estimate: usize,
        trim: bool,
        chunks: Range<usize>,
    ) -> Fresh {
        let cutoff = self.cutoff();
        let nb = (cell.size / cutoff)
            .floor()
            .max(DVec3::ONE)
            .min(DVec3::splat(1024.0));
        let nbi = nb.as_ivec3();
        let bin_size = cell.size / nb;
        let reach = (DVec3::splat(cutoff) / bin_size).ceil().as_ivec3();
        let n_bins = (nbi.x * nbi.y * nbi.z) as usize;
        let bin_of = |x: DVec3| -> [i32; 3] {
            let b = (x / bin_size)
                .floor()
                .as_ivec3()
                .clamp(glam::IVec3::ZERO, nbi - 1);
            b.to_array()
        };
        let flat = |b: [i32; 3]| ((b[2] * nbi.y + b[1]) * nbi.x + b[0]) as usize;
        // Per axis, for each unwrapped bin index u in −reach..nb + reach: the bin
        // u mod nb and the image shift ⌊u / nb⌋ (no integer division in the search).
        let wrap: [Vec<(i32, i8)>; 3] = std::array::from_fn(|k| {
            (-reach[k]..nbi[k] + reach[k])
                .map(|u| (u.rem_euclid(nbi[k]), u.div_euclid(nbi[k]) as i8))
                .collect()
        });
        // Counting sort of spheres into bins (in index order within a bin).
        let (start, members) = group_by(n_bins, state.len(), |s| flat(bin_of(state.pos[s])));
        let (pos, rad) = (&state.pos, &state.radius);
        let extra = self.range + self.skin;
        let r_max = rad.iter().copied().fold(0.0, f64::max);
        // Bins farther from a sphere than its largest cutoff are passed over; the gaps
        // are shortened by `margin`, far above the rounding of positions and bins, so
        // that no pass-over can drop a pair the distance test would list.
        let margin = 1e-9 * cell.size.max_element();
        // Distance along one axis from a point `d` into its bin to the bin `o` bins away.
        let gap = |o: i32, d: f64, size: f64| -> f64 {
            let g = match o {
                0 => 0.0,
                o if o > 0 => o as f64 * size - d,
                o => d - (o + 1) as f64 * size,
            };
            (g - margin).max(0.0)
        };
        let (near_factor, skin) = (1.0 + 2.0 * TOUCH_TOLERANCE, self.skin);
        let n = state.len();
        // The pairs of the spheres of chunk c (j, shift, near), into `out`; `row` is
        // scratch.
        type Row = Vec<(u32, [i8; 3], bool)>;
        type Found = Vec<(u32, u32, [i8; 3], bool)>;
        let search_chunk = |c: usize, out: &mut Found, row: &mut Row| {
            out.clear();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let (xi, ri) = (pos[i], rad[i]);
                let bi = bin_of(xi);
                let d = xi - glam::IVec3::from_array(bi).as_dvec3() * bin_size;
                let reach2 = (ri + r_max + extra).powi(2);
                row.clear();
                // Bins by axis from the outer loop in: wrapped index, image shift and
                // its offset s·L (the components of `Cell::image_offset`).
                let axis = |k: usize, o: i32| {
                    let (b, s) = wrap[k][(bi[k] + o + reach[k]) as usize];
                    (b, s, s as f64 * cell.size[k])
                };
                for oz in -reach.z..reach.z + 1 {
                    let gz2 = gap(oz, d.z, bin_size.z).powi(2);
                    if gz2 >= reach2 {
                        continue;
                    }
                    let (bz, sz, offz) = axis(2, oz);
                    for oy in -reach.y..reach.y + 1 {
                        let gyz2 = gz2 + gap(oy, d.y, bin_size.y).powi(2);
                        if gyz2 >= reach2 {
                            continue;
                        }
                        let (by, sy, offy) = axis(1, oy);
                        let row_start = (bz * nbi.y + by) * nbi.x;
                        for ox in -reach.x..reach.x + 1 {
                            if gyz2 + gap(ox, d.x, bin_size.x).powi(2) >= reach2 {
                                continue;
                            }
                            let (bx, sx, offx) = axis(0, ox);
                            let (shift, off) = ([sx, sy, sz], DVec3::new(offx, offy, offz));
                            let fb = (row_start + bx) as usize;
                            // Members in ascending order: those after i, from the end.
                            let m = &members[start[fb] as usize..start[fb + 1] as usize];
                            for &j in m.iter().rev().take_while(|&&j| j as usize > i) {
                                let l = pos[j as usize] + off - xi;
                                let rsum = ri + rad[j as usize];
                                let (cut, l2) = (rsum + extra, l.length_squared());
                                if l2 < cut * cut {
                                    let near = rsum * near_factor + skin;
                                    row.push((j, shift, trim && l2 < near * near));
                                }
                            }
                        }
                    }
                }
                row.sort_unstable();
                out.extend(row.iter().map(|&(j, s, near)| (i as u32, j, s, near)));
            }
        };
        let mut fresh = Fresh::with_capacity(estimate, trim);
        let wave = 8 * rayon::current_num_threads().max(1);
        let mut scratch: Vec<(Found, Row)> = vec![(Vec::new(), Vec::new()); wave.min(chunks.len())];
        for first in chunks.clone().step_by(wave) {
            let last = (first + wave).min(chunks.end);
            scratch[..last - first]
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, (out, row))| search_chunk(first + k, out, row));
            for (out, _) in &scratch[..last - first] {
                for &(i, j, s, near) in out {
                    fresh.i.push(i);
                    fresh.j.push(j);
                    fresh.shift.push(s);
                    if let Some(n) = &mut fresh.near {
                        n.push(near);
                    }
                }
            }
            // Reserve the projected total (+ 1/16) once the first waves tell the density:
            // columns grown by doubling would leave their old blocks on the heap.
            let projected = fresh.i.len() * chunks.len() / (last - chunks.start);
            fresh.reserve_total(projected + projected / 16);
        }
        // The projection's excess (6 % and more) handed back: its pages, once a
        // transient's, would otherwise stay resident behind the list.
        fresh.shrink_to_fit();
        fresh
    }
}

/// A neighbour search shared over the `size` ranks of a sample: this rank, `rank`,
/// searches its share of the chunks of spheres, and `gather` returns every rank's
/// pairs in rank order; `springs` gives this rank the springs of its own pairs of the
/// new list (chunk bounds) from the old springs and each new pair's old index, and the
/// pairs they are of.
pub(crate) struct SharedSearch<'a> {
    pub(crate) rank: usize,
    pub(crate) size: usize,
    pub(crate) gather: &'a dyn Fn(Fresh) -> Fresh,
    pub(crate) springs: &'a CarrySprings<'a>,
}

/// How a rank of a shared sample carries springs over a rebuild ([`SharedSearch`]).
pub(crate) type CarrySprings<'a> =
    dyn Fn(OldSprings, &[u32], &[u32]) -> (Vec<DVec3>, Range<usize>) + 'a;

/// The springs of a list before its rebuild: `shear` of the pairs `window` (every
/// pair's when `None`), the list's chunk bounds `bounds`.
pub(crate) struct OldSprings {
    pub(crate) shear: Vec<DVec3>,
    pub(crate) window: Option<Range<usize>>,
    pub(crate) bounds: Vec<u32>,
}

/// The (i, j, shift) columns of a freshly searched pair list, and for a trimmed build
/// whether each pair lies within contact + skin (`near`).
#[derive(Debug, Default)]
pub(crate) struct Fresh {
    i: Vec<u32>,
    j: Vec<u32>,
    shift: Vec<[i8; 3]>,
    near: Option<Vec<bool>>,
}

/// Bytes per pair of [`Fresh::bytes`]: i, j and the shift (and, trimmed, near).
const FRESH_BYTES: usize = 4 + 4 + 3;

impl Fresh {
    /// Its columns as bytes, pair by pair (i, j little-endian, the shift, near).
    pub(crate) fn bytes(&self) -> Vec<u8> {
        let near = self.near.as_deref();
        let width = FRESH_BYTES + usize::from(near.is_some());
        let mut out = vec![0; self.i.len() * width];
        for (p, b) in out.chunks_exact_mut(width).enumerate() {
            b[0..4].copy_from_slice(&self.i[p].to_le_bytes());
            b[4..8].copy_from_slice(&self.j[p].to_le_bytes());
            b[8..11].copy_from_slice(&self.shift[p].map(|s| s as u8));
            if let Some(near) = near {
                b[11] = u8::from(near[p]);
            }
        }
        out
    }

    /// The pairs of `parts` (each as [`Fresh::bytes`]) one after the other, with the
    /// `near` column when `near` is set.
    pub(crate) fn from_bytes<'a>(
        parts: impl Iterator<Item = &'a [u8]> + Clone,
        near: bool,
    ) -> Self {
        let width = FRESH_BYTES + usize::from(near);
        let total = parts.clone().map(|b| b.len() / width).sum();
        let mut fresh = Fresh::with_capacity(total, near);
        let word = |b: &[u8], k: usize| u32::from_le_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
        for part in parts {
            let pairs = || part.chunks_exact(width);
            fresh.i.extend(pairs().map(|b| word(b, 0)));
            fresh.j.extend(pairs().map(|b| word(b, 4)));
            fresh
                .shift
                .extend(pairs().map(|b| [b[8] as i8, b[9] as i8, b[10] as i8]));
            if let Some(n) = &mut fresh.near {
                n.extend(pairs().map(|b| b[11] == 1));
            }
        }
        fresh
    }

    /// Whether it has the `near` column (a trimmed build).
    pub(crate) fn trimmed(&self) -> bool {
        self.near.is_some()
    }
}

impl Fresh {
    /// Its pairs as a list with no history, in chunks of `CHUNK` unless
    /// `chunk_start` is given, with (all false) bridge flags when `flags` is set.
    fn into_pairs(self, chunk_start: Option<Vec<u32>>, flags: bool) -> Pairs {
        let n = self.i.len();
        Pairs {
            chunk_start: chunk_start.unwrap_or_else(|| par::fixed_bounds(n)),
            i: self.i,
            j: self.j,
            shift: self.shift,
            shear: Vec::new(),
            springs_window: None,
            bridge: if flags { vec![false; n] } else { Vec::new() },
        }
    }
}

impl Fresh {
    /// Room for `total` pairs in each column.
    fn reserve_total(&mut self, total: usize) {
        if self.i.capacity() < total {
            let more = total - self.i.len();
            self.i.reserve_exact(more);
            self.j.reserve_exact(more);
            self.shift.reserve_exact(more);
            if let Some(near) = &mut self.near {
                near.reserve_exact(more);
            }
        }
    }

    /// Columns exactly sized.
    fn shrink_to_fit(&mut self) {
        self.i.shrink_to_fit();
        self.j.shrink_to_fit();
        self.shift.shrink_to_fit();
        if let Some(near) = &mut self.near {
            near.shrink_to_fit();
        }
    }

    fn with_capacity(n: usize, near: bool) -> Self {
        Fresh {
            i: Vec::with_capacity(n),
            j: Vec::with_capacity(n),
            shift: Vec::with_capacity(n),
            near: near.then(|| Vec::with_capacity(n)),
        }
    }
}

/// Trim a fresh list (see the module documentation): keep the pairs within contact +
/// skin and those bridged in the old list (`old_bridge`, indexed by `origin`; empty:
/// none bridged), in their order; `origin` follows. The columns are left exactly sized;
/// returns the bounds of the untrimmed list's chunks in the trimmed one.
fn drop_far_unbridged(fresh: &mut Fresh, origin: &mut Vec<u32>, old_bridge: &[bool]) -> Vec<u32> {
    let near = fresh
        .near
        .take()
        .expect("a trimmed search marks its near pairs");
    let mut chunk_start = Vec::with_capacity(origin.len().div_ceil(CHUNK) + 1);
    let mut kept = 0;
    for p in 0..origin.len() {
        if p % CHUNK == 0 {
            chunk_start.push(kept as u32);
        }
        let o = origin[p];
        if near[p] || (o != u32::MAX && old_bridge.get(o as usize) == Some(&true)) {
            fresh.i[kept] = fresh.i[p];
            fresh.j[kept] = fresh.j[p];
            fresh.shift[kept] = fresh.shift[p];
            origin[kept] = o;
            kept += 1;
        }
    }
    chunk_start.push(kept as u32);
    fresh.i.truncate(kept);
    fresh.j.truncate(kept);
    fresh.shift.truncate(kept);
    origin.truncate(kept);
    fresh.shrink_to_fit();
    chunk_start
}

/// A shift that no searched pair has (its shifts are a few periods at most): the
/// translation of an old pair's shift that does not fit in `i8`.
const NO_SHIFT: [i8; 3] = [i8::MIN; 3];

/// Translate the old pairs' shifts by the periods `images` that wrapping each centre
/// into the cell removed: s + w_j − w_i (x = wrapped + w∘L), so that they compare with
/// the new list's. A shift that does not fit (a sphere that travelled a hundred
/// periods) becomes [`NO_SHIFT`] and matches no new pair.
fn translate_shifts(pairs: &mut Pairs, images: &[IVec3]) {
    (&pairs.i, &pairs.j, &mut pairs.shift)
        .into_par_iter()
        .for_each(|(&i, &j, s)| {
            let (wi, wj) = (images[i as usize], images[j as usize]);
            let t = [0, 1, 2].map(|k| i8::try_from(s[k] as i32 + wj[k] - wi[k]).ok());
            *s = match t {
                [Some(x), Some(y), Some(z)] => [x, y, z],
                _ => NO_SHIFT,
            };
        });
}

/// Renumber the old pairs' spheres by `rank` (old index → new index), keeping i < j:
/// a swapped pair's shift and tangential spring (the force on j) change sign.
fn renumber(pairs: &mut Pairs, rank: &[u32]) {
    let from = pairs.springs_window.as_ref().map_or(0, |w| w.start);
    for p in 0..pairs.len() {
        let (a, b) = (rank[pairs.i[p] as usize], rank[pairs.j[p] as usize]);
        if a < b {
            (pairs.i[p], pairs.j[p]) = (a, b);
        } else {
            (pairs.i[p], pairs.j[p]) = (b, a);
            pairs.shift[p] = pairs.shift[p].map(i8::wrapping_neg);
            if let Some(s) = pairs.shear.get_mut(p.wrapping_sub(from)) {
                *s = -*s;
            }
        }
    }
}

/// For each new pair, the index of the same (i, j, shift) in the old list (its shifts
/// already translated, [`translate_shifts`]) or `u32::MAX`.
fn match_old(n: usize, old: &Pairs, fresh: &Fresh) -> Vec<u32> {
    // Old pairs grouped by i: the list's own ranges when it is sorted by i (no
    // renumbering since its build), else a counting sort into `rows`.
    let (start, rows) = if old.i.is_sorted() {
        (group_starts(n, old.i.iter().map(|&i| i as usize)), None)
    } else {
        let (start, rows) = group_by(n, old.len(), |p| old.i[p] as usize);
        (start, Some(rows))
    };
    (&fresh.i, &fresh.j, &fresh.shift)
        .into_par_iter()
        .map(|(&i, &j, &s)| {
            let group = start[i as usize]..start[i as usize + 1];
            let is = |p: u32| old.j[p as usize] == j && old.shift[p as usize] == s;
            match &rows {
                Some(rows) => rows[group.start as usize..group.end as usize]
                    .iter()
                    .copied()
                    .find(|&p| is(p)),
                None => group.into_iter().find(|&p| is(p)),
            }
            .unwrap_or(u32::MAX)
        })
        .collect()
}

/// The springs of every new pair from every old pair's `old`, `origin` giving each
/// new pair's old index (`u32::MAX`: a new pair, no spring).
fn carry_springs(old: &[DVec3], origin: &[u32]) -> Vec<DVec3> {
    origin
        .par_iter()
        .map(|&o| old.get(o as usize).copied().unwrap_or(DVec3::ZERO))
        .collect()
}

/// The new pair list `new`, with the bridge flags taken from the old pairs given by
/// `origin` (in place) when both lists have them (old pairs without flags held no
/// bridge).
fn carry_history(old: &Pairs, origin: &[u32], mut new: Pairs) -> Pairs {
    if !new.bridge.is_empty() && !old.bridge.is_empty() {
        (&mut new.bridge, origin)
            .into_par_iter()
            .filter(|(_, o)| **o != u32::MAX)
            .for_each(|(b, &o)| *b = old.bridge[o as usize]);
    }
    new
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn searched_pairs_travel_as_bytes_and_join_in_rank_order() {
        let part = |k: u32, near: bool| Fresh {
            i: vec![k, k + 1],
            j: vec![k + 70_000, u32::MAX],
            shift: vec![[-1, 0, 1], [127, -128, 0]],
            near: near.then(|| vec![true, false]),
        };
        for near in [false, true] {
            let (a, b) = (part(3, near), part(9, near));
            let (ab, bb) = (a.bytes(), b.bytes());
            assert_eq!(ab.len(), 2 * (11 + usize::from(near)));
            let joined = Fresh::from_bytes([&ab[..], &bb[..]].into_iter(), near);
            assert_eq!(joined.i, [3, 4, 9, 10]);
            assert_eq!(joined.j, [70_003, u32::MAX, 70_009, u32::MAX]);
            assert_eq!(
                joined.shift,
                [[-1, 0, 1], [127, -128, 0], [-1, 0, 1], [127, -128, 0]]
            );
            assert_eq!(joined.near, near.then(|| vec![true, false, true, false]));
        }
    }
}
