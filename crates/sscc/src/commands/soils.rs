//! `sscc soils` (not implemented yet).

/// Arguments of `sscc soils`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc soils` is not implemented yet")
}
