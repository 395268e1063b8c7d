//! Exact Young–Laplace profile of one bridge at a given filling angle δ1.
//!
//! Arc-length form (lengths in units of R2): z' = cos ψ, ρ' = sin ψ,
//! ψ' = cos ψ / ρ + u*, from the small sphere's contact line (ρ = sin δ1 / r,
//! ψ = δ1 + θ − 90°) to the large sphere's. The first integral
//! F* = ρ cos ψ + u* ρ²/2 fixes δ2 through F* = sin δ2 sin(δ2 + θ) + u* sin²δ2 / 2, hence
//! the end of the profile: ρ = sin δ2 with ψ = 90° − δ2 − θ (on the rising branch when
//! δ2 + θ < 90°). Since ψ' > 0 for |ψ| < 90°, ψ is monotone along the profile and the
//! end is located as the event ψ = 90° − δ2 − θ: the step that crosses it is redone with
//! ψ as the independent variable (Hénon's trick), so the integration stops exactly on
//! the contact line instead of at a step boundary. The first integral evaluated on the
//! integrated state measures the accuracy (its relative drift is [`Bridge::drift`]).

use std::f64::consts::{FRAC_PI_2, PI};

use crate::solver::ode::Dp54;
use crate::solver::scalar::brent_root;
use crate::{Bridge, BridgeError};

/// Relative tolerance of the profile integration (drift of the first integral stays
/// well below 1e-8 with it: ≤ 2e-10 on the reference rows).
const RTOL: f64 = 1e-9;
/// Largest accepted relative drift of the first integral; a profile above it is
/// integrated again 100× tighter, and is an error if it still drifts.
pub const MAX_DRIFT: f64 = 1e-8;
/// Step budget for one profile; reaching it is a solver failure, never silent.
const MAX_STEPS: usize = 20_000;

/// Volume of the spherical cap of a sphere of radius `radius` cut at filling angle `delta`.
pub(crate) fn cap_volume(radius: f64, delta: f64) -> f64 {
    let c = delta.cos();
    PI * radius.powi(3) * (1.0 - c) * (1.0 - c) * (2.0 + c) / 3.0
}

/// Filling angle δ2 on the large sphere (radius 1) for which the first integral at its
/// contact line equals `force`: sin δ2 sin(δ2 + θ) + u* sin²δ2 / 2 = F*.
///
/// The left side increases on [0, (π − θ)/2]; no root there means no profile.
fn delta2_from_force(theta: f64, u_star: f64, force: f64, delta1: f64) -> Result<f64, BridgeError> {
    let g = |d: f64| d.sin() * (d + theta).sin() + 0.5 * u_star * d.sin().powi(2) - force;
    let hi = 0.5 * (PI - theta);
    let (g0, g1) = (g(0.0), g(hi));
    if g1 < 0.0 || g0 > 0.0 {
        return Err(BridgeError::NoProfile { delta1 });
    }
    brent_root(
        |d| Ok::<f64, BridgeError>(g(d)),
        0.0,
        hi,
        g0,
        g1,
        1e-15,
        200,
    )
}

/// State along the profile: z, ρ, cos ψ, sin ψ, solid-of-revolution volume π∫ρ² dz,
/// nn11 = π∫ρ cos²ψ dℓ, nn33 = 2π∫ρ sin²ψ dℓ. Carrying (cos ψ, sin ψ) instead of ψ
/// (c' = −s ψ', s' = c ψ') keeps transcendental functions out of the right-hand side.
type State = [f64; 7];

#[inline(always)]
fn rhs(y: &State, u_star: f64) -> State {
    let (rho, c, s) = (y[1], y[2], y[3]);
    let k = c / rho + u_star;
    [
        c,
        s,
        -s * k,
        c * k,
        PI * rho * rho * c,
        PI * rho * c * c,
        2.0 * PI * rho * s * s,
    ]
}

/// Same system with ψ as the independent variable (dψ/dℓ = cos ψ / ρ + u* > 0).
#[inline(always)]
fn rhs_psi(y: &State, u_star: f64) -> State {
    let (rho, c, s) = (y[1], y[2], y[3]);
    let inv = 1.0 / (c / rho + u_star);
    [
        c * inv,
        s * inv,
        -s,
        c,
        PI * rho * rho * c * inv,
        PI * rho * c * c * inv,
        2.0 * PI * rho * s * s * inv,
    ]
}

/// Exact Young–Laplace bridge for radius ratio `r`, contact angle `theta` (rad),
/// suction `u_star` and filling angle `delta1` (rad) on the small sphere.
///
/// Inputs are assumed valid (see [`crate::validate`]); a filling angle for which no
/// profile reaches the large sphere gives [`BridgeError::NoProfile`]. The drift of the
/// first integral is held to [`MAX_DRIFT`].
pub fn young_laplace(r: f64, theta: f64, u_star: f64, delta1: f64) -> Result<Bridge, BridgeError> {
    let b = integrate(r, theta, u_star, delta1, RTOL)?;
    if b.drift <= MAX_DRIFT {
        return Ok(b);
    }
    let b = integrate(r, theta, u_star, delta1, 0.01 * RTOL)?;
    if b.drift <= MAX_DRIFT {
        Ok(b)
    } else {
        Err(BridgeError::Solver(format!(
            "first-integral drift {:.1e} above {MAX_DRIFT:.0e} at delta1 = {delta1}",
            b.drift
        )))
    }
}

/// One integration of the profile at relative tolerance `rtol`.
fn integrate(
    r: f64,
    theta: f64,
    u_star: f64,
    delta1: f64,
    rtol: f64,
) -> Result<Bridge, BridgeError> {
    if !(delta1 > 0.0 && delta1 < PI - theta) {
        return Err(BridgeError::NoProfile { delta1 });
    }
    let (s1, c1) = delta1.sin_cos();
    let rho0 = s1 / r;
    let psi0 = delta1 + theta - FRAC_PI_2;
    let force = rho0 * psi0.cos() + 0.5 * u_star * rho0 * rho0;
    let delta2 = delta2_from_force(theta, u_star, force, delta1)?;
    let psi_end = FRAC_PI_2 - delta2 - theta;
    if psi_end <= psi0 {
        return Err(BridgeError::NoProfile { delta1 });
    }

    let l = rho0;
    let tol = 0.1 * rtol;
    let ode = Dp54::<7> {
        rtol,
        atol: [
            tol * l,
            tol * l,
            tol,
            tol,
            tol * l * l * l,
            tol * l * l,
            tol * l * l,
        ],
    };
    let f = |y: &State| rhs(y, u_star);
    let fpsi = |y: &State| rhs_psi(y, u_star);
    let first_integral = |y: &State| y[1] * y[2] + 0.5 * u_star * y[1] * y[1];
    let (se, ce) = psi_end.sin_cos();
    // sin(ψ − ψ_end) for a unit (cos ψ, sin ψ): the event function, increasing.
    let event = |y: &State| y[3] * ce - y[2] * se;

    let (sp0, cp0) = psi0.sin_cos();
    let mut y: State = [0.0, rho0, cp0, sp0, 0.0, 0.0, 0.0];
    let mut dy = f(&y);
    let mut h = 0.05 * (psi_end - psi0) / (cp0 / rho0 + u_star);
    let mut drift: f64 = 0.0;
    let mut steps = 0;
    // Arc-length steps until one would cross ψ = ψ_end.
    loop {
        steps += 1;
        if steps > MAX_STEPS {
            return Err(BridgeError::Solver(format!(
                "profile integration did not reach the large sphere in {MAX_STEPS} steps (delta1 = {delta1})"
            )));
        }
        let st = ode.step(&f, &y, &dy, h);
        if st.err > 1.0 || !st.err.is_finite() {
            h *= Dp54::<7>::factor(st.err);
            continue;
        }
        if event(&st.y) >= 0.0 {
            break;
        }
        y = st.y;
        dy = st.dy;
        drift = drift.max((first_integral(&y) - force).abs());
        h *= Dp54::<7>::factor(st.err);
    }
    // Event: finish in ψ, landing exactly on ψ = ψ_end.
    let mut psi = y[3].atan2(y[2]);
    let mut dyp = fpsi(&y);
    let mut hp = psi_end - psi;
    while psi < psi_end {
        steps += 1;
        if steps > MAX_STEPS {
            return Err(BridgeError::Solver(format!(
                "event location on the large sphere failed (delta1 = {delta1})"
            )));
        }
        let last = hp >= psi_end - psi;
        let hstep = hp.min(psi_end - psi);
        let st = ode.step(&fpsi, &y, &dyp, hstep);
        if st.err > 1.0 || !st.err.is_finite() {
            hp = hstep * Dp54::<7>::factor(st.err);
            continue;
        }
        y = st.y;
        psi = if last { psi_end } else { psi + hstep };
        dyp = st.dy;
        hp = hstep * Dp54::<7>::factor(st.err);
        drift = drift.max((first_integral(&y) - force).abs());
    }

    let (s2, c2) = delta2.sin_cos();
    let length = y[0];
    let gap = length - (1.0 - c1) / r - (1.0 - c2);
    let volume = y[4] - cap_volume(1.0 / r, delta1) - cap_volume(1.0, delta2);
    let neck = if psi0 < 0.0 && psi_end > 0.0 {
        neck_from_force(force, u_star)
    } else {
        rho0.min(s2)
    };
    Ok(Bridge {
        gap_star: gap,
        force_star: force,
        volume_star: volume,
        delta1,
        delta2,
        neck_radius_star: neck,
        area_star: 2.0 * y[5] + y[6],
        nn11_star: y[5],
        nn33_star: y[6],
        drift: drift / force,
    })
}

/// Neck radius from the first integral at ψ = 0: ρ + u* ρ²/2 = F*.
pub(crate) fn neck_from_force(force: f64, u_star: f64) -> f64 {
    2.0 * force / (1.0 + (1.0 + 2.0 * u_star * force).sqrt())
}
