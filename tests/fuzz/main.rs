//! Seeded mutation fuzzing of every reader of user files: the scenario (through
//! `Scenario::load` and `Scene::build`), the ESRI ASCII grid, the GeoTIFF, the flow paths (CSV,
//! GeoJSON, shapefile), the release polygons (GeoJSON) and the profile CSV.
//!
//! Each target first reads its corpus, `tests/corpus/<target>/`, as it is: files cut from the
//! shipped terrain and scenarios, and every input that once was a finding. Then it reads
//! mutations of those files (`mutate`): a fixed seed per target, so a run is reproducible, and
//! a case count that keeps the binary well inside CI's budget. Every case must end in an
//! accepted input that satisfies what the reader promises, or in the reader's typed error with
//! a message naming the file; never a panic, and never an allocation past the target's limit,
//! which a counting global allocator (`alloc`) measures.
//!
//! `TALUS_FUZZ_CASES=100000 cargo test --release --test fuzz` runs a longer campaign;
//! `TALUS_FUZZ_SEED=<any text>` a different one. docs/development.md says how to add a finding
//! to the corpus.

mod alloc;
mod harness;
mod mutate;

use std::path::Path;
use std::sync::OnceLock;

use harness::{Target, campaign};
use talus::scenario::scene::{BYTES_PER_PARTICLE, MAX_PROFILE_BINS};
use talus::scenario::{Scenario, Scene};
use talus::terrain::extract::Sample;
use talus::terrain::grid::Grid;
use talus::terrain::profile::Profile;
use talus::terrain::{path, read_dem, release_area};

#[global_allocator]
static COUNTING: alloc::Counting = alloc::Counting;

const MIB: usize = 1 << 20;

/// What a text reader may allocate for an input of `len` bytes: 64 bytes per input byte and
/// 64 MiB besides. The readers hold the text (1 byte a byte), a grid of 8-byte values of
/// which each takes at least 2 bytes of text (the ASCII grid's own guard: 4 bytes a byte), a
/// JSON tree (serde_json: a 32-byte value for a number of 2 bytes or more, 16 bytes a byte) or
/// CSV records; 64 bytes a byte is four times the largest of them. The 64 MiB are for fixed
/// costs (buffers, the parsed tables); the largest peak measured over the corpus is far below.
fn text_limit(len: usize) -> usize {
    64 * MIB + 64 * len
}

/// What the GeoTIFF reader may allocate: a text reader's limit, and the decoder's buffer for one
/// tag's values or the image, which the reader keeps within what the file's bytes decode to
/// at the largest ratio of the compressions it reads (4096, LZW). The samples' copies as reals
/// come on top only for an image that really decodes to that size, a compression bomb that
/// mutation does not make; the seeds decode to a few times their size.
fn geotiff_limit(len: usize) -> usize {
    text_limit(len) + 4096 * len
}

/// Most particles a fuzzed scene may place: the shipped scenes place at most a few thousand.
/// The build is then bounded by the scene's own size checks: `MAX_PROFILE_BINS` bins of the
/// wall index and as many columns of the cell list (24 bytes each, `scene::size`), and
/// `BYTES_PER_PARTICLE` for each particle.
const MAX_BUILD_PARTICLES: u64 = 20_000;

fn scene_limit(len: usize) -> usize {
    text_limit(len)
        + 2 * 24 * MAX_PROFILE_BINS as usize
        + (BYTES_PER_PARTICLE * MAX_BUILD_PARTICLES) as usize
}

/// What an accepted grid must be: its sizes, a finite positive cell, a finite origin and far
/// corner, elevations finite or nodata; and it can be sampled.
fn check_grid(g: &Grid) {
    assert!(
        g.cols >= 2 && g.rows >= 2 && g.z.len() == g.cols * g.rows,
        "accepted {} values for {} × {} cells",
        g.z.len(),
        g.cols,
        g.rows
    );
    assert!(
        g.cell.is_finite() && g.cell > 0.0,
        "accepted a cell of {}",
        g.cell
    );
    let far = (
        g.x0 + (g.cols - 1) as f64 * g.cell,
        g.y0 + (g.rows - 1) as f64 * g.cell,
    );
    assert!(
        [g.x0, g.y0, far.0, far.1].iter().all(|v| v.is_finite()),
        "accepted a grid from ({}, {}) to {far:?}",
        g.x0,
        g.y0
    );
    if let Some(z) = g.z.iter().find(|z| z.is_infinite()) {
        panic!("accepted an elevation of {z}");
    }
    let _ = g.bilinear(0.5 * (g.x0 + far.0), 0.5 * (g.y0 + far.1));
    let _ = g.bilinear(far.0, far.1);
}

fn dem(file: &Path) -> Result<(), String> {
    check_grid(&read_dem(file).map_err(|e| e.to_string())?);
    Ok(())
}

fn scenario(file: &Path) -> Result<(), String> {
    let mut s = Scenario::load(file).map_err(|e| e.to_string())?;
    s.guards.max_particles = s.guards.max_particles.min(MAX_BUILD_PARTICLES);
    let most = s.guards.max_particles;
    let scene = Scene::build(s, file).map_err(|e| e.to_string())?;
    assert!(scene.derived.particles as u64 <= most);
    Ok(())
}

fn flow_path(file: &Path) -> Result<(), String> {
    let p = path::read(file).map_err(|e| e.to_string())?;
    assert!(p.vertices.len() >= 2);
    if let Some(v) = p
        .vertices
        .iter()
        .find(|(x, y)| !(x.is_finite() && y.is_finite()))
    {
        panic!("accepted a vertex {v:?}");
    }
    Ok(())
}

fn profile_csv(file: &Path) -> Result<(), String> {
    let p = Profile::from_csv(file).map_err(|e| e.to_string())?;
    assert!(p.s.len() >= 2 && p.s.len() == p.z.len());
    assert!(
        p.s.windows(2).all(|w| w[0] < w[1]),
        "accepted a chainage that does not grow"
    );
    assert!(p.s.iter().chain(&p.z).all(|v| v.is_finite()));
    Ok(())
}

/// Samples along both shipped AIMEC paths (avaAlr's, then avaWog's, chainage growing
/// throughout): a line that crosses both seeds' release polygons.
fn path_samples() -> &'static [Sample] {
    static SAMPLES: OnceLock<Vec<Sample>> = OnceLock::new();
    SAMPLES.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("terrain/avaframe");
        let mut out: Vec<Sample> = Vec::new();
        for f in [
            "avaAlr/avaAlr_path_aimec.csv",
            "avaWog/avaWog_path_aimec.csv",
        ] {
            let v = path::read(&root.join(f)).unwrap().vertices;
            for w in v.windows(2) {
                for k in 0..200 {
                    let t = k as f64 / 200.0;
                    let s = out.last().map_or(0.0, |p| p.s + 1.0);
                    let (x, y) = (
                        w[0].0 + t * (w[1].0 - w[0].0),
                        w[0].1 + t * (w[1].1 - w[0].1),
                    );
                    out.push(Sample { s, x, y, z: 0.0 });
                }
            }
        }
        out
    })
}

fn release_polygon(file: &Path) -> Result<(), String> {
    let (a, b) = release_area::s_range(file, path_samples()).map_err(|e| e.to_string())?;
    assert!(
        a.is_finite() && b.is_finite() && a < b,
        "accepted an s-range [{a}, {b}]"
    );
    Ok(())
}

fn any_file(_: &str) -> bool {
    true
}

#[test]
fn scenario_files() {
    campaign(&Target {
        name: "scenario",
        is_seed: |name| name.ends_with(".toml"),
        read: scenario,
        limit: scene_limit,
        cases: 2000,
    });
}

#[test]
fn esri_ascii_grids() {
    campaign(&Target {
        name: "ascii_grid",
        is_seed: any_file,
        read: dem,
        limit: text_limit,
        cases: 2000,
    });
}

#[test]
fn geotiffs() {
    campaign(&Target {
        name: "geotiff",
        is_seed: any_file,
        read: dem,
        limit: geotiff_limit,
        cases: 4000,
    });
}

#[test]
fn flow_paths() {
    campaign(&Target {
        name: "path",
        is_seed: any_file,
        read: flow_path,
        limit: text_limit,
        cases: 3000,
    });
}

#[test]
fn release_polygons() {
    campaign(&Target {
        name: "release_polygon",
        is_seed: any_file,
        read: release_polygon,
        limit: text_limit,
        cases: 2000,
    });
}

#[test]
fn profile_csvs() {
    campaign(&Target {
        name: "profile_csv",
        is_seed: any_file,
        read: profile_csv,
        limit: text_limit,
        cases: 2000,
    });
}

/// Each finding of the corpus, refused now with where and what: the fuzz campaign checks only
/// that a refusal names the file.
#[test]
fn each_finding_is_refused_naming_where_and_what() {
    type Read = fn(&Path) -> Result<(), String>;
    let findings: &[(&str, Read, &[&str])] = &[
        (
            "ascii_grid/finding_infinite_elevation.asc",
            dem,
            &[
                "line 6",
                "row 1 from the north, column 2",
                "expected an elevation",
            ],
        ),
        (
            "ascii_grid/finding_infinite_cellsize.asc",
            dem,
            &[
                "line 5",
                "`cellsize`: expected a finite number, found `inf`",
            ],
        ),
        (
            "ascii_grid/finding_fractional_ncols.asc",
            dem,
            &[
                "line 1",
                "`ncols`: expected a whole number of cells, found `2.5`",
            ],
        ),
        (
            "ascii_grid/finding_far_corner_overflows.asc",
            dem,
            &["2 × 2 cells of 1e300", "beyond the largest coordinate"],
        ),
        (
            "geotiff/finding_dimensions_past_the_strips.tif",
            dem,
            &[
                "entry 4 of the image directory (tag 259)",
                "past the file's 4441 bytes",
            ],
        ),
        (
            "path/finding_nan_vertex.shp",
            flow_path,
            &["vertex 6", "not a finite number (NaN)"],
        ),
        (
            "path/finding_point_count.shp",
            flow_path,
            &["record 1 counts", "points in"],
        ),
        (
            "path/finding_part_index.shp",
            flow_path,
            &["record 1 part 1: starts at point index"],
        ),
        (
            "scenario/finding_tall_structure.toml",
            scenario,
            &["structure[1].height = 4294967296", "bins of the wall index"],
        ),
        (
            "scenario/finding_thick_inlet.toml",
            scenario,
            &[
                "the inlet's buffer, inflow.thickness",
                "guards.max_particles",
            ],
        ),
    ];
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    for (file, read, needles) in findings {
        let message = read(&root.join(file)).expect_err(file);
        for n in *needles {
            assert!(message.contains(n), "{file}: `{n}` not in {message}");
        }
    }
    // A finding added to the corpus is added here too.
    for target in std::fs::read_dir(&root).unwrap() {
        let target = target.unwrap().path();
        if !target.is_dir() {
            continue;
        }
        for f in std::fs::read_dir(&target).unwrap() {
            let name = f.unwrap().file_name().to_string_lossy().into_owned();
            let rel = format!("{}/{name}", target.file_name().unwrap().to_string_lossy());
            assert!(
                !name.starts_with("finding_") || findings.iter().any(|(f, _, _)| *f == rel),
                "{rel} is not in the table of findings"
            );
        }
    }
}
