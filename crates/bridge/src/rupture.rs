//! The fold of D*(δ1): rupture gap, and the stable bridge at a given gap.
//!
//! For fixed (r, θ, u*) the gap D*(δ1) rises from 0 at δ1 → 0 to a maximum, the
//! rupture gap, and falls again through D* = 0 (the bridge between touching spheres)
//! to negative gaps. Below the rupture gap two bridges exist; the stable one is on the
//! falling, larger-δ1 branch. Both searches work for any profile model.

use crate::solver::scalar::{brent_max, brent_root};
use crate::{Bridge, BridgeError};

/// Geometric step of the filling-angle scan that brackets the fold.
const SCAN_RATIO: f64 = 1.25;
/// Tolerance on δ1 (rad) of the fold; D* is flat there, so this is far below what
/// the gap needs and resolves δ1 to ~1e-6 rad given the solver's noise.
const FOLD_XTOL: f64 = 1e-7;
/// Tolerance on δ1 (rad) for a gap solve.
const GAP_XTOL: f64 = 1e-12;

/// The rupture state: the bridge at the maximum of D*(δ1) of `profile`.
///
/// `u_star` only sets the starting point of the scan: the fold's δ1 is near
/// 0.6/(1 + u*)^0.55 rad for equal spheres (≈ 1/√u* at high suction), a little larger
/// on the small sphere of an unequal pair.
pub fn fold<P>(profile: &P, u_star: f64) -> Result<Bridge, BridgeError>
where
    P: Fn(f64) -> Result<Bridge, BridgeError>,
{
    let gap = |d: f64| profile(d).map(|b| b.gap_star);
    let no_profile = |e: &BridgeError| matches!(e, BridgeError::NoProfile { .. });
    // Start just below the estimate; large contact angles leave only small filling
    // angles, so step down while the start has no profile.
    let mut a = (0.6 / (1.0 + u_star).powf(0.55) / SCAN_RATIO).clamp(1e-5, 1.0);
    let (mut fa, mut b, mut fb) = loop {
        let b = a * SCAN_RATIO;
        match (gap(a), gap(b)) {
            (Ok(fa), Ok(fb)) => break (fa, b, fb),
            (Err(e), _) | (_, Err(e)) if !no_profile(&e) || a < 1e-7 => return Err(e),
            _ => a /= SCAN_RATIO * SCAN_RATIO,
        }
    };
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
    // Walk up until the gap falls again; near the filling-angle limit halve the step.
    let mut step = b * (SCAN_RATIO - 1.0);
    let c = loop {
        let c = b + step;
        match gap(c) {
            Ok(fc) if fc < fb => break c,
            Ok(fc) => {
                a = b;
                b = c;
                fb = fc;
                step = b * (SCAN_RATIO - 1.0);
            }
            Err(e) if no_profile(&e) && step > 1e-9 * b => step *= 0.5,
            Err(e) if no_profile(&e) => {
                return Err(BridgeError::Solver(
                    "rupture search: no maximum of the gap before the filling angle limit".into(),
                ));
            }
            Err(e) => return Err(e),
        }
    };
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
    solve_near(profile, lo, hi, gap_star, None)
}

/// As [`solve_in_bracket`], with a predicted filling angle `guess` (e.g. extrapolated
/// from neighbouring solutions) that is tried first to tighten the bracket.
pub fn solve_near<P>(
    profile: &P,
    mut lo: GapPoint,
    mut hi: GapPoint,
    gap_star: f64,
    guess: Option<f64>,
) -> Result<Bridge, BridgeError>
where
    P: Fn(f64) -> Result<Bridge, BridgeError>,
{
    // The evaluation closest to the target gap, reused when Brent returns its angle.
    let best = std::cell::Cell::new(None::<Bridge>);
    let eval = |d: f64| -> Result<f64, BridgeError> {
        let b = profile(d)?;
        let closer = best
            .get()
            .is_none_or(|o| (b.gap_star - gap_star).abs() <= (o.gap_star - gap_star).abs());
        if closer {
            best.set(Some(b));
        }
        Ok(b.gap_star - gap_star)
    };
    if let Some(g) = guess.filter(|g| (lo.0.min(hi.0)..=lo.0.max(hi.0)).contains(g)) {
        // Secant steps from the nearer bracket end and the guess, kept inside the
        // bracket (which they keep tightening); Brent takes over if they leave it.
        let (mut x0, mut f0) = if (g - lo.0).abs() < (g - hi.0).abs() {
            (lo.0, lo.1 - gap_star)
        } else {
            (hi.0, hi.1 - gap_star)
        };
        let (mut x1, mut f1) = (g, eval(g)?);
        for _ in 0..8 {
            if f1 == 0.0 {
                return Ok(best.get().expect("evaluated"));
            }
            if (f1 > 0.0) == (lo.1 > gap_star) {
                lo = (x1, f1 + gap_star);
            } else {
                hi = (x1, f1 + gap_star);
            }
            let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
            if !(x2 > lo.0.min(hi.0) && x2 < lo.0.max(hi.0)) {
                break;
            }
            let f2 = eval(x2)?;
            // The next secant correction estimates the error left at x2.
            let converged = f2 == 0.0 || (f2 * (x2 - x1) / (f2 - f1)).abs() <= GAP_XTOL;
            (x0, f0, x1, f1) = (x1, f1, x2, f2);
            if converged {
                return match best.get() {
                    Some(b) => Ok(b),
                    None => profile(x1),
                };
            }
        }
    }
    let d = brent_root(
        eval,
        lo.0,
        hi.0,
        lo.1 - gap_star,
        hi.1 - gap_star,
        GAP_XTOL,
        200,
    )?;
    match best.get() {
        Some(b) if b.delta1 == d => Ok(b),
        _ => profile(d),
    }
}

/// Filling angle predicted at `q` from up to the last three solutions `(q_i, δ1_i)`
/// along the stable branch (Lagrange extrapolation; quadratic once three are known).
///
/// With q = √(D*_rupt − D*) the branch δ1(q) is smooth up to the fold, which makes the
/// prediction good to O(Δq³) and the gap solve a few secant steps.
pub(crate) fn extrapolate(history: &[(f64, f64)], q: f64) -> Option<f64> {
    match history {
        [.., (q0, d0), (q1, d1), (q2, d2)] => {
            let l0 = (q - q1) * (q - q2) / ((q0 - q1) * (q0 - q2));
            let l1 = (q - q0) * (q - q2) / ((q1 - q0) * (q1 - q2));
            let l2 = (q - q0) * (q - q1) / ((q2 - q0) * (q2 - q1));
            Some(l0 * d0 + l1 * d1 + l2 * d2)
        }
        [(q0, d0), (q1, d1)] => Some(d1 + (d1 - d0) / (q1 - q0) * (q - q1)),
        _ => None,
    }
}
