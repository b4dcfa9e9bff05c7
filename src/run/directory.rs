//! The run directory: claimed at the start (created when missing; one that holds files only
//! with `force`, which first removes what an earlier run wrote there), then
//! `scenario.resolved.toml`; particle snapshots as the run goes; `envelopes.csv` and
//! `summary.json` at the end. The measurement tables are written by [`super::observers`], into
//! the same directory.
//!
//! [`WRITTEN`] lists every file a run (and its report) writes there, in one place: `force`
//! removes those and nothing else, so that a user's own file beside them survives. A
//! hand-over's `approach/` is a run directory of its own inside the slice's, claimed by
//! `super::hand_over`.

use std::path::{Path, PathBuf};

use super::RunError;
use crate::measure::envelope::Envelopes;
use crate::output::resolved::{self, InputFile, Origin, Resolved};
use crate::output::summary::Summary;
use crate::output::vtk::SnapshotWriter;
use crate::output::{OutputError, along_path, atomic, envelopes};
use crate::scenario::Scenario;
use crate::sph::Solver;
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;

/// Every file a run and its report write into the run directory, relative to it (`/`
/// between folder and name); `*` stands for any part of one name. The writers name these files
/// where they create them; the test below runs a scene that writes every kind and fails on a
/// file that is not matched here, or an entry that matched nothing.
const WRITTEN: &[&str] = &[
    resolved::FILE,
    "timeseries.csv",
    "structures.csv",
    "face_pressure.csv",
    "probes.csv",
    "dead_zones.csv",
    "crest.csv",
    "velocity_profiles.csv",
    "envelopes.csv",
    "along_path.geojson",
    "summary.json",
    "particles.pvd",
    "checkpoint.bin",
    "snapshots/particles_*.vtp",
    crate::output::depth_averaged::HYDROGRAPHS,
    "snapshots/column_*.csv",
    "report.html",
    "plots/*.png",
    "plots/*.svg",
];

/// A run directory being written.
pub(super) struct RunDirectory {
    path: PathBuf,
    snapshots: Option<SnapshotWriter>,
    /// A snapshot every this many output times (`output.snapshot_every`; 0: none).
    snapshot_every: u32,
    /// Whether the state at the last output time has no snapshot yet.
    snapshot_pending: bool,
    /// `scenario.resolved.toml` as written.
    resolved: Resolved,
}

impl RunDirectory {
    /// Claims the directory (see [`claim`]) and writes the resolved scenario.
    pub fn create(
        path: &Path,
        scenario: &Scenario,
        origin: Origin,
        force: bool,
    ) -> Result<Self, RunError> {
        claim(path, force)?;
        let resolved = Resolved::new(scenario, origin, path)?;
        resolved.write(path)?;
        Self::with_snapshots(path, scenario, resolved, false, || {
            SnapshotWriter::new(path)
        })
        .map_err(RunError::from)
    }

    /// The directory at `path`, its snapshot writer made by `writer` when the scenario asks for
    /// snapshots.
    fn with_snapshots(
        path: &Path,
        scenario: &Scenario,
        resolved: Resolved,
        snapshot_pending: bool,
        writer: impl FnOnce() -> Result<SnapshotWriter, OutputError>,
    ) -> Result<Self, OutputError> {
        let snapshot_every = scenario.output.snapshot_every;
        let snapshots = if snapshot_every > 0 {
            Some(writer()?)
        } else {
            None
        };
        Ok(Self {
            path: path.to_path_buf(),
            snapshots,
            snapshot_every,
            snapshot_pending,
            resolved,
        })
    }

    /// The directory of a run continued from a checkpoint: taken as it is (`resolved`: its
    /// resolved scenario, as checked against the checkpoint), with the
    /// snapshots the checkpoint lists (`snapshots`: time (s) and file of each; `pending`: the
    /// state at the last output time has none) and the files a run writes only at its end
    /// removed, since they describe the stopped run.
    pub fn continued(
        path: &Path,
        scenario: &Scenario,
        resolved: Resolved,
        snapshots: Vec<(crate::math::Real, String)>,
        pending: bool,
    ) -> Result<Self, OutputError> {
        let dir = Self::with_snapshots(path, scenario, resolved, pending, || {
            SnapshotWriter::continued(path, snapshots)
        })?;
        for end in [
            envelopes::FILE,
            along_path::FILE,
            "summary.json",
            "report.html",
        ] {
            dir.remove(end)?;
        }
        Ok(dir)
    }

    /// The snapshots written so far (time (s), file), and whether the state at the last output
    /// time has none yet: what a checkpoint holds of the directory.
    pub fn snapshot_state(&self) -> (Vec<(crate::math::Real, String)>, bool) {
        let entries = self
            .snapshots
            .as_ref()
            .map_or_else(Vec::new, |s| s.entries().to_vec());
        (entries, self.snapshot_pending)
    }

    /// The length of each growing table it holds now (every write to them is flushed).
    pub fn table_lengths(&self) -> Result<crate::output::TableLengths, OutputError> {
        let mut lengths = crate::output::TableLengths::new();
        for name in crate::output::TABLES {
            let path = self.path.join(name);
            match std::fs::metadata(&path) {
                Ok(m) => {
                    lengths.insert(name.to_string(), m.len());
                }
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(OutputError::at(&path)(e)),
            }
        }
        Ok(lengths)
    }

    /// Removes its file `name` if it is there.
    pub fn remove(&self, name: &str) -> Result<(), OutputError> {
        let path = self.path.join(name);
        match std::fs::remove_file(&path) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(OutputError::at(&path)(e)),
        }
    }

    /// SHA-256 of the resolved scenario it holds (hex).
    pub fn scenario_sha256(&self) -> &str {
        &self.resolved.sha256
    }

    /// The input files its resolved scenario lists.
    pub fn inputs(&self) -> &[InputFile] {
        &self.resolved.inputs
    }

    /// Where it is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The snapshot of the start.
    pub fn snapshot_start(&mut self, solver: &Solver) -> Result<(), OutputError> {
        if let Some(s) = self.snapshots.as_mut() {
            s.write(solver)?;
        }
        Ok(())
    }

    /// After output time number `rows`: a snapshot every `snapshot_every` output times, and
    /// of the state a guard stopped at.
    pub fn snapshot_output(
        &mut self,
        solver: &Solver,
        rows: u64,
        failed: bool,
    ) -> Result<(), OutputError> {
        self.snapshot_pending = true;
        if let Some(s) = self.snapshots.as_mut()
            && (failed || rows.is_multiple_of(self.snapshot_every as u64))
        {
            s.write(solver)?;
            self.snapshot_pending = false;
        }
        Ok(())
    }

    /// At the end: the last state is always kept.
    pub fn snapshot_last(&mut self, solver: &Solver) -> Result<(), OutputError> {
        if let Some(s) = self.snapshots.as_mut()
            && self.snapshot_pending
        {
            s.write(solver)?;
        }
        Ok(())
    }

    /// At the end: `envelopes.csv` on `profile`, `along_path.geojson` when `map` places the
    /// path on the map, then `summary.json`.
    pub fn write_end(
        &self,
        envelopes: &Envelopes,
        profile: &Profile,
        map: Option<&MapPath>,
        summary: &Summary,
    ) -> Result<(), OutputError> {
        envelopes::write(&self.path.join(envelopes::FILE), envelopes, profile, map)?;
        if let (Some(map), Some(points)) = (map, &summary.map) {
            along_path::write(
                &self.path.join(along_path::FILE),
                envelopes,
                profile,
                map,
                points,
            )?;
        }
        summary.write(&self.path.join("summary.json"))
    }
}

/// Claims the directory `path` for a run of a model without particle snapshots in VTK (see
/// [`claim`]) and writes the resolved scenario; returns it.
pub(super) fn claim_resolved(
    path: &Path,
    scenario: &Scenario,
    origin: Origin,
    force: bool,
) -> Result<Resolved, RunError> {
    claim(path, force)?;
    let resolved = Resolved::new(scenario, origin, path)?;
    resolved.write(path)?;
    Ok(resolved)
}

/// Whether the directory `path` is free for a run: `true` when it is missing or empty, `false`
/// when it holds files and `force` is set; [`RunError::NotEmpty`] when it holds files and
/// `force` is not. Nothing is changed.
pub(super) fn vacant(path: &Path, force: bool) -> Result<bool, RunError> {
    if !path.exists() {
        return Ok(true);
    }
    let mut entries = entry_names(path)?;
    if entries.is_empty() {
        return Ok(true);
    }
    if !force {
        entries.sort();
        return Err(RunError::NotEmpty {
            dir: path.to_path_buf(),
            entries: entries.len(),
            first: entries.swap_remove(0).to_string_lossy().into_owned(),
        });
    }
    Ok(false)
}

/// Makes `path` ready for one run: created when missing, taken as it is when empty. A directory
/// that holds anything is refused, unless `force`: then every file of [`WRITTEN`] in it (and
/// every temporary of one, left by a process killed while writing) is removed, and the folders
/// of the list that this leaves empty; anything else is kept.
pub(super) fn claim(path: &Path, force: bool) -> Result<(), RunError> {
    std::fs::create_dir_all(path).map_err(OutputError::at(path))?;
    if vacant(path, force)? {
        return Ok(());
    }
    for folder in std::iter::once(None).chain(folders().map(Some)) {
        let dir = folder.map_or_else(|| path.to_path_buf(), |f| path.join(f));
        // A folder of the list, not through a link: a `plots` that links elsewhere is not the
        // run's folder.
        if folder.is_some() && !std::fs::symlink_metadata(&dir).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        for name in entry_names(&dir)? {
            let file = dir.join(&name);
            // A name that is not UTF-8 is none that talus writes.
            let Some(name) = name.to_str() else {
                continue;
            };
            let rel = folder.map_or_else(|| name.to_string(), |f| format!("{f}/{name}"));
            if !file.is_dir() && is_written(&rel) {
                std::fs::remove_file(&file).map_err(OutputError::at(&file))?;
            }
        }
        if folder.is_some() && entry_names(&dir)?.is_empty() {
            std::fs::remove_dir(&dir).map_err(OutputError::at(&dir))?;
        }
    }
    Ok(())
}

/// The names in `dir`.
fn entry_names(dir: &Path) -> Result<Vec<std::ffi::OsString>, OutputError> {
    std::fs::read_dir(dir)
        .and_then(|entries| entries.map(|e| e.map(|e| e.file_name())).collect())
        .map_err(OutputError::at(dir))
}

/// The folders of [`WRITTEN`].
fn folders() -> impl Iterator<Item = &'static str> {
    let mut folders: Vec<&str> = WRITTEN
        .iter()
        .filter_map(|p| p.split_once('/').map(|(folder, _)| folder))
        .collect();
    folders.sort_unstable();
    folders.dedup();
    folders.into_iter()
}

/// Whether the file at `rel` (relative to the run directory, `/` between folder and name) is
/// one a run writes, or the temporary of one.
fn is_written(rel: &str) -> bool {
    let (folder, name) = match rel.rsplit_once('/') {
        Some((folder, name)) => (Some(folder), name),
        None => (None, rel),
    };
    let name = atomic::completed(name).unwrap_or(name);
    let rel = folder.map_or_else(|| name.to_string(), |f| format!("{f}/{name}"));
    WRITTEN.iter().any(|pattern| matches(pattern, &rel))
}

/// Whether `rel` matches `pattern`, whose `*` stands for any part of one name.
fn matches(pattern: &str, rel: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == rel,
        Some((head, tail)) => {
            rel.len() >= head.len() + tail.len()
                && rel.starts_with(head)
                && rel.ends_with(tail)
                && !rel[head.len()..rel.len() - tail.len()].contains('/')
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::{WRITTEN, claim, is_written, matches};
    use crate::output::atomic;
    use crate::run::{RunError, RunOptions, run_scene};
    use crate::scenario::{Scenario, Scene};

    /// Every file under `dir`, relative to it with `/` between folders and name.
    fn files(dir: &Path) -> Vec<String> {
        let mut out = Vec::new();
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_str().unwrap().to_string();
            if path.is_dir() {
                out.extend(files(&path).into_iter().map(|f| format!("{name}/{f}")));
            } else {
                out.push(name);
            }
        }
        out.sort();
        out
    }

    fn touch(dir: &Path, rel: &str) {
        let path = dir.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, "x").unwrap();
    }

    #[test]
    fn every_file_a_run_writes_is_on_the_list_and_force_removes_them_all() {
        let dir = tempfile::tempdir().unwrap();
        let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/every_output.toml");
        let scenario = Scenario::load(&source).unwrap();
        let scene = Scene::build(scenario, &source).unwrap();
        // Stopped halfway, as by Ctrl-C, so that it leaves its checkpoint too (a run that
        // completes removes it); every other file is written at any stop.
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let options = RunOptions {
            out_dir: dir.path().to_path_buf(),
            threads: 1,
            force: false,
            interrupt: Some(stop.clone()),
            checkpoint_every: None,
        };
        let half = 0.5 * scene.scenario.end.time;
        let mut progress = |t: f64, _: f64| {
            if t >= half {
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
            }
        };
        let outcome = run_scene(scene, &options, &mut progress).unwrap();
        assert!(outcome.failure.is_none());
        assert_eq!(
            outcome.summary.status,
            crate::output::summary::Status::Interrupted
        );
        crate::output::report::write(dir.path()).unwrap();
        // And a depth-averaged run, whose files are partly its own.
        let other = tempfile::tempdir().unwrap();
        let source = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/scenes/every_output_depth_averaged.toml");
        let scenario = Scenario::load(&source).unwrap();
        let scene = crate::scenario::scene::DepthAveragedScene::build(scenario, &source).unwrap();
        let options = RunOptions {
            out_dir: other.path().to_path_buf(),
            interrupt: None,
            ..options
        };
        crate::run::run_depth_averaged(scene, &options, &mut |_, _| {}).unwrap();
        crate::output::report::write(other.path()).unwrap();
        let averaged = files(other.path());
        for file in &averaged {
            assert!(is_written(file), "{file} is written but not on WRITTEN");
        }
        claim(other.path(), true).unwrap();
        assert_eq!(files(other.path()), Vec::<String>::new());
        let written = files(dir.path());
        for file in &written {
            assert!(is_written(file), "{file} is written but not on WRITTEN");
            let name = file.rsplit('/').next().unwrap();
            assert_eq!(atomic::completed(name), None, "{file}: a temporary is left");
        }
        for pattern in WRITTEN {
            assert!(
                written.iter().chain(&averaged).any(|f| matches(pattern, f)),
                "{pattern} is on WRITTEN but the scene wrote no such file: {written:?}"
            );
        }
        // Refused as it is; with force, nothing is left, the folders included.
        match claim(dir.path(), false) {
            Err(RunError::NotEmpty {
                dir: d, entries, ..
            }) => {
                assert_eq!(d, dir.path());
                assert_eq!(entries, std::fs::read_dir(dir.path()).unwrap().count());
            }
            other => panic!("expected NotEmpty, got {other:?}"),
        }
        claim(dir.path(), true).unwrap();
        assert_eq!(files(dir.path()), Vec::<String>::new());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn force_keeps_every_file_that_is_not_a_runs() {
        let dir = tempfile::tempdir().unwrap();
        let ours = [
            "summary.json",
            ".summary.json.tmp",
            "probes.csv",
            "snapshots/particles_00007.vtp",
            "snapshots/.particles_00008.vtp.tmp",
            "plots/front.png",
            "plots/.front.svg.tmp",
        ];
        let theirs = [
            "notes.txt",
            "summary.json.bak",
            ".tmp",
            "mine/summary.json",
            "plots/mine.txt",
            "plots/old/front.png",
            "snapshots/particles.vtp.orig",
        ];
        for rel in ours.iter().chain(&theirs) {
            touch(dir.path(), rel);
        }
        let e = claim(dir.path(), false).unwrap_err();
        let shown = e.to_string();
        assert!(
            shown.contains(&dir.path().display().to_string())
                && shown.contains(".summary.json.tmp"),
            "{shown}"
        );
        claim(dir.path(), true).unwrap();
        let mut kept = theirs.map(String::from).to_vec();
        kept.sort();
        assert_eq!(files(dir.path()), kept);
    }

    #[test]
    fn a_pattern_stands_for_one_name_only() {
        assert!(matches(
            "snapshots/particles_*.vtp",
            "snapshots/particles_00003.vtp"
        ));
        assert!(!matches(
            "snapshots/particles_*.vtp",
            "snapshots/particles.vtp"
        ));
        assert!(matches("plots/*.png", "plots/a.png"));
        assert!(!matches("plots/*.png", "plots/old/a.png"));
        assert!(!matches("summary.json", "mine/summary.json"));
        assert!(is_written("plots/.a.png.tmp"));
        assert!(!is_written("mine/.summary.json.tmp"));
    }
}
