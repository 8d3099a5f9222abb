//! Comparison of error distributions per method (the paper's Table 6 as a picture).
//!
//! Three styles:
//! * [`BoxStyle::Box`]: box from the lower to the upper quartile, a line at the median,
//!   whiskers from the 5th to the 95th percentile, a diamond at the mean and open
//!   circles at the minimum and maximum;
//! * [`BoxStyle::MeanMax`]: a bar up to the mean and a whisker up to the maximum (all a
//!   table of mean and max errors allows);
//! * [`BoxStyle::Bar`]: a bar up to one value per cell (a bar chart; the value is the
//!   summary's `mean`, e.g. [`Summary::mean_max`] with a NaN maximum).
//!
//! Percentiles interpolate linearly between order statistics (Hyndman & Fan type 7,
//! the default of R and NumPy): for sorted `x₀ ≤ … ≤ x_{n−1}` and `p ∈ [0, 1]`,
//! `h = (n − 1)p` and `Q(p) = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋₊₁ − x_⌊h⌋)`.
//!
//! Each box sits in a category slot (a method); several groups per category (e.g.
//! identification / validation poses) stand side by side and take their colours from
//! the palette; with one group the categories take the colours.

use super::frame::{clamp_size, outside_legend_width, Frame, FrameSpec, XSpec};
use super::line::{DEFAULT_HEIGHT, DEFAULT_WIDTH};
use super::marks::{palette, Glyph, LegendEntry, Marker};
use super::svg::{document, Stroke, Svg};
use super::ticks::{extent, AxisRange, AxisSpec};

/// Linear-interpolation quantile of sorted values (NaN when empty); `p` is clamped to `[0, 1]`.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let p = if p.is_nan() { 0.5 } else { p.clamp(0.0, 1.0) };
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Summary of one sample of errors. Unknown statistics are NaN and not drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Number of finite samples (0 for a summary built from statistics).
    pub n: usize,
    /// Smallest value.
    pub min: f64,
    /// 5 % quantile (lower whisker of [`BoxStyle::Box`]).
    pub p5: f64,
    /// First quartile (bottom of the box).
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile (top of the box).
    pub q3: f64,
    /// 95 % quantile (upper whisker of [`BoxStyle::Box`]).
    pub p95: f64,
    /// Largest value.
    pub max: f64,
    /// Arithmetic mean.
    pub mean: f64,
}

impl Summary {
    /// Statistics of the finite samples; `None` if there are none.
    pub fn of(samples: &[f64]) -> Option<Summary> {
        let mut s: Vec<f64> = samples.iter().copied().filter(|v| v.is_finite()).collect();
        if s.is_empty() {
            return None;
        }
        s.sort_by(f64::total_cmp);
        Some(Summary {
            n: s.len(),
            min: s[0],
            p5: quantile(&s, 0.05),
            q1: quantile(&s, 0.25),
            median: quantile(&s, 0.5),
            q3: quantile(&s, 0.75),
            p95: quantile(&s, 0.95),
            max: s[s.len() - 1],
            mean: s.iter().sum::<f64>() / s.len() as f64,
        })
    }

    /// Only a mean and a maximum (a published table); the rest is unknown.
    pub fn mean_max(mean: f64, max: f64) -> Summary {
        Summary {
            n: 0,
            min: f64::NAN,
            p5: f64::NAN,
            q1: f64::NAN,
            median: f64::NAN,
            q3: f64::NAN,
            p95: f64::NAN,
            max,
            mean,
        }
    }

    fn values(&self) -> [f64; 8] {
        [
            self.min,
            self.p5,
            self.q1,
            self.median,
            self.q3,
            self.p95,
            self.max,
            self.mean,
        ]
    }
}

/// How each distribution is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum BoxStyle {
    /// Quartile box, median, 5–95 % whiskers, mean, min and max.
    #[default]
    Box,
    /// Bar to the mean, whisker to the maximum.
    MeanMax,
    /// A plain bar to the mean (a single value per cell, e.g. a fit's RMS per joint);
    /// the legend names the groups only.
    Bar,
}

/// Distributions per category (method) and group.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxChart {
    title: String,
    x_label: String,
    y_label: String,
    width: f64,
    height: f64,
    style: BoxStyle,
    categories: Vec<String>,
    groups: Vec<String>,
    cells: Vec<(usize, usize, Summary)>,
    y_range: AxisRange,
    legend: bool,
}

impl BoxChart {
    /// An empty 800×450 chart in [`BoxStyle::Box`], y axis from 0, with a legend.
    pub fn new(title: impl Into<String>) -> Self {
        BoxChart {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            style: BoxStyle::Box,
            categories: Vec::new(),
            groups: Vec::new(),
            cells: Vec::new(),
            y_range: AxisRange::Auto,
            legend: true,
        }
    }

    /// How the distributions are drawn (default [`BoxStyle::Box`]).
    pub fn style(mut self, style: BoxStyle) -> Self {
        self.style = style;
        self
    }

    /// Size in pixels.
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// X axis title (`"method"`).
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    /// Y axis title with unit (`"position error [mm]"`).
    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.y_label = label.into();
        self
    }

    /// Y axis range (default [`AxisRange::Auto`], from 0).
    pub fn y_range(mut self, range: AxisRange) -> Self {
        self.y_range = range;
        self
    }

    /// Draws the legend to the right of the plot (default on).
    pub fn legend(mut self, on: bool) -> Self {
        self.legend = on;
        self
    }

    /// Adds the samples of `category` × `group` (categories and groups keep their order
    /// of first appearance; an empty or all-NaN sample keeps its slot but draws nothing).
    pub fn add(mut self, category: &str, group: &str, samples: &[f64]) -> Self {
        self.push(category, group, samples);
        self
    }

    /// Adds precomputed statistics (e.g. [`Summary::mean_max`] from a published table).
    pub fn add_summary(mut self, category: &str, group: &str, summary: Summary) -> Self {
        self.push_summary(category, group, summary);
        self
    }

    /// In-place [`BoxChart::add`].
    pub fn push(&mut self, category: &str, group: &str, samples: &[f64]) {
        let (c, g) = self.slot(category, group);
        if let Some(s) = Summary::of(samples) {
            self.cells.push((c, g, s));
        }
    }

    /// In-place [`BoxChart::add_summary`].
    pub fn push_summary(&mut self, category: &str, group: &str, summary: Summary) {
        let (c, g) = self.slot(category, group);
        self.cells.push((c, g, summary));
    }

    fn slot(&mut self, category: &str, group: &str) -> (usize, usize) {
        fn index(v: &mut Vec<String>, s: &str) -> usize {
            v.iter().position(|x| x == s).unwrap_or_else(|| {
                v.push(s.to_owned());
                v.len() - 1
            })
        }
        (
            index(&mut self.categories, category),
            index(&mut self.groups, group),
        )
    }

    fn color(&self, category: usize, group: usize) -> &'static str {
        if self.groups.len() > 1 {
            palette(group)
        } else {
            palette(category)
        }
    }

    fn legend_entries(&self) -> Vec<LegendEntry> {
        let grey = "#666666".to_owned();
        let mut out = Vec::new();
        if self.groups.len() > 1 {
            for (g, name) in self.groups.iter().enumerate() {
                out.push(LegendEntry {
                    label: name.clone(),
                    glyph: Glyph::Box {
                        color: palette(g).to_owned(),
                        opacity: 0.35,
                    },
                });
            }
        }
        let key: Vec<(&str, Glyph)> = match self.style {
            BoxStyle::Box => vec![
                (
                    "median",
                    Glyph::Line {
                        color: grey.clone(),
                        width: 2.5,
                        dash: None,
                        marker: None,
                    },
                ),
                (
                    "25–75 %",
                    Glyph::Box {
                        color: grey.clone(),
                        opacity: 0.3,
                    },
                ),
                (
                    "5–95 %",
                    Glyph::Whisker {
                        color: grey.clone(),
                    },
                ),
                (
                    "mean",
                    Glyph::Point {
                        marker: Marker::Diamond,
                        color: grey.clone(),
                        filled: true,
                    },
                ),
                (
                    "min, max",
                    Glyph::Point {
                        marker: Marker::Circle,
                        color: grey.clone(),
                        filled: false,
                    },
                ),
            ],
            BoxStyle::Bar => Vec::new(),
            BoxStyle::MeanMax => vec![
                (
                    "mean",
                    Glyph::Box {
                        color: grey.clone(),
                        opacity: 0.35,
                    },
                ),
                (
                    "max",
                    Glyph::Whisker {
                        color: grey.clone(),
                    },
                ),
            ],
        };
        out.extend(key.into_iter().map(|(l, glyph)| LegendEntry {
            label: l.to_owned(),
            glyph,
        }));
        out
    }

    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (width, height) = clamp_size(self.width, self.height);
        let entries = if self.legend {
            self.legend_entries()
        } else {
            Vec::new()
        };
        let y_extent = match self.style {
            BoxStyle::Box => extent(self.cells.iter().flat_map(|c| c.2.values())),
            BoxStyle::MeanMax => extent(self.cells.iter().flat_map(|c| [c.2.mean, c.2.max])),
            BoxStyle::Bar => extent(self.cells.iter().map(|c| c.2.mean)),
        };
        let frame = Frame::new(&FrameSpec {
            width,
            height,
            title: &self.title,
            x_title: &self.x_label,
            y_title: &self.y_label,
            x: XSpec::Categories(self.categories.clone()),
            y: AxisSpec {
                range: self.y_range,
                include_zero: true,
                integer: false,
            },
            y_extent,
            right_reserve: outside_legend_width(&entries, width, height),
            top_legend: Vec::new(),
        });
        let mut svg = Svg::new();
        frame.draw(&mut svg);
        if y_extent.is_none() {
            frame.no_data(&mut svg);
        }
        let id = format!(
            "box-clip-{:016x}",
            super::svg::fnv1a(&format!(
                "{}|{:?}|{}",
                self.title,
                self.categories,
                self.cells.len()
            ))
        );
        let clip = frame.clip(&mut svg, &id);
        svg.open_group(&format!(r#"class="boxes" clip-path="{clip}""#));
        let n_groups = self.groups.len().max(1) as f64;
        for &(c, g, s) in &self.cells {
            let (cx, slot_w) = frame.slot(c);
            let group_w = 0.8 * slot_w / n_groups;
            let x = cx + (g as f64 - 0.5 * (n_groups - 1.0)) * group_w;
            let bw = (0.72 * group_w).min(70.0);
            let color = self.color(c, g);
            self.draw_cell(&mut svg, &frame, x, bw, color, &s);
        }
        svg.close_group();
        if self.legend {
            frame.legend_outside(&mut svg, &entries);
        }
        document(width, height, svg.as_str())
    }

    fn draw_cell(&self, svg: &mut Svg, f: &Frame, x: f64, bw: f64, color: &str, s: &Summary) {
        let ok = |v: f64| v.is_finite();
        let stroke = Stroke::new(color, 1.4);
        let cap = 0.45 * bw;
        let whisker = |svg: &mut Svg, from: f64, to: f64, class: &str| {
            if ok(from) && ok(to) {
                svg.line(x, f.py(from), x, f.py(to), stroke, class);
                svg.line(
                    x - 0.5 * cap,
                    f.py(to),
                    x + 0.5 * cap,
                    f.py(to),
                    stroke,
                    class,
                );
            }
        };
        match self.style {
            BoxStyle::Box => {
                whisker(svg, s.q1, s.p5, "whisker");
                whisker(svg, s.q3, s.p95, "whisker");
                if ok(s.q1) && ok(s.q3) {
                    let (top, bot) = (f.py(s.q3), f.py(s.q1));
                    svg.rect(
                        x - 0.5 * bw,
                        top,
                        bw,
                        bot - top,
                        color,
                        Some(0.25),
                        Some(stroke),
                        "box",
                    );
                }
                if ok(s.median) {
                    let y = f.py(s.median);
                    svg.line(
                        x - 0.5 * bw,
                        y,
                        x + 0.5 * bw,
                        y,
                        Stroke::new(color, 2.5),
                        "median",
                    );
                }
                if ok(s.mean) {
                    let mut d = String::new();
                    Marker::Diamond.push_path(&mut d, x, f.py(s.mean), 3.2);
                    svg.path(&d, color, Some(Stroke::new("white", 0.8)), "mean");
                }
                let mut d = String::new();
                for v in [s.min, s.max] {
                    if ok(v) {
                        Marker::Circle.push_path(&mut d, x, f.py(v), 2.8);
                    }
                }
                if !d.is_empty() {
                    svg.path(&d, "white", Some(Stroke::new(color, 1.3)), "extreme");
                }
            }
            BoxStyle::MeanMax | BoxStyle::Bar => {
                if ok(s.mean) {
                    let base = f.py(f.y.lo.max(0.0).min(f.y.hi));
                    let top = f.py(s.mean);
                    let (y0, h) = if top <= base {
                        (top, base - top)
                    } else {
                        (base, top - base)
                    };
                    svg.rect(
                        x - 0.5 * bw,
                        y0,
                        bw,
                        h,
                        color,
                        Some(0.35),
                        Some(stroke),
                        "bar",
                    );
                    if self.style == BoxStyle::MeanMax {
                        whisker(svg, s.mean, s.max, "whisker");
                    }
                }
            }
        }
    }
}
