//! Property tests: noise-free data are fitted exactly from the automatic starting values
//! over wide parameter ranges, and Eq. 8 always equals Vilar's hyperbolic cohesion.

use models::fit::{Curve, fit};
use models::{Hyperbolic, Lu2010, MohrCoulomb, SuctionStressModel, VanGenuchten};
use proptest::prelude::*;

fn log_spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// Fit noise-free data starting from a deliberately wrong template; every parameter must
/// come back within 1e-5 relative.
fn exact_recovery<C: Curve>(truth: &C, wrong: &C, x: &[f64]) -> Result<(), TestCaseError> {
    let y: Vec<f64> = x.iter().map(|&s| truth.value(s)).collect();
    let r = fit(wrong, x, &y, None).unwrap();
    for (t, v) in truth.parameters().iter().zip(&r.values) {
        prop_assert!(
            ((v - t) / t).abs() < 1e-5,
            "{:?} vs {:?}",
            r.values,
            truth.parameters()
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn hyperbola_exact(a in 0.5f64..20.0, log_b in -4.0f64..0.0) {
        let truth = Hyperbolic::new(a, 10f64.powf(log_b));
        // Suctions from a tenth to a hundred times the "knee" a/b.
        let knee = truth.a / truth.b_per_kpa;
        exact_recovery(&truth, &Hyperbolic::new(1.0, 1.0), &log_spaced(0.1 * knee, 100.0 * knee, 25))?;
    }

    #[test]
    fn lu2010_exact(log_alpha in -2.5f64..0.0, n in 1.2f64..6.0) {
        let truth = Lu2010::new(10f64.powf(log_alpha), n);
        let x = log_spaced(0.01 / truth.alpha_per_kpa, 100.0 / truth.alpha_per_kpa, 25);
        exact_recovery(&truth, &Lu2010::new(1.0, 2.0), &x)?;
    }

    #[test]
    fn van_genuchten_exact(log_alpha in -2.5f64..0.0, n in 1.2f64..6.0) {
        let truth = VanGenuchten::new(10f64.powf(log_alpha), n);
        let x = log_spaced(0.01 / truth.alpha_per_kpa, 100.0 / truth.alpha_per_kpa, 25);
        exact_recovery(&truth, &VanGenuchten::new(1.0, 2.0), &x)?;
    }

    #[test]
    fn eq8_is_vilar(c in 0.0f64..60.0, phi in 15.0f64..45.0, a in 0.5f64..10.0,
                    b in 1e-4f64..0.5, net in 0.0f64..500.0, su in 0.0f64..1e4) {
        let mc = MohrCoulomb::new(c, phi);
        let h = Hyperbolic::new(a, b);
        let v = mc.vilar_cohesion(&h);
        let lhs = mc.tau_sscc(net, h.suction_stress(su)) - mc.tau_sscc(net, 0.0);
        let rhs = su / (v.a + v.b_per_kpa * su);
        prop_assert!((lhs - rhs).abs() <= 1e-12 * lhs.abs().max(1.0));
    }
}
