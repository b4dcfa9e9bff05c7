//! The plots and the HTML report of a run, made from the files of its run directory alone,
//! so that `talus report RUN_DIR` rebuilds them without re-running.
//!
//! Reads `summary.json` (through [`Summary`], the type that wrote it), `scenario.resolved.toml`,
//! `timeseries.csv`, `structures.csv`, `face_pressure.csv`, `probes.csv`, `dead_zones.csv`,
//! `velocity_profiles.csv`, `envelopes.csv` and the particle snapshots; writes `plots/*.svg`,
//! `plots/*.png` and `report.html` (self-contained: the plots are inlined as PNG).
//!
//! Its parts: `table`, the CSV tables as read back ([`Table`]); `snapshots`, the particle
//! snapshots and the scene's walls; `plots`, the charts; `html`, the page.

mod depth_averaged;
mod html;
mod plots;
mod snapshots;
mod table;

use std::path::{Path, PathBuf};

pub use self::html::SECTIONS;
pub(crate) use self::html::{esc as escape, figure as figure_html, num as number};
pub use self::table::Table;
use super::OutputError;
use super::summary::Summary;

/// Why a report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file of the run is missing or unreadable.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A file of the run does not hold what talus writes there.
    #[error("{path}, line {line}: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The line (from 1; 0 for the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// `summary.json` does not hold the summary this talus writes (a field missing, unknown
    /// or of another type, or not JSON).
    #[error("{path}, line {line}, column {column}: {message}")]
    Summary {
        /// The file.
        path: PathBuf,
        /// Where serde stopped: line (from 1) …
        line: usize,
        /// … and column (from 1).
        column: usize,
        /// Serde's message.
        message: String,
    },
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// What `write` made.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportFiles {
    /// The HTML report.
    pub html: PathBuf,
    /// The plots, each as `.svg` and `.png` (stems).
    pub plots: Vec<PathBuf>,
}

/// Makes the plots and `report.html` of the run in `dir`.
pub fn write(dir: &Path) -> Result<ReportFiles, ReportError> {
    let text = read_text(&dir.join("summary.json"))?;
    if crate::output::depth_averaged::is_depth_averaged(&text) {
        return depth_averaged::write(dir, &text);
    }
    let summary = read_summary(&dir.join("summary.json"))?;
    let resolved_path = dir.join("scenario.resolved.toml");
    let resolved = read_text(&resolved_path)?;
    let tables = plots::Tables::read(dir)?;
    let plots = plots::plots(dir, &resolved_path, &tables, &summary.structures)?;
    let (files, figures) = write_plots(dir, plots)?;
    let html = html::html(&summary, &resolved, &figures, tables.probes.as_ref());
    let html_path = dir.join("report.html");
    super::atomic::write(&html_path, html)?;
    Ok(ReportFiles {
        html: html_path,
        plots: files,
    })
}

/// Writes each plot into `dir/plots/` as SVG and PNG; returns their stems and their figures
/// for the page, in order.
fn write_plots(dir: &Path, plots: Vec<plots::Plot>) -> Result<(Vec<PathBuf>, String), ReportError> {
    let plots_dir = dir.join("plots");
    std::fs::create_dir_all(&plots_dir).map_err(OutputError::at(&plots_dir))?;
    let mut files = Vec::new();
    let mut figures = String::new();
    for plot in plots {
        let path = plots_dir.join(&plot.stem);
        plot.chart.write(&path)?;
        let png = std::fs::read(path.with_extension("png")).map_err(|e| ReportError::Read {
            path: path.with_extension("png"),
            message: e.to_string(),
        })?;
        figures.push_str(&html::figure(&plot.stem, &plot.caption, &png));
        figures.push('\n');
        files.push(path);
    }
    Ok((files, figures))
}

/// Reads `summary.json`; an error names the file and where serde stopped.
pub(crate) fn read_summary(path: &Path) -> Result<Summary, ReportError> {
    let text = read_text(path)?;
    Summary::from_json(&text).map_err(|e| {
        let message = e.to_string();
        let place = format!(" at line {} column {}", e.line(), e.column());
        ReportError::Summary {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: message.strip_suffix(&place).unwrap_or(&message).to_string(),
        }
    })
}

/// A file of the run as text.
pub(super) fn read_text(path: &Path) -> Result<String, ReportError> {
    std::fs::read_to_string(path).map_err(|e| ReportError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::{ReportError, write};
    use crate::output::summary::tests::{sample, written};

    /// A run directory holding `summary` (as text) and a resolved scenario.
    fn run_dir(summary: &str) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("summary.json"), summary).unwrap();
        std::fs::write(
            dir.path().join("scenario.resolved.toml"),
            "title = \"A flume\"\n",
        )
        .unwrap();
        dir
    }

    #[test]
    fn the_report_shows_what_the_summary_holds() {
        let dir = run_dir(&written(&sample()));
        let files = write(dir.path()).unwrap();
        let html = std::fs::read_to_string(files.html).unwrap();
        for shown in [
            "<title>talus report: A flume</title>",
            "Status: <b>failed</b> (stopped by a guard: a particle left)",
            "<h3>weir</h3>",
            "<td>1.7</td>",
            "The dead zone reached the probe",
            "<th>viscous</th><td>–</td>",
            "<th>error</th><td>a particle left</td>",
            "Profile from the DEM: <table><tr><th>dem</th><td>terrain/dem.asc</td>",
        ] {
            assert!(html.contains(shown), "the report lacks {shown}");
        }
    }

    /// Every field name of a JSON value, nested ones included.
    fn keys(v: &serde_json::Value, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    out.push(k.clone());
                    keys(v, out);
                }
            }
            serde_json::Value::Array(a) => a.iter().for_each(|v| keys(v, out)),
            _ => {}
        }
    }

    #[test]
    fn the_answers_come_first_in_words_without_field_names() {
        let summary = sample();
        let text = written(&summary);
        let dir = run_dir(&text);
        let html = std::fs::read_to_string(write(dir.path()).unwrap().html).unwrap();
        let start = html.find("<h2>Answers</h2>").expect("an answers section");
        assert!(
            html[..start].matches("<h2>").count() == 0,
            "the answers are the first section"
        );
        let end = start + 5 + html[start + 5..].find("<h2>").unwrap();
        let answers = &html[start..end];
        let mut names = Vec::new();
        keys(&serde_json::from_str(&text).unwrap(), &mut names);
        // Names of more than one word (`runout_s_m`, `k_peak`): a one-word name such as
        // `name` or `status` is an ordinary word of the text.
        for name in names.iter().filter(|n| n.contains('_')) {
            assert!(
                !answers.contains(name.as_str()),
                "the answers show `{name}`"
            );
        }
        let design = &summary.structures[0].assessment.as_ref().unwrap().design;
        for shown in [
            "<b>weir</b> (0.01 m high at s = 1.6 m)".to_string(),
            format!(
                "design pressure {} kPa",
                super::html::num(design.pressure_pa / 1000.0)
            ),
            "the flow overtops it by 0.002 m".into(),
            "The flow is subcritical".into(),
            "The run did not reach its end condition".into(),
        ] {
            assert!(
                answers.contains(&shown),
                "the answers lack {shown}: {answers}"
            );
        }
    }

    #[test]
    fn an_interrupted_run_is_reported_as_one() {
        let mut summary = sample();
        summary.status = crate::output::summary::Status::Interrupted;
        summary.stop_reason = "interrupted at t = 3 s".into();
        summary.error = None;
        let dir = run_dir(&written(&summary));
        let html = std::fs::read_to_string(write(dir.path()).unwrap().html).unwrap();
        assert!(html.contains("Status: <b>interrupted</b> (interrupted at t = 3 s)"));
        assert!(html.contains("The run was interrupted at t = 3.0000 s, before its end condition"));
        // A finished run carries no such warning.
        let finished = run_dir(&written(&sample()));
        let html = std::fs::read_to_string(write(finished.path()).unwrap().html).unwrap();
        assert!(!html.contains("was interrupted"));
    }

    #[test]
    fn a_summary_with_a_renamed_field_is_an_error_naming_the_file_and_place() {
        let text = written(&sample()).replacen("\"stop_reason\":", "\"reason\":", 1);
        let line = 1 + text.lines().position(|l| l.contains("\"reason\"")).unwrap();
        let dir = run_dir(&text);
        let e = write(dir.path()).unwrap_err();
        match &e {
            ReportError::Summary {
                path,
                line: l,
                column,
                message,
            } => {
                assert!(path.ends_with("summary.json"));
                assert_eq!(*l, line);
                assert!(*column > 0);
                assert!(message.starts_with("unknown field `reason`"), "{message}");
            }
            other => panic!("expected a summary error, got {other:?}"),
        }
        let shown = e.to_string();
        assert!(
            shown.contains(&format!("summary.json, line {line}, column ")),
            "{shown}"
        );
        assert!(!dir.path().join("report.html").exists());
    }

    #[test]
    fn a_summary_missing_a_field_is_an_error_not_a_blank() {
        let text: String = written(&sample())
            .lines()
            .filter(|l| !l.contains("\"title\""))
            .collect::<Vec<_>>()
            .join("\n");
        let dir = run_dir(&text);
        let e = write(dir.path()).unwrap_err();
        assert!(
            matches!(&e, ReportError::Summary { message, .. } if message == "missing field `title`"),
            "{e}"
        );
    }
}
