//! Work chunks: the unit of parallel work and of ordered reduction.
//!
//! Partial sums are computed per chunk and added in chunk order, so results do not
//! depend on the number of threads or on work stealing. Spheres are cut into chunks of
//! [`CHUNK`]; the pair list into the chunks its build records
//! (`neighbours::Pairs::chunk_start`): CHUNK pairs of the untrimmed list each, so
//! trimming pairs that add nothing leaves every partial sum unchanged.

use std::ops::Range;

/// Number of spheres, or of untrimmed pairs, per parallel chunk.
pub(crate) const CHUNK: usize = 1024;

/// Chunk bounds of a list of `len` items in chunks of [`CHUNK`]: the start of each
/// chunk, then `len`.
pub(crate) fn fixed_bounds(len: usize) -> Vec<u32> {
    (0..len.div_ceil(CHUNK))
        .map(|c| (c * CHUNK) as u32)
        .chain(std::iter::once(len as u32))
        .collect()
}

/// `v` cut into the chunks `bounds[c]..bounds[c + 1]` (`bounds` runs from 0 to
/// `v.len()`).
pub(crate) fn split_at_bounds<'a, T>(v: &'a mut [T], bounds: &[u32]) -> Vec<&'a mut [T]> {
    let mut rest = v;
    bounds
        .windows(2)
        .map(|w| {
            let (chunk, tail) = std::mem::take(&mut rest).split_at_mut((w[1] - w[0]) as usize);
            rest = tail;
            chunk
        })
        .collect()
}

/// [`split_at_bounds`] of `v`, which holds only the items `window` (a run of whole
/// chunks): each chunk inside the window gets its part, every other chunk an empty
/// slice.
pub(crate) fn split_window<'a, T>(
    v: &'a mut [T],
    bounds: &[u32],
    window: &Range<usize>,
) -> Vec<&'a mut [T]> {
    let mut rest = v;
    bounds
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0] as usize, w[1] as usize);
            if a < window.start || b > window.end {
                return &mut [][..];
            }
            let (chunk, tail) = std::mem::take(&mut rest).split_at_mut(b - a);
            rest = tail;
            chunk
        })
        .collect()
}
