//! `talus profile` outputs: the extracted profile as CSV and as an SVG plot.

use std::fmt::Write as _;
use std::path::Path;

use super::OutputError;
use crate::math::Real;
use crate::terrain::extract::Extracted;

/// Writes `s_m,x_m,y_m,z_m,slope_deg` with `#` lines defining each column.
pub fn write_csv(path: &Path, ex: &Extracted, dem: &str, line: &str) -> Result<(), OutputError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# talus profile of {dem} along {line}{}",
        if ex.reversed {
            " (path flipped to run downhill)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "# s_m: chainage, horizontal distance along the path from its first (top) vertex (m); spacing {} m, the last row is the path's end",
        ex.spacing
    );
    let _ = writeln!(s, "# x_m, y_m: map position (m, the DEM's CRS)");
    let _ = writeln!(s, "# z_m: DEM elevation, bilinear between cell centres (m)");
    let _ = writeln!(
        s,
        "# slope_deg: inclination along the profile by centred differences, positive downhill (degrees)"
    );
    s.push_str("s_m,x_m,y_m,z_m,slope_deg\n");
    for (p, slope) in ex.samples.iter().zip(ex.slopes_deg()) {
        let _ = writeln!(
            s,
            "{:.3},{:.3},{:.3},{:.3},{:.3}",
            p.s, p.x, p.y, p.z, slope
        );
    }
    super::atomic::write(path, s)
}

/// Writes an SVG plot of z against s (equal axes would flatten most paths, so z is
/// exaggerated to fill the frame; the exaggeration is printed on the plot).
pub fn write_svg(path: &Path, ex: &Extracted, title: &str) -> Result<(), OutputError> {
    let (w, h, m) = (900.0, 400.0, 60.0);
    let s_max = ex.samples.last().map_or(1.0, |p| p.s).max(1e-9);
    let (z_min, z_max) = ex
        .samples
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), p| {
            (a.min(p.z), b.max(p.z))
        });
    let dz = (z_max - z_min).max(1e-9);
    let sx = (w - 2.0 * m) / s_max;
    let sz = (h - 2.0 * m) / dz;
    let px = |s: Real| m + s * sx;
    let pz = |z: Real| h - m - (z - z_min) * sz;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(svg, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"20\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        escape(title)
    );
    let _ = write!(
        svg,
        "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1.5\" points=\""
    );
    for p in &ex.samples {
        let _ = write!(svg, "{:.1},{:.1} ", px(p.s), pz(p.z));
    }
    let _ = writeln!(svg, "\"/>");
    let _ = writeln!(
        svg,
        "<line x1=\"{m}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"gray\"/>",
        h - m,
        w - m,
        h - m
    );
    let _ = writeln!(
        svg,
        "<line x1=\"{m}\" y1=\"{m}\" x2=\"{m}\" y2=\"{}\" stroke=\"gray\"/>",
        h - m
    );
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">chainage s (m), 0 to {s_max:.1}</text>",
        w / 2.0,
        h - 20.0
    );
    let _ = writeln!(
        svg,
        "<text x=\"15\" y=\"{}\" transform=\"rotate(-90 15 {})\" text-anchor=\"middle\">elevation z (m), {z_min:.1} to {z_max:.1}</text>",
        h / 2.0,
        h / 2.0
    );
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">vertical exaggeration {:.2}</text>",
        w - m,
        m - 10.0,
        sz / sx
    );
    svg.push_str("</svg>\n");
    super::atomic::write(path, svg)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
