//! The flume's velocity profiles: a station's window profile, the flow it carries, and the
//! three layers of the paper's Fig. 6.

use super::super::ValidateError;
use super::super::jobs::Ran;
use crate::math::Real;
use crate::measure::velocity_profile::{Layer, mean_velocity, rest_depth};

/// A layer of a profile holding at least this fill (a tenth of a full layer's mass) is part of
/// the flow; sparser layers are splashes above it.
pub(super) const FLOWING_FILL: Real = 0.1;

/// The window profile of station `name` in the run's `velocity_profiles.csv`, lowest first.
pub(super) fn window_layers(ran: &Ran, name: &str) -> Result<Vec<Layer>, ValidateError> {
    let t = ran.table("flume", "velocity_profiles.csv")?;
    let station = t.column("station");
    let (from, to) = (t.numbers("t_from_s"), t.numbers("t_to_s"));
    let (eta, u, fill) = (
        t.numbers("eta_m"),
        t.numbers("u_along_m_s"),
        t.numbers("fill"),
    );
    // The window's rows are those whose times differ; instants have t_from = t_to. A missing
    // column leaves no rows (zip stops at the shortest).
    Ok(t.rows
        .iter()
        .zip(from.iter().zip(&to))
        .zip(eta.iter().zip(u.iter().zip(&fill)))
        .filter(|((row, (a, b)), _)| b > a && station.is_some_and(|c| row[c] == name))
        .map(|(_, (&eta, (&u_along, &fill)))| Layer {
            eta,
            u_along,
            fill,
            ..Layer::default()
        })
        .collect())
}

/// The flow at the run's `probe` station over its window: (depth at rest density Σ fill · Δx,
/// depth-averaged velocity along the bed).
pub(super) fn station_flow(ran: &Ran, dx: Real) -> Result<(Real, Real), ValidateError> {
    let layers = window_layers(ran, "probe")?;
    Ok((rest_depth(&layers, dx), mean_velocity(&layers)))
}

/// The three layers of the paper's Fig. 6 in a window profile, read off its flowing layers
/// (fill ≥ 0.1, a tenth of a full layer's mass; sparser layers above are splashes): the
/// near-rest layer (u ≤ `rest_speed` from the bed up), the plug (from the top down, u within
/// 10 % of the top dense layer's), and the sheared layer between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ThreeLayers {
    /// Thickness of the near-rest layer (m).
    pub(super) rest: Real,
    /// Thickness of the sheared layer (m).
    pub(super) sheared: Real,
    /// Thickness of the plug (m).
    pub(super) plug: Real,
    /// Speed of the plug's top (m/s).
    pub(super) u_top: Real,
}

impl ThreeLayers {
    /// The three layers of `layers` (spacing `dx`), near rest up to `rest_speed` (m/s).
    pub(super) fn of(layers: &[Layer], dx: Real, rest_speed: Real) -> Self {
        let flowing: Vec<&Layer> = layers.iter().filter(|l| l.fill >= FLOWING_FILL).collect();
        let u_top = flowing.last().map_or(Real::NAN, |l| l.u_along);
        let rest = flowing
            .iter()
            .take_while(|l| l.u_along.abs() <= rest_speed)
            .count();
        let plug = flowing
            .iter()
            .rev()
            .take_while(|l| (l.u_along - u_top).abs() <= 0.1 * u_top.abs())
            .count()
            .min(flowing.len() - rest);
        let sheared = flowing.len() - rest - plug;
        Self {
            rest: rest as Real * dx,
            sheared: sheared as Real * dx,
            plug: plug as Real * dx,
            u_top,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(k: usize, u_along: Real, fill: Real) -> Layer {
        Layer {
            eta: (k as Real + 0.5) * 0.001,
            u_along,
            fill,
            ..Layer::default()
        }
    }

    #[test]
    fn three_layers_are_read_bottom_up_and_top_down_and_splashes_left_out() {
        // Two layers near rest, two sheared, two within 10 % of the top, one splash.
        let layers = [
            layer(0, 0.01, 0.9),
            layer(1, 0.04, 0.8),
            layer(2, 0.6, 0.7),
            layer(3, 1.2, 0.6),
            layer(4, 1.85, 0.5),
            layer(5, 2.0, 0.3),
            layer(6, 3.0, 0.05),
        ];
        let t = ThreeLayers::of(&layers, 0.001, 0.05);
        assert_eq!((t.rest, t.sheared, t.plug), (0.002, 0.002, 0.002));
        assert_eq!(t.u_top, 2.0);
        // A flow still accelerating at its top has a one-layer plug; a dead column has no
        // sheared layer and no plug beyond the near-rest layers.
        let t = ThreeLayers::of(&layers[..5], 0.001, 0.05);
        assert_eq!(t.plug, 0.001);
        let t = ThreeLayers::of(&layers[..2], 0.001, 0.05);
        assert_eq!((t.rest, t.sheared, t.plug), (0.002, 0.0, 0.0));
    }
}
