//! A strength prediction as the front ends ask for it (`sscc strength`, `sscc.strength`):
//! a built-in soil of the paper's tables and explicit values that override it, resolved
//! and checked into the parameters of Eq. 7 and Eq. 8 ([`crate::strength`]).

use crate::paper_sets::{SOILS, find_soil};
use crate::strength::{MohrCoulomb, StrengthPoint};
use crate::suction_stress::Hyperbolic;
use std::fmt;

/// An input of a strength prediction, named in each front end's own words in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrengthField {
    /// The built-in soil.
    Soil,
    /// c' (kPa).
    CPrime,
    /// φ' (degrees).
    PhiPrime,
    /// b of the hyperbolic SSCC (1/kPa).
    B,
    /// A constant φ^b (degrees).
    PhiB,
}

/// The inputs of a strength prediction (`sscc strength`, `sscc.strength`): a built-in
/// soil of the paper's tables and explicit values that override it (kPa, degrees, 1/kPa).
#[derive(Debug, Clone, Copy, Default)]
pub struct StrengthInputs<'a> {
    /// A soil name of [`SOILS`].
    pub soil: Option<&'a str>,
    /// c' (kPa).
    pub c_prime_kpa: Option<f64>,
    /// φ' (degrees).
    pub phi_prime_deg: Option<f64>,
    /// a of the hyperbolic SSCC (default 1 without a soil).
    pub a: Option<f64>,
    /// b of the hyperbolic SSCC (1/kPa).
    pub b_per_kpa: Option<f64>,
    /// A constant φ^b for Eq. 7 (degrees); None: the secant value.
    pub phi_b_deg: Option<f64>,
}

/// The resolved, checked parameters of a strength prediction.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthSetup {
    /// The soil's name, or "custom soil".
    pub label: String,
    /// The hyperbolic SSCC.
    pub sscc: Hyperbolic,
    /// c' and φ'.
    pub mc: MohrCoulomb,
    /// tan φ^b of a constant φ^b, if one was given.
    pub tan_phi_b: Option<f64>,
}

/// Why strength inputs cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum StrengthError {
    /// The soil name is not in [`SOILS`].
    UnknownSoil(String),
    /// The soil has no c', φ' in the paper and none was given.
    NoStrength {
        /// The soil.
        soil: &'static str,
        /// Its table in the paper.
        table: &'static str,
    },
    /// c', φ' or b missing without a soil.
    Missing(StrengthField),
    /// A value outside a > 0, b ≥ 0, c' ≥ 0, 0 < φ' < 90°.
    OutOfRange {
        /// a.
        a: f64,
        /// b (1/kPa).
        b: f64,
        /// c' (kPa).
        c: f64,
        /// φ' (degrees).
        phi: f64,
    },
    /// φ^b outside [0, φ'] (Fredlund: suction adds at most as much strength as net stress).
    PhiB {
        /// φ^b given (degrees).
        phi_b: f64,
        /// φ' (degrees).
        phi: f64,
    },
}

impl StrengthError {
    /// The message, naming each input by `name` (a flag, a keyword argument).
    pub fn describe(&self, name: impl Fn(StrengthField) -> &'static str) -> String {
        let (soil, c, phi, b) = (
            name(StrengthField::Soil),
            name(StrengthField::CPrime),
            name(StrengthField::PhiPrime),
            name(StrengthField::B),
        );
        match self {
            StrengthError::UnknownSoil(n) => {
                let known: Vec<&str> = SOILS.iter().map(|s| s.name).collect();
                format!("{soil} {n:?}: unknown soil (known: {})", known.join(", "))
            }
            StrengthError::NoStrength { soil, table } => format!(
                "soil {soil} has no strength parameters in the paper ({table}): give {c} and {phi}"
            ),
            StrengthError::Missing(StrengthField::B) => {
                format!("{b} (1/kPa) is needed without {soil}")
            }
            StrengthError::Missing(_) => format!("give {soil}, or {c}, {phi} and {b}"),
            StrengthError::OutOfRange { a, b, c, phi } => format!(
                "need a > 0, b ≥ 0, c' ≥ 0 and 0 < φ' < 90°; got a = {a}, b = {b}/kPa, c' = {c} kPa, φ' = {phi}°"
            ),
            StrengthError::PhiB { phi_b, phi } => format!(
                "{} {phi_b}: expected an angle in [0°, φ' = {phi}°]",
                name(StrengthField::PhiB)
            ),
        }
    }
}

impl fmt::Display for StrengthError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(|field| match field {
            StrengthField::Soil => "soil",
            StrengthField::CPrime => "c'",
            StrengthField::PhiPrime => "φ'",
            StrengthField::B => "b",
            StrengthField::PhiB => "φ^b",
        }))
    }
}

impl std::error::Error for StrengthError {}

impl StrengthInputs<'_> {
    /// The soil's values overridden by the explicit ones, checked.
    pub fn resolve(&self) -> Result<StrengthSetup, StrengthError> {
        let soil = match self.soil {
            Some(name) => {
                Some(find_soil(name).ok_or_else(|| StrengthError::UnknownSoil(name.into()))?)
            }
            None => None,
        };
        let c = self
            .c_prime_kpa
            .or(soil.and_then(|s| s.strength).map(|m| m.c_prime_kpa));
        let phi = self
            .phi_prime_deg
            .or(soil.and_then(|s| s.strength).map(|m| m.phi_prime_deg));
        let (Some(c), Some(phi)) = (c, phi) else {
            return Err(match soil {
                Some(s) => StrengthError::NoStrength {
                    soil: s.name,
                    table: s.table,
                },
                None => StrengthError::Missing(if c.is_none() {
                    StrengthField::CPrime
                } else {
                    StrengthField::PhiPrime
                }),
            });
        };
        let a = self.a.or(soil.map(|s| s.sscc.a)).unwrap_or(1.0);
        let b = self
            .b_per_kpa
            .or(soil.map(|s| s.sscc.b_per_kpa))
            .ok_or(StrengthError::Missing(StrengthField::B))?;
        if !(a > 0.0 && b >= 0.0 && c >= 0.0 && phi > 0.0 && phi < 90.0) {
            return Err(StrengthError::OutOfRange { a, b, c, phi });
        }
        let tan_phi_b = match self.phi_b_deg {
            Some(d) if !(0.0..=phi).contains(&d) => {
                return Err(StrengthError::PhiB { phi_b: d, phi });
            }
            d => d.map(|d| d.to_radians().tan()),
        };
        Ok(StrengthSetup {
            label: soil.map_or("custom soil".to_string(), |s| s.name.to_string()),
            sscc: Hyperbolic::new(a, b),
            mc: MohrCoulomb::new(c, phi),
            tan_phi_b,
        })
    }
}

impl StrengthSetup {
    /// Both strengths at suction `su_kpa` (≥ 0) and net stress `net_stress_kpa`.
    pub fn evaluate(&self, net_stress_kpa: f64, su_kpa: f64) -> StrengthPoint {
        self.mc
            .evaluate(&self.sscc, net_stress_kpa, su_kpa, self.tan_phi_b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_resolve_with_overrides_and_checks() {
        // Table 3's glacial till (c' = 10 kPa, φ' = 25.5°, a = 1, b = 1.67e-3/kPa) with φ'
        // overridden: the override wins, the rest comes from the table.
        let till = StrengthInputs {
            soil: Some("glacial-till"),
            phi_prime_deg: Some(30.0),
            ..StrengthInputs::default()
        };
        let s = till.resolve().unwrap();
        assert_eq!(s.mc, MohrCoulomb::new(10.0, 30.0));
        assert_eq!(s.sscc, Hyperbolic::new(1.0, 1.67e-3));
        let bad_phi_b = StrengthInputs {
            phi_b_deg: Some(95.0),
            ..till
        };
        assert_eq!(
            bad_phi_b.resolve(),
            Err(StrengthError::PhiB {
                phi_b: 95.0,
                phi: 30.0
            })
        );
        let none = StrengthInputs::default().resolve().unwrap_err();
        assert_eq!(none, StrengthError::Missing(StrengthField::CPrime));
        assert!(none.to_string().contains("give soil, or c'"), "{none}");
        let unknown = StrengthInputs {
            soil: Some("moon-dust"),
            ..StrengthInputs::default()
        };
        assert!(matches!(
            unknown.resolve(),
            Err(StrengthError::UnknownSoil(_))
        ));
    }
}
