//! `sscc plot-soils`: the model curves of the paper's Figs. 12–14, 17 and 18 from the
//! built-in parameter sets (PNG and SVG).

use crate::commands::strength::pressures_kpa;
use crate::console::{self, OutputFlags};
use anyhow::{Context, Result};
use serde_json::json;
use sscc::plot::Figure;
use sscc::soil_figures::{FIG17_SOILS, FIG18_SOILS, dem_sscc_figure, fig14, strength_figure};
use std::path::{Path, PathBuf};

/// Arguments of `sscc plot-soils`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Net normal stress σ − u_a of the strength curves ("0kPa"; a bare number is Pa).
    #[arg(long, default_value = "0kPa", allow_hyphen_values = true)]
    pub net_stress: String,
    #[command(flatten)]
    pub output: OutputFlags,
}

fn save(fig: Figure, out: &Path, stem: &str, written: &mut Vec<PathBuf>) -> Result<()> {
    let path = out.join(stem);
    fig.save(&path)?;
    written.push(path.with_extension("png"));
    written.push(path.with_extension("svg"));
    Ok(())
}

/// Run the command.
pub fn run(args: Args) -> Result<()> {
    let net = pressures_kpa("--net-stress", &args.net_stress)?[0];
    crate::commands::run::check_out(&args.out)?;
    console::start(args.output, &args.out);
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut written = Vec::new();
    save(
        dem_sscc_figure(),
        &args.out,
        "fig12_13_dem_sscc",
        &mut written,
    )?;
    save(fig14(), &args.out, "fig14_sscc_real_soils", &mut written)?;
    let fig = strength_figure("Fig. 17: compacted glacial till", &FIG17_SOILS, net);
    save(fig, &args.out, "fig17_glacial_till_strength", &mut written)?;
    let fig = strength_figure("Fig. 18: red silt and Madrid clay", &FIG18_SOILS, net);
    save(
        fig,
        &args.out,
        "fig18_red_silt_madrid_clay_strength",
        &mut written,
    )?;

    written.push(args.out.join("log.txt"));
    for p in &written {
        console::result(&format!("wrote {}", p.display()));
    }
    console::json(&json!({
        "command": "plot-soils",
        "out": args.out.display().to_string(),
        "net_stress_kpa": net,
        "files": written
            .iter()
            .filter_map(|p| p.file_name().map(|f| f.to_string_lossy().into_owned()))
            .collect::<Vec<_>>(),
        "warnings": console::warnings(),
    }));
    Ok(())
}
