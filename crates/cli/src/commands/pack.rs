//! `sscc pack`: generate a random loose periodic packing and compress it
//! isotropically to a target net stress.
//!
//! Sizes are uniform by number in `--diameter-range DMIN,DMAX`, or given by a small
//! TOML file (`--psd FILE.toml`) in the schema of `[sample] psd` of an experiment file
//! (docs/config.md), e.g.
//!
//! ```toml
//! kind = "beta"          # "uniform" | "lognormal" | "sieve" | "beta"
//! d_min = "0.1 mm"       # uniform, beta; lognormal: optional truncation
//! d_max = "0.4 mm"
//! a = 2.0                # beta: passing by volume F(d) = I_x(a, b)
//! b = 3.0
//! # d50 = "0.2 mm"       # lognormal: median by number (`median` is accepted too)
//! # sigma = 0.3          # lognormal: standard deviation of ln d
//! # diameters = ["0.1 mm", "0.2 mm", "0.4 mm"]   # sieve: increasing diameters …
//! # passing_percent = [0, 30, 100]               # … and percent passing by mass
//! ```
//!
//! The packing is prepared and summarised by the library ([`sscc::pack`]): the same
//! preparation as the sample of `sscc run`, so the same inputs give the same packing.
//! This module parses the flags and prints.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use dem::psd::Psd;
use sscc::experiment::sample::LooseCell;
use sscc::pack::PackSpec;

use crate::progress::Bars;

use sscc::input_error;
use sscc::units::{Dimension, parse_list, parse_quantity};

/// Arguments of `sscc pack`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of spheres.
    #[arg(long)]
    pub particles: usize,
    /// Diameters uniform by number in DMIN,DMAX, e.g. "0.8,1.2mm".
    #[arg(
        long,
        value_name = "DMIN,DMAX",
        required_unless_present = "psd",
        allow_hyphen_values = true
    )]
    pub diameter_range: Option<String>,
    /// Size distribution TOML file (kind = uniform | lognormal | sieve | beta).
    #[arg(long, value_name = "FILE.toml", conflicts_with = "diameter_range")]
    pub psd: Option<PathBuf>,
    /// Target isotropic net stress, e.g. "100kPa".
    #[arg(long, default_value = "100kPa", allow_hyphen_values = true)]
    pub stress: String,
    /// Random seed of sizes and positions.
    #[arg(long, default_value_t = 1, value_parser = super::whole::<u64>)]
    pub seed: u64,
    /// Output packing file (Yade's text format with a ##PERIODIC:: line).
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Solid fraction of the initial loose cubic cell.
    #[arg(long, default_value_t = 0.3, allow_hyphen_values = true)]
    pub solid_fraction: f64,
    /// Edge of the initial cubic cell instead of --solid-fraction, e.g. "20mm".
    #[arg(long, allow_hyphen_values = true)]
    pub cell: Option<String>,
    /// Friction angle during compaction (lower gives a denser sample).
    #[arg(long, default_value = "0deg", allow_hyphen_values = true)]
    pub compaction_friction: String,
    /// Interparticle friction angle of the final sample.
    #[arg(long, default_value = "30deg", allow_hyphen_values = true)]
    pub friction: String,
    /// Unbalanced-force ratio of equilibrium.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub unbalanced: f64,
    /// Unbalanced-force ratio that ends the compaction phase (the final phase, with
    /// the material friction, meets --unbalanced).
    #[arg(long, default_value_t = dem::generate::COMPACTION_UNBALANCED, allow_hyphen_values = true)]
    pub compaction_unbalanced: f64,
    /// Relative stress tolerance of equilibrium.
    #[arg(long, default_value_t = 1e-2, allow_hyphen_values = true)]
    pub stress_tolerance: f64,
    /// Step cap of each compression phase.
    #[arg(long, default_value_t = 500_000)]
    pub max_steps: u64,
    /// Worker threads (default: all cores; each MPI rank on a machine its share).
    #[arg(long, value_parser = super::whole::<usize>)]
    pub threads: Option<usize>,
    /// Write the packing even if a phase reaches --max-steps before equilibrium.
    #[arg(long)]
    pub allow_unconverged: bool,
}

fn read_psd(args: &Args) -> anyhow::Result<Psd> {
    if let Some(path) = &args.psd {
        let text = std::fs::read_to_string(path)
            .map_err(|e| input_error!("cannot read {}: {e}", path.display()))?;
        return sscc::pack::psd_from_toml(&text, &path.display().to_string());
    }
    let text = args.diameter_range.as_deref().unwrap_or_default();
    let d =
        parse_list(text, Dimension::Length).map_err(|e| input_error!("--diameter-range: {e}"))?;
    let [d_min, d_max] = d[..] else {
        return Err(input_error!(
            "--diameter-range: expected DMIN,DMAX, got {text:?}"
        ));
    };
    let psd = Psd::Uniform { d_min, d_max };
    psd.validate()
        .map_err(|e| input_error!("--diameter-range: {e}"))?;
    Ok(psd)
}

/// A friction angle flag (rad), in [0°, 90°).
fn friction_angle(text: &str, flag: &str) -> anyhow::Result<f64> {
    let a = parse_quantity(text, Dimension::Angle).map_err(|e| input_error!("{flag}: {e}"))?;
    if !(0.0..90f64.to_radians()).contains(&a) {
        return Err(input_error!(
            "{flag}: {}° must be in [0, 90)",
            a.to_degrees()
        ));
    }
    Ok(a)
}

/// Run the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.particles == 0 {
        return Err(input_error!("--particles must be at least 1"));
    }
    check_packing_out(&args.out)?;
    sscc::limits::check_memory(
        &format!("--particles {}", args.particles),
        args.particles as f64 * sscc::limits::BYTES_PER_SPHERE,
    )
    .map_err(|e| input_error!("{e}"))?;
    if let Some(t) = args.threads {
        sscc::limits::check_count("--threads", t, sscc::limits::MAX_THREADS)
            .map_err(|e| input_error!("{e}"))?;
    }
    if args.max_steps == 0 {
        return Err(input_error!(
            "--max-steps 0: expected at least 1 step per compression phase"
        ));
    }
    for (flag, v) in [
        ("--unbalanced", args.unbalanced),
        ("--compaction-unbalanced", args.compaction_unbalanced),
        ("--stress-tolerance", args.stress_tolerance),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(input_error!("{flag} {v}: expected a positive tolerance"));
        }
    }
    let stress = parse_quantity(&args.stress, Dimension::Pressure)
        .map_err(|e| input_error!("--stress: {e}"))?;
    if stress.is_nan() || stress <= 0.0 {
        return Err(input_error!(
            "--stress must be positive, got {}",
            args.stress
        ));
    }
    let psd = read_psd(&args)?;
    let friction = friction_angle(&args.friction, "--friction")?;
    let compaction_friction = friction_angle(&args.compaction_friction, "--compaction-friction")?;
    let threads = args.threads.unwrap_or(0);
    if let Some(w) = sscc::limits::threads_warning("--threads", threads) {
        crate::console::warn(&w);
    }
    // All cores by default (their share, with MPI ranks on this machine).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(sscc::limits::capped_threads(threads))
        .build()?;
    let start = Instant::now();
    let loose = match &args.cell {
        Some(c) => LooseCell::Edge(
            parse_quantity(c, Dimension::Length).map_err(|e| input_error!("--cell: {e}"))?,
        ),
        None => {
            if !(args.solid_fraction > 0.0 && args.solid_fraction < 1.0) {
                return Err(input_error!("--solid-fraction must be in (0, 1)"));
            }
            LooseCell::SolidFraction(args.solid_fraction)
        }
    };
    let spec = PackSpec {
        psd,
        particles: args.particles,
        seed: args.seed,
        loose,
        friction,
        compaction_friction,
        compaction_unbalanced: args.compaction_unbalanced,
        unbalanced: args.unbalanced,
        stress_tolerance: args.stress_tolerance,
        stress,
        max_steps: args.max_steps,
        allow_unconverged: args.allow_unconverged,
    };
    let mut bars = Bars::new(args.json);
    let packed = pool.install(|| spec.pack(&mut bars))?;
    write_packing(&args.out, &packed.sim.packing().to_yade_text())?;
    let out = spec.summary(&packed, start.elapsed().as_secs_f64(), &args.out);
    // An MPI rank but the first wrote a scratch copy and prints nothing (rank 0 does).
    if crate::console::silent() {
        return Ok(());
    }
    if let Some(warning) = sscc::pack::unconverged_warning(&packed) {
        eprintln!("{warning}");
    }
    if args.json {
        println!("{out}");
    } else {
        println!("{}", sscc::pack::summary_line(&packed));
        let stages = sscc::output::stages::StageTimes::of(packed.sim.timers());
        println!("{}", stages.line());
        println!("wrote {}", args.out.display());
    }
    Ok(())
}

/// Reject an output file path that cannot be written, before the packing is computed:
/// a folder, a path under a file, a folder that cannot be written in.
fn check_packing_out(path: &Path) -> anyhow::Result<()> {
    sscc::output::folder::check_writable_file("--out", path).map_err(|e| input_error!("{e}"))
}

fn write_packing(path: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
