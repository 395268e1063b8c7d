//! Integration stage: gather pair forces per sphere, damp, leapfrog, and apply the
//! cell's affine deformation.

use glam::DVec3;
use rayon::prelude::*;

use crate::cell::Cell;
use crate::contact::PairLoad;
use crate::damping::cundall;
use crate::neighbours::Adjacency;
use crate::par::CHUNK;
use crate::state::{State, inverse_mass_inertia};

#[cfg(target_arch = "x86_64")]
mod lanes;

/// The proof that the CPU has AVX2 ([`crate::lanes::Avx2`]); on other targets a type
/// without values, so the lanes cannot be asked for.
#[cfg(target_arch = "x86_64")]
use crate::lanes::Avx2;
#[cfg(not(target_arch = "x86_64"))]
type Avx2 = std::convert::Infallible;

/// What one integration step reads besides the state.
#[derive(Debug, Clone, Copy)]
pub struct StepInput<'a> {
    /// Time step (s).
    pub dt: f64,
    /// Cundall damping coefficient.
    pub damping: f64,
    /// Per-sphere pair entries, of the spheres from `first` on, indexing `pair_load`.
    pub adjacency: &'a Adjacency,
    /// The first sphere `adjacency` and `reference` hold (0: all of them; a rank of a
    /// sample shared over ranks holds its own spheres', `dist::Ownership`).
    pub first: usize,
    /// Force (on j) and moment of each pair.
    pub pair_load: &'a [PairLoad],
    /// Positions at the last neighbour-list build, of the spheres from `first` on.
    pub reference: &'a [DVec3],
    /// Cell size at the last neighbour-list build.
    pub reference_size: DVec3,
    /// The spheres to advance, `first..end` (a sample shared over ranks advances its
    /// own; the others are left as they are); `None`: all.
    pub owned: Option<(usize, usize)>,
}

/// Advance spheres and cell by one leapfrog step: v(t+dt/2) = v(t−dt/2) + dt·F̃/m,
/// x(t+dt) = (x(t) + dt·v)∘(1 + ε̇·dt), L(t+dt) = L(t)∘(1 + ε̇·dt), with F̃ the damped
/// resultant. Stores the undamped resultant forces in the state (the torques are used
/// in place and not kept) and returns the two largest squared non-affine displacements
/// of distinct spheres since the last neighbour-list build (largest first).
pub fn step(state: &mut State, cell: &mut Cell, input: &StepInput) -> [f64; 2] {
    #[cfg(target_arch = "x86_64")]
    let avx2 = Avx2::detect();
    #[cfg(not(target_arch = "x86_64"))]
    let avx2 = None;
    advance(state, cell, input, avx2)
}

/// [`step`], four spheres at a time in AVX2 lanes where `avx2` holds the proof that the
/// CPU has AVX2, one at a time otherwise: the same bits either way.
fn advance(state: &mut State, cell: &mut Cell, input: &StepInput, avx2: Option<Avx2>) -> [f64; 2] {
    let dt = input.dt;
    let scale = DVec3::ONE + cell.strain_rate * dt;
    let new_size = cell.size * scale;
    let leap = Leap {
        dt,
        damping: input.damping,
        scale,
        ref_scale: new_size / input.reference_size,
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = avx2;
    let (radius, mass, fixed) = (&state.radius, &state.mass, &state.fixed);
    let maxima: Vec<[f64; 2]> = (
        state.pos.par_chunks_mut(CHUNK),
        state.vel.par_chunks_mut(CHUNK),
        state.angvel.par_chunks_mut(CHUNK),
        state.force.par_chunks_mut(CHUNK),
    )
        .into_par_iter()
        .enumerate()
        .filter_map(|(c, (pos, vel, angvel, force))| {
            // The chunk's spheres that are advanced here.
            let start = c * CHUNK;
            let (lo, hi) = input.owned.map_or((start, start + pos.len()), |(a, b)| {
                (a.max(start), b.min(start + pos.len()))
            });
            let part = lo.saturating_sub(start)..hi.saturating_sub(start);
            (lo < hi).then(|| {
                let (pos, vel) = (&mut pos[part.clone()], &mut vel[part.clone()]);
                (
                    lo..hi,
                    (pos, vel, &mut angvel[part.clone()], &mut force[part]),
                )
            })
        })
        .map(|(range, (pos, vel, angvel, force))| {
            // Equal-length chunk slices: indexing them by k needs no bounds checks.
            let n = pos.len();
            let chunk = Chunk {
                first: range.start,
                motion: (pos, &mut vel[..n], &mut angvel[..n]),
                force: &mut force[..n],
                radius: &radius[range.clone()],
                mass: &mass[range.clone()],
                reference: &input.reference[range.start - input.first..range.end - input.first],
                // The fixed spheres of this chunk, ascending.
                fixed: &fixed[fixed.partition_point(|&f| (f as usize) < range.start)
                    ..fixed.partition_point(|&f| (f as usize) < range.end)],
                loads: Loads::new(input, range),
            };
            #[cfg(target_arch = "x86_64")]
            if let Some(avx2) = avx2 {
                return lanes::chunk(avx2, &leap, chunk);
            }
            chunk.advance(&leap, None)
        })
        .collect();
    cell.size = new_size;
    maxima
        .into_iter()
        .fold([0.0; 2], |t, [a, b]| largest_two(largest_two(t, a), b))
}

/// The spheres of one chunk: what a step advances (positions, velocities, angular
/// velocities and resultant forces) and what it reads.
struct Chunk<'a> {
    /// Index of the chunk's first sphere.
    first: usize,
    motion: Motion<'a>,
    force: &'a mut [DVec3],
    radius: &'a [f64],
    mass: &'a [f64],
    reference: &'a [DVec3],
    /// The chunk's fixed spheres (indices in the whole state), ascending.
    fixed: &'a [u32],
    loads: Loads<'a>,
}

impl Chunk<'_> {
    /// Advance every sphere of the chunk; four at a time in AVX2 lanes (the same bits)
    /// where `avx2` holds the proof that the CPU has AVX2 and none of the four is fixed,
    /// one at a time otherwise. Returns the two largest squared non-affine displacements.
    #[inline(always)]
    fn advance(self, leap: &Leap, avx2: Option<Avx2>) -> [f64; 2] {
        let Chunk {
            first,
            motion: (pos, vel, angvel),
            force,
            radius,
            mass,
            reference,
            mut fixed,
            loads,
        } = self;
        #[cfg(not(target_arch = "x86_64"))]
        let _ = avx2;
        let n = pos.len();
        let mut top = [0.0f64; 2];
        let mut k = 0;
        while k < n {
            #[cfg(target_arch = "x86_64")]
            if avx2.is_some()
                && k + 4 <= n
                && fixed.first().is_none_or(|&f| f as usize >= first + k + 4)
            {
                let four = k..k + 4;
                // SAFETY: `avx2` holds an `Avx2`, which exists only where the CPU has AVX2.
                let d2 = unsafe {
                    let (f, m) = lanes::resultant(&loads, k);
                    crate::lanes::store3(f, (&mut force[four.clone()]).try_into().unwrap());
                    lanes::leap(
                        leap,
                        (f, m),
                        (
                            radius[four.clone()].try_into().unwrap(),
                            mass[four.clone()].try_into().unwrap(),
                        ),
                        (
                            (&mut pos[four.clone()]).try_into().unwrap(),
                            (&mut vel[four.clone()]).try_into().unwrap(),
                            (&mut angvel[four.clone()]).try_into().unwrap(),
                        ),
                        reference[four].try_into().unwrap(),
                    )
                };
                top = d2.into_iter().fold(top, largest_two);
                k += 4;
                continue;
            }
            let (f, m) = loads.resultant(k);
            force[k] = f;
            let d2 = leap.sphere(
                k,
                (f, m),
                (radius, mass),
                (&mut fixed, first),
                (&mut *pos, &mut *vel, &mut *angvel),
                reference,
            );
            top = largest_two(top, d2);
            k += 1;
        }
        top
    }
}

/// The constants of one leapfrog step.
#[derive(Debug, Clone, Copy)]
struct Leap {
    /// Time step (s).
    dt: f64,
    /// Cundall damping coefficient.
    damping: f64,
    /// 1 + ε̇·dt per axis: the cell's affine stretch over the step.
    scale: DVec3,
    /// New cell size over the cell size at the last neighbour-list build.
    ref_scale: DVec3,
}

/// Type of the per-sphere arrays of a chunk that one step advances.
type Motion<'a> = (&'a mut [DVec3], &'a mut [DVec3], &'a mut [DVec3]);

impl Leap {
    /// Advance sphere k of a chunk (resultant force `f` and moment sum `m`): damped
    /// velocities, new position; returns its squared non-affine displacement since
    /// the last neighbour-list build. The chunk's next fixed spheres are `fixed`
    /// (consumed as passed; `first` is the chunk's first sphere).
    #[inline(always)]
    fn sphere(
        &self,
        k: usize,
        (f, m): (DVec3, DVec3),
        (radius, mass): (&[f64], &[f64]),
        (fixed, first): (&mut &[u32], usize),
        (pos, vel, angvel): Motion,
        reference: &[DVec3],
    ) -> f64 {
        let dt = self.dt;
        let t = m * -radius[k];
        let (im, ii) = if fixed.first() == Some(&((first + k) as u32)) {
            *fixed = &fixed[1..];
            (0.0, 0.0)
        } else {
            inverse_mass_inertia(mass[k], radius[k])
        };
        let v_now = vel[k] + f * (0.5 * dt * im);
        vel[k] += cundall(f, v_now, self.damping) * (dt * im);
        let w_now = angvel[k] + t * (0.5 * dt * ii);
        angvel[k] += cundall(t, w_now, self.damping) * (dt * ii);
        let x = (pos[k] + vel[k] * dt) * self.scale;
        pos[k] = x;
        (x - reference[k] * self.ref_scale).length_squared()
    }
}

/// The pair loads of a chunk's spheres, as the adjacency lists them.
struct Loads<'a> {
    pair_load: &'a [PairLoad],
    as_j: &'a [u32],
    as_j_start: &'a [u32],
    as_i_start: &'a [u32],
}

impl<'a> Loads<'a> {
    /// The loads of spheres `range`.
    fn new(input: &StepInput<'a>, range: std::ops::Range<usize>) -> Self {
        let adj = input.adjacency;
        let rows = range.start - input.first..=range.end - input.first;
        Loads {
            pair_load: input.pair_load,
            as_j: &adj.as_j,
            as_j_start: &adj.as_j_start[rows.clone()],
            as_i_start: &adj.as_i_start[rows],
        }
    }

    /// Resultant force and moment sum of sphere k of the chunk, in ascending pair
    /// order: the pairs where k is j, then those where it is i.
    #[inline(always)]
    fn resultant(&self, k: usize) -> (DVec3, DVec3) {
        let (mut f, mut m) = (DVec3::ZERO, DVec3::ZERO);
        for &p in self.where_j(k) {
            let load = self.pair_load[p as usize];
            f += load.force;
            m += load.moment;
        }
        for load in self.where_i(k) {
            f -= load.force;
            m += load.moment;
        }
        (f, m)
    }

    /// The pairs where sphere k of the chunk is j, ascending.
    #[inline(always)]
    fn where_j(&self, k: usize) -> &'a [u32] {
        &self.as_j[self.as_j_start[k] as usize..self.as_j_start[k + 1] as usize]
    }

    /// The loads of the pairs where sphere k of the chunk is i, ascending.
    #[inline(always)]
    fn where_i(&self, k: usize) -> &'a [PairLoad] {
        &self.pair_load[self.as_i_start[k] as usize..self.as_i_start[k + 1] as usize]
    }
}

/// The two largest of `top` (largest first) and `v`.
#[inline]
pub(crate) fn largest_two(top: [f64; 2], v: f64) -> [f64; 2] {
    if v > top[0] {
        [v, top[0]]
    } else {
        [top[0], top[1].max(v)]
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The lanes give the one-at-a-time bits: 2,100 spheres (two chunks and a tail
    /// that is not four long), some fixed, random pair loads and adjacency.
    #[test]
    fn lanes_give_the_bits_of_one_sphere_at_a_time() {
        let Some(avx2) = Avx2::for_test() else {
            return;
        };
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = 2100;
        let mut r3 = |s: f64| DVec3::new(rng.random(), rng.random(), rng.random()) * s;
        let pos: Vec<DVec3> = (0..n).map(|_| r3(1e-2)).collect();
        let mut state = State::new(pos.clone(), vec![0.0; n], 2650.0, false);
        let reference: Vec<DVec3> = pos.iter().map(|&x| x + r3(1e-5)).collect();
        for i in 0..n {
            state.vel[i] = r3(2e-2) - 1e-2;
            state.angvel[i] = r3(20.0) - 10.0;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for i in 0..n {
            state.radius[i] = rng.random_range(4e-4..6e-4);
            state.mass[i] = rng.random_range(1e-7..1e-6);
        }
        for i in [0, 1, 2, 3, 5, 1023, 1024, 1500, 2098] {
            state.set_fixed(i, true);
        }
        // Pairs in ascending i, one to three per sphere, each with a random j and a
        // random load: every sphere has a resultant.
        let (mut pi, mut pj) = (vec![], vec![]);
        for i in 0..n {
            for _ in 0..rng.random_range(1..4) {
                pi.push(i as u32);
                pj.push(rng.random_range(0..n) as u32);
            }
        }
        let mut load = vec![];
        for _ in 0..pi.len() {
            let f = DVec3::new(rng.random(), rng.random(), rng.random()) - 0.5;
            let m = DVec3::new(rng.random(), rng.random(), rng.random()) - 0.5;
            load.push(PairLoad {
                force: f,
                moment: m * 1e-4,
            });
        }
        let starts = |key: &[u32]| {
            let mut s = vec![0u32; n + 1];
            for &k in key {
                s[k as usize + 1] += 1;
            }
            for k in 0..n {
                s[k + 1] += s[k];
            }
            s
        };
        let as_j_start = starts(&pj);
        let mut as_j: Vec<u32> = (0..pj.len() as u32).collect();
        as_j.sort_by_key(|&p| pj[p as usize]);
        let adjacency = Adjacency {
            as_i_start: starts(&pi),
            as_j_start,
            as_j,
        };
        let mut cell = Cell::new(DVec3::splat(1e-2));
        cell.strain_rate = DVec3::new(1e-2, -2e-2, 5e-3);
        let input = StepInput {
            dt: 1e-6,
            damping: 0.2,
            adjacency: &adjacency,
            first: 0,
            pair_load: &load,
            reference: &reference,
            reference_size: DVec3::splat(0.99e-2),
            owned: None,
        };
        let bits = |s: &State, c: &Cell, top: [f64; 2]| {
            let v3 = |v: &[DVec3]| {
                v.iter()
                    .flat_map(|x| x.to_array())
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            };
            let mut b = [v3(&s.pos), v3(&s.vel), v3(&s.angvel), v3(&s.force)].concat();
            b.extend(c.size.to_array().map(f64::to_bits));
            b.extend(top.map(f64::to_bits));
            b
        };
        let (mut one, mut four) = (state.clone(), state.clone());
        let (mut c1, mut c4) = (cell, cell);
        let t1 = advance(&mut one, &mut c1, &input, None);
        let t4 = advance(&mut four, &mut c4, &input, Some(avx2));
        assert!(
            bits(&one, &c1, t1) == bits(&four, &c4, t4),
            "lanes and one at a time differ"
        );
        // Advanced in parts that cut chunks (as the ranks of a shared sample do), each
        // sphere gets the same bits, and the parts' largest displacements are the whole's.
        let mut top = [0.0; 2];
        for (a, b) in [(0, 1030), (1030, 1031), (1031, 2047), (2047, n)] {
            let (mut part, mut c) = (state.clone(), cell);
            let owned = Some((a, b));
            let [x, y] = advance(&mut part, &mut c, &StepInput { owned, ..input }, Some(avx2));
            top = largest_two(largest_two(top, x), y);
            for k in 0..n {
                let same = [part.pos[k], part.vel[k], part.angvel[k], part.force[k]]
                    == [four.pos[k], four.vel[k], four.angvel[k], four.force[k]];
                let untouched = [part.pos[k], part.vel[k]] == [state.pos[k], state.vel[k]];
                assert!(
                    if (a..b).contains(&k) { same } else { untouched },
                    "sphere {k}"
                );
            }
        }
        assert_eq!(top.map(f64::to_bits), t4.map(f64::to_bits));
        // The fixed spheres keep their velocities, the others change theirs.
        for (i, (v, v0)) in four.vel.iter().zip(&state.vel).enumerate() {
            assert_eq!(v == v0, state.fixed.contains(&(i as u32)), "sphere {i}");
        }
    }
}
