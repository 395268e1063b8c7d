//! `sscc lattice` (not implemented yet).

/// Arguments of `sscc lattice`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc lattice` is not implemented yet")
}
