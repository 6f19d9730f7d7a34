//! Figures as SVG and PNG with plotters.
//!
//! The text of every figure is laid out with DejaVu Sans, compiled into the binary and
//! registered in plotters' `ab_glyph` font table, so the PNG needs no system font and no
//! fontconfig, and the SVG (which names the same family) has the same metrics.
//!
//! Axes are our own [`Axis`] coordinate (linear or log10) so that tick positions, tick
//! labels and the space reserved for them are under our control and never overlap.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points.
    Line,
    /// A marker at each point.
    Points,
    /// A dashed line through the points.
    Dashed,
}

/// One data series; `x` and `y` are paired by index (the longer one is cut to the shorter).
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub style: Style,
}

/// What kind of plot a figure is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FigureKind {
    /// Plain x–y curves.
    Lines,
    /// A journal orbit: equal aspect, x and y in the same unit, with the clearance circle of
    /// radius `clearance` centred at 0 (no circle when `clearance` is not positive).
    /// `log_y` is ignored.
    Orbit { clearance: f64 },
    /// An amplitude spectrum: x = order (×), y = amplitude, one vertical stem per point
    /// from 0 (or the lowest decade when `log_y`); `Points` adds a marker on each stem,
    /// `Dashed` dashes them.
    Spectrum,
}

/// A figure, written as `{id}.svg` and `{id}.png`.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem: letters, digits, `-`, `_` and `.`.
    pub id: String,
    pub title: String,
    /// Axis labels, units included (e.g. `"speed (rpm)"`).
    pub x_label: String,
    pub y_label: String,
    pub kind: FigureKind,
    pub series: Vec<Series>,
    /// Logarithmic y axis (Lines and Spectrum); points with y ≤ 0 are left out.
    pub log_y: bool,
}

/// Pixel size of both the SVG and the PNG.
pub const SIZE: (u32, u32) = (900, 600);

/// The PNG is rendered this many times larger, then averaged down (anti-aliasing).
const SUPERSAMPLE: u32 = 3;

/// The family the figures' text is set in; the SVG names it as is (a CSS font list).
pub const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";
const FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

const TITLE_PX: f64 = 22.0;
const DESC_PX: f64 = 17.0;
const TICK_PX: f64 = 15.0;
const LEGEND_PX: f64 = 15.0;
const TICK_MARK: i32 = 5;
const MARGIN: i32 = 14;
const MARGIN_RIGHT: i32 = 28;

/// Matplotlib's "tab10": distinct, and readable by most colour-blind readers.
const PALETTE: [RGBColor; 10] = [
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
const INK: RGBColor = RGBColor(30, 30, 30);
const CLEARANCE: RGBColor = RGBColor(90, 90, 90);
const CLEARANCE_LABEL: &str = "clearance circle";

/// Writes `dir/{id}.svg` and `dir/{id}.png` (creating `dir`).
pub fn write_figure(fig: &Figure, dir: &Path) -> Result<()> {
    super::check_id(&fig.id)?;
    register_fonts()?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;

    let svg_path = dir.join(format!("{}.svg", fig.id));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        render(&root, fig, 1).with_context(|| format!("drawing figure {} (SVG)", fig.id))?;
        root.present().map_err(plot_err)?;
    }
    let svg = match_png_font_size(&svg);
    std::fs::write(&svg_path, svg).with_context(|| format!("writing {}", svg_path.display()))?;

    // The PNG is drawn at SUPERSAMPLE times the size and averaged down: plotters' bitmap
    // lines have no anti-aliasing of their own.
    let png_path = dir.join(format!("{}.png", fig.id));
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let k = SUPERSAMPLE as usize;
    let mut big = vec![0u8; w * k * h * k * 3];
    {
        let root =
            BitMapBackend::with_buffer(&mut big, (SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE))
                .into_drawing_area();
        render(&root, fig, SUPERSAMPLE as i32)
            .with_context(|| format!("drawing figure {} (PNG)", fig.id))?;
        root.present().map_err(plot_err)?;
    }
    let small = downsample(&big, w, h, k);
    let mut png = BitMapBackend::new(&png_path, SIZE);
    png.blit_bitmap((0, 0), SIZE, &small).map_err(plot_err)?;
    png.present()
        .map_err(plot_err)
        .with_context(|| format!("writing {}", png_path.display()))?;
    Ok(())
}

/// plotters' SVG backend writes `font-size` as the requested size / 1.24, while `ab_glyph`
/// (which laid the text out and draws the PNG) scales DejaVu Sans so that ascent − descent
/// (1901 + 483 of 2048 units per em) is the requested size. Rescale the SVG's sizes so its
/// text is as large as the PNG's and fits the space that was reserved for it.
fn match_png_font_size(svg: &str) -> String {
    const FACTOR: f64 = 1.24 * 2048.0 / (1901.0 + 483.0);
    let key = "font-size=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find(key) {
        let (head, tail) = rest.split_at(i + key.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        match tail[..end].parse::<f64>() {
            Ok(v) => out.push_str(&format!("{:.2}", v * FACTOR)),
            Err(_) => out.push_str(&tail[..end]),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Box-filters a `w*k` × `h*k` RGB image down to `w` × `h`.
fn downsample(big: &[u8], w: usize, h: usize, k: usize) -> Vec<u8> {
    let bw = w * k;
    let mut out = vec![0u8; w * h * 3];
    let n = (k * k) as u32;
    for y in 0..h {
        for x in 0..w {
            let mut acc = [0u32; 3];
            for dy in 0..k {
                let row = (y * k + dy) * bw;
                for dx in 0..k {
                    let i = (row + x * k + dx) * 3;
                    acc[0] += u32::from(big[i]);
                    acc[1] += u32::from(big[i + 1]);
                    acc[2] += u32::from(big[i + 2]);
                }
            }
            let o = (y * w + x) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + n / 2) / n) as u8;
            }
        }
    }
    out
}

fn plot_err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plotters: {e}")
}

fn register_fonts() -> Result<()> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        // Our family, and "sans-serif" for any plotters default that names it.
        register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
            && register_font("sans-serif", FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        bail!("the embedded DejaVu Sans font could not be parsed")
    }
}

fn font(px: f64) -> TextStyle<'static> {
    TextStyle::from((FONT_FAMILY, px).into_font()).color(&INK)
}

// ---------------------------------------------------------------------------------------
// Axes

/// A linear or log10 axis with precomputed ticks.
#[derive(Clone, Debug)]
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    major: Vec<f64>,
    minor: Vec<f64>,
    /// Linear: tick spacing. Log: decades between labelled ticks.
    step: f64,
    /// Linear: the common power of ten of the labels when they are in e-notation.
    exp: Option<i32>,
}

impl Axis {
    /// A linear axis over `lo..hi` (made non-degenerate) with about `target` labelled ticks.
    fn linear(lo: f64, hi: f64, target: usize) -> Axis {
        let (lo, hi) = widen(lo, hi);
        let step = nice_step((hi - lo) / target.max(2) as f64);
        let ticks = |step: f64| -> Vec<f64> {
            let k0 = (lo / step - 1e-9).ceil() as i64;
            let k1 = (hi / step + 1e-9).floor() as i64;
            (k0..=k1)
                .map(|k| {
                    let v = k as f64 * step;
                    if v.abs() < step * 1e-9 {
                        0.0
                    } else {
                        v
                    }
                })
                .collect()
        };
        let major = ticks(step);
        let mantissa = step / 10f64.powf(step.log10().floor());
        let sub = if (mantissa - 2.0).abs() < 1e-6 {
            4.0
        } else {
            5.0
        };
        let minor = ticks(step / sub);
        let mag = lo.abs().max(hi.abs());
        let exp = if !(1e-3..1e5).contains(&mag) {
            Some(mag.log10().floor() as i32)
        } else {
            None
        };
        Axis {
            lo,
            hi,
            log: false,
            major,
            minor,
            step,
            exp,
        }
    }

    /// A log10 axis covering `lo..hi` (both > 0) in whole decades, at most 12 of them below
    /// the top.
    fn log(lo: f64, hi: f64) -> Axis {
        let (lo, hi) = if lo > 0.0 && hi >= lo && hi.is_finite() {
            (lo, hi)
        } else {
            (1.0, 10.0)
        };
        let d1 = (hi.log10() - 1e-9).ceil() as i32;
        let mut d0 = (lo.log10() + 1e-9).floor() as i32;
        if d0 >= d1 {
            d0 = d1 - 1;
        }
        d0 = d0.max(d1 - 12);
        let every = ((d1 - d0) as f64 / 7.0).ceil().max(1.0) as i32;
        let major: Vec<f64> = (d0..=d1)
            .filter(|d| (d - d0) % every == 0)
            .map(|d| 10f64.powi(d))
            .collect();
        let minor: Vec<f64> = if every == 1 {
            (d0..d1)
                .flat_map(|d| (2..10).map(move |m| m as f64 * 10f64.powi(d)))
                .collect()
        } else {
            (d0..=d1).map(|d| 10f64.powi(d)).collect()
        };
        Axis {
            lo: 10f64.powi(d0),
            hi: 10f64.powi(d1),
            log: true,
            major,
            minor,
            step: every as f64,
            exp: None,
        }
    }

    /// Where `v` lies on the axis, 0 at `lo` and 1 at `hi`.
    fn frac(&self, v: f64) -> f64 {
        if self.log {
            if v <= 0.0 {
                return f64::NEG_INFINITY;
            }
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    fn label(&self, v: f64) -> String {
        let s = if self.log {
            let d = v.log10().round() as i32;
            if (-3..=4).contains(&d) {
                if d >= 0 {
                    format!("{}", 10i64.pow(d as u32))
                } else {
                    format!("{:.*}", (-d) as usize, 10f64.powi(d))
                }
            } else {
                format!("10{}", superscript(d))
            }
        } else if v == 0.0 {
            "0".to_string()
        } else if let Some(e) = self.exp {
            let digits = (e as f64 - self.step.log10().floor()).max(0.0) as usize;
            format!("{:.*}e{}", digits, v / 10f64.powi(e), e)
        } else {
            let digits = (-self.step.log10().floor()).max(0.0) as usize;
            format!("{:.*}", digits, v)
        };
        s.replace('-', "\u{2212}")
    }

    fn labels(&self) -> Vec<String> {
        self.major.iter().map(|&v| self.label(v)).collect()
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = self.frac(*v);
        // Everything is clamped into the plot; values out of range only occur for a log axis
        // (below its last decade), which pins them to the bottom.
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        limit.0 + ((limit.1 - limit.0) as f64 * t).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let pts = if hint.weight().allow_light_points() {
            &self.minor
        } else {
            &self.major
        };
        let n = hint.max_num_points();
        if pts.len() <= n {
            pts.clone()
        } else if n == 0 {
            Vec::new()
        } else {
            let every = pts.len().div_ceil(n);
            pts.iter().step_by(every).copied().collect()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format_ext(&self, v: &f64) -> String {
        self.label(*v)
    }
}

/// 1, 2 or 5 times a power of ten, not below `raw`.
fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let m = raw / mag;
    let nice = if m <= 1.0 + 1e-9 {
        1.0
    } else if m <= 2.0 + 1e-9 {
        2.0
    } else if m <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// A finite, non-empty interval containing `lo..hi`.
fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return (0.0, 1.0);
    }
    let scale = lo.abs().max(hi.abs());
    if hi - lo <= scale * 1e-12 || hi - lo < f64::MIN_POSITIVE * 1e6 {
        let d = if scale > 0.0 { scale * 0.1 } else { 1.0 };
        (lo - d, hi + d)
    } else {
        (lo, hi)
    }
}

fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '\u{207b}',
            '0' => '\u{2070}',
            '1' => '\u{00b9}',
            '2' => '\u{00b2}',
            '3' => '\u{00b3}',
            d => char::from_u32(0x2070 + d.to_digit(10).unwrap_or(0)).unwrap_or(d),
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Data

/// The finite (and, for a log y axis, positive-y) points of a series, split into runs at the
/// points left out, so that a line breaks there instead of bridging the gap.
fn runs(s: &Series, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (&x, &y) in s.x.iter().zip(&s.y) {
        if x.is_finite() && y.is_finite() && (!log_y || y > 0.0) {
            cur.push((x, y));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

#[derive(Clone, Copy)]
struct Bounds {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

fn bounds(data: &[Vec<Vec<(f64, f64)>>]) -> Option<Bounds> {
    let mut b: Option<Bounds> = None;
    for &(x, y) in data.iter().flatten().flatten() {
        let nb = match b {
            None => Bounds {
                x0: x,
                x1: x,
                y0: y,
                y1: y,
            },
            Some(b) => Bounds {
                x0: b.x0.min(x),
                x1: b.x1.max(x),
                y0: b.y0.min(y),
                y1: b.y1.max(y),
            },
        };
        b = Some(nb);
    }
    b
}

// ---------------------------------------------------------------------------------------
// Drawing

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

fn text_w<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, st: &TextStyle) -> i32 {
    area.estimate_text_size(text, st)
        .map(|(w, _)| w as i32)
        .unwrap_or(text.chars().count() as i32 * st.font.get_size() as i32 * 6 / 10)
}

/// The largest font size from `px` down to 60 % of it at which `text` fits in `max_w`
/// pixels; at the smallest size the text is cut with an ellipsis.
fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    px: f64,
    max_w: i32,
) -> (String, TextStyle<'static>) {
    let mut size = px;
    while size >= px * 0.6 {
        let st = font(size);
        if text_w(area, text, &st) <= max_w {
            return (text.to_string(), st);
        }
        size -= 1.0;
    }
    let st = font(px * 0.6);
    let mut chars: Vec<char> = text.chars().collect();
    while !chars.is_empty() {
        chars.pop();
        let t: String = chars.iter().collect::<String>() + "\u{2026}";
        if text_w(area, &t, &st) <= max_w {
            return (t, st);
        }
    }
    (String::new(), st)
}

/// Draws `fig` on `root`, which is `k` times [`SIZE`]: every length is scaled by `k`.
fn render<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure, k: i32) -> Result<()> {
    let kf = f64::from(k);
    let margin = MARGIN * k;
    let margin_right = MARGIN_RIGHT * k;
    let tick_mark = TICK_MARK * k;
    root.fill(&WHITE).map_err(plot_err)?;
    let (w, _) = root.dim_in_pixel();
    let w = w as i32;

    let body = if fig.title.trim().is_empty() {
        root.margin(margin, 0, 0, 0)
    } else {
        let (title, st) = fit_text(root, fig.title.trim(), TITLE_PX * kf, w - 2 * margin);
        root.margin(9 * k, 0, 0, 0)
            .titled(&title, st)
            .map_err(plot_err)?
    };
    let (bw, bh) = body.dim_in_pixel();
    let (bw, bh) = (bw as i32, bh as i32);

    let orbit = matches!(fig.kind, FigureKind::Orbit { .. });
    let log_y = fig.log_y && !orbit;
    let data: Vec<_> = fig.series.iter().map(|s| runs(s, log_y)).collect();
    let b = bounds(&data);

    let tick_st = font(TICK_PX * kf);
    let tick_h = body
        .estimate_text_size("0123456789", &tick_st)
        .map(|(_, h)| h as i32)
        .unwrap_or((TICK_PX * kf) as i32);
    let desc_h = if fig.y_label.trim().is_empty() {
        0
    } else {
        (DESC_PX * kf * 1.15) as i32
    };
    let x_area = 2 * tick_mark + tick_h + 10 * k + (DESC_PX * kf * 1.15) as i32;
    let y_area_for = |ax: &Axis| -> i32 {
        let widest = ax
            .labels()
            .iter()
            .map(|l| text_w(&body, l, &tick_st))
            .max()
            .unwrap_or(0);
        2 * tick_mark + widest + 12 * k + desc_h
    };
    let plot_h = bh - 2 * margin - x_area;
    let plot_w_for = |y_area: i32| bw - margin - margin_right - y_area;

    // The y axis, then the x axis: its tick count follows the width its labels need.
    let (y_axis, y_area, x_axis) = match fig.kind {
        FigureKind::Orbit { clearance } => {
            let mut r = if clearance.is_finite() && clearance > 0.0 {
                clearance
            } else {
                0.0
            };
            if let Some(b) = b {
                r = r
                    .max(b.x0.abs())
                    .max(b.x1.abs())
                    .max(b.y0.abs())
                    .max(b.y1.abs());
            }
            if !(r.is_finite() && r > 0.0) {
                r = 1.0;
            }
            let r = r * 1.08;
            // Equal aspect: the same data length per pixel on both axes.
            let mut half_y = r;
            let mut y_axis = Axis::linear(-half_y, half_y, 8);
            let mut y_area = y_area_for(&y_axis);
            for _ in 0..2 {
                let pw = plot_w_for(y_area).max(10 * k) as f64;
                half_y = r * (plot_h.max(10 * k) as f64 / pw).max(1.0);
                y_axis = Axis::linear(-half_y, half_y, 8);
                y_area = y_area_for(&y_axis);
            }
            let pw = plot_w_for(y_area).max(10 * k) as f64;
            let half_x = half_y * pw / plot_h.max(10 * k) as f64;
            let x_axis = fit_x_axis(&body, &tick_st, -half_x, half_x, pw as i32, k);
            (y_axis, y_area, x_axis)
        }
        FigureKind::Lines | FigureKind::Spectrum => {
            let spectrum = fig.kind == FigureKind::Spectrum;
            let y_axis = match (b, log_y) {
                (Some(b), true) => Axis::log(b.y0, b.y1),
                (None, true) => Axis::log(1.0, 10.0),
                (Some(b), false) => {
                    let (mut y0, mut y1) = (b.y0, b.y1);
                    if spectrum {
                        y0 = y0.min(0.0);
                        y1 = y1.max(0.0);
                    }
                    let (y0, y1) = widen(y0, y1);
                    let pad = 0.06 * (y1 - y0);
                    let y0 = if spectrum && y0 >= 0.0 { y0 } else { y0 - pad };
                    Axis::linear(y0, y1 + pad, 7)
                }
                (None, false) => Axis::linear(0.0, 1.0, 7),
            };
            let y_area = y_area_for(&y_axis);
            let (x0, x1) = match b {
                Some(b) if spectrum => {
                    let (x0, x1) = widen(b.x0.min(0.0), b.x1);
                    let pad = 0.04 * (x1 - x0);
                    (if b.x0 >= 0.0 { x0 } else { x0 - pad }, x1 + pad)
                }
                Some(b) => {
                    // Room for markers at the ends.
                    let (x0, x1) = widen(b.x0, b.x1);
                    let any_points = fig.series.iter().any(|s| s.style == Style::Points);
                    let pad = if any_points { 0.02 * (x1 - x0) } else { 0.0 };
                    (x0 - pad, x1 + pad)
                }
                None => (0.0, 1.0),
            };
            let x_axis = fit_x_axis(&body, &tick_st, x0, x1, plot_w_for(y_area), k);
            (y_axis, y_area, x_axis)
        }
    };

    let mut chart = ChartBuilder::on(&body)
        .margin_top(margin)
        .margin_bottom(margin)
        .margin_left(margin)
        .margin_right(margin_right)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_axis.clone(), y_axis.clone())
        .map_err(plot_err)?;

    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let (x_desc, x_desc_st) = fit_text(&body, fig.x_label.trim(), DESC_PX * kf, pw as i32);
    let (y_desc, y_desc_st) = fit_text(&body, fig.y_label.trim(), DESC_PX * kf, ph as i32);
    // plotters draws both axis descriptions in one style; use the smaller of the two fits.
    let desc_st = if x_desc_st.font.get_size() <= y_desc_st.font.get_size() {
        x_desc_st
    } else {
        y_desc_st
    };

    {
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(64)
            .y_labels(64)
            .max_light_lines(64)
            .set_all_tick_mark_size(tick_mark)
            .label_style(tick_st.clone())
            .axis_desc_style(desc_st)
            .bold_line_style(BLACK.mix(0.14).stroke_width(k as u32))
            .light_line_style(BLACK.mix(0.05).stroke_width(k as u32))
            .axis_style(INK.mix(0.9).stroke_width(k as u32));
        if !x_desc.is_empty() {
            mesh.x_desc(x_desc);
        }
        if !y_desc.is_empty() {
            mesh.y_desc(y_desc);
        }
        mesh.draw().map_err(plot_err)?;
    }
    // Close the frame on the top and right.
    chart
        .plotting_area()
        .draw(&PathElement::new(
            vec![
                (x_axis.lo, y_axis.hi),
                (x_axis.hi, y_axis.hi),
                (x_axis.hi, y_axis.lo),
            ],
            INK.mix(0.9).stroke_width(k as u32),
        ))
        .map_err(plot_err)?;

    if let FigureKind::Orbit { clearance } = fig.kind {
        draw_orbit_frame(&mut chart, clearance, &x_axis, &y_axis, k)?;
    }
    for (i, (s, runs)) in fig.series.iter().zip(&data).enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        if fig.kind == FigureKind::Spectrum {
            draw_stems(&mut chart, s, runs, color, &y_axis, k)?;
        } else {
            draw_series(&mut chart, s, runs, color, k)?;
        }
    }

    let has_circle = match fig.kind {
        FigureKind::Orbit { clearance } => clearance.is_finite() && clearance > 0.0,
        _ => false,
    };
    let entries =
        fig.series.iter().filter(|s| !s.label.is_empty()).count() + usize::from(has_circle);
    if entries > 1 {
        // The legend's size as plotters will lay it out, to inset it from the frame by a
        // scaled gap (plotters' own corner positions use a fixed 5 px).
        let legend_font = font(LEGEND_PX * kf);
        let (lmargin, larea) = (10 * k, 34 * k);
        let mut text = MultiLineText::<(i32, i32), &str>::new((0, 0), &legend_font);
        if has_circle {
            text.push_line(CLEARANCE_LABEL);
        }
        for s in fig.series.iter().filter(|s| !s.label.is_empty()) {
            text.push_line(s.label.as_str());
        }
        let (tw, th) = text.estimate_dimension().map_err(plot_err)?;
        let (lw, lh) = (tw + larea + 2 * lmargin, th + 2 * lmargin);
        let inset = 8 * k;
        let corner = legend_corner(&data, &x_axis, &y_axis, orbit);
        let lx = if corner % 2 == 0 {
            inset
        } else {
            pw as i32 - lw - inset
        };
        let ly = if corner < 2 {
            inset
        } else {
            ph as i32 - lh - inset
        };
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(lx.max(0), ly.max(0)))
            .margin(lmargin as u32)
            .legend_area_size(larea as u32)
            .label_font(legend_font.clone())
            .background_style(WHITE.mix(0.92))
            .border_style(BLACK.mix(0.35).stroke_width(k as u32))
            .draw()
            .map_err(plot_err)?;
    }
    Ok(())
}

/// A linear x axis whose tick labels, at their widest, keep clear of each other.
fn fit_x_axis<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    st: &TextStyle,
    lo: f64,
    hi: f64,
    plot_w: i32,
    k: i32,
) -> Axis {
    let mut target = 10;
    loop {
        let ax = Axis::linear(lo, hi, target);
        let widest = ax
            .labels()
            .iter()
            .map(|l| text_w(area, l, st))
            .max()
            .unwrap_or(0);
        let n = ax.major.len().max(1) as f64;
        let spacing = plot_w as f64 * (ax.step / (ax.hi - ax.lo)).min(1.0);
        if target <= 3 || spacing >= widest as f64 * 1.5 + 12.0 * f64::from(k) || n <= 2.0 {
            return ax;
        }
        target -= 1;
    }
}

fn draw_orbit_frame<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    clearance: f64,
    x: &Axis,
    y: &Axis,
    k: i32,
) -> Result<()> {
    // Centre lines through the bearing centre.
    let centre = BLACK.mix(0.3).stroke_width(k as u32);
    chart
        .plotting_area()
        .draw(&PathElement::new(vec![(x.lo, 0.0), (x.hi, 0.0)], centre))
        .map_err(plot_err)?;
    chart
        .plotting_area()
        .draw(&PathElement::new(vec![(0.0, y.lo), (0.0, y.hi)], centre))
        .map_err(plot_err)?;
    if clearance.is_finite() && clearance > 0.0 {
        let circle: Vec<(f64, f64)> = (0..=360)
            .map(|k| {
                let a = (k as f64).to_radians();
                (clearance * a.cos(), clearance * a.sin())
            })
            .collect();
        let st = CLEARANCE.stroke_width(2 * k as u32);
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                circle,
                9 * k,
                6 * k,
                st,
            )))
            .map_err(plot_err)?
            .label(CLEARANCE_LABEL)
            .legend(move |(px, py)| {
                DashedPathElement::new(vec![(px, py), (px + 24 * k, py)], 7 * k, 4 * k, st)
            });
    }
    Ok(())
}

fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    s: &Series,
    runs: &[Vec<(f64, f64)>],
    color: RGBColor,
    k: i32,
) -> Result<()> {
    let line = color.stroke_width(2 * k as u32);
    let fill = color.filled();
    let labelled = !s.label.is_empty();
    match s.style {
        Style::Line => {
            let anno = chart
                .draw_series(runs.iter().map(|r| PathElement::new(r.clone(), line)))
                .map_err(plot_err)?;
            if labelled {
                anno.label(s.label.as_str()).legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 24 * k, py)], line)
                });
            }
        }
        Style::Dashed => {
            let anno = chart
                .draw_series(
                    runs.iter()
                        .map(|r| DashedPathElement::new(r.clone(), 8 * k, 5 * k, line)),
                )
                .map_err(plot_err)?;
            if labelled {
                anno.label(s.label.as_str()).legend(move |(px, py)| {
                    DashedPathElement::new(vec![(px, py), (px + 24 * k, py)], 7 * k, 4 * k, line)
                });
            }
        }
        Style::Points => {
            let anno = chart
                .draw_series(runs.iter().flatten().map(|&p| Circle::new(p, 3 * k, fill)))
                .map_err(plot_err)?;
            if labelled {
                anno.label(s.label.as_str())
                    .legend(move |(px, py)| Circle::new((px + 12 * k, py), 4 * k, fill));
            }
        }
    }
    Ok(())
}

/// One vertical stem per point, from the axis floor (0, or the lowest decade) up to it.
fn draw_stems<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    s: &Series,
    runs: &[Vec<(f64, f64)>],
    color: RGBColor,
    y: &Axis,
    k: i32,
) -> Result<()> {
    let base = if y.log { y.lo } else { 0.0 };
    let line = color.stroke_width(2 * k as u32);
    let fill = color.filled();
    let labelled = !s.label.is_empty();
    let pts = || runs.iter().flatten().copied();
    match s.style {
        Style::Line => {
            let anno = chart
                .draw_series(
                    pts().map(|(px, py)| PathElement::new(vec![(px, base), (px, py)], line)),
                )
                .map_err(plot_err)?;
            if labelled {
                anno.label(s.label.as_str()).legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 24 * k, py)], line)
                });
            }
        }
        Style::Points => {
            let thin = color.stroke_width(k as u32);
            chart
                .draw_series(
                    pts().map(|(px, py)| PathElement::new(vec![(px, base), (px, py)], thin)),
                )
                .map_err(plot_err)?;
            let anno = chart
                .draw_series(pts().map(|p| Circle::new(p, 4 * k, fill)))
                .map_err(plot_err)?;
            if labelled {
                anno.label(s.label.as_str())
                    .legend(move |(px, py)| Circle::new((px + 12 * k, py), 4 * k, fill));
            }
        }
        Style::Dashed => {
            let anno = chart
                .draw_series(pts().map(|(px, py)| {
                    DashedPathElement::new(vec![(px, base), (px, py)], 6 * k, 4 * k, line)
                }))
                .map_err(plot_err)?;
            if labelled {
                anno.label(s.label.as_str()).legend(move |(px, py)| {
                    DashedPathElement::new(vec![(px, py), (px + 24 * k, py)], 7 * k, 4 * k, line)
                });
            }
        }
    }
    Ok(())
}

/// The corner of the plot with the fewest data points, for the legend: 0 upper left,
/// 1 upper right, 2 lower left, 3 lower right.
fn legend_corner(data: &[Vec<Vec<(f64, f64)>>], x: &Axis, y: &Axis, orbit: bool) -> usize {
    let mut count = [0usize; 4]; // UL, UR, LL, LR
    for &(px, py) in data.iter().flatten().flatten() {
        let (tx, ty) = (x.frac(px), y.frac(py));
        let left = tx < 0.35;
        let right = tx > 0.65;
        let top = ty > 0.7;
        let bottom = ty < 0.3;
        if top && left {
            count[0] += 1;
        }
        if top && right {
            count[1] += 1;
        }
        if bottom && left {
            count[2] += 1;
        }
        if bottom && right {
            count[3] += 1;
        }
    }
    // Prefer upper right, then upper left, lower right, lower left on ties; an orbit's
    // circle leaves the right-hand corners free.
    let order: [usize; 4] = if orbit { [1, 3, 0, 2] } else { [1, 0, 3, 2] };
    let best = order.iter().copied().min_by_key(|&i| count[i]).unwrap_or(1);
    best
}
