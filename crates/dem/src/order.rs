//! Spatial ordering of spheres: numbering along a Morton (Z-order) curve, so that
//! spheres close in space are close in memory and the pair stages hit the caches at
//! every sample size.
//!
//! A permutation `perm` lists, for each new index, the sphere's old index.

use glam::DVec3;
use rayon::prelude::*;

/// Bits per axis of the Morton code (3 × 21 = 63 bits).
const BITS: u32 = 21;

/// Spread the low 21 bits of `v` so that bit k lands on bit 3k.
#[inline]
fn spread(v: u64) -> u64 {
    let mut x = v & 0x1f_ffff;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

/// Morton order of centres `pos` (wrapped into a cell of edges `size`) on a grid of
/// spacing about `bin`: the new-to-old permutation, ties broken by the old index, so
/// the order is a pure function of the positions.
pub fn morton_order(pos: &[DVec3], size: DVec3, bin: f64) -> Vec<u32> {
    let cells = (size / bin)
        .ceil()
        .clamp(DVec3::ONE, DVec3::splat((1u64 << BITS) as f64));
    let scale = cells / size;
    let max = cells - 1.0;
    let mut keyed: Vec<(u64, u32)> = pos
        .par_iter()
        .enumerate()
        .map(|(k, &x)| {
            let c = (x * scale).floor().clamp(DVec3::ZERO, max);
            let code = spread(c.x as u64) | spread(c.y as u64) << 1 | spread(c.z as u64) << 2;
            (code, k as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_par_iter().map(|(_, k)| k).collect()
}

/// Reorder `v` by `perm` (new index → old index).
pub fn permute<T: Copy + Send + Sync>(v: &mut Vec<T>, perm: &[u32]) {
    *v = perm.par_iter().map(|&o| v[o as usize]).collect();
}

/// Values stored in permuted order back in input order: `ids[k]` is the input id of
/// stored entry k.
pub fn unpermute<T: Copy + Default>(v: &[T], ids: &[u32]) -> Vec<T> {
    let mut out = vec![T::default(); v.len()];
    for (&x, &id) in v.iter().zip(ids) {
        out[id as usize] = x;
    }
    out
}

/// The inverse permutation (old index → new index).
pub fn inverse(perm: &[u32]) -> Vec<u32> {
    let mut rank = vec![0u32; perm.len()];
    for (new, &old) in perm.iter().enumerate() {
        rank[old as usize] = new as u32;
    }
    rank
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_interleaves_bits() {
        assert_eq!(spread(0b101), 0b001_000_001);
        assert_eq!(spread(0x1f_ffff).count_ones(), 21);
    }

    #[test]
    fn order_is_a_permutation_along_the_curve() {
        let pos: Vec<DVec3> = (0..64)
            .map(|k| DVec3::new((k % 4) as f64, ((k / 4) % 4) as f64, (k / 16) as f64) + 0.5)
            .rev()
            .collect();
        let perm = morton_order(&pos, DVec3::splat(4.0), 1.0);
        let mut seen = perm.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..64).collect::<Vec<u32>>());
        // The first eight spheres fill the 2×2×2 corner block.
        assert!(
            perm[..8]
                .iter()
                .all(|&k| pos[k as usize].max_element() < 2.0)
        );
        let rank = inverse(&perm);
        assert!((0..64).all(|k| perm[rank[k] as usize] == k as u32));
        let mut v: Vec<u32> = (0..64).collect();
        permute(&mut v, &perm);
        assert_eq!(v, perm);
    }
}
