//! What the cases hand to the report (convergence rows, plots) and the report itself:
//! `validation.md` (the table and the figures) and `validation.csv` (every check).

use std::fmt::Write as _;
use std::path::PathBuf;

use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::plot::Chart;
use crate::output::{OutputError, atomic};

impl Validator {
    /// With more than one resolution, the check that the error (`(Δx, |error|)`, coarsest
    /// first) falls strictly as Δx falls.
    pub(super) fn check_falls_with_dx(
        &mut self,
        case: &str,
        quantity: &str,
        errors: &[(Real, Real)],
    ) {
        if errors.len() < 2 {
            return;
        }
        self.checks.push(Check {
            case: case.into(),
            quantity: quantity.into(),
            reference: "convergence".into(),
            result: errors
                .iter()
                .map(|(dx, e)| format!("{:.2} % at Δx = {} mm", 100.0 * e, 1000.0 * dx))
                .collect::<Vec<_>>()
                .join(", "),
            difference: String::new(),
            band: "strictly decreasing".into(),
            pass: Some(errors.windows(2).all(|w| w[1].1 < w[0].1)),
            options: String::new(),
        });
    }

    /// Writes `chart` as `plots/stem` and lists it in the report under `caption`.
    pub(super) fn figure(
        &mut self,
        stem: &str,
        caption: &str,
        chart: &Chart,
    ) -> Result<(), ValidateError> {
        let plots = self.dir.join("plots");
        std::fs::create_dir_all(&plots).map_err(OutputError::at(&plots))?;
        chart.write(&plots.join(stem))?;
        self.figures.push((stem.to_string(), caption.to_string()));
        Ok(())
    }

    /// Writes `validation.md` (made by `command`) and `validation.csv`; returns the former.
    pub(super) fn write_report(&self, command: &str) -> Result<PathBuf, ValidateError> {
        let mut md = String::new();
        let _ = writeln!(
            md,
            "# talus validation report\n\nMade by talus {} with `{command}`. Every run's scenario and outputs are under `runs/`; the plots under `plots/`; every check in `validation.csv`.\n",
            env!("CARGO_PKG_VERSION"),
        );
        let _ = writeln!(
            md,
            "| case | quantity | reference | talus | difference | band | pass | model options |\n|---|---|---|---|---|---|---|---|"
        );
        let mut csv = String::from(
            "# talus validation checks: case, quantity compared, reference (with its source), talus result, difference, band, pass (yes / NO / reported: a trend without a band), model options\ncase,quantity,reference,result,difference,band,pass,options\n",
        );
        for c in &self.checks {
            let pass = match c.pass {
                Some(true) => "yes",
                Some(false) => "NO",
                None => "reported",
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                c.case, c.quantity, c.reference, c.result, c.difference, c.band, pass, c.options
            );
            let q = |s: &str| format!("\"{}\"", s.replace('"', "'"));
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{}",
                q(&c.case),
                q(&c.quantity),
                q(&c.reference),
                q(&c.result),
                q(&c.difference),
                q(&c.band),
                pass,
                q(&c.options)
            );
        }
        md.push('\n');
        if !self.stress_rows.is_empty() {
            let _ = writeln!(md, "## Stress suite\n\n{}", self.stress_table());
        }
        for (stem, caption) in &self.figures {
            let _ = writeln!(md, "![{caption}](plots/{stem}.png)\n");
        }
        let csv_path = self.dir.join("validation.csv");
        atomic::write(&csv_path, csv)?;
        let path = self.dir.join("validation.md");
        atomic::write(&path, md)?;
        Ok(path)
    }
}
