//! Toroidal (circle-meridian) approximation of a bridge at a given filling angle δ1.
//!
//! The meridian is a circular arc of radius a (lengths in units of R2) that meets the
//! small sphere at ρ = sin δ1 / r with tangent angle ψ0 = δ1 + θ − 90° and the large
//! sphere with ψ_e = 90° − δ2 − θ, so both contact angles are exact. Along the arc
//! ρ(ψ) = R_c − a cos ψ and z(ψ) = a sin ψ + const, with R_c = ρ0 + a cos ψ0, and its
//! gorge (ψ = 0) has radius ρ_n = R_c − a. The imposed suction fixes a through the mean
//! curvature at the gorge ("gorge method"): u* = 1/a − 1/ρ_n, a quadratic in a whose
//! smaller root keeps ρ_n > 0. The large-sphere condition ρ(ψ_e) = sin δ2, i.e.
//! sin δ2 + a sin(δ2 + θ) = R_c, then gives δ2, which handles unequal spheres with the
//! same closure as the exact solver; for r = 1 it reduces to the classic symmetric torus.
//! Force by the gorge method, F* = ρ_n + u* ρ_n²/2; volume, area, nn11 and nn33 are
//! integrated in closed form over the arc. The approximation is a few per cent low in
//! force and up to about 20 % low in rupture gap at low suction (see the tests).

use std::f64::consts::{FRAC_PI_2, PI};

use crate::profile::cap_volume;
use crate::solver::scalar::brent_root;
use crate::{Bridge, BridgeError};

/// Toroidal bridge for radius ratio `r`, contact angle `theta` (rad), suction `u_star`
/// and filling angle `delta1` (rad). `drift` is 0 (closed form).
pub fn toroidal(r: f64, theta: f64, u_star: f64, delta1: f64) -> Result<Bridge, BridgeError> {
    if !(delta1 > 0.0 && delta1 < PI - theta) {
        return Err(BridgeError::NoProfile { delta1 });
    }
    let (s1, c1) = delta1.sin_cos();
    let rho0 = s1 / r;
    let psi0 = delta1 + theta - FRAC_PI_2;
    let cp0 = psi0.cos();
    let c = 1.0 - cp0;
    // u c a² − (u ρ0 + c + 1) a + ρ0 = 0, smaller root in a cancellation-free form.
    let b = u_star * rho0 + c + 1.0;
    let disc = b * b - 4.0 * u_star * c * rho0;
    if disc < 0.0 {
        return Err(BridgeError::NoProfile { delta1 });
    }
    let a = 2.0 * rho0 / (b + disc.sqrt());
    let rc = rho0 + a * cp0;
    let rho_n = rc - a;
    if rho_n <= 0.0 {
        return Err(BridgeError::NoProfile { delta1 });
    }
    let h = |d: f64| d.sin() + a * (d + theta).sin() - rc;
    let hi = 0.5 * (PI - theta);
    let (h0, h1) = (h(0.0), h(hi));
    if h0 > 0.0 || h1 < 0.0 {
        return Err(BridgeError::NoProfile { delta1 });
    }
    let delta2 = brent_root(
        |d| Ok::<f64, BridgeError>(h(d)),
        0.0,
        hi,
        h0,
        h1,
        1e-15,
        200,
    )?;
    let psi_e = FRAC_PI_2 - delta2 - theta;
    if psi_e <= psi0 {
        return Err(BridgeError::NoProfile { delta1 });
    }
    let (s2, c2) = delta2.sin_cos();

    // Antiderivatives over ψ of cos, cos², cos³, sin², cos·sin².
    let i_cos = |p: f64| p.sin();
    let i_cos2 = |p: f64| 0.5 * p + 0.25 * (2.0 * p).sin();
    let i_cos3 = |p: f64| p.sin() - p.sin().powi(3) / 3.0;
    let i_sin2 = |p: f64| 0.5 * p - 0.25 * (2.0 * p).sin();
    let i_cos_sin2 = |p: f64| p.sin().powi(3) / 3.0;
    let over = |g: &dyn Fn(f64) -> f64| g(psi_e) - g(psi0);

    let length = a * over(&i_cos);
    let v_rev =
        PI * a * (rc * rc * over(&i_cos) - 2.0 * rc * a * over(&i_cos2) + a * a * over(&i_cos3));
    let nn11 = PI * a * (rc * over(&i_cos2) - a * over(&i_cos3));
    let nn33 = 2.0 * PI * a * (rc * over(&i_sin2) - a * over(&i_cos_sin2));

    let gap = length - (1.0 - c1) / r - (1.0 - c2);
    let volume = v_rev - cap_volume(1.0 / r, delta1) - cap_volume(1.0, delta2);
    let neck = if psi0 < 0.0 && psi_e > 0.0 {
        rho_n
    } else {
        rho0.min(s2)
    };
    Ok(Bridge {
        gap_star: gap,
        force_star: rho_n + 0.5 * u_star * rho_n * rho_n,
        volume_star: volume,
        delta1,
        delta2,
        neck_radius_star: neck,
        area_star: 2.0 * nn11 + nn33,
        nn11_star: nn11,
        nn33_star: nn33,
        drift: 0.0,
    })
}
