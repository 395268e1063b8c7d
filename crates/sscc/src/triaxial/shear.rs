//! One drained triaxial shear at constant suction (docs/physics.md §13): axial strain
//! on z at the rate of the configured inertial number, both lateral net stresses held
//! by the servo, one row of `curve.csv` per strain increment.

use std::ops::ControlFlow;

use anyhow::Result;
use dem::{Control, Simulation};
use serde::Serialize;

use crate::experiment::{Branch, Ending, PathState, SaturatedReference, measure};

/// How to shear one sample.
#[derive(Debug, Clone)]
pub struct ShearSpec {
    /// Lateral net stress σ3 − u_a held on x and y (Pa).
    pub lateral: f64,
    /// Suction held during the shear (Pa; 0 for a dry test).
    pub suction: f64,
    /// Axial engineering strain at the end.
    pub axial_strain: f64,
    /// Inertial number that sets the strain rate (§13.3).
    pub inertial_number: f64,
    /// Axial strain between two recorded rows.
    pub record_every: f64,
    /// The saturated reference of Eq. 1, for S_r (§4.5; `SaturatedReference::dry()` for a
    /// dry test).
    pub reference: SaturatedReference,
}

/// One row of `curve.csv` (units in the names; strains and stresses compression
/// positive, §13.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct CurvePoint {
    /// Axial strain ε_a = (L_z0 − L_z)/L_z0.
    pub axial_strain: f64,
    /// Volumetric strain ε_v = (V0 − V)/V0 (negative: dilation).
    pub volumetric_strain: f64,
    /// Deviator q = σ_zz − (σ_xx + σ_yy)/2 of the net stress (kPa).
    pub q_kpa: f64,
    /// Mean net stress p = tr σ_net / 3 (kPa).
    pub p_net_kpa: f64,
    /// Mean capillary stress σ_s = tr σ^cap / 3 (kPa).
    pub sigma_s_kpa: f64,
    /// Deviator of the capillary stress σ^cap_zz − (σ^cap_xx + σ^cap_yy)/2 (kPa).
    pub q_cap_kpa: f64,
    /// Mean effective (contact) stress p' = p + σ_s (kPa).
    pub p_eff_kpa: f64,
    /// Lateral net stresses σ_xx, σ_yy (kPa).
    pub sigma_xx_kpa: f64,
    /// σ_yy (kPa).
    pub sigma_yy_kpa: f64,
    /// Bridges per particle Ke.
    pub bridges_per_particle: f64,
    /// Mean fusion number Me.
    pub mean_fusion_number: f64,
    /// Contacts per sphere.
    pub coordination_number: f64,
    /// Degree of saturation S_r (Eq. 1 with the path's saturated reference, §4).
    pub saturation: f64,
    /// Pendular part ΣV_m/V_V of S_r (the bridges' own water, before redistribution;
    /// overlapping bridges counted twice, §4.4).
    pub pendular_saturation: f64,
    /// Porosity.
    pub porosity: f64,
    /// Inertial number I = |ε̇_z|·d·√(ρ/p') at this row.
    pub inertial_number: f64,
    /// Unbalanced-force ratio.
    pub unbalanced_force: f64,
    /// Steps since the start of the shear.
    pub steps: u64,
}

/// The strain rate |ε̇_z| (1/s) of inertial number `inertial` at mean effective stress
/// `p_eff` (Pa): ε̇ = I·√(p'/ρ)/d with d the mean diameter and ρ the solid density
/// of the (density-scaled) masses the simulation integrates (§13.3).
pub fn strain_rate(sim: &Simulation, inertial: f64, p_eff: f64) -> f64 {
    inertial / inertial_time(sim, p_eff)
}

/// d·√(ρ/p'): the time over which inertia acts at a contact, per unit strain rate.
fn inertial_time(sim: &Simulation, p_eff: f64) -> f64 {
    let st = sim.state();
    let d = 2.0 * st.radius.iter().sum::<f64>() / sim.len() as f64;
    let rho = st.mass.iter().sum::<f64>() / sim.solid_volume();
    d * (rho / p_eff.max(f64::MIN_POSITIVE)).sqrt()
}

/// Steps between checks of the strain (and of the observer).
const CHECK_INTERVAL: u64 = 50;

/// Shear `sim` (prepared, at its suction) under `spec`: `record` receives every row as
/// it is measured and returns `Break` to stop the test early (then `Ok(None)`).
/// Bridges form at new contacts only and break beyond rupture (§2.11).
pub fn shear(
    sim: &mut Simulation,
    spec: &ShearSpec,
    mut record: impl FnMut(&CurvePoint) -> Result<ControlFlow<()>>,
) -> Result<Option<Vec<CurvePoint>>> {
    if let Some(suction) = sim.capillary().map(|c| c.suction) {
        sim.set_suction(suction, false)?;
    }
    let p0 = sim.stress().mean_contact();
    let rate = strain_rate(sim, spec.inertial_number, p0);
    sim.set_control(Control::Triaxial {
        axial_rate: -rate,
        lateral: spec.lateral,
    });
    let (l0, v0) = (sim.cell().size.z, sim.cell_volume());
    let strain = |sim: &Simulation| (l0 - sim.cell().size.z) / l0;
    let ps = PathState {
        suction: spec.suction,
        branch: Branch::Drying,
    };
    let mut steps = 0;
    let mut rows = Vec::new();
    let mut next = 0.0;
    loop {
        let e = strain(sim);
        if e >= next - 1e-12 || e >= spec.axial_strain {
            sim.complete();
            let bridges = sim.bridges();
            let m = measure(
                sim,
                &bridges,
                0,
                ps,
                &spec.reference,
                steps,
                Ending::StepCap,
            );
            let s = sim.stress();
            let (net, cap) = (s.net, s.capillary);
            let kpa = 1e-3;
            let row = CurvePoint {
                axial_strain: e,
                volumetric_strain: (v0 - sim.cell_volume()) / v0,
                q_kpa: (net.z_axis.z - 0.5 * (net.x_axis.x + net.y_axis.y)) * kpa,
                p_net_kpa: m.net_stress_kpa,
                sigma_s_kpa: m.suction_stress_kpa,
                q_cap_kpa: (cap.z_axis.z - 0.5 * (cap.x_axis.x + cap.y_axis.y)) * kpa,
                p_eff_kpa: m.effective_stress_kpa,
                sigma_xx_kpa: net.x_axis.x * kpa,
                sigma_yy_kpa: net.y_axis.y * kpa,
                bridges_per_particle: m.bridges_per_particle,
                mean_fusion_number: m.mean_fusion_number,
                coordination_number: m.coordination_number,
                saturation: m.saturation,
                pendular_saturation: m.pendular_saturation,
                porosity: m.porosity,
                inertial_number: rate * inertial_time(sim, s.mean_contact()),
                unbalanced_force: m.unbalanced_force,
                steps,
            };
            rows.push(row);
            if record(&row)?.is_break() {
                return Ok(None);
            }
            next += spec.record_every;
            if e >= spec.axial_strain {
                return Ok(Some(rows));
            }
        }
        // The strain reads the cell only: whole after `advance`.
        sim.advance(CHECK_INTERVAL);
        steps += CHECK_INTERVAL;
    }
}

/// Steps the shear of `spec` takes on `sim` (for progress bars): L_z shrinks by the
/// factor (1 − ε̇Δt) per step.
pub fn planned_steps(sim: &Simulation, spec: &ShearSpec) -> u64 {
    let rate = strain_rate(sim, spec.inertial_number, sim.stress().mean_contact());
    ((1.0 - spec.axial_strain).ln() / (1.0 - rate * sim.dt()).ln()).ceil() as u64
}
