//! Contact geometry and the paper's contact law: linear normal spring
//! k_n = 2E·R1R2/(R1+R2), incremental tangential spring k_s = α·k_n with Coulomb
//! limit μ = tan φ_p, no rolling resistance.

use std::ops::Range;

use glam::DVec3;
use rayon::prelude::*;

use crate::cell::Cell;
use crate::material::Material;
use crate::par::split_window;
use crate::prefetch::prefetch;
use crate::state::State;
use crate::stress::PairSums;

#[cfg(target_arch = "x86_64")]
mod lanes;

/// Gap tolerance, relative to r_i + r_j, within which two spheres count as touching:
/// exactly touching lattice spheres stay in contact despite rounding.
pub const TOUCH_TOLERANCE: f64 = 1e-9;

/// Contact-law constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Contact modulus E (Pa).
    pub young: f64,
    /// α = k_s/k_n.
    pub stiffness_ratio: f64,
    /// Coulomb coefficient μ.
    pub mu: f64,
}

impl ContactLaw {
    /// The law of a material.
    pub fn new(m: &Material) -> Self {
        ContactLaw {
            young: m.young,
            stiffness_ratio: m.stiffness_ratio,
            mu: m.friction_coefficient(),
        }
    }

    /// Normal stiffness k_n = 2E·r1·r2/(r1 + r2) (N/m).
    #[inline]
    pub fn normal_stiffness(&self, r1: f64, r2: f64) -> f64 {
        2.0 * self.young * r1 * r2 / (r1 + r2)
    }
}

/// Per-pair results of the contact stage (structure of arrays), of every pair or, on a
/// rank of a sample shared over ranks, of the pairs it evaluates or on its spheres, in
/// `dist::Ownership`'s order (`Slots`).
#[derive(Debug, Clone, Default)]
pub struct PairBuffers {
    /// Unit branch vector from centre i to centre j of each bridged pair (fusion
    /// recounts, records); empty in a dry step. The entries of unbridged pairs are stale.
    pub normal: Vec<DVec3>,
    /// Centre distance |l| (m) of each bridged pair; kept like `normal`.
    pub dist: Vec<f64>,
    /// Force and moment of each pair, side by side for the gather.
    pub load: Vec<PairLoad>,
    /// The pair whose entries are first, the next ones following it (0 in one process).
    pub(crate) load_from: usize,
}

/// What a pair exerts: the integrator reads both halves for each of its spheres. Six
/// f64 in this order (`repr(C)`): the lanes store four loads as 24 f64 in a row.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct PairLoad {
    /// Total force on j (contact + capillary), −force on i (N).
    pub force: DVec3,
    /// n × F_s: the torque on each sphere is −r·(n × F_s).
    pub moment: DVec3,
}

impl PairBuffers {
    /// Resize to `n` pairs, of which `(kept, from)`: `kept` entries from pair `from` on
    /// ([`Slots`]), with normals and distances when `geometry` is kept (their memory is
    /// released otherwise).
    pub(crate) fn resize(&mut self, geometry: bool, (kept, from): (usize, usize)) {
        let m = if geometry { kept } else { 0 };
        self.normal.resize(m, DVec3::ZERO);
        self.dist.resize(m, 0.0);
        if !geometry {
            self.normal.shrink_to_fit();
            self.dist.shrink_to_fit();
        }
        self.load.resize(kept, PairLoad::default());
        self.load_from = from;
    }

    /// The entries of `v` (from pair `from` on) of the pairs `window`.
    pub(crate) fn window_of<'a, T>(
        v: &'a mut [T],
        from: usize,
        window: &Range<usize>,
    ) -> &'a mut [T] {
        &mut v[window.start - from..window.end - from]
    }
}

/// Where each pair's entry is in the per-pair arrays a process keeps
/// ([`PairBuffers`]): the pairs `from..from + run` in order, then `others` (ascending).
/// In one process every pair, in order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Slots<'a> {
    pub(crate) from: usize,
    pub(crate) run: usize,
    pub(crate) others: &'a [u32],
}

impl Slots<'_> {
    /// Every pair of a list of `n`, in order.
    pub(crate) fn whole(n: usize) -> Slots<'static> {
        Slots {
            from: 0,
            run: n,
            others: &[],
        }
    }

    /// The entry of pair `p`, which must be kept here.
    #[inline]
    pub(crate) fn at(&self, p: usize) -> usize {
        match p.checked_sub(self.from) {
            Some(k) if k < self.run => k,
            _ => {
                let k = self.others.binary_search(&(p as u32));
                self.run + k.expect("the entry of a pair kept here")
            }
        }
    }
}

/// The per-sphere arrays the contact pass reads, cut to one length: one bounds check
/// on a sphere index then covers all four, and their addresses stay in registers.
#[derive(Clone, Copy)]
struct Spheres<'a> {
    pos: &'a [DVec3],
    vel: &'a [DVec3],
    angvel: &'a [DVec3],
    radius: &'a [f64],
}

impl<'a> Spheres<'a> {
    /// The view of `state` (its vectors all hold one entry per sphere).
    #[inline(always)]
    fn new(state: &'a State) -> Self {
        let n = state.pos.len();
        Spheres {
            pos: &state.pos[..n],
            vel: &state.vel[..n],
            angvel: &state.angvel[..n],
            radius: &state.radius[..n],
        }
    }

    /// Prefetch what the law reads of sphere `j`.
    #[inline(always)]
    fn prefetch(&self, j: usize) {
        prefetch(self.pos, j);
        prefetch(self.vel, j);
        prefetch(self.angvel, j);
        prefetch(self.radius, j);
    }
}

/// How many pairs ahead of the one evaluated the contact pass prefetches sphere j: it
/// is often far from i in storage, and its first touch then comes from memory.
const AHEAD: usize = 32;

/// Whether spheres of radii `ri`, `rj` at centre distance `dist` touch or overlap.
#[inline]
pub fn touching(ri: f64, rj: f64, dist: f64) -> bool {
    gap_touches(dist - (ri + rj), ri + rj)
}

/// Whether surface gap `gap` between spheres of radius sum `rsum` counts as touching.
#[inline]
pub fn gap_touches(gap: f64, rsum: f64) -> bool {
    gap <= TOUCH_TOLERANCE * rsum
}

/// Unit normal and centre distance of the pair (i, j, image `shift`).
#[inline]
pub fn branch(pos: &[DVec3], cell: &Cell, i: u32, j: u32, shift: [i8; 3]) -> (DVec3, f64) {
    let l = pos[j as usize] + cell.image_offset(shift) - pos[i as usize];
    let d = l.length();
    (l / d, d)
}

/// The contact law on one listed pair (i, j) of unit normal `n` and centre distance
/// `d`: the normal and tangential forces of a touching pair into `load` and its
/// tangential spring `shear`, its Love–Weber terms into `acc`; zero load and a reset
/// spring for a pair that does not touch. `dt` is the time over which the relative
/// velocity advances the spring (0 re-evaluates forces without advancing history).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn pair_forces(
    law: &ContactLaw,
    state: &Spheres,
    strain_rate: DVec3,
    dt: f64,
    (i, j): (usize, usize),
    (n, d): (DVec3, f64),
    shear: &mut DVec3,
    load: &mut PairLoad,
    acc: &mut PairSums,
) {
    let (ri, rj) = (state.radius[i], state.radius[j]);
    if !touching(ri, rj, d) {
        *shear = DVec3::ZERO;
        *load = PairLoad::default();
        return;
    }
    let kn = law.normal_stiffness(ri, rj);
    let fn_ = kn * (ri + rj - d).max(0.0);
    let fs = if law.mu == 0.0 {
        // Frictionless (a compaction phase): the Coulomb limit is zero, so the spring
        // always slips to zero; the relative velocity is not needed.
        DVec3::ZERO
    } else {
        // Relative velocity of j's contact point with respect to i's.
        let l = n * d;
        let v = state.vel[j] - state.vel[i] + strain_rate * l
            - (state.angvel[i] * ri + state.angvel[j] * rj).cross(n);
        let vt = v - n * v.dot(n);
        // Project the spring into the new tangent plane (the magnitude lost is second
        // order in the rotation per step), then add the increment.
        let old = *shear;
        let mut fs = old - n * old.dot(n) - vt * (law.stiffness_ratio * kn * dt);
        let limit = law.mu * fn_;
        let fs_len2 = fs.length_squared();
        if fs_len2 > limit * limit {
            fs *= limit / fs_len2.sqrt();
        }
        fs
    };
    *shear = fs;
    let f = n * fn_ + fs;
    *load = PairLoad {
        force: f,
        moment: n.cross(fs),
    };
    acc.add_pair(f, n, d, kn);
}

/// Which pairs the capillary stage needs evaluated even when surely apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// None: a dry step.
    None,
    /// The pairs that touch or hold a bridge: with bridges forming at contact only, no
    /// other pair can hold one after this step. The others are passed over.
    Bridgeable,
    /// Every listed pair: bridges form within their rupture gap.
    All,
}

/// What a later stage does on the pairs of one chunk inside the contact pass, while
/// each pair's normal, distance and load are at hand (the capillary stage: one pass
/// over the pairs, nothing stored for a second one).
pub(crate) trait PairStage {
    /// Whether pair `k` of the chunk must be evaluated even when surely apart.
    fn keeps(&self, k: usize) -> bool;
    /// [`Self::keeps`] of pairs `k..k + 4`, pair `k + p` in bit p.
    #[inline(always)]
    fn keeps4(&self, k: usize) -> i32 {
        (0..4).fold(0, |m, p| m | (i32::from(self.keeps(k + p)) << p))
    }
    /// Pair `k` of the chunk, spheres `(i, j)`, unit normal `n`, centre distance `d`,
    /// after the contact law wrote its `load` (a pair passed over is not seen).
    fn pair(&mut self, k: usize, ij: (usize, usize), n: DVec3, d: f64, load: &mut PairLoad);
}

/// The dry step: no later stage.
pub(crate) struct Dry;

impl PairStage for Dry {
    #[inline(always)]
    fn keeps(&self, _: usize) -> bool {
        false
    }

    #[inline(always)]
    fn pair(&mut self, _: usize, _: (usize, usize), _: DVec3, _: f64, _: &mut PairLoad) {}
}

/// The pair list as the contact pass reads it: i, j, image shifts and chunk bounds
/// (`Pairs::chunk_start`).
pub(crate) type PairList<'a> = (&'a [u32], &'a [u32], &'a [[i8; 3]], &'a [u32]);

/// One chunk of the pair list: i, j and image shift.
type ChunkPairs<'a> = (&'a [u32], &'a [u32], &'a [[i8; 3]]);

/// One chunk of the pair list with what its contact pass reads: the law, the spheres,
/// the cell, the spring time step and the pairs' i, j and image shifts, cut to one
/// length (so indexing them by k needs no bounds checks).
#[derive(Clone, Copy)]
struct Chunk<'a> {
    law: &'a ContactLaw,
    spheres: Spheres<'a>,
    cell: &'a Cell,
    dt: f64,
    ci: &'a [u32],
    cj: &'a [u32],
    cs: &'a [[i8; 3]],
}

impl<'a> Chunk<'a> {
    /// The chunk of pairs `(ci, cj, cs)`.
    #[inline(always)]
    fn new(
        (law, state, cell, dt): (&'a ContactLaw, &'a State, &'a Cell, f64),
        (ci, cj, cs): ChunkPairs<'a>,
    ) -> Self {
        let n = ci.len();
        Chunk {
            law,
            spheres: Spheres::new(state),
            cell,
            dt,
            ci,
            cj: &cj[..n],
            cs: &cs[..n],
        }
    }

    /// The contact stage on pair `k`, with `stage` on it unless it is passed over.
    #[inline(always)]
    fn pair<S: PairStage>(
        &self,
        k: usize,
        shear: &mut DVec3,
        load: &mut PairLoad,
        stage: &mut S,
        acc: &mut PairSums,
    ) {
        let state = &self.spheres;
        if let Some(&j) = self.cj.get(k + AHEAD) {
            state.prefetch(j as usize);
        }
        let (i, j) = (self.ci[k] as usize, self.cj[k] as usize);
        let l = state.pos[j] + self.cell.image_offset(self.cs[k]) - state.pos[i];
        // Pairs surely apart (beyond twice the touch tolerance) that no later stage
        // needs skip the square root and the division; the others are evaluated
        // exactly as by `branch`.
        if !stage.keeps(k) {
            let reach = (state.radius[i] + state.radius[j]) * REACH;
            if l.length_squared() > reach * reach {
                *shear = DVec3::ZERO;
                *load = PairLoad::default();
                return;
            }
        }
        let d = l.length();
        let n = l / d;
        pair_forces(
            self.law,
            state,
            self.cell.strain_rate,
            self.dt,
            (i, j),
            (n, d),
            shear,
            load,
            acc,
        );
        stage.pair(k, (i, j), n, d, load);
    }
}

/// Centre distance, relative to r_i + r_j, beyond which a pair is surely apart: twice
/// the touch tolerance.
const REACH: f64 = 1.0 + 2.0 * TOUCH_TOLERANCE;

/// The contact stage on one chunk of pairs, with `stage` on every pair it does not pass
/// over: four pairs at a time in AVX2 lanes where the CPU has them (`lanes`, the same
/// bits), one at a time otherwise.
#[inline(always)]
fn chunk_forces<S: PairStage>(
    chunk: Chunk,
    shear: &mut [DVec3],
    load: &mut [PairLoad],
    stage: &mut S,
) -> PairSums {
    #[cfg(target_arch = "x86_64")]
    if let Some(avx2) = crate::lanes::Avx2::detect() {
        return lanes::chunk_forces(avx2, chunk, shear, load, stage);
    }
    chunk_forces_from(chunk, 0, shear, load, stage, PairSums::default())
}

/// The contact stage on pairs `first..` of a chunk, one at a time, added to `acc`.
#[inline(always)]
fn chunk_forces_from<S: PairStage>(
    chunk: Chunk,
    first: usize,
    shear: &mut [DVec3],
    load: &mut [PairLoad],
    stage: &mut S,
    mut acc: PairSums,
) -> PairSums {
    let n = chunk.ci.len();
    let (shear, load) = (&mut shear[..n], &mut load[..n]);
    for k in first..n {
        chunk.pair(k, &mut shear[k], &mut load[k], stage, &mut acc);
    }
    acc
}

/// Contact stage: geometry of the listed pairs, the contact law (`pair_forces`), the
/// Love–Weber sums and the servo stiffness Σ k_n n_k² l_k², in one pass over the pairs,
/// with `stages[c]` run on the pairs of chunk c (`Pairs::chunk_start`) as they are
/// evaluated; returns the sums of each chunk and the stages. The list is given as its
/// i, j, image shifts and chunk bounds, and its tangential springs `shear` of the pairs
/// `springs` (a run of whole chunks holding the `owned` ones; the stages may hold its
/// bridge flags), and the loads `load` of the pairs `loads` (a run of whole chunks too).
/// `dt` is the time over which the relative velocity
/// advances the springs (0 re-evaluates forces without advancing history). Only the
/// chunks in `owned` are evaluated (all of them in one process; a rank's share of them
/// when the sample is shared over ranks, `dist`): the others are left as they are,
/// with zero sums.
#[allow(clippy::too_many_arguments)]
pub(crate) fn forces<S: PairStage + Send>(
    law: &ContactLaw,
    state: &State,
    cell: &Cell,
    dt: f64,
    (pi, pj, ps, bounds): PairList,
    (shear, springs): (&mut [DVec3], &Range<usize>),
    (load, loads): (&mut [PairLoad], &Range<usize>),
    stages: Vec<S>,
    owned: Range<usize>,
) -> (Vec<PairSums>, Vec<S>) {
    let parts: Vec<(PairSums, S)> = (
        split_window(shear, bounds, springs),
        split_window(load, bounds, loads),
        stages,
    )
        .into_par_iter()
        .enumerate()
        .map(|(c, (shear, load, mut stage))| {
            if !owned.contains(&c) {
                return (PairSums::default(), stage);
            }
            let range = bounds[c] as usize..bounds[c + 1] as usize;
            let pair = (&pi[range.clone()], &pj[range.clone()], &ps[range]);
            let chunk = Chunk::new((law, state, cell, dt), pair);
            let sums = chunk_forces(chunk, shear, load, &mut stage);
            (sums, stage)
        })
        .collect();
    parts.into_iter().unzip()
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A later stage that keeps every third pair, records what it sees and adds to the
    /// load, as the capillary stage does.
    #[derive(Default, PartialEq, Debug)]
    struct Record(Vec<(usize, usize, usize, [u64; 4])>);

    impl PairStage for Record {
        fn keeps(&self, k: usize) -> bool {
            k.is_multiple_of(3)
        }

        fn pair(
            &mut self,
            k: usize,
            (i, j): (usize, usize),
            n: DVec3,
            d: f64,
            load: &mut PairLoad,
        ) {
            self.0.push((i, j, k, [n.x, n.y, n.z, d].map(f64::to_bits)));
            load.force += n * 1e-3;
        }
    }

    fn bits(v: DVec3) -> [u64; 3] {
        v.to_array().map(f64::to_bits)
    }

    /// What a chunk pass gives, as bits: springs, loads, the sums and the count.
    fn run<S: PairStage>(
        lanes: Option<crate::lanes::Avx2>,
        chunk: Chunk,
        shear: &[DVec3],
        stage: &mut S,
    ) -> (Vec<[u64; 3]>, Vec<[u64; 6]>, Vec<u64>) {
        let mut shear = shear.to_vec();
        let mut load = vec![PairLoad::default(); shear.len()];
        let acc = if let Some(avx2) = lanes {
            lanes::chunk_forces(avx2, chunk, &mut shear, &mut load, stage)
        } else {
            chunk_forces_from(chunk, 0, &mut shear, &mut load, stage, PairSums::default())
        };
        let loads = load
            .iter()
            .map(|l| {
                let (f, m) = (bits(l.force), bits(l.moment));
                [f[0], f[1], f[2], m[0], m[1], m[2]]
            })
            .collect();
        let t = acc.tensor.to_cols_array().map(f64::to_bits);
        let sums = t
            .iter()
            .copied()
            .chain(bits(acc.stiffness))
            .chain([acc.count])
            .collect();
        (shear.iter().map(|&s| bits(s)).collect(), loads, sums)
    }

    /// The lanes give the one-pair path's bits on random pairs: touching, apart, across
    /// the periodic boundary, sticking and sliding, with and without friction, chunks
    /// not a multiple of four long, dry and with a stage.
    #[test]
    fn lanes_give_the_bits_of_one_pair_at_a_time() {
        let Some(avx2) = crate::lanes::Avx2::for_test() else {
            return;
        };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let size = DVec3::new(4e-3, 5e-3, 6e-3);
        let mut cell = Cell::new(size);
        cell.strain_rate = DVec3::new(0.1, -0.2, 0.05);
        let (mut touching, mut listed) = (0, 0);
        for case in 0..200 {
            // Spheres 0..40 are the pairs' i, each j is a sphere of its own (40..80).
            let n = 80;
            let radii: Vec<f64> = (0..n).map(|_| rng.random_range(0.4e-3..0.6e-3)).collect();
            let pos: Vec<DVec3> = (0..n)
                .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()) * size)
                .collect();
            let mut state = State::new(pos, radii, 2650.0, false);
            let rand3 = |rng: &mut ChaCha8Rng, s: f64| {
                DVec3::new(rng.random(), rng.random(), rng.random()) * (2.0 * s) - s
            };
            for i in 0..n {
                state.vel[i] = rand3(&mut rng, 1e-2);
                state.angvel[i] = rand3(&mut rng, 10.0);
            }
            let pairs = rng.random_range(0..40);
            let (mut ci, mut cj, mut cs, mut shear) = (vec![], vec![], vec![], vec![]);
            for p in 0..pairs {
                let (i, j) = (rng.random_range(0..n / 2), n / 2 + p);
                let shift = [0, 1, 2].map(|_| rng.random_range(-1..=1i8));
                // Place j at a distance from i around contact: overlapping, exactly
                // touching, within the tolerance or apart.
                let rsum = state.radius[i] + state.radius[j];
                let gap = match rng.random_range(0..4) {
                    0 => rng.random_range(-0.05..0.0),
                    1 => 0.0,
                    2 => rng.random_range(0.0..3e-9),
                    _ => rng.random_range(0.0..0.1),
                } * rsum;
                let dir = rand3(&mut rng, 1.0).normalize();
                let want = state.pos[i] + dir * (rsum + gap);
                state.pos[j] = want - cell.image_offset(shift);
                ci.push(i as u32);
                cj.push(j as u32);
                cs.push(shift);
                shear.push(rand3(&mut rng, if case % 2 == 0 { 1e-6 } else { 1.0 }));
            }
            for mu in [0.0, 0.5] {
                let law = ContactLaw {
                    young: 7e7,
                    stiffness_ratio: 0.4,
                    mu,
                };
                let chunk = Chunk::new((&law, &state, &cell, 1e-6), (&ci, &cj, &cs));
                let dry = run(Some(avx2), chunk, &shear, &mut Dry);
                (touching, listed) = (touching + dry.2[12], listed + ci.len() as u64);
                assert_eq!(
                    dry,
                    run(None, chunk, &shear, &mut Dry),
                    "dry, case {case}, μ = {mu}"
                );
                let (mut a, mut b) = (Record::default(), Record::default());
                assert_eq!(
                    run(Some(avx2), chunk, &shear, &mut a),
                    run(None, chunk, &shear, &mut b),
                    "stage, case {case}, μ = {mu}"
                );
                assert_eq!(a, b, "stage calls, case {case}, μ = {mu}");
            }
        }
        // Most pairs touch: two of the four gap kinds, and a third of a third.
        let share = touching as f64 / listed as f64;
        assert!((0.5..0.65).contains(&share), "{touching} of {listed} touch");
    }
}
