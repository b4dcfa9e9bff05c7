//! `talus validate`: the verification and validation cases against their references, a
//! line per check on stderr and the validation report.

use std::path::PathBuf;

use anyhow::anyhow;
use talus::sph::params::ViscousStep;
use talus::validate::{FlumeNumerics, ValidateOptions, Validation};

use super::exit::CliError;

/// `numerics.viscous_step` of the flume cases, spelled as in a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum ViscousStepArg {
    /// Cut the step to the viscous limit: the paper's model unchanged, about five times
    /// slower.
    LimitStep,
    /// Step at the acoustic and force limits and lower any apparent viscosity above what that
    /// step carries.
    CapViscosity,
}

impl From<ViscousStepArg> for ViscousStep {
    fn from(v: ViscousStepArg) -> Self {
        match v {
            ViscousStepArg::LimitStep => Self::LimitStep,
            ViscousStepArg::CapViscosity => Self::CapViscosity,
        }
    }
}

impl From<ViscousStep> for ViscousStepArg {
    fn from(v: ViscousStep) -> Self {
        match v {
            ViscousStep::LimitStep => Self::LimitStep,
            ViscousStep::CapViscosity => Self::CapViscosity,
        }
    }
}

/// Arguments of `talus validate`.
#[derive(clap::Args)]
pub struct ValidateArgs {
    /// The CI-sized subset (a few minutes) instead of the whole set.
    #[arg(long, conflicts_with = "stress")]
    pub quick: bool,
    /// The stress suite instead: scenes where SPH methods fail, each expected to hold or to
    /// stop with a named cause (docs/stress.md).
    #[arg(long)]
    pub stress: bool,
    /// Report directory. Default: validation/quick, validation/full or validation/stress; for
    /// one `--case` of the full set, validation/full/CASE (the committed layout: each case's
    /// report remade on its own when its code changes).
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Worker threads in all, shared by the `--jobs`; 0 uses all cores.
    #[arg(long, default_value_t = 0, value_parser = super::threads)]
    pub threads: usize,
    /// Only this case of the set (repeat for several), e.g. `flume_weirs`. The quick set:
    /// bagnold, paper_film, dam_break, depth_averaged, stream_on_wall; the full set adds
    /// flume_slopes, flume_weirs, flume_options and hand_over; the stress set's are listed in
    /// docs/stress.md.
    #[arg(long = "case")]
    pub cases: Vec<String>,
    /// Runs of one case at once, sharing the threads (a sweep of small scenes goes
    /// faster as one-thread runs side by side; results do not change).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Particle spacing of the flume cases (m); the default is Table 1's.
    #[arg(long, default_value_t = FlumeNumerics::default().dx, value_parser = super::positive)]
    pub flume_dx: f64,
    /// Speed of sound of the flume cases (m/s); the default is Table 1's. The frictionless
    /// bed's run raises it to ten times its stream's free-fall speed at the weir if it is
    /// lower.
    #[arg(
        long,
        default_value_t = FlumeNumerics::default().sound_speed,
        value_parser = super::positive
    )]
    pub flume_sound_speed: f64,
    /// numerics.viscous_step of the flume cases.
    #[arg(long, value_enum, default_value_t = FlumeNumerics::default().viscous_step.into())]
    pub flume_viscous_step: ViscousStepArg,
}

/// Runs the cases, prints every check and writes the report; a result outside its band is
/// [`CliError::Stopped`].
pub fn validate(args: ValidateArgs) -> Result<(), CliError> {
    let dir = args.out.unwrap_or_else(|| {
        let set = PathBuf::from("validation").join(match (args.stress, args.quick) {
            (true, _) => "stress",
            (false, true) => "quick",
            (false, false) => "full",
        });
        match args.cases.as_slice() {
            [case] if !args.stress && !args.quick => set.join(case),
            _ => set,
        }
    });
    let options = ValidateOptions {
        full: !args.quick,
        stress: args.stress,
        cases: args.cases,
        threads: args.threads,
        jobs: args.jobs,
        flume: FlumeNumerics {
            dx: args.flume_dx,
            sound_speed: args.flume_sound_speed,
            viscous_step: args.flume_viscous_step.into(),
        },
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
