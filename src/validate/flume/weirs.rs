//! The flume at 30° with weirs of several heights: dead-zone length against the weir's
//! height (the paper's Fig. 5).

use super::super::{Check, ValidateError, Validator};
use super::{FLUME_WEIR_SLOPE, FlumeModel, flume, mean_sd};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

impl Validator {
    /// The flume at 30° with weirs of several heights: dead-zone length against h_obs (Fig. 5).
    pub(in crate::validate) fn flume_weirs(&mut self) -> Result<(), ValidateError> {
        let heights = [0.005, 0.01, 0.015, 0.02, 0.03];
        // The slow runs with tension first, so that the two jobs end together; the headline
        // model's runs keep their names.
        let models = [
            FlumeModel::MohrCoulombTension,
            FlumeModel::MohrCoulombCoulombBed,
        ];
        let runs: Vec<(String, String)> = models
            .iter()
            .flat_map(|&model| {
                let numerics = self.flume;
                heights.iter().map(move |&h_obs| {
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
            .collect();
        let mut results = self.run_all(&runs).into_iter();
        let mut chart = Chart::new(
            "Flume: dead-zone length against weir height",
            "weir height h_obs (m)",
            "dead-zone length L (m)",
        );
        let (mut rows, mut series) = (Vec::new(), Vec::new());
        for model in models {
            let [w0, w1] = model.window();
            // Per weir: the mean length over the model's window, its standard deviation, and
            // the largest length of the run.
            let mut lengths = Vec::new();
            for &h_obs in &heights {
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
                let window: Vec<Real> = ran
                    .table("flume_weirs", "dead_zones.csv")?
                    .pairs("t_s", "w1_length_m")
                    .into_iter()
                    .filter(|&(t, _)| t >= w0 && t <= w1)
                    .map(|(_, l)| l)
                    .collect();
                let (mean, sd) = mean_sd(&window);
                lengths.push((h_obs, mean, sd, largest));
            }
            let grows = lengths.windows(2).all(|w| w[1].1 >= w[0].1);
            let which = model.which();
            rows.push(Check {
                case: "flume_weirs".into(),
                quantity: format!(
                    "dead-zone length L against weir height over {w0}–{w1} s (Fig. 5){which}"
                ),
                reference: "the paper: L grows with h_obs".into(),
                result: lengths
                    .iter()
                    .map(|(h, l, sd, max)| {
                        format!(
                            "{:.0} mm: {:.1} ± {:.1} cm (largest {:.1})",
                            1000.0 * h,
                            100.0 * l,
                            100.0 * sd,
                            100.0 * max
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(", "),
                difference: String::new(),
                band: "the window's mean L grows with h_obs (± its standard deviation over the window's samples; largest: of the run)".into(),
                pass: Some(grows),
                options: format!(
                    "{}; {}",
                    model.describe(),
                    self.flume.for_model(model, FLUME_WEIR_SLOPE).describe()
                ),
            });
            series.push(Series::line(
                format!("talus, {}, mean over {w0}–{w1} s", model.short()),
                lengths.iter().map(|&(h, l, _, _)| (h, l)).collect(),
            ));
        }
        // The headline model's row and line first, as before.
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
