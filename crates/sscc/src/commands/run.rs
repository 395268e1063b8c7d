//! `sscc run` (not implemented yet).

/// Arguments of `sscc run`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the command.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sscc run` is not implemented yet")
}

/// Run the embedded default experiment into `./sscc-out/`.
pub fn run_default() -> anyhow::Result<()> {
    anyhow::bail!("the default experiment is not implemented yet")
}
