//! Regular lattices of touching equal spheres, for verification.

use glam::DVec3;

use crate::packing_io::Packing;

/// n×n×n unit cells of edge `edge`, one sphere of radius `radius` per basis point
/// (basis in units of the edge).
fn lattice(n: usize, edge: f64, basis: &[DVec3], radius: f64) -> Packing {
    let mut positions = Vec::with_capacity(n * n * n * basis.len());
    for iz in 0..n {
        for iy in 0..n {
            for ix in 0..n {
                let corner = DVec3::new(ix as f64, iy as f64, iz as f64);
                positions.extend(basis.iter().map(|b| (corner + *b) * edge));
            }
        }
    }
    let radii = vec![radius; positions.len()];
    Packing {
        positions,
        radii,
        cell: DVec3::splat(n as f64 * edge),
        clump: None,
    }
}

/// Simple cubic lattice: n×n×n unit cells of edge 2R with touching spheres of radius
/// R (6 contacts each, critical filling angle 45°). Use `n ≥ 2`, so that no sphere
/// touches its own periodic image.
pub fn simple_cubic(n: usize, radius: f64) -> Packing {
    lattice(n, 2.0 * radius, &[DVec3::splat(0.5)], radius)
}

/// Face-centred cubic ("tetrahedral") close packing: n×n×n unit cells of edge 2√2·R
/// with 4 touching spheres of radius R each (12 contacts, critical angle 30°).
pub fn fcc(n: usize, radius: f64) -> Packing {
    let q = 0.25;
    let basis = [
        DVec3::new(q, q, q),
        DVec3::new(q + 0.5, q + 0.5, q),
        DVec3::new(q + 0.5, q, q + 0.5),
        DVec3::new(q, q + 0.5, q + 0.5),
    ];
    lattice(n, 2.0 * std::f64::consts::SQRT_2 * radius, &basis, radius)
}
