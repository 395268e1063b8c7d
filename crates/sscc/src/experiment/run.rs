//! `sscc run`: an experiment written into an output folder as each state finishes
//! (`states.csv`, `summary.json`, plots, ParaView snapshots), so an interrupted run
//! keeps every finished state.

use super::states::StatesWriter;
use super::{Branch, Experiment, Observer, SaturatedReference, StateMeasurement, checkpoint};
use crate::config::{Config, Formation};
use crate::output::folder::write_json;
use crate::output::grading::{Grading, GradingRecord};
use crate::output::stages::StageTimes;
use crate::output::vtk::{
    BridgeSegment, PvdSeries, StateStamp, write_bridges, write_cell, write_particles,
};
use anyhow::{Context, Result};
use dem::Simulation;
use dem::capillary::BridgeRecord;
use dem::psd::Psd;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a run records about itself (written into `summary.json`, and as comments at the
/// top of `config.toml`).
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo {
    /// sscc version.
    pub version: &'static str,
    /// Random seed of the sample.
    pub seed: u64,
    /// Worker threads (of each rank).
    pub threads: usize,
    /// MPI ranks sharing the sample (1: one process); every count gives the same
    /// numbers.
    pub ranks: usize,
    /// Where the configuration came from.
    pub source: String,
}

/// The hyperbolic SSCC fitted to the drying states.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct HyperbolicFit {
    /// a (-): 1/a is the initial slope.
    pub a: f64,
    /// b (1/kPa): 1/b is the asymptotic suction stress.
    pub b_per_kpa: f64,
    /// Standard errors of (a, b) (NaN when the data cannot constrain them).
    pub std_errors: [f64; 2],
    /// Coefficient of determination.
    pub r2: f64,
}

#[derive(Serialize)]
struct Summary<'a> {
    run: &'a RunInfo,
    name: Option<&'a str>,
    particles: usize,
    states_done: usize,
    states_planned: usize,
    all_converged: bool,
    wall_seconds: f64,
    /// Where bridges formed at the first state (docs/physics.md §2.11).
    formation: Formation,
    /// d10, d30, d50, d60, Cu and Cc by mass, of the sample and of the target PSD.
    grading: &'a GradingRecord,
    /// The saturated reference of Eq. 1 (docs/physics.md §4.5).
    water_reference: Option<&'a SaturatedReference>,
    fit_hyperbolic: Option<&'a HyperbolicFit>,
    /// What rank 0 exchanged with the other ranks so far (null in one process).
    exchange: Option<Exchange>,
    /// The stepping time by stage so far (rank 0's on ranks), packing included.
    stages: StageTimes,
    states: &'a [StateMeasurement],
}

/// The exchanges of rank 0 with the other ranks sharing the sample, in all so far: the
/// communication cost of a run over ranks, with the memory each rank needed.
#[derive(Serialize)]
struct Exchange {
    /// Bytes rank 0 sent.
    bytes_sent: u64,
    /// Exchanges (collective calls and send-receive rounds) it took part in.
    messages: u64,
    /// Seconds spent in them (waiting for slower ranks included).
    seconds: f64,
    /// Every rank's peak resident memory so far (bytes, in rank order; null where the
    /// system does not say).
    peak_memory_bytes: Option<Vec<u64>>,
}

impl Exchange {
    /// This process's exchanges so far, when it shares its sample with other ranks.
    fn now() -> Option<Exchange> {
        (dem::dist::sample_ranks() > 1).then(|| {
            let t = dem::dist::traffic();
            Exchange {
                bytes_sent: t.bytes_sent,
                messages: t.exchanges,
                seconds: t.seconds,
                peak_memory_bytes: crate::memory::peak_by_rank(crate::memory::resident_bytes()),
            }
        })
    }
}

/// Outcome of a finished run.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct RunOutcome {
    /// The states, in path order.
    pub states: Vec<StateMeasurement>,
    /// How many of them were taken over from a checkpoint ([`resume`]; 0 for a run
    /// from the start).
    pub resumed: usize,
    /// The hyperbolic fit, when the drying states allow one.
    pub fit: Option<HyperbolicFit>,
    /// Output folder.
    pub out: PathBuf,
    /// Wall time (s).
    pub wall_seconds: f64,
    /// The stepping time by stage (this process's, packing included).
    pub stages: StageTimes,
}

/// Set the worker thread count (0: all cores; at most the cores,
/// [`crate::limits::capped_threads`]) and return the count in use.
pub fn init_threads(threads: usize) -> usize {
    // Building the global pool twice (tests, repeated runs) is harmless: keep the first.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(crate::limits::capped_threads(threads))
        .build_global();
    rayon::current_num_threads()
}

/// The records every run writes into its output folder.
const RECORDS: &[&str] = &["config.toml", "packing.txt", "states.csv", "summary.json"];
/// The figures of a run with `[output] plots`.
const PLOTS: &[&str] = &[
    "swcc.png",
    "swcc.svg",
    "sscc.png",
    "sscc.svg",
    "micro.png",
    "micro.svg",
    "psd.png",
    "psd.svg",
];
/// The ParaView series of a run with `[output] vtk` (their snapshots go into `vtk/`).
const SERIES: &[&str] = &["particles.pvd", "bridges.pvd", "cell.pvd"];
/// Files `sscc chi` derives from `states.csv` (they go stale with it), and the
/// temporary file of a checkpoint being written (`chi.csv` first: the rest follow it).
const DERIVED: &[&str] = &["chi.csv", "chi.png", "chi.svg", "checkpoint.cbor.tmp"];

/// The files (and the `vtk/` folder) a run with settings `cfg` writes into its output
/// folder, as its report and summary list them.
pub fn written_files(cfg: &Config) -> Vec<&'static str> {
    let mut files = RECORDS.to_vec();
    if cfg.output.checkpoint {
        files.push(checkpoint::FILE);
    }
    if cfg.output.plots {
        files.extend(PLOTS);
    }
    if cfg.output.vtk {
        files.extend(SERIES);
        files.push("vtk/");
    }
    files
}

/// The first line of the resolved configuration a run writes (`config.toml`): what
/// marks a folder as an earlier run's.
const RESOLVED_HEADER: &str = "# Resolved configuration of a run";

/// The header of the `chi.csv` that `sscc chi` writes.
const CHI_HEADER: &str = "suction_kpa,saturation,suction_stress_kpa,chi_dem,";

/// Whether `out` holds an earlier run (its `config.toml` is a run's resolved
/// configuration).
fn is_run_folder(out: &Path) -> bool {
    std::fs::read_to_string(out.join("config.toml")).is_ok_and(|t| t.starts_with(RESOLVED_HEADER))
}

/// Check, before any work, that a run can write into `out` (`flag` names the option):
/// a folder that can be written, which holds no file of the names a run writes unless
/// an earlier run wrote them (a user's own `states.csv` or `config.toml` there is not
/// overwritten).
pub fn check_out_folder(flag: &str, out: &Path) -> Result<()> {
    crate::output::folder::check_writable_folder(flag, out)
        .map_err(|e| crate::input_error!("{e}"))?;
    if out.is_dir() && !is_run_folder(out) {
        let mine = RECORDS
            .iter()
            .chain([&checkpoint::FILE])
            .chain(PLOTS)
            .chain(SERIES);
        if let Some(name) = mine.into_iter().find(|n| out.join(n).exists()) {
            return Err(crate::input_error!(
                "{flag} {}: holds {name}, which no sscc run wrote there (its config.toml is not a run's resolved configuration): choose another folder, or move the file",
                out.display()
            ));
        }
    }
    Ok(())
}

/// Remove what an earlier run left in `out` (every file a run may write, the
/// `vtk/particles_*.vtp`, `vtk/bridges_*.vtp`, `vtk/cell_*.vtp` snapshots, and what
/// `sscc chi` derived from it), nothing else: only in a folder of an earlier run, and a
/// `chi.csv` only if `sscc chi` wrote it (else it stays, with a warning to `warn`).
fn clear_previous(out: &Path, warn: &mut dyn FnMut(&str)) -> Result<()> {
    if !is_run_folder(out) {
        return Ok(());
    }
    let chi = out.join("chi.csv");
    let derived: &[&str] = match std::fs::read_to_string(&chi) {
        Ok(text) if !text.starts_with(CHI_HEADER) => {
            warn(&format!(
                "{}: kept (not written by `sscc chi`); it does not belong to the new run",
                chi.display()
            ));
            &DERIVED[3..]
        }
        _ => DERIVED,
    };
    let records = RECORDS.iter().chain([&checkpoint::FILE]);
    for name in records.chain(PLOTS).chain(SERIES).chain(derived) {
        let path = out.join(name);
        if path.is_file() {
            std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
        }
    }
    let vtk = out.join("vtk");
    if let Ok(entries) = std::fs::read_dir(&vtk) {
        for entry in entries.flatten() {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if ["particles_", "bridges_", "cell_"]
                .iter()
                .any(|p| name.starts_with(p))
                && name.ends_with(".vtp")
            {
                std::fs::remove_file(entry.path())
                    .with_context(|| format!("removing {}", entry.path().display()))?;
            }
        }
        // Remove the folder only if the run's snapshots were all it held.
        let _ = std::fs::remove_dir(&vtk);
    }
    Ok(())
}

/// The resolved configuration as TOML, the packing file as an absolute path so it
/// names the same file from anywhere: the body of `config.toml`, and what a checkpoint
/// compares to refuse a resume with another configuration.
pub fn canonical_toml(cfg: &Config) -> Result<String> {
    let mut cfg = cfg.clone();
    if let Some(file) = &cfg.sample.packing
        && let Ok(abs) = std::fs::canonicalize(file)
    {
        cfg.sample.packing = Some(abs.display().to_string());
    }
    Ok(toml::to_string_pretty(&cfg)?)
}

/// The resolved configuration a checkpoint records and compares: [`canonical_toml`]
/// without `output.threads`, on which no result depends (a run may resume with any
/// thread count).
pub fn comparable_toml(cfg: &Config) -> Result<String> {
    let mut cfg = cfg.clone();
    cfg.output.threads = 0;
    canonical_toml(&cfg)
}

/// The resolved configuration as a file `sscc run` reads again: the run record as
/// leading comments (a `[run]` table would be an unknown key), then
/// [`canonical_toml`], so the folder reproduces the run from anywhere.
fn resolved_toml(cfg: &Config, info: &RunInfo) -> Result<String> {
    Ok(format!(
        "{RESOLVED_HEADER}: `sscc run THIS_FILE` repeats it.\n# sscc {}, seed {}, {} thread(s) × {} rank(s), from {}\n{}",
        info.version,
        info.seed,
        info.threads,
        info.ranks,
        info.source,
        canonical_toml(cfg)?
    ))
}

/// The record of a run of `cfg` from `source`, with the worker threads set up.
/// What [`execute`] and [`resume`] start with: the clock, the configuration's warnings
/// shown to `obs`, and the run's record.
fn open(cfg: &Config, source: &str, obs: &mut dyn Observer) -> (Instant, RunInfo) {
    let start = Instant::now();
    for w in cfg.warnings() {
        obs.warning(&w);
    }
    (start, run_info(cfg, source))
}

fn run_info(cfg: &Config, source: &str) -> RunInfo {
    RunInfo {
        version: env!("CARGO_PKG_VERSION"),
        seed: cfg.sample.seed,
        threads: init_threads(cfg.output.threads),
        ranks: dem::dist::sample_ranks(),
        source: source.to_string(),
    }
}

/// Run the experiment `cfg` into `out`; `source` names the configuration in the
/// records, `obs` sees the progress (and may stop the run: the finished states are kept,
/// and [`resume`] continues from them).
/// The sample is prepared before anything is written, so an input error found then
/// (a bad packing file) leaves no file behind.
pub fn execute(
    cfg: &Config,
    out: &Path,
    source: &str,
    obs: &mut dyn Observer,
) -> Result<RunOutcome> {
    check_out_folder("--out", out)?;
    let (start, info) = open(cfg, source, obs);
    let resolved = resolved_toml(cfg, &info)?;
    let exp = Experiment::prepare(cfg, obs)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    clear_previous(out, &mut |w| obs.warning(w))?;
    std::fs::write(out.join("config.toml"), resolved).context("writing config.toml")?;
    std::fs::write(
        out.join("packing.txt"),
        exp.simulation().packing().to_yade_text(),
    )
    .context("writing packing.txt")?;
    if cfg.output.checkpoint {
        checkpoint::write(out, &comparable_toml(cfg)?, &exp, &[])?;
    }
    drive(cfg, out, &info, exp, Vec::new(), start, obs)
}

/// Continue the interrupted run of `cfg` in `out` from its checkpoint: the states
/// before it are kept (`states.csv` is rewritten with them), the rest are computed as
/// the uninterrupted run would have computed them, and `summary.json`, the plots and
/// the ParaView series are rewritten at the end as by [`execute`]. A run whose path is
/// complete computes nothing and only rewrites them. Input errors (exit 2): no
/// checkpoint in `out`, another checkpoint format or sscc version, another
/// configuration than the run's.
pub fn resume(
    cfg: &Config,
    out: &Path,
    source: &str,
    obs: &mut dyn Observer,
) -> Result<RunOutcome> {
    let (start, info) = open(cfg, source, obs);
    let resumed = checkpoint::read(out, cfg, &comparable_toml(cfg)?, obs)?;
    drive(
        cfg,
        out,
        &info,
        resumed.experiment,
        resumed.states,
        start,
        obs,
    )
}

/// Run the states of `exp` after the finished `done` ones, writing each into `out`
/// (row, summary, snapshots, checkpoint) as it finishes.
fn drive(
    cfg: &Config,
    out: &Path,
    info: &RunInfo,
    mut exp: Experiment,
    done: Vec<StateMeasurement>,
    start: Instant,
    obs: &mut dyn Observer,
) -> Result<RunOutcome> {
    let canonical = comparable_toml(cfg)?;
    let vtk_dir = out.join("vtk");
    if cfg.output.vtk {
        std::fs::create_dir_all(&vtk_dir)?;
    }
    let mut particles_pvd = PvdSeries::new(out.join("particles.pvd"));
    let mut bridges_pvd = PvdSeries::new(out.join("bridges.pvd"));
    let mut cell_pvd = PvdSeries::new(out.join("cell.pvd"));
    let mut add_snapshots = |k: usize| -> Result<()> {
        particles_pvd.push(k as f64, &format!("vtk/particles_{k:04}.vtp"))?;
        bridges_pvd.push(k as f64, &format!("vtk/bridges_{k:04}.vtp"))?;
        cell_pvd.push(k as f64, &format!("vtk/cell_{k:04}.vtp"))
    };
    if cfg.output.vtk {
        for row in &done {
            add_snapshots(row.state)?;
        }
    }
    let diameters: Vec<f64> = exp.simulation().radii().iter().map(|r| 2.0 * r).collect();
    let target = cfg.sample.psd.as_ref().map(Psd::from);
    let grading = GradingRecord {
        achieved: Grading::of_spheres(&diameters),
        target: target.as_ref().map(Grading::of_target),
    };
    if cfg.output.plots {
        let title = match &cfg.name {
            Some(name) => format!("{name}: grading by mass"),
            None => "Grading by mass".to_string(),
        };
        crate::output::grading::plot(&out.join("psd"), &title, &diameters, target.as_ref())?;
    }
    let resumed = done.len();
    let mut writer = StatesWriter::new(out, cfg.output.plots).named(cfg.name.as_deref());
    writer.resume_from(done)?;
    let summary = SummaryWriter {
        path: out.join("summary.json"),
        run: info,
        cfg,
        particles: exp.simulation().len(),
        grading: &grading,
        planned: exp.path().len(),
        start,
    };
    summary.write(writer.rows(), &exp, None)?;
    let result = (|| -> Result<()> {
        while let Some(state) = exp.next_state(obs)? {
            let row = state.measurement;
            if cfg.output.vtk {
                let k = row.state;
                let stamp = StateStamp {
                    state: k,
                    suction_kpa: row.suction_kpa,
                };
                snapshot(exp.simulation(), &state.bridges, &vtk_dir, &stamp)?;
                add_snapshots(k)?;
            }
            writer.push(row)?;
            summary.write(writer.rows(), &exp, None)?;
            if cfg.output.checkpoint {
                checkpoint::write(out, &canonical, &exp, writer.rows())?;
            }
        }
        Ok(())
    })();
    let fit = fit_hyperbolic(writer.rows(), Weighting::Unweighted);
    summary.write(writer.rows(), &exp, fit.as_ref())?;
    result?;
    Ok(RunOutcome {
        states: writer.rows().to_vec(),
        resumed,
        fit,
        out: out.to_path_buf(),
        wall_seconds: start.elapsed().as_secs_f64(),
        stages: StageTimes::of(exp.simulation().timers()),
    })
}

/// Rewrites `summary.json` with the states so far (after every state, and at the end
/// with the fit).
struct SummaryWriter<'a> {
    path: PathBuf,
    run: &'a RunInfo,
    cfg: &'a Config,
    particles: usize,
    grading: &'a GradingRecord,
    planned: usize,
    start: Instant,
}

impl SummaryWriter<'_> {
    fn write(
        &self,
        states: &[StateMeasurement],
        exp: &Experiment,
        fit: Option<&HyperbolicFit>,
    ) -> Result<()> {
        let summary = Summary {
            run: self.run,
            name: self.cfg.name.as_deref(),
            particles: self.particles,
            states_done: states.len(),
            states_planned: self.planned,
            all_converged: states.iter().all(|s| s.converged),
            wall_seconds: self.start.elapsed().as_secs_f64(),
            formation: self.cfg.bridge.formation,
            grading: self.grading,
            water_reference: exp.reference(),
            fit_hyperbolic: fit,
            exchange: Exchange::now(),
            stages: StageTimes::of(exp.simulation().timers()),
            states,
        };
        write_json(&self.path, &summary)
    }
}

/// The weights of a hyperbolic fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weighting {
    /// Every state weighs 1 (absolute residuals, kPa).
    Unweighted,
    /// w = 1/σ_s²: relative residuals, so the small wet-end stresses count too.
    Relative,
}

/// Fit σ_s = Su/(a + b·Su) to the drying states with Su > 0 (and σ_s > 0 with
/// relative weights); `None` with fewer than 3 such states or when the fit fails.
pub fn fit_hyperbolic(rows: &[StateMeasurement], weighting: Weighting) -> Option<HyperbolicFit> {
    let (x, y): (Vec<f64>, Vec<f64>) = rows
        .iter()
        .filter(|r| {
            r.direction == Branch::Drying
                && r.suction_kpa > 0.0
                && r.suction_stress_kpa.is_finite()
                && (weighting == Weighting::Unweighted || r.suction_stress_kpa > 0.0)
        })
        .map(|r| (r.suction_kpa, r.suction_stress_kpa))
        .unzip();
    if x.len() < 3 {
        return None;
    }
    let w: Vec<f64> = y.iter().map(|v| 1.0 / (v * v)).collect();
    let weights = (weighting == Weighting::Relative).then_some(w.as_slice());
    let fit = models::fit(&models::Hyperbolic::new(1.0, 0.1), &x, &y, weights).ok()?;
    let se = |j: usize| fit.std_errors[j].unwrap_or(f64::NAN);
    Some(HyperbolicFit {
        a: fit.model.a,
        b_per_kpa: fit.model.b_per_kpa,
        std_errors: [se(0), se(1)],
        r2: fit.r2,
    })
}

/// Write the particle, bridge and cell snapshots of a state.
fn snapshot(
    sim: &Simulation,
    bridges: &[BridgeRecord],
    dir: &Path,
    stamp: &StateStamp,
) -> Result<()> {
    let k = stamp.state;
    let pos = sim.positions();
    let segments: Vec<BridgeSegment> = bridges
        .iter()
        .map(|b| {
            let a = pos[b.i as usize];
            BridgeSegment {
                a,
                b: a + b.normal * b.branch_length,
                force: b.force,
                volume: b.volume,
                fusion: b.fusion,
            }
        })
        .collect();
    let mut coordination = vec![0u32; sim.len()];
    for c in sim.contacts() {
        coordination[c.i as usize] += 1;
        coordination[c.j as usize] += 1;
    }
    write_cell(
        &dir.join(format!("cell_{k:04}.vtp")),
        stamp,
        sim.cell().size,
    )?;
    write_particles(
        &dir.join(format!("particles_{k:04}.vtp")),
        stamp,
        &pos,
        &sim.radii(),
        &coordination,
    )?;
    write_bridges(&dir.join(format!("bridges_{k:04}.vtp")), stamp, &segments)
}
