//! The suction path: apply each suction, wait for equilibrium (or evaluate the frozen
//! packing), measure the state and hand it to the writers.

use crate::config::{Config, Direction, PathControl};
use crate::output::states::StateRecord;
use anyhow::Result;
use dem::capillary::water::water_volume;
use dem::capillary::{BridgeRecord, CapillarySettings};
use dem::{Control, Equilibrium, Simulation};
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Arc;
use std::time::Instant;

/// One suction of the path: its value and whether it is on the drying or wetting branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathState {
    /// Suction (Pa).
    pub suction: f64,
    /// Drying (suction rising) or wetting branch.
    pub drying: bool,
}

/// The states of a path in the order they are applied.
pub fn states(cfg: &Config) -> Vec<PathState> {
    let su = cfg.path.suctions();
    let peak = su.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut past_peak = false;
    su.into_iter()
        .map(|suction| {
            let drying = match cfg.path.direction {
                Direction::Drying => true,
                Direction::Wetting => false,
                Direction::DryingWetting => {
                    let drying = !past_peak;
                    past_peak |= suction == peak;
                    drying
                }
            };
            PathState { suction, drying }
        })
        .collect()
}

/// The `equilibrium` value of a state that reached the step cap.
pub const STEP_CAP: &str = "step-cap";

/// Σm over bridges.
fn fusion_sum(bridges: &[BridgeRecord]) -> f64 {
    bridges.iter().map(|b| f64::from(b.fusion)).sum()
}

/// Measure the current state of `sim`, whose bridges are `bridges`, as a row of
/// `states.csv`.
pub fn measure(
    sim: &Simulation,
    bridges: &[BridgeRecord],
    state: usize,
    ps: PathState,
    m_sat: f64,
    steps: u64,
    equilibrium: &'static str,
) -> StateRecord {
    let n = sim.len().max(1) as f64;
    let nb = bridges.len();
    let vm: f64 = bridges.iter().map(|b| b.volume).sum();
    let m_sum = fusion_sum(bridges);
    let void = sim.void_volume();
    let vw = water_volume(vm, void, m_sum, m_sat);
    let stress = sim.stress();
    let cap = stress.capillary;
    let sigma_s = (cap.x_axis.x + cap.y_axis.y + cap.z_axis.z) / 3.0;
    let net = (stress.net.x_axis.x + stress.net.y_axis.y + stress.net.z_axis.z) / 3.0;
    let contact =
        (stress.contact.x_axis.x + stress.contact.y_axis.y + stress.contact.z_axis.z) / 3.0;
    let kpa = 1e-3;
    StateRecord {
        state,
        direction: if ps.drying { "drying" } else { "wetting" },
        suction_kpa: ps.suction * kpa,
        saturation: if void > 0.0 { vw / void } else { 0.0 },
        suction_stress_kpa: sigma_s * kpa,
        chi: if ps.suction > 0.0 {
            sigma_s / ps.suction
        } else {
            f64::NAN
        },
        bridges_per_particle: 2.0 * nb as f64 / n,
        mean_fusion_number: if nb > 0 { m_sum / nb as f64 } else { 0.0 },
        coordination_number: sim.coordination_number(),
        porosity: sim.porosity(),
        net_stress_kpa: net * kpa,
        effective_stress_kpa: contact * kpa,
        steps: steps as usize,
        unbalanced_force: sim.unbalanced_force_ratio(),
        converged: equilibrium != STEP_CAP,
        equilibrium,
        bridges: nb,
        bridge_volume_mm3: vm * 1e9,
        water_volume_mm3: vw * 1e9,
        sigma_cap_xx_kpa: cap.x_axis.x * kpa,
        sigma_cap_yy_kpa: cap.y_axis.y * kpa,
        sigma_cap_zz_kpa: cap.z_axis.z * kpa,
        sigma_cap_xy_kpa: cap.y_axis.x * kpa,
        sigma_cap_xz_kpa: cap.z_axis.x * kpa,
        sigma_cap_yz_kpa: cap.z_axis.y * kpa,
        wall_seconds: 0.0,
    }
}

/// Σm in the saturated regime: the bridges of the prepared packing at the path's lowest
/// suction with every pair within its rupture gap bridged, on frozen geometry.
pub fn saturated_fusion_sum(
    sim: &Simulation,
    settings: &CapillarySettings,
    lowest: f64,
) -> Result<f64> {
    let mut probe = Simulation::new(sim.packing(), *sim.material(), *sim.params())?;
    probe.set_capillary(Some(CapillarySettings {
        suction: lowest,
        form_within_rupture: true,
        ..settings.clone()
    }));
    probe.update_interactions();
    Ok(fusion_sum(&probe.bridges()))
}

/// Drive `sim` along the path of `cfg`, calling `on_state` with each finished state
/// and its bridges.
pub fn run_path(
    sim: &mut Simulation,
    cfg: &Config,
    table: Arc<bridge::Table>,
    mut on_state: impl FnMut(&Simulation, &[BridgeRecord], StateRecord) -> Result<()>,
) -> Result<()> {
    let path = states(cfg);
    let gamma = cfg.material.surface_tension.0;
    let settings = CapillarySettings {
        table,
        gamma,
        suction: path[0].suction,
        rule: cfg.bridge.fusion,
        form_within_rupture: path[0].drying,
    };
    let lowest = path.iter().map(|p| p.suction).fold(f64::INFINITY, f64::min);
    // Drying from a wet start: Σm of the first (lowest-suction) state; otherwise probe it.
    let mut m_sat = match (cfg.path.m_sat, path[0].drying) {
        (Some(m), _) => Some(m),
        (None, true) => None,
        (None, false) => Some(saturated_fusion_sum(sim, &settings, lowest)?),
    };
    sim.set_capillary(Some(settings));
    let eq = Equilibrium {
        unbalanced: cfg.equilibrium.unbalanced_force,
        stress_relative: cfg.equilibrium.stress_tolerance,
        stationary_window: cfg.equilibrium.stationary_window,
        stationary_tolerance: cfg.equilibrium.stationary_tolerance,
        ..Equilibrium::default()
    };
    let control = match cfg.path.control {
        PathControl::NetStress => Some(Control::IsotropicStress(cfg.sample.net_stress.0)),
        PathControl::ConstantVolume => Some(Control::FixedCell),
        PathControl::Frozen => None,
    };
    for (k, ps) in path.iter().enumerate() {
        let start = Instant::now();
        sim.set_suction(ps.suction);
        sim.set_form_within_rupture(k == 0 && ps.drying);
        let (steps, equilibrium) = match &control {
            None => {
                sim.update_interactions();
                (0, "frozen")
            }
            Some(control) => {
                let bar = state_bar(k, path.len(), ps.suction, cfg.equilibrium.max_steps as u64);
                let rep =
                    sim.run_to_equilibrium(control, &eq, cfg.equilibrium.max_steps as u64, |p| {
                        bar.set_position(p.steps);
                        bar.set_message(format!("unbalanced {:.1e}", p.unbalanced));
                    });
                bar.finish_and_clear();
                // Measure on an exact evaluation of the final geometry (the step may
                // reuse fusion numbers between recounts).
                sim.update_interactions();
                let how = match (rep.converged, rep.stationary) {
                    (true, _) => "balanced",
                    (false, true) => "stationary",
                    (false, false) => STEP_CAP,
                };
                (rep.steps, how)
            }
        };
        let bridges = sim.bridges();
        let saturated = *m_sat.get_or_insert_with(|| fusion_sum(&bridges));
        let mut row = measure(sim, &bridges, k, *ps, saturated, steps, equilibrium);
        row.wall_seconds = start.elapsed().as_secs_f64();
        on_state(sim, &bridges, row)?;
    }
    Ok(())
}

fn state_bar(k: usize, n: usize, suction: f64, max_steps: u64) -> ProgressBar {
    let bar = ProgressBar::new(max_steps);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} steps {msg} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_prefix(format!("state {}/{n} Su = {:.4} kPa", k + 1, suction / 1e3));
    bar
}
