//! The flume at several slopes without an obstacle: depth against slope (the paper's Fig. 3).

use super::super::jobs::Ran;
use super::super::{Check, ValidateError, Validator};
use super::layers::station_flow;
use super::{
    FLUME_DENSITY, FLUME_MASS_RATE, FLUME_WIDTH, FlumeModel, FlumeNumerics, SLOPES_WINDOW,
    TENSION_WINDOW, flume,
};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

/// The slopes compared (degrees): the paper's Fig. 3.
const SLOPES: [Real; 5] = [29.0, 30.0, 31.0, 32.0, 33.0];

/// The models compared, each with the window its rows are read over: the paper's model with
/// a Coulomb bed, without and with the EOS's tension, and the elastic–plastic material.
const MODELS: [(FlumeModel, [Real; 2]); 3] = [
    (FlumeModel::MohrCoulombCoulombBed, SLOPES_WINDOW),
    (FlumeModel::MohrCoulombTension, TENSION_WINDOW),
    (FlumeModel::MuIElastoplasticCoulombBed, TENSION_WINDOW),
];

/// A slope's flow at the station: (slope, depth at rest density, mean speed along the bed).
type Flow = (Real, Real, Real);

/// A slope's mass gathering in the flume over the window: (slope, kg/(s·m)).
type Gathering = (Real, Real);

/// Every run, `MODELS` in reverse (the slow runs with tension first, so that the two jobs end
/// together), each at every slope of `SLOPES`.
fn slope_runs(numerics: FlumeNumerics) -> Vec<(String, String)> {
    MODELS
        .iter()
        .rev()
        .flat_map(|&(model, window)| {
            SLOPES.iter().map(move |&slope| {
                let toml = flume(slope, None, model, &numerics, window);
                (format!("flume_slope_{slope}{}", model.suffix()), toml)
            })
        })
        .collect()
}

/// The rate at which mass gathers in the flume over `[w0, w1]` (kg/(s·m)): 0 once steady.
fn gathering_rate(ran: &Ran, w0: Real, w1: Real) -> Result<Real, ValidateError> {
    let series = ran.table("flume_slopes", "timeseries.csv")?;
    let (t, m) = (series.numbers("t_s"), series.numbers("mass_kg_per_m"));
    let at = |time: Real| {
        t.iter()
            .position(|&x| x >= time - 1e-9)
            .map_or(Real::NAN, |k| m[k])
    };
    Ok((at(w1) - at(w0)) / (w1 - w0))
}

/// The row of Fig. 3: the station's depth falls with slope.
fn depth_row(flow: &[Flow], depth: &[(Real, Real)], [w0, w1]: [Real; 2], options: String) -> Check {
    let falls = depth.windows(2).all(|w| w[1].1 <= w[0].1);
    Check {
        case: "flume_slopes".into(),
        quantity: format!(
            "depth at rest density 1.2 m down the bed, mean over {w0}–{w1} s, against slope (Fig. 3)"
        ),
        reference: "the paper: 1–2 cm, falling with slope".into(),
        result: flow
            .iter()
            .map(|(s, h, u)| format!("{s}°: {:.2} mm at {u:.2} m/s", 1000.0 * h))
            .collect::<Vec<_>>()
            .join(", "),
        difference: String::new(),
        band: "depth falls with slope".into(),
        pass: Some(falls),
        options,
    }
}

/// What the station sees of the fed mass: q = ρ₀ h ū against the hopper's 7 kg/(s·m).
fn flux_row(flow: &[Flow], [w0, w1]: [Real; 2], options: String) -> Check {
    let q_in = FLUME_MASS_RATE / FLUME_WIDTH;
    let q: Vec<(Real, Real)> = flow
        .iter()
        .map(|&(s, h, u)| (s, FLUME_DENSITY * h * u))
        .collect();
    let (low, high) = q
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &(_, q)| {
            (a.min(q / q_in - 1.0), b.max(q / q_in - 1.0))
        });
    Check {
        case: "flume_slopes".into(),
        quantity: format!("mass flux through the station ρ₀ h ū, mean over {w0}–{w1} s (kg/(s·m))"),
        reference: format!("the inflow: {q_in:.1} kg/(s·m)"),
        result: q
            .iter()
            .map(|(s, q)| format!("{s}°: {q:.2}"))
            .collect::<Vec<_>>()
            .join(", "),
        difference: format!("{:+.0} … {:+.0} %", 100.0 * low, 100.0 * high),
        // Not banded: the station passes less than the inflow while mass still gathers
        // upstream of it, which the runs do not outlast (SLOPES_WINDOW).
        band: "reported: equal to the inflow once the stream upstream is steady".into(),
        pass: None,
        options,
    }
}

/// How far from steady the compared streams are: the change of the flume's mass.
fn gathering_row(gathering: &[Gathering], [w0, w1]: [Real; 2], options: String) -> Check {
    Check {
        case: "flume_slopes".into(),
        quantity: format!(
            "mass gathering in the flume, change of its mass over {w0}–{w1} s (kg/(s·m))"
        ),
        reference: "steady flow: 0".into(),
        result: gathering
            .iter()
            .map(|(s, r)| format!("{s}°: {r:+.2}"))
            .collect::<Vec<_>>()
            .join(", "),
        difference: String::new(),
        band: "reported: how far from steady the compared streams are".into(),
        pass: None,
        options,
    }
}

/// The paper's range of depths over the slopes, 1–2 cm, as a closed outline.
fn paper_range() -> Series {
    Series::dashed(
        "the paper's range, 1–2 cm",
        vec![
            (29.0, 0.01),
            (33.0, 0.01),
            (33.0, 0.02),
            (29.0, 0.02),
            (29.0, 0.01),
        ],
    )
}

impl Validator {
    /// The flume at several slopes without an obstacle: depth against slope (Fig. 3), under
    /// the paper's model with a Coulomb bed, without and with the EOS's tension.
    pub(in crate::validate) fn flume_slopes(&mut self) -> Result<(), ValidateError> {
        let runs = slope_runs(self.flume);
        let mut results: Vec<Option<Result<Ran, ValidateError>>> =
            self.run_all(&runs).into_iter().map(Some).collect();
        let mut chart = Chart::new("Flume: flow depth against slope", "slope (°)", "depth (m)");
        for (m, (model, window)) in MODELS.into_iter().enumerate() {
            // This model's runs, where `slope_runs` put them.
            let first = (MODELS.len() - 1 - m) * SLOPES.len();
            let (flow, gathering) =
                self.slope_flows(&mut results[first..first + SLOPES.len()], window)?;
            let options = format!("{}; {}", model.describe(), self.flume.describe());
            let depth: Vec<(Real, Real)> = flow.iter().map(|&(s, h, _)| (s, h)).collect();
            self.checks
                .push(depth_row(&flow, &depth, window, options.clone()));
            self.checks.push(flux_row(&flow, window, options.clone()));
            self.checks.push(gathering_row(&gathering, window, options));
            chart
                .series
                .push(Series::line(format!("talus, {}", model.short()), depth));
        }
        chart.series.push(paper_range());
        self.figure(
            "flume_depth_vs_slope",
            "Steady flow depth against slope",
            &chart,
        )
    }

    /// One model's flow at the station and mass gathering over `window`, slope by slope,
    /// from its runs' `results` (in the order of `SLOPES`).
    fn slope_flows(
        &self,
        results: &mut [Option<Result<Ran, ValidateError>>],
        [w0, w1]: [Real; 2],
    ) -> Result<(Vec<Flow>, Vec<Gathering>), ValidateError> {
        let (mut flow, mut gathering) = (Vec::new(), Vec::new());
        for (slope, result) in SLOPES.into_iter().zip(results) {
            let ran = result.take().ok_or_else(|| ValidateError::Case {
                case: "flume_slopes".into(),
                message: format!("no run at {slope}°"),
            })??;
            let (h, u) = station_flow(&ran, self.flume.dx)?;
            flow.push((slope, h, u));
            gathering.push((slope, gathering_rate(&ran, w0, w1)?));
        }
        Ok((flow, gathering))
    }
}
