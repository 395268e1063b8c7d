//! Cell control: stress servo (like Yade's PeriTriaxController), strain control, or a
//! fixed cell.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// How the cell deforms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Control {
    /// Servo all three axes to the same net normal stress (Pa, compression positive).
    IsotropicStress(f64),
    /// Servo each axis to its own net normal stress (Pa).
    AxialStress(DVec3),
    /// Impose the strain rate ε̇ = L̇/L per axis (1/s).
    StrainRate(DVec3),
    /// Constant cell (constant volume).
    FixedCell,
}

impl Control {
    /// Target net normal stresses per axis, for the stress-controlled variants.
    pub fn target(&self) -> Option<DVec3> {
        match *self {
            Control::IsotropicStress(p) => Some(DVec3::splat(p)),
            Control::AxialStress(s) => Some(s),
            Control::StrainRate(_) | Control::FixedCell => None,
        }
    }
}

/// Servo gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ServoParams {
    /// Fraction of the stress error corrected per step through the stiffness estimate.
    pub gain: f64,
    /// Largest strain increment |ε̇|·dt per step.
    pub max_strain_increment: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        ServoParams {
            gain: 0.1,
            max_strain_increment: 2e-4,
        }
    }
}

/// Strain rate for the next step. For stress control, per axis
/// Δε = gain·(σ − σ*)/K with K = dσ/dε the stiffness estimate (Pa), limited to
/// `max_strain_increment`; with no stiffness (no contacts) the cell moves at the limit
/// towards the target.
pub fn strain_rate(
    control: &Control,
    net: DVec3,
    stiffness: DVec3,
    dt: f64,
    params: &ServoParams,
) -> DVec3 {
    match *control {
        Control::StrainRate(r) => r,
        Control::FixedCell => DVec3::ZERO,
        Control::IsotropicStress(_) | Control::AxialStress(_) => {
            let target = control.target().unwrap_or(DVec3::ZERO);
            let lim = params.max_strain_increment;
            let de = DVec3::from_array([0, 1, 2].map(|k| {
                let err = net[k] - target[k];
                if stiffness[k] > 0.0 {
                    (params.gain * err / stiffness[k]).clamp(-lim, lim)
                } else if err == 0.0 {
                    0.0
                } else {
                    lim * err.signum()
                }
            }));
            de / dt
        }
    }
}
