//! The model figures of the paper's built-in parameter sets (Tables 1–3): the hyperbolic
//! SSCCs of Figs. 12–14 and the strength curves of Figs. 17–18, shared by
//! `sscc plot-soils` and `sscc reproduce`.

use models::paper_sets::{SoilKind, SoilSet};
use models::{SOILS, SuctionStressModel, find_soil};

use crate::plot::{Figure, Series, Style};

/// Axis label of suction.
const SU: &str = "Suction Su (kPa)";
/// Axis label of suction stress.
const SIGMA_S: &str = "Suction stress σs (kPa)";

/// `n + 1` suctions from `lo` to `hi` kPa, log-spaced when `log`.
pub fn sweep(lo: f64, hi: f64, n: usize, log: bool) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            if log {
                lo * (hi / lo).powf(t)
            } else {
                lo + (hi - lo) * t
            }
        })
        .collect()
}

/// The hyperbolic SSCC (Eq. 5) of `s` at the suctions `su` (kPa).
pub fn sscc_series(s: &SoilSet, su: &[f64]) -> Series {
    Series::new(
        format!(
            "{} (a = {}, b = {} /kPa)",
            s.label,
            crate::units::short(s.sscc.a),
            crate::units::short(s.sscc.b_per_kpa)
        ),
        su.iter().map(|&x| (x, s.sscc.suction_stress(x))).collect(),
        Style::Line,
    )
}

/// The Table 3 soil `name` (a built-in name with strength parameters).
fn table3_soil(name: &str) -> (&'static SoilSet, models::MohrCoulomb) {
    let s = find_soil(name).expect("built-in soil");
    (s, s.strength.expect("Table 3 soil has strength parameters"))
}

/// Eq. 8 and Eq. 7 with the constant φ^b = arctan(tan φ'/a) of the SSCC's initial slope,
/// for the Table 3 soil `name` at net stress `net` (kPa).
pub fn strength_series(name: &str, net: f64, su: &[f64]) -> Vec<Series> {
    let (s, mc) = table3_soil(name);
    let tan_phi_b0 = mc.tan_phi() / s.sscc.a;
    vec![
        Series::new(
            format!(
                "{}: Eq. 8 (c' = {} kPa, φ' = {}°, b = {:.2e}/kPa)",
                s.label, mc.c_prime_kpa, mc.phi_prime_deg, s.sscc.b_per_kpa
            ),
            su.iter()
                .map(|&x| (x, mc.tau_sscc(net, s.sscc.suction_stress(x))))
                .collect(),
            Style::Line,
        ),
        Series::new(
            format!(
                "{}: Eq. 7, constant φb = {:.1}°",
                s.label,
                tan_phi_b0.atan().to_degrees()
            ),
            su.iter()
                .map(|&x| (x, mc.tau_extended(net, x, tan_phi_b0)))
                .collect(),
            Style::Line,
        ),
    ]
}

/// Figs. 12–13: the hyperbolas of Table 1's six DEM samples.
pub fn dem_sscc_figure() -> Figure {
    let su = sweep(0.1, 1e4, 300, true);
    let mut fig = Figure::new(
        "Figs. 12–13: SSCC model, DEM samples (Table 1)",
        SU,
        SIGMA_S,
    )
    .log_x();
    fig.series = SOILS
        .iter()
        .filter(|s| s.kind == SoilKind::DemSample)
        .map(|s| sscc_series(s, &su))
        .collect();
    fig
}

/// The four real soils of Table 2, in the table's order.
pub fn table2_soils() -> impl Iterator<Item = &'static SoilSet> {
    SOILS.iter().filter(|s| s.table.starts_with("Table 2"))
}

/// The Table 3 soil of Fig. 17.
pub const FIG17_SOILS: [&str; 1] = ["glacial-till"];
/// The Table 3 soils of Fig. 18.
pub const FIG18_SOILS: [&str; 2] = ["red-silt", "madrid-clay"];

/// Fig. 14: Table 2's hyperbolas against Terzaghi's σs = Su, 0–1000 kPa.
pub fn fig14() -> Figure {
    let su = sweep(0.0, 1000.0, 200, false);
    let mut fig = Figure::new("Fig. 14: SSCC model, real soils (Table 2)", SU, SIGMA_S);
    fig.series = table2_soils().map(|s| sscc_series(s, &su)).collect();
    fig.series.push(Series::new(
        "Terzaghi: σs = Su",
        su.iter().map(|&x| (x, x)).collect(),
        Style::Line,
    ));
    fig
}

/// Fig. 17 (`soils` = [`FIG17_SOILS`]) or Fig. 18 ([`FIG18_SOILS`]): strength against
/// suction, 0–600 kPa, at net stress `net` (kPa).
pub fn strength_figure(title: &str, soils: &[&str], net: f64) -> Figure {
    let su = sweep(0.0, 600.0, 200, false);
    let tau = format!("Shear strength τ (kPa), net stress {net} kPa");
    let mut fig = Figure::new(title, SU, tau.as_str());
    fig.series = soils
        .iter()
        .flat_map(|n| strength_series(n, net, &su))
        .collect();
    fig
}

/// The strength gain τ(Su) − τ(0) by Eq. 8 of the Table 3 soil `name` at suction
/// `su` (kPa): σs(Su)·tan φ', independent of the net stress.
pub fn strength_gain(name: &str, su: f64) -> f64 {
    let (s, mc) = table3_soil(name);
    s.sscc.suction_stress(su) * mc.tan_phi()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gain of Eq. 8 at its two analytic limits, which the formula evaluated at a
    /// suction does not assert by itself: σs → Su/a as Su → 0 (slope tan φ'/a) and
    /// σs → 1/b as Su → ∞ (plateau tan φ'/b): glacial till (Table 3: a = 1,
    /// b = 1.67e-3/kPa, φ' = 25.5°) has slope 0.47698 and plateau 285.62 kPa.
    #[test]
    fn glacial_till_gain_has_the_limits_of_the_hyperbola() {
        let slope = strength_gain("glacial-till", 1e-6) / 1e-6;
        assert!((slope - 0.476976).abs() < 1e-5, "{slope}");
        let plateau = strength_gain("glacial-till", 1e12);
        assert!((plateau - 285.62).abs() < 0.01, "{plateau}");
        // Rising and below its plateau in between.
        let gains: Vec<f64> = sweep(1.0, 1e5, 50, true)
            .iter()
            .map(|&su| strength_gain("glacial-till", su))
            .collect();
        assert!(gains.windows(2).all(|w| w[0] < w[1] && w[1] < plateau));
    }

    /// The gain is τ(Su) − τ(0) of the Mohr–Coulomb envelope at any net stress, and
    /// Eq. 7 with the secant φ^b the SSCC implies gives the same τ (the paper's remark
    /// that Eq. 7 is a reformulation of Bishop's effective stress).
    #[test]
    fn the_gain_is_independent_of_the_net_stress_and_equals_eq7_with_the_secant() {
        let (s, mc) = table3_soil("red-silt");
        for net in [0.0, 50.0, 400.0] {
            for su in [10.0, 300.0] {
                let gain = mc.tau_sscc(net, s.sscc.suction_stress(su)) - mc.tau_sscc(net, 0.0);
                assert!((strength_gain("red-silt", su) - gain).abs() < 1e-9 * gain);
                let tau7 = mc.tau_extended(net, su, mc.secant_tan_phi_b(&s.sscc, su));
                assert!((tau7 - mc.tau_sscc(net, s.sscc.suction_stress(su))).abs() < 1e-9 * tau7);
            }
        }
    }

    /// Table 2's soils in the order of its columns as printed in the paper
    /// (`reference/paper-tables.txt`: "Sand Clay, Clay Sand, Jossigny Silt, Kaolin").
    #[test]
    fn table2_soils_are_the_papers_columns() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../reference/paper-tables.txt"
        );
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines().skip_while(|l| !l.starts_with("Table 2"));
        let header = lines.nth(1).unwrap();
        let columns: Vec<String> = header.split('\t').skip(1).map(str::to_lowercase).collect();
        let labels: Vec<String> = table2_soils().map(|s| s.label.to_lowercase()).collect();
        assert_eq!(
            labels.len(),
            columns.len(),
            "{labels:?} against {columns:?}"
        );
        for (label, column) in labels.iter().zip(&columns) {
            assert!(label.ends_with(column.as_str()), "{label} against {column}");
        }
    }
}
