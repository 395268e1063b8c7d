//! `sscc triaxial`: the whole test matrix. Each confinement's sample is prepared and
//! dried along its path (on all the run's threads), then the shears of the whole matrix
//! run side by side ([`jobs`]: independent, one thread each on two threads), each test
//! written into the output folder as it finishes (curves, plots, the strength summary
//! and its report), so an interrupted matrix keeps every finished test
//! (docs/physics.md §13).

use std::fs::File;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use dem::Simulation;
use serde::Serialize;

use super::report;
use super::shear::{CurvePoint, ShearSpec, planned_steps, shear};
use super::strength::{SampleSscc, StrengthSummary, TestStrength, summarise};
use crate::config::{Config, Direction, PathControl};
use crate::experiment::jobs::{self, Job, Reporter};
use crate::experiment::states::StatesWriter;
use crate::experiment::{
    Experiment, Interrupted, Observer, SaturatedReference, Weighting, fit_hyperbolic,
};
use crate::input_error;
use crate::output::folder::write_json;
use crate::units::serde_units::Pressure;

/// One test of a matrix: its confining net stress σ3 − u_a and its suction (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestId {
    /// σ3 − u_a (Pa).
    pub sigma3: f64,
    /// Suction (Pa; 0 for a dry test).
    pub suction: f64,
}

/// What a caller sees of a matrix: everything of [`Observer`] for the preparation and
/// the drying path of each confinement, plus each shear. The shears of the
/// matrix may run side by side, so their calls interleave; every call names its
/// test, and all come on the caller's thread. Defaults do nothing.
pub trait TriaxialObserver: Observer {
    /// The shear `test` starts; it should take `planned_steps`.
    fn shear_started(&mut self, _test: TestId, _planned_steps: u64) {}
    /// A row of the curve of `test` (returning `Break` stops the matrix; finished tests
    /// are kept).
    fn shear_progress(&mut self, _test: TestId, _row: &CurvePoint) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// The test `test` is finished.
    fn shear_finished(&mut self, _test: TestId, _strength: &TestStrength) {}
}

impl TriaxialObserver for crate::experiment::Silent {}

/// Outcome of a finished matrix.
#[derive(Debug, Clone)]
pub struct TriaxialOutcome {
    /// The finished tests.
    pub tests: Vec<TestStrength>,
    /// Their strength summary.
    pub summary: StrengthSummary,
    /// Output folder.
    pub out: PathBuf,
    /// Wall time (s).
    pub wall_seconds: f64,
}

/// The `--quick` variant of a matrix: at most 500 spheres, the two lowest
/// confinements and test suctions, at most 10 % axial strain, and a drying path through
/// the positive test suctions only (so no hyperbolic fit of the SSCC, which needs three
/// states).
pub fn quick(cfg: &Config) -> Config {
    let mut q = cfg.clone();
    if let Some(n) = &mut q.sample.particles {
        *n = (*n).min(500);
    }
    if let Some(t) = &mut q.triaxial {
        let two = |v: Vec<f64>| -> Vec<Pressure> { v.into_iter().take(2).map(Pressure).collect() };
        let su = two(t.test_suctions());
        let wet: Vec<Pressure> = su.iter().copied().filter(|p| p.0 > 0.0).collect();
        if !wet.is_empty() {
            q.path.suctions = Some(wet);
            q.path.log_range = None;
        }
        t.suctions = su;
        t.confining = two(t.confinements());
        t.axial_strain = t.axial_strain.min(0.1);
        t.record_every = t.record_every.min(t.axial_strain);
    }
    q
}

/// Folder-name form of a pressure: kPa without trailing zeros (`10`, `2.5`).
fn kpa_label(pa: f64) -> String {
    format!("{}", (pa / 1e3 * 1e6).round() / 1e6)
}

/// The experiment of one confinement: the sample prepared at `sigma3` and a drying
/// path through the configured suctions and every positive test suction, at constant
/// net stress (the run's protocol, docs/physics.md §4, §10). A matrix of dry tests only
/// has no path (the configured one, if any, would give states no test uses).
fn confinement_config(cfg: &Config, sigma3: f64) -> Result<Config> {
    let tx = cfg
        .triaxial
        .as_ref()
        .ok_or_else(|| input_error!("no [triaxial] section"))?;
    let mut c = cfg.clone();
    c.sample.net_stress = Pressure(sigma3);
    let wet: Vec<f64> = tx
        .test_suctions()
        .into_iter()
        .filter(|&s| s > 0.0)
        .collect();
    let mut su = if wet.is_empty() {
        Vec::new()
    } else {
        cfg.path.suctions()
    };
    su.extend(wet);
    su.retain(|&s| s > 0.0);
    su.sort_by(f64::total_cmp);
    su.dedup();
    c.path.suctions = (!su.is_empty()).then(|| su.into_iter().map(Pressure).collect());
    c.path.log_range = None;
    c.path.direction = Direction::Drying;
    c.path.control = PathControl::NetStress;
    c.validate().map_err(|e| input_error!("{e}"))?;
    c.triaxial = None;
    Ok(c)
}

#[derive(Serialize)]
struct Resolved<'a> {
    source: &'a str,
    version: &'static str,
    /// Worker threads of each rank.
    threads: usize,
    /// MPI ranks of the run (1: one process); every count gives the same numbers.
    ranks: usize,
    #[serde(flatten)]
    config: &'a Config,
}

/// Run the matrix of `cfg` into `out`; `source` names the configuration in the
/// records. Every confinement's configuration is checked before any work.
pub fn execute<O: TriaxialObserver>(
    cfg: &Config,
    out: &Path,
    source: &str,
    obs: &mut O,
) -> Result<TriaxialOutcome> {
    let start = Instant::now();
    let tx = cfg
        .triaxial
        .clone()
        .ok_or_else(|| input_error!("{source}: no [triaxial] section"))?;
    let plans = tx
        .confinements()
        .into_iter()
        .map(|s3| Ok((s3, confinement_config(cfg, s3)?)))
        .collect::<Result<Vec<_>>>()?;
    let threads = crate::experiment::run::init_threads(cfg.output.threads);
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let resolved = toml::to_string_pretty(&Resolved {
        source,
        version: env!("CARGO_PKG_VERSION"),
        threads,
        ranks: dem::dist::sample_ranks(),
        config: cfg,
    })?;
    std::fs::write(out.join("config.toml"), resolved).context("writing config.toml")?;
    let mut matrix = Matrix {
        out: out.to_path_buf(),
        tests: Vec::new(),
        ssccs: Vec::new(),
        plots: cfg.output.plots,
        planned: plans.len() * tx.test_suctions().len(),
    };
    let suctions = tx.test_suctions();
    // The shears of the whole matrix, in its order, made together after the paths.
    let mut pending = Vec::new();
    for (sigma3, ccfg) in &plans {
        let dir = out.join(format!("sigma3-{}kPa", kpa_label(*sigma3)));
        let spec = |suction: f64, reference: SaturatedReference| ShearSpec {
            lateral: *sigma3,
            suction,
            axial_strain: tx.axial_strain,
            inertial_number: tx.inertial_number,
            record_every: tx.record_every,
            reference,
        };
        // The samples to shear: dry before any water, then each test suction's state
        // of the drying path (with σs of the unsheared state). Each is sheared alone
        // (on one rank of a sample shared over ranks): made whole here.
        let test = |mut sim: Simulation, spec: ShearSpec, sscc_sigma_s_kpa: f64| {
            sim.detach();
            Pending {
                dir: dir.join(format!("su-{}kPa", kpa_label(spec.suction))),
                sim,
                spec,
                sscc_sigma_s_kpa,
            }
        };
        if ccfg.path.suctions.is_none() {
            // Dry tests only: the prepared sample, no suction path.
            let mut sim = crate::experiment::sample::prepare(ccfg, obs)?;
            sim.set_capillary(None);
            pending.push(test(sim, spec(0.0, SaturatedReference::dry()), 0.0));
            continue;
        }
        std::fs::create_dir_all(dir.join("sscc"))?;
        let mut exp = Experiment::prepare(ccfg, obs)?;
        if suctions.contains(&0.0) {
            let mut sim = exp.simulation().clone();
            sim.set_capillary(None);
            pending.push(test(sim, spec(0.0, SaturatedReference::dry()), 0.0));
        }
        let mut states = StatesWriter::new(&dir.join("sscc"), cfg.output.plots);
        while let Some(state) = exp.next_state(obs)? {
            let su = state.measurement.suction_kpa * 1e3;
            let sigma_s = state.measurement.suction_stress_kpa;
            states.push(state.measurement)?;
            if let Some(&s) = suctions
                .iter()
                .find(|&&s| s > 0.0 && (s - su).abs() <= 1e-9 * s)
            {
                let reference = exp
                    .reference()
                    .cloned()
                    .unwrap_or_else(SaturatedReference::dry);
                pending.push(test(exp.simulation().clone(), spec(s, reference), sigma_s));
            }
        }
        let rows = states.rows();
        matrix.ssccs.push(SampleSscc {
            sigma3_kpa: sigma3 / 1e3,
            fit: fit_hyperbolic(rows, Weighting::Unweighted),
            drying_states: rows.len(),
        });
        matrix.write_summary()?;
    }
    matrix.shear_all(pending, threads, obs)?;
    Ok(TriaxialOutcome {
        summary: summarise(&matrix.tests(), &matrix.ssccs),
        tests: matrix.tests(),
        out: out.to_path_buf(),
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// Cost of a wet shear step relative to a dry one, to start the longest shears first: the
/// capillary stage takes a third of a wet shear's time (1000-sphere matrix at 10 and 20
/// kPa, docs/performance.md, "Concurrent runs": 1.07 and 1.14 ms per wet step against
/// 0.68 and 0.82 ms dry).
const WET_STEP_COST: f64 = 1.5;

/// A finished test: its strength and its curve.
#[derive(serde::Serialize, serde::Deserialize)]
struct Finished {
    strength: TestStrength,
    curve: Vec<CurvePoint>,
}

/// What a shear running on a worker tells the matrix.
#[derive(serde::Serialize, serde::Deserialize)]
enum ShearEvent {
    /// It starts and should take this many steps.
    Started(u64),
    /// A row of its curve (already in `curve.csv`).
    Row(CurvePoint),
    /// It is finished.
    Finished(Box<Finished>),
}

/// A sample waiting for its shear: into `dir/curve.csv`, under `spec`; σ_s of the
/// unsheared state.
struct Pending {
    dir: PathBuf,
    sim: Simulation,
    spec: ShearSpec,
    sscc_sigma_s_kpa: f64,
}

/// A finished test of the matrix: its index in the matrix's order, and the test.
type Entry = (usize, Finished);

/// The finished tests of a matrix and where they go.
struct Matrix {
    out: PathBuf,
    /// In the matrix's order (confinements, then dry and the suctions along the path).
    tests: Vec<Entry>,
    ssccs: Vec<SampleSscc>,
    plots: bool,
    /// Tests of the whole matrix.
    planned: usize,
}

/// One shear, as a job: `sim` under `spec` into `test_dir/curve.csv`, its progress
/// through `r`; `sscc_sigma_s_kpa` is σ_s of the unsheared state. Stopped by the
/// matrix ([`ShearEvent::Row`] answered `Break`): [`Interrupted`].
fn shear_job(
    test_dir: &Path,
    mut sim: Simulation,
    spec: &ShearSpec,
    sscc_sigma_s_kpa: f64,
    r: &Reporter<ShearEvent>,
) -> Result<()> {
    let start = Instant::now();
    std::fs::create_dir_all(test_dir)?;
    let path = test_dir.join("curve.csv");
    let mut csv: csv::Writer<File> =
        csv::Writer::from_path(&path).with_context(|| format!("creating {}", path.display()))?;
    let stopped = || Interrupted {
        finished: 0,
        planned: 0,
    };
    if r.send(ShearEvent::Started(planned_steps(&sim, spec)))
        .is_break()
    {
        return Err(stopped().into());
    }
    sim.reset_timers();
    let curve = shear(&mut sim, spec, |row| {
        csv.serialize(row)?;
        csv.flush()?;
        Ok(r.send(ShearEvent::Row(*row)))
    })?;
    let Some(curve) = curve else {
        return Err(stopped().into());
    };
    let strength = TestStrength::from_curve(
        spec.lateral / 1e3,
        spec.suction / 1e3,
        sscc_sigma_s_kpa,
        &curve,
        &sim,
        start.elapsed().as_secs_f64(),
    );
    let _ = r.send(ShearEvent::Finished(Box::new(Finished { strength, curve })));
    Ok(())
}

impl Matrix {
    /// The finished tests, in the matrix's order.
    fn tests(&self) -> Vec<TestStrength> {
        self.tests.iter().map(|(_, t)| t.strength.clone()).collect()
    }

    /// Shear the `pending` samples (in the matrix's order), side by side on `threads`
    /// threads ([`jobs`]), each test written into the summary as it finishes.
    fn shear_all<O: TriaxialObserver>(
        &mut self,
        pending: Vec<Pending>,
        threads: usize,
        obs: &mut O,
    ) -> Result<()> {
        let ids: Vec<TestId> = pending
            .iter()
            .map(|p| TestId {
                sigma3: p.spec.lateral,
                suction: p.spec.suction,
            })
            .collect();
        let dirs: Vec<PathBuf> = pending.iter().map(|p| p.dir.clone()).collect();
        let jobs = pending
            .into_iter()
            .map(|p| {
                let per_step = if p.spec.suction > 0.0 {
                    WET_STEP_COST
                } else {
                    1.0
                };
                let cost = (planned_steps(&p.sim, &p.spec) * p.sim.len() as u64) as f64 * per_step;
                let dir = p.dir.clone();
                Job::new(cost, move |r: &Reporter<ShearEvent>| {
                    shear_job(&p.dir, p.sim, &p.spec, p.sscc_sigma_s_kpa, r)
                })
                .writing_into(&dir)
            })
            .collect();
        let mut failure = None;
        let results = jobs::run(threads, jobs, &mut |j, event| match event {
            ShearEvent::Started(steps) => {
                obs.shear_started(ids[j], steps);
                ControlFlow::Continue(())
            }
            ShearEvent::Row(row) => obs.shear_progress(ids[j], &row),
            ShearEvent::Finished(test) => {
                obs.shear_finished(ids[j], &test.strength);
                let confinement = dirs[j].parent().unwrap_or(&self.out).to_path_buf();
                match self.add(j, *test, &confinement) {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        failure = Some(e);
                        ControlFlow::Break(())
                    }
                }
            }
        });
        if let Some(e) = failure {
            return Err(e);
        }
        let mut interrupted = false;
        for r in results {
            match r {
                Some(Ok(())) => {}
                Some(Err(e)) if e.downcast_ref::<Interrupted>().is_none() => return Err(e),
                _ => interrupted = true,
            }
        }
        if interrupted {
            return Err(Interrupted {
                finished: self.tests.len(),
                planned: self.planned,
            }
            .into());
        }
        Ok(())
    }

    /// Add the finished `test` (`key`-th of the matrix) of the confinement in `dir`,
    /// then rewrite its curve plots and the summary.
    fn add(&mut self, key: usize, test: Finished, dir: &Path) -> Result<()> {
        let sigma3_kpa = test.strength.sigma3_kpa;
        let at = self.tests.partition_point(|(k, _)| *k < key);
        self.tests.insert(at, (key, test));
        if self.plots {
            let curves: Vec<(f64, f64, &[CurvePoint])> = self
                .tests
                .iter()
                .map(|(_, t)| (t.strength.sigma3_kpa, t.strength.suction_kpa, &t.curve[..]))
                .collect();
            report::plot_curves(dir, &curves, sigma3_kpa)?;
        }
        self.write_summary()
    }

    /// `strength.csv`, `strength.json`, `report.md` and the τ_f figures of the tests
    /// so far.
    fn write_summary(&self) -> Result<()> {
        let tests = self.tests();
        let summary = summarise(&tests, &self.ssccs);
        let path = self.out.join("strength.csv");
        let mut csv = csv::Writer::from_path(&path)
            .with_context(|| format!("creating {}", path.display()))?;
        for t in &tests {
            csv.serialize(t)?;
        }
        csv.flush()?;
        #[derive(Serialize)]
        struct Json<'a> {
            tests: &'a [TestStrength],
            #[serde(flatten)]
            summary: &'a StrengthSummary,
        }
        write_json(
            &self.out.join("strength.json"),
            &Json {
                tests: &tests,
                summary: &summary,
            },
        )?;
        report::write_report(&self.out, &tests, &summary)?;
        if self.plots {
            report::plot_strength(&self.out, &summary)?;
        }
        Ok(())
    }
}
