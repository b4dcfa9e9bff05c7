//! The founding paper's flume (Lachamp et al. 2002): its scene, its numerics and the model
//! options compared on it. The cases: depth against slope (Fig. 3, `slopes.rs`), dead-zone
//! length against weir height (Fig. 5, `weirs.rs`), and the options on the 1 cm weir
//! (`options.rs`, with Figs. 6–7 in `profile_pressure.rs`).

use super::viscous_step_key;
use crate::math::Real;
use crate::sph::params::ViscousStep;
use crate::sph::rheology::ElastoplasticMuI;

mod layers;
mod options;
mod profile_pressure;
mod slopes;
mod weirs;

/// The numerics of the flume cases (`flume_slopes`, `flume_weirs`, `flume_options`).
/// Defaults: the founding paper's Table 1, with the viscous step lifted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlumeNumerics {
    /// Particle spacing Δx (m). Default 1.5e-3 (Table 1).
    pub dx: Real,
    /// Speed of sound c (m/s). Default 20 (Table 1); raised for the frictionless bed's
    /// faster stream (to ten times its free-fall speed at the weir, Monaghan's c ≥ 10 v_max).
    pub sound_speed: Real,
    /// How a step meets the viscous limit. Default `cap_viscosity`: at Table 1's ζ⁰_max the
    /// viscous limit is about five times tighter than the acoustic one, and the cap is what
    /// lets the flume set run in minutes; the validated bands are met with it (the dead zone's
    /// cap, 150 Pa·s, is lowered to ρ C h²/Δtₐ ≈ 31 Pa·s where it binds, in 1–3 % of the
    /// particle-steps). `limit_step` runs the paper's model unchanged, about five times slower.
    pub viscous_step: ViscousStep,
}

impl Default for FlumeNumerics {
    fn default() -> Self {
        Self {
            dx: 0.0015,
            sound_speed: 20.0,
            viscous_step: ViscousStep::CapViscosity,
        }
    }
}

impl FlumeNumerics {
    /// These numerics for `model` at `slope` (degrees): without bed friction the stream
    /// reaches the weir near free-fall speed, v² = u_in² + 2 g sin θ · 1.6 m (4 m/s at 30°),
    /// and the speed of sound is raised to 10 v if it is below, Monaghan's c ≥ 10 v_max
    /// (Monaghan 1994, J. Comput. Phys. 110), so that its impact compresses a particle by
    /// about v/c = 10 % rather than past the guard's 20 % (at c = 20 m/s a particle at the
    /// weir's foot reaches +20.1 % at the stream's first impact).
    fn for_model(self, model: FlumeModel, slope: Real) -> Self {
        if model != FlumeModel::MohrCoulombFrictionless {
            return self;
        }
        let u_in = FLUME_MASS_RATE / (FLUME_WIDTH * FLUME_DENSITY * FLUME_INFLOW_THICKNESS);
        let v2 = u_in * u_in + 2.0 * 9.81 * slope.to_radians().sin() * FLUME_WEIR_GROUND;
        Self {
            sound_speed: self.sound_speed.max((10.0 * v2.sqrt()).ceil()),
            ..self
        }
    }

    /// The numerics as a row's options state them.
    fn describe(&self) -> String {
        format!(
            "Δx = {} mm, c = {} m/s, viscous step {}",
            1000.0 * self.dx,
            self.sound_speed,
            viscous_step_key(self.viscous_step)
        )
    }
}

/// Model options compared on the flume.
#[derive(Clone, Copy, Debug, PartialEq)]
enum FlumeModel {
    /// The paper's model (Table 1) on a bed without friction.
    MohrCoulombFrictionless,
    /// The paper's model on a Coulomb bed, δ = 27°: the headline model.
    MohrCoulombCoulombBed,
    /// The Coulomb bed with the side walls' friction of the 5 cm wide flume.
    MohrCoulombSideWalls,
    /// μ(I) instead of the paper's rheology, with the Coulomb bed and side walls.
    MuISideWalls,
    /// The Coulomb bed with the equation of state's tension: Eq. 15 as the paper writes it,
    /// P = P₀ + c²(ρ − ρ₀) with P₀ = 0 and no clamp, so that a sheared, dilating particle
    /// arrangement is pulled back together; the yield stress still counts tension as zero.
    MohrCoulombTension,
    /// The elastic–plastic material with μ(I) as its yield (`mu_i_elastoplastic`, its
    /// defaults: Jop et al.'s glass beads) on the Coulomb bed, with its own numerics defaults:
    /// the granular model the README recommends at every scale, beside Table 1's.
    MuIElastoplasticCoulombBed,
}

impl FlumeModel {
    /// The model's key in a run's name.
    fn key(self) -> &'static str {
        match self {
            Self::MohrCoulombFrictionless => "mc_frictionless",
            Self::MohrCoulombCoulombBed => "mc_coulomb_bed",
            Self::MohrCoulombSideWalls => "mc_coulomb_bed_side_walls",
            Self::MuISideWalls => "mu_i_side_walls",
            Self::MohrCoulombTension => "mc_coulomb_bed_tension",
            Self::MuIElastoplasticCoulombBed => "mu_i_elastoplastic_coulomb_bed",
        }
    }

    /// The window (s) over which the run's 1 cm weir is assessed; the run ends with it. With
    /// tension the stream is dense and slow (its front moves at about 0.4 m/s) and reaches the
    /// weir, 1.6 m down the bed, after about 4 s; so is the elastic–plastic material's.
    fn window(self) -> [Real; 2] {
        match self {
            Self::MohrCoulombTension | Self::MuIElastoplasticCoulombBed => TENSION_WINDOW,
            _ => FLUME_WINDOW,
        }
    }
    /// The suffix of a run's or a plot's name: none for the headline model (the Coulomb bed),
    /// whose names stay as they were before the other models joined.
    fn suffix(self) -> String {
        match self {
            Self::MohrCoulombCoulombBed => String::new(),
            _ => format!("_{}", self.key()),
        }
    }

    /// The clause a row's quantity carries to say which model it is: none for the headline.
    fn which(self) -> String {
        match self {
            Self::MohrCoulombCoulombBed => String::new(),
            _ => format!(", {}", self.describe()),
        }
    }

    /// A chart legend's label.
    fn short(self) -> &'static str {
        match self {
            Self::MohrCoulombFrictionless => "frictionless bed",
            Self::MohrCoulombCoulombBed => "Coulomb bed",
            Self::MohrCoulombSideWalls => "Coulomb bed, side walls",
            Self::MuISideWalls => "μ(I), side walls",
            Self::MohrCoulombTension => "Coulomb bed, with the EOS's tension",
            Self::MuIElastoplasticCoulombBed => "elastic–plastic μ(I), Coulomb bed",
        }
    }

    /// The model as a row's options state it.
    fn describe(self) -> String {
        match self {
            Self::MohrCoulombFrictionless => "paper's Mohr–Coulomb (Table 1), frictionless bed",
            Self::MohrCoulombCoulombBed => "paper's Mohr–Coulomb, Coulomb bed δ = 27°",
            Self::MohrCoulombSideWalls => {
                "paper's Mohr–Coulomb, Coulomb bed δ = 27°, side walls W = 5 cm"
            }
            Self::MuISideWalls => "μ(I), Coulomb bed δ = 27°, side walls W = 5 cm",
            Self::MohrCoulombTension => {
                "paper's Mohr–Coulomb, Coulomb bed δ = 27°, with the EOS's tension (Eq. 15 unclamped; the yield counts tension as zero)"
            }
            Self::MuIElastoplasticCoulombBed => {
                // The material's own defaults, which the run's scenario leaves to it.
                let m = ElastoplasticMuI::default();
                return format!(
                    "elastic–plastic μ(I) (Jop et al. beads: arctan μ_s = {}°, arctan μ₂ = {}°, d = {:.2} mm; its numerics defaults: tension, density diffusion δ = 1, measured wall gradient, no density filter, a = 0.1), Coulomb bed δ = 27°",
                    m.static_angle,
                    m.limit_angle,
                    1000.0 * m.grain_diameter
                );
            }
        }
        .to_string()
    }

    /// The row's options for this model at the weirs' slope: the model and its numerics.
    fn options_at_weir(self, numerics: FlumeNumerics) -> String {
        format!(
            "{}; {}",
            self.describe(),
            numerics.for_model(self, FLUME_WEIR_SLOPE).describe()
        )
    }
}

/// The founding paper's flume: its hopper's mass flow rate (kg/s).
const FLUME_MASS_RATE: Real = 0.35;
/// The flume's width (m).
const FLUME_WIDTH: Real = 0.05;
/// The glass beads' bulk density ρ₀ (kg/m³, Table 1).
const FLUME_DENSITY: Real = 1500.0;
/// Thickness of the inflow's stream at the inlet (m).
const FLUME_INFLOW_THICKNESS: Real = 0.015;
/// Ground length from the top of the flume to a weir (m): 0.8 of its 2 m.
const FLUME_WEIR_GROUND: Real = 1.6;
/// The flume's slope in the runs with a weir (°): the paper's Figs. 5–7.
const FLUME_WEIR_SLOPE: Real = 30.0;
/// Half width of the flume's station strip (m): 10 cm along x, over which the stream's speed
/// changes by 2–3 % (Δu/u = g (sin θ − tan δ cos θ) Δs/u² at 1.6–2 m/s, 29–33°), linearly,
/// so the centred mean is the centre's to first order, with 0.1 m/(2Δx) times the samples of
/// a strip two spacings wide (33 times at Δx = 1.5 mm).
const STATION_HALF_WIDTH: Real = 0.05;
/// The station 1 cm upstream of a weir's face (Fig. 6), 5 mm either side: inside the 1 cm
/// weir's dead zone (2–4 cm long), and wide enough that a layer at rest holds about seven
/// particles rather than one to three (its fill then comes in steps of 15 %, not 43 %).
const BEFORE_WEIR: &str = "before the weir";
/// That station's half width (m).
const BEFORE_WEIR_HALF_WIDTH: Real = 0.005;
/// The window over which the flume's profiles and the pressure plateau are averaged (s); the
/// runs with a weir end with it.
const FLUME_WINDOW: [Real; 2] = [2.0, 2.5];
/// The window of the flume without an obstacle (Fig. 3), at the end of a 4 s run (s). Under the
/// paper's model with a Coulomb bed no slope of 29–33° holds a steady uniform flow (tan θ
/// exceeds both tan δ and sin φ): material gathers in a slow layer on the bed, fastest on the
/// gentlest slopes, and the stream at the station deepens and slows for seconds. The slopes are
/// compared as late as the run allows, where the station's flux is nearest the inflow: over
/// 2–2.5 s it passed 80–93 % of it and 29° read 0.4 % shallower than 30°; over 3.5–4 s (29°
/// and 30°, measured) 93–95 %, 3.02 against 2.85 mm.
const SLOPES_WINDOW: [Real; 2] = [3.5, 4.0];
/// The window of the flume with the EOS's tension and of the elastic–plastic material
/// (`FlumeModel::window`), at the end of a 5 s run (s).
const TENSION_WINDOW: [Real; 2] = [4.5, 5.0];

/// The founding paper's flume (2 m, fed at 0.35 kg/s over 5 cm) at `slope`, with a weir of
/// height `weir` 1.6 m down the bed, under `model`, with `numerics` (for that model), run to
/// the end of `window` (s), with a station 1.2 m down the bed (and one before the weir)
/// averaging over `window`.
fn flume(
    slope: Real,
    weir: Option<Real>,
    model: FlumeModel,
    numerics: &FlumeNumerics,
    window: [Real; 2],
) -> String {
    let theta = slope.to_radians();
    let (length, drop) = (2.0 * theta.cos(), 2.0 * theta.sin());
    let rheology = match model {
        FlumeModel::MuISideWalls => "{ kind = \"mu_i\" }".to_string(),
        FlumeModel::MuIElastoplasticCoulombBed => "{ kind = \"mu_i_elastoplastic\" }".to_string(),
        _ => "{ kind = \"mohr_coulomb\", friction_angle = 27.0, cohesion = 0.0, critical_speed = 0.2, zeta_max_rest = 150.0, zeta_max_flow = 0.5 }".to_string(),
    };
    let bed = match model {
        FlumeModel::MohrCoulombFrictionless => "{ kind = \"none\" }",
        _ => "{ kind = \"coulomb\", angle = 27.0 }",
    };
    let channel = match model {
        FlumeModel::MohrCoulombSideWalls | FlumeModel::MuISideWalls => "[channel]\nwidth = 0.05\n",
        _ => "",
    };
    // With a weir, a second station 1 cm upstream of its face: the paper's Fig. 6.
    let weir = weir.map_or(String::new(), |h| {
        let face = FLUME_WEIR_GROUND / 2.0 * length;
        format!(
            "[[structure]]\nname = \"weir\"\ns = {face}\nheight = {h}\nprobe_distance = 0.3\n[[station]]\nname = \"{BEFORE_WEIR}\"\ns = {}\nwindow = [{}, {}]\nhalf_width = {BEFORE_WEIR_HALF_WIDTH}\n",
            face - 0.01,
            window[0],
            window[1]
        )
    });
    let station = 0.6 * length;
    let numerics = numerics.for_model(model, slope);
    let (dx, c) = (numerics.dx, numerics.sound_speed);
    let viscous_step = viscous_step_key(numerics.viscous_step);
    let [w0, w1] = window;
    let tension = if model == FlumeModel::MohrCoulombTension {
        "tension = true\n"
    } else {
        ""
    };
    format!(
        r#"title = "Lachamp et al. (2002) flume, {slope} degrees"
[terrain]
points = [[0.0, {drop}], [{length}, 0.0]]
upstream_wall = 0.1
[material]
density = {FLUME_DENSITY}
rheology = {rheology}
[bed]
friction = {bed}
{channel}[numerics]
dx = {dx}
sound_speed = {c}
viscous_step = "{viscous_step}"
{tension}[inflow]
total_mass_rate = {FLUME_MASS_RATE}
width = {FLUME_WIDTH}
thickness = {FLUME_INFLOW_THICKNESS}
[[station]]
name = "probe"
s = {station}
window = [{w0}, {w1}]
half_width = {STATION_HALF_WIDTH}
{weir}[end]
time = {w1:?}
[output]
interval = 0.01
snapshot_every = 0
"#
    )
}

/// The mean of `v` and its (population) standard deviation; NaN for no samples.
fn mean_sd(v: &[Real]) -> (Real, Real) {
    let n = v.len() as Real;
    let mean = v.iter().sum::<Real>() / n;
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<Real>() / n).sqrt();
    (mean, sd)
}
