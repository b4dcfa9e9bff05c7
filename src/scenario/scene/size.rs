//! Sizes checked before they are allocated: the wall index and the cell list (one bin per
//! kernel support along the profile), the particles (the release blocks and the inlet over its
//! feeding time), the time steps and the output times. Each is estimated from the scenario and
//! refused with the key that sets it, the figure, and what would fit.

use super::Source;
use crate::math::Real;
use crate::scenario::ScenarioError;
use crate::scenario::release::block_size;
use crate::scenario::schema::Scenario;
use crate::sph::timestep::TimeStepLimits;
use crate::terrain::profile::Profile;

/// Most bins of the wall index, and columns of the cell list, along the profile: one per
/// kernel support. At 24 bytes a bin, 10 million take 240 MB; a 10 km path at a support of
/// 1 mm fits.
pub const MAX_PROFILE_BINS: u64 = 10_000_000;

/// Solver state a particle holds, at most (bytes): the largest measured over the shipped
/// scenarios is 430 (positions, velocities, densities, stresses, rates, the cell list and the
/// wall contacts), rounded up.
pub const BYTES_PER_PARTICLE: u64 = 500;

/// The bins along the profile (and the cell list's columns) at kernel support `support` (m).
pub(super) fn check_profile_bins(
    profile: &Profile,
    support: Real,
    dx: Real,
    src: Source,
) -> Result<(), ScenarioError> {
    let (s0, s1) = profile.s_range();
    let span = s1 - s0;
    let bins = (span + 2.0 * support) / support + 1.0;
    if bins > MAX_PROFILE_BINS as Real || !bins.is_finite() {
        let dx_fit = dx * bins / MAX_PROFILE_BINS as Real;
        return Err(src.invalid(format!(
            "numerics.dx = {dx:?} m: the profile spans {span:?} m, and the wall index and the cell list keep one bin per kernel support (2h = {support:.3e} m), {bins:.3e} bins, more than the {MAX_PROFILE_BINS} they take; numerics.dx ≥ {dx_fit:.3e} m, or a shorter profile (terrain.keep), would fit"
        )));
    }
    Ok(())
}

/// The bins of the wall index over `span` (m), the profile and the structure `key` of
/// height `height` (m): the structure rises along the bed's normal, so on a slope its top
/// leans out along the profile, by height · sin θ.
pub(super) fn check_structure_bins(
    key: &str,
    height: Real,
    span: (Real, Real),
    support: Real,
    src: Source,
) -> Result<(), ScenarioError> {
    let bins = (span.1 - span.0 + 2.0 * support) / support + 1.0;
    if bins > MAX_PROFILE_BINS as Real || !bins.is_finite() {
        return Err(src.invalid(format!(
            "{key}.height = {height:?} m: the structure rises normal to the bed and its walls reach from s = {:.3e} m to {:.3e} m, {bins:.3e} bins of the wall index at one per kernel support (2h = {support:.3e} m), more than the {MAX_PROFILE_BINS} it takes; a lower structure would fit",
            span.0, span.1
        )));
    }
    Ok(())
}

/// The particles the release blocks and the inlet will place (the inlet's over its feeding
/// time, `inflow.until` or `end.time`), against `guards.max_particles` and the memory the
/// machine has free; returns the estimate.
pub(super) fn check_particles(
    scenario: &Scenario,
    profile: &Profile,
    hydrograph: Option<&crate::sph::inflow::Hydrograph>,
    src: Source,
) -> Result<u64, ScenarioError> {
    let numerics = scenario.slice_numerics().map_err(|m| src.invalid(m))?;
    let dx = numerics.dx;
    let limit = scenario.guards.max_particles;
    let mut total: Real = 0.0;
    let mut largest = (String::new(), 0.0);
    for (k, r) in scenario.releases.iter().enumerate() {
        let (columns, layers) = block_size(profile, r.s_start, r.s_end, r.thickness, dx);
        let n = columns * layers;
        total += n;
        if n > largest.1 {
            largest = (format!("release[{}]", k + 1), n);
        }
    }
    if let Some(f) = &scenario.inflow {
        let feeding = f.until.unwrap_or(Real::INFINITY).min(scenario.end.time);
        let mass = scenario.material.density * dx * dx;
        let n = match hydrograph {
            // Its volume per metre of width, in particles of Δx².
            Some(h) => h.volume(feeding) / (dx * dx),
            None => f.rate_per_width() * feeding / mass,
        };
        total += n;
        if n > largest.1 {
            largest = ("inflow".into(), n);
        }
        // The inlet's buffer, rows across the depth by a kernel support and a spacing along
        // the bed, is filled at the start.
        let columns = (2.0 * numerics.h() / dx).ceil() + 1.0;
        let depth = hydrograph.map_or(f.thickness, |h| h.peaks().0);
        let buffer = super::inflow::inlet_rows(depth, dx) as Real * columns;
        total += buffer;
        if buffer > largest.1 {
            largest = ("the inlet's buffer, inflow.thickness".into(), buffer);
        }
    }
    let (what, _) = &largest;
    if total.is_nan() || total > limit as Real {
        let dx_fit = dx * (total / limit as Real).sqrt();
        return Err(src.invalid(format!(
            "the scene would place {total:.3e} particles (most of them {what}), more than guards.max_particles = {limit}; numerics.dx ≥ {dx_fit:.3e} m would fit, or raise guards.max_particles"
        )));
    }
    let bytes = total * BYTES_PER_PARTICLE as Real;
    if let Some(free) = available_memory()
        && bytes > free as Real
    {
        let dx_fit = dx * (bytes / free as Real).sqrt();
        return Err(src.invalid(format!(
            "the scene would place {total:.3e} particles (most of them {what}), about {:.1} GB of solver state, more than the {:.1} GB this machine has free; numerics.dx ≥ {dx_fit:.3e} m would fit",
            bytes / 1e9,
            free as Real / 1e9
        )));
    }
    Ok(total as u64)
}

/// The steps the run will take at least, `end.time`/Δt₀, against `guards.max_steps`, and
/// the output times, `end.time`/`output.interval`, against `guards.max_output_times`.
pub(super) fn check_run_length(
    scenario: &Scenario,
    limits: &TimeStepLimits,
    src: Source,
) -> Result<(), ScenarioError> {
    let t_end = scenario.end.time;
    let dt0 = limits.dt();
    let steps = t_end / dt0;
    let max_steps = scenario.guards.max_steps;
    if steps.is_nan() || steps > max_steps as Real {
        return Err(src.invalid(format!(
            "end.time = {t_end} s at a first step of {dt0:.3e} s (the {} limit) takes at least {steps:.3e} steps, more than guards.max_steps = {max_steps}; {}",
            limits.binding(),
            step_hint(limits.binding())
        )));
    }
    let interval = scenario.output.interval;
    let outputs = t_end / interval;
    let max_outputs = scenario.guards.max_output_times;
    if outputs.is_nan() || outputs > max_outputs as Real {
        return Err(src.invalid(format!(
            "output.interval = {interval} s over end.time = {t_end} s is {outputs:.3e} output times, more than guards.max_output_times = {max_outputs}; output.interval ≥ {:.3e} s would fit",
            t_end / max_outputs as Real
        )));
    }
    Ok(())
}

/// What sets the step of each limit.
fn step_hint(binding: &str) -> &'static str {
    match binding {
        "viscous" => {
            "the viscous limit C h² ρ/ζ is set by numerics.viscous_factor, material.density and the rheology's largest viscosity (numerics.viscous_step = \"cap_viscosity\" lifts it)"
        }
        "force" => "the force limit C √(h/g) is set by numerics.force_factor and numerics.gravity",
        _ => {
            "the acoustic limit C h/c is set by numerics.cfl, numerics.dx and numerics.sound_speed"
        }
    }
}

/// The memory this machine has free (bytes), when it says (Linux: `MemAvailable` in
/// `/proc/meminfo`).
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
