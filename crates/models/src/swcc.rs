//! Soil–water characteristic curves S_r(Su), suction in kPa.

use crate::SwccModel;
use crate::fit::{Bound, Curve, free_parameters, log_grid, positive_range};
use crate::suction_stress::{alpha_n_grid, van_genuchten_se};
use serde::{Deserialize, Serialize};

/// Van Genuchten (1980): S_r = S_res + (1 − S_res)·[1 + (α·Su)^n]^(−m), m = 1 − 1/n.
///
/// As a [`Curve`] the residual saturation S_res is a fixed setting (0 by default);
/// [`VanGenuchtenResidual`] fits it too. With volumetric water contents θ = θ_s·S_r,
/// S_res = θ_r/θ_s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VanGenuchten {
    /// α in 1/kPa, > 0.
    pub alpha_per_kpa: f64,
    /// n (dimensionless), > 1; m = 1 − 1/n.
    pub n: f64,
    /// Residual degree of saturation S_res ∈ [0, 1).
    pub s_res: f64,
}

impl VanGenuchten {
    /// The model with `alpha_per_kpa` (1/kPa), `n` and no residual saturation.
    pub const fn new(alpha_per_kpa: f64, n: f64) -> Self {
        VanGenuchten {
            alpha_per_kpa,
            n,
            s_res: 0.0,
        }
    }

    /// The same curve with residual saturation `s_res`.
    pub const fn with_residual(self, s_res: f64) -> Self {
        VanGenuchten { s_res, ..self }
    }

    /// m = 1 − 1/n (Mualem's restriction).
    pub fn m(&self) -> f64 {
        1.0 - 1.0 / self.n
    }

    /// Effective saturation S_e = (S_r − S_res)/(1 − S_res).
    pub fn effective_saturation(&self, su_kpa: f64) -> f64 {
        van_genuchten_se(self.alpha_per_kpa, self.n, su_kpa).0
    }
}

impl SwccModel for VanGenuchten {
    fn saturation(&self, su_kpa: f64) -> f64 {
        self.s_res + (1.0 - self.s_res) * self.effective_saturation(su_kpa)
    }
}

impl Curve for VanGenuchten {
    free_parameters!(alpha_per_kpa: Bound::Positive, n: Bound::Above(1.0));
    fn value(&self, su: f64) -> f64 {
        self.saturation(su)
    }
    fn gradient(&self, su: f64) -> Vec<f64> {
        let (_, da, dn) = van_genuchten_se(self.alpha_per_kpa, self.n, su);
        let k = 1.0 - self.s_res;
        vec![k * da, k * dn]
    }
    fn initial_guesses(&self, x: &[f64], _: &[f64], _: &[f64]) -> Vec<Self> {
        alpha_n_grid(x)
            .into_iter()
            .map(|(a, n)| self.with_parameters(&[a, n]))
            .collect()
    }
}

/// Van Genuchten with the residual saturation fitted too: free parameters α, n and
/// S_res ∈ (0, 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VanGenuchtenResidual(pub VanGenuchten);

impl SwccModel for VanGenuchtenResidual {
    fn saturation(&self, su_kpa: f64) -> f64 {
        self.0.saturation(su_kpa)
    }
}

impl Curve for VanGenuchtenResidual {
    fn parameter_names(&self) -> &'static [&'static str] {
        &["alpha_per_kpa", "n", "s_res"]
    }
    fn bounds(&self) -> &'static [Bound] {
        &[Bound::Positive, Bound::Above(1.0), Bound::Between(0.0, 1.0)]
    }
    fn parameters(&self) -> Vec<f64> {
        vec![self.0.alpha_per_kpa, self.0.n, self.0.s_res]
    }
    fn with_parameters(&self, p: &[f64]) -> Self {
        VanGenuchtenResidual(VanGenuchten::new(p[0], p[1]).with_residual(p[2]))
    }
    fn value(&self, su: f64) -> f64 {
        self.0.saturation(su)
    }
    /// ∂S_r/∂S_res = 1 − S_e; the others as for [`VanGenuchten`].
    fn gradient(&self, su: f64) -> Vec<f64> {
        let mut g = self.0.gradient(su);
        g.push(1.0 - self.0.effective_saturation(su));
        g
    }
    /// The α × n grid, each with S_res = 0.001 and half the smallest S_r of the data.
    fn initial_guesses(&self, x: &[f64], y: &[f64], w: &[f64]) -> Vec<Self> {
        let y_min = y.iter().copied().fold(1.0, f64::min).clamp(0.002, 0.9);
        self.0
            .initial_guesses(x, y, w)
            .into_iter()
            .flat_map(|v| [0.001, 0.5 * y_min].map(|s| VanGenuchtenResidual(v.with_residual(s))))
            .collect()
    }
}

/// Fredlund & Xing (1994): S_r = C(Su)/{ln[e + (Su/a)^n]}^m with the correction factor
/// C(Su) = 1 − ln(1 + Su/ψ_r)/ln(1 + 10⁶/ψ_r), which brings S_r to 0 at 10⁶ kPa.
///
/// ψ_r (the residual suction) is a fixed setting; `None` uses C = 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FredlundXing {
    /// a in kPa (near the air-entry suction), > 0.
    pub a_kpa: f64,
    /// n (dimensionless), > 0: steepness.
    pub n: f64,
    /// m (dimensionless), > 0: shape at high suction.
    pub m: f64,
    /// Residual suction ψ_r in kPa of the correction factor (None: no correction).
    pub psi_r_kpa: Option<f64>,
}

impl FredlundXing {
    /// Fredlund & Xing's usual residual suction when none is measured: 1500 kPa.
    pub const DEFAULT_PSI_R_KPA: f64 = 1500.0;

    /// The model with `a_kpa`, `n`, `m` and the default ψ_r = 1500 kPa.
    pub const fn new(a_kpa: f64, n: f64, m: f64) -> Self {
        FredlundXing {
            a_kpa,
            n,
            m,
            psi_r_kpa: Some(Self::DEFAULT_PSI_R_KPA),
        }
    }

    /// Correction factor C(Su) (1 without ψ_r; 0 at 10⁶ kPa with one).
    pub fn correction(&self, su_kpa: f64) -> f64 {
        match self.psi_r_kpa {
            None => 1.0,
            Some(r) => 1.0 - (su_kpa / r).ln_1p() / (1e6 / r).ln_1p(),
        }
    }
}

impl SwccModel for FredlundXing {
    fn saturation(&self, su_kpa: f64) -> f64 {
        let t = (su_kpa.max(0.0) / self.a_kpa).powf(self.n);
        self.correction(su_kpa) * (std::f64::consts::E + t).ln().powf(-self.m)
    }
}

impl Curve for FredlundXing {
    free_parameters!(a_kpa: Bound::Positive, n: Bound::Positive, m: Bound::Positive);
    fn value(&self, su: f64) -> f64 {
        self.saturation(su)
    }
    /// With t = (Su/a)^n and L = ln(e + t): ∂S/∂a = S·m·n·t/(a·L·(e + t)),
    /// ∂S/∂n = −S·m·t·ln(Su/a)/(L·(e + t)), ∂S/∂m = −S·ln L.
    fn gradient(&self, su: f64) -> Vec<f64> {
        if su <= 0.0 {
            // t = 0 and L = 1: S = C(0) = 1 whatever the parameters.
            return vec![0.0; 3];
        }
        let s = self.saturation(su);
        let r = su / self.a_kpa;
        let t = r.powf(self.n);
        let e_t = std::f64::consts::E + t;
        let l = e_t.ln();
        let common = s * self.m * t / (l * e_t);
        vec![common * self.n / self.a_kpa, -common * r.ln(), -s * l.ln()]
    }
    fn initial_guesses(&self, x: &[f64], _: &[f64], _: &[f64]) -> Vec<Self> {
        let (lo, hi) = positive_range(x).unwrap_or((1.0, 1.0));
        let mut out = Vec::new();
        for a in log_grid(lo / 3.0, hi * 3.0, 15) {
            for n in [0.5, 1.0, 2.0, 4.0, 8.0] {
                for m in [0.3, 1.0, 3.0] {
                    out.push(self.with_parameters(&[a, n, m]));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn van_genuchten_values() {
        // α = 0.1/kPa, n = 2 (m = 0.5): at Su = 10 kPa S_e = 2^−0.5.
        let v = VanGenuchten::new(0.1, 2.0).with_residual(0.1);
        assert_relative_eq!(
            v.effective_saturation(10.0),
            0.5f64.sqrt(),
            max_relative = 1e-14
        );
        assert_relative_eq!(
            v.saturation(10.0),
            0.1 + 0.9 * 0.5f64.sqrt(),
            max_relative = 1e-14
        );
        assert_eq!(v.saturation(0.0), 1.0);
    }

    #[test]
    fn fredlund_xing_values_and_gradient() {
        let f = FredlundXing::new(50.0, 2.0, 1.0);
        // Su = a: t = 1, L = ln(e + 1) = 1.31326; C = 1 − ln(1 + 50/1500)/ln(1 + 10⁶/1500).
        let c = 1.0 - (1.0f64 + 50.0 / 1500.0).ln() / (1.0f64 + 1e6 / 1500.0).ln();
        assert_relative_eq!(
            f.saturation(50.0),
            c / (1.0 + std::f64::consts::E).ln(),
            max_relative = 1e-14
        );
        assert_relative_eq!(f.saturation(1e6), 0.0, epsilon = 1e-12);
        for su in [5.0, 50.0, 700.0] {
            let g = f.gradient(su);
            let p = f.parameters();
            for j in 0..3 {
                let h = 1e-6 * p[j];
                let (mut up, mut dn) = (p.clone(), p.clone());
                up[j] += h;
                dn[j] -= h;
                let num = (f.with_parameters(&up).value(su) - f.with_parameters(&dn).value(su))
                    / (2.0 * h);
                assert_relative_eq!(g[j], num, max_relative = 1e-6, epsilon = 1e-12);
            }
        }
    }
}
