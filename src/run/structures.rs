//! The structures and end walls over a run: their loads (`structures.csv`,
//! `face_pressure.csv`), the approaching flow at each structure's probe (`probes.csv`) and its
//! dead zone (`dead_zones.csv`) at each output time, and what the summary says of them.

use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::measure::column::{ApproachFlow, approach_flow};
use crate::measure::dead_zone::{DeadZone, dead_zone};
use crate::measure::impact::{StructureLoad, structure_loads};
use crate::output::dead_zones::DeadZonesWriter;
use crate::output::face_pressure::FacePressureWriter;
use crate::output::probes::{ProbeSite, ProbesWriter};
use crate::output::structures::StructuresWriter;
use crate::output::summary::{Assessment, StructureSummary};
use crate::output::{OutputError, Tables};
use crate::scenario::Scenario;
use crate::sph::Solver;

/// Near-rest speed of the dead-zone definition when the rheology has no critical speed
/// (m/s): the paper's near-rest layer (Fig. 6).
const DEFAULT_REST_SPEED: Real = 0.05;

/// A structure as the measurements see it.
#[derive(Clone, Debug)]
struct StructurePlan {
    s_face: Real,
    height: Real,
    probe_s: Real,
    load_threshold: Option<Real>,
}

/// The tables of the scenario's structures; none without a structure.
struct StructureTables {
    face_pressure: FacePressureWriter,
    probes: ProbesWriter,
    dead_zones: DeadZonesWriter,
}

/// What is measured on the structures and end walls, and its history.
pub(super) struct StructureObservers {
    /// The walls' names, in owner order: the scenario's structures, then the end walls.
    wall_names: Vec<String>,
    loads: Option<StructuresWriter>,
    plans: Vec<StructurePlan>,
    rest_speed: Real,
    tables: Option<StructureTables>,
    /// What was measured so far.
    pub history: StructureHistory,
}

/// What the structures' observers measured so far, one entry per output time: what a
/// checkpoint holds of them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct StructureHistory {
    /// The loads of every wall owner but the terrain.
    pub loads: Vec<(Real, Vec<StructureLoad>)>,
    /// Each structure's approaching flow.
    probes: Vec<Vec<ApproachFlow>>,
    /// Each structure's dead zone.
    pub dead_zones: Vec<Vec<DeadZone>>,
}

impl StructureObservers {
    /// Creates the tables, with their headers (or continues them), and starts from `history`.
    pub fn new(
        solver: &Solver,
        scenario: &Scenario,
        tables: &Tables,
        history: StructureHistory,
    ) -> Result<Self, OutputError> {
        let wall_names: Vec<String> = solver
            .walls()
            .owners
            .iter()
            .skip(1)
            .map(|o| o.name.clone())
            .collect();
        let loads = if wall_names.is_empty() {
            None
        } else {
            Some(StructuresWriter::create(tables, &wall_names)?)
        };
        let plans: Vec<StructurePlan> = scenario
            .structures
            .iter()
            .map(|st| StructurePlan {
                s_face: st.s,
                height: st.height,
                probe_s: st.s - st.probe_distance.unwrap_or(20.0 * st.height),
                load_threshold: st.load_threshold,
            })
            .collect();
        let rest_speed = scenario
            .measure
            .rest_speed
            .or(scenario.material.rheology.critical_speed())
            .unwrap_or(DEFAULT_REST_SPEED);
        let structure_tables = if plans.is_empty() {
            None
        } else {
            Some(create_tables(tables, &plans, &wall_names, rest_speed)?)
        };
        Ok(Self {
            wall_names,
            loads,
            plans,
            rest_speed,
            tables: structure_tables,
            history,
        })
    }

    /// Measures the loads, approaching flows and dead zones now, and appends their rows.
    pub fn observe(&mut self, solver: &Solver) -> Result<(), OutputError> {
        let t = solver.time();
        if let Some(w) = self.loads.as_mut() {
            let loads = structure_loads(solver);
            w.append(t, &loads)?;
            if let Some(tables) = self.tables.as_mut() {
                tables
                    .face_pressure
                    .append(t, loads.iter().take(self.plans.len()))?;
            }
            self.history.loads.push((t, loads));
        }
        if let Some(tables) = self.tables.as_mut() {
            let flows: Vec<ApproachFlow> = self
                .plans
                .iter()
                .map(|st| approach_flow(solver, st.probe_s))
                .collect();
            tables.probes.append(t, &flows)?;
            self.history.probes.push(flows);
            let zones: Vec<DeadZone> = self
                .plans
                .iter()
                .map(|st| dead_zone(solver, st.s_face, self.rest_speed))
                .collect();
            tables.dead_zones.append(t, &zones)?;
            self.history.dead_zones.push(zones);
        }
        Ok(())
    }

    /// Each wall's load history, with the assessment of each structure of the scenario.
    pub fn summaries(&self) -> Vec<StructureSummary> {
        let history = &self.history.loads;
        self.wall_names
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let force: Vec<(Real, Real)> = history
                    .iter()
                    .map(|(t, l)| (*t, l[k].normal_force))
                    .collect();
                let pmax: Vec<(Real, Real)> = history
                    .iter()
                    .map(|(t, l)| (*t, l[k].max_pressure))
                    .collect();
                let (peak_time_s, peak_force) = peak(&force);
                let (peak_pressure_time_s, peak_pressure) = peak(&pmax);
                let assessment = self.plans.get(k).map(|st| Assess {
                    st,
                    force: &force,
                    pmax: &pmax,
                    peak_pressure,
                    probes: self.history.probes.iter().map(|p| p[k]).collect(),
                    dead: self.history.dead_zones.iter().map(|d| d[k]).collect(),
                    rest_speed: self.rest_speed,
                });
                StructureSummary {
                    name: name.clone(),
                    peak_normal_force_n_per_m: peak_force,
                    peak_time_s,
                    final_normal_force_n_per_m: force.last().map_or(0.0, |s| s.1),
                    impulse_n_s_per_m: force
                        .windows(2)
                        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
                        .sum(),
                    peak_pressure_pa: peak_pressure,
                    peak_pressure_time_s,
                    assessment: assessment.map(Assess::assessment),
                }
            })
            .collect()
    }
}

/// Creates `face_pressure.csv`, `probes.csv` and `dead_zones.csv`.
fn create_tables(
    tables: &Tables,
    plans: &[StructurePlan],
    wall_names: &[String],
    rest_speed: Real,
) -> Result<StructureTables, OutputError> {
    let face_pressure = FacePressureWriter::create(tables)?;
    let sites: Vec<ProbeSite> = plans
        .iter()
        .zip(wall_names)
        .map(|(st, name)| ProbeSite {
            name,
            probe_s: st.probe_s,
            s_face: st.s_face,
        })
        .collect();
    let probes = ProbesWriter::create(tables, &sites)?;
    let faces: Vec<(&str, Real)> = sites.iter().map(|p| (p.name, p.s_face)).collect();
    let dead_zones = DeadZonesWriter::create(tables, rest_speed, &faces)?;
    Ok(StructureTables {
        face_pressure,
        probes,
        dead_zones,
    })
}

/// The largest value of a series and when: (time, value); (0, −∞) for an empty one.
fn peak(series: &[(Real, Real)]) -> (Real, Real) {
    series.iter().copied().fold(
        (0.0, Real::NEG_INFINITY),
        |a, b| if b.1 > a.1 { b } else { a },
    )
}

/// What a structure's assessment is made from: its plan and its histories, one entry per
/// output time.
struct Assess<'a> {
    st: &'a StructurePlan,
    /// Normal force (N/m) and largest face pressure (Pa) over time (s).
    force: &'a [(Real, Real)],
    pmax: &'a [(Real, Real)],
    peak_pressure: Real,
    probes: Vec<ApproachFlow>,
    dead: Vec<DeadZone>,
    rest_speed: Real,
}

impl Assess<'_> {
    fn assessment(self) -> Assessment {
        let st = self.st;
        let (threshold, definition) = match st.load_threshold {
            Some(p) => (p, "structure.load_threshold".to_string()),
            None => (
                0.5 * self.peak_pressure.max(0.0),
                "half the peak of the maximum face pressure (duration at half maximum)".to_string(),
            ),
        };
        let pmax = self.pmax;
        // Loaded output times; each counts for the interval up to the next one.
        let loaded: Vec<usize> = (0..pmax.len())
            .filter(|&i| pmax[i].1 > 0.0 && pmax[i].1 >= threshold)
            .collect();
        let duration = loaded
            .iter()
            .map(|&i| pmax.get(i + 1).map_or(0.0, |n| n.0 - pmax[i].0))
            .sum();
        let flow = self.approach(&loaded);
        let dead = self.dead_zones();
        Assessment {
            s_m: st.s_face,
            height_m: st.height,
            probe_s_m: st.probe_s,
            load_threshold_pa: threshold,
            load_threshold_definition: definition,
            loaded_duration_s: duration,
            loaded_samples: loaded.len(),
            approach_depth_m: flow.depth,
            approach_density_kg_m3: flow.density,
            approach_velocity_m_s: flow.velocity,
            approach_froude: flow.froude,
            rho_v2_pa: flow.rho_v2,
            k_peak: self.peak_pressure / flow.rho_v2,
            k_mean_pressure: flow.mean_force / flow.depth / flow.rho_v2,
            k_momentum_balance: 1.0 + 1.0 / (2.0 * flow.froude * flow.froude),
            k_engineering_range: [1.0, 4.0],
            probe_in_dead_zone: dead.reached_probe,
            dead_zone_max_length_m: dead.max_length,
            dead_zone_max_length_time_s: dead.max_length_time,
            dead_zone_max_height_m: dead.max_height,
            dead_zone_final_length_m: dead.last.length,
            dead_zone_final_height_m: dead.last.height,
            rest_speed_m_s: self.rest_speed,
        }
    }

    /// The approaching flow averaged over the `loaded` output times.
    fn approach(&self, loaded: &[usize]) -> Approach {
        let mean = |f: &dyn Fn(usize) -> Real| {
            if loaded.is_empty() {
                Real::NAN
            } else {
                loaded.iter().map(|&i| f(i)).sum::<Real>() / loaded.len() as Real
            }
        };
        let probe =
            |i: usize, f: fn(&ApproachFlow) -> Real| self.probes.get(i).map_or(Real::NAN, f);
        let depth = mean(&|i| probe(i, |p| p.depth));
        let density = mean(&|i| probe(i, |p| p.density));
        let velocity = mean(&|i| probe(i, |p| p.velocity));
        let mean_force = mean(&|i| self.force.get(i).map_or(Real::NAN, |f| f.1));
        // Fr = v/√(g h cos θ) at the probe (ApproachFlow), averaged like the rest.
        let froude_mean = mean(&|i| probe(i, |p| p.froude));
        let froude = if depth > 0.0 && froude_mean.is_finite() {
            froude_mean
        } else {
            Real::NAN
        };
        Approach {
            depth,
            density,
            velocity,
            froude,
            mean_force,
            rho_v2: density * velocity * velocity,
        }
    }

    /// The longest and highest dead zone over the run, and the last.
    fn dead_zones(&self) -> DeadZoneStats {
        let mut s = DeadZoneStats {
            last: self.dead.last().copied().unwrap_or_default(),
            ..DeadZoneStats::default()
        };
        for (i, z) in self.dead.iter().enumerate() {
            if z.length > s.max_length {
                s.max_length = z.length;
                s.max_length_time = self.pmax.get(i).map_or(0.0, |p| p.0);
            }
            s.max_height = Real::max(s.max_height, z.height);
            s.reached_probe |= z.length > 0.0 && z.s_upstream <= self.st.probe_s;
        }
        s
    }
}

/// The approaching flow of an assessment.
struct Approach {
    depth: Real,
    density: Real,
    velocity: Real,
    froude: Real,
    /// Mean normal force over the loaded times (N/m).
    mean_force: Real,
    rho_v2: Real,
}

/// A structure's dead zones over the run.
#[derive(Default)]
struct DeadZoneStats {
    max_length: Real,
    max_length_time: Real,
    max_height: Real,
    reached_probe: bool,
    last: DeadZone,
}
