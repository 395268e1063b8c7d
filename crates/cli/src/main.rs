//! The `sscc` command line.

mod commands;
mod console;
#[cfg(test)]
mod docs_check;
mod progress;
#[cfg(feature = "mpi")]
mod ranks;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// The version with the commit it was built from (`sscc --version`).
const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("SSCC_GIT_COMMIT"),
    ")"
);

/// Suction stress characteristic curves of unsaturated granular materials from capillary DEM.
///
/// With no command, runs the embedded default experiment into ./sscc-out/.
#[derive(Debug, Parser)]
#[command(name = "sscc", version = VERSION, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a suction-path experiment described by a TOML file.
    Run(commands::run::Args),
    /// Check an experiment file and show the resolved configuration and planned states.
    Validate(commands::validate::Args),
    /// Print a commented example experiment file (quick, sample-a, lattice, triaxial, sand).
    Init(commands::init::Args),
    /// Print a shell completion script (bash, zsh, fish, …) on stdout.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// One liquid bridge between two spheres at imposed suction.
    Bridge(commands::bridge::Args),
    /// Write Yade's capillary files M(r=X) for a set of radius ratios.
    CapillaryFiles(commands::capillary_files::Args),
    /// Generate and compress a random periodic packing.
    Pack(commands::pack::Args),
    /// Measure DEM throughput on a packing.
    Bench(commands::bench::Args),
    /// SWCC/SSCC of a regular lattice (simple cubic or fcc) on frozen geometry.
    Lattice(commands::lattice::Args),
    /// Fit an SSCC or SWCC model to a CSV table.
    Fit(commands::fit::Args),
    /// Shear strength versus suction (Eq. 8 and extended Mohr–Coulomb).
    Strength(commands::strength::Args),
    /// List the built-in soil and sample parameter sets.
    Soils(commands::soils::Args),
    /// Bishop's χ from DEM states against Theories 1 and 2.
    Chi(commands::chi::Args),
    /// Plot the paper's Figs. 14, 17 and 18 from the built-in sets.
    PlotSoils(commands::plot_soils::Args),
    /// Drained triaxial tests at constant suction, and Eq. 8 against the own SSCC.
    Triaxial(commands::triaxial::Args),
    /// Reproduce the paper's figures and tables, with a claim-by-claim report.
    Reproduce(commands::reproduce::Args),
}

/// Large arrays in mappings of their own (glibc): by default glibc raises its mmap
/// threshold to the size of each large block freed (up to 32 MiB), so that the arrays of
/// a large run are then carved from heaps whose freed middles (a rebuild's transients, an
/// old pair list) stay resident. A fixed threshold also stops that raising: each array of
/// 1 MiB or more is mapped on its own and handed back to the system when freed.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn map_large_arrays() {
    /// `M_MMAP_THRESHOLD` of glibc's `<malloc.h>`.
    const M_MMAP_THRESHOLD: i32 = -3;
    unsafe extern "C" {
        fn mallopt(param: i32, value: i32) -> i32;
    }
    // SAFETY: glibc's mallopt, called before any thread starts; it only tunes malloc.
    unsafe {
        mallopt(M_MMAP_THRESHOLD, 1 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn map_large_arrays() {}

/// The command line, with negative numbers read as values by every command
/// (`--seed -1` is a bad seed, not an unknown flag `-1`; `--stress -5kPa` a bad stress).
fn parse_command_line() -> Cli {
    let mut command = Cli::command().allow_negative_numbers(true);
    let names: Vec<String> = command
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    for name in names {
        command = command.mut_subcommand(name, |s| s.allow_negative_numbers(true));
    }
    let matches = command.get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

fn main() {
    map_large_arrays();
    #[allow(unused_mut)]
    let mut cli = parse_command_line();
    #[cfg(feature = "mpi")]
    let ranks = ranks::start(&mut cli);
    #[cfg(feature = "mpi")]
    let default_out = ranks.default_out();
    #[cfg(not(feature = "mpi"))]
    let default_out = std::path::PathBuf::from(commands::run::DEFAULT_OUT);
    #[cfg(feature = "mpi")]
    if ranks.copy_failed() {
        ranks.finish(1);
        std::process::exit(1);
    }
    #[cfg(feature = "mpi")]
    if !ranks.runs(&cli.command) {
        ranks.finish(0);
        return;
    }
    let code = execute(cli, &default_out);
    #[cfg(feature = "mpi")]
    ranks.finish(code);
    if code != 0 {
        std::process::exit(code);
    }
}

/// Run the command of `cli` (the default run into `default_out`); returns the exit code.
fn execute(cli: Cli, default_out: &std::path::Path) -> i32 {
    // The commands that run the DEM stop cleanly on Ctrl-C; the others stop at once.
    if matches!(
        cli.command,
        None | Some(Command::Run(_) | Command::Lattice(_) | Command::Pack(_))
    ) {
        progress::install_interrupt_handler();
    }
    let result = match cli.command {
        None => commands::run::run_default(default_out),
        Some(Command::Run(a)) => commands::run::run(a),
        Some(Command::Validate(a)) => commands::validate::run(a),
        Some(Command::Init(a)) => commands::init::run(a),
        Some(Command::Completions { shell }) => {
            clap_complete::generate(shell, &mut Cli::command(), "sscc", &mut std::io::stdout());
            Ok(())
        }
        Some(Command::Bridge(a)) => commands::bridge::run(a),
        Some(Command::CapillaryFiles(a)) => commands::capillary_files::run(a),
        Some(Command::Pack(a)) => commands::pack::run(a),
        Some(Command::Bench(a)) => commands::bench::run(a),
        Some(Command::Lattice(a)) => commands::lattice::run(a),
        Some(Command::Fit(a)) => commands::fit::run(a),
        Some(Command::Strength(a)) => commands::strength::run(a),
        Some(Command::Soils(a)) => commands::soils::run(a),
        Some(Command::Chi(a)) => commands::chi::run(a),
        Some(Command::PlotSoils(a)) => commands::plot_soils::run(a),
        Some(Command::Triaxial(a)) => commands::triaxial::run(a),
        Some(Command::Reproduce(a)) => commands::reproduce::run(a),
    };
    let Err(err) = result else { return 0 };
    // Ctrl-C: the finished states are written; say how far the run got.
    if let Some(i) = err.downcast_ref::<sscc::experiment::Interrupted>() {
        console::error(&i.to_string());
        return 130;
    }
    let (line, code) = (format!("error: {err:#}"), sscc::error::exit_code(&err));
    // Bad input is found by every MPI rank alike; another failure may be one rank's.
    if code == 2 {
        console::error(&line);
    } else {
        console::error_anywhere(&line);
    }
    code
}
