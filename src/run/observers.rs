//! What is measured at each output time, and the tables it is written to as the run goes:
//! `timeseries.csv`, `velocity_profiles.csv` here, the structures' tables in
//! [`super::structures`]. Measurement reads the solver; it never changes it.

use serde::{Deserialize, Serialize};

use super::structures::{StructureHistory, StructureObservers};
use crate::math::Real;
use crate::measure::envelope::Envelopes;
use crate::measure::velocity_profile::{ProfileSums, profile_at};
use crate::measure::{FlowRecord, RunoutTracker};
use crate::output::timeseries::TimeseriesWriter;
use crate::output::velocity_profiles::VelocityProfilesWriter;
use crate::output::{OutputError, Tables};
use crate::scenario::Scenario;
use crate::sph::Solver;
use crate::sph::params::DilationGuard;

/// A station and what remains to measure there.
#[derive(Clone, Debug)]
struct StationPlan {
    name: String,
    s: Real,
    times: Vec<Real>,
    next: usize,
    window: Option<[Real; 2]>,
    /// Half the strip's width along x (m).
    half_width: Real,
    sums: ProfileSums,
}

/// What the observers measured so far: what a checkpoint holds of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct ObserversState {
    records: Vec<FlowRecord>,
    tracker: RunoutTracker,
    envelopes: Envelopes,
    structures: StructureHistory,
    /// Each station's next profile time (index) and window sums.
    stations: Vec<(usize, ProfileSums)>,
}

/// Everything measured at each output time, and the files it goes to.
pub(super) struct Observers {
    series: TimeseriesWriter,
    /// The time series, as written.
    pub records: Vec<FlowRecord>,
    /// Runout and largest speed over the run.
    pub tracker: RunoutTracker,
    /// Largest speed and depth along the path over the run.
    pub envelopes: Envelopes,
    /// Loads, approaching flows and dead zones of the structures and end walls.
    pub structures: StructureObservers,
    stations: Vec<StationPlan>,
    profiles: Option<VelocityProfilesWriter>,
    /// `guards.min_fill`, or None with `guards.dilation = "off"`.
    min_fill: Option<Real>,
}

impl Observers {
    /// Creates the tables, with their headers, and starts with nothing measured; or, given
    /// the `state` of a checkpoint, continues the tables and the measurements from it.
    pub fn new(
        solver: &Solver,
        scenario: &Scenario,
        tables: &Tables,
        state: Option<ObserversState>,
    ) -> Result<Self, OutputError> {
        let mut stations = station_plans(scenario, solver.numerics().dx);
        let profiles = if stations.is_empty() {
            None
        } else {
            Some(VelocityProfilesWriter::create(tables)?)
        };
        let series = TimeseriesWriter::create(tables)?;
        let min_fill =
            (scenario.guards.dilation != DilationGuard::Off).then_some(scenario.guards.min_fill);
        let Some(state) = state else {
            return Ok(Self {
                series,
                records: Vec::new(),
                tracker: RunoutTracker::new(),
                // Bins of one kernel support along s.
                envelopes: Envelopes::new(
                    solver,
                    2.0 * solver.numerics().h(),
                    scenario.material.density,
                ),
                structures: StructureObservers::new(
                    solver,
                    scenario,
                    tables,
                    StructureHistory::default(),
                )?,
                stations,
                profiles,
                min_fill,
            });
        };
        for (st, (next, sums)) in stations.iter_mut().zip(state.stations) {
            (st.next, st.sums) = (next, sums);
        }
        Ok(Self {
            series,
            records: state.records,
            tracker: state.tracker,
            envelopes: state.envelopes,
            structures: StructureObservers::new(solver, scenario, tables, state.structures)?,
            stations,
            profiles,
            min_fill,
        })
    }

    /// What they measured so far.
    pub fn state(&self) -> ObserversState {
        ObserversState {
            records: self.records.clone(),
            tracker: self.tracker.clone(),
            envelopes: self.envelopes.clone(),
            structures: self.structures.history.clone(),
            stations: self
                .stations
                .iter()
                .map(|st| (st.next, st.sums.clone()))
                .collect(),
        }
    }

    /// Measures the solver's state (reading it only) and appends the rows.
    pub fn observe(&mut self, solver: &Solver) -> Result<(), OutputError> {
        let mut r = FlowRecord::measure(solver);
        if let Some(min_fill) = self.min_fill {
            r = r.with_fill(&crate::measure::fill::of_solver(solver, min_fill));
        }
        if let Some(prev) = self.records.last()
            && r.time > prev.time
            && r.front.is_finite()
            && prev.front.is_finite()
        {
            r.front_speed = (r.front - prev.front) / (r.time - prev.time);
        }
        self.tracker.observe(&r);
        self.records.push(r);
        self.series.append(&r)?;
        self.envelopes.observe(solver);
        self.structures.observe(solver)?;
        self.observe_stations(solver)
    }

    /// The profiles due at the stations now, and the window sums.
    fn observe_stations(&mut self, solver: &Solver) -> Result<(), OutputError> {
        let t = solver.time();
        for st in &mut self.stations {
            while st.next < st.times.len() && t >= st.times[st.next] - 1e-9 {
                st.next += 1;
                let layers = profile_at(solver, st.s, st.half_width);
                if let Some(w) = self.profiles.as_mut() {
                    w.append(&st.name, st.s, [t, t], &layers)?;
                }
            }
            if let Some([a, b]) = st.window
                && t >= a - 1e-9
                && t <= b + 1e-9
            {
                st.sums.add(solver, st.s, st.half_width);
            }
        }
        Ok(())
    }

    /// Writes the window profiles: at the end of the run.
    pub fn finish(&mut self) -> Result<(), OutputError> {
        for st in &self.stations {
            if let (Some(window), Some(w)) = (st.window, self.profiles.as_mut()) {
                w.append(&st.name, st.s, window, &st.sums.layers())?;
            }
        }
        Ok(())
    }
}

/// The scenario's stations; a strip one spacing `dx` (m) wide either side by default.
fn station_plans(scenario: &Scenario, dx: Real) -> Vec<StationPlan> {
    scenario
        .stations
        .iter()
        .enumerate()
        .map(|(k, st)| StationPlan {
            name: st
                .name
                .clone()
                .unwrap_or_else(|| format!("station {}", k + 1)),
            s: st.s,
            times: st.times.clone(),
            next: 0,
            window: st.window,
            half_width: st.half_width.unwrap_or(dx),
            sums: ProfileSums::default(),
        })
        .collect()
}
