//! `sscc bench`: DEM throughput on a packing file, with the per-stage time split.
//!
//! The packing is loaded with the default material and run at its state on a fixed
//! cell (constant volume), after a short warm-up that builds the neighbour list. The
//! timed steps are split into `--repeat` blocks and the fastest block is reported
//! (the sandbox is shared, so the minimum is the least disturbed figure), with the
//! median and the CPU time of the process. `--suction` adds liquid bridges at every
//! pair within its rupture gap (drying initialisation; `--contact-bridges` for bridges
//! at contacts only, as Yade forms them), from a bridge table covering the packing's
//! radius ratios and dimensionless suctions.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use dem::capillary::CapillarySettings;
use dem::capillary::fusion::FusionRule;
use dem::{Material, Packing, SimParams, Simulation, Stage};
use serde_json::json;

use super::SurfaceTension;
use sscc::input_error;
use sscc::memory::resident_bytes;
use sscc::units::{Dimension, parse_quantity};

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
    /// Timed blocks the steps are split into; the fastest is reported.
    #[arg(long, default_value_t = 5)]
    pub repeat: u64,
    /// Worker threads.
    #[arg(long, default_value_t = 1, value_parser = super::whole::<usize>)]
    pub threads: usize,
    /// Add liquid bridges at this suction, e.g. "10kPa".
    #[arg(long, allow_hyphen_values = true)]
    pub suction: Option<String>,
    /// With --suction: bridges only at contacts (Yade's default) instead of at every pair
    /// within its rupture gap.
    #[arg(long)]
    pub contact_bridges: bool,
    /// Bridge model of the table: young-laplace or toroidal.
    #[arg(long, default_value = "young-laplace", allow_hyphen_values = true)]
    pub model: String,
    #[command(flatten)]
    pub surface_tension: SurfaceTension,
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

/// CPU time of all threads of this process (s), from /proc (Linux); None elsewhere.
fn cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        ns += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// Capillary settings for `suction` with a table covering the packing.
fn capillary(args: &Args, suction: &str, radii: &[f64]) -> anyhow::Result<CapillarySettings> {
    let su =
        parse_quantity(suction, Dimension::Pressure).map_err(|e| input_error!("--suction: {e}"))?;
    if su.is_nan() || su < 0.0 {
        return Err(input_error!("--suction must be ≥ 0, got {suction}"));
    }
    let gamma = args.surface_tension.value()?;
    let model: bridge::Model = args
        .model
        .parse()
        .map_err(|e| input_error!("--model: {e}"))?;
    let spec = bridge::TableSpec::covering(model, 0.0, radii, su, gamma);
    let table = sscc::tables::load_or_build(&spec, None, &mut |m| crate::console::warn(m))?;
    Ok(CapillarySettings {
        table: Arc::new(table),
        gamma,
        suction: su,
        rule: FusionRule::Linear,
        form_within_rupture: !args.contact_bridges,
    })
}

/// Run the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.threads == 0 || args.steps == 0 || args.repeat == 0 {
        return Err(input_error!(
            "--threads, --steps and --repeat must be at least 1"
        ));
    }
    sscc::limits::check_count("--threads", args.threads, sscc::limits::MAX_THREADS)
        .map_err(|e| input_error!("{e}"))?;
    if let Some(w) = sscc::limits::threads_warning("--threads", args.threads) {
        crate::console::warn(&w);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(sscc::limits::capped_threads(args.threads))
        .build()?;
    // Start-up: the file read, the set-up and the first evaluation of the interactions
    // (first neighbour build and spatial sort included), i.e. ready to step.
    let start = Instant::now();
    let packing = pool.install(|| load_packing(&args.packing))?;
    let mut sim = Simulation::new(packing, Material::default(), SimParams::default())
        .map_err(|e| input_error!("{}: {e}", args.packing.display()))?;
    let load_seconds = start.elapsed().as_secs_f64();
    if let Some(su) = &args.suction {
        let settings = pool.install(|| capillary(&args, su, &sim.radii()))?;
        let suction = settings.suction;
        sim.set_capillary(Some(settings));
        pool.install(|| sim.update_interactions());
        sim.set_suction(suction, false)?;
    } else {
        pool.install(|| sim.update_interactions());
    }
    let startup_seconds = start.elapsed().as_secs_f64();
    let block = args.steps.div_ceil(args.repeat);
    let mut traffic = dem::dist::traffic();
    let (mut blocks, cpu) = pool.install(|| {
        sim.run(args.warmup);
        sim.reset_timers();
        traffic = dem::dist::traffic();
        let cpu0 = cpu_seconds();
        let mut blocks = Vec::new();
        let mut done = 0;
        while done < args.steps {
            let n = block.min(args.steps - done);
            let start = Instant::now();
            sim.run(n);
            blocks.push((start.elapsed().as_secs_f64(), n));
            done += n;
        }
        (blocks, cpu0.zip(cpu_seconds()).map(|(a, b)| b - a))
    });
    let n = sim.len();
    let wall: f64 = blocks.iter().map(|b| b.0).sum();
    let rate = |(t, k): (f64, u64)| (n as u64 * k) as f64 / t;
    blocks.sort_by(|a, b| rate(*b).total_cmp(&rate(*a)));
    let best = rate(blocks[0]);
    let median = rate(blocks[blocks.len() / 2]);
    let timers = sim.timers();
    let total = timers.total().as_secs_f64();
    let contacts = sim.coordination_number() / 2.0;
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
    let bridges = sim.bridge_count();
    let resident = resident_bytes();
    // Every rank's peak: the largest is what a rank of this sample needs.
    let peaks = sscc::memory::peak_by_rank(resident);
    let (ranks, after) = (dem::dist::sample_ranks(), dem::dist::traffic());
    let per_step = |x: u64| x as f64 / args.steps as f64;
    // Every rank's time outside the exchanges: the slowest waits least, so their spread
    // is the imbalance of the split (by pairs and spheres, not by time).
    let waited = after.seconds - traffic.seconds;
    let busy = dem::dist::each_rank(((wall - waited).max(0.0) * 1e9) as u64);
    let busy: Vec<f64> = busy.iter().map(|&ns| ns as f64 * 1e-9).collect();
    let exchange = json!({
        "bytes_per_step": per_step(after.bytes_sent - traffic.bytes_sent),
        "messages_per_step": per_step(after.exchanges - traffic.exchanges),
        "seconds": waited,
        "busy_seconds_ranks": busy,
        "encode_seconds": after.encode_seconds - traffic.encode_seconds,
        "gather_seconds": after.gather_seconds - traffic.gather_seconds,
        "decode_seconds": after.decode_seconds - traffic.decode_seconds,
        "halo_spheres_per_step": per_step(after.halo_spheres - traffic.halo_spheres),
        "loads_received_per_step": per_step(after.loads_received - traffic.loads_received),
    });
    if crate::console::silent() {
        return Ok(());
    }
    if args.json {
        let out = json!({
            "particles": n,
            "steps": args.steps,
            "threads": pool.current_num_threads(),
            "wall_seconds": wall,
            "cpu_seconds": cpu,
            "particle_steps_per_second": best,
            "particle_steps_per_second_median": median,
            "particle_steps_per_cpu_second": cpu.map(|c| (n as u64 * args.steps) as f64 / c),
            "contacts_per_particle": contacts,
            "coordination_number": sim.coordination_number(),
            "pairs_per_particle": sim.pair_count() as f64 / n as f64,
            "bridges_per_particle": 2.0 * bridges as f64 / n as f64,
            "rebuilds": sim.rebuilds(),
            "dt": sim.dt(),
            "mean_stress_kpa": sim.stress().mean_net() / 1e3,
            "suction_stress_kpa": sim.stress().suction_stress() / 1e3,
            "resident_bytes": resident.map(|r| r.0),
            "resident_peak_bytes": resident.map(|r| r.1),
            "resident_peak_bytes_ranks": peaks,
            "load_seconds": load_seconds,
            "startup_seconds": startup_seconds,
            "stages": stages,
            "ranks": ranks,
            "exchange": exchange,
        });
        println!("{out}");
    } else {
        println!(
            "{n} spheres, {} steps on {} thread(s): {wall:.3} s, best {best:.3e} (median {median:.3e}) particle-steps/s, {contacts:.2} contacts/particle, {:.2} bridges/particle",
            args.steps,
            pool.current_num_threads(),
            2.0 * bridges as f64 / n as f64
        );
        println!("  start-up {startup_seconds:.3} s (file read and set-up {load_seconds:.3} s)");
        if ranks > 1 {
            println!(
                "  {ranks} ranks: {exchange} (per step: this rank's bytes and exchanges, the halo spheres and loads it received; seconds in the exchanges)"
            );
            if let Some(peaks) = &peaks {
                let mb = sscc::memory::megabytes(peaks, 1);
                println!("  peak memory by rank: {mb} MB");
            }
            let mean = busy.iter().sum::<f64>() / busy.len() as f64;
            let slowest = busy.iter().copied().fold(0.0, f64::max);
            let s: Vec<String> = busy.iter().map(|t| format!("{t:.3}")).collect();
            println!(
                "  time outside the exchanges by rank: {} s (slowest {:.0} % above the mean)",
                s.join(", "),
                100.0 * (slowest / mean.max(1e-12) - 1.0)
            );
        }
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
