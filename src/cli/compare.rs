//! `talus compare`: finished runs, and along-path tables of other tools, side by side.

use std::path::PathBuf;

use talus::compare::AlongPath;

use super::exit::CliError;

/// Arguments of `talus compare`.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// Run directories, as `talus run` wrote them; the first is the reference of every
    /// difference.
    pub runs: Vec<PathBuf>,
    /// An along-path table of another tool to draw and tabulate beside the runs: `LABEL=PATH`
    /// of a CSV with `s_m` and any of `max_pressure_kpa`, `max_depth_m`, `max_mean_speed_m_s`
    /// (repeatable).
    #[arg(long, value_parser = parse_along)]
    pub along_path: Vec<AlongPath>,
    /// Output directory.
    #[arg(short, long, default_value = "runs/compare")]
    pub out: PathBuf,
}

/// A clap value parser: `LABEL=PATH`.
fn parse_along(value: &str) -> Result<AlongPath, String> {
    let (label, path) = value
        .split_once('=')
        .filter(|(l, p)| !l.is_empty() && !p.is_empty())
        .ok_or("expected LABEL=PATH of an along-path CSV")?;
    Ok(AlongPath {
        label: label.to_string(),
        csv: PathBuf::from(path),
    })
}

/// Writes the comparison and prints its table.
pub fn compare(args: CompareArgs) -> Result<(), CliError> {
    let c = talus::compare::compare(&args.runs, &args.along_path, &args.out)
        .map_err(|e| CliError::from(e).context("compare"))?;
    let show = |v: f64| {
        if v.is_finite() {
            format!("{v:.4}")
        } else {
            "–".into()
        }
    };
    eprintln!("run: runout (m), α (°), peak force (kN/m), k; Δ against the first");
    for (label, v) in &c.rows {
        eprintln!(
            "  {label}: {} m, {}°, {} kN/m, k {}; Δ {} m, {}°, {} kN/m, {}",
            show(v[0]),
            show(v[1]),
            show(v[3]),
            show(v[5]),
            show(v[6]),
            show(v[7]),
            show(v[8]),
            show(v[9])
        );
    }
    eprintln!("compare: {}", args.out.display());
    Ok(())
}
