//! The 1 cm weir at 30° under each model option: one row each of the approach flow, ρv², the
//! peak pressure and k (Figs. 6–7 drawn for the Coulomb bed, with and without tension).

use super::super::{Check, ValidateError, Validator};
use super::{FLUME_WEIR_SLOPE, FlumeModel, flume};

impl Validator {
    /// The 1 cm weir at 30° with each model option: k, ρv², dead zone, approach flow.
    pub(in crate::validate) fn flume_options(&mut self) -> Result<(), ValidateError> {
        let models = [
            FlumeModel::MohrCoulombFrictionless,
            FlumeModel::MohrCoulombCoulombBed,
            FlumeModel::MohrCoulombSideWalls,
            FlumeModel::MuISideWalls,
            FlumeModel::MohrCoulombTension,
        ];
        let runs: Vec<(String, String)> = models
            .iter()
            .map(|&model| {
                let toml = flume(
                    FLUME_WEIR_SLOPE,
                    Some(0.01),
                    model,
                    &self.flume,
                    model.window(),
                );
                (format!("flume_option_{}", model.key()), toml)
            })
            .collect();
        for (model, ran) in models.into_iter().zip(self.run_all(&runs)) {
            let options = format!(
                "{}; {}",
                model.describe(),
                self.flume.for_model(model, FLUME_WEIR_SLOPE).describe()
            );
            // A run that stops is a failed row of its own; the other options still report.
            let ran = match ran {
                Ok(ran) => ran,
                Err(e) => {
                    self.checks.push(Check {
                        case: "flume_options".into(),
                        quantity: format!(
                            "1 cm weir, {}: the run reaches its end",
                            model.describe()
                        ),
                        reference: String::new(),
                        result: e.to_string(),
                        difference: String::new(),
                        band: "runs".into(),
                        pass: Some(false),
                        options,
                    });
                    continue;
                }
            };
            let a = ran
                .summary
                .structures
                .first()
                .and_then(|s| s.assessment.clone());
            let Some(a) = a else {
                // No loaded time at the weir: the row says so rather than vanishing.
                self.checks.push(Check {
                    case: "flume_options".into(),
                    quantity: format!("1 cm weir, {}", model.describe()),
                    reference: "the paper: depth 1–2 cm, ρv² ≈ 150 Pa, peak ≈ 250 Pa, k 1–2".into(),
                    result: "the weir was never loaded: no approaching flow to assess".into(),
                    difference: String::new(),
                    band: "k in 1–2".into(),
                    pass: None,
                    options,
                });
                continue;
            };
            if matches!(
                model,
                FlumeModel::MohrCoulombCoulombBed | FlumeModel::MohrCoulombTension
            ) {
                self.weir_profile_and_pressure(&ran, model, &options, a.rest_speed_m_s)?;
            }
            let k = a.k_peak;
            let peak = ran.summary.structures[0].peak_pressure_pa;
            if !(a.rho_v2_pa > 0.0 && a.rho_v2_pa.is_finite()) {
                // Loaded, but no stream reached the probe: k = P/(ρv²) has no denominator.
                self.checks.push(Check {
                    case: "flume_options".into(),
                    quantity: format!("1 cm weir, {}", model.describe()),
                    reference: "the paper: depth 1–2 cm, ρv² ≈ 150 Pa, peak ≈ 250 Pa, k 1–2"
                        .into(),
                    result: format!(
                        "no stream reached the probe while the weir was loaded (k not defined); peak {peak:.0} Pa, largest dead zone {:.1} cm",
                        100.0 * a.dead_zone_max_length_m
                    ),
                    difference: String::new(),
                    band: "k in 1–2".into(),
                    pass: None,
                    options,
                });
                continue;
            }
            self.checks.push(Check {
                case: "flume_options".into(),
                quantity: format!("1 cm weir, {}", model.describe()),
                reference: "the paper: depth 1–2 cm, ρv² ≈ 150 Pa, peak ≈ 250 Pa, k 1–2".into(),
                result: format!(
                    "depth {:.1} mm, v {:.2} m/s, ρv² {:.0} Pa, peak {:.0} Pa, k {:.2} (k_mean = (F/h)/(ρv²) {:.2}), largest dead zone {:.1} cm",
                    1000.0 * a.approach_depth_m,
                    a.approach_velocity_m_s,
                    a.rho_v2_pa,
                    peak,
                    k,
                    a.k_mean_pressure,
                    100.0 * a.dead_zone_max_length_m
                ),
                difference: format!("ρv² {:+.0} % of 150 Pa", 100.0 * (a.rho_v2_pa / 150.0 - 1.0)),
                band: "k in 1–2".into(),
                pass: None,
                options,
            });
        }
        Ok(())
    }
}
