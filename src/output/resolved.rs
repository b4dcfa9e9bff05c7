//! `scenario.resolved.toml`: the scenario as run, every default filled in, as TOML that
//! `talus run` accepts again from anywhere. Its header (comments) names the scenario file, the
//! keys set on the command line and every input file with its SHA-256; its file paths are
//! relative to the run directory, so that a run directory moved together with its inputs (a
//! project folder archived whole) runs again as it is.

use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::OutputError;
use crate::scenario::inputs::sha256_hex;
use crate::scenario::{Input, Override, Scenario};

/// The file's name in the run directory.
pub const FILE: &str = "scenario.resolved.toml";

/// Where a scenario as run came from, beside its keys.
#[derive(Clone, Copy, Debug)]
pub struct Origin<'a> {
    /// The scenario file, as the run named it.
    pub source: &'a Path,
    /// The keys set on the command line, in order.
    pub overrides: &'a [Override],
    /// The files it reads, with their SHA-256.
    pub inputs: &'a [Input],
}

/// An input file of a run, as its resolved scenario and its summary record it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    /// Its key in the scenario (`terrain.dem`, `release[1].polygon`).
    pub key: String,
    /// The file as the resolved scenario names it: relative to the run directory, unless the
    /// two share no folder but the root (then absolute).
    pub path: String,
    /// SHA-256 of its bytes (hex).
    pub sha256: String,
}

/// The resolved scenario of a run directory.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// The text of the file.
    pub text: String,
    /// SHA-256 of the text (hex): `sha256sum scenario.resolved.toml` checks which scenario
    /// made a result.
    pub sha256: String,
    /// Its input files.
    pub inputs: Vec<InputFile>,
}

impl Resolved {
    /// The resolved `scenario` (its files named by absolute paths, as `Scenario::load` leaves
    /// them) for the run directory `dir`, which exists.
    pub fn new(scenario: &Scenario, origin: Origin, dir: &Path) -> Result<Self, OutputError> {
        let dir = std::fs::canonicalize(dir).map_err(OutputError::at(dir))?;
        let mut scenario = scenario.clone();
        for (_, file) in scenario.files_mut() {
            *file = relative_to(file, &dir);
        }
        let body = toml::to_string_pretty(&scenario)
            .map_err(|e| std::io::Error::other(e.to_string()))
            .map_err(OutputError::at(&dir.join(FILE)))?;
        let inputs: Vec<InputFile> = origin
            .inputs
            .iter()
            .map(|i| InputFile {
                key: i.key.clone(),
                path: relative_to(&i.path, &dir).display().to_string(),
                sha256: i.sha256.clone(),
            })
            .collect();
        let text = format!("{}{body}", header(origin, &inputs));
        Ok(Self {
            sha256: sha256_hex(text.as_bytes()),
            text,
            inputs,
        })
    }

    /// Writes it as `scenario.resolved.toml` into the run directory `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        super::atomic::write(&dir.join(FILE), &self.text)
    }
}

/// The comment lines above the scenario: where it came from, what was set, its inputs.
fn header(origin: Origin, inputs: &[InputFile]) -> String {
    let mut lines = vec![format!(
        "The scenario as run: {}, with every default filled in.",
        origin.source.display()
    )];
    if !origin.overrides.is_empty() {
        lines.push(
            "Keys set on the command line, in this order (the values below include them):".into(),
        );
        lines.extend(origin.overrides.iter().map(|o| format!("  {o}")));
    }
    if !inputs.is_empty() {
        lines.push(
            "Input files, relative to this file's folder, with their SHA-256; in the run directory"
                .into(),
        );
        lines.push(format!("  sed -n 's/^# sha256 //p' {FILE} | sha256sum -c"));
        lines.push("checks them:".into());
        lines.extend(
            inputs
                .iter()
                .map(|i| format!("sha256 {}  {}", i.sha256, i.path)),
        );
    }
    lines.push("Units: SI (m, s, kg, Pa); angles in degrees. See docs/scenario.md.".into());
    lines
        .iter()
        // A line break in a name would end the comment.
        .map(|l| format!("# {}\n", l.replace(['\n', '\r'], " ")))
        .collect()
}

/// `file` relative to the folder `dir` (both absolute), when they share a folder below the
/// root; otherwise `file` as it is.
fn relative_to(file: &Path, dir: &Path) -> PathBuf {
    let file_abs = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf());
    let (f, d): (Vec<Component>, Vec<Component>) =
        (file_abs.components().collect(), dir.components().collect());
    let common = f.iter().zip(&d).take_while(|(a, b)| a == b).count();
    let shares_a_folder = f[..common]
        .iter()
        .any(|c| matches!(c, Component::Normal(_)));
    if !file_abs.is_absolute() || !shares_a_folder {
        return file.to_path_buf();
    }
    let mut relative = PathBuf::new();
    for _ in common..d.len() {
        relative.push("..");
    }
    for c in &f[common..] {
        relative.push(c);
    }
    relative
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_named_from_the_run_directory_when_they_share_a_folder() {
        let tmp = tempfile::tempdir().unwrap();
        let root = std::fs::canonicalize(tmp.path()).unwrap();
        let (dem, run) = (root.join("terrain/dem.asc"), root.join("runs/a"));
        std::fs::create_dir_all(dem.parent().unwrap()).unwrap();
        std::fs::create_dir_all(&run).unwrap();
        std::fs::write(&dem, "x").unwrap();
        assert_eq!(relative_to(&dem, &run), Path::new("../../terrain/dem.asc"));
        assert_eq!(relative_to(&dem, &root), Path::new("terrain/dem.asc"));
        // Sharing only the root: kept absolute.
        assert_eq!(relative_to(&dem, Path::new("/")), dem);
    }
}
