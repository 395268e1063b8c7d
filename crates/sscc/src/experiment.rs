//! The experiment library: prepare a sample, drive it along a suction path state by
//! state, and measure each state (docs/physics.md §4, §8). No command line here: the
//! `sscc` binary and the Python bindings are thin layers over it.
//!
//! ```
//! use sscc::config::Config;
//! use sscc::experiment::{Experiment, Silent};
//!
//! let cfg = Config::parse(r#"
//!     [sample]
//!     lattice = { kind = "simple-cubic", radius = "0.01 mm", cells = 2 }
//!     [path]
//!     suctions = ["2 kPa", "10 kPa", "100 kPa"]
//!     control = "frozen"
//! "#, "example")?;
//! let mut exp = Experiment::prepare(&cfg, &mut Silent)?;
//! while let Some(state) = exp.next_state(&mut Silent)? {
//!     let m = &state.measurement;
//!     println!("Su = {} kPa: σs = {:.3} kPa, Ke = {}", m.suction_kpa, m.suction_stress_kpa, m.bridges_per_particle);
//!     assert_eq!(m.bridges_per_particle, 6.0); // every contact of the lattice bridged
//! }
//! # Ok::<(), anyhow::Error>(())
//! ```

pub mod checkpoint;
pub mod jobs;
mod measure;
mod path;
pub mod run;
pub mod sample;
pub mod states;

use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use dem::capillary::{BridgeRecord, CapillarySettings};
use dem::generate::CompressReport;
use dem::{Control, Equilibrium, Progress, Simulation};

use crate::config::{Config, Formation, PathControl, ReferenceRule, WaterCfg, WaterReference};
use dem::capillary::water::Redistribution;
use dem::capillary::wet_end::WetEnd;
pub use measure::{Ending, StateMeasurement, fusion_sum, measure};
pub use path::{Branch, PathState, SuctionPath};
pub use run::{
    HyperbolicFit, RunInfo, RunOutcome, Weighting, canonical_toml, execute, fit_hyperbolic, resume,
    written_files,
};
pub use sample::Phase;
use serde::{Deserialize, Serialize};

/// What a caller sees of a run as it goes: progress of the preparation and of each
/// state (returning `ControlFlow::Break` stops the run), each finished state, and the
/// warnings of the library. Every method has a do-nothing default, but
/// [`Observer::warning`], which prints on stderr.
pub trait Observer {
    /// A warning that does not stop the run (a packing file with overlapping spheres, a
    /// bridge-table cache that cannot be written). The default prints `warning: …` on
    /// stderr; the command line routes it to its console (`--quiet`, `--json`,
    /// `log.txt`).
    fn warning(&mut self, message: &str) {
        eprintln!("warning: {message}");
    }
    /// A check of the sample preparation.
    fn preparing(&mut self, _phase: Phase, _p: &Progress) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// The sample is prepared.
    fn prepared(&mut self, _sim: &Simulation, _report: &CompressReport) {}
    /// State `k` of `n` starts (`max_steps`: its step cap).
    fn state_started(&mut self, _k: usize, _n: usize, _state: PathState, _max_steps: u64) {}
    /// A check of the equilibrium loop of the current state.
    fn state_progress(&mut self, _p: &Progress) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// The current state is finished and measured.
    fn state_finished(&mut self, _m: &StateMeasurement) {}
}

/// An observer that shows nothing and never stops a run (warnings still go to stderr,
/// as by default).
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

/// The run was stopped by its observer (e.g. Ctrl-C) after `finished` of `planned`
/// states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted after state {finished} of {planned}")]
pub struct Interrupted {
    /// States finished (and kept) before the interruption.
    pub finished: usize,
    /// States of the path.
    pub planned: usize,
}

/// The state of an experiment between two suction states, as a checkpoint keeps it
/// ([`Experiment::progress`], [`Experiment::resume`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ExperimentProgress {
    /// States finished: the index of the next state along the path.
    pub finished: usize,
    /// The saturated reference of Eq. 1, once taken (its source and normalisation
    /// follow from the configuration).
    reference: Option<ReferenceRecord>,
    /// The simulation after the last finished state (or the prepared sample).
    simulation: dem::Snapshot,
}

/// The measured part of a saturated reference.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ReferenceRecord {
    value: f64,
    state: Option<ReferenceState>,
}

/// A finished state: its measurement and its bridges.
#[derive(Debug, Clone)]
pub struct StateResult {
    /// The row of `states.csv`.
    pub measurement: StateMeasurement,
    /// The bridges of the measured geometry.
    pub bridges: Vec<BridgeRecord>,
}

/// A prepared sample on its suction path, run one state at a time.
#[derive(Debug)]
pub struct Experiment {
    cfg: Config,
    sim: Simulation,
    path: SuctionPath,
    control: Option<Control>,
    equilibrium: Equilibrium,
    /// Bridges form within rupture at state 0 (docs/physics.md §2.11).
    first_within_rupture: bool,
    water: WaterCfg,
    reference: Option<SaturatedReference>,
    next: usize,
}

impl Experiment {
    /// Prepare the sample of `cfg` (`obs` sees the compression), build its bridge table
    /// and take the saturated reference of Eq. 1 unless it comes from the first state
    /// (docs/physics.md §4.5).
    pub fn prepare(cfg: &Config, obs: &mut dyn Observer) -> Result<Experiment> {
        let path = SuctionPath::new(&cfg.path);
        if path.is_empty() {
            return Err(crate::input_error!(
                "[path] needs `suctions` (a list) or `log_range` (a file without [path] is a [triaxial] matrix of dry tests: `sscc triaxial`)"
            ));
        }
        let sim = sample::prepare(cfg, obs).map_err(|e| match e.downcast::<Interrupted>() {
            Ok(i) => Interrupted {
                planned: path.len(),
                ..i
            }
            .into(),
            Err(e) => e,
        })?;
        let table = Arc::new(sample::bridge_table(
            cfg,
            &sim.radii(),
            path.highest(),
            &mut |m| obs.warning(m),
        )?);
        let mut exp = Experiment::assemble(cfg, sim, path, table, None, 0);
        let water = exp.water;
        exp.reference = match water.reference {
            WaterReference::Value(value) => Some(SaturatedReference::given(water, value)),
            WaterReference::Rule(ReferenceRule::FirstState) => None,
            WaterReference::Rule(ReferenceRule::ZeroSuction) => {
                let bridges = frozen_probe(&exp.sim, 0.0)?;
                let formation = cfg.bridge.formation_at(exp.path.states()[0].branch);
                Some(SaturatedReference::from_state(
                    water,
                    0.0,
                    formation,
                    exp.sim.len(),
                    &bridges,
                ))
            }
        };
        Ok(exp)
    }

    /// The experiment of `cfg` on the simulation `sim` (prepared, or restored with
    /// `next` states finished), its bridge table `table` and saturated reference
    /// `reference`.
    fn assemble(
        cfg: &Config,
        mut sim: Simulation,
        path: SuctionPath,
        table: Arc<bridge::Table>,
        reference: Option<SaturatedReference>,
        next: usize,
    ) -> Experiment {
        let first = path.states()[0];
        let first_within_rupture =
            cfg.bridge.formation_at(first.branch) == Formation::WithinRupture;
        // The simulation owns the suction from here on (a restored one already has it);
        // each state sets its own with `Simulation::set_suction`.
        if sim.capillary().is_none() {
            sim.set_capillary(Some(CapillarySettings {
                table,
                gamma: cfg.material.surface_tension.0,
                suction: first.suction,
                rule: cfg.bridge.fusion,
                form_within_rupture: first_within_rupture,
            }));
        }
        let control = match cfg.path.control {
            PathControl::NetStress => Some(Control::IsotropicStress(cfg.sample.net_stress.0)),
            PathControl::ConstantVolume => Some(Control::FixedCell),
            PathControl::Frozen => None,
        };
        Experiment {
            cfg: cfg.clone(),
            sim,
            path,
            control,
            equilibrium: cfg.equilibrium.state(),
            first_within_rupture,
            water: cfg.water(),
            reference,
            next,
        }
    }

    /// What a checkpoint keeps of the experiment after its last finished state: the
    /// states finished, the saturated reference and the simulation.
    pub fn progress(&self) -> ExperimentProgress {
        ExperimentProgress {
            finished: self.next,
            reference: self.reference.as_ref().map(|r| ReferenceRecord {
                value: r.value,
                state: r.state.clone(),
            }),
            simulation: self.sim.snapshot(),
        }
    }

    /// The experiment of `cfg` continued from `progress` (taken by
    /// [`Experiment::progress`] of an experiment of the same configuration): its next
    /// state is computed exactly as the original's would have been. `obs` sees the
    /// warnings of rebuilding its bridge table.
    pub fn resume(
        cfg: &Config,
        progress: ExperimentProgress,
        obs: &mut dyn Observer,
    ) -> Result<Experiment> {
        let path = SuctionPath::new(&cfg.path);
        if progress.finished > path.len() {
            anyhow::bail!(
                "the checkpoint has {} finished states, the path only {}",
                progress.finished,
                path.len()
            );
        }
        let snapshot = progress.simulation;
        let table = Arc::new(sample::bridge_table(
            cfg,
            &snapshot.radii(),
            path.highest(),
            &mut |m| obs.warning(m),
        )?);
        let sim = Simulation::restore(snapshot, Some(table.clone()))?;
        let water = cfg.water();
        let reference = progress.reference.map(|r| SaturatedReference {
            value: r.value,
            state: r.state,
            ..SaturatedReference::given(water, r.value)
        });
        Ok(Experiment::assemble(
            cfg,
            sim,
            path,
            table,
            reference,
            progress.finished,
        ))
    }

    /// The saturated reference of Eq. 1 (`None` before the first state when it is taken
    /// from that state).
    pub fn reference(&self) -> Option<&SaturatedReference> {
        self.reference.as_ref()
    }

    /// The suction path.
    pub fn path(&self) -> &SuctionPath {
        &self.path
    }

    /// The simulation (the prepared sample, then its state after the last finished
    /// suction state).
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// States finished so far.
    pub fn finished(&self) -> usize {
        self.next
    }

    /// Apply the next suction of the path, wait for equilibrium (or evaluate the frozen
    /// packing) and measure it; `None` once the path is done. `obs` sees the progress
    /// and may stop the state ([`Interrupted`]; the finished states stay valid).
    pub fn next_state(&mut self, obs: &mut dyn Observer) -> Result<Option<StateResult>> {
        let k = self.next;
        let Some(&ps) = self.path.states().get(k) else {
            return Ok(None);
        };
        let start = Instant::now();
        self.sim
            .set_suction(ps.suction, k == 0 && self.first_within_rupture)?;
        let max_steps = self.cfg.equilibrium.max_steps as u64;
        obs.state_started(k, self.path.len(), ps, max_steps);
        let (steps, ending) = match &self.control {
            None => {
                self.sim.update_interactions();
                (0, Ending::Frozen)
            }
            Some(control) => {
                let rep = self
                    .sim
                    .run_to_equilibrium(control, &self.equilibrium, max_steps, |p| {
                        obs.state_progress(p)
                    });
                if rep.interrupted {
                    return Err(Interrupted {
                        finished: k,
                        planned: self.path.len(),
                    }
                    .into());
                }
                // Measure on an exact evaluation of the final geometry (the step may
                // reuse fusion numbers between recounts).
                self.sim.update_interactions();
                let ending = match (rep.converged, rep.stationary) {
                    (true, _) => Ending::Balanced,
                    (false, true) => Ending::Stationary,
                    (false, false) => Ending::StepCap,
                };
                (rep.steps, ending)
            }
        };
        let bridges = self.sim.bridges();
        let (water, formation, n) = (
            self.water,
            self.cfg.bridge.formation_at(ps.branch),
            self.sim.len(),
        );
        let reference = self.reference.get_or_insert_with(|| {
            SaturatedReference::from_state(water, ps.suction, formation, n, &bridges)
        });
        let mut measurement = measure(&self.sim, &bridges, k, ps, reference, steps, ending);
        measurement.wall_seconds = start.elapsed().as_secs_f64();
        if let Some((column, value)) = measurement.first_non_finite() {
            anyhow::bail!(
                "state {} of {} (Su = {} kPa): {column} is {value}; the sample cannot be trusted (coincident or deeply overlapping spheres?)",
                k + 1,
                self.path.len(),
                ps.suction / 1e3
            );
        }
        if !(measurement.porosity > 0.0 && measurement.porosity < 1.0) {
            anyhow::bail!(
                "state {} of {} (Su = {} kPa): porosity {:.4} is impossible (expected 0 < n < 1): the spheres overlap so deeply that their volumes exceed the cell; lower sample.net_stress or raise material.young",
                k + 1,
                self.path.len(),
                ps.suction / 1e3,
                measurement.porosity
            );
        }
        obs.state_finished(&measurement);
        self.next += 1;
        Ok(Some(StateResult {
            measurement,
            bridges,
        }))
    }
}

/// The bridges of the packing of `sim` at suction `suction` (Pa) with its capillary
/// settings, on frozen geometry (one exact evaluation, no motion, `sim` untouched).
pub fn frozen_probe(sim: &Simulation, suction: f64) -> Result<Vec<BridgeRecord>> {
    let mut probe = Simulation::new(sim.packing(), *sim.material(), *sim.params())?;
    probe.set_capillary(sim.capillary().cloned());
    probe.set_suction(
        suction,
        sim.capillary().is_some_and(|c| c.form_within_rupture),
    )?;
    probe.update_interactions();
    Ok(probe.bridges())
}

/// The saturated reference of Eq. 1 a run used (docs/physics.md §4.5), recorded in
/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SaturatedReference {
    /// Where it came from: `zero-suction`, `first-state`, or the given value.
    pub source: WaterReference,
    /// The normalisation of Eq. 1.
    pub redistribution: Redistribution,
    /// `MaxMe` (mean-fusion) or `M_sat` (fusion-sum).
    pub quantity: &'static str,
    /// Its value (-).
    pub value: f64,
    /// The state it was measured on; absent for a given value.
    pub state: Option<ReferenceState>,
    /// The wet-end model of the measured suction stress (docs/physics.md §4.6).
    #[serde(skip_serializing_if = "WetEnd::is_default")]
    pub wet_end: WetEnd,
}

/// The state a saturated reference was measured on.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReferenceState {
    /// Suction (kPa).
    pub suction_kpa: f64,
    /// The formation rule of its bridges.
    pub formation: Formation,
    /// Number of bridges.
    pub bridges: usize,
    /// Ke = 2·bridges/spheres (-).
    pub bridges_per_particle: f64,
    /// Σm (-).
    pub fusion_sum: f64,
    /// Me = Σm/bridges (-).
    pub mean_fusion_number: f64,
}

impl SaturatedReference {
    /// The reference of a sample without water (a dry test): no pore water is ever
    /// redistributed.
    pub fn dry() -> SaturatedReference {
        let r = Redistribution::default();
        SaturatedReference {
            source: WaterReference::Value(0.0),
            redistribution: r,
            quantity: r.reference_name(),
            value: 0.0,
            state: None,
            wet_end: WetEnd::Eq2,
        }
    }

    /// The reference given as `value` by the configuration's water settings `water`.
    fn given(water: WaterCfg, value: f64) -> SaturatedReference {
        let r = water.redistribution;
        SaturatedReference {
            source: water.reference,
            redistribution: r,
            quantity: r.reference_name(),
            value,
            state: None,
            wet_end: water.wet_end,
        }
    }

    /// The reference measured on `bridges` of a state at `suction` (Pa) of `spheres`
    /// spheres whose bridges formed by `formation`.
    fn from_state(
        water: WaterCfg,
        suction: f64,
        formation: Formation,
        spheres: usize,
        bridges: &[BridgeRecord],
    ) -> SaturatedReference {
        let (m, nb) = (fusion_sum(bridges), bridges.len());
        let r = water.redistribution;
        SaturatedReference {
            source: water.reference,
            redistribution: r,
            quantity: r.reference_name(),
            value: r.measure(m, nb),
            state: Some(ReferenceState {
                suction_kpa: suction * 1e-3,
                formation,
                bridges: nb,
                bridges_per_particle: 2.0 * nb as f64 / spheres.max(1) as f64,
                fusion_sum: m,
                mean_fusion_number: Redistribution::MeanFusion.measure(m, nb),
            }),
            wet_end: water.wet_end,
        }
    }
}
