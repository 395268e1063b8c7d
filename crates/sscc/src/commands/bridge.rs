//! `sscc bridge` (not implemented yet).

/// Arguments of `sscc bridge`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc bridge` is not implemented yet")
}
