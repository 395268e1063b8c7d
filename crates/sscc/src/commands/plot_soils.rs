//! `sscc plot-soils` (not implemented yet).

/// Arguments of `sscc plot-soils`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc plot-soils` is not implemented yet")
}
