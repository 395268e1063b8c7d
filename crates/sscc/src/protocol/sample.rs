//! Sample preparation: a lattice, a packing file, or a seeded random packing compressed
//! to the confining net stress (with the compaction friction, then the material
//! friction); and the bridge table the sample's radius ratios and suctions need.

use crate::config::{Config, LatticeKind, PathControl, PsdCfg};
use crate::input_error;
use anyhow::{Context, Result};
use dem::generate::CompressSpec;
use dem::psd::Psd;
use dem::{Equilibrium, Material, Packing, SimParams, Simulation};
use indicatif::{ProgressBar, ProgressStyle};

/// Solid fraction of the random loose placement before compression.
const LOOSE_FRACTION: f64 = 0.25;

/// The dem size distribution of a configured one (SI diameters).
pub fn psd(cfg: &PsdCfg) -> Psd {
    match cfg {
        PsdCfg::Uniform { d_min, d_max } => Psd::Uniform {
            d_min: d_min.0,
            d_max: d_max.0,
        },
        PsdCfg::Lognormal {
            d50,
            sigma,
            d_min,
            d_max,
        } => Psd::Lognormal {
            median: d50.0,
            sigma: *sigma,
            d_min: d_min.map(|d| d.0),
            d_max: d_max.map(|d| d.0),
        },
        PsdCfg::Beta { d_min, d_max, a, b } => Psd::Beta {
            d_min: d_min.0,
            d_max: d_max.0,
            a: *a,
            b: *b,
        },
        PsdCfg::Sieve {
            diameters,
            passing_percent,
        } => Psd::Sieve {
            points: diameters
                .iter()
                .zip(passing_percent)
                .map(|(d, p)| (d.0, p / 100.0))
                .collect(),
        },
    }
}

/// The material of the configuration.
pub fn material(cfg: &Config) -> Material {
    let m = &cfg.material;
    Material {
        density: m.density,
        young: m.young.0,
        stiffness_ratio: m.stiffness_ratio,
        friction_deg: m.friction.0.to_degrees(),
        damping: m.damping,
    }
}

/// Build the simulation of the configured sample, compressed to its net stress.
pub fn prepare(cfg: &Config) -> Result<Simulation> {
    let s = &cfg.sample;
    let params = SimParams {
        density_scaling: true,
        ..SimParams::default()
    };
    let material = material(cfg);
    if let Some(l) = &s.lattice {
        let packing = match l.kind {
            LatticeKind::SimpleCubic => dem::lattice::simple_cubic(l.cells, l.radius.0),
            LatticeKind::Fcc => dem::lattice::fcc(l.cells, l.radius.0),
        };
        return Ok(Simulation::new(packing, material, params)?);
    }
    let packing = if let Some(file) = &s.packing {
        let text = std::fs::read_to_string(file)
            .map_err(|e| input_error!("sample.packing = {file:?}: {e}"))?;
        let packing = Packing::read_yade_text(&text)
            .map_err(|e| input_error!("sample.packing = {file:?}: {e}"))?;
        if cfg.path.control == PathControl::Frozen {
            // Frozen geometry means the file's geometry, exactly: no re-compression.
            return Ok(Simulation::new(packing, material, params)?);
        }
        packing
    } else {
        let psd = psd(s.psd.as_ref().context("sample.psd")?);
        let radii: Vec<f64> = psd
            .sample_seeded(s.particles.unwrap_or(0), s.seed)
            .map_err(|e| input_error!("sample.psd: {e}"))?
            .into_iter()
            .map(|d| d / 2.0)
            .collect();
        let cell = dem::generate::cubic_cell(&radii, LOOSE_FRACTION);
        dem::generate::random_loose(&radii, cell, s.seed)
            .map_err(|e| input_error!("[sample]: {e}"))?
    };
    let spec = CompressSpec {
        stress: s.net_stress.0,
        compaction_friction_deg: s.compaction_friction.0.to_degrees(),
        equilibrium: Equilibrium {
            unbalanced: cfg.equilibrium.unbalanced_force,
            stress_relative: cfg.equilibrium.stress_tolerance,
            ..Equilibrium::default()
        },
        max_steps: cfg.equilibrium.prepare_max_steps as u64,
    };
    let bar = ProgressBar::new(spec.max_steps);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} steps {msg} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let phases = ["compaction", "material friction"];
    let (sim, report) = dem::generate::compress(packing, material, params, &spec, |phase, p| {
        bar.set_prefix(format!("preparing: {}", phases[phase.min(1)]));
        bar.set_position(p.steps);
        bar.set_message(format!(
            "σ = {:.2} kPa, n = {:.4}, unbalanced {:.1e}",
            p.mean_stress / 1e3,
            p.porosity,
            p.unbalanced
        ));
    })
    .map_err(|e| input_error!("[sample]: {e}"))?;
    bar.finish_and_clear();
    eprintln!(
        "prepared {} spheres: porosity {:.4}, mean net stress {:.3} kPa after {} steps{}",
        sim.len(),
        sim.porosity(),
        report.friction.stress.mean_net() / 1e3,
        report.steps(),
        if report.converged() {
            ""
        } else {
            " (step cap reached before equilibrium)"
        }
    );
    Ok(sim)
}

/// The bridge table covering the sample's radius ratios and the path's suctions.
pub fn bridge_table(cfg: &Config, sim: &Simulation) -> Result<bridge::Table> {
    let radii = sim.radii();
    let (rmin, rmax) = radii.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| {
        (lo.min(r), hi.max(r))
    });
    let su_max = cfg.path.suctions().into_iter().fold(0.0, f64::max);
    let u_star_max = (su_max * rmax / cfg.material.surface_tension.0).max(1.0) * 1.01;
    let spec = bridge::TableSpec::new(
        cfg.bridge.model,
        cfg.material.theta(),
        (rmax / rmin).max(1.0) * 1.0001,
        u_star_max,
    );
    crate::tables::load_or_build(&spec, None)
}
