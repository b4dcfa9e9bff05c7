//! The water dam break against Martin & Moyce (1952).

use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

/// Martin & Moyce (1952), column of width a and height 2a: (T, Z) with T = t √(2g/a),
/// Z = x/a (DESIGN.md §5).
pub const MARTIN_MOYCE: [(Real, Real); 5] = [
    (0.832, 1.217),
    (1.219, 1.474),
    (1.997, 2.292),
    (2.547, 2.995),
    (3.345, 4.134),
];

/// The water dam break a × 2a, a = 0.1 m, Δx = a/20, inviscid water with tension: the case of
/// `validate` and of tests/physics.rs.
pub const DAM_BREAK: &str = include_str!("scenes/dam_break.toml");

impl Validator {
    /// The water dam break against Martin & Moyce (1952), a = 0.1 m, Δx = a/20.
    pub(super) fn dam_break(&mut self) -> Result<(), ValidateError> {
        let ran = self.run("dam_break", DAM_BREAK)?;
        let table = ran.table("dam_break", "timeseries.csv")?;
        let (t, front) = (table.numbers("t_s"), table.numbers("front_s_m"));
        let scale = (2.0 * 9.81 / 0.1 as Real).sqrt();
        let mut chart = Chart::new("Dam break: front Z = x/a against T = t √(2g/a)", "T", "Z");
        chart.series.push(Series::line(
            "talus, Δx = a/20",
            t.iter()
                .zip(&front)
                .map(|(t, f)| (t * scale, f / 0.1))
                .collect(),
        ));
        chart.series.push(Series::dashed(
            "Martin & Moyce (1952)",
            MARTIN_MOYCE.to_vec(),
        ));
        for (tt, z_ref) in MARTIN_MOYCE {
            let k = t
                .iter()
                .enumerate()
                .min_by(|a, b| {
                    (a.1 - tt / scale)
                        .abs()
                        .total_cmp(&(b.1 - tt / scale).abs())
                })
                .map_or(0, |x| x.0);
            let z = front[k] / 0.1;
            let rel = (z - z_ref) / z_ref;
            self.checks.push(Check {
                case: "dam_break".into(),
                quantity: format!("front Z at T = {tt}"),
                reference: format!("Martin & Moyce (1952): {z_ref}"),
                result: format!("{z:.3}"),
                difference: format!("{:+.1} %", 100.0 * rel),
                band: "0 … +20 % (the instantly released inviscid model leads the experiment)"
                    .into(),
                pass: Some((0.0..0.20).contains(&rel)),
                options: "inviscid water with tension, α = 0.01, Δx = a/20, c = 20 m/s".into(),
            });
        }
        self.figure(
            "dam_break",
            "Dam-break front against Martin & Moyce",
            &chart,
        )
    }
}
