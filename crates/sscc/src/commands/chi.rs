//! `sscc chi` (not implemented yet).

/// Arguments of `sscc chi`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc chi` is not implemented yet")
}
