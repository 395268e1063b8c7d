//! The fold of D*(δ1): rupture gap, and the stable bridge at a given gap.
//!
//! For fixed (r, θ, u*) the gap D*(δ1) rises from 0 at δ1 → 0 to a maximum, the
//! rupture gap, and falls again through D* = 0 (the bridge between touching spheres)
//! to negative gaps. Below the rupture gap two bridges exist; the stable one is on the
//! falling, larger-δ1 branch. Both searches work for any profile model.

use crate::solver::scalar::{brent_max, brent_root};
use crate::{Bridge, BridgeError};

/// Geometric step of the filling-angle scan that brackets the fold.
const SCAN_RATIO: f64 = 1.35;
/// Tolerance on δ1 (rad) of the fold; D* is flat there, so this is far below what
/// the gap needs and resolves δ1 to ~1e-6 rad given the solver's noise.
const FOLD_XTOL: f64 = 1e-9;
/// Tolerance on δ1 (rad) for a gap solve.
const GAP_XTOL: f64 = 1e-13;

/// The rupture state: the bridge at the maximum of D*(δ1) of `profile`.
///
/// `u_star` only sets the starting point of the scan (the fold's δ1 shrinks roughly like
/// 1/√u* at high suction).
pub fn fold<P>(profile: &P, u_star: f64) -> Result<Bridge, BridgeError>
where
    P: Fn(f64) -> Result<Bridge, BridgeError>,
{
    let gap = |d: f64| profile(d).map(|b| b.gap_star);
    let mut a = (0.12 / (1.0 + u_star).sqrt()).clamp(1e-5, 0.3);
    let mut fa = gap(a)?;
    let mut b = a * SCAN_RATIO;
    let mut fb = gap(b)?;
    // Walk down until the gap falls towards δ1 → 0 on the left of (a, b).
    while fb < fa {
        if a < 1e-7 {
            return Err(BridgeError::Solver(
                "rupture search: the gap keeps growing as the filling angle vanishes".into(),
            ));
        }
        b = a;
        fb = fa;
        a /= SCAN_RATIO;
        fa = gap(a)?;
    }
    // Walk up until the gap falls again.
    let mut c = b * SCAN_RATIO;
    let mut fc = gap(c)?;
    while fc >= fb {
        a = b;
        b = c;
        fb = fc;
        c *= SCAN_RATIO;
        fc = match gap(c) {
            Ok(v) => v,
            Err(BridgeError::NoProfile { .. }) => {
                return Err(BridgeError::Solver(
                    "rupture search: no maximum of the gap before the filling angle limit".into(),
                ));
            }
            Err(e) => return Err(e),
        };
    }
    let (d_max, _) = brent_max(gap, a, b, c, fb, FOLD_XTOL, 100)?;
    profile(d_max)
}

/// A filling angle (rad) and its gap D*: one end of a bracket.
pub type GapPoint = (f64, f64);

/// Stable bridge at gap `gap_star` ∈ [0, D*_rupt] given the rupture state `rupt`.
///
/// Returns `None` beyond the rupture gap.
pub fn stable_at_gap<P>(
    profile: &P,
    rupt: &Bridge,
    gap_star: f64,
) -> Result<Option<Bridge>, BridgeError>
where
    P: Fn(f64) -> Result<Bridge, BridgeError>,
{
    if gap_star > rupt.gap_star {
        return Ok(None);
    }
    if gap_star == rupt.gap_star {
        return Ok(Some(*rupt));
    }
    let (lo, hi) = bracket_below(profile, rupt, gap_star)?;
    solve_in_bracket(profile, lo, hi, gap_star).map(Some)
}

/// Walks up the stable branch from `start` (gap ≥ `gap_star`) to a filling angle whose
/// gap is below `gap_star`; returns `((δ_lo, D_lo), (δ_hi, D_hi))` bracketing it.
pub fn bracket_below<P>(
    profile: &P,
    start: &Bridge,
    gap_star: f64,
) -> Result<(GapPoint, GapPoint), BridgeError>
where
    P: Fn(f64) -> Result<Bridge, BridgeError>,
{
    let mut lo = (start.delta1, start.gap_star);
    let mut step = (0.5 * start.delta1).max(0.02);
    let mut shrinks = 0;
    loop {
        let d = lo.0 + step;
        match profile(d) {
            Ok(b) if b.gap_star < gap_star => return Ok((lo, (d, b.gap_star))),
            Ok(b) => {
                lo = (d, b.gap_star);
                step *= 1.5;
            }
            Err(BridgeError::NoProfile { .. }) => {
                shrinks += 1;
                if shrinks > 60 {
                    return Err(BridgeError::Solver(format!(
                        "no stable bridge reaches gap {gap_star} before the filling-angle limit"
                    )));
                }
                step *= 0.5;
            }
            Err(e) => return Err(e),
        }
    }
}

/// Bridge with gap `gap_star` between two bracketing filling angles `(δ, D*)`.
pub fn solve_in_bracket<P>(
    profile: &P,
    lo: GapPoint,
    hi: GapPoint,
    gap_star: f64,
) -> Result<Bridge, BridgeError>
where
    P: Fn(f64) -> Result<Bridge, BridgeError>,
{
    let d = brent_root(
        |d| profile(d).map(|b| b.gap_star - gap_star),
        lo.0,
        hi.0,
        lo.1 - gap_star,
        hi.1 - gap_star,
        GAP_XTOL,
        200,
    )?;
    profile(d)
}
