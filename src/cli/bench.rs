//! `talus bench`: solver throughput on a water dam break and a granular flume block, one CSV
//! row on stdout per case, particle count and thread count.

use talus::bench::BenchRow;

use super::exit::CliError;

/// A `talus bench` case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum BenchCase {
    /// A water column a × 2a (a = 0.1 m) in a closed tank.
    DamBreak,
    /// A block of glass beads on the paper's 30° flume, Table 1 rheology,
    /// frictionless bed.
    Granular,
    /// The same block, elastic–perfectly-plastic (Drucker–Prager, φ = 27°).
    GranularDruckerPrager,
    /// The same block, elastic–plastic with μ(I) as its yield, with tension and density
    /// diffusion.
    GranularMuIElastoplastic,
    /// The depth-averaged model on the shipped avaAlr and avaWog paths, from release to rest
    /// (`--sizes`: particles over the release, e.g. 400; `--steps` and `--flow-time` unused).
    DepthAveraged,
}

impl BenchCase {
    /// The case's name in the library and in the CSV's `case` column.
    fn name(self) -> &'static str {
        match self {
            Self::DamBreak => "dam break",
            Self::Granular => "granular flume",
            Self::GranularDruckerPrager => "granular flume (Drucker–Prager)",
            Self::GranularMuIElastoplastic => "granular flume (elastic–plastic μ(I))",
            Self::DepthAveraged => "depth-averaged",
        }
    }

    /// The case's scenario (TOML) with about `n` particles.
    fn scenario(self, n: usize) -> String {
        match self {
            Self::DamBreak => talus::bench::dam_break_scenario(n),
            Self::Granular => talus::bench::granular_scenario(n),
            Self::GranularDruckerPrager => talus::bench::granular_drucker_prager_scenario(n),
            Self::GranularMuIElastoplastic => talus::bench::granular_mu_i_elastoplastic_scenario(n),
            Self::DepthAveraged => String::new(),
        }
    }
}

/// Arguments of `talus bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// Particle counts, comma-separated (each case lays out about that many).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "10000,100000,1000000",
        value_parser = super::at_least_one
    )]
    pub sizes: Vec<usize>,
    /// Thread counts, comma-separated; 0 uses all cores.
    #[arg(long, value_delimiter = ',', default_value = "1,2", value_parser = super::threads)]
    pub threads: Vec<usize>,
    /// Steps per timed batch.
    #[arg(long, default_value_t = 20, value_parser = super::at_least_one)]
    pub steps: usize,
    /// Timed batches (the figures are their medians).
    #[arg(long, default_value_t = 5, value_parser = super::at_least_one)]
    pub repeats: usize,
    /// Simulated time (s) to run before timing, so that the flow is under way: 0 times the
    /// first steps from the initial lattice; 0.1 has the dam-break column half collapsed
    /// (T = t √(2g/a) = 1.4) and the granular block sliding.
    #[arg(long, default_value_t = 0.0)]
    pub flow_time: f64,
    /// Cases, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "dam_break,granular")]
    pub cases: Vec<BenchCase>,
}

/// The CSV header on stdout.
const HEADER: &str = "case,particles,threads,flow_time_s,particle_steps_per_s,wall_s_per_simulated_s,bytes_per_particle,dt_s";

/// Measures every case at every size and thread count, printing each row as it is made; the
/// first case that cannot run stops the benchmark.
pub fn bench(args: BenchArgs) -> Result<(), CliError> {
    println!("{HEADER}");
    for &case in &args.cases {
        if case == BenchCase::DepthAveraged {
            approach(&args)?;
            continue;
        }
        for &n in &args.sizes {
            let toml = case.scenario(n);
            for &t in &args.threads {
                let r = talus::bench::measure(
                    case.name(),
                    &toml,
                    t,
                    args.steps,
                    args.repeats,
                    args.flow_time,
                )?;
                print_row(&r, args.flow_time);
            }
        }
    }
    Ok(())
}

/// The depth-averaged runout of each shipped path at each size and thread count: a row of
/// `HEADER` (its flow time the simulated time to rest, its wall time per simulated second and
/// mean step from the run to rest) and, on stderr, the runout and the wall time to rest.
fn approach(args: &BenchArgs) -> Result<(), CliError> {
    for path in &talus::bench::APPROACH_PATHS {
        for &n in &args.sizes {
            for &t in &args.threads {
                let r = talus::bench::approach_runout(path, n, t, args.repeats)?;
                println!(
                    "{},{},{},{:.1},{:.4e},{:.4e},,{:.3e}",
                    r.case,
                    r.particles,
                    r.threads,
                    r.simulated_s,
                    r.particle_steps_per_s,
                    r.wall_s / r.simulated_s,
                    r.simulated_s / r.steps as f64
                );
                eprintln!(
                    "  {}: runout s = {:.1} m, at rest after {:.1} s simulated ({} steps), {:.3} s wall (median of {}), {} threads",
                    r.case, r.runout_s_m, r.simulated_s, r.steps, r.wall_s, args.repeats, r.threads
                );
            }
        }
    }
    Ok(())
}

/// One CSV row of `HEADER`.
fn print_row(r: &BenchRow, flow_time: f64) {
    println!(
        "{},{},{},{},{:.4e},{:.4e},{:.1},{:.3e}",
        r.case,
        r.particles,
        r.threads,
        flow_time,
        r.particle_steps_per_s,
        r.wall_per_simulated_s,
        r.bytes_per_particle,
        r.dt
    );
}
