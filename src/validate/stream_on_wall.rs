//! A steady stream turned by a tall wall against the momentum balance.

use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

/// Inviscid water fed at q = 90 kg/(s·m) in a stream 3 cm deep (V = 3 m/s, Fr = 5.5) onto a
/// flat frictionless bed, turned upward by a tall wall 0.4 m downstream: the case of
/// `validate` and of tests/structures.rs.
pub const STREAM_ON_TALL_WALL: &str = include_str!("scenes/stream_on_tall_wall.toml");

impl Validator {
    /// A steady stream turned by a tall wall against the momentum balance.
    pub(super) fn stream_on_wall(&mut self) -> Result<(), ValidateError> {
        let ran = self.run("stream_on_wall", STREAM_ON_TALL_WALL)?;
        let (loads, probes) = (
            ran.table("stream_on_wall", "structures.csv")?,
            ran.table("stream_on_wall", "probes.csv")?,
        );
        let t = loads.numbers("t_s");
        let f = loads.numbers("w1_normal_N_per_m");
        let (h, rho, v) = (
            probes.numbers("w1_depth_m"),
            probes.numbers("w1_density_kg_m3"),
            probes.numbers("w1_velocity_m_s"),
        );
        let g = 9.81;
        // The stream's body arrives when the wall carries half the inlet's momentum flux q V
        // (the thin tongue ahead of its front loads it far less); tests/structures.rs reads
        // the same window.
        let momentum_flux = ran
            .summary
            .derived
            .inflow
            .as_ref()
            .map_or(Real::NAN, |i| i.mass_rate_kg_per_s_m * i.speed_m_s);
        let t_a = t
            .iter()
            .zip(&f)
            .find(|(_, f)| **f > 0.5 * momentum_flux)
            .map_or(Real::NAN, |(t, _)| *t);
        let window: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= t_a + 0.05 && t[k] <= t_a + 3.0 / g)
            .collect();
        let mean = |x: &[Real]| window.iter().map(|&k| x[k]).sum::<Real>() / window.len() as Real;
        let (fm, hm, rm, vm) = (mean(&f), mean(&h), mean(&rho), mean(&v));
        let expected = rm * hm * vm * vm + 0.5 * rm * g * hm * hm;
        let rel = (fm - expected) / expected;
        self.checks.push(Check {
            case: "stream_on_wall".into(),
            quantity: "normal force on the wall while it turns the stream (N/m)".into(),
            reference: format!("ρhv² + ½ρgh² = {expected:.1} from the probe's h, ρ, v"),
            result: format!("{fm:.1}"),
            difference: format!("{:+.1} %", 100.0 * rel),
            band: "±10 %".into(),
            pass: Some(rel.abs() < 0.10),
            options: "inviscid water, inflow 90 kg/(s·m), 3 cm at 3 m/s, Δx = 5 mm".into(),
        });
        let mut chart = Chart::new(
            "Steady stream turned by a tall wall",
            "time t (s)",
            "normal force (N per m of width)",
        );
        chart.series.push(Series::line(
            "talus",
            t.iter().copied().zip(f.iter().copied()).collect(),
        ));
        chart.series.push(Series::dashed(
            "ρhv² + ½ρgh²",
            vec![(t_a, expected), (t_a + 3.0 / g, expected)],
        ));
        self.figure("stream_on_wall", "Wall force of a steady stream", &chart)
    }
}
