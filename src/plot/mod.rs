//! Charts for the studies, as PNG and SVG: grouped bars (Figures 5.2 and 6.6), line
//! families (Figures 4.27, 4.28, 5.3, 6.7) and maps over a design grid with the
//! constraints drawn. Charts are rendered in memory ([`ChartFile`]): the caller stages
//! them with the command's other outputs (`crate::output::OutputSet`).

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Width and height of every chart, pixels.
pub const SIZE_PX: (u32, u32) = (1200, 650);
/// Width of the legend panel on the right, pixels.
const LEGEND_PX: u32 = 280;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // DejaVu Sans, shipped with the source so charts render the same everywhere.
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// A chart could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[error("chart {}: {message}", path.display())]
pub struct PlotError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// A rendered chart file, not yet written.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartFile {
    /// Where it goes.
    pub path: PathBuf,
    /// Its bytes (PNG or SVG).
    pub bytes: Vec<u8>,
}

/// Encodes an RGB buffer of [`SIZE_PX`] as PNG.
fn encode_png(rgb: &[u8]) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, SIZE_PX.0, SIZE_PX.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(rgb)?;
    }
    Ok(out)
}

/// One named series of points.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Palette index.
    pub color: usize,
    /// Drawn dashed (constraints, limits).
    pub dashed: bool,
}

/// A mark on a chart (an optimum).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Legend label.
    pub label: String,
    /// Where.
    pub at: (f64, f64),
}

fn color(i: usize) -> RGBColor {
    const P: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    P[i % P.len()]
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A chart's area and its legend's.
type Areas<DB> = (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>);

/// Renders `stem.png` and `stem.svg` of a chart drawn by `draw` on either backend.
macro_rules! write_both {
    ($stem:expr, $draw:expr) => {{
        register_font();
        let stem: &Path = $stem;
        let png_path = stem.with_extension("png");
        let svg_path = stem.with_extension("svg");
        let err = |path: &Path, e: &dyn std::fmt::Display| PlotError {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let mut rgb = vec![255u8; (SIZE_PX.0 * SIZE_PX.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, SIZE_PX).into_drawing_area();
            let r: DrawResult = $draw(&root);
            r.map_err(|e| err(&png_path, &e))?;
            root.present().map_err(|e| err(&png_path, &e))?;
        }
        let png = encode_png(&rgb).map_err(|e| err(&png_path, &e))?;
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, SIZE_PX).into_drawing_area();
            let r: DrawResult = $draw(&root);
            r.map_err(|e| err(&svg_path, &e))?;
            root.present().map_err(|e| err(&svg_path, &e))?;
        }
        Ok::<Vec<ChartFile>, PlotError>(vec![
            ChartFile {
                path: png_path,
                bytes: png,
            },
            ChartFile {
                path: svg_path,
                bytes: text.into_bytes(),
            },
        ])
    }};
}

/// A blue-green-yellow ramp for `u` in 0..1 (after viridis).
fn ramp(u: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = u.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let t = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let l = |p: f64, q: f64| (p + (q - p) * t).round() as u8;
    RGBColor(l(a.0, b.0), l(a.1, b.1), l(a.2, b.2))
}

fn range(values: impl Iterator<Item = f64>, include_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    (
        lo - if include_zero && lo == 0.0 { 0.0 } else { pad },
        hi + pad,
    )
}

/// Splits a title into its first line and an optional second line (the subtitle).
fn split_title(title: &str) -> (&str, Option<&str>) {
    match title.split_once('\n') {
        Some((a, b)) => (a, Some(b)),
        None => (title, None),
    }
}

/// Draws the title (and subtitle) on top of `root`; returns the chart's area (left) and
/// the legend's (right).
fn layout<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<Areas<DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (t, sub) = split_title(title);
    let head = if sub.is_some() { 62 } else { 40 };
    let (top, rest) = root.split_vertically(head);
    let centre = (SIZE_PX.0 / 2) as i32;
    let style = |size: f64| {
        TextStyle::from(("sans-serif", size).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ),
        )
    };
    top.draw(&Text::new(t.to_string(), (centre, 8), style(22.0)))?;
    if let Some(sub) = sub {
        top.draw(&Text::new(sub.to_string(), (centre, 38), style(15.0)))?;
    }
    let (chart, legend) = rest.split_horizontally(SIZE_PX.0 - LEGEND_PX);
    Ok((chart, legend))
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
enum Swatch {
    Solid,
    Dashed,
    Block,
    Dot,
}

/// A legend in its own panel, so it never hides the data.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, Swatch)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let font = ("sans-serif", 13).into_font();
    let mut y = 30;
    for (label, c, swatch) in entries.iter().filter(|e| !e.0.is_empty()) {
        let x = 8;
        match swatch {
            Swatch::Solid => {
                area.draw(&PathElement::new([(x, y), (x + 26, y)], c.stroke_width(3)))?
            }
            Swatch::Dashed => {
                for k in 0..3 {
                    let x0 = x + 10 * k;
                    area.draw(&PathElement::new([(x0, y), (x0 + 6, y)], c.stroke_width(3)))?;
                }
            }
            Swatch::Block => {
                area.draw(&Rectangle::new([(x, y - 6), (x + 26, y + 6)], c.filled()))?
            }
            Swatch::Dot => area.draw(&Circle::new((x + 13, y), 6, c.filled()))?,
        }
        // Long labels wrap onto a second line.
        let (a, b) = wrap(label, 30);
        area.draw(&Text::new(a, (x + 34, y - 7), font.clone()))?;
        if let Some(b) = b {
            area.draw(&Text::new(b, (x + 34, y + 8), font.clone()))?;
            y += 14;
        }
        y += 24;
    }
    Ok(())
}

fn wrap(label: &str, width: usize) -> (String, Option<String>) {
    if label.chars().count() <= width {
        return (label.to_string(), None);
    }
    let cut = label
        .char_indices()
        .filter(|(i, c)| *c == ' ' && *i <= width)
        .map(|(i, _)| i)
        .next_back()
        .unwrap_or(width.min(label.len()));
    (
        label[..cut].to_string(),
        Some(label[cut..].trim().to_string()),
    )
}

/// A tick label without trailing noise: 20000, 1.5, 0.025.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 || a == 0.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.2}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Grouped bars: one group per category, one bar per series (Figures 5.2 and 6.6, with
/// both models side by side).
pub fn bars(
    stem: &Path,
    title: &str,
    x_label: &str,
    categories: &[String],
    y_label: &str,
    series: &[(String, Vec<f64>)],
) -> Result<Vec<ChartFile>, PlotError> {
    let n = categories.len().max(1);
    let k = series.len().max(1);
    let (_, hi) = range(series.iter().flat_map(|s| s.1.iter().copied()), true);
    write_both!(stem, |root: &DrawingArea<_, Shift>| -> DrawResult {
        let (area, panel) = layout(root, title)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..hi)?;
        // Many categories: a smaller font so that their labels do not overlap.
        let x_font = if n > 12 { 11 } else { 14 };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(2 * n + 2)
            .x_label_formatter(&|x| {
                // Groups are centred on whole numbers; other ticks stay blank.
                let i = x.round();
                if (x - i).abs() > 1e-6 || i < 0.0 {
                    return String::new();
                }
                categories.get(i as usize).cloned().unwrap_or_default()
            })
            .y_label_formatter(&|v| tick(*v))
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .x_label_style(("sans-serif", x_font))
            .draw()?;
        let width = 0.8 / k as f64;
        let mut entries = Vec::new();
        for (j, (name, values)) in series.iter().enumerate() {
            let c = color(j);
            chart.draw_series(
                values
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(|(i, v)| {
                        let x0 = i as f64 - 0.4 + j as f64 * width;
                        Rectangle::new([(x0, 0.0), (x0 + width * 0.95, *v)], c.filled())
                    }),
            )?;
            entries.push((name.clone(), c, Swatch::Block));
        }
        legend(&panel, &entries)
    })
}

/// Lines over x (linear or logarithmic), with optional marks. A line without a label
/// has no legend entry (the dashed continuation of a labelled one).
pub fn lines(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    log_x: bool,
    series: &[Line],
    marks: &[Mark],
) -> Result<Vec<ChartFile>, PlotError> {
    let xs = || {
        series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .filter(|x| x.is_finite())
    };
    let (ylo, yhi) = range(
        series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(marks.iter().map(|m| m.at.1)),
        false,
    );
    let (xlo, xhi) = if log_x {
        (
            xs().filter(|x| *x > 0.0).fold(f64::INFINITY, f64::min),
            xs().fold(0.0, f64::max),
        )
    } else {
        range(xs(), false)
    };
    let (xlo, xhi) = if xlo.is_finite() && xhi > xlo {
        (xlo, xhi)
    } else {
        (1.0, 10.0)
    };
    write_both!(stem, |root: &DrawingArea<_, Shift>| -> DrawResult {
        let (area, panel) = layout(root, title)?;
        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80);
        let mut entries = Vec::new();
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc(x_label)
                    .y_desc(y_label)
                    .x_label_formatter(&|v| tick(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .label_style(("sans-serif", 14))
                    .draw()?;
                for s in series {
                    let c = color(s.color);
                    let pts = s
                        .points
                        .iter()
                        .copied()
                        .filter(|p| p.0.is_finite() && p.1.is_finite());
                    if s.dashed {
                        chart.draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2)))?;
                        entries.push((s.label.clone(), c, Swatch::Dashed));
                    } else {
                        chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
                        entries.push((s.label.clone(), c, Swatch::Solid));
                    }
                }
                for m in marks {
                    chart.draw_series([Circle::new(m.at, 7, BLACK.filled())])?;
                    entries.push((m.label.clone(), BLACK, Swatch::Dot));
                }
            }};
        }
        if log_x {
            body!(builder.build_cartesian_2d((xlo..xhi).log_scale(), ylo..yhi)?);
        } else {
            body!(builder.build_cartesian_2d(xlo..xhi, ylo..yhi)?);
        }
        legend(&panel, &entries)
    })
}

/// A constraint on a map: the cells where it holds, drawn as their outline.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// Legend label.
    pub label: String,
    /// Palette index.
    pub color: usize,
    /// `holds[i][j]` for the cell at `xs[i]`, `ys[j]`.
    pub holds: Vec<Vec<bool>>,
}

/// A map of `values[i][j]` over `xs[i]` and `ys[j]`, coloured from low (blue) to high
/// (yellow); cells where a constraint fails are washed out, each constraint's boundary
/// is drawn between the cells where it holds and those where it fails; marks on top.
#[allow(clippy::too_many_arguments)]
pub fn map(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<f64>],
    boundaries: &[Boundary],
    marks: &[Mark],
) -> Result<Vec<ChartFile>, PlotError> {
    let (vlo, vhi) = range(values.iter().flatten().copied(), false);
    let edges = |v: &[f64]| -> Vec<f64> {
        let n = v.len();
        if n == 1 {
            return vec![v[0] * 0.9 - 1e-9, v[0] * 1.1 + 1e-9];
        }
        let mut e = Vec::with_capacity(n + 1);
        e.push(v[0] - 0.5 * (v[1] - v[0]));
        for i in 0..n - 1 {
            e.push(0.5 * (v[i] + v[i + 1]));
        }
        e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
        e
    };
    let (ex, ey) = (edges(xs), edges(ys));
    let holds = |b: &Boundary, i: usize, j: usize| {
        b.holds
            .get(i)
            .and_then(|r| r.get(j))
            .copied()
            .unwrap_or(true)
    };
    write_both!(stem, |root: &DrawingArea<_, Shift>| -> DrawResult {
        let (area, panel) = layout(root, title)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style(("sans-serif", 14))
            .draw()?;
        for (i, row) in values.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let u = if vhi > vlo {
                    (v - vlo) / (vhi - vlo)
                } else {
                    0.5
                };
                let ok = boundaries.iter().all(|b| holds(b, i, j));
                let c = if !v.is_finite() {
                    RGBColor(255, 255, 255).filled()
                } else if ok {
                    ramp(u).filled()
                } else {
                    ramp(u).mix(0.3).filled()
                };
                chart.draw_series([Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], c)])?;
            }
        }
        let mut entries = vec![(
            format!("colour: {} (blue) to {} (yellow)", tick(vlo), tick(vhi)),
            WHITE,
            Swatch::Block,
        )];
        for b in boundaries {
            let c = color(b.color);
            let mut segments = Vec::new();
            for i in 0..xs.len() {
                for j in 0..ys.len() {
                    if i + 1 < xs.len() && holds(b, i, j) != holds(b, i + 1, j) {
                        segments.push([(ex[i + 1], ey[j]), (ex[i + 1], ey[j + 1])]);
                    }
                    if j + 1 < ys.len() && holds(b, i, j) != holds(b, i, j + 1) {
                        segments.push([(ex[i], ey[j + 1]), (ex[i + 1], ey[j + 1])]);
                    }
                }
            }
            chart.draw_series(
                segments
                    .into_iter()
                    .map(|s| PathElement::new(s, c.stroke_width(3))),
            )?;
            entries.push((b.label.clone(), c, Swatch::Solid));
        }
        for m in marks {
            chart.draw_series([Circle::new(m.at, 8, RED.filled())])?;
            entries.push((m.label.clone(), RED, Swatch::Dot));
        }
        entries.push((
            "washed out: violates a constraint".to_string(),
            RGBColor(220, 220, 220),
            Swatch::Block,
        ));
        legend(&panel, &entries)
    })
}
