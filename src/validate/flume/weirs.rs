//! The flume at 30° with weirs of several heights: dead-zone length against the weir's
//! height (the paper's Fig. 5).

use super::super::jobs::Ran;
use super::super::{Check, ValidateError, Validator};
use super::{FLUME_WEIR_SLOPE, FlumeModel, FlumeNumerics, flume, mean_sd};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

/// The weirs' heights h_obs (m).
const HEIGHTS: [Real; 5] = [0.005, 0.01, 0.015, 0.02, 0.03];

/// The models compared: the slow runs (with tension, and the elastic–plastic material) first,
/// so that the two jobs end together; the headline model's runs keep their names.
const MODELS: [FlumeModel; 3] = [
    FlumeModel::MohrCoulombTension,
    FlumeModel::MuIElastoplasticCoulombBed,
    FlumeModel::MohrCoulombCoulombBed,
];

/// A weir's dead zone under one model, all in m.
#[derive(Clone, Copy, Debug)]
struct Lengths {
    /// The weir's height h_obs.
    h_obs: Real,
    /// Mean length over the model's window.
    mean: Real,
    /// Its standard deviation over the window's samples.
    sd: Real,
    /// The largest length of the run.
    largest: Real,
    /// Mean length over the half second before the window ([`EARLIER`]).
    earlier: Real,
}

/// How long before the window's start the earlier mean of a dead zone is taken (s): with the
/// window's own half second it spans the run's last second, over which the paper's Fig. 5
/// asks L to be steady.
const EARLIER: Real = 0.5;

/// A steady dead zone changes by less than this share over the run's last second.
const STEADY_CHANGE: Real = 0.05;

/// Every run: each of `MODELS` at every height of `HEIGHTS`.
fn weir_runs(numerics: FlumeNumerics) -> Vec<(String, String)> {
    MODELS
        .iter()
        .flat_map(|&model| {
            HEIGHTS.iter().map(move |&h_obs| {
                let toml = flume(
                    FLUME_WEIR_SLOPE,
                    Some(h_obs),
                    model,
                    &numerics,
                    model.window(),
                );
                let name = format!("flume_weir_{}mm{}", 1000.0 * h_obs, model.suffix());
                (name, toml)
            })
        })
        .collect()
}

/// The dead zone of each weir of `HEIGHTS` under `model`, from the next of `results`.
fn weir_lengths(
    results: &mut impl Iterator<Item = Result<Ran, ValidateError>>,
    model: FlumeModel,
) -> Result<Vec<Lengths>, ValidateError> {
    let [w0, w1] = model.window();
    let mut lengths = Vec::new();
    for &h_obs in &HEIGHTS {
        let ran = results.next().ok_or_else(|| ValidateError::Case {
            case: "flume_weirs".into(),
            message: "a run's result is missing".into(),
        })??;
        let largest = ran
            .summary
            .structures
            .first()
            .and_then(|s| s.assessment.as_ref())
            .map_or(Real::NAN, |a| a.dead_zone_max_length_m);
        let series = ran
            .table("flume_weirs", "dead_zones.csv")?
            .pairs("t_s", "w1_length_m");
        let within = |a: Real, b: Real| -> Vec<Real> {
            series
                .iter()
                .filter(|&&(t, _)| t >= a && t <= b)
                .map(|&(_, l)| l)
                .collect()
        };
        let (mean, sd) = mean_sd(&within(w0, w1));
        // Strictly before the window, so that no sample counts in both means.
        let earlier = mean_sd(&within(w0 - EARLIER, w0 - 1e-9)).0;
        lengths.push(Lengths {
            h_obs,
            mean,
            sd,
            largest,
            earlier,
        });
    }
    Ok(lengths)
}

/// The row of Fig. 5 under `model` (run with `numerics`): the window's mean length grows with
/// the weir's height.
fn weirs_row(model: FlumeModel, numerics: FlumeNumerics, lengths: &[Lengths]) -> Check {
    let [w0, w1] = model.window();
    let grows = lengths.windows(2).all(|w| w[1].mean >= w[0].mean);
    let which = model.which();
    Check {
        case: "flume_weirs".into(),
        quantity: format!(
            "dead-zone length L against weir height over {w0}–{w1} s (Fig. 5){which}"
        ),
        reference: "the paper: L grows with h_obs".into(),
        result: lengths
            .iter()
            .map(|w| {
                format!(
                    "{:.0} mm: {:.1} ± {:.1} cm (largest {:.1})",
                    1000.0 * w.h_obs,
                    100.0 * w.mean,
                    100.0 * w.sd,
                    100.0 * w.largest
                )
            })
            .collect::<Vec<_>>()
            .join(", "),
        difference: String::new(),
        band: "the window's mean L grows with h_obs (± its standard deviation over the window's samples; largest: of the run)".into(),
        pass: Some(grows),
        options: model.options_at_weir(numerics),
    }
}

/// Whether Fig. 5 under `model` was read at a steady state: each weir's mean L over the window
/// against its mean over the half second before, the two spanning the run's last second.
/// Reported, not banded: the runs end at a fixed time, whether or not L has settled.
fn steadiness_row(model: FlumeModel, numerics: FlumeNumerics, lengths: &[Lengths]) -> Check {
    let [w0, w1] = model.window();
    let change = |w: &Lengths| w.mean / w.earlier - 1.0;
    let steady = lengths.iter().all(|w| change(w).abs() < STEADY_CHANGE);
    Check {
        case: "flume_weirs".into(),
        quantity: format!(
            "change of the dead-zone length over the run's last second: mean over {w0}–{w1} s against {}–{w0} s (Fig. 5 at steady state){}",
            w0 - EARLIER,
            model.which()
        ),
        reference: "a steady dead zone: no change".into(),
        result: lengths
            .iter()
            .map(|w| {
                format!(
                    "{:.0} mm: {:.1} → {:.1} cm",
                    1000.0 * w.h_obs,
                    100.0 * w.earlier,
                    100.0 * w.mean
                )
            })
            .collect::<Vec<_>>()
            .join(", "),
        difference: lengths
            .iter()
            .map(|w| format!("{:+.0} %", 100.0 * change(w)))
            .collect::<Vec<_>>()
            .join(", "),
        band: format!(
            "reported: steady when every weir's L changes by less than {:.0} % ({})",
            100.0 * STEADY_CHANGE,
            if steady { "steady" } else { "not steady" }
        ),
        pass: None,
        options: model.options_at_weir(numerics),
    }
}

impl Validator {
    /// The flume at 30° with weirs of several heights: dead-zone length against h_obs
    /// (Fig. 5) and how steady it was at the run's end, two rows and one line per model.
    pub(in crate::validate) fn flume_weirs(&mut self) -> Result<(), ValidateError> {
        let runs = weir_runs(self.flume);
        let mut results = self.run_all(&runs).into_iter();
        let mut chart = Chart::new(
            "Flume: dead-zone length against weir height",
            "weir height h_obs (m)",
            "dead-zone length L (m)",
        );
        let (mut rows, mut series) = (Vec::new(), Vec::new());
        for model in MODELS {
            let [w0, w1] = model.window();
            let lengths = weir_lengths(&mut results, model)?;
            // Reversed below: the steadiness row follows its model's Fig. 5 row.
            rows.push(steadiness_row(model, self.flume, &lengths));
            rows.push(weirs_row(model, self.flume, &lengths));
            series.push(Series::line(
                format!("talus, {}, mean over {w0}–{w1} s", model.short()),
                lengths.iter().map(|w| (w.h_obs, w.mean)).collect(),
            ));
        }
        // The headline model's rows and line first, as before.
        rows.reverse();
        self.checks.extend(rows);
        series.reverse();
        chart.series.extend(series);
        self.figure(
            "dead_zone_vs_weir",
            "Dead-zone length against weir height",
            &chart,
        )
    }
}
