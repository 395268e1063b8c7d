//! Lattice verification (paper Figs. 2–3) against the analytic toroidal solutions of
//! `reference/regular-packings-toroidal.csv`, the jump at the critical filling angle,
//! and the fusion count.

use sscc::config::LatticeKind;
use sscc::experiment::{Silent, StateMeasurement, execute};
use sscc::lattice_drying::LatticeStudy;
use sscc::units::{Dimension, parse_list};

/// One analytic row: (filling angle °, suction kPa, S_r, σ_s kPa).
fn reference(packing: &str) -> Vec<(f64, f64, f64, f64)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../reference/regular-packings-toroidal.csv"
    );
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with(packing))
        .map(|l| {
            let v: Vec<f64> = l.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
            (v[0], v[1], v[2], v[4])
        })
        .collect()
}

fn lattice(packing: LatticeKind, suctions: &str, model: &str) -> Vec<StateMeasurement> {
    let dir = tempfile::tempdir().unwrap();
    let study = LatticeStudy {
        kind: packing,
        radius: 0.01e-3,
        suctions: parse_list(suctions, Dimension::Pressure).unwrap(),
        model: model.parse().unwrap(),
        fusion: dem::capillary::fusion::FusionRule::Linear,
        cells: 3,
        surface_tension: 0.0728,
        contact_angle: 0.0,
    };
    let mut cfg = study.config().unwrap();
    cfg.output.vtk = false;
    cfg.output.plots = false;
    execute(&cfg, dir.path(), "test", &mut Silent)
        .unwrap()
        .states
}

fn check_against_reference(packing: LatticeKind, name: &str, critical_kpa: f64) {
    let mut rows: Vec<_> = reference(name)
        .into_iter()
        .filter(|r| r.1 > critical_kpa * 1.02)
        .collect();
    rows.sort_by(|a, b| a.1.total_cmp(&b.1)); // a drying path applies suctions in ascending order
    assert!(rows.len() >= 10);
    let list: Vec<String> = rows.iter().map(|r| format!("{}", r.1)).collect();
    let states = lattice(packing, &(list.join(",") + "kPa"), "toroidal");
    assert_eq!(states.len(), rows.len());
    let mut worst = (0.0f64, 0.0f64);
    for (s, r) in states.iter().zip(&rows) {
        assert!((s.suction_kpa - r.1).abs() < 1e-9 * r.1);
        let e_sr = (s.saturation / r.2 - 1.0).abs();
        let e_ss = (s.suction_stress_kpa / r.3 - 1.0).abs();
        worst = (worst.0.max(e_sr), worst.1.max(e_ss));
        assert!(
            e_sr < 5e-3,
            "{name} at {} kPa: Sr {} vs {}",
            r.1,
            s.saturation,
            r.2
        );
        assert!(
            e_ss < 5e-3,
            "{name} at {} kPa: σs {} vs {}",
            r.1,
            s.suction_stress_kpa,
            r.3
        );
        assert_eq!(
            s.mean_fusion_number, 0.0,
            "pendular state fused at {} kPa",
            r.1
        );
    }
    eprintln!(
        "{name}: worst relative error Sr {:.2e}, σs {:.2e} over {} suctions",
        worst.0,
        worst.1,
        rows.len()
    );
}

#[test]
fn simple_cubic_matches_the_toroidal_solution() {
    check_against_reference(LatticeKind::SimpleCubic, "simple_cubic", 5.148);
}

#[test]
fn fcc_matches_the_toroidal_solution() {
    check_against_reference(LatticeKind::Fcc, "fcc", 29.83);
}

#[test]
fn simple_cubic_jumps_at_45_degrees() {
    // Toroidal critical suction γ/(√2 R) = 5.148 kPa: just below it every bridge meets
    // the 4 bridges at 90° on each sphere (m = 8), every pore floods and F drops by 1/9.
    let s = lattice(LatticeKind::SimpleCubic, "5.0,5.3kPa", "toroidal");
    let (wet, dry) = (&s[0], &s[1]);
    assert_eq!(wet.mean_fusion_number, 8.0);
    assert_eq!(dry.mean_fusion_number, 0.0);
    assert!(
        (wet.bridges_per_particle - 6.0).abs() < 1e-12
            && (dry.bridges_per_particle - 6.0).abs() < 1e-12
    );
    assert!(
        (wet.saturation - 1.0).abs() < 1e-12,
        "flooded Sr {}",
        wet.saturation
    );
    assert!(
        (dry.saturation - 0.1821).abs() < 0.01,
        "pendular Sr {} near 0.1821 at 45°",
        dry.saturation
    );
    // σs just above the critical suction: 8.086 kPa at 45° (docs/physics.md §10.6); below it ≈ 1/9.
    assert!(
        (dry.suction_stress_kpa / 8.086 - 1.0).abs() < 0.02,
        "σs {}",
        dry.suction_stress_kpa
    );
    assert!(
        wet.suction_stress_kpa < dry.suction_stress_kpa / 8.0,
        "no jump: {} vs {}",
        wet.suction_stress_kpa,
        dry.suction_stress_kpa
    );
}

#[test]
fn fcc_jumps_at_30_degrees() {
    // Toroidal critical suction 29.83 kPa; above 30° each bridge meets the 4 bridges at
    // 60° on each sphere: m = 8.
    let s = lattice(LatticeKind::Fcc, "29.5,30.2kPa", "toroidal");
    assert_eq!(s[0].mean_fusion_number, 8.0);
    assert_eq!(s[1].mean_fusion_number, 0.0);
    assert!((s[0].bridges_per_particle - 12.0).abs() < 1e-12);
    // Eq. 4.5 with f = Me/MaxMe: the saturated reference is the probe at Su = 0, where
    // the bridges at 90° overlap too (m = 12), so the pores the bridges leave fill to 8/12
    // (docs/physics.md §4.5), not completely.
    let (sr, sp) = (s[0].saturation, s[0].pendular_saturation);
    assert!(
        (sr - (sp + (1.0 - sp) * 8.0 / 12.0)).abs() < 1e-9,
        "Sr {sr}, ΣV_m/V_V {sp}"
    );
    assert!(
        (s[1].saturation - 0.2430).abs() < 0.005,
        "Sr {} near 0.2430 at 30°",
        s[1].saturation
    );
    assert!(
        (s[1].suction_stress_kpa / 25.51 - 1.0).abs() < 0.01,
        "σs {}",
        s[1].suction_stress_kpa
    );
    assert!(s[0].suction_stress_kpa < s[1].suction_stress_kpa / 8.0);
}

#[test]
fn young_laplace_lattice_is_close_to_toroidal() {
    // The toroidal model is a few per cent low in force (docs/physics.md §2.7).
    let yl = lattice(LatticeKind::SimpleCubic, "10,100,1000kPa", "young-laplace");
    let to = lattice(LatticeKind::SimpleCubic, "10,100,1000kPa", "toroidal");
    for (a, b) in yl.iter().zip(&to) {
        let rel = a.suction_stress_kpa / b.suction_stress_kpa - 1.0;
        assert!(
            (-0.01..0.08).contains(&rel),
            "at {} kPa YL/toroidal − 1 = {rel}",
            a.suction_kpa
        );
    }
    // As Su → ∞, σs → πγ/(2R) = 11.435 kPa.
    let hi = lattice(LatticeKind::SimpleCubic, "50000kPa", "young-laplace");
    assert!(
        (hi[0].suction_stress_kpa / 11.435 - 1.0).abs() < 0.02,
        "σs {}",
        hi[0].suction_stress_kpa
    );
}

/// Issue 11, defect 4: a state with a quantity that is not a finite number is named by
/// its column (the run then ends with exit 1); χ, NaN at Su = 0 by definition, is not.
#[test]
fn a_state_that_is_not_a_number_is_named() {
    let mut row = lattice(LatticeKind::SimpleCubic, "0, 10 kPa", "toroidal")[0].clone();
    assert!(row.chi.is_nan(), "χ at Su = 0");
    assert_eq!(row.first_non_finite(), None);
    row.net_stress_kpa = f64::INFINITY;
    row.porosity = f64::NAN;
    let (column, value) = row.first_non_finite().unwrap();
    assert_eq!(column, "porosity");
    assert!(value.is_nan());
}

/// Issue 11, plots: `sscc.svg` names the sample in its title, draws the fitted
/// hyperbola with a and b in the legend, marks step-capped and stationary states with
/// legend entries, and uses the Okabe–Ito palette (its blue, #0072B2, first).
#[test]
fn the_sscc_plot_shows_the_fit_the_marked_states_and_the_sample() {
    use sscc::experiment::Ending;
    use sscc::experiment::states::StatesWriter;
    let mut rows = lattice(LatticeKind::SimpleCubic, "2, 10, 100 kPa", "toroidal");
    rows[1].equilibrium = Ending::StepCap;
    rows[2].equilibrium = Ending::Stationary;
    let dir = tempfile::tempdir().unwrap();
    let mut writer = StatesWriter::new(dir.path(), true).named(Some("sample X"));
    for row in rows {
        writer.push(row).unwrap();
    }
    let svg = std::fs::read_to_string(dir.path().join("sscc.svg")).unwrap();
    for needle in [
        "SSCC: sample X",
        "fit σs = Su/(a + b·Su): a = ",
        "step cap reached",
        "stationary",
        "#0072B2",
    ] {
        assert!(svg.contains(needle), "sscc.svg lacks {needle:?}");
    }
}
