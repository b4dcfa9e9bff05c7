//! Charts drawn as SVG and rendered to PNG with the font shipped in `assets/fonts` (DejaVu
//! Sans, its licence beside it): no system font is used, so a plot looks the same on every
//! machine. The SVG written to disk has its text converted to paths.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use super::OutputError;
use crate::math::Real;

pub mod panels;

pub use panels::{Figure, Mark, Panel, PanelSeries};

/// The shipped font.
const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
/// Its family name, as the SVG names it.
pub(crate) const FAMILY: &str = "DejaVu Sans";

/// Width of every chart (px).
pub const WIDTH: u32 = 960;
/// Height of every chart (px).
pub const HEIGHT: u32 = 540;

/// Colours of successive series (Okabe–Ito, readable by colour-blind readers).
pub(crate) const PALETTE: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// A polyline.
    Line,
    /// A dashed polyline.
    Dashed,
    /// Dots, each coloured by its value (`Series::values`) on the chart's colour scale.
    Dots,
}

/// One series of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points (x, y) in data units; NaN points break a line.
    pub points: Vec<(Real, Real)>,
    /// Per-point values for `Style::Dots`.
    pub values: Vec<Real>,
    /// How it is drawn.
    pub style: Style,
}

impl Series {
    /// A line series.
    pub fn line(name: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self {
            name: name.into(),
            points,
            values: Vec::new(),
            style: Style::Line,
        }
    }
    /// A dashed line series.
    pub fn dashed(name: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self {
            style: Style::Dashed,
            ..Self::line(name, points)
        }
    }
}

/// A chart: axes, series, legend, and a colour bar when a series is coloured by value.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Label of the colour scale of `Style::Dots` series.
    pub colour_label: String,
    /// Equal scales on both axes (a terrain profile).
    pub equal_aspect: bool,
}

impl Chart {
    /// An empty chart.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            colour_label: String::new(),
            equal_aspect: false,
        }
    }

    /// The chart as SVG text (with `<text>` elements in the shipped font's family).
    pub fn to_svg(&self) -> String {
        let dots = self.series.iter().any(|s| s.style == Style::Dots);
        let (f, xt, yt) = self.frame(dots);
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="{FAMILY}">"#
        );
        let (w, h) = (WIDTH as Real, HEIGHT as Real);
        let _ = write!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = write!(
            s,
            r#"<text x="{}" y="30" font-size="20" text-anchor="middle">{}</text>"#,
            f.left + 0.5 * f.pw,
            esc(&self.title)
        );
        self.axes(&mut s, &f, &xt, &yt);
        // Series, clipped to the plot area.
        let _ = write!(
            s,
            r#"<clipPath id="plot"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath><g clip-path="url(#plot)">"#,
            f.left, f.top, f.pw, f.ph
        );
        let values: Vec<Real> = self
            .series
            .iter()
            .filter(|s| s.style == Style::Dots)
            .flat_map(|s| s.values.iter().copied())
            .filter(|v| v.is_finite())
            .collect();
        let scale = range(&values);
        let legend = self.draw_series(&mut s, &f, scale);
        s.push_str("</g>");
        draw_legend(&mut s, &f, &legend);
        if dots {
            self.colour_bar(&mut s, &f, scale);
        }
        s.push_str("</svg>\n");
        s
    }

    /// The plot area and the data range it shows, with the ticks of each axis.
    fn frame(&self, dots: bool) -> (Frame, Vec<Real>, Vec<Real>) {
        let (w, h) = (WIDTH as Real, HEIGHT as Real);
        let (left, right, top, bottom) = (90.0, if dots { 150.0 } else { 30.0 }, 50.0, 70.0);
        let finite = |v: &Real| v.is_finite();
        let xs: Vec<Real> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .filter(finite)
            .collect();
        let ys: Vec<Real> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(finite)
            .collect();
        let (mut x0, mut x1) = range(&xs);
        let (mut y0, mut y1) = range(&ys);
        let (pw, ph) = (w - left - right, h - top - bottom);
        if self.equal_aspect {
            // Widen the narrower range so that a metre is as long on both axes.
            let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            (x0, x1) = (cx - 0.5 * scale * pw, cx + 0.5 * scale * pw);
            (y0, y1) = (cy - 0.5 * scale * ph, cy + 0.5 * scale * ph);
        }
        let (xt, yt) = (ticks(x0, x1), ticks(y0, y1));
        if !self.equal_aspect {
            (x0, x1) = (x0.min(xt[0]), x1.max(*xt.last().unwrap_or(&x1)));
            (y0, y1) = (y0.min(yt[0]), y1.max(*yt.last().unwrap_or(&y1)));
        }
        let frame = Frame {
            left,
            top,
            pw,
            ph,
            x: (x0, x1),
            y: (y0, y1),
        };
        (frame, xt, yt)
    }

    /// Grid, ticks, the frame and the axis labels.
    fn axes(&self, s: &mut String, f: &Frame, xt: &[Real], yt: &[Real]) {
        let (left, top, pw, ph) = (f.left, f.top, f.pw, f.ph);
        for &t in xt.iter().filter(|t| **t >= f.x.0 && **t <= f.x.1) {
            let x = f.sx(t);
            let _ = write!(
                s,
                r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="#dddddd"/><text x="{x:.1}" y="{:.1}" font-size="14" text-anchor="middle">{}</text>"##,
                top + ph,
                top + ph + 20.0,
                tick_label(t)
            );
        }
        for &t in yt.iter().filter(|t| **t >= f.y.0 && **t <= f.y.1) {
            let y = f.sy(t);
            let _ = write!(
                s,
                r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#dddddd"/><text x="{:.1}" y="{:.1}" font-size="14" text-anchor="end">{}</text>"##,
                left + pw,
                left - 8.0,
                y + 5.0,
                tick_label(t)
            );
        }
        let _ = write!(
            s,
            r#"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="16" text-anchor="middle">{}</text>"#,
            left + 0.5 * pw,
            HEIGHT as Real - 20.0,
            esc(&self.x_label)
        );
        let _ = write!(
            s,
            r#"<text x="22" y="{:.1}" font-size="16" text-anchor="middle" transform="rotate(-90 22 {:.1})">{}</text>"#,
            top + 0.5 * ph,
            top + 0.5 * ph,
            esc(&self.y_label)
        );
    }

    /// Every series; dots coloured on the scale `(v0, v1)`. Returns the legend's entries.
    fn draw_series(&self, s: &mut String, f: &Frame, (v0, v1): (Real, Real)) -> Vec<Entry> {
        let mut colour_index = 0;
        let mut legend = Vec::new();
        for series in &self.series {
            if series.style == Style::Dots {
                for (k, &(x, y)) in series.points.iter().enumerate() {
                    if !(x.is_finite() && y.is_finite()) {
                        continue;
                    }
                    let v = series.values.get(k).copied().unwrap_or(v0);
                    let _ = write!(
                        s,
                        r#"<circle cx="{:.1}" cy="{:.1}" r="1.6" fill="{}"/>"#,
                        f.sx(x),
                        f.sy(y),
                        colour_map((v - v0) / (v1 - v0).max(1e-300))
                    );
                }
                continue;
            }
            // Unnamed lines are scenery (terrain, walls): dark grey.
            let colour = if series.name.is_empty() {
                "#444444"
            } else {
                colour_index += 1;
                PALETTE[(colour_index - 1) % PALETTE.len()]
            };
            draw_line(s, f, series, colour);
            if !series.name.is_empty() {
                legend.push((series.name.clone(), colour, series.style));
            }
        }
        legend
    }

    /// The colour bar of the dots' scale `(v0, v1)`, right of the plot.
    fn colour_bar(&self, s: &mut String, f: &Frame, (v0, v1): (Real, Real)) {
        let (bx, by, bh) = (f.left + f.pw + 30.0, f.top, f.ph);
        for k in 0..50 {
            let f = k as Real / 49.0;
            let _ = write!(
                s,
                r#"<rect x="{bx:.1}" y="{:.1}" width="20" height="{:.1}" fill="{}"/>"#,
                by + bh * (1.0 - f) - bh / 50.0,
                bh / 50.0 + 0.5,
                colour_map(f)
            );
        }
        for (f, v) in [(0.0, v0), (0.5, 0.5 * (v0 + v1)), (1.0, v1)] {
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="13">{}</text>"#,
                bx + 26.0,
                by + bh * (1.0 - f) + 5.0,
                tick_label(v)
            );
        }
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="14" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">{}</text>"#,
            bx + 95.0,
            by + 0.5 * bh,
            bx + 95.0,
            by + 0.5 * bh,
            esc(&self.colour_label)
        );
    }

    /// Writes `<stem>.svg` (text as paths) and `<stem>.png` (WIDTH × HEIGHT).
    pub fn write(&self, stem: &Path) -> Result<(), OutputError> {
        write_rendered(&self.to_svg(), stem)
    }
}

/// Renders `svg` and writes `<stem>.svg` (text as paths) and `<stem>.png`.
pub(crate) fn write_rendered(svg: &str, stem: &Path) -> Result<(), OutputError> {
    let (svg, png) = render(svg, stem)?;
    super::atomic::write(&stem.with_extension("svg"), svg)?;
    super::atomic::write(&stem.with_extension("png"), png)?;
    Ok(())
}

/// A legend entry: name, colour, style.
type Entry = (String, &'static str, Style);

/// Where the data goes on the page: the plot area (px) and the data range it shows.
struct Frame {
    left: Real,
    top: Real,
    pw: Real,
    ph: Real,
    /// Range of x and of y shown (data units).
    x: (Real, Real),
    y: (Real, Real),
}

impl Frame {
    fn sx(&self, x: Real) -> Real {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * self.pw
    }

    fn sy(&self, y: Real) -> Real {
        self.top + self.ph - (y - self.y.0) / (self.y.1 - self.y.0) * self.ph
    }
}

pub(crate) fn dash(style: Style) -> &'static str {
    if style == Style::Dashed {
        r#" stroke-dasharray="8 5""#
    } else {
        ""
    }
}

/// A line or dashed series as one path; a point that is not finite lifts the pen.
fn draw_line(s: &mut String, f: &Frame, series: &Series, colour: &str) {
    let mut d = String::new();
    let mut pen_up = true;
    for &(x, y) in &series.points {
        if !(x.is_finite() && y.is_finite()) {
            pen_up = true;
            continue;
        }
        let _ = write!(
            d,
            "{}{:.2} {:.2} ",
            if pen_up { "M" } else { "L" },
            f.sx(x),
            f.sy(y)
        );
        pen_up = false;
    }
    if !d.is_empty() {
        let dash = dash(series.style);
        let _ = write!(
            s,
            r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"#
        );
    }
}

/// The legend, top right inside the plot, as wide as its longest label (about 0.56 em a
/// character at 13 px) and with rows packed closer when there are many.
fn draw_legend(s: &mut String, f: &Frame, legend: &[Entry]) {
    let (left, top, pw, ph) = (f.left, f.top, f.pw, f.ph);
    let longest = legend
        .iter()
        .map(|(name, _, _)| name.chars().count())
        .max()
        .unwrap_or(0) as Real;
    let row = Real::min(22.0, (ph - 20.0) / legend.len().max(1) as Real);
    let font = Real::min(13.0, row * 0.6).max(8.0);
    let box_width = Real::min(pw - 10.0, 45.0 + 0.56 * font * longest);
    for (k, (name, colour, style)) in legend.iter().enumerate() {
        let y = top + 20.0 + row * k as Real;
        let x = left + pw - box_width - 5.0;
        let dash = dash(*style);
        let _ = write!(
            s,
            r#"<rect x="{:.1}" y="{:.1}" width="{box_width:.1}" height="{row:.1}" fill="white" fill-opacity="0.8"/><line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}" font-size="{font:.1}">{}</text>"#,
            x - 5.0,
            y - row / 2.0 - 1.0,
            x + 30.0,
            x + 38.0,
            y + font * 0.38,
            esc(name)
        );
    }
}

/// Parses `svg` with the shipped font only; returns the SVG with its text as paths, and PNG
/// bytes at the SVG's own size.
pub fn render(svg: &str, stem: &Path) -> Result<(String, Vec<u8>), OutputError> {
    let fail = |message: String| OutputError {
        path: stem.with_extension("png"),
        cause: std::io::Error::other(message),
    };
    let mut db = resvg::usvg::fontdb::Database::new();
    db.load_font_data(FONT.to_vec());
    let opt = resvg::usvg::Options {
        font_family: FAMILY.to_string(),
        fontdb: Arc::new(db),
        ..Default::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| fail(e.to_string()))?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| fail("cannot allocate the image".into()))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    let png = pixmap.encode_png().map_err(|e| fail(e.to_string()))?;
    let flat = tree.to_string(&resvg::usvg::WriteOptions::default());
    Ok((flat, png))
}

pub(crate) fn range(v: &[Real]) -> (Real, Real) {
    let lo = v.iter().copied().fold(Real::INFINITY, Real::min);
    let hi = v.iter().copied().fold(Real::NEG_INFINITY, Real::max);
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * lo.abs().max(1e-12) {
        let pad = 0.5 * lo.abs().max(1e-3);
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}

/// Round tick positions covering [a, b]: steps of 1, 2 or 5 × 10ⁿ, about six ticks.
pub(crate) fn ticks(a: Real, b: Real) -> Vec<Real> {
    let raw = (b - a) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (a / step).floor() as i64;
    let last = (b / step).ceil() as i64;
    (first..=last).map(|k| k as Real * step).collect()
}

pub(crate) fn tick_label(v: Real) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

/// A perceptually ordered colour map from dark blue (0) through green to yellow (1).
fn colour_map(f: Real) -> String {
    const STOPS: [(Real, [u8; 3]); 5] = [
        (0.0, [68, 1, 84]),
        (0.25, [59, 82, 139]),
        (0.5, [33, 145, 140]),
        (0.75, [94, 201, 98]),
        (1.0, [253, 231, 37]),
    ];
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = STOPS.iter().position(|s| s.0 >= f).unwrap_or(4).max(1);
    let (a, b) = (STOPS[k - 1], STOPS[k]);
    let t = (f - a.0) / (b.0 - a.0);
    let c: Vec<u8> = (0..3)
        .map(|i| (a.1[i] as Real + t * (b.1[i] as Real - a.1[i] as Real)).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let t = ticks(0.13, 2.87);
        assert!(t[0] <= 0.13 && *t.last().unwrap() >= 2.87);
        assert!(
            t.windows(2).all(|w| ((w[1] - w[0]) - 0.5).abs() < 1e-12),
            "{t:?}"
        );
    }

    #[test]
    fn a_chart_renders_text_as_paths_without_system_fonts() {
        let mut c = Chart::new("title", "x (m)", "y (m)");
        c.series
            .push(Series::line("a", vec![(0.0, 0.0), (1.0, 2.0)]));
        let (svg, png) = render(&c.to_svg(), Path::new("t")).unwrap();
        assert!(!svg.contains("<text"), "text left as text");
        assert!(svg.contains("<path"));
        assert_eq!(&png[1..4], b"PNG");
    }
}
