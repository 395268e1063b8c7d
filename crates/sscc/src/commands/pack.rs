//! `sscc pack`: generate a random loose periodic packing and compress it
//! isotropically to a target net stress.
//!
//! Sizes are uniform by number in `--diameter-range DMIN,DMAX`, or given by a small
//! TOML file (`--psd FILE.toml`); lengths are numbers in metres or unit strings:
//!
//! ```toml
//! kind = "beta"          # "uniform" | "lognormal" | "sieve" | "beta"
//! d_min = "0.1mm"        # uniform, beta; lognormal: optional truncation
//! d_max = "0.4mm"
//! a = 2.0                # beta: passing by volume F(d) = I_x(a, b)
//! b = 3.0
//! # median = "0.2mm"     # lognormal: median by number
//! # sigma = 0.3          # lognormal: standard deviation of ln d
//! # points = [["0.1mm", 0], ["0.2mm", 30], ["0.4mm", 100]]  # sieve: d, % passing by mass
//! ```

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use dem::generate::{self, CompressSpec};
use dem::psd::{self, Psd};
use dem::{Equilibrium, Material, SimParams};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::input_error;
use crate::units::{Dimension, parse_list, parse_quantity};

/// Arguments of `sscc pack`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of spheres.
    #[arg(long)]
    pub particles: usize,
    /// Diameters uniform by number in DMIN,DMAX, e.g. "0.8,1.2mm".
    #[arg(long, value_name = "DMIN,DMAX", required_unless_present = "psd")]
    pub diameter_range: Option<String>,
    /// Size distribution TOML file (kind = uniform | lognormal | sieve | beta).
    #[arg(long, value_name = "FILE.toml", conflicts_with = "diameter_range")]
    pub psd: Option<PathBuf>,
    /// Target isotropic net stress, e.g. "100kPa".
    #[arg(long, default_value = "100kPa")]
    pub stress: String,
    /// Random seed of sizes and positions.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output packing file (Yade's text format with a ##PERIODIC:: line).
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Solid fraction of the initial loose cubic cell.
    #[arg(long, default_value_t = 0.3)]
    pub solid_fraction: f64,
    /// Edge of the initial cubic cell instead of --solid-fraction, e.g. "20mm".
    #[arg(long)]
    pub cell: Option<String>,
    /// Friction angle during compaction (lower gives a denser sample).
    #[arg(long, default_value = "0deg")]
    pub compaction_friction: String,
    /// Interparticle friction angle of the final sample.
    #[arg(long, default_value = "30deg")]
    pub friction: String,
    /// Unbalanced-force ratio of equilibrium.
    #[arg(long, default_value_t = 1e-3)]
    pub unbalanced: f64,
    /// Relative stress tolerance of equilibrium.
    #[arg(long, default_value_t = 1e-2)]
    pub stress_tolerance: f64,
    /// Step cap of each compression phase.
    #[arg(long, default_value_t = 500_000)]
    pub max_steps: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

fn length(v: &toml::Value, key: &str) -> anyhow::Result<f64> {
    match v {
        toml::Value::String(s) => {
            parse_quantity(s, Dimension::Length).map_err(|e| input_error!("psd {key}: {e}"))
        }
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(x) => Ok(*x as f64),
        _ => Err(input_error!(
            "psd {key}: expected a length such as \"0.2mm\""
        )),
    }
}

fn number(v: &toml::Value, key: &str) -> anyhow::Result<f64> {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .ok_or_else(|| input_error!("psd {key}: expected a number"))
}

/// Read a size distribution from the TOML schema in this module's documentation.
pub fn psd_from_toml(text: &str) -> anyhow::Result<Psd> {
    let table: toml::Table = text.parse().map_err(|e| input_error!("psd file: {e}"))?;
    let get = |k: &str| {
        table
            .get(k)
            .ok_or_else(|| input_error!("psd file: missing `{k}`"))
    };
    let kind = get("kind")?
        .as_str()
        .ok_or_else(|| input_error!("psd kind: expected a string"))?;
    let allowed: &[&str] = match kind {
        "uniform" => &["kind", "d_min", "d_max"],
        "lognormal" => &["kind", "median", "sigma", "d_min", "d_max"],
        "sieve" => &["kind", "points"],
        "beta" => &["kind", "d_min", "d_max", "a", "b"],
        _ => {
            return Err(input_error!(
                "psd kind {kind:?}: expected uniform, lognormal, sieve or beta"
            ));
        }
    };
    if let Some(k) = table.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(input_error!(
            "psd file: unknown key `{k}` for kind {kind:?} (allowed: {})",
            allowed.join(", ")
        ));
    }
    let optional = |k: &str| table.get(k).map(|v| length(v, k)).transpose();
    let psd = match kind {
        "uniform" => Psd::Uniform {
            d_min: length(get("d_min")?, "d_min")?,
            d_max: length(get("d_max")?, "d_max")?,
        },
        "lognormal" => Psd::Lognormal {
            median: length(get("median")?, "median")?,
            sigma: number(get("sigma")?, "sigma")?,
            d_min: optional("d_min")?,
            d_max: optional("d_max")?,
        },
        "sieve" => {
            let rows = get("points")?
                .as_array()
                .ok_or_else(|| input_error!("psd points: expected [[d, percent], ...]"))?;
            let points = rows
                .iter()
                .map(|row| match row.as_array().map(Vec::as_slice) {
                    Some([d, p]) => Ok((length(d, "points")?, number(p, "points")? / 100.0)),
                    _ => Err(input_error!("psd points: each row is [diameter, percent]")),
                })
                .collect::<anyhow::Result<Vec<_>>>()?;
            Psd::Sieve { points }
        }
        _ => Psd::Beta {
            d_min: length(get("d_min")?, "d_min")?,
            d_max: length(get("d_max")?, "d_max")?,
            a: number(get("a")?, "a")?,
            b: number(get("b")?, "b")?,
        },
    };
    psd.validate().map_err(|e| input_error!("psd file: {e}"))?;
    Ok(psd)
}

fn read_psd(args: &Args) -> anyhow::Result<Psd> {
    if let Some(path) = &args.psd {
        let text = std::fs::read_to_string(path)
            .map_err(|e| input_error!("cannot read {}: {e}", path.display()))?;
        return psd_from_toml(&text).with_context(|| format!("in {}", path.display()));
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

fn angle_deg(text: &str, flag: &str) -> anyhow::Result<f64> {
    let a = parse_quantity(text, Dimension::Angle).map_err(|e| input_error!("{flag}: {e}"))?;
    let deg = a.to_degrees();
    if !(0.0..90.0).contains(&deg) {
        return Err(input_error!("{flag}: {deg}° must be in [0, 90)"));
    }
    Ok(deg)
}

/// Run the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.particles == 0 {
        return Err(input_error!("--particles must be at least 1"));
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
    let material = Material {
        friction_deg: angle_deg(&args.friction, "--friction")?,
        ..Material::default()
    };
    let spec = CompressSpec {
        stress,
        compaction_friction_deg: angle_deg(&args.compaction_friction, "--compaction-friction")?,
        equilibrium: Equilibrium {
            unbalanced: args.unbalanced,
            stress_relative: args.stress_tolerance,
            ..Equilibrium::default()
        },
        max_steps: args.max_steps,
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t);
    }
    let pool = pool.build()?;
    let start = Instant::now();
    let diameters = psd
        .sample_seeded(args.particles, args.seed)
        .map_err(|e| input_error!("{e}"))?;
    let radii: Vec<f64> = diameters.iter().map(|d| 0.5 * d).collect();
    let cell = match &args.cell {
        Some(c) => glam::DVec3::splat(
            parse_quantity(c, Dimension::Length).map_err(|e| input_error!("--cell: {e}"))?,
        ),
        None => {
            if !(args.solid_fraction > 0.0 && args.solid_fraction < 1.0) {
                return Err(input_error!("--solid-fraction must be in (0, 1)"));
            }
            generate::cubic_cell(&radii, args.solid_fraction)
        }
    };
    let loose = generate::random_loose(&radii, cell, args.seed).map_err(|e| input_error!("{e}"))?;
    let bar = if args.json {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(args.max_steps)
    };
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} steps {msg}")
            .expect("valid template"),
    );
    let (sim, report) = pool
        .install(|| {
            generate::compress(loose, material, SimParams::default(), &spec, |phase, p| {
                bar.set_prefix(if phase == 0 { "compaction" } else { "friction" });
                bar.set_position(p.steps);
                bar.set_message(format!(
                    "p = {:.2} kPa, unbalanced {:.1e}, porosity {:.4}",
                    p.mean_stress / 1e3,
                    p.unbalanced,
                    p.porosity
                ));
            })
        })
        .map_err(|e| input_error!("{e}"))?;
    bar.finish_and_clear();
    write_packing(&args.out, &sim.packing().to_yade_text())?;
    let stress_report = sim.stress();
    let diag = stress_report.net_diagonal();
    let curve = psd::compare(&psd, &diameters, 11);
    let out = json!({
        "particles": sim.len(),
        "porosity": sim.porosity(),
        "mean_stress_kpa": stress_report.mean_net() / 1e3,
        "stress_kpa": [diag.x / 1e3, diag.y / 1e3, diag.z / 1e3],
        "coordination_number": sim.coordination_number(),
        "unbalanced_force": sim.unbalanced_force_ratio(),
        "steps": report.steps(),
        "converged": report.converged(),
        "cell_m": sim.cell().size.to_array(),
        "seed": args.seed,
        "rebuilds": sim.rebuilds(),
        "stage_seconds": dem::Stage::ALL
            .iter()
            .map(|&s| (s.name().to_string(), json!(sim.timers().get(s).as_secs_f64())))
            .collect::<serde_json::Map<_, _>>(),
        "wall_seconds": start.elapsed().as_secs_f64(),
        "out": args.out.display().to_string(),
        "psd": curve.iter().map(|p| json!({
            "d_mm": p.d * 1e3, "target": p.target, "achieved": p.achieved
        })).collect::<Vec<_>>(),
    });
    if !report.converged() {
        eprintln!(
            "warning: not in equilibrium after {} steps (unbalanced {:.2e}, mean stress {:.3} kPa); the packing was written anyway",
            report.steps(),
            sim.unbalanced_force_ratio(),
            stress_report.mean_net() / 1e3
        );
    }
    if args.json {
        println!("{out}");
    } else {
        println!(
            "{} spheres, porosity {:.4}, mean stress {:.3} kPa, coordination {:.3}, unbalanced {:.2e}, {} steps{}",
            sim.len(),
            sim.porosity(),
            stress_report.mean_net() / 1e3,
            sim.coordination_number(),
            sim.unbalanced_force_ratio(),
            report.steps(),
            if report.converged() {
                ""
            } else {
                " (NOT converged)"
            }
        );
        println!("wrote {}", args.out.display());
    }
    Ok(())
}

fn write_packing(path: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
