//! Fusion of liquid bridges on a sphere (paper §2, docs/physics.md §3).
//!
//! On sphere s, two bridges a and b overlap when δ_a + δ_b exceeds the angle between
//! their branch vectors from s, each δ being the filling angle on s. The fusion number
//! m of a bridge counts its overlapping bridges on both of its spheres.

use std::ops::Range;

use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::par::{fixed_bounds, split_at_bounds};

/// One bridge as seen by the fusion pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeGeom {
    /// First sphere.
    pub i: u32,
    /// Second sphere.
    pub j: u32,
    /// Unit branch vector from the centre of i to the centre of j (minimum image).
    pub normal: DVec3,
    /// Filling angle on sphere i (rad).
    pub delta_i: f64,
    /// Filling angle on sphere j (rad).
    pub delta_j: f64,
}

/// How the fusion number reduces a bridge's force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FusionRule {
    /// F' = F/(1 + m): the paper's Eq. 2 (default).
    #[default]
    Linear,
    /// F' = 0 when m ≥ 1: Yade's rule.
    Binary,
    /// F' = F: fusion counted but ignored.
    None,
}

impl FusionRule {
    /// Force factor F'/F for a bridge of fusion number `m`.
    pub fn factor(self, m: u32) -> f64 {
        match self {
            FusionRule::Linear => 1.0 / (1.0 + f64::from(m)),
            FusionRule::Binary => {
                if m == 0 {
                    1.0
                } else {
                    0.0
                }
            }
            FusionRule::None => 1.0,
        }
    }
}

/// One end of a bridge on a sphere: direction from that sphere and its filling angle.
#[derive(Debug, Clone, Copy)]
struct End {
    bridge: u32,
    /// Overlaps with the other bridges' ends on the sphere (in the struct's padding).
    fused: u32,
    dir: DVec3,
    cos: f64,
    sin: f64,
    delta: f64,
}

/// Whether two bridge ends on one sphere, each given by its unit direction from the
/// sphere's centre and its filling angle (rad), overlap: the test of
/// [`FusionWorkspace::compute`], for counting a few bridges without the whole pass.
pub(crate) fn overlaps(a: (DVec3, f64), b: (DVec3, f64)) -> bool {
    End::new(0, a.0, a.1).overlaps(&End::new(1, b.0, b.1))
}

impl End {
    /// The end of bridge `bridge` in direction `dir` with filling angle `delta`.
    fn new(bridge: u32, dir: DVec3, delta: f64) -> End {
        let mut end = End::placed(bridge, dir, delta);
        end.complete();
        end
    }

    /// [`End::new`] but for the sine and cosine, which [`End::complete`] fills in.
    fn placed(bridge: u32, dir: DVec3, delta: f64) -> End {
        End {
            bridge,
            fused: 0,
            dir,
            cos: 1.0,
            sin: 0.0,
            delta,
        }
    }

    /// Fill in the sine and cosine of the filling angle.
    fn complete(&mut self) {
        (self.sin, self.cos) = self.delta.sin_cos();
    }

    /// Whether this end and `other` (on the same sphere) overlap: their angular
    /// separation is below the sum of their filling angles.
    #[inline]
    fn overlaps(&self, other: &End) -> bool {
        if self.delta + other.delta >= std::f64::consts::PI {
            return true;
        }
        // cos(separation) > cos(δa + δb), without trigonometry in the loop.
        self.dir.dot(other.dir) > self.cos * other.cos - self.sin * other.sin
    }
}

/// Reusable buffers for the fusion pass (one per simulation, to avoid allocating each step).
#[derive(Debug, Default)]
pub struct FusionWorkspace {
    ends: Vec<End>,
    start: Vec<u32>,
    /// Position in `ends` of each bridge's end on sphere i and on sphere j.
    slots: Vec<[u32; 2]>,
    /// Next free slot per sphere while filling `ends`.
    fill: Vec<u32>,
    fusion: Vec<u32>,
}

impl FusionWorkspace {
    /// Empty workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// Fusion number m of every bridge (same order as `bridges`). Deterministic and
    /// parallel over spheres.
    pub fn compute(&mut self, n_spheres: usize, bridges: &[BridgeGeom]) -> &[u32] {
        self.compute_part(n_spheres, bridges, 0..n_spheres)
    }

    /// The part of every bridge's fusion number m counted at its ends on the spheres
    /// `spheres` (an end's overlaps are all on its own sphere, so the parts of a split
    /// of the spheres add up to m, exactly). Only the geometry of the bridges with an
    /// end there is read.
    pub fn compute_part(
        &mut self,
        n_spheres: usize,
        bridges: &[BridgeGeom],
        spheres: Range<usize>,
    ) -> &[u32] {
        // Counting sort of the 2·n_b ends by sphere (CSR).
        self.start.clear();
        self.start.resize(n_spheres + 1, 0);
        for b in bridges {
            self.start[b.i as usize + 1] += 1;
            self.start[b.j as usize + 1] += 1;
        }
        for s in 0..n_spheres {
            self.start[s + 1] += self.start[s];
        }
        self.ends.clear();
        self.ends
            .resize(2 * bridges.len(), End::placed(u32::MAX, DVec3::ZERO, 0.0));
        self.slots.clear();
        self.slots.resize(bridges.len(), [0; 2]);
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..n_spheres]);
        for (k, b) in bridges.iter().enumerate() {
            for (e, (s, dir, delta)) in [(b.i, b.normal, b.delta_i), (b.j, -b.normal, b.delta_j)]
                .into_iter()
                .enumerate()
            {
                let slot = &mut self.fill[s as usize];
                self.ends[*slot as usize] = End::placed(k as u32, dir, delta);
                self.slots[k][e] = *slot;
                *slot += 1;
            }
        }
        // In parallel over the spheres' fixed chunks (a chunk's ends are one run of
        // `ends`; the placing above is serial): the trigonometry of the ends, then the
        // overlaps of each with the other bridges' ends on its sphere, each pair of ends
        // tested once (the test is symmetric to the bit).
        let start = &self.start;
        let chunks = fixed_bounds(n_spheres);
        let bounds: Vec<u32> = chunks.iter().map(|&s| start[s as usize]).collect();
        split_at_bounds(&mut self.ends, &bounds)
            .into_par_iter()
            .enumerate()
            .for_each(|(c, ends)| {
                // The chunk's spheres among `spheres`, and their ends.
                let lo = (chunks[c] as usize).max(spheres.start);
                let hi = (chunks[c + 1] as usize).min(spheres.end);
                if lo >= hi {
                    return;
                }
                let first = bounds[c] as usize;
                ends[start[lo] as usize - first..start[hi] as usize - first]
                    .iter_mut()
                    .for_each(End::complete);
                for s in lo..hi {
                    let on = start[s] as usize - first..start[s + 1] as usize - first;
                    for a in on.clone() {
                        for b in a + 1..on.end {
                            if ends[a].bridge != ends[b].bridge && ends[a].overlaps(&ends[b]) {
                                ends[a].fused += 1;
                                ends[b].fused += 1;
                            }
                        }
                    }
                }
            });
        let ends = &self.ends;
        self.fusion.clear();
        self.fusion.extend(
            self.slots
                .iter()
                .map(|sl| ends[sl[0] as usize].fused + ends[sl[1] as usize].fused),
        );
        &self.fusion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bridges of a periodic simple-cubic lattice of n³ spheres, all with filling angle δ.
    fn simple_cubic(n: u32, delta: f64) -> (usize, Vec<BridgeGeom>) {
        let id = |x: u32, y: u32, z: u32| (x % n) + n * ((y % n) + n * (z % n));
        let mut bridges = Vec::new();
        for x in 0..n {
            for y in 0..n {
                for z in 0..n {
                    for (dx, dy, dz) in [(1, 0, 0), (0, 1, 0), (0, 0, 1)] {
                        bridges.push(BridgeGeom {
                            i: id(x, y, z),
                            j: id(x + dx, y + dy, z + dz),
                            normal: DVec3::new(dx as f64, dy as f64, dz as f64),
                            delta_i: delta,
                            delta_j: delta,
                        });
                    }
                }
            }
        }
        ((n * n * n) as usize, bridges)
    }

    #[test]
    fn simple_cubic_fuses_above_45_degrees() {
        let mut ws = FusionWorkspace::new();
        let (n, below) = simple_cubic(3, 44.9f64.to_radians());
        assert!(ws.compute(n, &below).iter().all(|&m| m == 0));
        let (n, above) = simple_cubic(3, 45.1f64.to_radians());
        let m = ws.compute(n, &above).to_vec();
        // Each bridge meets the 4 bridges at 90° on each of its two spheres: m = 8.
        assert_eq!(m.len(), 81);
        assert!(m.iter().all(|&m| m == 8), "{m:?}");
    }

    #[test]
    fn counts_hold_across_sphere_chunks() {
        // 11³ = 1331 spheres: two parallel chunks, ends counted on both sides of the
        // boundary; the analytic m of the simple-cubic lattice everywhere.
        let mut ws = FusionWorkspace::new();
        let (n, below) = simple_cubic(11, 44.9f64.to_radians());
        assert!(n > crate::par::CHUNK);
        assert!(ws.compute(n, &below).iter().all(|&m| m == 0));
        let (n, above) = simple_cubic(11, 45.1f64.to_radians());
        let m = ws.compute(n, &above);
        assert_eq!(m.len(), 3 * 1331);
        assert!(m.iter().all(|&m| m == 8));
    }

    #[test]
    fn parts_over_a_split_of_the_spheres_add_up_to_m() {
        // Spheres split where no chunk is cut and where one is: the parts of the three
        // ranges add up to the analytic m = 8, and a bridge with no end in a range gets
        // nothing from it, whatever its geometry (here made meaningless).
        let mut ws = FusionWorkspace::new();
        let (n, above) = simple_cubic(11, 45.1f64.to_radians());
        for cuts in [[0, 1024, 1024], [0, 700, 1100]] {
            let mut total = vec![0; above.len()];
            for k in 0..3 {
                let part = cuts[k]..if k == 2 { n } else { cuts[k + 1] };
                let mut bridges = above.clone();
                for b in &mut bridges {
                    if !part.contains(&(b.i as usize)) && !part.contains(&(b.j as usize)) {
                        (b.delta_i, b.delta_j, b.normal) = (f64::NAN, f64::NAN, DVec3::ZERO);
                    }
                }
                let m = ws.compute_part(n, &bridges, part.clone());
                for (b, (t, &m)) in above.iter().zip(total.iter_mut().zip(m)) {
                    let ends = [b.i, b.j]
                        .iter()
                        .filter(|&&s| part.contains(&(s as usize)))
                        .count();
                    assert!(m <= 4 * ends as u32, "{m} from {ends} ends");
                    *t += m;
                }
            }
            assert!(total.iter().all(|&m| m == 8), "{cuts:?}");
        }
    }

    #[test]
    fn opposite_bridges_need_more_than_90_degrees() {
        // Two bridges on sphere 0 pointing in opposite directions overlap only past 90°.
        let mk = |delta: f64| {
            vec![
                BridgeGeom {
                    i: 0,
                    j: 1,
                    normal: DVec3::X,
                    delta_i: delta,
                    delta_j: 0.1,
                },
                BridgeGeom {
                    i: 0,
                    j: 2,
                    normal: -DVec3::X,
                    delta_i: delta,
                    delta_j: 0.1,
                },
            ]
        };
        let mut ws = FusionWorkspace::new();
        assert_eq!(ws.compute(3, &mk(89f64.to_radians())), &[0, 0]);
        assert_eq!(ws.compute(3, &mk(91f64.to_radians())), &[1, 1]);
    }

    #[test]
    fn angles_are_taken_on_the_shared_sphere() {
        // Bridges 0–1 and 0–2 at 60° on sphere 0. Large angles on the far spheres 1 and 2
        // must not matter; only δ on sphere 0 does (δ0a + δ0b = 50° + 5° < 60°).
        let n2 = DVec3::new(0.5, 3f64.sqrt() / 2.0, 0.0);
        let b = |d0: f64, d_far: f64| {
            vec![
                BridgeGeom {
                    i: 0,
                    j: 1,
                    normal: DVec3::X,
                    delta_i: d0,
                    delta_j: d_far,
                },
                BridgeGeom {
                    i: 2,
                    j: 0,
                    normal: -n2,
                    delta_i: d_far,
                    delta_j: 5f64.to_radians(),
                },
            ]
        };
        let mut ws = FusionWorkspace::new();
        assert_eq!(
            ws.compute(3, &b(50f64.to_radians(), 80f64.to_radians())),
            &[0, 0]
        );
        assert_eq!(
            ws.compute(3, &b(56f64.to_radians(), 1f64.to_radians())),
            &[1, 1]
        );
    }

    #[test]
    fn rules() {
        assert_eq!(FusionRule::Linear.factor(0), 1.0);
        assert_eq!(FusionRule::Linear.factor(3), 0.25);
        assert_eq!(FusionRule::Binary.factor(0), 1.0);
        assert_eq!(FusionRule::Binary.factor(1), 0.0);
        assert_eq!(FusionRule::None.factor(8), 1.0);
    }
}
