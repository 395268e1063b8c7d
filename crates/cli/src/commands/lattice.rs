//! `sscc lattice`: SWCC/SSCC of a periodic simple-cubic or fcc lattice of touching
//! spheres on frozen geometry (the paper's Figs. 2–3), with the `sscc run` outputs.

use crate::commands::run::{check_out, report};
use crate::commands::{ContactAngle, SurfaceTension};
use crate::console::{self, OutputFlags};
use crate::progress::Bars;
use anyhow::Result;
use dem::capillary::fusion::FusionRule;
use sscc::config::LatticeKind;
use sscc::experiment::execute;
use sscc::input_error;
use sscc::lattice_drying::LatticeStudy;
use sscc::units::{Dimension, parse_list, parse_quantity};
use std::path::PathBuf;

/// Arguments of `sscc lattice`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Lattice: simple-cubic (6 contacts, critical angle 45°) or fcc (12 contacts, 30°).
    #[arg(long)]
    pub packing: LatticeKind,
    /// Sphere radius, e.g. 0.01mm.
    #[arg(long, allow_hyphen_values = true)]
    pub radius: String,
    /// Suctions, e.g. "1,2,5,10,40kPa" (a unit on the last item applies to all).
    #[arg(long, allow_hyphen_values = true)]
    pub suctions: String,
    /// Bridge model: young-laplace or toroidal.
    #[arg(long, default_value = "young-laplace")]
    pub model: bridge::Model,
    /// Force reduction by fusion: linear, binary or none.
    #[arg(long, default_value = "linear", value_parser = parse_fusion)]
    pub fusion: FusionRule,
    /// Unit cells per side of the periodic lattice.
    #[arg(long, default_value_t = 3)]
    pub cells: usize,
    #[command(flatten)]
    pub surface_tension: SurfaceTension,
    #[command(flatten)]
    pub contact_angle: ContactAngle,
    /// Output folder.
    #[arg(long, default_value = "sscc-out/lattice")]
    pub out: PathBuf,
    #[command(flatten)]
    pub output: OutputFlags,
}

impl Args {
    /// The lattice study of the flags (SI units).
    pub fn study(&self) -> Result<LatticeStudy> {
        let radius = parse_quantity(&self.radius, Dimension::Length)
            .map_err(|e| input_error!("--radius: {e}"))?;
        let suctions = parse_list(&self.suctions, Dimension::Pressure)
            .map_err(|e| input_error!("--suctions: {e}"))?;
        let surface_tension = self.surface_tension.value()?;
        let contact_angle = self.contact_angle.radians()?;
        Ok(LatticeStudy {
            kind: self.packing,
            radius,
            suctions,
            model: self.model,
            fusion: self.fusion,
            cells: self.cells,
            surface_tension,
            contact_angle,
        })
    }
}

/// Parse a fusion rule name for clap.
fn parse_fusion(s: &str) -> Result<FusionRule, String> {
    match s {
        "linear" => Ok(FusionRule::Linear),
        "binary" => Ok(FusionRule::Binary),
        "none" => Ok(FusionRule::None),
        _ => Err(format!("{s:?}: expected linear, binary or none")),
    }
}

/// Run the lattice verification.
pub fn run(args: Args) -> Result<()> {
    check_out(&args.out)?;
    console::start(args.output, &args.out);
    let cfg = args.study()?.config()?;
    let outcome = execute(
        &cfg,
        &args.out,
        "sscc lattice",
        &mut Bars::for_path(cfg.equilibrium.unbalanced_force),
    )?;
    report("lattice", &outcome, &cfg);
    Ok(())
}
