//! The hand-over against the whole slice, on a laboratory flume with a weir that both can run
//! whole (`scenes/hand_over_flume.toml`).
//!
//! Four runs: the slice of the whole flume, with a station at the hand-over that records the
//! velocity profile through the depth at every output time; the hand-over (the depth-averaged
//! model over the whole flume, its hydrograph feeding the slice of the kept part); and the
//! slice of the kept part fed by the whole slice's own hydrograph at the hand-over, which
//! separates what the inlet loses (a plug at the depth-averaged speed in place of the profile
//! through the depth) from what the depth-averaged approach brings (its own physics upstream);
//! and the whole slice again with its release a tenth of a spacing farther down, whose
//! differences say how finely the whole slice resolves each compared quantity.

use std::fmt::Write as _;

use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::atomic;
use crate::output::plot::{Chart, Series};
use crate::output::summary::Summary;
use crate::run::{HandOver, RunOptions, run_hand_over, run_into_own_folder};
use crate::scenario::scene::{hand_over_s, slice_scenario};
use crate::scenario::schema::HAND_OVER_STATION;
use crate::scenario::{Scenario, Scene};

/// The flume of the check, as a hand-over.
pub const HAND_OVER_FLUME: &str = include_str!("scenes/hand_over_flume.toml");

/// The band of the check: the acceptance, 5 % of the whole slice's value.
const BAND: Real = 0.05;

/// What is compared of each run: (quantity, value of its summary).
fn compared(s: &Summary) -> Vec<(&'static str, Real)> {
    let Some(st) = s.structures.first() else {
        return Vec::new();
    };
    let a = st.assessment.as_ref();
    vec![
        (
            "k_peak = P_max/(ρv²) at the weir",
            a.map_or(Real::NAN, |a| a.k_peak),
        ),
        (
            "k_dynamic at the weir (the design's k, from the windowed band pressure)",
            a.map_or(Real::NAN, |a| a.k_dynamic),
        ),
        (
            "peak normal force on the weir (N/m)",
            st.peak_normal_force_n_per_m,
        ),
        (
            "largest normal force on the weir averaged over the design window (N/m)",
            a.map_or(Real::NAN, |a| a.design.peak_window_force_n_per_m),
        ),
        (
            "longest dead zone at the weir (m)",
            a.map_or(Real::NAN, |a| a.dead_zone_max_length_m),
        ),
    ]
}

impl Validator {
    /// The hand-over check: k, peak force and dead zone of the handed-over slice (and of the
    /// slice fed by the whole slice's own hydrograph) against the whole slice's, and the
    /// hand-over's wall time against the whole slice's.
    pub(super) fn hand_over(&mut self) -> Result<(), ValidateError> {
        let case = "hand_over";
        let err = |message: String| ValidateError::Case {
            case: case.into(),
            message,
        };
        let path = self.write_scenario(case, HAND_OVER_FLUME)?;
        let scenario = Scenario::parse(HAND_OVER_FLUME, &path).map_err(|e| err(e.to_string()))?;
        let s_cut = hand_over_s(&scenario);
        let interval = scenario.output.interval;
        // The whole slice, with a station at the hand-over taking the profile at every
        // output time.
        let times: Vec<String> = (0..=(scenario.end.time / interval).round() as usize)
            .map(|k| format!("{}", k as Real * interval))
            .collect();
        let whole_toml = HAND_OVER_FLUME
            .replace("model = \"hand_over\"", "model = \"slice\"")
            .replace("keep = [0.9, 1.7320508075688772]\n", "")
            .replace(
                "[end]",
                &format!(
                    "[[station]]\nname = \"at the hand-over\"\ns = {s_cut}\nhalf_width = 0.02\ntimes = [{}]\n\n[end]",
                    times.join(", ")
                ),
            );
        let whole = self.run("hand_over_whole", &whole_toml)?;
        // The whole slice again with its release a tenth of a spacing farther down: the same
        // flow to the model's accuracy, so its differences are how finely the whole slice's
        // own answers are resolved at this Δx.
        let shifted_toml = whole_toml
            .replace("s_start = 0.1\n", "s_start = 0.1003\n")
            .replace("s_end = 0.4\n", "s_end = 0.4003\n");
        let shifted = self.run("hand_over_whole_shifted", &shifted_toml)?;
        // The hand-over.
        let plan = HandOver::build(scenario.clone(), &path, &[]).map_err(|e| err(e.to_string()))?;
        let options = RunOptions {
            out_dir: self.dir.join("runs").join(case),
            threads: self.threads,
            force: true,
            interrupt: None,
            checkpoint_every: None,
        };
        let out = run_hand_over(plan, &options).map_err(|e| err(e.to_string()))?;
        let handed = out.slice.map_err(|no| err(no.to_string()))?;
        // The kept part fed by the whole slice's own hydrograph at the hand-over: the depth at
        // rest density Σ fill Δx and the speed of the discharge, Σ fill Δx u / depth.
        let profiles = whole.table(case, "velocity_profiles.csv")?;
        let dx = scenario.numerics.as_ref().map_or(Real::NAN, |n| n.dx);
        let (from, to, fill, u) = (
            profiles.numbers("t_from_s"),
            profiles.numbers("t_to_s"),
            profiles.numbers("fill"),
            profiles.numbers("u_along_m_s"),
        );
        let mut rows: Vec<(Real, Real, Real)> = Vec::new();
        for k in 0..from.len() {
            if from[k] != to[k] {
                continue;
            }
            if rows.last().is_none_or(|r| r.0 != from[k]) {
                rows.push((from[k], 0.0, 0.0));
            }
            if let Some(r) = rows.last_mut() {
                r.1 += fill[k] * dx;
                r.2 += fill[k] * dx * u[k];
            }
        }
        let mut csv = String::from(
            "# the whole slice's hydrograph at the hand-over\nstation,t_s,depth_m,speed_m_s\n",
        );
        for (t, h, q) in &rows {
            let speed = if *h > 0.0 { (q / h).max(0.0) } else { 0.0 };
            let _ = writeln!(csv, "{HAND_OVER_STATION},{t},{h},{speed}");
        }
        let fed_dir = self.dir.join("runs").join("hand_over_slice_fed");
        std::fs::create_dir_all(&fed_dir).map_err(crate::output::OutputError::at(&fed_dir))?;
        let hydrograph = fed_dir.join("hydrograph.csv");
        atomic::write(&hydrograph, csv)?;
        let first = rows.iter().position(|r| r.1 > 0.0).unwrap_or(0);
        let start = if first > 0 { rows[first - 1].0 } else { 0.0 };
        let fed_scenario = slice_scenario(&scenario, &hydrograph, start);
        let fed_path = self.write_scenario(
            "hand_over_slice_fed",
            &toml::to_string(&fed_scenario).map_err(|e| err(e.to_string()))?,
        )?;
        let fed_scene = Scene::build(fed_scenario, &fed_path).map_err(|e| err(e.to_string()))?;
        let fed = run_into_own_folder(fed_scene, &fed_dir, self.threads)
            .map_err(|e| err(e.to_string()))?;
        let reference = compared(&whole.summary);
        let settings = "Mohr–Coulomb (Table 1) with tension, Coulomb bed δ = 27°, slice Δx = 3 mm, depth-averaged Δs = 2 mm, hand-over at s = 0.903 m";
        for ((quantity, value), (_, whole_value)) in
            compared(&shifted.summary).into_iter().zip(&reference)
        {
            self.checks.push(Check {
                case: case.into(),
                quantity: format!(
                    "{quantity}, the whole slice with its release 0.3 mm (Δx/10) farther down"
                ),
                reference: format!("the whole slice: {whole_value:.4}"),
                result: format!("{value:.4}"),
                difference: format!("{:+.1} %", 100.0 * (value - whole_value) / whole_value),
                band: "reported: how finely the whole slice resolves it".into(),
                pass: None,
                options: settings.into(),
            });
        }
        for (who, summary) in [
            (
                "handed over from the depth-averaged approach",
                &handed.summary,
            ),
            ("fed by the whole slice's own hydrograph", &fed.summary),
        ] {
            for ((quantity, value), (_, whole_value)) in
                compared(summary).into_iter().zip(&reference)
            {
                let rel = (value - whole_value) / whole_value;
                self.checks.push(Check {
                    case: case.into(),
                    quantity: format!("{quantity}, slice {who}"),
                    reference: format!("the whole slice: {whole_value:.4}"),
                    result: format!("{value:.4}"),
                    difference: format!("{:+.1} %", 100.0 * rel),
                    band: "±5 % (the acceptance of the hand-over)".into(),
                    pass: Some(rel.abs() <= BAND),
                    options: settings.into(),
                });
            }
        }
        let cost = out.approach.summary.run.wall_time_s + handed.summary.run.wall_time_s;
        let ratio = cost / whole.summary.run.wall_time_s;
        self.checks.push(Check {
            case: case.into(),
            quantity: "wall time of the hand-over (approach and slice) over the whole slice's"
                .into(),
            reference: format!("the whole slice: {:.1} s", whole.summary.run.wall_time_s),
            result: format!("{cost:.1} s"),
            difference: format!("{ratio:.2} ×"),
            band: "< 0.5 × (the acceptance of the hand-over)".into(),
            pass: Some(ratio < 0.5),
            options: format!("{} threads", handed.summary.run.threads),
        });
        // The weir's normal force against time on the approach's clock.
        let mut chart = Chart::new(
            "Hand-over check: normal force on the weir",
            "t (s, from the release)",
            "normal force (N/m)",
        );
        let offset = |s: &Summary| {
            s.derived
                .hand_over
                .as_ref()
                .map_or(0.0, |o| o.slice_start_s)
        };
        for (label, dir, from) in [
            ("the whole slice", whole.scene_dir.clone(), 0.0),
            (
                "handed over from the depth-averaged approach",
                options.out_dir.clone(),
                offset(&handed.summary),
            ),
            (
                "fed by the whole slice's hydrograph",
                fed_dir.clone(),
                start,
            ),
        ] {
            let table = std::fs::read_to_string(dir.join("structures.csv"))
                .map(|t| crate::output::report::Table::read_text(&t))
                .map_err(|e| err(e.to_string()))?;
            chart.series.push(Series::line(
                label,
                table
                    .pairs("t_s", "w1_normal_N_per_m")
                    .into_iter()
                    .map(|(t, f)| (t + from, f))
                    .collect(),
            ));
        }
        self.figure(
            "hand_over_force",
            "Hand-over check: the weir's normal force, the whole slice against the handed-over slices",
            &chart,
        )
    }
}
