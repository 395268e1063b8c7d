//! The paper's parameter sets: Table 1 (DEM samples), Table 2 (SSCCs of real soils) and
//! Table 3 (strength of real soils), each with its source.

use crate::strength::MohrCoulomb;
use crate::suction_stress::Hyperbolic;
use serde::Serialize;

/// Where a parameter set comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SoilKind {
    /// Fitted by the paper to its own DEM simulations.
    DemSample,
    /// Fitted by the paper to laboratory data from the literature.
    RealSoil,
}

/// A named, built-in parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SoilSet {
    /// Lookup name (kebab-case), e.g. `glacial-till`.
    pub name: &'static str,
    /// Display name, e.g. "Compacted glacial till".
    pub label: &'static str,
    /// DEM sample or real soil.
    pub kind: SoilKind,
    /// The paper's table and figure.
    pub table: &'static str,
    /// Source of the data the paper fitted.
    pub reference: &'static str,
    /// Hyperbolic SSCC (Eq. 5).
    pub sscc: Hyperbolic,
    /// Saturated strength parameters (Table 3 only).
    pub strength: Option<MohrCoulomb>,
}

const PAPER: &str = "Mesoscale analysis of the suction stress characteristic curve for unsaturated granular materials";

const fn dem(
    name: &'static str,
    label: &'static str,
    fig: &'static str,
    a: f64,
    b: f64,
) -> SoilSet {
    SoilSet {
        name,
        label,
        kind: SoilKind::DemSample,
        table: fig,
        reference: PAPER,
        sscc: Hyperbolic::new(a, b),
        strength: None,
    }
}

const fn real(
    name: &'static str,
    label: &'static str,
    table: &'static str,
    reference: &'static str,
    b: f64,
    strength: Option<MohrCoulomb>,
) -> SoilSet {
    SoilSet {
        name,
        label,
        kind: SoilKind::RealSoil,
        table,
        reference,
        sscc: Hyperbolic::new(1.0, b),
        strength,
    }
}

/// All built-in sets, in the order of the paper's tables.
pub const SOILS: &[SoilSet] = &[
    dem(
        "sample-a",
        "DEM sample A (coarse)",
        "Table 1, Figs. 5 and 12",
        3.5,
        0.222,
    ),
    dem(
        "sample-b",
        "DEM sample B (fine)",
        "Table 1, Figs. 5 and 12",
        3.3,
        0.022,
    ),
    dem(
        "psd1",
        "DEM sample PSD1",
        "Table 1, Figs. 9 and 13",
        3.5,
        0.222,
    ),
    dem(
        "psd2",
        "DEM sample PSD2",
        "Table 1, Figs. 9 and 13",
        15.0,
        0.25,
    ),
    dem(
        "psd3",
        "DEM sample PSD3",
        "Table 1, Figs. 9 and 13",
        15.0,
        0.175,
    ),
    dem(
        "psd4",
        "DEM sample PSD4",
        "Table 1, Figs. 9 and 13",
        5.0,
        0.238,
    ),
    real(
        "sand-clay",
        "Sand clay",
        "Table 2, Fig. 14",
        "Blight (1967)",
        8.33e-3,
        None,
    ),
    real(
        "madrid-clay-sand",
        "Madrid clay sand",
        "Table 2, Fig. 14",
        "Escario & Sáez (1986)",
        2.94e-3,
        None,
    ),
    real(
        "jossigny-silt",
        "Jossigny silt",
        "Table 2, Fig. 14",
        "Cui & Delage (1993)",
        1.61e-3,
        None,
    ),
    real(
        "kaolin",
        "Kaolin",
        "Table 2, Fig. 14",
        "Khalili & Khabbaz (1998)",
        0.25e-3,
        None,
    ),
    real(
        "glacial-till",
        "Compacted glacial till",
        "Table 3, Fig. 17",
        "Gan, Fredlund & Rahardjo (1988)",
        1.67e-3,
        Some(MohrCoulomb::new(10.0, 25.5)),
    ),
    real(
        "red-silt",
        "Red silt",
        "Table 3, Fig. 18",
        "Escario (1989)",
        1.11e-3,
        Some(MohrCoulomb::new(30.0, 31.0)),
    ),
    real(
        "madrid-clay",
        "Madrid clay",
        "Table 3, Fig. 18",
        "Escario (1989)",
        1.92e-3,
        Some(MohrCoulomb::new(49.0, 38.4)),
    ),
];

/// The built-in set called `name` (case-insensitive; `_` and spaces read as `-`).
pub fn find_soil(name: &str) -> Option<&'static SoilSet> {
    let key = name.trim().to_lowercase().replace(['_', ' '], "-");
    SOILS.iter().find(|s| s.name == key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SuctionStressModel;

    /// The paper's Tables 1–3 as printed (`reference/paper-tables.txt`, copied verbatim
    /// from its text): per table, its rows of numbers (the header row left out), each
    /// scaled by 10⁻³ where its label says so.
    fn paper_tables() -> Vec<Vec<Vec<f64>>> {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../reference/paper-tables.txt"
        );
        let text = std::fs::read_to_string(path).unwrap();
        let mut tables: Vec<Vec<Vec<f64>>> = Vec::new();
        for line in text.lines().filter(|l| !l.starts_with('#')) {
            if line.starts_with("Table ") {
                tables.push(Vec::new());
            } else if !line.starts_with("Item") {
                let mut cells = line.split('\t');
                let scale = if cells.next().unwrap().contains("10 ") {
                    1e-3
                } else {
                    1.0
                };
                let row = cells.map(|c| c.replace(',', ".").parse::<f64>().unwrap() * scale);
                tables.last_mut().unwrap().push(row.collect());
            }
        }
        tables
    }

    /// Every built-in set against the paper's tables as transcribed from its text, column
    /// by column in the tables' order (Table 1: a and b of A, B, PSD1–PSD4; Table 2: b of
    /// the four real soils, a = 1; Table 3: c', φ', a, b).
    #[test]
    fn sets_equal_the_papers_tables() {
        let tables = paper_tables();
        assert_eq!(tables.len(), 3);
        let in_table = |t: &'static str| SOILS.iter().filter(move |s| s.table.starts_with(t));
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs();
        for (k, s) in in_table("Table 1").enumerate() {
            assert!(close(s.sscc.a, tables[0][0][k]), "{}: a", s.name);
            assert!(close(s.sscc.b_per_kpa, tables[0][1][k]), "{}: b", s.name);
        }
        for (k, s) in in_table("Table 2").enumerate() {
            assert!(close(s.sscc.a, tables[1][0][k]), "{}: a", s.name);
            assert!(close(s.sscc.b_per_kpa, tables[1][1][k]), "{}: b", s.name);
        }
        for (k, s) in in_table("Table 3").enumerate() {
            let mc = s.strength.unwrap();
            assert!(close(mc.c_prime_kpa, tables[2][0][k]), "{}: c'", s.name);
            assert!(close(mc.phi_prime_deg, tables[2][1][k]), "{}: φ'", s.name);
            assert!(close(s.sscc.a, tables[2][2][k]), "{}: a", s.name);
            assert!(close(s.sscc.b_per_kpa, tables[2][3][k]), "{}: b", s.name);
        }
        let counts: [usize; 3] = [6, 4, 3];
        for (t, n) in ["Table 1", "Table 2", "Table 3"].into_iter().zip(counts) {
            assert_eq!(in_table(t).count(), n, "{t}");
        }
        assert_eq!(
            tables.iter().map(|t| t[0].len()).collect::<Vec<_>>(),
            counts
        );
    }

    /// The paper's text (§3.2): "The maximal suction stresses of samples A and B are 5 kPa
    /// and 50 kPa", read here through the model's asymptote σs(Su → ∞) = 1/b, rounded to
    /// the one significant digit the paper gives.
    #[test]
    fn maximal_suction_stresses_are_the_papers() {
        let one_digit = |x: f64| {
            let scale = 10f64.powf(x.log10().floor());
            (x / scale).round() * scale
        };
        for (name, stated) in [("sample-a", 5.0), ("sample-b", 50.0)] {
            let s = find_soil(name).unwrap().sscc;
            let plateau = s.suction_stress(1e9);
            assert!(
                (one_digit(plateau) - stated).abs() < 1e-9,
                "{name}: {plateau} kPa"
            );
            assert!((plateau - 1.0 / s.b_per_kpa).abs() < 1e-6 * plateau);
        }
        assert!(find_soil("Glacial_Till").is_some() && find_soil("loess").is_none());
    }
}
