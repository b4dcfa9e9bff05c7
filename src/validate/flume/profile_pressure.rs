//! What one run of the 1 cm weir shows beyond its option's row: the velocity profile before
//! its face (the paper's Fig. 6), its face pressure against time (Fig. 7), and the force it
//! carries against the momentum balance of the approaching stream.

use super::super::jobs::Ran;
use super::super::{Check, ValidateError, Validator};
use super::layers::{FLOWING_FILL, ThreeLayers, window_layers};
use super::{BEFORE_WEIR, FLUME_WEIR_SLOPE, FlumeModel, mean_sd};
use crate::math::Real;
use crate::measure::velocity_profile::Layer;
use crate::output::plot::{Chart, Series};

/// The impact of a stream's front on a weir, by definition its first quarter second of
/// loading (s): 25 samples at the flume's 0.01 s output interval, enough for a mean with a
/// standard error.
const IMPACT_WINDOW: Real = 0.25;

/// The row of Fig. 6: the three layers of the window profile `layers` (spacing `dx`), near
/// rest up to `rest_speed`, under `model`.
fn profile_row(
    model: FlumeModel,
    options: &str,
    rest_speed: Real,
    dx: Real,
    layers: &[Layer],
) -> Check {
    let three = ThreeLayers::of(layers, dx, rest_speed);
    let [w0, w1] = model.window();
    let which = model.which();
    Check {
        case: "flume_options".into(),
        quantity: format!(
            "1 cm weir{which}: velocity profile 1 cm upstream of the face, mean over {w0}–{w1} s (Fig. 6)"
        ),
        reference: "the paper: a near-rest layer (≈ 0.05 m/s), a sheared layer, a plug ≈ 6 mm"
            .into(),
        result: format!(
            "near rest (u ≤ {rest_speed} m/s) {:.1} mm, sheared {:.1} mm, plug (within 10 % of {:.2} m/s) {:.1} mm; {} layers of fill ≥ {FLOWING_FILL}, {} sparser above",
            1000.0 * three.rest,
            1000.0 * three.sheared,
            three.u_top,
            1000.0 * three.plug,
            layers.iter().filter(|l| l.fill >= FLOWING_FILL).count(),
            layers.iter().filter(|l| l.fill < FLOWING_FILL).count(),
        ),
        difference: format!("plug {:+.1} mm", 1000.0 * three.plug - 6.0),
        band: "all three layers, the plug at least 2 Δx".into(),
        pass: Some(three.rest > 0.0 && three.sheared > 0.0 && three.plug >= 2.0 * dx - 1e-12),
        options: options.to_string(),
    }
}

/// Fig. 6's chart: every layer of the profile, and its flowing layers.
fn profile_chart(layers: &[Layer]) -> Chart {
    let mut chart = Chart::new(
        "1 cm weir: velocity 1 cm upstream of the face",
        "velocity along the bed u (m/s)",
        "height above the bed η (m)",
    );
    chart.series.push(Series::line(
        "talus, every layer",
        layers.iter().map(|l| (l.u_along, l.eta)).collect(),
    ));
    chart.series.push(Series::dashed(
        format!("talus, layers of fill ≥ {FLOWING_FILL}"),
        layers
            .iter()
            .filter(|l| l.fill >= FLOWING_FILL)
            .map(|l| (l.u_along, l.eta))
            .collect(),
    ));
    chart
}

/// Fig. 7's reading of the face's maximum pressure: the loading while the stream's front
/// strikes (its first `IMPACT_WINDOW` after arrival) against the plateau, mean against mean.
/// The series is spiky, not Gaussian (single particles strike the face), so no claim is made
/// on its largest value; the means are compared with their standard errors σ/√n (successive
/// 0.01 s samples are close to independent: the spikes last one or two samples).
struct Pressure {
    /// When the largest pressure was seen (s).
    t_peak: Real,
    /// The largest pressure (Pa).
    peak: Real,
    /// The first time the face is loaded (s).
    arrival: Real,
    /// Mean over the impact (Pa).
    impact: Real,
    /// Its standard error (Pa).
    se_i: Real,
    /// Mean over the plateau (Pa).
    mean: Real,
    /// Its standard error (Pa).
    se_p: Real,
    /// Standard error of their difference.
    se: Real,
}

impl Pressure {
    /// The reading of `pmax` (time, Pa) with the plateau over `[w0, w1]`.
    fn of(pmax: &[(Real, Real)], [w0, w1]: [Real; 2]) -> Self {
        let (t_peak, peak) = pmax
            .iter()
            .copied()
            .fold((Real::NAN, Real::NEG_INFINITY), |a, b| {
                if b.1 > a.1 { b } else { a }
            });
        let arrival = pmax.iter().find(|p| p.1 > 0.0).map_or(Real::NAN, |p| p.0);
        let stats = |t0: Real, t1: Real| {
            let v: Vec<Real> = pmax
                .iter()
                .filter(|p| p.0 >= t0 && p.0 <= t1)
                .map(|p| p.1)
                .collect();
            let (mean, sd) = mean_sd(&v);
            (mean, sd / (v.len() as Real).sqrt())
        };
        let (impact, se_i) = stats(arrival, arrival + IMPACT_WINDOW);
        let (mean, se_p) = stats(w0, w1);
        let se = (se_i * se_i + se_p * se_p).sqrt();
        Self {
            t_peak,
            peak,
            arrival,
            impact,
            se_i,
            mean,
            se_p,
            se,
        }
    }

    /// The row of Fig. 7 under `model`.
    fn row(&self, model: FlumeModel, options: &str) -> Check {
        let [w0, w1] = model.window();
        let (impact, mean, se) = (self.impact, self.mean, self.se);
        let which = model.which();
        Check {
            case: "flume_options".into(),
            quantity: format!("1 cm weir{which}: maximum face pressure against time (Fig. 7)"),
            reference: "the paper: a peak (≈ 250 Pa), then a lower plateau".into(),
            result: format!(
                "stream arrives {:.2} s; peak {:.0} Pa at {:.2} s; mean over the first {IMPACT_WINDOW} s {impact:.0} ± {:.0} Pa, over the plateau {w0}–{w1} s {mean:.0} ± {:.0} Pa (± standard errors)",
                self.arrival, self.peak, self.t_peak, self.se_i, self.se_p
            ),
            difference: format!(
                "impact {:+.1} standard errors above the plateau",
                (impact - mean) / se
            ),
            band: "the impact's mean above the plateau's by more than 3 standard errors".into(),
            pass: Some(impact - mean > 3.0 * se),
            options: options.to_string(),
        }
    }
}

impl Validator {
    /// The 1 cm weir's Fig. 6 (the velocity profile 1 cm upstream of its face: a near-rest
    /// layer, a sheared layer, a plug) and Fig. 7 (the maximum face pressure against time: a
    /// peak, then a lower plateau), from one run.
    pub(super) fn weir_profile_and_pressure(
        &mut self,
        ran: &Ran,
        model: FlumeModel,
        options: &str,
        rest_speed: Real,
    ) -> Result<(), ValidateError> {
        self.weir_profile(ran, model, options, rest_speed)?;
        self.weir_pressure(ran, model, options)
    }

    /// Fig. 6: the row and the plot of the profile before the weir.
    fn weir_profile(
        &mut self,
        ran: &Ran,
        model: FlumeModel,
        options: &str,
        rest_speed: Real,
    ) -> Result<(), ValidateError> {
        let layers = window_layers(ran, BEFORE_WEIR)?;
        let row = profile_row(model, options, rest_speed, self.flume.dx, &layers);
        self.checks.push(row);
        self.figure(
            &format!("weir_velocity_profile{}", model.suffix()),
            &format!(
                "Velocity profile before the 1 cm weir (Fig. 6){}",
                model.which()
            ),
            &profile_chart(&layers),
        )
    }

    /// Fig. 7: the row and the plot of the face pressure, with the momentum balance's row
    /// between them.
    fn weir_pressure(
        &mut self,
        ran: &Ran,
        model: FlumeModel,
        options: &str,
    ) -> Result<(), ValidateError> {
        let [w0, w1] = model.window();
        let (which, stem) = (model.which(), model.suffix());
        let pmax = ran
            .table("flume_options", "structures.csv")?
            .pairs("t_s", "w1_pmax_Pa");
        let pressure = Pressure::of(&pmax, [w0, w1]);
        self.checks.push(pressure.row(model, options));
        self.weir_momentum_balance(ran, model, options, &which)?;
        let mean = pressure.mean;
        let mut chart = Chart::new(
            "1 cm weir: maximum face pressure",
            "time t (s)",
            "maximum pressure on the face (Pa)",
        );
        chart.series.push(Series::line("talus", pmax));
        chart
            .series
            .push(Series::dashed("plateau mean", vec![(w0, mean), (w1, mean)]));
        self.figure(
            &format!("weir_pressure_vs_time{stem}"),
            &format!("Maximum face pressure against time (Fig. 7){which}"),
            &chart,
        )
    }

    /// What the weir carries over its plateau against the momentum balance of the stream the
    /// probe sees upstream, turned fully: F = ρhv² + ½ρgh² cos θ (the stream on a wall's
    /// balance, on a slope). A weir lower than the stream is overtopped (less), and the dead
    /// zone it holds on a bed steeper than δ leans on it (more), so the row reports and does
    /// not judge; with the approach's Froude number, on which the impact's overshoot depends.
    fn weir_momentum_balance(
        &mut self,
        ran: &Ran,
        model: FlumeModel,
        options: &str,
        which: &str,
    ) -> Result<(), ValidateError> {
        let [w0, w1] = model.window();
        let (loads, probes) = (
            ran.table("flume_options", "structures.csv")?,
            ran.table("flume_options", "probes.csv")?,
        );
        let in_window = |t: &[Real]| -> Vec<usize> {
            (0..t.len()).filter(|&k| t[k] >= w0 && t[k] <= w1).collect()
        };
        let (t_f, f) = (loads.numbers("t_s"), loads.numbers("w1_normal_N_per_m"));
        let k_f = in_window(&t_f);
        let f = k_f.iter().map(|&k| f[k]).sum::<Real>() / k_f.len() as Real;
        let t_p = probes.numbers("t_s");
        let (h, rho, v) = (
            probes.numbers("w1_depth_m"),
            probes.numbers("w1_density_kg_m3"),
            probes.numbers("w1_velocity_m_s"),
        );
        let (g, cos_theta) = (9.81, FLUME_WEIR_SLOPE.to_radians().cos());
        // The balance sample by sample, then its mean: the mean force of a stream whose
        // depth and speed vary (and which may leave the probe empty at times).
        let k_p = in_window(&t_p);
        let expected = k_p
            .iter()
            .map(|&k| rho[k] * h[k] * v[k] * v[k] + 0.5 * rho[k] * g * h[k] * h[k] * cos_theta)
            .sum::<Real>()
            / k_p.len() as Real;
        // The stream the probe saw, over the samples in which it held some.
        let flowing: Vec<usize> = k_p.iter().copied().filter(|&k| h[k] > 0.0).collect();
        let flowing_mean =
            |x: &[Real]| flowing.iter().map(|&k| x[k]).sum::<Real>() / flowing.len() as Real;
        let (h, rho, v) = (flowing_mean(&h), flowing_mean(&rho), flowing_mean(&v));
        let froude = v / (g * h * cos_theta).sqrt();
        self.checks.push(Check {
            case: "flume_options".into(),
            quantity: format!(
                "1 cm weir{which}: normal force on the weir over the plateau {w0}–{w1} s (N/m)"
            ),
            reference: format!(
                "a stream turned fully, ρhv² + ½ρgh² cos θ from the probe's h, ρ, v, sample by sample: {expected:.2} (the probe held a stream in {} of {} samples: h {:.1} mm, ρ {rho:.0} kg/m³, v {v:.2} m/s, Fr = v/√(g h cos θ) = {froude:.2})",
                flowing.len(),
                k_p.len(),
                1000.0 * h
            ),
            result: format!("{f:.2}"),
            difference: format!("{:+.0} %", 100.0 * (f / expected - 1.0)),
            band: "reported: the weir is overtopped (less) and holds a dead zone on a bed steeper than δ (more)".into(),
            pass: None,
            options: options.to_string(),
        });
        Ok(())
    }
}
