//! The exit code of a subcommand's result: the one place that says which failure exits with
//! which code.
//!
//! - 0: done.
//! - 1: the run stopped with a diagnosis, or a validation result left its band.
//! - 2: bad input (scenario, terrain, flags). Flags that clap rejects exit 2 from clap itself.
//! - 3: an output could not be written.
//! - 130 ([`INTERRUPTED`]): the run was interrupted (SIGINT, as Ctrl-C sends, or SIGTERM); it
//!   stopped after the step in progress and wrote everything a normal end writes, with
//!   `summary.json` saying `"status": "interrupted"`. A second signal exits at once, with the
//!   same code.
//!
//! Each library error type maps to one of these in a `From` impl below, so that a subcommand
//! only writes `?`. The codes of a few errors are not what their names suggest; they are kept
//! as scripts have seen them, and said where they are.

use std::fmt::Display;
use std::process::ExitCode;

use talus::bench::BenchError;
use talus::converge::ConvergeError;
use talus::output::OutputError;
use talus::output::report::ReportError;
use talus::run::RunError;
use talus::scenario::ScenarioError;
use talus::terrain::TerrainError;
use talus::validate::ValidateError;

/// The exit code of an interrupted run: 128 + SIGINT's number, what a shell reports for a
/// process that Ctrl-C ended, and also used for SIGTERM, so that a script sees one code for a
/// run that was stopped from outside and kept its results.
pub const INTERRUPTED: u8 = 130;

/// Why a subcommand did not end with exit code 0, and its message.
#[derive(Debug)]
pub enum CliError {
    /// The run stopped with a diagnosis, or a validation result left its band: exit 1.
    Stopped(anyhow::Error),
    /// Bad input: exit 2.
    Input(anyhow::Error),
    /// An output could not be written: exit 3.
    Output(anyhow::Error),
    /// The run was interrupted and wrote its results: exit [`INTERRUPTED`].
    Interrupted(anyhow::Error),
}

impl CliError {
    /// The same failure, its message preceded by `context` (`context: message`).
    pub fn context<C: Display + Send + Sync + 'static>(self, context: C) -> Self {
        match self {
            Self::Stopped(e) => Self::Stopped(e.context(context)),
            Self::Input(e) => Self::Input(e.context(context)),
            Self::Output(e) => Self::Output(e.context(context)),
            Self::Interrupted(e) => Self::Interrupted(e.context(context)),
        }
    }

    /// The process exit code.
    fn code(&self) -> u8 {
        match self {
            Self::Stopped(_) => 1,
            Self::Input(_) => 2,
            Self::Output(_) => 3,
            Self::Interrupted(_) => INTERRUPTED,
        }
    }

    /// The error, with its context.
    fn error(&self) -> &anyhow::Error {
        match self {
            Self::Stopped(e) | Self::Input(e) | Self::Output(e) | Self::Interrupted(e) => e,
        }
    }
}

/// Prints the failure of `result`, if any, as `error: …` on stderr and returns its exit code.
pub fn exit_code(result: Result<(), CliError>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `{:#}` prints the context chain; the library errors carry their cause in their
            // own message and have no source, so nothing is said twice.
            eprintln!("error: {:#}", e.error());
            ExitCode::from(e.code())
        }
    }
}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        Self::Input(e.into())
    }
}

impl From<TerrainError> for CliError {
    fn from(e: TerrainError) -> Self {
        Self::Input(e.into())
    }
}

impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        Self::Output(e.into())
    }
}

impl From<RunError> for CliError {
    fn from(e: RunError) -> Self {
        match e {
            // A run directory in use is a choice of the user's, like the scenario.
            // So is the run to resume (a missing, damaged or changed checkpoint or scenario).
            RunError::Scenario(_) | RunError::NotEmpty { .. } | RunError::Checkpoint(_) => {
                Self::Input(e.into())
            }
            // A thread pool that cannot start is not an output, but has always exited 3.
            RunError::Output(_) | RunError::Threads { .. } => Self::Output(e.into()),
        }
    }
}

impl From<ReportError> for CliError {
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::Read { .. }
            | ReportError::Malformed { .. }
            | ReportError::Summary { .. } => Self::Input(e.into()),
            ReportError::Output(_) => Self::Output(e.into()),
        }
    }
}

impl From<talus::compare::CompareError> for CliError {
    fn from(e: talus::compare::CompareError) -> Self {
        use talus::compare::CompareError as E;
        match e {
            E::Run(r) => Self::from(r),
            E::AlongPath { .. } | E::TooFew(_) => Self::Input(e.into()),
            E::Output(_) => Self::Output(e.into()),
        }
    }
}

impl From<ConvergeError> for CliError {
    fn from(e: ConvergeError) -> Self {
        match e {
            ConvergeError::Scenario(_)
            | ConvergeError::Option { .. }
            | ConvergeError::Before { .. } => Self::Input(e.into()),
            // An unwritable study file has always exited 1 with the failed runs, not 3.
            ConvergeError::Run { .. } | ConvergeError::Output(_) => Self::Stopped(e.into()),
        }
    }
}

impl From<ValidateError> for CliError {
    fn from(e: ValidateError) -> Self {
        match e {
            // Every failure to make the report has always exited 3, an unknown `--case` and
            // a case that could not run included (tests/cli.rs expects it).
            ValidateError::Case { .. }
            | ValidateError::UnknownCase { .. }
            | ValidateError::Output(_) => Self::Output(e.into()),
        }
    }
}

impl From<BenchError> for CliError {
    fn from(e: BenchError) -> Self {
        Self::Stopped(e.into())
    }
}
