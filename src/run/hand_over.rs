//! A hand-over run: the depth-averaged approach over the whole path into `approach/`, then
//! the slice of the kept part into the run directory itself, fed at the kept start by the
//! hydrograph the approach recorded there (its `approach/hydrographs.csv`, read back as any
//! hydrograph file is, so that the slice's resolved scenario names and hashes it).
//!
//! The slice starts at the last output time before the flow reached the hand-over station:
//! its clock is the approach's less that time ([`HandOverDerived::slice_start_s`]), and it does
//! not step an empty domain while the approach travels. `measure::cut`'s checks apply to it
//! as to any run on a cut profile fed by an inlet.

use std::path::{Path, PathBuf};

use super::depth_averaged::DepthAveragedOutcome;
use super::{RunError, directory};
use crate::math::Real;
use crate::output::depth_averaged::HYDROGRAPHS;
use crate::output::summary::Status;
use crate::scenario::hydrograph::HydrographReader;
use crate::scenario::scene::{
    APPROACH_DIR, DepthAveragedScene, HandOverDerived, approach_scenario, hand_over_s,
    slice_scenario,
};
use crate::scenario::schema::HAND_OVER_STATION;
use crate::scenario::{Override, Scenario, ScenarioError, Scene};

/// A hand-over ready to run: the approach's scene, and what makes the slice's once the
/// approach has run.
#[derive(Debug)]
pub struct HandOver {
    /// The depth-averaged approach over the whole profile.
    pub approach: Box<DepthAveragedScene>,
    /// The slice, to be built from the approach's hydrograph.
    pub slice: HandOverSlice,
}

/// The slice of a hand-over, before the approach has run.
#[derive(Debug)]
pub struct HandOverSlice {
    /// The hand-over's scenario, as loaded (files by absolute paths).
    scenario: Scenario,
    source: PathBuf,
    overrides: Vec<Override>,
    /// The whole profile's chainage range (m), as the approach ran on it.
    approach_m: [Real; 2],
}

/// Why a hand-over has no slice to run.
#[derive(Clone, Debug, PartialEq)]
pub enum NoSlice {
    /// The approach stopped before its end (failed or interrupted): the hand-over stops with
    /// it.
    ApproachStopped(Status),
    /// The approach's flow never reached the hand-over station: nothing enters the slice.
    NotReached {
        /// The station's chainage (m).
        station_s_m: Real,
        /// The approach's runout (m).
        runout_s_m: Real,
        /// The approach's end time (s).
        end_time_s: Real,
    },
}

impl std::fmt::Display for NoSlice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ApproachStopped(status) => {
                write!(f, "the approach ended {status}, so the slice was not run")
            }
            Self::NotReached {
                station_s_m,
                runout_s_m,
                end_time_s,
            } => write!(
                f,
                "the approach's flow did not reach the hand-over at s = {station_s_m} m by t = {end_time_s} s (its runout is s = {runout_s_m:.2} m): nothing reaches the kept part, so the structures there are not loaded and the slice was not run"
            ),
        }
    }
}

impl HandOver {
    /// Builds the approach of the hand-over `scenario` (validated, its model the hand-over)
    /// and checks that every release lies upstream of the hand-over station. `source` names
    /// the scenario in messages.
    pub fn build(
        scenario: Scenario,
        source: &Path,
        overrides: &[Override],
    ) -> Result<Self, ScenarioError> {
        let invalid = |message: String| ScenarioError::Invalid {
            path: source.to_path_buf(),
            message,
        };
        let approach = approach_scenario(&scenario);
        approach
            .validate()
            .map_err(|m| invalid(format!("the hand-over's depth-averaged approach: {m}")))?;
        let mut approach = DepthAveragedScene::build(approach, source)?;
        approach.overrides = overrides.to_vec();
        let s = hand_over_s(&scenario);
        let (s0, s1) = approach.profile.s_range();
        if !(s > s0 && s < s1) {
            return Err(invalid(format!(
                "terrain.keep starts at s = {} m, which puts the hand-over at s = {s} m: it must lie inside the profile, s = {s0} to {s1} m, past its start",
                s - scenario.numerics.as_ref().map_or(0.0, |n| n.dx)
            )));
        }
        for (k, r) in approach.scenario.releases.iter().enumerate() {
            if r.s_end > s {
                return Err(invalid(format!(
                    "release[{}] reaches s = {:.2} m, past the hand-over at s = {s} m (terrain.keep's start plus numerics.dx): a hand-over starts every release upstream of the kept part; keep less of the profile, or run the slice alone (model = \"slice\")",
                    k + 1,
                    r.s_end
                )));
            }
        }
        Ok(Self {
            slice: HandOverSlice {
                scenario,
                source: source.to_path_buf(),
                overrides: overrides.to_vec(),
                approach_m: [s0, s1],
            },
            approach: Box::new(approach),
        })
    }
}

/// The approach's run directory inside the hand-over's run directory `dir`.
pub fn approach_dir(dir: &Path) -> PathBuf {
    dir.join(APPROACH_DIR)
}

/// Claims `dir` for a hand-over: as for one run (refused when it holds files, unless
/// `force`), and with `force` its `approach/` is cleared the same way, so that no file of an
/// earlier hand-over is left beside the new one.
pub fn claim_hand_over(dir: &Path, force: bool) -> Result<(), RunError> {
    let approach = approach_dir(dir);
    if force && std::fs::symlink_metadata(&approach).is_ok_and(|m| m.is_dir()) {
        directory::claim(&approach, true)?;
        if std::fs::read_dir(&approach).is_ok_and(|mut d| d.next().is_none()) {
            std::fs::remove_dir(&approach).map_err(crate::output::OutputError::at(&approach))?;
        }
    }
    directory::claim(dir, force)
}

impl HandOverSlice {
    /// The names of the scenario's structures, in its order.
    pub fn structure_names(&self) -> Vec<String> {
        self.scenario
            .structures
            .iter()
            .enumerate()
            .map(|(k, s)| {
                s.name
                    .clone()
                    .unwrap_or_else(|| format!("structure {}", k + 1))
            })
            .collect()
    }

    /// The slice's scene, fed by the hydrograph the approach wrote into `approach_dir`; or why
    /// there is none.
    pub fn scene(
        &self,
        approach: &DepthAveragedOutcome,
        approach_dir: &Path,
    ) -> Result<Result<Scene, NoSlice>, ScenarioError> {
        self.scene_after(&approach.summary, approach_dir)
    }

    /// [`HandOverSlice::scene`] from the approach's summary `a` alone, as `talus resume` reads
    /// it back from `approach/summary.json`.
    pub fn scene_after(
        &self,
        a: &crate::output::depth_averaged::DepthAveragedSummary,
        approach_dir: &Path,
    ) -> Result<Result<Scene, NoSlice>, ScenarioError> {
        if a.status != Status::Completed {
            return Ok(Err(NoSlice::ApproachStopped(a.status)));
        }
        let station = hand_over_s(&self.scenario);
        let file = std::fs::canonicalize(approach_dir)
            .map_err(|e| ScenarioError::Invalid {
                path: self.source.clone(),
                message: format!("the approach's directory {}: {e}", approach_dir.display()),
            })?
            .join(HYDROGRAPHS);
        let hydrograph = HydrographReader::read(&file, Some(HAND_OVER_STATION)).map_err(|e| {
            ScenarioError::Invalid {
                path: self.source.clone(),
                message: format!("the approach's hydrograph: {e}"),
            }
        })?;
        let Some(first) = hydrograph.depth.iter().position(|h| *h > 0.0) else {
            return Ok(Err(NoSlice::NotReached {
                station_s_m: station,
                runout_s_m: a.runout.runout_s_m,
                end_time_s: a.end_time_s,
            }));
        };
        let start = hydrograph.t[first.saturating_sub(1)];
        let arrival = hydrograph.t[first];
        let scenario = slice_scenario(&self.scenario, &file, start);
        scenario.validate().map_err(|m| ScenarioError::Invalid {
            path: self.source.clone(),
            message: format!("the hand-over's slice: {m}"),
        })?;
        let mut scene = Scene::build(scenario, &self.source)?;
        scene.overrides = self.overrides.clone();
        let kept = scene
            .derived
            .terrain_cut
            .map_or(self.approach_m, |c| c.kept_m);
        scene.derived.hand_over = Some(HandOverDerived {
            approach_dir: APPROACH_DIR.to_string(),
            approach_m: self.approach_m,
            slice_m: kept,
            station_s_m: station,
            slice_start_s: start,
            arrival_s: arrival,
            approach_status: a.status.to_string(),
            approach_stop_reason: a.stop_reason.clone(),
            approach_runout_s_m: a.runout.runout_s_m,
        });
        Ok(Ok(scene))
    }
}

/// A finished (or stopped) hand-over.
#[derive(Debug)]
pub struct HandOverOutcome {
    /// The approach, as written into `approach/`.
    pub approach: DepthAveragedOutcome,
    /// The slice, as written into the run directory; or why none ran.
    pub slice: Result<super::RunOutcome, NoSlice>,
}

/// Runs the hand-over `plan` into `options.out_dir` quietly: the approach into its
/// `approach/`, then the slice. `options.force` applies to the run directory as a whole
/// ([`claim_hand_over`]).
pub fn run_hand_over(
    plan: HandOver,
    options: &super::RunOptions,
) -> Result<HandOverOutcome, RunError> {
    claim_hand_over(&options.out_dir, options.force)?;
    let dir = approach_dir(&options.out_dir);
    let HandOver { approach, slice } = plan;
    let approach_options = super::RunOptions {
        out_dir: dir.clone(),
        force: false,
        ..options.clone()
    };
    let approach = super::run_depth_averaged(*approach, &approach_options, &mut |_, _| {})?;
    let slice = match slice.scene(&approach, &dir)? {
        Ok(scene) => {
            let slice_options = super::RunOptions {
                force: true,
                ..options.clone()
            };
            Ok(super::run_scene(scene, &slice_options, &mut |_, _| {})?)
        }
        Err(no) => Err(no),
    };
    Ok(HandOverOutcome { approach, slice })
}
