//! `talus validate`: the verification and validation cases against their references, a
//! line per check on stderr and the validation report.

use std::path::PathBuf;

use anyhow::anyhow;
use talus::sph::params::ViscousStep;
use talus::validate::{FlumeNumerics, ValidateOptions, Validation};

use super::exit::CliError;

/// Arguments of `talus validate`.
#[derive(clap::Args)]
pub struct ValidateArgs {
    /// The CI-sized subset (a few minutes) instead of the whole set.
    #[arg(long)]
    pub quick: bool,
    /// Report directory. Default: validation/quick or validation/full.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Only this case of the set (repeat for several), e.g. `flume_weirs`.
    #[arg(long = "case")]
    pub cases: Vec<String>,
    /// Runs of one case at once, sharing the threads (a sweep of small scenes goes
    /// faster as one-thread runs side by side; results do not change).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Particle spacing of the flume cases (m). Default 0.0015 (Table 1).
    #[arg(long)]
    pub flume_dx: Option<f64>,
    /// Speed of sound of the flume cases (m/s). Default 20 (Table 1); the frictionless bed's
    /// run raises it to ten times its stream's free-fall speed at the weir.
    #[arg(long)]
    pub flume_sound_speed: Option<f64>,
    /// numerics.viscous_step of the flume cases: cap_viscosity (default) or limit_step.
    #[arg(long)]
    pub flume_viscous_step: Option<String>,
}

/// Runs the cases, prints every check and writes the report; a result outside its band is
/// [`CliError::Stopped`].
pub fn validate(args: ValidateArgs) -> Result<(), CliError> {
    let dir = args.out.unwrap_or_else(|| {
        PathBuf::from("validation").join(if args.quick { "quick" } else { "full" })
    });
    let options = ValidateOptions {
        full: !args.quick,
        cases: args.cases,
        threads: args.threads,
        jobs: args.jobs,
        flume: flume_numerics(
            args.flume_dx,
            args.flume_sound_speed,
            args.flume_viscous_step.as_deref(),
        )?,
    };
    let mut progress = |case: &str| eprintln!("  case {case} …");
    let v = talus::validate::validate(&dir, &options, &mut progress)?;
    say_checks(&v);
    eprintln!("report: {}", v.report.display());
    if v.passed() {
        Ok(())
    } else {
        Err(CliError::Stopped(anyhow!("a result left its band")))
    }
}

/// The flume cases' numerics: the library's defaults, less what the flags give.
fn flume_numerics(
    dx: Option<f64>,
    sound_speed: Option<f64>,
    viscous_step: Option<&str>,
) -> Result<FlumeNumerics, CliError> {
    let mut flume = FlumeNumerics::default();
    for (flag, value) in [("--flume-dx", dx), ("--flume-sound-speed", sound_speed)] {
        if let Some(v) = value
            && !(v > 0.0 && v.is_finite())
        {
            return Err(CliError::Input(anyhow!(
                "{flag} must be a positive number, got {v}"
            )));
        }
    }
    flume.dx = dx.unwrap_or(flume.dx);
    flume.sound_speed = sound_speed.unwrap_or(flume.sound_speed);
    if let Some(key) = viscous_step {
        flume.viscous_step = match key {
            "limit_step" => ViscousStep::LimitStep,
            "cap_viscosity" => ViscousStep::CapViscosity,
            other => {
                return Err(CliError::Input(anyhow!(
                    "--flume-viscous-step must be limit_step or cap_viscosity, got {other:?}"
                )));
            }
        };
    }
    Ok(flume)
}

/// One line per check: pass, FAIL or info, the result against its reference and band.
fn say_checks(v: &Validation) {
    for c in &v.checks {
        let mark = match c.pass {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "info",
        };
        eprintln!(
            "  [{mark}] {}: {} — talus {} against {} ({}; band {})",
            c.case, c.quantity, c.result, c.reference, c.difference, c.band
        );
    }
}
