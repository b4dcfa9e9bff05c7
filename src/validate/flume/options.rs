//! The 1 cm weir at 30° under each model option: one row each of the approach flow, ρv², the
//! peak pressure and k (Figs. 6–7 drawn for the Coulomb bed, with and without tension, and
//! for the elastic–plastic μ(I) material).

use super::super::jobs::Ran;
use super::super::{Check, ValidateError, Validator};
use super::{FLUME_WEIR_SLOPE, FlumeModel, FlumeNumerics, flume};
use crate::math::Real;
use crate::output::summary::Assessment;

/// The options compared, in the table's order.
const MODELS: [FlumeModel; 6] = [
    FlumeModel::MohrCoulombFrictionless,
    FlumeModel::MohrCoulombCoulombBed,
    FlumeModel::MohrCoulombSideWalls,
    FlumeModel::MuISideWalls,
    FlumeModel::MohrCoulombTension,
    FlumeModel::MuIElastoplasticCoulombBed,
];

/// What the paper reports of its 1 cm weir, every row's reference.
const PAPER_WEIR: &str = "the paper: depth 1–2 cm, ρv² ≈ 150 Pa, peak ≈ 250 Pa, k 1–2";

/// Every run: the 1 cm weir under each of `MODELS`.
fn option_runs(numerics: &FlumeNumerics) -> Vec<(String, String)> {
    MODELS
        .iter()
        .map(|&model| {
            let toml = flume(
                FLUME_WEIR_SLOPE,
                Some(0.01),
                model,
                numerics,
                model.window(),
            );
            (format!("flume_option_{}", model.key()), toml)
        })
        .collect()
}

/// The row of an option whose run stopped with `e`.
fn failed_row(model: FlumeModel, e: &ValidateError, options: String) -> Check {
    Check {
        case: "flume_options".into(),
        quantity: format!("1 cm weir, {}: the run reaches its end", model.describe()),
        reference: String::new(),
        result: e.to_string(),
        difference: String::new(),
        band: "runs".into(),
        pass: Some(false),
        options,
    }
}

/// The row of an option whose weir was never loaded.
fn unloaded_row(model: FlumeModel, options: String) -> Check {
    Check {
        case: "flume_options".into(),
        quantity: format!("1 cm weir, {}", model.describe()),
        reference: PAPER_WEIR.into(),
        result: "the weir was never loaded: no approaching flow to assess".into(),
        difference: String::new(),
        band: "k in 1–2".into(),
        pass: None,
        options,
    }
}

/// The row of an option whose weir was loaded (`peak`, Pa) with no stream at the probe.
fn no_stream_row(model: FlumeModel, peak: Real, a: &Assessment, options: String) -> Check {
    Check {
        case: "flume_options".into(),
        quantity: format!("1 cm weir, {}", model.describe()),
        reference: PAPER_WEIR.into(),
        result: format!(
            "no stream reached the probe while the weir was loaded (k not defined); peak {peak:.0} Pa, largest dead zone {:.1} cm",
            100.0 * a.dead_zone_max_length_m
        ),
        difference: String::new(),
        band: "k in 1–2".into(),
        pass: None,
        options,
    }
}

/// The row of an option assessed in full (`a`, with the weir's `peak` pressure, Pa).
fn assessed_row(model: FlumeModel, peak: Real, a: &Assessment, options: String) -> Check {
    let k = a.k_peak;
    Check {
        case: "flume_options".into(),
        quantity: format!("1 cm weir, {}", model.describe()),
        reference: PAPER_WEIR.into(),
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
        difference: format!(
            "ρv² {:+.0} % of 150 Pa",
            100.0 * (a.rho_v2_pa / 150.0 - 1.0)
        ),
        band: "k in 1–2".into(),
        pass: None,
        options,
    }
}

impl Validator {
    /// The 1 cm weir at 30° with each model option: k, ρv², dead zone, approach flow.
    pub(in crate::validate) fn flume_options(&mut self) -> Result<(), ValidateError> {
        let runs = option_runs(&self.flume);
        for (model, ran) in MODELS.into_iter().zip(self.run_all(&runs)) {
            let row = self.option_row(model, ran)?;
            self.checks.push(row);
        }
        Ok(())
    }

    /// The row of `model` from its run `ran`; for the Coulomb bed with and without tension,
    /// and for the elastic–plastic μ(I) material, Figs. 6–7's rows and plots first.
    fn option_row(
        &mut self,
        model: FlumeModel,
        ran: Result<Ran, ValidateError>,
    ) -> Result<Check, ValidateError> {
        let options = model.options_at_weir(self.flume);
        // A run that stops is a failed row of its own; the other options still report.
        let ran = match ran {
            Ok(ran) => ran,
            Err(e) => return Ok(failed_row(model, &e, options)),
        };
        let a = ran
            .summary
            .structures
            .first()
            .and_then(|s| s.assessment.clone());
        let Some(a) = a else {
            // No loaded time at the weir: the row says so rather than vanishing.
            return Ok(unloaded_row(model, options));
        };
        if matches!(
            model,
            FlumeModel::MohrCoulombCoulombBed
                | FlumeModel::MohrCoulombTension
                | FlumeModel::MuIElastoplasticCoulombBed
        ) {
            self.weir_profile_and_pressure(&ran, model, &options, a.rest_speed_m_s)?;
        }
        let peak = ran.summary.structures[0].peak_pressure_pa;
        if !(a.rho_v2_pa > 0.0 && a.rho_v2_pa.is_finite()) {
            // Loaded, but no stream reached the probe: k = P/(ρv²) has no denominator.
            return Ok(no_stream_row(model, peak, &a, options));
        }
        Ok(assessed_row(model, peak, &a, options))
    }
}
