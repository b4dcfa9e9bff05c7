//! DEM readers, flow paths and profile extraction, on the real AvaFrame files in terrain/.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use talus::terrain::extract::{extract, simplify};
use talus::terrain::grid::Grid;
use talus::terrain::path::{FlowPath, read as read_path};
use talus::terrain::profile::Profile;
use talus::terrain::{TerrainError, ascii_grid, read_dem};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("terrain")
        .join(rel)
}

/// The n-th whitespace-separated value of the grid body (row-major from the north).
fn body_value(text: &str, header_lines: usize, n: usize) -> f64 {
    text.lines()
        .skip(header_lines)
        .flat_map(|l| l.split_whitespace())
        .nth(n)
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn ascii_grids_with_corner_and_centre_headers_put_each_cell_value_at_its_centre() {
    for (file, corner) in [
        ("avaframe/avaAlr/avaAlr_dem.asc", true),
        ("avaframe/avaWog/avaWog_dem.asc", false),
    ] {
        let path = data(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let g = read_dem(&path).unwrap();
        let header: Vec<f64> = text
            .lines()
            .take(6)
            .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
            .collect();
        let (cols, rows, xll, yll, cell) = (
            header[0] as usize,
            header[1] as usize,
            header[2],
            header[3],
            header[4],
        );
        assert_eq!((g.cols, g.rows, g.cell), (cols, rows, cell));
        let half = if corner { 0.5 * cell } else { 0.0 };
        assert_eq!((g.x0, g.y0), (xll + half, yll + half));
        // A cell in the middle of the file: row r from the north, column c.
        let (r, c) = (rows / 2, cols / 2);
        let v = body_value(&text, 6, r * cols + c);
        let (x, y) = (g.x0 + c as f64 * cell, g.y0 + (rows - 1 - r) as f64 * cell);
        // At a cell centre the interpolation weights are 0 and 1 up to rounding of x/cell.
        let got = g.bilinear(x, y).unwrap();
        assert!(
            (got - v).abs() < 1e-9 * v.abs(),
            "{file}: {got} at the centre of row {r}, column {c}, file value {v}"
        );
        assert_eq!(g.at(c, rows - 1 - r), v);
        // Corner files keep nodata in their margins.
        assert!(
            g.z.iter().any(|z| z.is_nan()),
            "{file}: nodata cells become NaN"
        );
    }
}

const SMALL: &str = "3 1 2\n4 5 6\n";

#[test]
fn ascii_grid_header_variants_agree_but_for_the_half_cell_registration_shift() {
    let corner = ascii_grid::parse(
        &format!(
            "NCOLS 3\nNROWS 2\nXLLCORNER 100\nYLLCORNER 200\nCELLSIZE 4.997678230579\n{SMALL}"
        ),
        "a",
    )
    .unwrap();
    let centre = ascii_grid::parse(
        &format!(
            "ncols 3\nnrows 2\nxllcenter 100\nyllcenter 200\ncellsize 4.997678230579\n{SMALL}"
        ),
        "b",
    )
    .unwrap();
    // Half a cell, up to the rounding of 100 + 2.4988… in double precision.
    assert!((corner.x0 - centre.x0 - 0.5 * 4.997678230579).abs() < 1e-12);
    assert!((corner.y0 - centre.y0 - 0.5 * 4.997678230579).abs() < 1e-12);
    assert_eq!(corner.z, centre.z);
    // Rows come from the north: the first line is the northern row.
    assert_eq!(centre.at(0, 1), 3.0);
    assert_eq!(centre.at(0, 0), 4.0);
    // Nodata written -9999.0 first and -9999 after, header key in mixed case.
    let g = ascii_grid::parse("ncols 2\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 1\nNoData_Value -9999\n-9999.0 1\n2 -9999\n", "c").unwrap();
    assert!(g.at(0, 1).is_nan() && g.at(1, 0).is_nan());
    assert_eq!((g.at(1, 1), g.at(0, 0)), (1.0, 2.0));
    // Without a nodata key every value is data.
    let g = ascii_grid::parse(
        "ncols 2\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 1\n-9999 1\n2 3\n",
        "d",
    )
    .unwrap();
    assert_eq!(g.at(0, 1), -9999.0);
}

#[test]
fn bad_grids_say_what_is_wrong() {
    let msg = |t: &str| ascii_grid::parse(t, "bad.asc").unwrap_err().to_string();
    let m = msg("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5\n");
    assert!(
        m.contains("bad.asc") && m.contains("truncated") && m.contains("found 5"),
        "{m}"
    );
    let m = msg("ncols 3\nnrows 2\nxllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n");
    assert!(
        m.contains("bad.asc") && m.contains("yllcorner or yllcenter"),
        "{m}"
    );
    let m = msg("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 x 6\n");
    assert!(m.contains("line 7") && m.contains("`x`"), "{m}");
    // A header that lies about its rows: 3 × 4 declared, the file's rows are 4 wide (the total,
    // 12, matches, so a count alone reads it with every row shifted).
    let m = msg(
        "ncols 3\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4\n5 6 7 8\n9 10 11 12\n",
    );
    assert!(m.contains("line 6") && m.contains("ncols = 3"), "{m}");
    // A row wrapped over two lines is a layout some writers use, and is read.
    let g = ascii_grid::parse(
        "ncols 4\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 1\n1 2\n3 4\n5 6\n7 8\n",
        "wrapped.asc",
    )
    .unwrap();
    assert_eq!(g.z, vec![5.0, 6.0, 7.0, 8.0, 1.0, 2.0, 3.0, 4.0]);
    let e = read_dem(Path::new("missing.asc")).unwrap_err().to_string();
    assert!(e.contains("missing.asc"), "{e}");
}

/// RMS of z differences between our profile and terrain-real's reference, sample by sample.
fn profile_rms(case: &str) -> (f64, usize) {
    let grid = read_dem(&data(&format!("avaframe/{case}/{case}_dem.asc"))).unwrap();
    let path = read_path(&data(&format!("avaframe/{case}/{case}_path_aimec.csv"))).unwrap();
    let ex = extract(&grid, &path, Some(5.0)).unwrap();
    assert!(!ex.reversed);
    let reference =
        std::fs::read_to_string(data(&format!("avaframe/{case}/{case}_profile_5m.csv"))).unwrap();
    let rows: Vec<(f64, f64)> = reference
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            (f[0], f[3])
        })
        .collect();
    assert_eq!(rows.len(), ex.samples.len());
    let mut sum = 0.0;
    for (r, p) in rows.iter().zip(&ex.samples) {
        assert!((r.0 - p.s).abs() < 0.006, "chainage {} vs {}", r.0, p.s);
        sum += (r.1 - p.z).powi(2);
    }
    ((sum / rows.len() as f64).sqrt(), rows.len())
}

#[test]
fn profiles_along_real_paths_match_the_reference() {
    for case in ["avaWog", "avaAlr"] {
        let (rms, n) = profile_rms(case);
        // The reference rounds z to 1 mm, an RMS error of 1 mm/√12 = 0.29 mm, and avaAlr's
        // .asc rounds the GeoTIFF's values to 1 mm as well: the two add to 0.41 mm (measured
        // 0.38–0.39 mm). A bound of 1 mm leaves room for the rounding alone; a half-cell
        // shift or a wrong interpolation on these 20–45° slopes errs by decimetres.
        assert!(rms < 1e-3, "{case}: RMS {rms} m over {n} samples");
        eprintln!("{case}: RMS {rms:.5} m over {n} samples");
    }
}

fn plane_grid(a: f64, b: f64, c: f64) -> Grid {
    let (cols, rows, cell, x0, y0) = (40, 30, 2.5, 1000.0, 2000.0);
    let z = (0..rows)
        .flat_map(|j| (0..cols).map(move |i| (i, j)))
        .map(|(i, j)| a + b * (x0 + i as f64 * cell) + c * (y0 + j as f64 * cell))
        .collect();
    Grid {
        x0,
        y0,
        cell,
        cols,
        rows,
        z,
        epsg: None,
        origin: "plane".into(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_plane_is_sampled_exactly(
        a in -100.0f64..100.0, b in -0.5f64..0.5, c in -0.5f64..0.5,
        pts in prop::collection::vec((1001.0f64..1096.0, 2001.0f64..2071.0), 2..6),
        spacing in 0.3f64..7.0,
    ) {
        let grid = plane_grid(a, b, c);
        let path = FlowPath { vertices: pts, epsg: None, origin: "path".into() };
        let len: f64 = path.vertices.windows(2).map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt()).sum();
        prop_assume!(len > 1e-3);
        let ex = extract(&grid, &path, Some(spacing)).unwrap();
        for p in &ex.samples {
            let exact = a + b * p.x + c * p.y;
            prop_assert!((p.z - exact).abs() < 1e-9, "z {} vs {}", p.z, exact);
        }
        // Downhill: the first sample is not lower than the last.
        prop_assert!(ex.samples[0].z >= ex.samples[ex.samples.len() - 1].z - 1e-9);
        prop_assert!((ex.samples.last().unwrap().s - len).abs() < 1e-9 * len.max(1.0));
    }
}

#[test]
fn an_uphill_path_is_flipped() {
    let grid = plane_grid(0.0, -0.2, 0.0); // falls towards +x
    let path = FlowPath {
        vertices: vec![(1090.0, 2030.0), (1010.0, 2030.0)],
        epsg: None,
        origin: "p".into(),
    };
    let ex = extract(&grid, &path, None).unwrap();
    assert!(ex.reversed);
    assert!((ex.samples[0].x - 1010.0).abs() < 1e-9);
    assert_eq!(ex.spacing, 1.25, "default spacing: half a cell");
}

#[test]
fn bad_paths_name_the_chainage_and_coordinate() {
    let mut grid = plane_grid(0.0, -0.2, 0.0);
    let msg = |g: &Grid, v: Vec<(f64, f64)>, epsg: Option<u32>| {
        extract(
            g,
            &FlowPath {
                vertices: v,
                epsg,
                origin: "path.csv".into(),
            },
            Some(1.0),
        )
        .unwrap_err()
    };
    let e = msg(&grid, vec![(1010.0, 2030.0), (1200.0, 2030.0)], None);
    assert!(matches!(e, TerrainError::PathOffGrid { .. }));
    let m = e.to_string();
    assert!(
        m.contains("path.csv") && m.contains("leaves the DEM") && m.contains("1200.000"),
        "{m}"
    );
    grid.z[10 * 40 + 20] = f64::NAN;
    let m = msg(&grid, vec![(1010.0, 2025.0), (1090.0, 2025.0)], None).to_string();
    assert!(m.contains("nodata") && m.contains("s = "), "{m}");
    let m = msg(&grid, vec![(1010.0, 2025.0), (1010.0, 2025.0)], None).to_string();
    assert!(m.contains("zero length"), "{m}");
    grid.epsg = Some(31287);
    let m = msg(&grid, vec![(1010.0, 2010.0), (1020.0, 2010.0)], Some(4326)).to_string();
    assert!(m.contains("EPSG:31287") && m.contains("EPSG:4326"), "{m}");
}

#[test]
fn geojson_paths_take_the_first_linestring_and_the_crs() {
    let p = read_path(&data("avaframe/avaAlr/avaAlr_vectors.geojson")).unwrap();
    assert_eq!(p.epsg, Some(31287));
    assert_eq!(
        p.vertices.len(),
        14,
        "the first LineString of the collection (pathAB)"
    );
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.geojson");
    std::fs::write(
        &f,
        r#"{"type":"Feature","geometry":{"type":"Point","coordinates":[1,2]}}"#,
    )
    .unwrap();
    let m = read_path(&f).unwrap_err().to_string();
    assert!(m.contains("p.geojson") && m.contains("LineString"), "{m}");
}

#[test]
fn simplification_keeps_few_segments_within_tolerance() {
    let grid = read_dem(&data("avaframe/avaAlr/avaAlr_dem.asc")).unwrap();
    let path = read_path(&data("avaframe/avaAlr/avaAlr_path_aimec.csv")).unwrap();
    let profile = extract(&grid, &path, None).unwrap().profile().unwrap();
    let tol = 0.05;
    let s = simplify(&profile, tol).unwrap();
    eprintln!(
        "{} segments → {}, largest elevation error {:.4} m",
        s.segments_before,
        s.profile.segments(),
        s.max_elevation_error
    );
    assert!(s.profile.segments() < s.segments_before / 2);
    // The tolerance is perpendicular to the profile; vertically that is at most tol / cos θ,
    // θ < 60° on this path.
    assert!(s.max_elevation_error <= tol / 60f64.to_radians().cos() + 1e-9);
    assert_eq!(s.profile.s_range(), profile.s_range());
}

#[test]
fn a_release_polygon_gives_the_release_s_range() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("terrain/avaframe/avaAlr");
    let text = format!(
        r#"
[terrain]
dem = "{d}/avaAlr_dem.asc"
path = "{d}/avaAlr_path_aimec.csv"
spacing = 2.5
[material]
density = 200.0
rheology = {{ kind = "mohr_coulomb", caps = "lachamp2002_table1" }}
[numerics]
dx = 0.5
sound_speed = 400.0
[[release]]
polygon = "{d}/avaAlr_vectors.geojson"
thickness = 1.0
[end]
time = 1.0
"#,
        d = dir.display()
    );
    let scenario = talus::scenario::Scenario::parse(&text, Path::new("alr.toml")).unwrap();
    let scene = talus::scenario::Scene::build(scenario, Path::new("alr.toml")).unwrap();
    let r = &scene.scenario.releases[0];
    // terrain-real's avaAlr_scenario.json: the path is inside the polygon from s = 8.4 m to
    // 378.15 m; sampled every 2.5 m, the first and last samples inside lie within one spacing.
    assert!(
        r.s_start >= 8.4 && r.s_start < 8.4 + 2.5,
        "s_start {}",
        r.s_start
    );
    assert!(
        r.s_end <= 378.15 && r.s_end > 378.15 - 2.5,
        "s_end {}",
        r.s_end
    );
    // The profile the walls are built from is simplified (tolerance 0.1 Δx = 0.1 m): 1557
    // samples, 1556 segments, become 512. Unsimplified it would keep samples − 1 segments,
    // so `segments < samples` alone holds either way.
    let dem = scene.derived.dem_profile.as_ref().unwrap();
    assert!(2 * dem.segments < dem.samples - 1, "{dem:?}");
    assert!(scene.solver.particles().len() > 300);
}

#[test]
fn geotiff_and_ascii_grid_of_the_same_dem_agree() {
    // terra's elev.tif and its ESRI ASCII conversion (nodata −32768 → −9999).
    let tif = read_dem(&data("other/terra_elev_luxembourg.tif")).unwrap();
    let asc = read_dem(&data("other/terra_elev_luxembourg.asc")).unwrap();
    assert_eq!((tif.cols, tif.rows), (asc.cols, asc.rows));
    assert_eq!(tif.epsg, Some(4326));
    // The .asc header carries the corner with about 12 digits.
    assert!(
        (tif.cell - asc.cell).abs() < 1e-9
            && (tif.x0 - asc.x0).abs() < 1e-9
            && (tif.y0 - asc.y0).abs() < 1e-9
    );
    let nan_same = tif
        .z
        .iter()
        .zip(&asc.z)
        .all(|(a, b)| a.is_nan() == b.is_nan());
    assert!(nan_same, "nodata cells agree");
    assert!(
        tif.z.iter().zip(&asc.z).all(|(a, b)| a.is_nan() || a == b),
        "values agree"
    );
    assert!(tif.z.iter().any(|z| z.is_nan()) && tif.z.iter().any(|z| !z.is_nan()));
}

/// The GeoTIFFs in terrain/geotiff/ were cut from avaWog's DEM with GDAL 3.6 (terrain/README.md
/// gives the commands); `wog_window.asc` is the same window as an ESRI ASCII grid.
#[test]
fn geotiff_layouts_agree_with_the_ascii_window() {
    let asc = read_dem(&data("geotiff/wog_window.asc")).unwrap();
    for (file, integer) in [
        ("geotiff/wog_f32_strip_deflate.tif", false),
        ("geotiff/wog_i16_tiled_lzw.tif", true),
        ("geotiff/wog_f64_point.tif", false),
    ] {
        let g = read_dem(&data(file)).unwrap();
        assert_eq!(g.epsg, Some(31287), "{file}");
        assert_eq!((g.cols, g.rows), (asc.cols, asc.rows), "{file}");
        assert!((g.cell - asc.cell).abs() < 1e-9, "{file}");
        assert!(
            (g.x0 - asc.x0).abs() < 1e-6 && (g.y0 - asc.y0).abs() < 1e-6,
            "{file}: ({}, {}) vs ({}, {})",
            g.x0,
            g.y0,
            asc.x0,
            asc.y0
        );
        // avaWog's elevations are Float32 numbers written out in full (1586.7108154296875 m
        // at most here), so the Float32 and Float64 files hold the window's values exactly;
        // GDAL rounds them to whole metres for Int16.
        let tol = if integer { 0.5 } else { 0.0 };
        for (a, b) in g.z.iter().zip(&asc.z) {
            assert!((a - b).abs() <= tol, "{file}: {a} vs {b}");
        }
    }
    let nd = read_dem(&data("geotiff/wog_nodata_tiled.tif")).unwrap();
    let nd_asc = read_dem(&data("geotiff/wog_nodata_window.asc")).unwrap();
    assert!(nd.z.iter().any(|z| z.is_nan()) && nd.z.iter().any(|z| !z.is_nan()));
    assert!(
        nd.z.iter()
            .zip(&nd_asc.z)
            .all(|(a, b)| a.is_nan() == b.is_nan()),
        "GDAL_NODATA cells"
    );
}

#[test]
fn geotiff_model_transformation_places_area_and_point_pixels_and_refuses_rotation() {
    use tiff::encoder::{TiffEncoder, colortype};
    use tiff::tags::Tag;
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, point: bool| {
        let path = dir.path().join(name);
        let mut enc = TiffEncoder::new(std::fs::File::create(&path).unwrap()).unwrap();
        let mut img = enc.new_image::<colortype::Gray32Float>(4, 3).unwrap();
        // x = 1000 + 2 u, y = 5000 − 2 v in raster space (u, v).
        let t: [f64; 16] = [
            2.0, 0.0, 0.0, 1000.0, 0.0, -2.0, 0.0, 5000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        img.encoder()
            .write_tag(Tag::Unknown(34264), &t[..])
            .unwrap();
        // GeoKey directory: version 1.1.0, 2 keys: raster type, projected CRS 31287.
        let keys: [u16; 12] = [
            1,
            1,
            0,
            2,
            1025,
            0,
            1,
            if point { 2 } else { 1 },
            3072,
            0,
            1,
            31287,
        ];
        img.encoder()
            .write_tag(Tag::Unknown(34735), &keys[..])
            .unwrap();
        let data: Vec<f32> = (0..12).map(|k| k as f32).collect();
        img.write_data(&data).unwrap();
        path
    };
    let area = read_dem(&write("area.tif", false)).unwrap();
    // PixelIsArea: the transformation maps pixel corners; the south-west centre is at
    // (1000 + 1, 5000 − 2·3 + 1).
    assert_eq!((area.x0, area.y0, area.cell), (1001.0, 4995.0, 2.0));
    assert_eq!(area.epsg, Some(31287));
    // Row 0 of the TIFF is the north: value 0 at the north-west, 8 at the south-west.
    assert_eq!(area.at(0, 2), 0.0);
    assert_eq!(area.at(0, 0), 8.0);
    let point = read_dem(&write("point.tif", true)).unwrap();
    // PixelIsPoint: the same numbers are pixel centres, half a cell up and left.
    assert_eq!((point.x0, point.y0), (1000.0, 4996.0));
    // A rotated transformation is refused with a message.
    let path = dir.path().join("rot.tif");
    {
        let mut enc = TiffEncoder::new(std::fs::File::create(&path).unwrap()).unwrap();
        let mut img = enc.new_image::<colortype::Gray32Float>(2, 2).unwrap();
        let t: [f64; 16] = [
            2.0, 0.5, 0.0, 1000.0, 0.5, -2.0, 0.0, 5000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        img.encoder()
            .write_tag(Tag::Unknown(34264), &t[..])
            .unwrap();
        img.write_data(&[0f32; 4]).unwrap();
    }
    let m = read_dem(&path).unwrap_err().to_string();
    assert!(m.contains("rot.tif") && m.contains("rotated"), "{m}");
    let m = read_dem(&data("geotiff/missing.tif"))
        .unwrap_err()
        .to_string();
    assert!(m.contains("missing.tif"), "{m}");
}

#[test]
fn a_shapefile_path_equals_its_csv_conversion() {
    let shp = read_path(&data("avaframe/avaAlr/LINES/path_aimec.shp")).unwrap();
    let csv = read_path(&data("avaframe/avaAlr/avaAlr_path_aimec.csv")).unwrap();
    assert_eq!(shp.vertices.len(), csv.vertices.len());
    // The CSV rounds to 1 mm.
    for (a, b) in shp.vertices.iter().zip(&csv.vertices) {
        assert!(
            (a.0 - b.0).abs() < 6e-4 && (a.1 - b.1).abs() < 6e-4,
            "{a:?} vs {b:?}"
        );
    }
}

/// With the `gdal` feature: GDAL and the pure-Rust readers agree on the same files.
#[cfg(feature = "gdal")]
#[test]
fn gdal_and_the_pure_rust_readers_agree() {
    for file in [
        "geotiff/wog_f32_strip_deflate.tif",
        "geotiff/wog_i16_tiled_lzw.tif",
        "geotiff/wog_f64_point.tif",
        "geotiff/wog_nodata_tiled.tif",
        "geotiff/wog_window.asc",
        "other/terra_elev_luxembourg.tif",
        "avaframe/avaWog/avaWog_dem.asc",
    ] {
        let ours = read_dem(&data(file)).unwrap();
        let theirs = talus::terrain::gdal::read(&data(file)).unwrap();
        assert_eq!((ours.cols, ours.rows), (theirs.cols, theirs.rows), "{file}");
        assert!((ours.cell - theirs.cell).abs() < 1e-9 * ours.cell, "{file}");
        assert!(
            (ours.x0 - theirs.x0).abs() < 1e-6 && (ours.y0 - theirs.y0).abs() < 1e-6,
            "{file}: ({}, {}) vs ({}, {})",
            ours.x0,
            ours.y0,
            theirs.x0,
            theirs.y0
        );
        if file.ends_with(".tif") {
            assert_eq!(ours.epsg, theirs.epsg, "{file}");
        }
        for (a, b) in ours.z.iter().zip(&theirs.z) {
            assert!((a.is_nan() && b.is_nan()) || a == b, "{file}: {a} vs {b}");
        }
    }
}

#[test]
fn a_kept_range_cuts_the_profile_and_keeps_its_chainage() {
    let p = Profile::new(&[(0.0, 10.0), (1.0, 9.0), (2.0, 8.5), (3.0, 8.5)], "test").unwrap();
    // Cut inside segments: the end vertices lie on the profile, the inner ones are kept.
    let c = p.clipped(0.5, 2.25);
    assert_eq!(c.s, vec![0.5, 1.0, 2.0, 2.25]);
    assert_eq!(c.z, vec![9.5, 9.0, 8.5, 8.5]);
    // Cut at vertices: they are kept exactly, with no zero-length segment beside them.
    let v = p.clipped(1.0, 3.0);
    assert_eq!(v.s, vec![1.0, 2.0, 3.0]);
    assert_eq!(v.z, vec![9.0, 8.5, 8.5]);
    // Within one segment.
    let one = p.clipped(0.25, 0.75);
    assert_eq!(one.s, vec![0.25, 0.75]);
    assert_eq!(one.z, vec![9.75, 9.25]);
}
