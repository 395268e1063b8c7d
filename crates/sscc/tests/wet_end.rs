//! The `terzaghi` wet end (docs/physics.md §4.6) on the simple-cubic lattice of touching
//! spheres, frozen: once flooded (S_r = 1, below the 45° jump at 5.148 kPa, Eq. 10.5)
//! σ_s = Su exactly; on the pendular branch it is the `eq2` run's, bit for bit.

use dem::capillary::fusion::FusionRule;
use dem::capillary::wet_end::WetEnd;
use sscc::config::LatticeKind;
use sscc::experiment::{Silent, StateMeasurement, execute};
use sscc::lattice_drying::LatticeStudy;

/// Suctions (kPa): three flooded (below 5.148 kPa), three pendular.
const SUCTIONS_KPA: [f64; 6] = [1.0, 2.0, 4.0, 8.0, 20.0, 100.0];

/// The frozen simple-cubic study of [`SUCTIONS_KPA`] (toroidal bridges) with `fusion`
/// and `wet_end`.
fn config(fusion: FusionRule, wet_end: WetEnd) -> sscc::config::Config {
    let study = LatticeStudy {
        kind: LatticeKind::SimpleCubic,
        radius: 0.01e-3,
        suctions: SUCTIONS_KPA.iter().map(|s| s * 1e3).collect(),
        model: bridge::Model::Toroidal,
        fusion,
        cells: 2,
        surface_tension: 0.0728,
        contact_angle: 0.0,
    };
    let mut cfg = study.config().unwrap();
    cfg.water.wet_end = wet_end;
    cfg.output.vtk = false;
    cfg.output.plots = false;
    cfg
}

fn run(fusion: FusionRule, wet_end: WetEnd) -> Vec<StateMeasurement> {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(fusion, wet_end);
    cfg.validate().unwrap();
    execute(&cfg, dir.path(), "test", &mut Silent)
        .unwrap()
        .states
}

#[test]
fn flooded_lattice_carries_terzaghi_suction_stress() {
    let states = run(FusionRule::Binary, WetEnd::Terzaghi);
    assert_eq!(states.len(), SUCTIONS_KPA.len());
    for s in states.iter().filter(|s| s.suction_kpa < 5.148) {
        // MaxMe = 8 at Su = 0 and m = 8 here: f = 1, V_w = V_V, S_c = 1 (Eq. 4.8).
        assert!(
            (s.saturation - 1.0).abs() < 1e-12,
            "{}: {}",
            s.suction_kpa,
            s.saturation
        );
        assert!(
            (s.suction_stress_kpa / s.suction_kpa - 1.0).abs() < 1e-9,
            "{} kPa: σs = {} kPa",
            s.suction_kpa,
            s.suction_stress_kpa
        );
        assert!((s.chi - 1.0).abs() < 1e-9);
    }
}

#[test]
fn pendular_branch_is_unchanged() {
    let terzaghi = run(FusionRule::Binary, WetEnd::Terzaghi);
    let eq2 = run(FusionRule::Linear, WetEnd::Eq2);
    let pendular: Vec<_> = terzaghi
        .iter()
        .zip(&eq2)
        .filter(|(t, _)| t.suction_kpa > 5.148)
        .collect();
    assert_eq!(pendular.len(), 3);
    for (t, e) in pendular {
        assert_eq!(t.mean_fusion_number, 0.0);
        assert_eq!(t.suction_stress_kpa, e.suction_stress_kpa);
        assert_eq!(t.saturation, e.saturation);
    }
}

#[test]
fn terzaghi_needs_the_binary_rule() {
    let e = config(FusionRule::Linear, WetEnd::Terzaghi)
        .validate()
        .unwrap_err();
    assert!(
        e.contains("water.wet_end") && e.contains("\"linear\"") && e.contains("binary"),
        "{e}"
    );
}
