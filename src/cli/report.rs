//! `talus report`: the plots and the HTML report of a finished run, drawn again from its
//! files.

use std::path::PathBuf;

use super::exit::CliError;

/// Arguments of `talus report`.
#[derive(clap::Args)]
pub struct ReportArgs {
    /// The run directory, as `talus run` wrote it: summary.json, scenario.resolved.toml, the
    /// CSV files and the snapshots.
    pub run_dir: PathBuf,
}

/// Draws the plots into `<run_dir>/plots` and writes `<run_dir>/report.html`.
pub fn report(args: ReportArgs) -> Result<(), CliError> {
    let run_dir = args.run_dir;
    let files = talus::output::report::write(&run_dir)
        .map_err(|e| CliError::from(e).context(format!("report of {}", run_dir.display())))?;
    eprintln!(
        "report: {} ({} plots in {})",
        files.html.display(),
        files.plots.len(),
        run_dir.join("plots").display()
    );
    Ok(())
}
