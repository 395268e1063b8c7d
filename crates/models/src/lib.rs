//! Constitutive models of unsaturated soils and their fitting.
//!
//! - Suction stress characteristic curves (SSCC, [`suction_stress`]): the paper's hyperbola
//!   σ_s = Su/(a + b·Su) (Eq. 5), Lu, Godt & Wu (2010) and Khalili & Khabbaz (1998).
//! - Bishop's χ theories ([`chi`]): χ = S_r^κ, κ = 1 ("Theory 1") and κ = 3 ("Theory 2").
//! - Soil–water characteristic curves (SWCC, [`swcc`]): van Genuchten and Fredlund–Xing.
//! - Shear strength ([`strength`]): extended Mohr–Coulomb (Eq. 7) and the SSCC form (Eq. 8).
//! - Weighted Levenberg–Marquardt fitting with bounds, standard errors, R² and RMSE
//!   ([`mod@fit`]); the models by name, as `sscc fit` and Python's `sscc.fit` choose
//!   them ([`named`]).
//! - The paper's parameter sets, Tables 1–3 ([`paper_sets`]).
//!
//! # Units
//!
//! This crate works in **kPa**, the unit in which the soil mechanics literature and the
//! paper tabulate these models (b in 1/kPa, α in 1/kPa). Every field and argument carries
//! its unit in its name (`su_kpa`, `b_per_kpa`, `c_prime_kpa`); dimensionless ones carry
//! none. Callers working in SI (the rest of `sscc`) divide pascals by 1000 at the boundary.
//!
//! Sign conventions are those of the project: suction Su = u_a − u_w ≥ 0, suction stress
//! σ_s ≥ 0 for attraction, effective stress σ' = (σ − u_a) + σ_s, Bishop's χ = σ_s/Su.
//!
//! The crate is pure computation: no I/O, no dependency on other crates of the project.

pub mod chi;
pub mod fit;
pub mod named;
pub mod paper_sets;
pub mod prediction;
pub mod strength;
pub mod suction_stress;
pub mod swcc;

pub use chi::BishopChi;
pub use fit::{Bound, Curve, FitError, FitResult, fit};
pub use named::{FitOptions, Fitted, ModelKind, fit_model};
pub use paper_sets::{SOILS, SoilSet, find_soil};
pub use prediction::{StrengthError, StrengthField, StrengthInputs, StrengthSetup};
pub use strength::MohrCoulomb;
pub use suction_stress::{Hyperbolic, KhaliliKhabbaz, Lu2010};
pub use swcc::{FredlundXing, VanGenuchten, VanGenuchtenResidual};

/// A suction stress characteristic curve: suction stress as a function of suction.
///
/// Implementors give Bishop's χ = σ_s/Su; the suction stress follows.
pub trait SuctionStressModel {
    /// Bishop's parameter χ = σ_s/Su at suction `su_kpa` (kPa, ≥ 0); at Su = 0 the limit
    /// of σ_s/Su, i.e. the initial slope dσ_s/dSu.
    fn chi(&self, su_kpa: f64) -> f64;

    /// Suction stress σ_s (kPa) at suction `su_kpa` (kPa).
    fn suction_stress(&self, su_kpa: f64) -> f64 {
        su_kpa * self.chi(su_kpa)
    }
}

/// A soil–water characteristic curve: degree of saturation as a function of suction.
pub trait SwccModel {
    /// Degree of saturation S_r ∈ [0, 1] at suction `su_kpa` (kPa, ≥ 0).
    fn saturation(&self, su_kpa: f64) -> f64;
}
