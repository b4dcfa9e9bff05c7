//! The `talus` command line: a thin layer over the library.
//!
//! clap parses the arguments; each subcommand is carried out by its module in [`cli`], and
//! [`cli::exit`] turns the result into the exit code: 0 done, 1 the run stopped with a
//! diagnosis or a validation result left its band, 2 bad input, 3 an output could not be
//! written, 130 the run was interrupted (SIGINT or SIGTERM) and wrote its results.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// SPH simulation of dry granular flows on terrain profiles and their load on defence
/// structures.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    /// The subcommand to carry out.
    #[command(subcommand)]
    command: Command,
}

/// The subcommands; each one's doc comment is its line in `talus --help`.
#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write its results to a run directory.
    Run(cli::run::RunArgs),
    /// Continue a stopped run (Ctrl-C, SIGTERM, or killed after a checkpoint) from its
    /// checkpoint to its end, bitwise as it would have ended without the stop.
    Resume(cli::run::ResumeArgs),
    /// Measure solver throughput (particle-steps per second, wall seconds per simulated second,
    /// bytes per particle) on a water dam break and a granular flume block, as CSV on stdout.
    Bench(cli::bench::BenchArgs),
    /// Run a scenario at successive particle spacings: each run's cost, its headline results
    /// and their estimated error, and the chart of error against wall time.
    Converge(cli::converge::ConvergeArgs),
    /// Run the verification and validation cases against their references and write a
    /// validation report; exit 1 when a result leaves its band.
    Validate(cli::validate::ValidateArgs),
    /// Rebuild the plots (PNG and SVG) and `report.html` of a finished run from its files,
    /// without re-running.
    Report(cli::report::ReportArgs),
    /// Put finished runs (and along-path tables of other tools) side by side: runout, α,
    /// loads and k with their differences from the first run, and fronts, envelopes and loads
    /// on the same axes.
    Compare(cli::compare::CompareArgs),
    /// Many runs of one scenario with its unknowns varied: plan, run (locally, or one Slurm
    /// task a member), and reduce to distributions and exceedance probabilities.
    Ensemble(cli::ensemble::EnsembleArgs),
    /// The least value of a key (a structure's height) for which a result stays within a
    /// limit, by bisection, alone or over an ensemble.
    Size(cli::size::SizeArgs),
    /// Sample a DEM along a flow path: the profile z(s) as CSV, and optionally a plot.
    Profile(cli::profile::ProfileArgs),
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Run(args) => cli::run::run(args),
        Command::Resume(args) => cli::run::resume(args),
        Command::Bench(args) => cli::bench::bench(args),
        Command::Converge(args) => cli::converge::converge(args),
        Command::Validate(args) => cli::validate::validate(args),
        Command::Report(args) => cli::report::report(args),
        Command::Compare(args) => cli::compare::compare(args),
        Command::Profile(args) => cli::profile::profile(args),
        Command::Ensemble(args) => cli::ensemble::ensemble(args),
        Command::Size(args) => cli::size::run(args),
    };
    cli::exit::exit_code(result)
}
