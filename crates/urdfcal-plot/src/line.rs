//! Line charts: named series of `(x, y)` points drawn as polylines (optionally with
//! markers) and labelled horizontal reference lines.
//!
//! Non-finite points are skipped and break the line (a gap, not a jump across the
//! missing value); a point isolated by gaps is drawn as a marker. Points closer than a
//! third of a pixel to the previous one are dropped, which keeps long filter traces
//! small without visible change.

use super::frame::{clamp_size, Frame, FrameSpec, XScale, XSpec};
use super::marks::{palette, Glyph, LegendEntry, Marker, REF_GREY};
use super::svg::{document, fnv1a, text_width, Anchor, Stroke, Svg, TextStyle};
use super::ticks::{extent, AxisRange, AxisSpec};

/// Default chart size in pixels.
pub const DEFAULT_WIDTH: f64 = 800.0;
/// Default chart size in pixels.
pub const DEFAULT_HEIGHT: f64 = 450.0;

/// A named series of `(x, y)` points.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub(crate) name: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) color: Option<String>,
    pub(crate) marker: Option<Marker>,
    pub(crate) markers: bool,
    pub(crate) line: bool,
    pub(crate) dashed: bool,
    pub(crate) width: f64,
}

impl Series {
    /// A series drawn as a solid line without markers (the defaults).
    pub fn new(name: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points: points.into_iter().collect(),
            color: None,
            marker: None,
            markers: false,
            line: true,
            dashed: false,
            width: 1.8,
        }
    }

    /// A series of values at `x = first_x, first_x + 1, …` (filter steps, pose indices).
    pub fn from_values(name: impl Into<String>, values: &[f64], first_x: f64) -> Self {
        Series::new(
            name,
            values
                .iter()
                .enumerate()
                .map(|(i, &v)| (first_x + i as f64, v)),
        )
    }

    /// Draws a marker at every point (shape by series index unless set by [`Series::marker`]).
    pub fn markers(mut self, on: bool) -> Self {
        self.markers = on;
        self
    }

    /// Uses this marker shape (and turns markers on).
    pub fn marker(mut self, shape: Marker) -> Self {
        self.marker = Some(shape);
        self.markers = true;
        self
    }

    /// Draws the connecting line (default on; off gives a scatter plot).
    pub fn line(mut self, on: bool) -> Self {
        self.line = on;
        self
    }

    /// Dashed line (default solid).
    pub fn dashed(mut self, on: bool) -> Self {
        self.dashed = on;
        self
    }

    /// Any SVG colour (default: the series' index in the Okabe–Ito palette).
    pub fn color(mut self, color: &str) -> Self {
        self.color = Some(color.to_owned());
        self
    }

    /// Line width in pixels (default 1.8).
    pub fn line_width(mut self, width: f64) -> Self {
        if width.is_finite() && width > 0.0 {
            self.width = width;
        }
        self
    }

    /// The series' name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The series' points as given (non-finite ones included).
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }
}

/// A horizontal dashed reference line (a true value, a noise floor, a mean).
#[derive(Clone, Debug, PartialEq)]
pub struct RefLine {
    pub(crate) value: f64,
    pub(crate) label: String,
    pub(crate) color: Option<String>,
    pub(crate) in_legend: bool,
}

impl RefLine {
    /// A dashed grey line at `y = value`, labelled at its right end (empty label: none).
    pub fn new(value: f64, label: impl Into<String>) -> Self {
        RefLine {
            value,
            label: label.into(),
            color: None,
            in_legend: false,
        }
    }

    /// Any SVG colour (default dark grey); [`palette`] matches a series.
    pub fn color(mut self, color: &str) -> Self {
        self.color = Some(color.to_owned());
        self
    }

    /// Lists the line in the legend instead of labelling it on the plot (default off).
    pub fn in_legend(mut self, on: bool) -> Self {
        self.in_legend = on;
        self
    }
}

/// A line chart; see the [module docs](super) for an example.
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) width: f64,
    pub(crate) height: f64,
    pub(crate) series: Vec<Series>,
    pub(crate) refs: Vec<RefLine>,
    pub(crate) x_range: AxisRange,
    pub(crate) y_range: AxisRange,
    pub(crate) y_zero: bool,
    pub(crate) legend: bool,
}

impl LineChart {
    /// An empty 800×450 chart; x range [`AxisRange::Tight`], y range [`AxisRange::Auto`].
    pub fn new(title: impl Into<String>) -> Self {
        LineChart {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            series: Vec::new(),
            refs: Vec::new(),
            x_range: AxisRange::Tight,
            y_range: AxisRange::Auto,
            y_zero: false,
            legend: true,
        }
    }

    /// Size in pixels (raised to at least 160×120).
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// X axis title, with its unit (`"filter step"`, `"pose index"`).
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    /// Y axis title, with its unit (`"error [mm]"`).
    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.y_label = label.into();
        self
    }

    /// Adds a series.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a series in place.
    pub fn push_series(&mut self, series: Series) {
        self.series.push(series);
    }

    /// Adds a horizontal reference line.
    pub fn reference(mut self, line: RefLine) -> Self {
        self.refs.push(line);
        self
    }

    /// Adds a horizontal reference line in place.
    pub fn push_reference(&mut self, line: RefLine) {
        self.refs.push(line);
    }

    /// X axis range (default [`AxisRange::Tight`]).
    pub fn x_range(mut self, range: AxisRange) -> Self {
        self.x_range = range;
        self
    }

    /// Y axis range (default [`AxisRange::Auto`]).
    pub fn y_range(mut self, range: AxisRange) -> Self {
        self.y_range = range;
        self
    }

    /// Keeps 0 in an automatic y range (default off; on for errors).
    pub fn include_zero(mut self, on: bool) -> Self {
        self.y_zero = on;
        self
    }

    /// Draws the legend (default on; it lists the named series).
    pub fn legend(mut self, on: bool) -> Self {
        self.legend = on;
        self
    }

    /// The chart's title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = clamp_size(self.width, self.height);
        document(w, h, &self.render(w, h, self.legend))
    }

    /// Legend entries of the named series and of the reference lines shown in the legend.
    pub(crate) fn legend_entries(&self) -> Vec<LegendEntry> {
        let mut out = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            if s.name.is_empty() {
                continue;
            }
            out.push(LegendEntry {
                label: s.name.clone(),
                glyph: Glyph::Line {
                    color: self.series_color(i).to_owned(),
                    width: if s.line { s.width } else { 0.0 },
                    dash: s.dashed.then(|| "6 3".to_owned()),
                    marker: s.markers.then(|| s.marker.unwrap_or(Marker::nth(i))),
                },
            });
        }
        for r in &self.refs {
            if r.in_legend && !r.label.is_empty() {
                out.push(LegendEntry {
                    label: r.label.clone(),
                    glyph: Glyph::Line {
                        color: r.color.clone().unwrap_or_else(|| REF_GREY.to_owned()),
                        width: 1.3,
                        dash: Some("6 4".to_owned()),
                        marker: None,
                    },
                });
            }
        }
        out
    }

    fn series_color(&self, i: usize) -> &str {
        self.series[i].color.as_deref().unwrap_or(palette(i))
    }

    fn frame_spec(&self, width: f64, height: f64) -> FrameSpec<'_> {
        let finite = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|(x, y)| x.is_finite() && y.is_finite())
        };
        let x_extent = extent(finite().map(|p| p.0));
        let integer =
            x_extent.is_some_and(|(a, b)| b - a >= 1.0) && finite().all(|p| p.0.fract() == 0.0);
        let y_extent = if x_extent.is_some() {
            extent(
                finite()
                    .map(|p| p.1)
                    .chain(self.refs.iter().map(|r| r.value)),
            )
        } else {
            extent(self.refs.iter().map(|r| r.value))
        };
        FrameSpec {
            width,
            height,
            title: &self.title,
            x_title: &self.x_label,
            y_title: &self.y_label,
            x: XSpec::Numeric {
                spec: AxisSpec {
                    range: self.x_range,
                    include_zero: false,
                    integer,
                },
                extent: x_extent,
            },
            y: AxisSpec {
                range: self.y_range,
                include_zero: self.y_zero,
                integer: false,
            },
            y_extent,
            right_reserve: 0.0,
            top_legend: Vec::new(),
        }
    }

    fn clip_id(&self, width: f64, height: f64) -> String {
        let mut key = format!("{}|{width}|{height}", self.title);
        for s in &self.series {
            key.push_str(&format!(
                "|{}:{}:{:?}",
                s.name,
                s.points.len(),
                s.points.first()
            ));
        }
        format!("plot-clip-{:016x}", fnv1a(&key))
    }

    /// Draws the chart into a body (no `<svg>` root) of the given size. The legend goes
    /// in a free corner of the plot; when every corner would cover data it becomes a row
    /// between the title and the plot.
    pub(crate) fn render(&self, width: f64, height: f64, legend: bool) -> String {
        let entries = if legend {
            self.legend_entries()
        } else {
            Vec::new()
        };
        let (body, hits) = self.render_with(width, height, &entries, false);
        if hits == 0 {
            return body;
        }
        self.render_with(width, height, &entries, true).0
    }

    /// One drawing pass; returns the body and how many data points an inside legend
    /// covers.
    fn render_with(
        &self,
        width: f64,
        height: f64,
        entries: &[LegendEntry],
        legend_on_top: bool,
    ) -> (String, usize) {
        let mut spec = self.frame_spec(width, height);
        if legend_on_top {
            spec.top_legend = entries.to_vec();
        }
        let frame = Frame::new(&spec);
        let mut svg = Svg::new();
        frame.draw(&mut svg);
        let has_data = self
            .series
            .iter()
            .any(|s| s.points.iter().any(|(x, y)| x.is_finite() && y.is_finite()));
        if !has_data {
            frame.no_data(&mut svg);
        }
        let clip = frame.clip(&mut svg, &self.clip_id(width, height));
        let mut avoid: Vec<(f64, f64)> = Vec::new();

        // Reference lines under the data, their labels over it.
        let mut labels: Vec<(f64, &str, String)> = Vec::new();
        svg.open_group(r#"class="references""#);
        for r in &self.refs {
            if !r.value.is_finite() || !frame.contains(frame.x_lo(), r.value) {
                continue;
            }
            let y = frame.py(r.value);
            let color = r.color.clone().unwrap_or_else(|| REF_GREY.to_owned());
            svg.line(
                frame.left,
                y,
                frame.right,
                y,
                Stroke::new(&color, 1.3).dash("6 4"),
                "ref-line",
            );
            avoid.extend(densify(&[(frame.left, y), (frame.right, y)], 20.0, 100));
            if !r.label.is_empty() && !r.in_legend {
                labels.push((y, &r.label, color));
            }
        }
        svg.close_group();

        svg.open_group(&format!(r#"class="series-group" clip-path="{clip}""#));
        for (i, s) in self.series.iter().enumerate() {
            self.draw_series(&mut svg, &frame, i, s, &mut avoid);
        }
        svg.close_group();

        self.draw_ref_labels(&mut svg, &frame, labels, &mut avoid);

        let hits = if legend_on_top {
            0
        } else {
            frame.legend_inside(&mut svg, entries, &avoid)
        };
        (svg.into_string(), hits)
    }

    fn draw_series(
        &self,
        svg: &mut Svg,
        frame: &Frame,
        i: usize,
        s: &Series,
        avoid: &mut Vec<(f64, f64)>,
    ) {
        let color = self.series_color(i).to_owned();
        let mut stroke = Stroke::new(&color, s.width);
        if s.dashed {
            stroke = stroke.dash("6 3");
        }
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, y) in &s.points {
            if !(x.is_finite() && y.is_finite()) {
                if segments.last().is_some_and(|seg| !seg.is_empty()) {
                    segments.push(Vec::new());
                }
                continue;
            }
            let p = (frame.px(x), frame.py(y));
            if let Some(seg) = segments.last_mut() {
                let close = seg
                    .last()
                    .is_some_and(|q| (q.0 - p.0).abs() < 0.33 && (q.1 - p.1).abs() < 0.33);
                if !close {
                    seg.push(p);
                }
            }
        }
        let mut lone = String::new();
        for seg in segments.iter().filter(|s| !s.is_empty()) {
            if s.line && seg.len() >= 2 {
                svg.polyline(seg, stroke, "series");
            } else if s.line && !s.markers {
                // A point isolated by gaps would be invisible as a line.
                Marker::Circle.push_path(&mut lone, seg[0].0, seg[0].1, 0.5 * s.width + 1.5);
            }
            avoid.extend(densify(seg, 10.0, 1500));
        }
        if !lone.is_empty() {
            svg.path(&lone, &color, None, "lone-points");
        }
        if s.markers {
            let shape = s.marker.unwrap_or(Marker::nth(i));
            let mut d = String::new();
            for &(x, y) in &s.points {
                if x.is_finite() && y.is_finite() && frame.contains(x, y) {
                    shape.push_path(&mut d, frame.px(x), frame.py(y), 3.0);
                }
            }
            if !d.is_empty() {
                svg.path(&d, &color, Some(Stroke::new("white", 0.6)), "markers");
            }
        }
    }

    /// Labels just above their lines (below when that covers fewer data points or the
    /// top is too close), at the right end, or at the left end when that covers fewer
    /// data points; labels on the same side are pushed apart so that they do not
    /// overlap. A white halo keeps them readable over the data.
    fn draw_ref_labels(
        &self,
        svg: &mut Svg,
        frame: &Frame,
        labels: Vec<(f64, &str, String)>,
        avoid: &mut Vec<(f64, f64)>,
    ) {
        let font = frame.theme.tick;
        let hits = |x0: f64, x1: f64, base: f64| {
            avoid
                .iter()
                .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1 >= base - font && p.1 <= base + 2.0)
                .count()
        };
        // (side: 0 right / 1 left, baseline, text, colour)
        let mut placed: Vec<(usize, f64, &str, String)> = Vec::new();
        for (y, text, color) in labels {
            let w = text_width(text, font);
            let spans = [
                (frame.right - 6.0 - w, frame.right - 6.0),
                (frame.left + 6.0, frame.left + 6.0 + w),
            ];
            let mut best = (usize::MAX, 0, y - 4.0);
            for base in [y - 4.0, y + font + 2.0] {
                if base - font < frame.top || base > frame.bottom - 2.0 {
                    continue;
                }
                for (side, &(x0, x1)) in spans.iter().enumerate() {
                    let h = hits(x0, x1, base);
                    if h < best.0 {
                        best = (h, side, base);
                    }
                }
            }
            if best.0 == usize::MAX {
                best = (0, 0, (y + font + 2.0).min(frame.bottom - 2.0));
            }
            placed.push((best.1, best.2, text, color));
        }
        placed.sort_by(|a, b| a.1.total_cmp(&b.1));
        let gap = 1.2 * font;
        let mut last = [f64::NEG_INFINITY; 2];
        svg.open_group(r#"class="reference-labels""#);
        for (side, base, text, color) in &mut placed {
            if *base < last[*side] + gap {
                *base = last[*side] + gap;
            }
            last[*side] = *base;
            let w = text_width(text, font);
            let (x, anchor, x0) = if *side == 0 {
                (frame.right - 6.0, Anchor::End, frame.right - 6.0 - w)
            } else {
                (frame.left + 6.0, Anchor::Start, frame.left + 6.0)
            };
            avoid.extend([(x0, *base), (x0 + 0.5 * w, *base), (x0 + w, *base)]);
            svg.text(
                x,
                *base,
                text,
                TextStyle::new(font, anchor, "ref-label").fill(color).halo(),
            );
        }
        svg.close_group();
    }
}

/// Points along a pixel polyline about `spacing` apart (at most ~`cap` of them), so
/// that legend placement sees long segments and not only their ends.
fn densify(seg: &[(f64, f64)], spacing: f64, cap: usize) -> Vec<(f64, f64)> {
    let len: f64 = seg
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum();
    let spacing = spacing.max(len / cap as f64);
    let mut out = vec![seg[0]];
    let mut carry = 0.0;
    for w in seg.windows(2) {
        let d = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
        let mut t = spacing - carry;
        while t < d {
            let f = t / d;
            out.push((
                w[0].0 + f * (w[1].0 - w[0].0),
                w[0].1 + f * (w[1].1 - w[0].1),
            ));
            t += spacing;
        }
        carry = (carry + d) % spacing;
        out.push(w[1]);
    }
    out
}

impl Frame {
    /// Lower end of a numeric x axis (the left edge for categories).
    pub(crate) fn x_lo(&self) -> f64 {
        match &self.x {
            XScale::Numeric(s) => s.lo,
            XScale::Categories { .. } => 0.0,
        }
    }
}
