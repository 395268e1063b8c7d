//! `sscc pack` (not implemented yet).

/// Arguments of `sscc pack`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc pack` is not implemented yet")
}
