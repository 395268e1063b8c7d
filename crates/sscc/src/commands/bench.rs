//! `sscc bench`: DEM throughput on a packing file, with the per-stage time split.
//!
//! The packing is loaded with the default material and run at its state on a fixed
//! cell (constant volume), after a short warm-up that builds the neighbour list.

use std::path::PathBuf;
use std::time::Instant;

use dem::{Material, Packing, SimParams, Simulation, Stage};
use serde_json::json;

use crate::input_error;

/// Arguments of `sscc bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Packing file (Yade's text format with a ##PERIODIC:: line).
    #[arg(long)]
    pub packing: PathBuf,
    /// Steps to time.
    #[arg(long, default_value_t = 1000)]
    pub steps: u64,
    /// Steps run before timing.
    #[arg(long, default_value_t = 50)]
    pub warmup: u64,
    /// Worker threads.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Load a packing file, reporting malformed lines as input errors.
pub fn load_packing(path: &std::path::Path) -> anyhow::Result<Packing> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| input_error!("cannot read {}: {e}", path.display()))?;
    Packing::read_yade_text(&text).map_err(|e| input_error!("{}: {e}", path.display()))
}

/// Run the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.threads == 0 || args.steps == 0 {
        return Err(input_error!("--threads and --steps must be at least 1"));
    }
    let packing = load_packing(&args.packing)?;
    let mut sim = Simulation::new(packing, Material::default(), SimParams::default())
        .map_err(|e| input_error!("{}: {e}", args.packing.display()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()?;
    let wall = pool.install(|| {
        sim.run(args.warmup);
        sim.reset_timers();
        let start = Instant::now();
        sim.run(args.steps);
        start.elapsed().as_secs_f64()
    });
    let n = sim.len();
    let timers = sim.timers();
    let total = timers.total().as_secs_f64();
    let contacts = sim.coordination_number() / 2.0;
    let rate = (n as u64 * args.steps) as f64 / wall;
    let stages: serde_json::Map<String, serde_json::Value> = Stage::ALL
        .iter()
        .map(|&s| {
            let t = timers.get(s).as_secs_f64();
            (
                s.name().to_string(),
                json!({"seconds": t, "fraction": t / total}),
            )
        })
        .collect();
    if args.json {
        let out = json!({
            "particles": n,
            "steps": args.steps,
            "threads": args.threads,
            "wall_seconds": wall,
            "particle_steps_per_second": rate,
            "contacts_per_particle": contacts,
            "coordination_number": sim.coordination_number(),
            "pairs_per_particle": sim.pair_count() as f64 / n as f64,
            "rebuilds": sim.rebuilds(),
            "dt": sim.dt(),
            "mean_stress_kpa": sim.stress().mean_net() / 1e3,
            "stages": stages,
        });
        println!("{out}");
    } else {
        println!(
            "{n} spheres, {} steps on {} thread(s): {wall:.3} s, {rate:.3e} particle-steps/s, {contacts:.2} contacts/particle",
            args.steps, args.threads
        );
        for s in Stage::ALL {
            let t = timers.get(s).as_secs_f64();
            println!(
                "  {:<12} {:>8.4} s {:>6.1} %",
                s.name(),
                t,
                100.0 * t / total
            );
        }
    }
    Ok(())
}
