//! The campaign of one target: its corpus run as it is, then seeded mutations of it, each case
//! checked for panics, for a refusal without a message naming the file, and for allocations
//! past the target's limit. A failing case is shrunk by proptest and written out for the
//! corpus.

use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

use crate::alloc::{self, Usage};
use crate::mutate::{Kind, Mutation, apply, mutations};

/// The allocation counters are process-wide: one target runs at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Cases per target unless `TALUS_FUZZ_CASES` says otherwise.
pub const ENV_CASES: &str = "TALUS_FUZZ_CASES";
/// Mixed into every target's seed when set, for a campaign other than CI's.
pub const ENV_SEED: &str = "TALUS_FUZZ_SEED";

/// A reader under test.
pub struct Target {
    /// Its folder under `tests/corpus/`.
    pub name: &'static str,
    /// Which files of the folder are seeds (the others are files the seeds name).
    pub is_seed: fn(&str) -> bool,
    /// Reads the file: Ok when accepted (the closure asserts what an accepted input must
    /// satisfy), Err with the message when refused.
    pub read: fn(&Path) -> Result<(), String>,
    /// The most a case may allocate, in one request and at its peak, for an input of this
    /// many bytes.
    pub limit: fn(usize) -> usize,
    /// Cases in CI.
    pub cases: u32,
}

/// A seed: its file name, extension, bytes and kind.
struct Seed {
    name: String,
    ext: String,
    bytes: Vec<u8>,
    kind: Kind,
}

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/corpus")
        .join(name)
}

/// Runs the target's corpus, then its mutation campaign; panics with the shrunk input of the
/// first finding.
pub fn campaign(t: &Target) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    quiet_cases();
    let started = Instant::now();
    // A folder that survives an abort, so that a refused allocation's input can be found.
    let work = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz")
        .join(t.name);
    std::fs::create_dir_all(&work).unwrap();
    let mut seeds = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(corpus(t.name))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !(t.is_seed)(&name) {
            // A file the seeds name: beside the input, as it is.
            std::fs::copy(&path, work.join(&name)).unwrap();
            continue;
        }
        let ext = path
            .extension()
            .map_or(String::new(), |e| e.to_string_lossy().into_owned());
        let kind = match ext.as_str() {
            "tif" | "tiff" | "shp" => Kind::Binary,
            _ => Kind::Text,
        };
        let bytes = std::fs::read(&path).unwrap();
        seeds.push(Seed {
            name,
            ext,
            bytes,
            kind,
        });
    }
    assert!(!seeds.is_empty(), "no seeds in tests/corpus/{}", t.name);
    let mut stats = Stats::default();
    // Every seed as it is: the shipped files, and every input that once was a finding.
    for s in &seeds {
        match case(t, &work, &s.ext, &s.bytes, &mut stats) {
            Err(why) => panic!("tests/corpus/{}/{}: {why}", t.name, s.name),
            // A shipped file that is refused would seed only refusals.
            Ok(accepted) => assert!(
                accepted || s.name.starts_with("finding_"),
                "tests/corpus/{}/{} is refused",
                t.name,
                s.name
            ),
        }
    }
    let cases = std::env::var(ENV_CASES)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(t.cases);
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 10_000,
        max_shrink_time: 120_000,
        ..Config::default()
    };
    let mut runner = TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &rng_seed(t.name)),
    );
    let kinds: Vec<Kind> = seeds.iter().map(|s| s.kind).collect();
    let strategy = (0..seeds.len()).prop_flat_map(move |i| (Just(i), mutations(kinds[i])));
    let stats = std::cell::RefCell::new(stats);
    let result = runner.run(&strategy, |(i, muts): (usize, Vec<Mutation>)| {
        let s = &seeds[i];
        let bytes = apply(&s.bytes, &muts);
        case(t, &work, &s.ext, &bytes, &mut stats.borrow_mut())
            .map(drop)
            .map_err(TestCaseError::fail)
    });
    if let Err(e) = result {
        let TestError::Fail(why, (i, muts)) = e else {
            panic!("{}: {e}", t.name)
        };
        let s = &seeds[i];
        let bytes = apply(&s.bytes, &muts);
        let found = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-findings");
        std::fs::create_dir_all(&found).unwrap();
        let file = found.join(format!("{}-{}.{}", t.name, s.name.replace('.', "_"), s.ext));
        std::fs::write(&file, &bytes).unwrap();
        panic!(
            "{}: a finding, from seed {} with mutations {muts:?}: {why}\nthe shrunk input is in {}: fix the reader, then add the file to tests/corpus/{}/\ninput (first 2000 bytes): {:?}",
            t.name,
            s.name,
            file.display(),
            t.name,
            String::from_utf8_lossy(&bytes[..bytes.len().min(2000)])
        );
    }
    let s = stats.into_inner();
    eprintln!(
        "fuzz {}: {} seeds, {cases} mutated cases ({} accepted, {} refused) in {:.1} s; largest peak {} bytes, slowest case {:.3} s",
        t.name,
        seeds.len(),
        s.accepted,
        s.refused,
        started.elapsed().as_secs_f64(),
        s.peak,
        s.slowest.as_secs_f64()
    );
}

/// The target's fixed seed: its name, mixed with `TALUS_FUZZ_SEED` when set.
fn rng_seed(name: &str) -> [u8; 32] {
    let mut seed = *b"talus fuzz: seeded, reproducible";
    let extra = std::env::var(ENV_SEED).unwrap_or_default();
    for (k, c) in name.bytes().chain(extra.bytes()).enumerate() {
        seed[k % 32] ^= c.rotate_left(k as u32 / 32);
    }
    seed
}

#[derive(Default)]
struct Stats {
    accepted: u32,
    refused: u32,
    peak: usize,
    slowest: Duration,
}

thread_local! {
    /// Whether this thread is running a case, whose panics are caught and reported with it.
    static IN_CASE: Cell<bool> = const { Cell::new(false) };
}

/// A panic hook that keeps quiet about a case's panics (a finding is reported once, shrunk,
/// rather than once per shrinking step) and prints every other panic as before.
fn quiet_cases() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_CASE.with(Cell::get) {
                default(info);
            }
        }));
    });
}

/// One case: `bytes` written as the input file and read; whether it was accepted, or what was
/// wrong.
fn case(
    t: &Target,
    work: &Path,
    ext: &str,
    bytes: &[u8],
    stats: &mut Stats,
) -> Result<bool, String> {
    let file = work.join(format!("input.{ext}"));
    std::fs::write(&file, bytes).unwrap();
    alloc::set_case_file(&file);
    let start = Instant::now();
    IN_CASE.with(|c| c.set(true));
    let (outcome, Usage { peak, largest }) =
        alloc::measure(|| catch_unwind(AssertUnwindSafe(|| (t.read)(&file))));
    IN_CASE.with(|c| c.set(false));
    stats.slowest = stats.slowest.max(start.elapsed());
    stats.peak = stats.peak.max(peak);
    let mut accepted = true;
    match outcome {
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            return Err(format!("panicked: {msg}"));
        }
        Ok(Err(message)) => {
            accepted = false;
            stats.refused += 1;
            // Bad input is an error naming the file (and the key, line or cell).
            if !message.contains(&format!("input.{ext}")) {
                return Err(format!("refused without naming the file: {message:?}"));
            }
        }
        Ok(Ok(())) => stats.accepted += 1,
    }
    let limit = (t.limit)(bytes.len());
    if largest > limit || peak > limit {
        return Err(format!(
            "allocated {largest} bytes in one request and {peak} at the peak, more than the limit of {limit} for an input of {} bytes",
            bytes.len()
        ));
    }
    Ok(accepted)
}
