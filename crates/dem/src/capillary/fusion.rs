//! Fusion of liquid bridges on a sphere (paper §2, docs/physics.md §3).
//!
//! On sphere s, two bridges a and b overlap when δ_a + δ_b exceeds the angle between
//! their branch vectors from s, each δ being the filling angle on s. The fusion number
//! m of a bridge counts its overlapping bridges on both of its spheres.

use glam::DVec3;
use serde::{Deserialize, Serialize};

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

impl End {
    /// The end of bridge `bridge` in direction `dir` with filling angle `delta`.
    fn new(bridge: u32, dir: DVec3, delta: f64) -> End {
        let (sin, cos) = delta.sin_cos();
        End {
            bridge,
            fused: 0,
            dir,
            cos,
            sin,
            delta,
        }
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

/// The bridge ends on one sphere at a time, and the overlaps of each with the others
/// there: a bridge's m is the sum of its two ends' counts (on its two spheres).
#[derive(Debug, Default)]
pub struct SphereEnds {
    ends: Vec<End>,
}

impl SphereEnds {
    /// Start a new sphere.
    pub fn clear(&mut self) {
        self.ends.clear();
    }

    /// Add the end of bridge `bridge` on the sphere: its unit direction from the
    /// sphere's centre and its filling angle there (rad).
    pub fn push(&mut self, bridge: u32, dir: DVec3, delta: f64) {
        self.ends.push(End::new(bridge, dir, delta));
    }

    /// Each end's bridge and number of overlaps with the other bridges' ends on the
    /// sphere, in the order pushed (each pair of ends tested once: the test is
    /// symmetric to the bit).
    pub fn count(&mut self) -> impl Iterator<Item = (u32, u32)> + '_ {
        let ends = &mut self.ends;
        for a in 0..ends.len() {
            for b in a + 1..ends.len() {
                if ends[a].bridge != ends[b].bridge && ends[a].overlaps(&ends[b]) {
                    ends[a].fused += 1;
                    ends[b].fused += 1;
                }
            }
        }
        ends.iter().map(|e| (e.bridge, e.fused))
    }
}

#[cfg(test)]
mod tests {
    use std::ops::Range;

    use super::*;

    /// One bridge as seen by the fusion pass.
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct BridgeGeom {
        /// First sphere.
        i: u32,
        /// Second sphere.
        j: u32,
        /// Unit branch vector from the centre of i to the centre of j (minimum image).
        normal: DVec3,
        /// Filling angle on sphere i (rad).
        delta_i: f64,
        /// Filling angle on sphere j (rad).
        delta_j: f64,
    }

    /// The part of each bridge's m counted at its ends on the spheres `spheres` (all of
    /// them: m), sphere by sphere as `Capillary` counts them.
    fn counted(bridges: &[BridgeGeom], spheres: Range<usize>) -> Vec<u32> {
        let mut m = vec![0; bridges.len()];
        let mut on = SphereEnds::default();
        for s in spheres {
            on.clear();
            for (k, b) in bridges.iter().enumerate() {
                if b.i as usize == s {
                    on.push(k as u32, b.normal, b.delta_i);
                }
                if b.j as usize == s {
                    on.push(k as u32, -b.normal, b.delta_j);
                }
            }
            for (k, f) in on.count() {
                m[k as usize] += f;
            }
        }
        m
    }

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
        let (n, below) = simple_cubic(3, 44.9f64.to_radians());
        assert!(counted(&below, 0..n).iter().all(|&m| m == 0));
        let (n, above) = simple_cubic(3, 45.1f64.to_radians());
        let m = counted(&above, 0..n);
        // Each bridge meets the 4 bridges at 90° on each of its two spheres: m = 8.
        assert_eq!(m.len(), 81);
        assert!(m.iter().all(|&m| m == 8), "{m:?}");
    }

    #[test]
    fn counts_hold_across_sphere_chunks() {
        // 11³ = 1331 spheres, more than a chunk of the recount: the analytic m of the
        // simple-cubic lattice everywhere.
        let (n, below) = simple_cubic(11, 44.9f64.to_radians());
        assert!(n > crate::par::CHUNK);
        assert!(counted(&below, 0..n).iter().all(|&m| m == 0));
        let (n, above) = simple_cubic(11, 45.1f64.to_radians());
        let m = counted(&above, 0..n);
        assert_eq!(m.len(), 3 * 1331);
        assert!(m.iter().all(|&m| m == 8));
    }

    #[test]
    fn parts_over_a_split_of_the_spheres_add_up_to_m() {
        // Spheres split where no chunk is cut and where one is: the parts of the three
        // ranges add up to the analytic m = 8, and a bridge with no end in a range gets
        // nothing from it, whatever its geometry (here made meaningless).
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
                let m = counted(&bridges, part.clone());
                for (b, (t, m)) in above.iter().zip(total.iter_mut().zip(m)) {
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
        assert_eq!(counted(&mk(89f64.to_radians()), 0..3), &[0, 0]);
        assert_eq!(counted(&mk(91f64.to_radians()), 0..3), &[1, 1]);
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
        assert_eq!(
            counted(&b(50f64.to_radians(), 80f64.to_radians()), 0..3),
            &[0, 0]
        );
        assert_eq!(
            counted(&b(56f64.to_radians(), 1f64.to_radians()), 0..3),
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
