//! `sscc bench` (not implemented yet).

/// Arguments of `sscc bench`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc bench` is not implemented yet")
}
