//! `sscc fit` (not implemented yet).

/// Arguments of `sscc fit`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc fit` is not implemented yet")
}
