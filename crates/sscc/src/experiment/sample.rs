//! Sample preparation (docs/physics.md §10): a lattice, a packing file, or a seeded
//! random packing compressed to the confining net stress (compaction friction, then the
//! material friction); and the bridge table the sample and its path need.

use anyhow::Result;
use dem::generate::{CompressReport, CompressSpec};
use dem::psd::Psd;
use dem::{Material, Packing, Progress, SimParams, Simulation};
use glam::DVec3;

use super::{Interrupted, Observer};
use crate::config::{Config, LatticeKind, PathControl};
use crate::input_error;
use crate::limits::MIN_COMPRESSED_SPHERES;
use crate::protocol::LOOSE_FRACTION;

/// The numerical parameters of every prepared sample: density scaling on (equilibrium
/// states do not depend on mass, docs/physics.md §5.7).
pub fn params() -> SimParams {
    SimParams {
        density_scaling: true,
        ..SimParams::default()
    }
}

/// The two phases of a compression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Compression with the compaction friction (sets the density).
    Compaction,
    /// Re-equilibration with the material friction.
    MaterialFriction,
}

impl Phase {
    /// Lower-case name for progress displays.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Compaction => "compaction",
            Phase::MaterialFriction => "material friction",
        }
    }
}

/// The loose cell a random sample starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LooseCell {
    /// A cube holding the spheres at this solid fraction.
    SolidFraction(f64),
    /// A cube of this edge (m).
    Edge(f64),
}

/// A seeded random sample: what `sscc run` and `sscc pack` share, so that the same
/// inputs give the same packing.
#[derive(Debug, Clone)]
pub struct RandomSample {
    /// Size distribution (diameters).
    pub psd: Psd,
    /// Number of spheres.
    pub particles: usize,
    /// Seed of sizes and positions.
    pub seed: u64,
    /// The loose cell before compression.
    pub loose: LooseCell,
    /// Material (its friction is set after compaction).
    pub material: Material,
    /// Target stress, compaction friction, criterion and step cap.
    pub compress: CompressSpec,
}

/// A compressed random sample.
#[derive(Debug)]
pub struct Prepared {
    /// The simulation at the target stress.
    pub sim: Simulation,
    /// Steps and criteria of both phases.
    pub report: CompressReport,
    /// The drawn diameters (m), for the achieved size distribution.
    pub diameters: Vec<f64>,
}

impl RandomSample {
    /// Draw the sizes, place the spheres loosely and compress them; `obs` sees each
    /// check of both phases and may stop the preparation.
    pub fn prepare(&self, obs: &mut dyn Observer) -> Result<Prepared> {
        let diameters = self
            .psd
            .sample_seeded(self.particles, self.seed)
            .map_err(|e| input_error!("sample.psd: {e}"))?;
        let radii: Vec<f64> = diameters.iter().map(|d| d / 2.0).collect();
        let cell = match self.loose {
            LooseCell::SolidFraction(f) => dem::generate::cubic_cell(&radii, f),
            LooseCell::Edge(e) => DVec3::splat(e),
        };
        let packing =
            dem::generate::random_loose(&radii, cell, self.seed).map_err(|e| match e {
                dem::generate::GenerateError::CellTooSmall { .. } => input_error!(
                    "[sample] particles = {}: {e}; {} (sample.particles, `pack --particles`)",
                    self.particles,
                    crate::config::physical::cell_need(&self.psd, LOOSE_FRACTION).describe()
                ),
                _ => input_error!("[sample]: {e}"),
            })?;
        let (sim, report) = compress(packing, self.material, &self.compress, obs)?;
        Ok(Prepared {
            sim,
            report,
            diameters,
        })
    }
}

/// Compress `packing` with [`params`], reporting progress to `obs`.
fn compress(
    packing: Packing,
    material: Material,
    spec: &CompressSpec,
    obs: &mut dyn Observer,
) -> Result<(Simulation, CompressReport)> {
    if packing.len() < MIN_COMPRESSED_SPHERES {
        return Err(input_error!(
            "[sample]: {} sphere(s) cannot be compressed: at least {MIN_COMPRESSED_SPHERES} are needed (nothing would resist the servo and the cell would shrink without end)",
            packing.len()
        ));
    }
    let phases = [Phase::Compaction, Phase::MaterialFriction];
    let (sim, report) =
        dem::generate::compress(packing, material, params(), spec, |phase, p: &Progress| {
            obs.preparing(phases[phase.min(1)], p)
        })
        .map_err(|e| input_error!("[sample]: {e}"))?;
    if report.interrupted() {
        // The path length is filled in by `Experiment::prepare`.
        return Err(Interrupted {
            finished: 0,
            planned: 0,
        }
        .into());
    }
    let porosity = sim.porosity();
    if !(porosity > 0.0 && porosity < 1.0 && sim.unbalanced_force_ratio().is_finite()) {
        anyhow::bail!(
            "the prepared sample is impossible: porosity {porosity:.4} (expected 0 < n < 1), unbalanced force {:.3e}; the spheres overlap so deeply that their volumes exceed the cell (lower the net stress or raise material.young)",
            sim.unbalanced_force_ratio()
        );
    }
    obs.prepared(&sim, &report);
    Ok((sim, report))
}

/// Refuse a preparation that stopped at its step cap before equilibrium, unless the
/// caller asked for it (`allow`): an unprepared sample would give wrong states with
/// exit 0. A failure during work, so not an input error (exit 1).
pub fn require_converged(sim: &Simulation, report: &CompressReport, allow: bool) -> Result<()> {
    if report.converged() || allow {
        return Ok(());
    }
    anyhow::bail!(
        "the preparation did not reach equilibrium in {} steps (unbalanced force {:.2e}, mean net stress {:.3} kPa): raise the step cap ([equilibrium] prepare_max_steps, pack --max-steps) or pass --allow-unconverged",
        report.steps(),
        sim.unbalanced_force_ratio(),
        report.friction.stress.mean_net() / 1e3
    )
}

/// Reject a packing file with coincident or hugely overlapping spheres (more than half
/// the smaller radius), naming the spheres; an overlap above 5 % is only a warning, given
/// to `warn`.
fn check_overlaps(packing: &Packing, file: &str, warn: &mut dyn FnMut(&str)) -> Result<()> {
    let Some((i, j, relative)) = packing.worst_overlap() else {
        return Ok(());
    };
    let what = format!(
        "sample.packing = {file:?}: spheres {} and {} (in file order, from 1) overlap by {:.1} % of the smaller radius",
        i + 1,
        j + 1,
        relative * 100.0
    );
    if relative > 0.5 {
        return Err(input_error!(
            "{what}: coincident or hugely overlapping spheres (at most 50 % accepted)"
        ));
    }
    if relative > 0.05 {
        warn(&what);
    }
    Ok(())
}

/// Read the packing file of `sample.packing` with every check of a run: its format,
/// overlaps (a moderate overlap is a warning, given to `warn`), and the memory its
/// spheres need.
pub fn read_packing(file: &str, warn: &mut dyn FnMut(&str)) -> Result<Packing> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| input_error!("sample.packing = {file:?}: {e}"))?;
    let packing = Packing::read_yade_text(&text)
        .map_err(|e| input_error!("sample.packing = {file:?}: {e}"))?;
    check_overlaps(&packing, file, warn)?;
    crate::limits::check_memory(
        &format!("sample.packing = {file:?} with {} spheres", packing.len()),
        packing.len() as f64 * crate::limits::BYTES_PER_SPHERE,
    )
    .map_err(|e| input_error!("{e}"))?;
    Ok(packing)
}

/// Build the simulation of the configured sample, compressed to its net stress unless
/// it is a lattice or a frozen packing file (used exactly as given).
pub fn prepare(cfg: &Config, obs: &mut dyn Observer) -> Result<Simulation> {
    let s = &cfg.sample;
    let material = Material::from(&cfg.material);
    if let Some(l) = &s.lattice {
        let packing = match l.kind {
            LatticeKind::SimpleCubic => dem::lattice::simple_cubic(l.cells, l.radius.0),
            LatticeKind::Fcc => dem::lattice::fcc(l.cells, l.radius.0),
        };
        return Ok(Simulation::new(packing, material, params())?);
    }
    let spec = CompressSpec {
        stress: s.net_stress.0,
        compaction_friction: s.compaction_friction.0,
        compaction_unbalanced: cfg.equilibrium.compaction_unbalanced_force,
        equilibrium: cfg.equilibrium.preparation(),
        max_steps: cfg.equilibrium.prepare_max_steps as u64,
    };
    if let Some(file) = &s.packing {
        let packing = read_packing(file, &mut |m| obs.warning(m))?;
        if cfg.path.control == PathControl::Frozen {
            // Frozen geometry means the file's geometry, exactly: no re-compression.
            return Ok(Simulation::new(packing, material, params())?);
        }
        let (sim, report) = compress(packing, material, &spec, obs)?;
        require_converged(&sim, &report, cfg.equilibrium.allow_unconverged)?;
        return Ok(sim);
    }
    let psd = s
        .psd
        .as_ref()
        .ok_or_else(|| input_error!("[sample]: no psd"))?;
    let sample = RandomSample {
        psd: Psd::from(psd),
        particles: s.particles.unwrap_or(0),
        seed: s.seed,
        loose: LooseCell::SolidFraction(LOOSE_FRACTION),
        material,
        compress: spec,
    };
    let prepared = sample.prepare(obs)?;
    require_converged(
        &prepared.sim,
        &prepared.report,
        cfg.equilibrium.allow_unconverged,
    )?;
    Ok(prepared.sim)
}

/// The bridge table covering the radius ratios of the sample's `radii` (m) and the
/// path's suctions up to `max_suction` (Pa); `warn` gets the warnings of its cache.
pub fn bridge_table(
    cfg: &Config,
    radii: &[f64],
    max_suction: f64,
    warn: &mut dyn FnMut(&str),
) -> Result<bridge::Table> {
    let spec = bridge::TableSpec::covering(
        cfg.bridge.model,
        cfg.material.theta(),
        radii,
        max_suction,
        cfg.material.surface_tension.0,
    );
    crate::tables::load_or_build(&spec, None, warn)
}
