//! Cundall's local non-viscous damping.

use glam::DVec3;

/// Damped force: each component F_k·(1 − λ·sign(F_k·v_k)), with `v` the velocity
/// estimate at the current time (Yade's NewtonIntegrator rule).
#[inline]
pub fn cundall(f: DVec3, v: DVec3, lambda: f64) -> DVec3 {
    let fv = f * v;
    let sign = DVec3::select(fv.cmpgt(DVec3::ZERO), DVec3::ONE, DVec3::ZERO)
        - DVec3::select(fv.cmplt(DVec3::ZERO), DVec3::ONE, DVec3::ZERO);
    f * (DVec3::ONE - sign * lambda)
}
