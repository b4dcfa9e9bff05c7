//! The periodic strip of the steady-film cases (`bagnold`, `paper_film`): its scene, and the
//! layer-averaged velocity read off its final particles.

use crate::math::Real;

/// A periodic strip 20 spacings long (whole spacings, so the lattice joins across the ends)
/// with a layer released at rest on a no-slip bed. No artificial viscosity: the rheology
/// dissipates, and Monaghan's term adds a shear stress of about α c h ρ γ̇/8, of the order of
/// μ(I) P near the free surface where P → 0 (Bagnold at h/10 from rest, steady at 12 s: RMS
/// 7.7 % with the paper's α = 0.01, 5.0 % with α = 0), and 7 % of the paper's ζ¹_max.
pub struct PeriodicStrip<'a> {
    /// The scenario's title.
    pub title: &'a str,
    /// Slope (degrees).
    pub slope_deg: Real,
    /// Density ρ₀ (kg/m³).
    pub rho: Real,
    /// The `material.rheology` table, inline.
    pub rheology: &'a str,
    /// Particle spacing (m).
    pub dx: Real,
    /// Layer depth (m).
    pub h: Real,
    /// End time (s).
    pub time: Real,
    /// Output interval (s).
    pub interval: Real,
    /// Further `[numerics]` lines (TOML, each ending in a newline); empty for the validation
    /// cases.
    pub numerics: &'a str,
}

impl PeriodicStrip<'_> {
    /// Length of the strip (m).
    pub fn length(&self) -> Real {
        20.0 * self.dx
    }

    /// The strip's scenario (TOML).
    pub fn toml(&self) -> String {
        let Self {
            title,
            slope_deg,
            rho,
            rheology,
            dx,
            h,
            time,
            interval,
            numerics,
        } = self;
        let length = self.length();
        format!(
            r#"title = "{title}"
[terrain]
points = [[0.0, 0.0], [{length}, 0.0]]
[periodic]
slope = {slope_deg}
[material]
density = {rho}
rheology = {rheology}
[bed]
friction = {{ kind = "no_slip" }}
[numerics]
dx = {dx}
sound_speed = 15.0
gradient_correction = true
artificial_viscosity = {{ alpha = 0.0 }}
{numerics}[[release]]
s_start = 0.0
s_end = {length}
thickness = {h}
[end]
time = {time:?}
[output]
interval = {interval}
snapshot_every = 0
"#
        )
    }
}

/// Mean along-bed velocity of the final particles `(x, z, u)` in layers one spacing `dx`
/// thick, for a layer `n` spacings deep: `(z at the layer's centre, mean u)`, empty layers left
/// out.
pub(super) fn layer_means(particles: &[(Real, Real, Real)], dx: Real, n: u32) -> Vec<(Real, Real)> {
    let mut sums = vec![(0.0, 0usize); n as usize + 2];
    for &(_, z, u) in particles {
        let k = ((z / dx).max(0.0) as usize).min(sums.len() - 1);
        sums[k].0 += u;
        sums[k].1 += 1;
    }
    sums.iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(k, s)| ((k as Real + 0.5) * dx, s.0 / s.1 as Real))
        .collect()
}
