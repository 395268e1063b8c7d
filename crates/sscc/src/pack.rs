//! A packing on its own (`sscc pack`): a random loose periodic packing compressed
//! isotropically to a target net stress by the same preparation as the sample of
//! `sscc run` ([`RandomSample`]), so the same inputs give the same packing; and its
//! summary (porosity, stress, coordination, the achieved size distribution).

use std::path::Path;

use anyhow::Result;
use dem::generate::CompressSpec;
use dem::psd::{self, Psd};
use dem::{Equilibrium, Material};
use serde_json::json;

use crate::config::PsdCfg;
use crate::experiment::Observer;
use crate::experiment::sample::{LooseCell, Prepared, RandomSample, require_converged};
use crate::input_error;

/// A size distribution file: the `[sample] psd` schema of an experiment file
/// (docs/config.md); `origin` names it in errors.
pub fn psd_from_toml(text: &str, origin: &str) -> Result<Psd> {
    let cfg: PsdCfg =
        toml::from_str(text).map_err(|e| crate::error::toml_error(text, origin, &e))?;
    let psd = Psd::from(&cfg);
    psd.validate().map_err(|e| input_error!("{origin}: {e}"))?;
    Ok(psd)
}

/// What to pack, in SI units (Pa, radians).
#[derive(Debug, Clone)]
pub struct PackSpec {
    /// Size distribution (diameters).
    pub psd: Psd,
    /// Number of spheres.
    pub particles: usize,
    /// Seed of sizes and positions.
    pub seed: u64,
    /// The initial loose cell.
    pub loose: LooseCell,
    /// Friction angle of the final sample (rad).
    pub friction: f64,
    /// Friction angle during compaction (rad).
    pub compaction_friction: f64,
    /// Unbalanced-force ratio that ends the compaction phase.
    pub compaction_unbalanced: f64,
    /// Unbalanced-force ratio of the final equilibrium.
    pub unbalanced: f64,
    /// Relative stress tolerance of equilibrium.
    pub stress_tolerance: f64,
    /// Target isotropic net stress (Pa).
    pub stress: f64,
    /// Step cap of each compression phase.
    pub max_steps: u64,
    /// Keep a packing whose compression reached the step cap first.
    pub allow_unconverged: bool,
}

impl PackSpec {
    /// The sample of `sscc run` that these values describe.
    pub fn sample(&self) -> RandomSample {
        RandomSample {
            psd: self.psd.clone(),
            particles: self.particles,
            seed: self.seed,
            loose: self.loose,
            material: Material {
                friction: self.friction,
                ..Material::default()
            },
            compress: CompressSpec {
                stress: self.stress,
                compaction_friction: self.compaction_friction,
                compaction_unbalanced: self.compaction_unbalanced,
                equilibrium: Equilibrium {
                    unbalanced: self.unbalanced,
                    stress_relative: self.stress_tolerance,
                    ..Equilibrium::default()
                },
                max_steps: self.max_steps,
            },
        }
    }

    /// Generate and compress the packing; an error if the compression reached the step
    /// cap before equilibrium, unless `allow_unconverged`.
    pub fn pack(&self, obs: &mut dyn Observer) -> Result<Prepared> {
        let prepared = self.sample().prepare(obs)?;
        require_converged(&prepared.sim, &prepared.report, self.allow_unconverged)?;
        Ok(prepared)
    }

    /// The packing's summary (`sscc pack --json`): particles, porosity, stresses (kPa),
    /// coordination, unbalanced force, steps, cell (m), rebuilds, stage and wall seconds,
    /// and the achieved size distribution against the target at 11 diameters.
    pub fn summary(&self, p: &Prepared, wall_seconds: f64, out: &Path) -> serde_json::Value {
        let (sim, report) = (&p.sim, &p.report);
        let stress = sim.stress();
        let diag = stress.net_diagonal();
        let curve = psd::compare(&self.psd, &p.diameters, 11);
        json!({
            "particles": sim.len(),
            "porosity": sim.porosity(),
            "mean_stress_kpa": stress.mean_net() / 1e3,
            "stress_kpa": [diag.x / 1e3, diag.y / 1e3, diag.z / 1e3],
            "coordination_number": sim.coordination_number(),
            "unbalanced_force": sim.unbalanced_force_ratio(),
            "steps": report.steps(),
            "compaction_steps": report.compaction.steps,
            "converged": report.converged(),
            "cell_m": sim.cell().size.to_array(),
            "seed": self.seed,
            "rebuilds": sim.rebuilds(),
            "stage_seconds": dem::Stage::ALL
                .iter()
                .map(|&s| (s.name().to_string(), json!(sim.timers().get(s).as_secs_f64())))
                .collect::<serde_json::Map<_, _>>(),
            "neighbour_search_seconds": sim.timers().search().as_secs_f64(),
            "wall_seconds": wall_seconds,
            "out": out.display().to_string(),
            "psd": curve.iter().map(|p| json!({
                "d_mm": p.d * 1e3, "target": p.target, "achieved": p.achieved
            })).collect::<Vec<_>>(),
        })
    }
}

/// One line on the packing: spheres, porosity, mean stress, coordination, unbalanced
/// force, steps, and whether it converged.
pub fn summary_line(p: &Prepared) -> String {
    let (sim, report) = (&p.sim, &p.report);
    format!(
        "{} spheres, porosity {:.4}, mean stress {:.3} kPa, coordination {:.3}, unbalanced {:.2e}, {} steps{}",
        sim.len(),
        sim.porosity(),
        sim.stress().mean_net() / 1e3,
        sim.coordination_number(),
        sim.unbalanced_force_ratio(),
        report.steps(),
        if report.converged() {
            ""
        } else {
            " (NOT converged)"
        }
    )
}

/// The warning of a packing written although its compression did not converge.
pub fn unconverged_warning(p: &Prepared) -> Option<String> {
    (!p.report.converged()).then(|| {
        format!(
            "warning: not in equilibrium after {} steps (unbalanced {:.2e}, mean stress {:.3} kPa); the packing was written anyway",
            p.report.steps(),
            p.sim.unbalanced_force_ratio(),
            p.sim.stress().mean_net() / 1e3
        )
    })
}
