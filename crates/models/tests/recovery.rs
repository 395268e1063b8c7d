//! Recovery of known parameters from synthetic data with 1.5 % multiplicative Gaussian
//! noise (seeded ChaCha8), and the fitting diagnostics.
//!
//! The noise is relative, so the fits use relative weights w = 1/y² (as `sscc fit
//! --weights` would with a column of 1/y²); that is what makes s²(JᵀWJ)⁻¹ the right
//! covariance. Each recovered parameter must lie within 4 standard errors of the true
//! value and within the stated relative tolerance.

use models::fit::{Curve, FitResult, fit};
use models::{
    FredlundXing, Hyperbolic, KhaliliKhabbaz, Lu2010, VanGenuchten, VanGenuchtenResidual,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Standard normal deviate by Box–Muller.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `n` suctions log-spaced over [lo, hi] kPa.
fn suctions(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// y = f(x)·(1 + noise·N(0, 1)).
fn synthetic<C: Curve>(truth: &C, x: &[f64], noise: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    x.iter()
        .map(|&xi| truth.value(xi) * (1.0 + noise * normal(&mut rng)))
        .collect()
}

/// Relative weights 1/y².
fn relative_weights(y: &[f64]) -> Vec<f64> {
    y.iter().map(|v| 1.0 / (v * v)).collect()
}

fn assert_recovered<C: Curve>(truth: &C, r: &FitResult<C>, rel_tol: f64) {
    for (j, (&t, &v)) in truth.parameters().iter().zip(&r.values).enumerate() {
        let se = r.std_errors[j].expect("standard error");
        eprintln!(
            "{}: true {t:.5e}, fitted {v:.5e} ± {se:.2e} ({:.2} s.e.)",
            r.names[j],
            (v - t) / se
        );
        assert!(
            (v - t).abs() < 4.0 * se,
            "{}: {v} vs {t} ± {se}",
            r.names[j]
        );
        assert!(
            ((v - t) / t).abs() < rel_tol,
            "{}: {v} vs {t} beyond {rel_tol}",
            r.names[j]
        );
    }
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert!(r.r2 > 0.99, "R² = {}", r.r2);
}

#[test]
fn hyperbola_sample_b() {
    let truth = Hyperbolic::new(3.3, 0.022);
    let x = suctions(0.5, 2000.0, 30);
    let y = synthetic(&truth, &x, 0.015, 1);
    let r = fit(
        &truth.with_parameters(&[1.0, 1.0]),
        &x,
        &y,
        Some(&relative_weights(&y)),
    )
    .unwrap();
    assert_recovered(&truth, &r, 0.05);
    // 1.5 % noise on σ_s ≤ 45 kPa: the RMSE is of order 0.015·mean σ_s.
    assert!(r.rmse < 0.6, "rmse {}", r.rmse);
}

#[test]
fn lu2010_with_a_peak() {
    let truth = Lu2010::new(0.05, 2.5);
    let x = suctions(1.0, 1000.0, 30);
    let y = synthetic(&truth, &x, 0.015, 2);
    let r = fit(&truth, &x, &y, Some(&relative_weights(&y))).unwrap();
    assert_recovered(&truth, &r, 0.03);
}

#[test]
fn van_genuchten_with_fixed_residual() {
    let truth = VanGenuchten::new(0.1, 1.8).with_residual(0.05);
    let x = suctions(0.5, 1000.0, 30);
    let y = synthetic(&truth, &x, 0.015, 3);
    let r = fit(&truth, &x, &y, Some(&relative_weights(&y))).unwrap();
    assert_recovered(&truth, &r, 0.05);
}

#[test]
fn van_genuchten_with_fitted_residual() {
    let truth = VanGenuchtenResidual(VanGenuchten::new(0.1, 2.0).with_residual(0.08));
    let x = suctions(0.5, 1e4, 30);
    let y = synthetic(&truth, &x, 0.015, 8);
    let template = VanGenuchtenResidual(VanGenuchten::new(1.0, 3.0));
    let r = fit(&template, &x, &y, Some(&relative_weights(&y))).unwrap();
    assert_recovered(&truth, &r, 0.05);
}

#[test]
fn khalili_khabbaz_air_entry() {
    let truth = KhaliliKhabbaz::new(20.0);
    let x = suctions(1.0, 1000.0, 25);
    let y = synthetic(&truth, &x, 0.015, 4);
    let r = fit(&truth, &x, &y, Some(&relative_weights(&y))).unwrap();
    assert_recovered(&truth, &r, 0.05);
}

#[test]
fn fredlund_xing_three_parameters() {
    let truth = FredlundXing::new(30.0, 2.0, 1.0);
    let x = suctions(1.0, 1e4, 40);
    let y = synthetic(&truth, &x, 0.01, 5);
    let r = fit(&truth, &x, &y, Some(&relative_weights(&y))).unwrap();
    assert_recovered(&truth, &r, 0.1);
}

#[test]
fn standard_errors_match_the_scatter_of_replicates() {
    // 300 noisy replicates of the same design: the sample standard deviation of each
    // fitted parameter must agree with the mean reported standard error within 15 %.
    let truth = Hyperbolic::new(3.5, 0.222);
    let x = suctions(0.2, 200.0, 20);
    let reps = 300;
    // Weights from the true curve, so the noise model is exactly the one assumed.
    let w_true: Vec<f64> = x.iter().map(|&s| truth.value(s).powi(-2)).collect();
    let mut vals = vec![Vec::new(); 2];
    let mut ses = [0.0; 2];
    for seed in 0..reps {
        let y = synthetic(&truth, &x, 0.02, 100 + seed);
        let r = fit(&truth, &x, &y, Some(&w_true)).unwrap();
        for j in 0..2 {
            vals[j].push(r.values[j]);
            ses[j] += r.std_errors[j].unwrap() / reps as f64;
        }
    }
    for j in 0..2 {
        let m = vals[j].iter().sum::<f64>() / reps as f64;
        let sd = (vals[j].iter().map(|v| (v - m).powi(2)).sum::<f64>() / (reps - 1) as f64).sqrt();
        eprintln!("param {j}: scatter sd {sd:.4e}, mean s.e. {:.4e}", ses[j]);
        assert!(
            (sd / ses[j] - 1.0).abs() < 0.15,
            "sd {sd} vs s.e. {}",
            ses[j]
        );
    }
}

#[test]
fn zero_weight_removes_an_outlier() {
    let truth = Hyperbolic::new(1.0, 8.33e-3);
    let mut x = suctions(5.0, 1500.0, 15);
    let mut y = synthetic(&truth, &x, 0.01, 6);
    let clean = fit(&truth, &x, &y, None).unwrap();
    x.push(300.0);
    y.push(10.0 * truth.value(300.0));
    let mut w = vec![1.0; x.len()];
    w[x.len() - 1] = 0.0;
    let weighted = fit(&truth, &x, &y, Some(&w)).unwrap();
    assert_eq!(weighted.n_points, 15);
    for j in 0..2 {
        assert!(
            ((weighted.values[j] - clean.values[j]) / clean.values[j]).abs() < 1e-6,
            "{:?} vs {:?}",
            weighted.values,
            clean.values
        );
    }
}

#[test]
fn kaolin_b_over_a_short_range_is_flagged() {
    // Kaolin (Table 2): a = 1, b = 0.25e-3/kPa, so 1/b = 4000 kPa. Over 5–30 kPa the
    // curve departs from σ_s = Su by at most b·Su = 0.75 %, below the 2 % noise: b
    // cannot be determined, and the fit must say so by name.
    let truth = Hyperbolic::new(1.0, 0.25e-3);
    let x = suctions(5.0, 30.0, 6);
    let y = synthetic(&truth, &x, 0.02, 7);
    let r = fit(&truth, &x, &y, Some(&relative_weights(&y))).unwrap();
    let rel_b = r.relative_std_error(1).unwrap_or(f64::INFINITY);
    eprintln!(
        "b = {:.3e} ± {:?}, rel {rel_b:.2}; {:?}",
        r.values[1], r.std_errors[1], r.warnings
    );
    assert!(rel_b > 1.0, "relative s.e. of b {rel_b}");
    assert!(
        r.warnings.iter().any(|w| w.contains("b_per_kpa")),
        "{:?}",
        r.warnings
    );
    // a is still well determined (about 1 within a few per cent).
    assert!((r.values[0] - 1.0).abs() < 0.05, "a = {}", r.values[0]);
}
