//! The contact law on four pairs at once, in the four f64 lanes of an AVX2 register:
//! the same IEEE operations in the same order as [`super::pair_forces`] (no fused
//! multiply-add), so the same bits, with about a quarter of its arithmetic instructions
//! (docs/performance.md, "Session 10").

use std::arch::x86_64::*;

use glam::DVec3;

use super::{Chunk, PairLoad, PairStage, REACH, TOUCH_TOLERANCE, chunk_forces_from};
use crate::stress::PairSums;

/// Whether this CPU has AVX2 (detected once, then cached by std).
#[inline(always)]
pub(super) fn available() -> bool {
    is_x86_feature_detected!("avx2")
}

/// A 3-vector in each of four lanes.
#[derive(Clone, Copy)]
struct V3 {
    x: __m256d,
    y: __m256d,
    z: __m256d,
}

/// The four lanes of `v` as an array.
#[target_feature(enable = "avx2")]
#[inline]
fn lanes(v: __m256d) -> [f64; 4] {
    let mut a = [0.0; 4];
    // SAFETY: `a` holds four f64, the 32 bytes the unaligned store writes.
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    a
}

/// Lanes `v[idx[0]]`, …, `v[idx[3]]`.
#[target_feature(enable = "avx2")]
#[inline]
fn gather(v: &[f64], idx: [usize; 4]) -> __m256d {
    _mm256_setr_pd(v[idx[0]], v[idx[1]], v[idx[2]], v[idx[3]])
}

/// Lanes `v[idx[0]]`, …, `v[idx[3]]` of a slice of 3-vectors: x and y of two spheres
/// per register (two adjacent f64 each, one load), then unpacked.
#[target_feature(enable = "avx2")]
#[inline]
fn gather3(v: &[DVec3], idx: [usize; 4]) -> V3 {
    let [a, b, c, d] = [&v[idx[0]], &v[idx[1]], &v[idx[2]], &v[idx[3]]];
    let ac = _mm256_setr_pd(a.x, a.y, c.x, c.y);
    let bd = _mm256_setr_pd(b.x, b.y, d.x, d.y);
    V3 {
        x: _mm256_unpacklo_pd(ac, bd),
        y: _mm256_unpackhi_pd(ac, bd),
        z: _mm256_setr_pd(a.z, b.z, c.z, d.z),
    }
}

/// Four 3-vectors stored in a row (12 f64) into lanes.
#[target_feature(enable = "avx2")]
#[inline]
fn load3(v: &[DVec3; 4]) -> V3 {
    let f = v.as_ptr().cast::<f64>();
    // SAFETY: four `repr(C)` DVec3 are 12 f64 in a row; the loads read f64 0..12.
    let [a, b, c] = [0, 4, 8].map(|o| unsafe { _mm256_loadu_pd(f.add(o)) });
    // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3.
    let p = _mm256_blend_pd::<0b1100>(a, b); // x0 y0 x2 y2
    let q = _mm256_permute2f128_pd::<0x21>(a, c); // z0 x1 z2 x3
    let r = _mm256_blend_pd::<0b1100>(b, c); // y1 z1 y3 z3
    V3 {
        x: _mm256_shuffle_pd::<0b1010>(p, q),
        y: _mm256_shuffle_pd::<0b0101>(p, r),
        z: _mm256_shuffle_pd::<0b1010>(q, r),
    }
}

/// Lanes into four 3-vectors stored in a row (the inverse of [`load3`]).
#[target_feature(enable = "avx2")]
#[inline]
fn store3(v: V3, out: &mut [DVec3; 4]) {
    let p = _mm256_shuffle_pd::<0b0000>(v.x, v.y); // x0 y0 x2 y2
    let q = _mm256_shuffle_pd::<0b1010>(v.z, v.x); // z0 x1 z2 x3
    let r = _mm256_shuffle_pd::<0b1111>(v.y, v.z); // y1 z1 y3 z3
    let a = _mm256_permute2f128_pd::<0x20>(p, q);
    let b = _mm256_permute2f128_pd::<0x30>(r, p);
    let c = _mm256_permute2f128_pd::<0x31>(q, r);
    let f = out.as_mut_ptr().cast::<f64>();
    for (o, w) in [(0, a), (4, b), (8, c)] {
        // SAFETY: four `repr(C)` DVec3 are 12 f64 in a row; the stores write f64 0..12.
        unsafe { _mm256_storeu_pd(f.add(o), w) };
    }
}

/// The 4 × 4 transpose: lane p of the result is the lanes p of `m`.
#[target_feature(enable = "avx2")]
#[inline]
fn transpose(m: [__m256d; 4]) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(m[0], m[1]); // a0 b0 a2 b2
    let t1 = _mm256_unpackhi_pd(m[0], m[1]); // a1 b1 a3 b3
    let t2 = _mm256_unpacklo_pd(m[2], m[3]); // c0 d0 c2 d2
    let t3 = _mm256_unpackhi_pd(m[2], m[3]); // c1 d1 c3 d3
    [
        _mm256_permute2f128_pd::<0x20>(t0, t2),
        _mm256_permute2f128_pd::<0x20>(t1, t3),
        _mm256_permute2f128_pd::<0x31>(t0, t2),
        _mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

/// Force and moment lanes into four pair loads stored in a row (24 f64).
#[target_feature(enable = "avx2")]
#[inline]
fn store_loads(f: V3, m: V3, out: &mut [PairLoad; 4]) {
    // Per pair: fx fy fz mx in one register, my mz in the half of another.
    let head = transpose([f.x, f.y, f.z, m.x]);
    let lo = _mm256_unpacklo_pd(m.y, m.z); // my0 mz0 my2 mz2
    let hi = _mm256_unpackhi_pd(m.y, m.z); // my1 mz1 my3 mz3
    let tail = [
        _mm256_castpd256_pd128(lo),
        _mm256_castpd256_pd128(hi),
        _mm256_extractf128_pd::<1>(lo),
        _mm256_extractf128_pd::<1>(hi),
    ];
    let g = out.as_mut_ptr().cast::<f64>();
    for p in 0..4 {
        // SAFETY: four `repr(C)` PairLoads are 24 f64 in a row; pair p's stores write
        // f64 6p..6p + 6.
        unsafe {
            _mm256_storeu_pd(g.add(6 * p), head[p]);
            _mm_storeu_pd(g.add(6 * p + 4), tail[p]);
        }
    }
}

/// The four 3-vectors of `v`, lane by lane.
#[target_feature(enable = "avx2")]
#[inline]
fn scatter3(v: V3) -> [DVec3; 4] {
    let (x, y, z) = (lanes(v.x), lanes(v.y), lanes(v.z));
    [0, 1, 2, 3].map(|p| DVec3::new(x[p], y[p], z[p]))
}

/// `v` in every lane.
#[target_feature(enable = "avx2")]
#[inline]
fn splat3(v: DVec3) -> V3 {
    V3 {
        x: _mm256_set1_pd(v.x),
        y: _mm256_set1_pd(v.y),
        z: _mm256_set1_pd(v.z),
    }
}

/// a + b, component by component.
#[target_feature(enable = "avx2")]
#[inline]
fn add(a: V3, b: V3) -> V3 {
    V3 {
        x: _mm256_add_pd(a.x, b.x),
        y: _mm256_add_pd(a.y, b.y),
        z: _mm256_add_pd(a.z, b.z),
    }
}

/// a − b, component by component.
#[target_feature(enable = "avx2")]
#[inline]
fn sub(a: V3, b: V3) -> V3 {
    V3 {
        x: _mm256_sub_pd(a.x, b.x),
        y: _mm256_sub_pd(a.y, b.y),
        z: _mm256_sub_pd(a.z, b.z),
    }
}

/// a ∘ b, component by component.
#[target_feature(enable = "avx2")]
#[inline]
fn mul(a: V3, b: V3) -> V3 {
    V3 {
        x: _mm256_mul_pd(a.x, b.x),
        y: _mm256_mul_pd(a.y, b.y),
        z: _mm256_mul_pd(a.z, b.z),
    }
}

/// a·s, each lane's vector by its lane's scalar.
#[target_feature(enable = "avx2")]
#[inline]
fn scale(a: V3, s: __m256d) -> V3 {
    V3 {
        x: _mm256_mul_pd(a.x, s),
        y: _mm256_mul_pd(a.y, s),
        z: _mm256_mul_pd(a.z, s),
    }
}

/// a / s, each lane's vector by its lane's scalar.
#[target_feature(enable = "avx2")]
#[inline]
fn div(a: V3, s: __m256d) -> V3 {
    V3 {
        x: _mm256_div_pd(a.x, s),
        y: _mm256_div_pd(a.y, s),
        z: _mm256_div_pd(a.z, s),
    }
}

/// a·b, summed as glam's `dot`: (x + y) + z.
#[target_feature(enable = "avx2")]
#[inline]
fn dot(a: V3, b: V3) -> __m256d {
    let xy = _mm256_add_pd(_mm256_mul_pd(a.x, b.x), _mm256_mul_pd(a.y, b.y));
    _mm256_add_pd(xy, _mm256_mul_pd(a.z, b.z))
}

/// a × b, term by term as glam's `cross`.
#[target_feature(enable = "avx2")]
#[inline]
fn cross(a: V3, b: V3) -> V3 {
    V3 {
        x: _mm256_sub_pd(_mm256_mul_pd(a.y, b.z), _mm256_mul_pd(b.y, a.z)),
        y: _mm256_sub_pd(_mm256_mul_pd(a.z, b.x), _mm256_mul_pd(b.z, a.x)),
        z: _mm256_sub_pd(_mm256_mul_pd(a.x, b.y), _mm256_mul_pd(b.x, a.y)),
    }
}

/// `a` in the lanes of `mask` (all bits set), +0 elsewhere.
#[target_feature(enable = "avx2")]
#[inline]
fn keep(a: V3, mask: __m256d) -> V3 {
    V3 {
        x: _mm256_and_pd(a.x, mask),
        y: _mm256_and_pd(a.y, mask),
        z: _mm256_and_pd(a.z, mask),
    }
}

/// `b` in the lanes of `mask`, `a` elsewhere.
#[target_feature(enable = "avx2")]
#[inline]
fn select(a: V3, b: V3, mask: __m256d) -> V3 {
    V3 {
        x: _mm256_blendv_pd(a.x, b.x, mask),
        y: _mm256_blendv_pd(a.y, b.y, mask),
        z: _mm256_blendv_pd(a.z, b.z, mask),
    }
}

/// The contact stage on one chunk (as [`super::chunk_forces`]): pairs in groups of
/// four through [`quad`], the last few one at a time.
///
/// # Safety
/// The CPU must have AVX2 ([`available`]).
#[target_feature(enable = "avx2")]
pub(super) unsafe fn chunk_forces<S: PairStage>(
    chunk: Chunk,
    shear: &mut [DVec3],
    load: &mut [PairLoad],
    stage: &mut S,
) -> PairSums {
    let n = chunk.ci.len();
    let (shear, load) = (&mut shear[..n], &mut load[..n]);
    let mut acc = LaneSums::new();
    let whole = n - n % 4;
    for k in (0..whole).step_by(4) {
        let (shear, load) = (&mut shear[k..k + 4], &mut load[k..k + 4]);
        quad(
            &chunk,
            k,
            shear.try_into().unwrap(),
            load.try_into().unwrap(),
            stage,
            &mut acc,
        );
    }
    chunk_forces_from(chunk, whole, shear, load, stage, acc.sums())
}

/// The contact stage on pairs `k..k + 4` of the chunk: what [`Chunk::pair`] does to
/// each, in the same order where order matters (the sums, the stage).
#[target_feature(enable = "avx2")]
#[inline]
fn quad<S: PairStage>(
    chunk: &Chunk,
    k: usize,
    shear: &mut [DVec3; 4],
    load: &mut [PairLoad; 4],
    stage: &mut S,
    acc: &mut LaneSums,
) {
    let s = &chunk.spheres;
    for p in 0..4 {
        if let Some(&j) = chunk.cj.get(k + p + super::AHEAD) {
            s.prefetch(j as usize);
        }
    }
    let pairs = [0, 1, 2, 3].map(|p| k + p);
    let ii = pairs.map(|q| chunk.ci[q] as usize);
    let jj = pairs.map(|q| chunk.cj[q] as usize);
    let image = |a: usize| {
        let c = pairs.map(|q| chunk.cs[q][a] as f64);
        _mm256_mul_pd(
            _mm256_setr_pd(c[0], c[1], c[2], c[3]),
            _mm256_set1_pd(chunk.cell.size[a]),
        )
    };
    let offset = V3 {
        x: image(0),
        y: image(1),
        z: image(2),
    };
    let l = sub(add(gather3(s.pos, jj), offset), gather3(s.pos, ii));
    let (ri, rj) = (gather(s.radius, ii), gather(s.radius, jj));
    let rsum = _mm256_add_pd(ri, rj);
    let d2 = dot(l, l);
    let reach = _mm256_mul_pd(rsum, _mm256_set1_pd(REACH));
    let far = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(d2, _mm256_mul_pd(reach, reach)));
    let kept = (0..4).fold(0, |m, p| m | (i32::from(stage.keeps(k + p)) << p));
    let evaluated = (!far | kept) & 0xF;
    if evaluated == 0 {
        *shear = [DVec3::ZERO; 4];
        *load = [PairLoad::default(); 4];
        return;
    }
    let d = _mm256_sqrt_pd(d2);
    let n = div(l, d);
    let tol = _mm256_mul_pd(_mm256_set1_pd(TOUCH_TOLERANCE), rsum);
    let touch_mask = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_sub_pd(d, rsum), tol),
        lane_mask(evaluated),
    );
    let touch = _mm256_movemask_pd(touch_mask);
    let law = chunk.law;
    let kn = _mm256_div_pd(
        _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(2.0 * law.young), ri), rj),
        rsum,
    );
    let fn_ = _mm256_mul_pd(
        kn,
        _mm256_max_pd(_mm256_sub_pd(rsum, d), _mm256_setzero_pd()),
    );
    let ln = scale(n, d);
    let fs = if law.mu == 0.0 {
        splat3(DVec3::ZERO)
    } else {
        // As `pair_forces`: the relative velocity of the contact points, the spring
        // projected into the tangent plane plus its increment, the Coulomb limit.
        let v = sub(
            add(
                sub(gather3(s.vel, jj), gather3(s.vel, ii)),
                mul(splat3(chunk.cell.strain_rate), ln),
            ),
            cross(
                add(
                    scale(gather3(s.angvel, ii), ri),
                    scale(gather3(s.angvel, jj), rj),
                ),
                n,
            ),
        );
        let vt = sub(v, scale(n, dot(v, n)));
        let old = load3(shear);
        let step = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_set1_pd(law.stiffness_ratio), kn),
            _mm256_set1_pd(chunk.dt),
        );
        let fs = sub(sub(old, scale(n, dot(old, n))), scale(vt, step));
        let limit = _mm256_mul_pd(_mm256_set1_pd(law.mu), fn_);
        let len2 = dot(fs, fs);
        let slips = _mm256_cmp_pd::<_CMP_GT_OQ>(len2, _mm256_mul_pd(limit, limit));
        let slipped = scale(fs, _mm256_div_pd(limit, _mm256_sqrt_pd(len2)));
        select(fs, slipped, slips)
    };
    let fs = keep(fs, touch_mask);
    let f = keep(add(scale(n, fn_), fs), touch_mask);
    store3(fs, shear);
    store_loads(f, keep(cross(n, fs), touch_mask), load);
    if touch != 0 {
        add_pairs(acc, f, ln, n, d, kn, touch_mask);
    }
    let (n4, d4) = (scatter3(n), lanes(d));
    for p in 0..4 {
        if evaluated & (1 << p) != 0 {
            stage.pair(k + p, (ii[p], jj[p]), n4[p], d4[p], &mut load[p]);
        }
    }
}

/// All bits set in lane p where bit p of `bits` is, zero elsewhere.
#[target_feature(enable = "avx2")]
#[inline]
fn lane_mask(bits: i32) -> __m256d {
    let b = _mm256_setr_epi64x(1, 2, 4, 8);
    let m = _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(bits.into()), b), b);
    _mm256_castsi256_pd(m)
}

/// Running [`PairSums`] of a chunk in lanes: the nine tensor entries column by column,
/// then the three stiffness terms, and the count.
pub(super) struct LaneSums {
    entries: [__m256d; 3],
    count: u64,
}

impl LaneSums {
    /// No pairs yet.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn new() -> Self {
        LaneSums {
            entries: [_mm256_setzero_pd(); 3],
            count: 0,
        }
    }

    /// As pair sums.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn sums(&self) -> PairSums {
        let [a, b, c] = self.entries.map(|e| lanes(e));
        PairSums {
            tensor: glam::DMat3::from_cols_array(&[
                a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3], c[0],
            ]),
            stiffness: DVec3::new(c[1], c[2], c[3]),
            count: self.count,
        }
    }
}

/// [`PairSums::add_pair`] of each lane in `touch`, in lane order: the products in
/// lanes, turned into one register of entries per pair, added pair after pair (the
/// bits of the sequential sum). A lane not in `touch` adds −0, which changes no sum.
#[target_feature(enable = "avx2")]
#[inline]
fn add_pairs(acc: &mut LaneSums, f: V3, l: V3, n: V3, d: __m256d, kn: __m256d, touch: __m256d) {
    let n2 = mul(n, n);
    let stiff = scale(mul(n2, n2), _mm256_mul_pd(_mm256_mul_pd(kn, d), d));
    let [c0, c1, c2] = [l.x, l.y, l.z].map(|c| scale(f, c));
    let products = [
        [c0.x, c0.y, c0.z, c1.x],
        [c1.y, c1.z, c2.x, c2.y],
        [c2.z, stiff.x, stiff.y, stiff.z],
    ];
    let minus_zero = _mm256_set1_pd(-0.0);
    let mut per_pair = [[minus_zero; 4]; 3];
    for (b, block) in products.into_iter().enumerate() {
        let masked = block.map(|e| _mm256_blendv_pd(minus_zero, e, touch));
        per_pair[b] = transpose(masked);
    }
    for p in 0..4 {
        for (e, pair) in acc.entries.iter_mut().zip(&per_pair) {
            *e = _mm256_add_pd(*e, pair[p]);
        }
    }
    acc.count += u64::from(_mm256_movemask_pd(touch).count_ones());
}
