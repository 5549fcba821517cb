//! A small SVG line-chart writer.
//!
//! Hand-written rather than plotters because the report's tests must find
//! every series by `id`/`class` in the SVG (a silent empty plot fails), and
//! the figures must scale to a phone screen (`viewBox`, no fixed pixel size)
//! and print cleanly; plotters' SVG backend offers neither hook. The output
//! needs no fonts installed and no network.

use std::fmt::Write as _;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A filled band between `y` (lower) and `upper`.
    Band,
    /// A marker at every point; with `upper`, a whisker from `2y − upper`
    /// to `upper` (a mean ± SD).
    Points,
}

/// One series of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// `id` of the SVG element (unique within the figure).
    pub id: String,
    /// Legend text.
    pub label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values (the lower edge of a band).
    pub y: Vec<f64>,
    /// Upper edge of a band.
    pub upper: Option<Vec<f64>>,
    /// Drawing style.
    pub style: Style,
    /// Colour index into the palette.
    pub colour: usize,
}

impl Series {
    /// A solid line.
    pub fn line(id: &str, label: &str, x: Vec<f64>, y: Vec<f64>, colour: usize) -> Series {
        Series { id: id.to_owned(), label: label.to_owned(), x, y, upper: None, style: Style::Line, colour }
    }

    /// A dashed line.
    pub fn dashed(id: &str, label: &str, x: Vec<f64>, y: Vec<f64>, colour: usize) -> Series {
        Series { style: Style::Dashed, ..Series::line(id, label, x, y, colour) }
    }

    /// A marker at every point (per-stroke values, per-seat means).
    pub fn points(id: &str, label: &str, x: Vec<f64>, y: Vec<f64>, colour: usize) -> Series {
        Series { style: Style::Points, ..Series::line(id, label, x, y, colour) }
    }

    /// Markers with symmetric whiskers `y ± half_width` (a mean ± SD).
    pub fn points_with_bars(id: &str, label: &str, x: Vec<f64>, y: Vec<f64>, half_width: &[f64], colour: usize) -> Series {
        let upper = y.iter().zip(half_width).map(|(v, h)| v + h).collect();
        Series { style: Style::Points, upper: Some(upper), ..Series::line(id, label, x, y, colour) }
    }

    /// A band between `lower` and `upper`.
    pub fn band(id: &str, label: &str, x: Vec<f64>, lower: Vec<f64>, upper: Vec<f64>, colour: usize) -> Series {
        Series { upper: Some(upper), style: Style::Band, ..Series::line(id, label, x, lower, colour) }
    }
}

/// A shaded x-range, e.g. the drive phase.
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    /// Class of the element (`drive`, `recovery`).
    pub class: String,
    /// Label drawn at the top.
    pub label: String,
    /// Start and end on the x axis.
    pub from: f64,
    /// End on the x axis.
    pub to: f64,
}

/// A line chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// `id` of the `<svg>` element.
    pub id: String,
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Series, drawn in order (bands first is up to the caller).
    pub series: Vec<Series>,
    /// Shaded ranges.
    pub spans: Vec<Span>,
}

/// Colour-blind-safe palette (Okabe–Ito, with its pale yellow swapped for
/// olive so every line reads on white paper).
const PALETTE: [&str; 8] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#999933"];

const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 420.0;
const LEFT: f64 = 72.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 44.0;
const BOTTOM: f64 = 58.0;

/// "Nice" tick values covering `[lo, hi]`.
pub fn ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn format_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize + usize::from(step * 10f64.powi((-step.log10().floor()) as i32) % 1.0 > 1e-9)
    };
    let text = format!("{v:.decimals$}");
    if text == "-0" {
        "0".to_owned()
    } else {
        text
    }
}

impl Chart {
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut y = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for v in &s.x {
                if v.is_finite() {
                    x = (x.0.min(*v), x.1.max(*v));
                }
            }
            for v in s.y.iter().chain(s.upper.iter().flatten()) {
                if v.is_finite() {
                    y = (y.0.min(*v), y.1.max(*v));
                }
            }
            if let (Style::Points, Some(upper)) = (s.style, &s.upper) {
                // The lower whisker, 2y − upper.
                for (v, u) in s.y.iter().zip(upper) {
                    let lo = 2.0 * v - u;
                    if lo.is_finite() {
                        y = (y.0.min(lo), y.1.max(lo));
                    }
                }
            }
        }
        if !x.0.is_finite() {
            x = (0.0, 1.0);
        }
        if self.series.iter().any(|s| s.style == Style::Points) {
            // Markers sit inside the frame, not on it.
            let pad = 0.05 * (x.1 - x.0).max(1.0);
            x = (x.0 - pad, x.1 + pad);
        }
        if !y.0.is_finite() {
            y = (0.0, 1.0);
        }
        if x.1 <= x.0 {
            x.1 = x.0 + 1.0;
        }
        if y.1 <= y.0 {
            y = (y.0 - 1.0, y.1 + 1.0);
        }
        let pad = 0.05 * (y.1 - y.0);
        (x.0, x.1, y.0 - pad, y.1 + pad)
    }

    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let frame = Frame::of(self.bounds());
        let mut out = String::with_capacity(16 * 1024);
        self.write_header(&mut out);
        self.write_spans(&mut out, &frame);
        self.write_axes(&mut out, &frame);
        self.write_series(&mut out, &frame);
        self.write_legend(&mut out, &frame);
        out.push_str("</svg>\n");
        out
    }

    /// The opening tag, the white page and the title.
    fn write_header(&self, out: &mut String) {
        let _ = write!(
            out,
            r##"<svg xmlns="http://www.w3.org/2000/svg" id="{}" class="figure" viewBox="0 0 {WIDTH} {HEIGHT}" width="100%" role="img" aria-label="{}" font-family="Helvetica, Arial, sans-serif" font-size="13">"##,
            escape(&self.id),
            escape(&self.title)
        );
        let _ = write!(out, r##"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"##);
        let _ = write!(
            out,
            r##"<text class="title" x="{}" y="24" text-anchor="middle" font-size="16" font-weight="bold">{}</text>"##,
            WIDTH / 2.0,
            escape(&self.title)
        );
    }

    /// The shaded phases (drive, recovery) behind everything.
    fn write_spans(&self, out: &mut String, f: &Frame) {
        for span in &self.spans {
            let (a, b) = (f.sx(span.from.max(f.x0)), f.sx(span.to.min(f.x1)));
            if b > a {
                let fill = if span.class == "drive" { "#0072B2" } else { "#999999" };
                let _ = write!(
                    out,
                    r##"<g class="span {}"><rect x="{a:.1}" y="{TOP}" width="{:.1}" height="{}" fill="{fill}" fill-opacity="0.08"/><text x="{:.1}" y="{}" text-anchor="middle" fill="#555" font-size="11">{}</text></g>"##,
                    escape(&span.class),
                    b - a,
                    f.ph,
                    (a + b) / 2.0,
                    TOP + f.ph - 8.0,
                    escape(&span.label)
                );
            }
        }
    }

    /// Grid, zero line, frame, ticks and axis labels.
    fn write_axes(&self, out: &mut String, f: &Frame) {
        let (pw, ph) = (f.pw, f.ph);
        let xt = ticks(f.x0, f.x1, 8);
        let yt = ticks(f.y0, f.y1, 6);
        let xstep = if xt.len() > 1 { xt[1] - xt[0] } else { 1.0 };
        let ystep = if yt.len() > 1 { yt[1] - yt[0] } else { 1.0 };
        out.push_str(r##"<g class="grid" stroke="#e0e0e0" stroke-width="1">"##);
        for t in &xt {
            let _ = write!(out, r##"<line x1="{0:.1}" y1="{TOP}" x2="{0:.1}" y2="{1}"/>"##, f.sx(*t), TOP + ph);
        }
        for t in &yt {
            let _ = write!(out, r##"<line x1="{LEFT}" y1="{0:.1}" x2="{1}" y2="{0:.1}"/>"##, f.sy(*t), LEFT + pw);
        }
        out.push_str("</g>");
        if f.y0 < 0.0 && f.y1 > 0.0 {
            let _ = write!(
                out,
                r##"<line class="zero" x1="{LEFT}" y1="{0:.1}" x2="{1}" y2="{0:.1}" stroke="#888" stroke-width="1"/>"##,
                f.sy(0.0),
                LEFT + pw
            );
        }
        let _ = write!(out, r##"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##);
        out.push_str(r##"<g class="ticks" fill="#333" font-size="12">"##);
        for t in &xt {
            let _ = write!(
                out,
                r##"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"##,
                f.sx(*t),
                TOP + ph + 18.0,
                format_tick(*t, xstep)
            );
        }
        for t in &yt {
            let _ =
                write!(out, r##"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"##, LEFT - 6.0, f.sy(*t) + 4.0, format_tick(*t, ystep));
        }
        out.push_str("</g>");
        let _ = write!(
            out,
            r##"<text class="x-label" x="{}" y="{}" text-anchor="middle">{}</text>"##,
            LEFT + pw / 2.0,
            HEIGHT - 14.0,
            escape(&self.x_label)
        );
        let _ = write!(
            out,
            r##"<text class="y-label" transform="translate(16 {}) rotate(-90)" text-anchor="middle">{}</text>"##,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
    }

    /// Every series, clipped to the plot area.
    fn write_series(&self, out: &mut String, f: &Frame) {
        let (pw, ph) = (f.pw, f.ph);
        let clip = format!("{}-clip", escape(&self.id));
        let _ = write!(
            out,
            r##"<clipPath id="{clip}"><rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/></clipPath><g clip-path="url(#{clip})">"##
        );
        for s in &self.series {
            let colour = PALETTE[s.colour % PALETTE.len()];
            let points = f.points(&s.x, &s.y);
            match (s.style, &s.upper) {
                (Style::Band, Some(upper)) => write_band(out, s, colour, &points, &f.points(&s.x, upper)),
                (Style::Points, upper) => write_points(out, s, colour, &points, upper.as_deref(), f),
                _ => write_line(out, s, colour, &points),
            }
        }
        out.push_str("</g>");
    }

    /// The legend, top-right inside the plot, of the labelled series.
    fn write_legend(&self, out: &mut String, f: &Frame) {
        let labelled: Vec<&Series> = self.series.iter().filter(|s| !s.label.is_empty()).collect();
        if labelled.is_empty() {
            return;
        }
        let lw = 12.0 + 7.2 * labelled.iter().map(|s| s.label.chars().count()).max().unwrap_or(0) as f64 + 30.0;
        let lx = LEFT + f.pw - lw - 6.0;
        let _ = write!(
            out,
            r##"<g class="legend"><rect x="{lx:.1}" y="{}" width="{lw:.1}" height="{}" fill="white" fill-opacity="0.85" stroke="#ccc"/>"##,
            TOP + 6.0,
            8.0 + 18.0 * labelled.len() as f64
        );
        for (k, s) in labelled.iter().enumerate() {
            let y = TOP + 20.0 + 18.0 * k as f64;
            let colour = PALETTE[s.colour % PALETTE.len()];
            let (opacity, dash) = match s.style {
                Style::Band => ("0.4", ""),
                Style::Dashed => ("1", r##" stroke-dasharray="6 4""##),
                Style::Line | Style::Points => ("1", ""),
            };
            let _ = write!(
                out,
                r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="{}" stroke-opacity="{opacity}"{dash}/><text x="{:.1}" y="{:.1}">{}</text>"##,
                lx + 8.0,
                lx + 32.0,
                if s.style == Style::Band { 8 } else { 2 },
                lx + 38.0,
                y + 4.0,
                escape(&s.label)
            );
        }
        out.push_str("</g>");
    }
}

/// The plot area of a chart and its data bounds: data to page coordinates.
struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// The plot area's width and height on the page.
    pw: f64,
    ph: f64,
}

impl Frame {
    fn of((x0, x1, y0, y1): (f64, f64, f64, f64)) -> Frame {
        Frame { x0, x1, y0, y1, pw: WIDTH - LEFT - RIGHT, ph: HEIGHT - TOP - BOTTOM }
    }

    fn sx(&self, x: f64) -> f64 {
        LEFT + (x - self.x0) / (self.x1 - self.x0) * self.pw
    }

    fn sy(&self, y: f64) -> f64 {
        TOP + (1.0 - (y - self.y0) / (self.y1 - self.y0)) * self.ph
    }

    /// The finite points of a series on the page.
    fn points(&self, x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
        x.iter().zip(y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (self.sx(*x), self.sy(*y))).collect()
    }
}

/// A band between a series' `y` (its lower edge) and its `upper`.
fn write_band(out: &mut String, s: &Series, colour: &str, lower: &[(f64, f64)], upper: &[(f64, f64)]) {
    let mut d = String::new();
    for (k, (x, y)) in lower.iter().enumerate() {
        let _ = write!(d, "{}{x:.1},{y:.1}", if k == 0 { "M" } else { "L" });
    }
    for (x, y) in upper.iter().rev() {
        let _ = write!(d, "L{x:.1},{y:.1}");
    }
    d.push('Z');
    let _ =
        write!(out, r##"<path id="{}" class="series band" d="{d}" fill="{colour}" fill-opacity="0.18" stroke="none"/>"##, escape(&s.id));
}

/// Points with, where the series has an `upper`, whiskers symmetric about
/// each point.
fn write_points(out: &mut String, s: &Series, colour: &str, points: &[(f64, f64)], upper: Option<&[f64]>, f: &Frame) {
    let _ = write!(
        out,
        r##"<g id="{}" class="series points" fill="{colour}" stroke="{colour}" data-points="{}">"##,
        escape(&s.id),
        points.len()
    );
    let whiskers: Vec<(f64, f64, f64)> = match upper {
        Some(upper) => {
            s.x.iter()
                .zip(&s.y)
                .zip(upper)
                .filter(|((x, y), u)| x.is_finite() && y.is_finite() && u.is_finite())
                .map(|((x, y), u)| (f.sx(*x), f.sy(2.0 * y - u), f.sy(*u)))
                .collect()
        }
        None => Vec::new(),
    };
    for (x, lo, hi) in whiskers {
        let _ = write!(out, r##"<line x1="{x:.1}" y1="{lo:.1}" x2="{x:.1}" y2="{hi:.1}" stroke-width="1.5"/>"##);
    }
    for (x, y) in points {
        let _ = write!(out, r##"<circle cx="{x:.1}" cy="{y:.1}" r="3"/>"##);
    }
    out.push_str("</g>");
}

/// A line, solid or dashed.
fn write_line(out: &mut String, s: &Series, colour: &str, points: &[(f64, f64)]) {
    let mut d = String::new();
    for (k, (x, y)) in points.iter().enumerate() {
        let _ = write!(d, "{}{x:.1},{y:.1}", if k == 0 { "M" } else { "L" });
    }
    let dash = if s.style == Style::Dashed { r##" stroke-dasharray="6 4""## } else { "" };
    let _ = write!(
        out,
        r##"<path id="{}" class="series line" d="{d}" fill="none" stroke="{colour}" stroke-width="2"{dash} data-points="{}"/>"##,
        escape(&s.id),
        points.len()
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_inside_the_range() {
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(-3.2, 4.1, 6);
        assert!(t.iter().all(|v| (-3.2..=4.1).contains(v)));
        assert!(t.contains(&0.0));
    }

    #[test]
    fn every_series_is_in_the_svg_with_its_points() {
        let chart = Chart {
            id: "test".to_owned(),
            title: "a < b".to_owned(),
            x_label: "time (s)".to_owned(),
            y_label: "force (N)".to_owned(),
            series: vec![
                Series::band("sd", "±1 SD", vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0], vec![1.0, 2.0, 1.0], 0),
                Series::line("mean", "mean", vec![0.0, 1.0, 2.0], vec![0.5, 1.5, 0.5], 0),
            ],
            spans: vec![Span { class: "drive".to_owned(), label: "drive".to_owned(), from: 0.0, to: 1.0 }],
        };
        let svg = chart.to_svg();
        assert!(svg.contains(r##"id="sd" class="series band""##));
        assert!(svg.contains(r##"id="mean" class="series line""##) && svg.contains(r##"data-points="3""##));
        assert!(svg.contains("a &lt; b") && svg.contains("class=\"span drive\""));
    }
}

/// A heat map over two axes: `values[row][column]`, `None` for an infeasible cell.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeatMap {
    /// `id` of the `<svg>`.
    pub id: String,
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Column values (x).
    pub x: Vec<f64>,
    /// Row values (y).
    pub y: Vec<f64>,
    /// Cell values by row then column.
    pub values: Vec<Vec<Option<f64>>>,
    /// Unit of the values, for the colour bar.
    pub unit: String,
    /// Decimals of the cell labels.
    pub decimals: usize,
    /// Cells to frame as energy-creating (docs/model.md §8), by row then column; may be empty.
    pub marked: Vec<Vec<bool>>,
    /// Column and row labels; `None`: the values as changes in cm (a rigging sweep's axes).
    pub tick_labels: Option<(Vec<String>, Vec<String>)>,
}

/// A perceptually ordered colour ramp (viridis, 5 stops, linear in between).
fn ramp(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    format!("#{:02x}{:02x}{:02x}", mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl HeatMap {
    /// The heat map as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (nx, ny) = (self.x.len().max(1), self.y.len().max(1));
        let pw = WIDTH - LEFT - RIGHT - 90.0;
        let ph = HEIGHT - TOP - BOTTOM;
        let (cw, ch) = (pw / nx as f64, ph / ny as f64);
        let finite: Vec<f64> = self.values.iter().flatten().flatten().copied().filter(|v| v.is_finite()).collect();
        let lo = finite.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = finite.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let span = if hi > lo { hi - lo } else { 1.0 };
        let mut out = String::with_capacity(32 * 1024);
        let _ = write!(
            out,
            r##"<svg xmlns="http://www.w3.org/2000/svg" id="{}" class="figure heatmap" viewBox="0 0 {WIDTH} {HEIGHT}" width="100%" role="img" aria-label="{}" font-family="Helvetica, Arial, sans-serif" font-size="12"><rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"##,
            escape(&self.id),
            escape(&self.title)
        );
        let _ = write!(
            out,
            r##"<text class="title" x="{}" y="24" text-anchor="middle" font-size="16" font-weight="bold">{}</text>"##,
            WIDTH / 2.0,
            escape(&self.title)
        );
        let labels = nx * ny <= 150;
        for (r, row) in self.values.iter().enumerate() {
            for (c, value) in row.iter().enumerate() {
                let x = LEFT + c as f64 * cw;
                // Row 0 at the bottom, as on a y axis.
                let y = TOP + (ny - 1 - r) as f64 * ch;
                match value {
                    Some(v) => {
                        let t = (v - lo) / span;
                        let _ = write!(
                            out,
                            r##"<rect class="cell" x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{}" data-value="{v}"/>"##,
                            cw + 0.3,
                            ch + 0.3,
                            ramp(t)
                        );
                        if self.marked.get(r).and_then(|row| row.get(c)).copied().unwrap_or(false) {
                            let _ = write!(
                                out,
                                r##"<rect class="cell creates-energy" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#d62728" stroke-width="2"/><text x="{:.1}" y="{:.1}" fill="#d62728" font-size="11" font-weight="bold">!</text>"##,
                                x + 1.0,
                                y + 1.0,
                                (cw - 2.0).max(0.5),
                                (ch - 2.0).max(0.5),
                                x + 3.0,
                                y + 12.0
                            );
                        }
                        if labels {
                            let ink = if t > 0.6 { "#000" } else { "#fff" };
                            let _ = write!(
                                out,
                                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="{ink}" font-size="11">{v:.*}</text>"##,
                                x + cw / 2.0,
                                y + ch / 2.0 + 4.0,
                                self.decimals
                            );
                        }
                    }
                    None => {
                        let _ = write!(
                            out,
                            r##"<rect class="cell infeasible" x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="#ddd" stroke="#fff"/>"##,
                            cw + 0.3,
                            ch + 0.3
                        );
                        if labels {
                            let _ = write!(
                                out,
                                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#777" font-size="11">✕</text>"##,
                                x + cw / 2.0,
                                y + ch / 2.0 + 4.0
                            );
                        }
                    }
                }
            }
        }
        let _ = write!(out, r##"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##);
        let every = |n: usize| (n / 9).max(1);
        // `x_axis`: the first list of tick labels, else the second.
        let label = |k: usize, v: f64, x_axis: bool| match &self.tick_labels {
            Some((xs, ys)) => (if x_axis { xs } else { ys }).get(k).cloned().unwrap_or_default(),
            None => format!("{:+.1}", v * 100.0),
        };
        for (c, v) in self.x.iter().enumerate().filter(|(c, _)| c % every(nx) == 0) {
            let _ = write!(
                out,
                r##"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"##,
                LEFT + (c as f64 + 0.5) * cw,
                TOP + ph + 16.0,
                escape(&label(c, *v, true))
            );
        }
        for (r, v) in self.y.iter().enumerate().filter(|(r, _)| r % every(ny) == 0) {
            let _ = write!(
                out,
                r##"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
                LEFT - 6.0,
                TOP + (ny - 1 - r) as f64 * ch + ch / 2.0 + 4.0,
                escape(&label(r, *v, false))
            );
        }
        let _ = write!(
            out,
            r##"<text class="x-label" x="{}" y="{}" text-anchor="middle" font-size="13">{}</text>"##,
            LEFT + pw / 2.0,
            HEIGHT - 14.0,
            escape(&self.x_label)
        );
        let _ = write!(
            out,
            r##"<text class="y-label" transform="translate(16 {}) rotate(-90)" text-anchor="middle" font-size="13">{}</text>"##,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
        // Colour bar.
        let bx = LEFT + pw + 24.0;
        out.push_str(r##"<g class="colourbar">"##);
        for k in 0..50 {
            let t = k as f64 / 49.0;
            let _ = write!(
                out,
                r##"<rect x="{bx}" y="{:.1}" width="18" height="{:.1}" fill="{}"/>"##,
                TOP + (1.0 - t) * (ph - ph / 50.0),
                ph / 50.0 + 0.5,
                ramp(t)
            );
        }
        if lo.is_finite() {
            let _ = write!(
                out,
                r##"<text x="{}" y="{}" font-size="11">{hi:.*}</text><text x="{}" y="{}" font-size="11">{lo:.*}</text>"##,
                bx + 22.0,
                TOP + 10.0,
                self.decimals,
                bx + 22.0,
                TOP + ph,
                self.decimals
            );
        }
        let _ = write!(
            out,
            r##"<text x="{}" y="{}" font-size="11" text-anchor="middle" transform="rotate(90 {} {})">{}</text>"##,
            bx + 70.0,
            TOP + ph / 2.0,
            bx + 70.0,
            TOP + ph / 2.0,
            escape(&self.unit)
        );
        out.push_str("</g></svg>\n");
        out
    }
}
