//! Shear strength of unsaturated soils: the SSCC form (paper Eq. 8) and extended
//! Mohr–Coulomb (paper Eq. 7).
//!
//! Eq. 7, τ = c' + (σ − u_a)·tan φ' + Su·tan φ^b, needs tan φ^b. The one implied by an
//! SSCC is taken here as the **secant** value tan φ^b = σ_s(Su)/Su · tan φ' = χ·tan φ',
//! the constant that makes Eq. 7 give the strength of Eq. 8 at that suction. It shows
//! what extended Mohr–Coulomb would need: a φ^b that falls with suction, from
//! arctan(tan φ'/a) at saturation (φ^b = φ' for a = 1) towards 0. (The tangent value
//! dσ_s/dSu·tan φ' would instead give the slope of τ(Su).) A constant φ^b, the classic
//! use of Eq. 7, is available through [`MohrCoulomb::evaluate`]'s `tan_phi_b` argument.

use crate::SuctionStressModel;
use crate::suction_stress::Hyperbolic;
use serde::{Deserialize, Serialize};

/// Saturated effective strength parameters c' and φ'.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MohrCoulomb {
    /// Effective cohesion c' in kPa.
    pub c_prime_kpa: f64,
    /// Effective friction angle φ' in degrees.
    pub phi_prime_deg: f64,
}

/// Strength at one suction and net stress, by both equations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrengthPoint {
    /// Suction Su (kPa).
    pub suction_kpa: f64,
    /// Net normal stress σ − u_a (kPa).
    pub net_stress_kpa: f64,
    /// Suction stress σ_s (kPa) of the SSCC.
    pub suction_stress_kpa: f64,
    /// Bishop's χ = σ_s/Su of the SSCC.
    pub chi: f64,
    /// Shear strength by Eq. 8, τ = c' + [(σ − u_a) + σ_s]·tan φ' (kPa).
    pub tau_kpa: f64,
    /// tan φ^b used in Eq. 7 (secant χ·tan φ' unless a constant was given).
    pub tan_phi_b: f64,
    /// φ^b in degrees.
    pub phi_b_deg: f64,
    /// Shear strength by Eq. 7, τ = c' + (σ − u_a)·tan φ' + Su·tan φ^b (kPa).
    pub tau_extended_mc_kpa: f64,
}

impl MohrCoulomb {
    /// Strength parameters c' (kPa) and φ' (degrees).
    pub const fn new(c_prime_kpa: f64, phi_prime_deg: f64) -> Self {
        MohrCoulomb {
            c_prime_kpa,
            phi_prime_deg,
        }
    }

    /// tan φ'.
    pub fn tan_phi(&self) -> f64 {
        self.phi_prime_deg.to_radians().tan()
    }

    /// Eq. 8: τ = c' + [(σ − u_a) + σ_s]·tan φ' (kPa).
    pub fn tau_sscc(&self, net_stress_kpa: f64, suction_stress_kpa: f64) -> f64 {
        self.c_prime_kpa + (net_stress_kpa + suction_stress_kpa) * self.tan_phi()
    }

    /// Eq. 7: τ = c' + (σ − u_a)·tan φ' + Su·tan φ^b (kPa).
    pub fn tau_extended(&self, net_stress_kpa: f64, su_kpa: f64, tan_phi_b: f64) -> f64 {
        self.c_prime_kpa + net_stress_kpa * self.tan_phi() + su_kpa * tan_phi_b
    }

    /// The secant tan φ^b = σ_s(Su)/Su·tan φ' = χ(Su)·tan φ' implied by an SSCC, with
    /// which Eq. 7 reproduces Eq. 8 at suction `su_kpa`.
    pub fn secant_tan_phi_b(&self, sscc: &impl SuctionStressModel, su_kpa: f64) -> f64 {
        sscc.chi(su_kpa) * self.tan_phi()
    }

    /// Both strengths at suction `su_kpa` and net stress `net_stress_kpa`; Eq. 7 uses
    /// `tan_phi_b` when given, otherwise the secant value.
    pub fn evaluate(
        &self,
        sscc: &impl SuctionStressModel,
        net_stress_kpa: f64,
        su_kpa: f64,
        tan_phi_b: Option<f64>,
    ) -> StrengthPoint {
        let sigma_s = sscc.suction_stress(su_kpa);
        let tan_phi_b = tan_phi_b.unwrap_or_else(|| self.secant_tan_phi_b(sscc, su_kpa));
        StrengthPoint {
            suction_kpa: su_kpa,
            net_stress_kpa,
            suction_stress_kpa: sigma_s,
            chi: sscc.chi(su_kpa),
            tau_kpa: self.tau_sscc(net_stress_kpa, sigma_s),
            tan_phi_b,
            phi_b_deg: tan_phi_b.atan().to_degrees(),
            tau_extended_mc_kpa: self.tau_extended(net_stress_kpa, su_kpa, tan_phi_b),
        }
    }

    /// Vilar's (2006) hyperbolic apparent cohesion τ − τ_sat = Su/(a' + b'·Su) equivalent
    /// to Eq. 8 with the hyperbolic SSCC: a' = a/tan φ', b' = b/tan φ' (1/kPa), returned
    /// as a hyperbola in the apparent cohesion.
    pub fn vilar_cohesion(&self, sscc: &Hyperbolic) -> Hyperbolic {
        Hyperbolic::new(sscc.a / self.tan_phi(), sscc.b_per_kpa / self.tan_phi())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn glacial_till_at_500_kpa() {
        // Table 3: c' = 10 kPa, φ' = 25.5°, a = 1, b = 1.67e-3/kPa. At Su = 500 kPa and
        // zero net stress: σ_s = 500/(1 + 0.835) = 272.48 kPa,
        // τ = 10 + 272.48·tan 25.5° = 10 + 272.48·0.476976 = 139.97 kPa.
        let mc = MohrCoulomb::new(10.0, 25.5);
        let h = Hyperbolic::new(1.0, 1.67e-3);
        let p = mc.evaluate(&h, 0.0, 500.0, None);
        assert_relative_eq!(p.suction_stress_kpa, 272.479, max_relative = 1e-5);
        assert_relative_eq!(p.tau_kpa, 139.966, max_relative = 1e-5);
        // The secant φ^b reproduces Eq. 8 exactly, with tan φ^b = χ·tan φ'.
        assert_relative_eq!(p.tau_extended_mc_kpa, p.tau_kpa, max_relative = 1e-14);
        assert_relative_eq!(p.tan_phi_b, 0.476976 / 1.835, max_relative = 1e-5);
    }

    #[test]
    fn eq8_equals_vilar_hyperbolic_cohesion() {
        for (c, phi, a, b) in [(30.0, 31.0, 1.0, 1.11e-3), (49.0, 38.4, 1.0, 1.92e-3)] {
            let mc = MohrCoulomb::new(c, phi);
            let h = Hyperbolic::new(a, b);
            let v = mc.vilar_cohesion(&h);
            for net in [0.0, 100.0] {
                let tau_sat = mc.tau_sscc(net, 0.0);
                for su in [1.0, 50.0, 500.0, 5000.0] {
                    let lhs = mc.tau_sscc(net, h.suction_stress(su)) - tau_sat;
                    let rhs = su / (v.a + v.b_per_kpa * su);
                    assert_relative_eq!(lhs, rhs, max_relative = 1e-12);
                }
            }
        }
    }

    #[test]
    fn constant_phi_b_is_linear_in_suction() {
        let mc = MohrCoulomb::new(10.0, 25.5);
        let h = Hyperbolic::new(1.0, 1.67e-3);
        let t = mc.tan_phi();
        let p = mc.evaluate(&h, 50.0, 200.0, Some(t));
        assert_relative_eq!(
            p.tau_extended_mc_kpa,
            10.0 + 250.0 * t,
            max_relative = 1e-14
        );
        assert_relative_eq!(p.phi_b_deg, 25.5, max_relative = 1e-12);
    }
}
