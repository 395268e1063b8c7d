//! Suction stress characteristic curves σ_s(Su), in kPa.

use crate::SuctionStressModel;
use crate::fit::{Bound, Curve, free_parameters, log_grid, positive_range};
use serde::{Deserialize, Serialize};

/// The paper's hyperbolic SSCC (Eq. 5): σ_s = Su/(a + b·Su).
///
/// 1/a is the initial slope dσ_s/dSu at Su = 0 (a = 1: Terzaghi's σ_s = Su near
/// saturation), 1/b the asymptote of σ_s at high suction (kPa), and Bishop's
/// χ = σ_s/Su = 1/(a + b·Su).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hyperbolic {
    /// a (dimensionless), > 0.
    pub a: f64,
    /// b in 1/kPa, ≥ 0, as the paper tabulates.
    pub b_per_kpa: f64,
}

impl Hyperbolic {
    /// The hyperbola with `a` (dimensionless) and `b_per_kpa` (1/kPa).
    pub const fn new(a: f64, b_per_kpa: f64) -> Self {
        Hyperbolic { a, b_per_kpa }
    }

    /// Initial slope dσ_s/dSu at Su = 0: 1/a.
    pub fn initial_slope(&self) -> f64 {
        1.0 / self.a
    }

    /// High-suction asymptote of σ_s: 1/b (kPa); infinite when b = 0.
    pub fn asymptote_kpa(&self) -> f64 {
        1.0 / self.b_per_kpa
    }
}

impl SuctionStressModel for Hyperbolic {
    fn chi(&self, su_kpa: f64) -> f64 {
        1.0 / (self.a + self.b_per_kpa * su_kpa)
    }
}

impl Curve for Hyperbolic {
    free_parameters!(a: Bound::Positive, b_per_kpa: Bound::Positive);
    fn value(&self, su: f64) -> f64 {
        self.suction_stress(su)
    }
    fn gradient(&self, su: f64) -> Vec<f64> {
        let d = self.a + self.b_per_kpa * su;
        let g = -su / (d * d);
        vec![g, g * su]
    }
    /// The linearisation Su/σ_s = a + b·Su, fitted by weighted linear least squares over
    /// the points with Su > 0 and σ_s > 0 (weights w·σ_s⁴/Su² transfer the residual
    /// scale of σ_s to Su/σ_s), with each coefficient floored at a small positive value.
    fn initial_guesses(&self, x: &[f64], y: &[f64], w: &[f64]) -> Vec<Self> {
        let pts: Vec<(f64, f64, f64)> = x
            .iter()
            .zip(y)
            .zip(w)
            .filter(|((su, s), w)| **su > 0.0 && **s > 0.0 && **w > 0.0)
            .map(|((&su, &s), &w)| (su, su / s, w * s.powi(4) / (su * su)))
            .collect();
        let sw: f64 = pts.iter().map(|p| p.2).sum();
        let fallback = Hyperbolic::new(1.0, 1e-3);
        if pts.len() < 2 || sw <= 0.0 {
            return vec![fallback];
        }
        let xm = pts.iter().map(|p| p.2 * p.0).sum::<f64>() / sw;
        let ym = pts.iter().map(|p| p.2 * p.1).sum::<f64>() / sw;
        let sxx: f64 = pts.iter().map(|p| p.2 * (p.0 - xm).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| p.2 * (p.0 - xm) * (p.1 - ym)).sum();
        let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
        let a = ym - b * xm;
        let su_max = pts.iter().map(|p| p.0).fold(0.0, f64::max);
        let a0 = if a > 0.0 { a } else { (ym * 1e-3).max(1e-6) };
        let b0 = if b > 0.0 { b } else { 1e-3 * a0 / su_max };
        vec![Hyperbolic::new(a0, b0), fallback]
    }
}

/// Lu, Godt & Wu (2010): σ_s = Su·S_e, with van Genuchten's effective saturation
/// S_e = [1 + (α·Su)^n]^(−(1 − 1/n)). Bishop's χ = S_e.
///
/// For n > 2 the curve has a peak at Su = (n − 2)^(−1/n)/α and then decays; for n ≤ 2
/// it rises monotonically (to 1/α for n = 2, without bound for n < 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lu2010 {
    /// α in 1/kPa (inverse of an air-entry suction), > 0.
    pub alpha_per_kpa: f64,
    /// n (dimensionless), > 1.
    pub n: f64,
}

/// Van Genuchten's effective saturation [1 + (αSu)^n]^(−(1−1/n)) and its derivatives
/// with respect to α and n (shared by [`Lu2010`] and [`crate::VanGenuchten`]).
pub(crate) fn van_genuchten_se(alpha: f64, n: f64, su: f64) -> (f64, f64, f64) {
    if su <= 0.0 {
        return (1.0, 0.0, 0.0);
    }
    let m = 1.0 - 1.0 / n;
    let ax = alpha * su;
    let t = ax.powf(n);
    let bse = 1.0 + t;
    let se = bse.powf(-m);
    // ∂ln S_e/∂α = −m·n·t/(α·B); ∂ln S_e/∂n = −ln B/n² − m·t·ln(αSu)/B.
    let dln_da = -m * n * t / (alpha * bse);
    let dln_dn = -bse.ln() / (n * n) - m * t * ax.ln() / bse;
    (se, se * dln_da, se * dln_dn)
}

impl Lu2010 {
    /// The model with `alpha_per_kpa` (1/kPa) and `n`.
    pub const fn new(alpha_per_kpa: f64, n: f64) -> Self {
        Lu2010 { alpha_per_kpa, n }
    }

    /// The peak (Su, σ_s) in kPa for n > 2, where dσ_s/dSu = 0: with x = αSu,
    /// d[x(1 + xⁿ)^(−m)]/dx ∝ 1 + (1 − mn)xⁿ = 1 − (n − 2)xⁿ, so xⁿ = 1/(n − 2).
    /// None for n ≤ 2 (monotone curve).
    pub fn peak(&self) -> Option<(f64, f64)> {
        (self.n > 2.0).then(|| {
            let su = (self.n - 2.0).powf(-1.0 / self.n) / self.alpha_per_kpa;
            (su, self.suction_stress(su))
        })
    }
}

impl SuctionStressModel for Lu2010 {
    fn chi(&self, su_kpa: f64) -> f64 {
        van_genuchten_se(self.alpha_per_kpa, self.n, su_kpa).0
    }
}

/// Log-spaced α × n grid of starting values, α spanning the inverse of the data's
/// suction range widened by a decade each side.
pub(crate) fn alpha_n_grid(x: &[f64]) -> Vec<(f64, f64)> {
    let (lo, hi) = positive_range(x).unwrap_or((1.0, 1.0));
    let alphas = log_grid(0.1 / hi, 10.0 / lo, 25);
    let ns = [1.05, 1.2, 1.4, 1.7, 2.0, 2.5, 3.0, 4.0, 6.0, 9.0];
    alphas
        .iter()
        .flat_map(|&a| ns.iter().map(move |&n| (a, n)))
        .collect()
}

impl Curve for Lu2010 {
    free_parameters!(alpha_per_kpa: Bound::Positive, n: Bound::Above(1.0));
    fn value(&self, su: f64) -> f64 {
        self.suction_stress(su)
    }
    fn gradient(&self, su: f64) -> Vec<f64> {
        let (_, da, dn) = van_genuchten_se(self.alpha_per_kpa, self.n, su);
        vec![su * da, su * dn]
    }
    fn initial_guesses(&self, x: &[f64], _: &[f64], _: &[f64]) -> Vec<Self> {
        alpha_n_grid(x)
            .into_iter()
            .map(|(a, n)| Lu2010::new(a, n))
            .collect()
    }
}

/// Khalili & Khabbaz (1998): χ = (Su/Su_e)^(−0.55) above the air-entry suction Su_e,
/// χ = 1 below it; σ_s = χ·Su.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KhaliliKhabbaz {
    /// Air-entry (or air-expulsion) suction Su_e in kPa, > 0.
    pub su_e_kpa: f64,
}

impl KhaliliKhabbaz {
    /// Khalili & Khabbaz's best-fit exponent of χ = (Su/Su_e)^(−0.55).
    pub const EXPONENT: f64 = 0.55;

    /// The model with air-entry suction `su_e_kpa` (kPa).
    pub const fn new(su_e_kpa: f64) -> Self {
        KhaliliKhabbaz { su_e_kpa }
    }
}

impl SuctionStressModel for KhaliliKhabbaz {
    fn chi(&self, su_kpa: f64) -> f64 {
        if su_kpa <= self.su_e_kpa {
            1.0
        } else {
            (su_kpa / self.su_e_kpa).powf(-Self::EXPONENT)
        }
    }
}

impl Curve for KhaliliKhabbaz {
    free_parameters!(su_e_kpa: Bound::Positive);
    fn value(&self, su: f64) -> f64 {
        self.suction_stress(su)
    }
    /// ∂σ_s/∂Su_e = 0.55·σ_s/Su_e above air entry, 0 below.
    fn gradient(&self, su: f64) -> Vec<f64> {
        if su <= self.su_e_kpa {
            vec![0.0]
        } else {
            vec![Self::EXPONENT * self.suction_stress(su) / self.su_e_kpa]
        }
    }
    fn initial_guesses(&self, x: &[f64], _: &[f64], _: &[f64]) -> Vec<Self> {
        let (lo, hi) = positive_range(x).unwrap_or((1.0, 1.0));
        log_grid(lo / 10.0, hi, 40)
            .into_iter()
            .map(KhaliliKhabbaz::new)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Central difference of f at p_j, relative step 1e-6.
    fn numeric_gradient<C: Curve>(c: &C, x: f64) -> Vec<f64> {
        let p = c.parameters();
        (0..p.len())
            .map(|j| {
                let h = 1e-6 * p[j].abs();
                let (mut up, mut dn) = (p.clone(), p.clone());
                up[j] += h;
                dn[j] -= h;
                (c.with_parameters(&up).value(x) - c.with_parameters(&dn).value(x)) / (2.0 * h)
            })
            .collect()
    }

    #[test]
    fn analytic_gradients_match_central_differences() {
        for su in [0.3, 2.0, 15.0, 400.0] {
            let checks: [(Vec<f64>, Vec<f64>); 3] = [
                {
                    let c = Hyperbolic::new(3.5, 0.222);
                    (c.gradient(su), numeric_gradient(&c, su))
                },
                {
                    let c = Lu2010::new(0.08, 2.7);
                    (c.gradient(su), numeric_gradient(&c, su))
                },
                {
                    let c = KhaliliKhabbaz::new(1.0);
                    (c.gradient(su), numeric_gradient(&c, su))
                },
            ];
            for (an, nu) in checks {
                for (a, n) in an.iter().zip(&nu) {
                    assert_relative_eq!(*a, *n, max_relative = 1e-6, epsilon = 1e-12);
                }
            }
        }
    }

    #[test]
    fn hyperbola_slope_asymptote_and_chi() {
        let h = Hyperbolic::new(3.3, 0.022);
        // χ = σ_s/Su = 1/(a + b·Su) exactly.
        for su in [0.0, 1.0, 30.0, 1e4] {
            assert_relative_eq!(h.chi(su), 1.0 / (3.3 + 0.022 * su), max_relative = 1e-15);
        }
        // Initial slope 1/a by a forward difference, asymptote 1/b = 45.45 kPa.
        assert_relative_eq!(
            h.suction_stress(1e-6) / 1e-6,
            1.0 / 3.3,
            max_relative = 1e-8
        );
        assert_relative_eq!(h.suction_stress(1e9), 1.0 / 0.022, max_relative = 1e-6);
    }

    /// Maximum of f on [lo, hi] (log scale): a 20 001-point grid, then golden section.
    fn numerical_max(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
        let g = |t: f64| f(t.exp());
        let (l0, l1) = (lo.ln(), hi.ln());
        let n = 20_000;
        let h = (l1 - l0) / n as f64;
        let i = (0..=n)
            .max_by(|&i, &j| g(l0 + i as f64 * h).total_cmp(&g(l0 + j as f64 * h)))
            .unwrap();
        let (mut a, mut b) = (l0 + (i as f64 - 1.0) * h, l0 + (i as f64 + 1.0) * h);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let (c, d) = (b - r * (b - a), a + r * (b - a));
            if g(c) > g(d) { b = d } else { a = c }
        }
        let t = 0.5 * (a + b);
        (t.exp(), g(t))
    }

    #[test]
    fn lu_peak_for_n_above_two() {
        for (alpha, n) in [(0.05, 2.5), (0.5, 3.0), (0.01, 6.0), (1.0, 2.05)] {
            let lu = Lu2010::new(alpha, n);
            let (su, s) = lu.peak().unwrap();
            let (su_num, s_num) =
                numerical_max(|x| lu.suction_stress(x), 1e-4 / alpha, 1e6 / alpha);
            assert_relative_eq!(su, su_num, max_relative = 1e-6);
            assert_relative_eq!(s, s_num, max_relative = 1e-12);
            // Closed form of the peak value: Su_p·((n − 1)/(n − 2))^(−(n − 1)/n).
            assert_relative_eq!(
                s,
                su * ((n - 1.0) / (n - 2.0)).powf(-(n - 1.0) / n),
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn lu_monotone_for_n_up_to_two() {
        for n in [1.2, 1.6, 2.0] {
            let lu = Lu2010::new(0.1, n);
            assert!(lu.peak().is_none());
            let s: Vec<f64> = (0..=900)
                .map(|i| lu.suction_stress(10f64.powf(-3.0 + i as f64 / 100.0)))
                .collect();
            assert!(s.windows(2).all(|w| w[1] > w[0]), "n = {n} not increasing");
        }
        // n = 2: σ_s → 1/α.
        assert_relative_eq!(
            Lu2010::new(0.1, 2.0).suction_stress(1e7),
            10.0,
            max_relative = 1e-9
        );
    }

    #[test]
    fn khalili_khabbaz_is_continuous_at_air_entry() {
        let k = KhaliliKhabbaz::new(20.0);
        assert_eq!(k.chi(10.0), 1.0);
        assert_relative_eq!(k.suction_stress(20.0), 20.0);
        assert_relative_eq!(k.suction_stress(20.0 + 1e-9), 20.0, max_relative = 1e-9);
        // χ(200 kPa) = 10^−0.55 = 0.28184.
        assert_relative_eq!(k.chi(200.0), 0.281838, max_relative = 1e-5);
    }
}
