//! `sscc strength` (not implemented yet).

/// Arguments of `sscc strength`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc strength` is not implemented yet")
}
