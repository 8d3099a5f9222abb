//! Chart frame: margins, axes, grid, ticks, titles, the "no data" notice, clipping and
//! legend placement.
//!
//! Layout order matters because the margins depend on the labels: the vertical
//! margins come from font sizes only, which fixes the plot height and so the y ticks;
//! the widest y tick label then fixes the left margin, which fixes the plot width and
//! so the x ticks (fewer when their labels would collide).

use super::marks::{draw_legend, draw_legend_row, legend_rows, LegendEntry, LegendLayout};
use super::svg::{fmt_num, text_width, Anchor, Stroke, Svg, TextStyle};
use super::ticks::{AxisSpec, Scale};

/// Minimum chart size; smaller requests are raised to it.
pub(crate) const MIN_W: f64 = 160.0;
pub(crate) const MIN_H: f64 = 120.0;

/// A chart size with non-finite or too small values raised to the minimum.
pub(crate) fn clamp_size(width: f64, height: f64) -> (f64, f64) {
    let w = if width.is_finite() {
        width.max(MIN_W)
    } else {
        MIN_W
    };
    let h = if height.is_finite() {
        height.max(MIN_H)
    } else {
        MIN_H
    };
    (w, h)
}

/// Font sizes, chosen from the chart size (small panels get smaller text).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Theme {
    pub title: f64,
    pub label: f64,
    pub tick: f64,
    pub legend: f64,
}

impl Theme {
    pub fn for_size(width: f64, height: f64) -> Theme {
        if width < 520.0 || height < 300.0 {
            Theme {
                title: 13.0,
                label: 11.0,
                tick: 10.0,
                legend: 10.0,
            }
        } else {
            Theme {
                title: 16.0,
                label: 13.0,
                tick: 11.5,
                legend: 12.0,
            }
        }
    }
}

/// The x axis a chart asks for.
#[derive(Clone, Debug)]
pub(crate) enum XSpec {
    Numeric {
        spec: AxisSpec,
        extent: Option<(f64, f64)>,
    },
    Categories(Vec<String>),
}

/// Everything a frame needs to lay itself out.
#[derive(Clone, Debug)]
pub(crate) struct FrameSpec<'a> {
    pub width: f64,
    pub height: f64,
    pub title: &'a str,
    pub x_title: &'a str,
    pub y_title: &'a str,
    pub x: XSpec,
    pub y: AxisSpec,
    pub y_extent: Option<(f64, f64)>,
    /// Extra right margin (for a legend outside the plot area).
    pub right_reserve: f64,
    /// Legend entries to draw as rows between the title and the plot (room is made).
    pub top_legend: Vec<LegendEntry>,
}

/// A resolved x axis.
#[derive(Clone, Debug)]
pub(crate) enum XScale {
    Numeric(Scale),
    Categories { labels: Vec<String>, rotate: bool },
}

/// A laid-out chart frame: the plot area is `[left, right] × [top, bottom]` in pixels.
#[derive(Clone, Debug)]
pub(crate) struct Frame {
    pub theme: Theme,
    pub width: f64,
    pub height: f64,
    pub left: f64,
    pub top: f64,
    pub right: f64,
    pub bottom: f64,
    pub x: XScale,
    pub y: Scale,
    /// Bottom of the title block (where a top legend starts).
    header: f64,
    top_legend: Vec<LegendEntry>,
    title: String,
    x_title: String,
    y_title: String,
}

const TICK_LEN: f64 = 5.0;
const ROT_DEG: f64 = 35.0;

fn widest(labels: &[String], font: f64) -> f64 {
    labels
        .iter()
        .map(|l| text_width(l, font))
        .fold(0.0, f64::max)
}

impl Frame {
    pub fn new(spec: &FrameSpec) -> Frame {
        let (width, height) = clamp_size(spec.width, spec.height);
        let th = Theme::for_size(width, height);
        let header = if spec.title.is_empty() {
            0.9 * th.tick + 6.0
        } else {
            10.0 + th.title + 0.8 * th.title
        };
        let top = if spec.top_legend.is_empty() {
            header
        } else {
            let l = LegendLayout::new(th.legend);
            let rows = legend_rows(&spec.top_legend, width - 40.0, &l).len() as f64;
            header + rows * l.row + 0.4 * th.tick
        };

        // Bottom margin: tick labels (possibly rotated category labels) and x title.
        let mut rotate = false;
        let tick_block = match &spec.x {
            XSpec::Categories(labels) if !labels.is_empty() => {
                let slot = (width - 100.0 - spec.right_reserve).max(20.0) / labels.len() as f64;
                let w = widest(labels, th.tick);
                if w > 0.92 * slot {
                    rotate = true;
                    let r = ROT_DEG.to_radians();
                    (w * r.sin() + th.tick * r.cos()).min(0.4 * height)
                } else {
                    th.tick
                }
            }
            _ => th.tick,
        };
        let x_title_h = if spec.x_title.is_empty() {
            0.0
        } else {
            th.label + 6.0
        };
        let bottom_margin = TICK_LEN + 4.0 + tick_block + x_title_h + 10.0;
        let bottom = (height - bottom_margin).max(top + 20.0);
        let plot_h = bottom - top;

        let y_intervals = ((plot_h / 48.0).round() as usize).clamp(2, 8);
        let y = Scale::resolve(spec.y, spec.y_extent, y_intervals);

        let y_title_w = if spec.y_title.is_empty() {
            0.0
        } else {
            th.label + 8.0
        };
        let mut left = 8.0 + y_title_w + widest(&y.labels, th.tick) + 6.0 + TICK_LEN;
        if let (true, XSpec::Categories(labels)) = (rotate, &spec.x) {
            // A rotated first label reaches left of its slot centre by w·cos θ.
            let first = labels.first().map_or(0.0, |l| text_width(l, th.tick));
            let reach = first * ROT_DEG.to_radians().cos();
            let n = labels.len().max(1) as f64;
            // Solve left + slot/2 − reach ≥ 6 with slot = (width − right − left)/n.
            let right_margin = 16.0 + spec.right_reserve;
            let need = (2.0 * n * (reach + 6.0) - (width - right_margin)) / (2.0 * n - 1.0);
            left = left.max(need).min(0.45 * width);
        }
        let mut right_margin = 16.0 + spec.right_reserve;

        let x = match &spec.x {
            XSpec::Categories(labels) => XScale::Categories {
                labels: labels.clone(),
                rotate,
            },
            XSpec::Numeric { spec: xs, extent } => {
                let mut scale = None;
                for _pass in 0..2 {
                    let plot_w = (width - right_margin - left).max(20.0);
                    let mut n = ((plot_w / 85.0).round() as usize).clamp(2, 10);
                    let s = loop {
                        let s = Scale::resolve(*xs, *extent, n);
                        let need =
                            (widest(&s.labels, th.tick) + 0.8 * th.tick) * s.labels.len() as f64;
                        if need <= plot_w || n <= 1 {
                            break s;
                        }
                        n -= 1;
                    };
                    // The last label is centred on the right end: keep it on the canvas.
                    let half = s
                        .labels
                        .last()
                        .map(|l| 0.5 * text_width(l, th.tick) + 4.0)
                        .unwrap_or(0.0);
                    let done = half <= right_margin;
                    scale = Some(s);
                    if done {
                        break;
                    }
                    right_margin = half.max(right_margin);
                }
                // Invariant: the loop runs at least once.
                XScale::Numeric(scale.unwrap_or_else(|| Scale::resolve(*xs, *extent, 5)))
            }
        };
        let right = (width - right_margin).max(left + 20.0);

        Frame {
            theme: th,
            width,
            height,
            left,
            top,
            right,
            bottom,
            x,
            y,
            header,
            top_legend: spec.top_legend.clone(),
            title: spec.title.to_owned(),
            x_title: spec.x_title.to_owned(),
            y_title: spec.y_title.to_owned(),
        }
    }

    /// Pixel column of data value `x` (numeric axes; categories use [`Frame::slot`]).
    pub fn px(&self, x: f64) -> f64 {
        match &self.x {
            XScale::Numeric(s) => self.left + (x - s.lo) / (s.hi - s.lo) * (self.right - self.left),
            XScale::Categories { .. } => self.left,
        }
    }

    /// Pixel row of data value `y`.
    pub fn py(&self, y: f64) -> f64 {
        self.bottom - (y - self.y.lo) / (self.y.hi - self.y.lo) * (self.bottom - self.top)
    }

    /// Centre and width of category slot `i`.
    pub fn slot(&self, i: usize) -> (f64, f64) {
        let n = match &self.x {
            XScale::Categories { labels, .. } => labels.len().max(1),
            XScale::Numeric(_) => 1,
        };
        let w = (self.right - self.left) / n as f64;
        (self.left + (i as f64 + 0.5) * w, w)
    }

    /// Whether a data point lies inside the axis ranges (with a small tolerance).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let tol = 1e-9;
        let in_y = {
            let t = tol * (self.y.hi - self.y.lo);
            y >= self.y.lo - t && y <= self.y.hi + t
        };
        match &self.x {
            XScale::Numeric(s) => {
                let t = tol * (s.hi - s.lo);
                in_y && x >= s.lo - t && x <= s.hi + t
            }
            XScale::Categories { .. } => in_y,
        }
    }

    /// Writes a clip path for the plot area with an id derived from `seed`; returns the
    /// `clip-path` attribute value.
    pub fn clip(&self, svg: &mut Svg, id: &str) -> String {
        svg.raw(&format!(
            "<defs><clipPath id=\"{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
            fmt_num(self.left),
            fmt_num(self.top),
            fmt_num(self.right - self.left),
            fmt_num(self.bottom - self.top)
        ));
        format!("url(#{id})")
    }

    /// Grid, axes, ticks, tick labels, axis titles and chart title.
    pub fn draw(&self, svg: &mut Svg) {
        let th = self.theme;
        let grid = Stroke::new("#e3e3e3", 1.0);
        let axis = Stroke::new("#444444", 1.0);

        svg.open_group(r#"class="grid""#);
        for &t in &self.y.ticks {
            let y = self.py(t);
            svg.line(self.left, y, self.right, y, grid, "grid-line");
        }
        if let XScale::Numeric(s) = &self.x {
            for &t in &s.ticks {
                let x = self.px(t);
                svg.line(x, self.top, x, self.bottom, grid, "grid-line");
            }
        }
        svg.close_group();

        svg.open_group(r#"class="axes""#);
        svg.line(
            self.left,
            self.bottom,
            self.right,
            self.bottom,
            axis,
            "axis",
        );
        svg.line(self.left, self.top, self.left, self.bottom, axis, "axis");
        let tick_style = TextStyle::new(th.tick, Anchor::End, "tick-label").fill("#333333");
        for (t, label) in self.y.ticks.iter().zip(&self.y.labels) {
            let y = self.py(*t);
            svg.line(self.left - TICK_LEN, y, self.left, y, axis, "tick");
            svg.text(
                self.left - TICK_LEN - 3.0,
                y + 0.35 * th.tick,
                label,
                tick_style,
            );
        }
        let label_y = self.bottom + TICK_LEN + 3.0 + 0.85 * th.tick;
        match &self.x {
            XScale::Numeric(s) => {
                let style = TextStyle {
                    anchor: Anchor::Middle,
                    ..tick_style
                };
                for (t, label) in s.ticks.iter().zip(&s.labels) {
                    let x = self.px(*t);
                    svg.line(x, self.bottom, x, self.bottom + TICK_LEN, axis, "tick");
                    svg.text(x, label_y, label, style);
                }
            }
            XScale::Categories { labels, rotate } => {
                for (i, label) in labels.iter().enumerate() {
                    let (x, _) = self.slot(i);
                    svg.line(x, self.bottom, x, self.bottom + TICK_LEN, axis, "tick");
                    if *rotate {
                        let style = TextStyle {
                            anchor: Anchor::End,
                            ..tick_style
                        }
                        .rotate(-ROT_DEG);
                        svg.text(x + 0.3 * th.tick, label_y - 0.2 * th.tick, label, style);
                    } else {
                        let style = TextStyle {
                            anchor: Anchor::Middle,
                            ..tick_style
                        };
                        svg.text(x, label_y, label, style);
                    }
                }
            }
        }
        svg.close_group();

        let label_style = TextStyle::new(th.label, Anchor::Middle, "axis-title");
        if !self.x_title.is_empty() {
            svg.text(
                0.5 * (self.left + self.right),
                self.height - 10.0,
                &self.x_title,
                label_style,
            );
        }
        if !self.y_title.is_empty() {
            svg.text(
                8.0 + 0.8 * th.label,
                0.5 * (self.top + self.bottom),
                &self.y_title,
                label_style.rotate(-90.0),
            );
        }
        if !self.top_legend.is_empty() {
            let l = LegendLayout::new(th.legend);
            let y = self.header + 0.3 * l.row;
            draw_legend_row(
                svg,
                0.5 * self.width,
                y,
                self.width - 40.0,
                &self.top_legend,
                &l,
            );
        }
        if !self.title.is_empty() {
            svg.text(
                0.5 * self.width,
                10.0 + th.title,
                &self.title,
                TextStyle::new(th.title, Anchor::Middle, "title").bold(),
            );
        }
    }

    /// Centred grey "no data" notice.
    pub fn no_data(&self, svg: &mut Svg) {
        svg.text(
            0.5 * (self.left + self.right),
            0.5 * (self.top + self.bottom),
            "no data",
            TextStyle::new(self.theme.label, Anchor::Middle, "no-data")
                .fill("#888888")
                .halo(),
        );
    }

    /// Draws a legend inside the plot area, in the corner that covers the fewest of the
    /// `avoid` pixel points (top right on ties); returns how many it covers.
    pub fn legend_inside(
        &self,
        svg: &mut Svg,
        entries: &[LegendEntry],
        avoid: &[(f64, f64)],
    ) -> usize {
        if entries.is_empty() {
            return 0;
        }
        let l = LegendLayout::new(self.theme.legend);
        let (w, h) = l.size(entries);
        let inset = 8.0;
        let xs = [self.right - inset - w, self.left + inset];
        let ys = [self.top + inset, self.bottom - inset - h];
        let mut best = (usize::MAX, xs[0], ys[0]);
        for &y in &ys {
            for &x in &xs {
                let m = 4.0;
                let hits = avoid
                    .iter()
                    .filter(|&&(px, py)| {
                        px >= x - m && px <= x + w + m && py >= y - m && py <= y + h + m
                    })
                    .count();
                if hits < best.0 {
                    best = (hits, x, y);
                }
            }
        }
        draw_legend(svg, best.1, best.2, entries, &l);
        best.0
    }

    /// Draws a legend to the right of the plot area (the frame must have reserved its
    /// width through [`FrameSpec::right_reserve`]).
    pub fn legend_outside(&self, svg: &mut Svg, entries: &[LegendEntry]) {
        let l = LegendLayout::new(self.theme.legend);
        draw_legend(svg, self.right + 12.0, self.top, entries, &l);
    }
}

/// Width to reserve for a legend drawn with [`Frame::legend_outside`].
pub(crate) fn outside_legend_width(entries: &[LegendEntry], width: f64, height: f64) -> f64 {
    if entries.is_empty() {
        return 0.0;
    }
    let l = LegendLayout::new(Theme::for_size(width, height).legend);
    l.size(entries).0 + 12.0
}
