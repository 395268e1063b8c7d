//! `sscc run CONFIG.toml [--out DIR | --resume DIR]` and the embedded default experiment.

use crate::console::{self, OutputFlags};
use crate::progress::Bars;
use anyhow::Result;
use serde_json::json;
use sscc::config::Config;
use sscc::experiment::{Ending, RunOutcome, execute, resume};
use sscc::input_error;
use std::path::{Path, PathBuf};

/// The default experiment, embedded so `sscc` with no arguments needs no files.
pub const DEFAULT_CONFIG: &str = include_str!("../../../../examples/quick.toml");

/// Arguments of `sscc run`.
/// The output folder of `sscc run` and of the default run.
pub const DEFAULT_OUT: &str = "sscc-out";

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Experiment file (TOML; see `examples/` and docs/config.md for the schema).
    pub config: PathBuf,
    /// Output folder (created; files in it are replaced).
    #[arg(long, default_value = DEFAULT_OUT)]
    pub out: PathBuf,
    /// Continue the interrupted run in DIR from its checkpoint (`DIR/checkpoint.cbor`),
    /// with the same CONFIG and overrides: the finished states are kept, the rest are
    /// computed as the uninterrupted run would have, into DIR.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    pub resume: Option<PathBuf>,
    /// Worker threads (overrides `output.threads`; 0: all cores).
    #[arg(long, value_parser = super::whole::<usize>)]
    pub threads: Option<usize>,
    /// Random seed (overrides `sample.seed`).
    #[arg(long, value_parser = super::whole::<u64>)]
    pub seed: Option<u64>,
    /// Run even if the preparation reaches its step cap before equilibrium (sets
    /// `equilibrium.allow_unconverged`).
    #[arg(long)]
    pub allow_unconverged: bool,
    #[command(flatten)]
    pub output: OutputFlags,
}

/// Run an experiment file, or resume its interrupted run.
pub fn run(args: Args) -> Result<()> {
    let out = args.resume.as_ref().unwrap_or(&args.out);
    check_out(out)?;
    console::start(args.output, out);
    let mut cfg = Config::load(&args.config)?;
    if let Some(t) = args.threads {
        cfg.output.threads = t;
    }
    if let Some(s) = args.seed {
        cfg.sample.seed = s;
    }
    cfg.equilibrium.allow_unconverged |= args.allow_unconverged;
    cfg.validate()
        .map_err(|e| input_error!("{}: {e}", args.config.display()))?;
    let source = args.config.display().to_string();
    let mut bars = Bars::for_path(cfg.equilibrium.unbalanced_force);
    let outcome = match &args.resume {
        None => execute(&cfg, out, &source, &mut bars)?,
        Some(dir) => {
            let outcome = resume(&cfg, dir, &source, &mut bars)?;
            let (kept, n) = (outcome.resumed, outcome.states.len());
            if kept == n {
                console::warn(&format!(
                    "--resume {}: the path was already complete ({n} of {n} states): nothing to compute; summary and plots rewritten",
                    dir.display()
                ));
            } else {
                console::info(&format!(
                    "resumed after state {kept} of {n}: {} state(s) computed",
                    n - kept
                ));
            }
            outcome
        }
    };
    report("run", &outcome, &cfg);
    Ok(())
}

/// Run the embedded default experiment into `out` ([`DEFAULT_OUT`] from the command line).
pub fn run_default(out: &Path) -> Result<()> {
    let cfg = Config::parse(DEFAULT_CONFIG, "examples/quick.toml (embedded)")?;
    console::start(OutputFlags::default(), out);
    console::info(
        "sscc: running the embedded default experiment (examples/quick.toml) into ./sscc-out/",
    );
    console::info("      `sscc help` lists the commands; `sscc run FILE.toml` runs your own.");
    let outcome = execute(
        &cfg,
        out,
        "examples/quick.toml (embedded)",
        &mut Bars::for_path(cfg.equilibrium.unbalanced_force),
    )?;
    report("run", &outcome, &cfg);
    Ok(())
}

/// The files a run wrote into its folder (only those its settings asked for), with the
/// console's `log.txt`.
fn written(cfg: &Config) -> Vec<&'static str> {
    let mut files = sscc::experiment::written_files(cfg);
    files.push("log.txt");
    files
}

/// Report a finished run of `command` (`run`, `lattice`): where the results are (only
/// what was written) and the fitted hyperbolic SSCC, as text or as the JSON object of
/// docs/cli.md.
pub fn report(command: &str, outcome: &RunOutcome, cfg: &Config) {
    let out = outcome.out.display();
    let capped = outcome.states.iter().filter(|s| !s.converged).count();
    if capped > 0 {
        console::warn(&format!(
            "{capped} state(s) reached the step cap before equilibrium (column `converged`)"
        ));
    }
    console::result(&format!(
        "{} states in {:.1} s; results in {out}/",
        outcome.states.len(),
        outcome.wall_seconds
    ));
    console::result(&outcome.stages.line());
    let ranks = dem::dist::sample_ranks();
    if ranks > 1 {
        // What sharing the sample cost (summary.json → exchange).
        let t = dem::dist::traffic();
        let reading = sscc::memory::resident_bytes();
        let peaks = sscc::memory::peak_by_rank(reading).map_or(String::new(), |p| {
            format!(
                "; peak memory by rank {} MB",
                sscc::memory::megabytes(&p, 0)
            )
        });
        console::result(&format!(
            "{ranks} ranks: rank 0 sent {:.1} MB in {} exchanges, {:.1} s in them ({:.0} % of the run){peaks}",
            t.bytes_sent as f64 / 1e6,
            t.exchanges,
            t.seconds,
            100.0 * t.seconds / outcome.wall_seconds.max(1e-9)
        ));
    }
    let checkpoint = format!(
        "checkpoint.cbor the state after the last finished state (`sscc run {out}/config.toml --resume {out}`)"
    );
    let mut entries = vec![
        "states.csv      one row per equilibrium state (units in the column names)",
        "summary.json    run record, states and the fitted SSCC",
        "log.txt         what was printed, with warnings and timestamps",
    ];
    if cfg.output.checkpoint {
        entries.push(&checkpoint);
    }
    if cfg.output.plots {
        entries.push("swcc.png, sscc.png, micro.png, psd.png (and .svg)");
    }
    if cfg.output.vtk {
        entries.push(
            "particles.pvd, bridges.pvd, cell.pvd   ParaView series (vtk/; time = state index)",
        );
    }
    console::files(&out, &entries);
    match &outcome.fit {
        Some(f) => console::result(&format!(
            "hyperbolic SSCC σs = Su/(a + b·Su): a = {}, b = {} /kPa (1/b = {} kPa), R² = {:.4}",
            sscc::units::short(f.a),
            sscc::units::short(f.b_per_kpa),
            sscc::units::short(1.0 / f.b_per_kpa),
            f.r2
        )),
        None => {
            console::result("hyperbolic SSCC: not fitted (fewer than 3 drying states with Su > 0)")
        }
    }
    let count = |e: Ending| outcome.states.iter().filter(|s| s.equilibrium == e).count();
    console::json(&json!({
        "command": command,
        "out": outcome.out.display().to_string(),
        "name": cfg.name,
        "files": written(cfg),
        "states_done": outcome.states.len(),
        "resumed": outcome.resumed,
        "step_capped": count(Ending::StepCap),
        "stationary": count(Ending::Stationary),
        "wall_seconds": outcome.wall_seconds,
        "fit_hyperbolic": outcome.fit,
        "states": outcome.states,
        "warnings": console::warnings(),
    }));
}

/// Reject an output folder that cannot be one, before any work: the path or its
/// nearest existing ancestor is a file, or cannot be written in.
pub fn check_out(out: &Path) -> Result<()> {
    sscc::output::folder::check_writable_folder("--out", out).map_err(|e| input_error!("{e}"))
}
