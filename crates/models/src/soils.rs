//! The paper's parameter sets: Table 1 (DEM samples), Table 2 (SSCCs of real soils) and
//! Table 3 (strength of real soils), each with its source.

use crate::sscc::Hyperbolic;
use crate::strength::MohrCoulomb;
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

    #[test]
    fn tables_as_printed_in_the_paper() {
        let ab = |n: &str| {
            let s = find_soil(n).unwrap().sscc;
            (s.a, s.b_per_kpa)
        };
        assert_eq!(ab("sample-a"), (3.5, 0.222));
        assert_eq!(ab("sample-b"), (3.3, 0.022));
        assert_eq!(ab("PSD4"), (5.0, 0.238));
        assert_eq!(ab("madrid clay sand"), (1.0, 2.94e-3));
        assert_eq!(ab("kaolin"), (1.0, 0.25e-3));
        let till = find_soil("glacial_till").unwrap();
        assert_eq!(till.strength, Some(MohrCoulomb::new(10.0, 25.5)));
        assert_eq!(SOILS.iter().filter(|s| s.strength.is_some()).count(), 3);
        assert!(find_soil("loess").is_none());
    }
}
