//! `sscc capillary-files` (not implemented yet).

/// Arguments of `sscc capillary-files`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc capillary-files` is not implemented yet")
}
