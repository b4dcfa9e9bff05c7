//! A figure of several panels with one legend below them, for results that share their
//! series but not their units (`talus converge`: one panel per headline result, one series
//! per option). Axes may be logarithmic; each point may carry a label and a ring; each panel
//! may draw horizontal reference levels and lines of notes under its plot.

use std::fmt::Write as _;
use std::path::Path;

use super::{FAMILY, PALETTE, Style, dash, esc, range, tick_label, ticks};
use crate::math::Real;
use crate::output::OutputError;

/// Width of a figure (px).
pub const FIGURE_WIDTH: u32 = 1200;
/// Width of one panel's cell (px); two to a row.
const CELL_WIDTH: Real = 600.0;
/// Height of a panel's plot area (px).
const PLOT_HEIGHT: Real = 270.0;
/// Margins of the plot area inside its cell (px): left (y ticks and label), right, top
/// (panel title), and below it (x ticks and label) before the notes.
const MARGIN: (Real, Real, Real, Real) = (85.0, 20.0, 40.0, 52.0);
/// Height of one note line and of one legend row (px).
const NOTE_LINE: Real = 15.0;
const LEGEND_ROW: Real = 24.0;
/// Font sizes (px) of point labels, notes and the legend.
const LABEL_FONT: Real = 11.0;
const NOTE_FONT: Real = 11.0;
const LEGEND_FONT: Real = 13.0;
/// Average advance of a DejaVu Sans character, in em: sizes the legend boxes so that no text
/// runs past the figure's edge.
const EM_PER_CHAR: Real = 0.6;
/// Colour of reference levels and rings.
const GREY: &str = "#555555";

/// One point of a panel's series.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Position in data units (positive on a logarithmic axis).
    pub x: Real,
    /// Position in data units.
    pub y: Real,
    /// Text beside the point (empty: none).
    pub label: String,
    /// Ring the point (the choice the figure is about).
    pub ringed: bool,
}

/// A series of a panel. Series of the same name have the same colour in every panel and one
/// legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelSeries {
    /// Legend text.
    pub name: String,
    /// `Style::Line` or `Style::Dashed`.
    pub style: Style,
    /// Its points, joined in order.
    pub points: Vec<Mark>,
}

/// One panel: its axes, series, reference levels and notes.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The series.
    pub series: Vec<PanelSeries>,
    /// Horizontal reference levels, drawn dashed grey across the plot: (y, legend text).
    pub levels: Vec<(Real, String)>,
    /// Lines of text under the plot (what the series do not show, and why).
    pub notes: Vec<String>,
}

impl Panel {
    /// An empty panel.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series: Vec::new(),
            levels: Vec::new(),
            notes: Vec::new(),
        }
    }
}

/// A figure: a title, panels two to a row, and one legend under them.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title above the panels.
    pub title: String,
    /// The panels, in reading order.
    pub panels: Vec<Panel>,
    /// Legend text of the rings (shown when a point is ringed).
    pub ring_label: String,
}

/// A legend entry as laid out: its text, how its sample is drawn, and its box (px).
#[derive(Clone, Debug, PartialEq)]
pub struct LegendBox {
    /// Legend text.
    pub text: String,
    /// Sample: a line in a colour and style, or a ring.
    pub sample: Sample,
    /// Left edge, top edge and width of its box (px).
    pub x: Real,
    /// Top edge (px).
    pub y: Real,
    /// Width (px).
    pub width: Real,
}

/// How a legend entry's sample is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum Sample {
    /// A line in this colour and style.
    Line(&'static str, Style),
    /// A ring.
    Ring,
}

impl Figure {
    /// A figure without panels.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            panels: Vec::new(),
            ring_label: String::new(),
        }
    }

    /// Colour of each series name, in order of first appearance.
    fn colours(&self) -> Vec<(String, &'static str, Style)> {
        let mut names: Vec<(String, &'static str, Style)> = Vec::new();
        for s in self.panels.iter().flat_map(|p| &p.series) {
            if !names.iter().any(|(n, _, _)| *n == s.name) {
                let colour = PALETTE[names.len() % PALETTE.len()];
                names.push((s.name.clone(), colour, s.style));
            }
        }
        names
    }

    fn colour_of(colours: &[(String, &'static str, Style)], name: &str) -> &'static str {
        colours
            .iter()
            .find(|(n, _, _)| n == name)
            .map_or(GREY, |c| c.1)
    }

    /// Height of each row of panels (px): the plot and its margins, and its tallest notes.
    fn row_heights(&self) -> Vec<Real> {
        self.panels
            .chunks(2)
            .map(|row| {
                let notes = row.iter().map(|p| p.notes.len()).max().unwrap_or(0);
                MARGIN.2 + PLOT_HEIGHT + MARGIN.3 + NOTE_LINE * notes as Real + 10.0
            })
            .collect()
    }

    /// The legend laid out in rows under the panels, from `top` (px): every series, each
    /// reference level, and the ring. Boxes wrap to a new row before the figure's edge.
    pub fn legend_layout(&self, top: Real) -> Vec<LegendBox> {
        let mut entries: Vec<(String, Sample)> = self
            .colours()
            .into_iter()
            .map(|(n, c, s)| (n, Sample::Line(c, s)))
            .collect();
        let mut levels: Vec<&String> = Vec::new();
        for (_, text) in self.panels.iter().flat_map(|p| &p.levels) {
            if !levels.contains(&text) {
                levels.push(text);
            }
        }
        entries.extend(
            levels
                .into_iter()
                .map(|t| (t.clone(), Sample::Line(GREY, Style::Dashed))),
        );
        let ringed = self
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .flat_map(|s| &s.points)
            .any(|m| m.ringed);
        if ringed && !self.ring_label.is_empty() {
            entries.push((self.ring_label.clone(), Sample::Ring));
        }
        let (left, right) = (20.0, FIGURE_WIDTH as Real - 20.0);
        let mut boxes = Vec::new();
        let (mut x, mut y) = (left, top);
        for (text, sample) in entries {
            // Sample 34 px, gap 8 px, the text, 20 px to the next entry; a text too long for
            // one row is cut to fit it.
            let room = right - left - 42.0;
            let chars = text.chars().count() as Real;
            let text = if chars * EM_PER_CHAR * LEGEND_FONT > room {
                let keep = (room / (EM_PER_CHAR * LEGEND_FONT)) as usize;
                let mut t: String = text.chars().take(keep.saturating_sub(1)).collect();
                t.push('…');
                t
            } else {
                text
            };
            let width = 42.0 + text.chars().count() as Real * EM_PER_CHAR * LEGEND_FONT;
            if x + width > right && x > left {
                x = left;
                y += LEGEND_ROW;
            }
            boxes.push(LegendBox {
                text,
                sample,
                x,
                y,
                width,
            });
            x += width + 20.0;
        }
        boxes
    }

    /// Height of the whole figure (px).
    pub fn height(&self) -> Real {
        let panels: Real = self.row_heights().iter().sum();
        let legend = self.legend_layout(60.0 + panels);
        let bottom = legend.last().map_or(60.0 + panels, |b| b.y + LEGEND_ROW);
        (bottom + 15.0).ceil()
    }

    /// The figure as SVG text (with `<text>` elements in the shipped font's family).
    pub fn to_svg(&self) -> String {
        let (w, h) = (FIGURE_WIDTH as Real, self.height());
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FAMILY}"><rect width="{w}" height="{h}" fill="white"/>"#
        );
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="32" font-size="20" text-anchor="middle">{}</text>"#,
            0.5 * w,
            esc(&self.title)
        );
        let colours = self.colours();
        let mut top = 60.0;
        for (row, height) in self.panels.chunks(2).zip(self.row_heights()) {
            for (k, panel) in row.iter().enumerate() {
                draw_panel(&mut s, panel, k as Real * CELL_WIDTH, top, &colours, k);
            }
            top += height;
        }
        for b in self.legend_layout(top) {
            let y = b.y + 0.5 * LEGEND_ROW;
            match b.sample {
                Sample::Line(colour, style) => {
                    let _ = write!(
                        s,
                        r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2"{}/>"#,
                        b.x,
                        b.x + 34.0,
                        dash(style)
                    );
                }
                Sample::Ring => {
                    let _ = write!(
                        s,
                        r#"<circle cx="{:.1}" cy="{y:.1}" r="7" fill="none" stroke="{GREY}" stroke-width="1.5"/>"#,
                        b.x + 17.0
                    );
                }
            }
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="{LEGEND_FONT}">{}</text>"#,
                b.x + 42.0,
                y + 0.36 * LEGEND_FONT,
                esc(&b.text)
            );
        }
        s.push_str("</svg>\n");
        s
    }

    /// Writes `<stem>.svg` (text as paths) and `<stem>.png`.
    pub fn write(&self, stem: &Path) -> Result<(), OutputError> {
        super::write_rendered(&self.to_svg(), stem)
    }
}

/// One axis: its range in plotted units (log10 of the data on a logarithmic axis) and its
/// ticks as (plotted position, label).
struct Axis {
    lo: Real,
    hi: Real,
    ticks: Vec<(Real, String)>,
    log: bool,
}

impl Axis {
    fn new(values: &[Real], log: bool) -> Self {
        let plotted: Vec<Real> = values
            .iter()
            .filter(|v| v.is_finite() && (!log || **v > 0.0))
            .map(|v| if log { v.log10() } else { *v })
            .collect();
        let (lo, hi) = range(&plotted);
        if log {
            // A tenth of a decade either side, so that no point sits on the frame.
            let (lo, hi) = (lo - 0.1, hi + 0.1);
            Self {
                lo,
                hi,
                ticks: log_ticks(lo, hi),
                log,
            }
        } else {
            let t = ticks(lo, hi);
            let (lo, hi) = (lo.min(t[0]), hi.max(*t.last().unwrap_or(&hi)));
            Self {
                lo,
                hi,
                ticks: t.into_iter().map(|v| (v, tick_label(v))).collect(),
                log,
            }
        }
    }

    /// A data value in plotted units (NaN where a logarithmic axis cannot show it).
    fn plotted(&self, v: Real) -> Real {
        if !self.log {
            v
        } else if v > 0.0 {
            v.log10()
        } else {
            Real::NAN
        }
    }

    /// Fraction of the way along the axis.
    fn fraction(&self, v: Real) -> Real {
        (self.plotted(v) - self.lo) / (self.hi - self.lo)
    }
}

/// Ticks of a logarithmic axis over plotted [lo, hi] (decades): 1, 2, 5 × 10ⁿ, thinned to the
/// decades when there are many and filled with 1…9 × 10ⁿ when there are fewer than two.
fn log_ticks(lo: Real, hi: Real) -> Vec<(Real, String)> {
    let pick = |mantissas: &[Real]| -> Vec<(Real, String)> {
        let mut t = Vec::new();
        for n in (lo.floor() as i32)..=(hi.ceil() as i32) {
            for m in mantissas {
                let v = m * 10f64.powi(n);
                let p = v.log10();
                if p >= lo && p <= hi {
                    t.push((p, tick_label(v)));
                }
            }
        }
        t
    };
    let t = pick(&[1.0, 2.0, 5.0]);
    if t.len() > 8 {
        pick(&[1.0])
    } else if t.len() < 2 {
        pick(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
    } else {
        t
    }
}

/// One panel in the cell whose top-left corner is (`x0`, `y0`).
fn draw_panel(
    s: &mut String,
    p: &Panel,
    x0: Real,
    y0: Real,
    colours: &[(String, &'static str, Style)],
    index: usize,
) {
    let (left, top) = (x0 + MARGIN.0, y0 + MARGIN.2);
    let (pw, ph) = (CELL_WIDTH - MARGIN.0 - MARGIN.1, PLOT_HEIGHT);
    let xs: Vec<Real> = p
        .series
        .iter()
        .flat_map(|s| &s.points)
        .map(|m| m.x)
        .collect();
    let mut ys: Vec<Real> = p
        .series
        .iter()
        .flat_map(|s| &s.points)
        .map(|m| m.y)
        .collect();
    ys.extend(p.levels.iter().map(|l| l.0));
    let (ax, ay) = (Axis::new(&xs, p.log_x), Axis::new(&ys, p.log_y));
    let sx = |v: Real| left + ax.fraction(v) * pw;
    let sy = |v: Real| top + ph - ay.fraction(v) * ph;
    let _ = write!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-size="16" text-anchor="middle">{}</text>"#,
        left + 0.5 * pw,
        y0 + 26.0,
        esc(&p.title)
    );
    for (t, label) in &ax.ticks {
        let x = left + (t - ax.lo) / (ax.hi - ax.lo) * pw;
        let _ = write!(
            s,
            r##"<line x1="{x:.1}" y1="{top:.1}" x2="{x:.1}" y2="{:.1}" stroke="#dddddd"/><text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"##,
            top + ph,
            top + ph + 17.0,
            esc(label)
        );
    }
    for (t, label) in &ay.ticks {
        let y = top + ph - (t - ay.lo) / (ay.hi - ay.lo) * ph;
        let _ = write!(
            s,
            r##"<line x1="{left:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#dddddd"/><text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">{}</text>"##,
            left + pw,
            left - 6.0,
            y + 4.0,
            esc(label)
        );
    }
    let _ = write!(
        s,
        r#"<rect x="{left:.1}" y="{top:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="black"/><text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{}</text><text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">{}</text>"#,
        left + 0.5 * pw,
        top + ph + 37.0,
        esc(&p.x_label),
        x0 + 18.0,
        top + 0.5 * ph,
        x0 + 18.0,
        top + 0.5 * ph,
        esc(&p.y_label)
    );
    let _ = write!(
        s,
        r#"<clipPath id="panel{index}_{y0:.0}"><rect x="{left:.1}" y="{top:.1}" width="{pw:.1}" height="{ph:.1}"/></clipPath><g clip-path="url(#panel{index}_{y0:.0})">"#
    );
    for (y, _) in &p.levels {
        let yy = sy(*y);
        if yy.is_finite() {
            let _ = write!(
                s,
                r#"<line x1="{left:.1}" y1="{yy:.1}" x2="{:.1}" y2="{yy:.1}" stroke="{GREY}" stroke-width="1.5" stroke-dasharray="8 5"/>"#,
                left + pw
            );
        }
    }
    for series in &p.series {
        let colour = Figure::colour_of(colours, &series.name);
        let mut d = String::new();
        for m in &series.points {
            let (x, y) = (sx(m.x), sy(m.y));
            if x.is_finite() && y.is_finite() {
                let _ = write!(d, "{}{x:.2} {y:.2} ", if d.is_empty() { "M" } else { "L" });
            }
        }
        if !d.is_empty() {
            let _ = write!(
                s,
                r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="2"{}/>"#,
                dash(series.style)
            );
        }
        for m in &series.points {
            let (x, y) = (sx(m.x), sy(m.y));
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            let _ = write!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="3.5" fill="{colour}"/>"#
            );
            if m.ringed {
                let _ = write!(
                    s,
                    r#"<circle cx="{x:.1}" cy="{y:.1}" r="8" fill="none" stroke="{GREY}" stroke-width="1.5"/>"#
                );
            }
            if !m.label.is_empty() {
                // Right of the point, or left of it where the text would leave the plot.
                let width = m.label.chars().count() as Real * EM_PER_CHAR * LABEL_FONT;
                let (tx, anchor) = if x + 6.0 + width > left + pw {
                    (x - 6.0, "end")
                } else {
                    (x + 6.0, "start")
                };
                let _ = write!(
                    s,
                    r#"<text x="{tx:.1}" y="{:.1}" font-size="{LABEL_FONT}" fill="{colour}" text-anchor="{anchor}">{}</text>"#,
                    y - 6.0,
                    esc(&m.label)
                );
            }
        }
    }
    s.push_str("</g>");
    if p.series.iter().all(|s| s.points.is_empty()) {
        let _ = write!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="200" height="26" fill="white"/><text x="{:.1}" y="{:.1}" font-size="14" text-anchor="middle" fill="#777777">no estimate to show</text>"##,
            left + 0.5 * pw - 100.0,
            top + 0.25 * ph - 18.0,
            left + 0.5 * pw,
            top + 0.25 * ph
        );
    }
    for (k, note) in p.notes.iter().enumerate() {
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="{NOTE_FONT}">{}</text>"#,
            x0 + 12.0,
            top + ph + MARGIN.3 + NOTE_LINE * (k as Real + 0.7),
            esc(note)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plot::render;

    fn figure_with(series: usize, name_chars: usize) -> Figure {
        let mut f = Figure::new("title");
        f.ring_label = "coarsest spacing within 5 %".into();
        for k in 0..4 {
            let mut p = Panel::new(format!("panel {k}"), "wall time (s)", "error (%)");
            (p.log_x, p.log_y) = (true, true);
            p.levels.push((5.0, "tolerance 5 %".into()));
            for j in 0..series {
                let name: String = format!("{j}{}", "x".repeat(name_chars));
                p.series.push(PanelSeries {
                    name,
                    style: Style::Line,
                    points: (1..4)
                        .map(|i| Mark {
                            x: 10f64.powi(i),
                            y: 100.0 / (i as Real * (j + 1) as Real),
                            label: format!("{i} mm"),
                            ringed: i == 2,
                        })
                        .collect(),
                });
            }
            f.panels.push(p);
        }
        f
    }

    #[test]
    fn every_legend_entry_fits_inside_the_figure_however_many_and_long() {
        for (series, chars) in [(3, 20), (15, 40), (15, 300)] {
            let f = figure_with(series, chars);
            let h = f.height();
            let boxes = f.legend_layout(0.0);
            // Every series, the tolerance and the ring: one entry each.
            assert_eq!(boxes.len(), series + 2);
            for b in boxes {
                assert!(b.x >= 0.0 && b.x + b.width <= FIGURE_WIDTH as Real, "{b:?}");
            }
            let (svg, png) = render(&f.to_svg(), Path::new("t")).unwrap();
            assert!(!svg.contains("<text"));
            // The PNG's height is the figure's: the legend is inside the canvas.
            let height = u32::from_be_bytes([png[20], png[21], png[22], png[23]]);
            assert_eq!(height as Real, h);
        }
    }

    #[test]
    fn log_ticks_are_decades_or_their_round_multiples() {
        let t = log_ticks(-1.1, 2.1);
        let labels: Vec<&str> = t.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(labels, ["0.1", "1", "10", "100"]);
        let t = log_ticks(0.05, 0.9);
        let labels: Vec<&str> = t.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(labels, ["2", "5"]);
        let t = log_ticks(0.35, 0.65);
        let labels: Vec<&str> = t.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(labels, ["3", "4"]);
    }
}
