//! Results along the path and on the map: the depth-averaged speed and impact pressure of the
//! envelopes, and a real-path run's points, table and GeoJSON in the DEM's coordinates.

mod common;

use std::path::Path;

use geo::{Euclidean, InterpolateLine, LineString};
use talus::measure::envelope::Envelopes;
use talus::run::{RunOptions, prepare, run_scene};

/// A block 10 rows deep sheared linearly, u = U (k + ½)/10 in row k: the bin's depth-averaged
/// speed is the mean over the rows, U/2, not the largest particle speed 0.95 U, and the
/// pressure is ρ (U/2)², not ρ U² or the mean of ρ u² (0.3325 ρ U²).
#[test]
fn the_pressure_envelope_is_of_the_depth_averaged_speed() {
    let mut scene = common::scene(
        r#"
[terrain]
points = [[0.0, 0.0], [0.3, 0.0]]
[material]
density = 1500.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.005
sound_speed = 20.0
[[release]]
s_start = 0.05
s_end = 0.25
thickness = 0.05
[end]
time = 0.01
"#,
    );
    let (u_top, rho) = (2.0, 1500.0);
    let solver = &mut scene.solver;
    let dx = 0.005;
    let p = solver.particles_mut();
    for i in 0..p.len() {
        // Row k has its centre at (k + ½) dx above the bed at z = 0.
        let row = (p.x[i].y / dx - 0.5).round();
        assert!((0.0..10.0).contains(&row), "row {row}");
        p.u[i] = talus::math::vec2(u_top * (row + 0.5) / 10.0, 0.0);
    }
    solver.evaluate();
    let mut e = Envelopes::new(solver, 2.0 * solver.numerics().h(), rho);
    e.observe(solver);
    // Bins wholly inside the block (a kernel support clear of its ends).
    let inside: Vec<usize> = (0..e.max_speed.len())
        .filter(|&k| e.s(k) > 0.07 && e.s(k) < 0.23)
        .collect();
    assert!(inside.len() >= 10, "{} bins inside", inside.len());
    for k in inside {
        let mean = e.max_mean_speed[k];
        // Sums of a few dozen equal terms: rounding only.
        assert!((mean - 0.5 * u_top).abs() < 1e-12, "mean speed {mean}");
        assert!((e.max_pressure[k] - rho * 0.25 * u_top * u_top).abs() < 1e-9);
        assert!((e.max_speed[k] - 0.95 * u_top).abs() < 1e-12);
    }
    // No bin upstream of the block saw material.
    assert_eq!(e.max_pressure[0], 0.0);
    assert_eq!(e.pressure_reach(1.0).map(|s| s < 0.26), Some(true));
}

/// The shipped real-path scenario for its first second: the summary's map points, the
/// envelopes' map columns and the GeoJSON's points lie where the AIMEC path line, walked
/// downhill, is at their chainage (computed here with geo, apart from talus's own map path).
#[test]
fn a_real_path_run_puts_its_runout_on_the_map_where_the_path_is() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = prepare(&root.join("scenarios/avaAlr_real_path.toml")).unwrap();
    scene.scenario.end.time = 1.0;
    let reversed = scene.derived.dem_profile.as_ref().unwrap().path_reversed;
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out_dir: dir.path().to_path_buf(),
        threads: 2,
        force: false,
        interrupt: None,
        checkpoint_every: None,
    };
    let outcome = run_scene(scene, &options, &mut |_, _| {}).unwrap();
    assert!(outcome.failure.is_none());

    // The path line as drawn, walked from its top.
    let text = std::fs::read_to_string(root.join("terrain/avaframe/avaAlr/avaAlr_path_aimec.csv"))
        .unwrap();
    let mut vertices: Vec<(f64, f64)> = common::data_rows(&text)
        .iter()
        .map(|r| (r[0], r[1]))
        .collect();
    if reversed {
        vertices.reverse();
    }
    let line: LineString<f64> = vertices.into();
    let on_path = |s: f64| {
        let p = Euclidean.point_at_distance_from_start(&line, s).unwrap();
        (p.x(), p.y())
    };
    // Map coordinates of ~10⁵ m: a few ulps of them, and the two ways of summing the length.
    let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1) < 1e-6;

    let map = outcome
        .summary
        .map
        .as_ref()
        .expect("a DEM run has map points");
    assert_eq!(map.epsg, Some(31287));
    let runout = map.points.iter().find(|p| p.kind == "runout").unwrap();
    assert_eq!(runout.s_m, outcome.summary.runout.runout_s_m);
    // The release ends at s = 378.2 m; after 1 s the front is past it.
    assert!(runout.s_m > 378.2, "the front moved: {}", runout.s_m);
    assert!(close((runout.x_m, runout.y_m), on_path(runout.s_m)));
    let kinds: Vec<&str> = map.points.iter().map(|p| p.kind.as_str()).collect();
    assert!(kinds.contains(&"release_top") && kinds.contains(&"pressure_runout"));

    // Pressure runouts: one per default threshold, the higher the shorter.
    let pr = &outcome.summary.runout.pressure_runouts;
    assert_eq!(
        pr.iter().map(|p| p.threshold_kpa).collect::<Vec<_>>(),
        [1.0, 3.0, 30.0]
    );
    // Reached within the flow (half a bin of the front), the higher threshold no farther (NaN:
    // not reached at all).
    assert!(
        pr[0].runout_s_m <= outcome.summary.runout.runout_s_m + 1.5,
        "{pr:?}"
    );
    let no_farther = |hi: f64, lo: f64| hi.is_nan() || hi <= lo;
    assert!(no_farther(pr[1].runout_s_m, pr[0].runout_s_m), "{pr:?}");
    assert!(no_farther(pr[2].runout_s_m, pr[1].runout_s_m), "{pr:?}");

    // envelopes.csv: every row's x, y on the path at its s.
    let csv = std::fs::read_to_string(dir.path().join("envelopes.csv")).unwrap();
    assert!(
        csv.contains("\ns_m,x_m,y_m,z_m,max_pressure_kpa,"),
        "{csv:.2000}"
    );
    assert!(csv.contains("EPSG:31287"));
    for c in [
        "x_m",
        "y_m",
        "z_m",
        "max_pressure_kpa",
        "max_mean_speed_m_s",
    ] {
        assert!(
            csv.contains(&format!("# {c}: ")),
            "column {c} has no definition"
        );
    }
    let rows = common::data_rows(&csv);
    assert!(rows.len() > 1000);
    for r in rows.iter().step_by(97) {
        assert!(close((r[1], r[2]), on_path(r[0])), "row {r:?}");
    }

    // along_path.geojson: the runout point, the crs, the affected path's vertices.
    let text = std::fs::read_to_string(dir.path().join("along_path.geojson")).unwrap();
    let fc: geojson::FeatureCollection = text
        .parse::<geojson::GeoJson>()
        .unwrap()
        .try_into()
        .unwrap();
    let crs = &fc.foreign_members.as_ref().unwrap()["crs"]["properties"]["name"];
    assert_eq!(crs, "urn:ogc:def:crs:EPSG::31287");
    let kind = |f: &geojson::Feature| {
        f.property("kind")
            .and_then(|k| k.as_str())
            .map(String::from)
    };
    let point = |f: &geojson::Feature| match &f.geometry.as_ref().unwrap().value {
        geojson::GeometryValue::Point { coordinates } => (coordinates[0], coordinates[1]),
        other => panic!("{other:?}"),
    };
    let run = fc
        .features
        .iter()
        .find(|f| kind(f).as_deref() == Some("runout"))
        .unwrap();
    let s = run.property("s_m").unwrap().as_f64().unwrap();
    assert_eq!(s, runout.s_m);
    assert!(close(point(run), on_path(s)));
    let path = fc
        .features
        .iter()
        .find(|f| kind(f).as_deref() == Some("affected_path"))
        .unwrap();
    let geojson::GeometryValue::LineString { coordinates } = &path.geometry.as_ref().unwrap().value
    else {
        panic!("the affected path is a LineString")
    };
    let s_m = path.property("s_m").unwrap().as_array().unwrap();
    assert_eq!(s_m.len(), coordinates.len());
    for (c, s) in coordinates.iter().zip(s_m).step_by(53) {
        assert!(close((c[0], c[1]), on_path(s.as_f64().unwrap())));
    }
    // It ends at the last bin material reached, within a bin of the runout.
    let last = s_m.last().unwrap().as_f64().unwrap();
    assert!((last - runout.s_m).abs() < 1.5, "{last} vs {}", runout.s_m);
}

/// The avaAlr release polygon, its thickness from its `thickness` property: its area matches
/// the figures the shared data's authors computed from the shapefile (planimetric 40 997.1 m²;
/// inclined 52 614.6 m², their estimate over the same 5 m DEM), and the volume, mass and
/// effective width follow from it and the slice's cross-section.
#[test]
fn a_release_polygon_gives_its_area_volume_mass_and_effective_width() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = prepare(&root.join("scenarios/avaAlr_real_path.toml")).unwrap();
    let r = &scene.derived.releases[0];
    assert_eq!(r.thickness_from, "the polygon's thickness property");
    assert_eq!(r.thickness_m, 1.0);
    assert_eq!(scene.scenario.releases[0].thickness, 1.0);
    // The same polygon's shoelace area: rounding of the GeoJSON's coordinates only.
    let planimetric = r.planimetric_area_m2.unwrap();
    assert!((planimetric - 40_997.1).abs() < 0.5, "{planimetric}");
    // Two discretisations of ∫ 1/cos θ dA over the same cells (cell-centre sampling here,
    // theirs unstated): within 2 %, which a secant off by 1° of slope at 38° would exceed.
    let inclined = r.inclined_area_m2.unwrap();
    assert!((inclined / 52_614.6 - 1.0).abs() < 0.02, "{inclined}");
    let volume = r.volume_m3.unwrap();
    assert_eq!(volume, inclined * 1.0);
    assert_eq!(r.mass_kg.unwrap(), 200.0 * volume);
    // The slice: 1 m × the bed length of s = 8.4 to 378.2 m at about 38°, some 470 m².
    assert!(
        r.slice_area_m2 > 400.0 && r.slice_area_m2 < 520.0,
        "{}",
        r.slice_area_m2
    );
    assert_eq!(r.slice_mass_kg_per_m, 200.0 * r.slice_area_m2);
    let w = r.effective_width_m.unwrap();
    assert!((w * r.slice_area_m2 - volume).abs() < 1e-9 * volume);
}
