//! Sample preparation: compression to a target stress, lattices, packing files, PSD.

use dem::generate::{CompressSpec, compress, cubic_cell, random_loose};
use dem::psd::Psd;
use dem::{Material, SimParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn compression_of_1000_spheres_reaches_100_kpa_within_1_percent() {
    let psd = Psd::Uniform {
        d_min: 0.8e-3,
        d_max: 1.2e-3,
    };
    let d = psd.sample(1000, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
    let radii: Vec<f64> = d.iter().map(|d| d / 2.0).collect();
    let loose = random_loose(&radii, cubic_cell(&radii, 0.3), 7).unwrap();
    let t = std::time::Instant::now();
    let (sim, report) = compress(
        loose,
        Material::default(),
        SimParams::default(),
        &CompressSpec::default(),
        |phase, p| {
            if p.steps % 2000 == 0 {
                eprintln!(
                    "phase {phase} step {} uf {:.3e} p {:.1} n {:.4}",
                    p.steps, p.unbalanced, p.mean_stress, p.porosity
                )
            }
        },
    )
    .unwrap();
    eprintln!(
        "{:?} {:?} z={} n={}",
        t.elapsed(),
        report,
        sim.coordination_number(),
        sim.porosity()
    );
    assert!(report.converged(), "{report:?}");
    let s = sim.stress().net_diagonal();
    for k in 0..3 {
        assert!((s[k] - 100e3).abs() <= 1e3, "axis {k}: {s}");
    }
    assert!(sim.unbalanced_force_ratio() <= 1e-3);
}
