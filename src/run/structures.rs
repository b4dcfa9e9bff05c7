//! The structures and end walls over a run: their loads (`structures.csv`,
//! `face_pressure.csv`), the approaching flow at each structure's probe (`probes.csv`), its
//! dead zone (`dead_zones.csv`) and its run-up and overtopping (`crest.csv`) at each output
//! time, and what the summary says of them: the assessment and the design values.

use serde::{Deserialize, Serialize};

use crate::math::{Real, deg};
use crate::measure::column::{ApproachFlow, approach_flow};
use crate::measure::crest::{CrestFlow, CrestSite, crest_flow};
use crate::measure::dead_zone::{DeadZone, dead_zone};
use crate::measure::impact::{StructureLoad, structure_loads};
use crate::output::crest::CrestWriter;
use crate::output::dead_zones::DeadZonesWriter;
use crate::output::face_pressure::FacePressureWriter;
use crate::output::probes::{ProbeSite, ProbesWriter};
use crate::output::structures::StructuresWriter;
use crate::output::summary::{Assessment, Design, StructureSummary};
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
    /// cos θ of the bed at the probe.
    probe_cos: Real,
    load_threshold: Option<Real>,
    crest: CrestSite,
    design: DesignPlan,
}

/// How a structure's design values are taken (the `design_*` keys, defaults resolved).
#[derive(Clone, Copy, Debug)]
struct DesignPlan {
    /// k of the rule; None: the run's k_dynamic.
    k: Option<Real>,
    /// γ (–).
    factor: Real,
    /// Face band (m); None: a quarter of the loaded depth.
    band: Option<Real>,
    /// Time window (s); None: √(loaded depth / g).
    window: Option<Real>,
    /// Particle spacing (m): the least band.
    dx: Real,
}

/// The tables of the scenario's structures; none without a structure.
struct StructureTables {
    face_pressure: FacePressureWriter,
    probes: ProbesWriter,
    dead_zones: DeadZonesWriter,
    crest: CrestWriter,
}

/// What is measured on the structures and end walls, and its history.
pub(super) struct StructureObservers {
    /// The walls' names, in owner order: the scenario's structures, then the end walls.
    wall_names: Vec<String>,
    loads: Option<StructuresWriter>,
    plans: Vec<StructurePlan>,
    rest_speed: Real,
    /// |g| (m/s²).
    gravity: Real,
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
    /// Each structure's run-up and mass beyond its crest.
    crest: Vec<Vec<CrestFlow>>,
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
        let dx = solver.numerics().dx;
        let gravity = solver.numerics().gravity;
        let profile = solver.walls().profile();
        let plans: Vec<StructurePlan> = scenario
            .structures
            .iter()
            .map(|st| {
                let probe_s = st.s - st.probe_distance.unwrap_or(20.0 * st.height);
                // The scene resolves the crest width; 2 kernel supports is its default.
                let crest_width = st.crest_width.unwrap_or(4.0 * solver.numerics().h());
                StructurePlan {
                    s_face: st.s,
                    height: st.height,
                    probe_s,
                    probe_cos: profile.slope_at(probe_s).cos(),
                    load_threshold: st.load_threshold,
                    crest: CrestSite {
                        s_face: st.s,
                        height: st.height,
                        footprint: st.height / deg(st.face_angle).tan() + crest_width,
                    },
                    design: DesignPlan {
                        k: st.design_k,
                        factor: st.design_factor,
                        band: st.design_band,
                        window: st.design_window,
                        dx,
                    },
                }
            })
            .collect();
        let rest_speed = scenario
            .measure
            .rest_speed
            .or(scenario
                .material
                .rheology
                .as_ref()
                .and_then(|r| r.critical_speed()))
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
            gravity,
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
            let crests: Vec<CrestFlow> = self
                .plans
                .iter()
                .map(|st| crest_flow(solver, &st.crest))
                .collect();
            tables.crest.append(t, &crests)?;
            self.history.crest.push(crests);
        }
        Ok(())
    }

    /// Each wall's load history, with the assessment of each structure of the scenario;
    /// `total_mass` is the mass released and injected (kg/m).
    pub fn summaries(&self, total_mass: Real) -> Vec<StructureSummary> {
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
                    profiles: history
                        .iter()
                        .map(|(t, l)| (*t, l[k].pressure_profile.as_slice()))
                        .collect(),
                    probes: self.history.probes.iter().map(|p| p[k]).collect(),
                    dead: self.history.dead_zones.iter().map(|d| d[k]).collect(),
                    crest: self.history.crest.iter().map(|c| c[k]).collect(),
                    rest_speed: self.rest_speed,
                    gravity: self.gravity,
                    total_mass,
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

/// Creates `face_pressure.csv`, `probes.csv`, `dead_zones.csv` and `crest.csv`.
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
    let heights: Vec<(&str, Real)> = sites
        .iter()
        .zip(plans)
        .map(|(p, st)| (p.name, st.height))
        .collect();
    let crest = CrestWriter::create(tables, &heights)?;
    Ok(StructureTables {
        face_pressure,
        probes,
        dead_zones,
        crest,
    })
}

/// Below this Froude number the approaching flow counts as at rest and no k is given: its ρv²
/// is less than 1 % of its hydrostatic pressure ρ g h cos θ (their ratio is Fr²), below what
/// the load resolves (one particle layer of a flow ten or more layers deep moves the
/// hydrostatic force by Δx/h, 10 % or less, and no finer).
const AT_REST_FROUDE: Real = 0.1;

/// The approaching flow's regime from its Froude number.
fn regime(froude: Real) -> &'static str {
    if froude > 1.0 {
        "supercritical"
    } else if froude <= 1.0 {
        "subcritical"
    } else {
        "unknown"
    }
}

/// The largest mean pressure over `band` metres of a face's pressure profile (Pa): the mean
/// over the ⌈band / Δb⌉ adjacent bands (Δb the profile's band height) at the most loaded
/// position; over the whole profile when it is shorter; 0 for an empty one.
fn band_peak(profile: &[(Real, Real)], band: Real) -> Real {
    let Some(db) = profile
        .get(1)
        .zip(profile.first())
        .map(|(b, a)| b.0 - a.0)
        .or(profile.first().map(|a| 2.0 * a.0))
    else {
        return 0.0;
    };
    // The tolerance keeps a band of exactly n profile bands from counting n + 1.
    let n = ((band / db) * (1.0 - 1e-9)).ceil().max(1.0) as usize;
    let n = n.min(profile.len());
    profile
        .windows(n)
        .map(|w| w.iter().map(|p| p.1).sum::<Real>() / n as Real)
        .fold(0.0, Real::max)
}

/// The largest mean of a series over a time window, and where it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
struct WindowPeak {
    value: Real,
    /// Time of the window's first sample (s).
    start: Real,
    /// Samples in that window.
    samples: usize,
}

/// The largest mean of `series` (time, value) over the samples whose times lie within
/// [t, t + window) for a sample time t: a peak no shorter than the window (one sample when
/// the samples are farther apart than the window). Each sample stands for the interval up to
/// the next (the last for one as long as the one before it), and only windows that end within
/// the series count, so that a window cut short by the end of the run does not pass for a
/// peak; a series shorter than the window is one window. Value 0 for an empty series.
fn window_peak(series: &[(Real, Real)], window: Real) -> WindowPeak {
    let n = series.len();
    let Some(&(t_last, _)) = series.last() else {
        return WindowPeak {
            value: 0.0,
            start: 0.0,
            samples: 0,
        };
    };
    let last_interval = if n > 1 { t_last - series[n - 2].0 } else { 0.0 };
    let t_end = t_last + last_interval;
    let mut best: Option<WindowPeak> = None;
    let mut end = 0;
    for (i, &(t, _)) in series.iter().enumerate() {
        if i > 0 && t + window > t_end {
            break;
        }
        end = end.max(i + 1);
        while end < n && series[end].0 < t + window {
            end += 1;
        }
        // Summed afresh: a running sum would carry its rounding from window to window.
        let mean = series[i..end].iter().map(|s| s.1).sum::<Real>() / (end - i) as Real;
        if best.is_none_or(|b| mean > b.value) {
            best = Some(WindowPeak {
                value: mean,
                start: t,
                samples: end - i,
            });
        }
    }
    best.unwrap_or(WindowPeak {
        value: 0.0,
        start: 0.0,
        samples: 0,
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
    /// The pressure profile over the face (see `StructureLoad`) over time.
    profiles: Vec<(Real, &'a [(Real, Real)])>,
    probes: Vec<ApproachFlow>,
    dead: Vec<DeadZone>,
    crest: Vec<CrestFlow>,
    rest_speed: Real,
    gravity: Real,
    /// Mass released and injected (kg/m).
    total_mass: Real,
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
        // A k of a flow at rest divides by a ρv² of rounding: none is given.
        let dynamic = |k: Real| {
            if flow.froude < AT_REST_FROUDE {
                Real::NAN
            } else {
                k
            }
        };
        let dead = self.dead_zones();
        let hydrostatic = flow.density * self.gravity * flow.depth * st.probe_cos;
        let design = self.design(&flow, hydrostatic);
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
            k_peak: dynamic(self.peak_pressure / flow.rho_v2),
            k_mean_pressure: dynamic(flow.mean_force / flow.depth / flow.rho_v2),
            k_momentum_balance: dynamic(1.0 + 1.0 / (2.0 * flow.froude * flow.froude)),
            k_engineering_range: [1.0, 4.0],
            probe_in_dead_zone: dead.reached_probe,
            dead_zone_max_length_m: dead.max_length,
            dead_zone_max_length_time_s: dead.max_length_time,
            dead_zone_max_height_m: dead.max_height,
            dead_zone_final_length_m: dead.last.length,
            dead_zone_final_height_m: dead.last.height,
            rest_speed_m_s: self.rest_speed,
            regime: regime(flow.froude).into(),
            hydrostatic_pa: hydrostatic,
            k_dynamic: dynamic((design.peak_band_pressure_pa - hydrostatic) / flow.rho_v2),
            design,
        }
    }

    /// The design values, from the robust peaks, the rule and the crest's history.
    fn design(&self, flow: &Approach, hydrostatic: Real) -> Design {
        let (st, plan) = (self.st, &self.st.design);
        // The loaded depth: the approaching flow's, up to the structure's height (the rest
        // overtops); the height when no flow was measured.
        let h_load = if flow.depth > 0.0 {
            flow.depth.min(st.height)
        } else {
            st.height
        };
        let band_height = plan.band.unwrap_or(0.25 * h_load).max(plan.dx);
        let window = plan
            .window
            .unwrap_or_else(|| (h_load / self.gravity).sqrt());
        let band_pressure: Vec<(Real, Real)> = self
            .profiles
            .iter()
            .map(|(t, p)| (*t, band_peak(p, band_height)))
            .collect();
        let band = window_peak(&band_pressure, window);
        let force = window_peak(self.force, window);
        let k_run = (band.value - hydrostatic) / flow.rho_v2;
        let (k, k_source) = match plan.k {
            Some(k) => (k, "structure.design_k"),
            None if flow.froude < AT_REST_FROUDE => (
                0.0,
                "run: the approaching flow is at rest (Fr < 0.1), the load hydrostatic",
            ),
            None => (k_run, "run"),
        };
        let g_cos = self.gravity * st.probe_cos;
        let run_up: Vec<(Real, Real)> = self
            .crest
            .iter()
            .zip(self.pmax)
            .map(|(c, p)| (p.0, c.run_up))
            .collect();
        let run_up_instant = run_up.iter().map(|r| r.1).fold(0.0, Real::max);
        let run_up = window_peak(&run_up, window);
        let beyond = self.crest.last().map_or(0.0, |c| c.mass_beyond);
        Design {
            band_m: band_height,
            window_s: window,
            window_samples: band.samples,
            peak_band_pressure_pa: band.value,
            peak_band_pressure_time_s: band.start,
            peak_window_force_n_per_m: force.value,
            rule: "p_d = γ (k ρv² + ρ g h cos θ); F_d = γ (k ρv² h_l + ½ ρ g cos θ h_l²), h_l = min(h, H); ρ, v, h of the approaching flow".into(),
            k,
            k_source: k_source.into(),
            factor: plan.factor,
            pressure_pa: plan.factor * (k * flow.rho_v2 + hydrostatic),
            force_n_per_m: plan.factor
                * (k * flow.rho_v2 * h_load + 0.5 * flow.density * g_cos * h_load * h_load),
            run_up_m: run_up.value,
            run_up_time_s: run_up.start,
            run_up_instant_m: run_up_instant,
            run_up_energy_m: flow.depth + flow.velocity * flow.velocity / (2.0 * self.gravity),
            freeboard_m: st.height - run_up.value,
            mass_over_crest_kg_per_m: beyond,
            mass_over_crest_fraction: beyond / self.total_mass,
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

#[cfg(test)]
mod tests {
    use super::{WindowPeak, band_peak, window_peak};

    #[test]
    fn the_band_peak_is_the_most_loaded_band_of_the_stated_height() {
        // Bands 1 cm high: 0, 10, 40, 20, 0 Pa.
        let profile: Vec<(f64, f64)> = [0.0, 10.0, 40.0, 20.0, 0.0]
            .iter()
            .enumerate()
            .map(|(k, p)| ((k as f64 + 0.5) * 0.01, *p))
            .collect();
        // One band: the single largest; two: (40 + 20)/2; three: (10 + 40 + 20)/3.
        assert_eq!(band_peak(&profile, 0.01), 40.0);
        assert_eq!(band_peak(&profile, 0.02), 30.0);
        assert!((band_peak(&profile, 0.025) - 70.0 / 3.0).abs() < 1e-12);
        // Taller than the face: the mean over all of it.
        assert_eq!(band_peak(&profile, 1.0), 14.0);
        assert_eq!(band_peak(&[], 0.01), 0.0);
    }

    #[test]
    fn the_window_peak_is_the_largest_mean_over_the_window() {
        // A one-sample spike of 100 among 10s, samples 0.1 s apart.
        let series: Vec<(f64, f64)> = (0..10)
            .map(|i| (0.1 * i as f64, if i == 4 { 100.0 } else { 10.0 }))
            .collect();
        // A window shorter than the spacing keeps the spike.
        assert_eq!(
            window_peak(&series, 0.05),
            WindowPeak {
                value: 100.0,
                start: 0.4,
                samples: 1
            }
        );
        // Four samples (0.35 s covers t, t + 0.1, t + 0.2, t + 0.3): (100 + 30)/4, from the
        // first window that holds the spike.
        let w = window_peak(&series, 0.35);
        assert_eq!((w.samples, w.start), (4, 0.1));
        assert!((w.value - 32.5).abs() < 1e-12, "{w:?}");
        // A window cut short by the end does not count: a spike in the last sample enters
        // the last full window, (3 × 10 + 1000)/4 from 0.6 s, not (10 + 1000)/2 from 0.8 s.
        let mut rising = series.clone();
        rising[9].1 = 1000.0;
        let w = window_peak(&rising, 0.35);
        assert_eq!((w.samples, w.start), (4, series[6].0), "{w:?}");
        assert!((w.value - 257.5).abs() < 1e-12, "{w:?}");
        // Longer than the series: the mean of all of it.
        let w = window_peak(&series, 10.0);
        assert_eq!((w.samples, w.start), (10, 0.0));
        assert!((w.value - 19.0).abs() < 1e-12, "{w:?}");
        assert_eq!(window_peak(&[], 1.0).value, 0.0);
    }
}
