//! Per-pose error chart (the paper's Fig. 6): x = pose index, y = position error in
//! millimetres, one series per model (before / after calibration, per method), with
//! dashed reference lines (noise floor, each series' mean).

use super::line::{LineChart, RefLine, Series, DEFAULT_HEIGHT, DEFAULT_WIDTH};
use super::marks::{palette, REF_GREY};
use super::ticks::AxisRange;

/// Error per pose for several models. Errors are in millimetres (human-facing report).
#[derive(Clone, Debug, PartialEq)]
pub struct PoseErrorChart {
    title: String,
    x_label: String,
    y_label: String,
    width: f64,
    height: f64,
    series: Vec<(String, Vec<f64>)>,
    refs: Vec<RefLine>,
    first_index: usize,
    markers: Option<bool>,
    means: bool,
    y_range: AxisRange,
}

impl PoseErrorChart {
    /// An empty 800×450 chart titled `title`; axis titles `"pose index"` and
    /// `"position error [mm]"`, poses numbered from 1, y axis from 0.
    pub fn new(title: impl Into<String>) -> Self {
        PoseErrorChart {
            title: title.into(),
            x_label: "pose index".to_owned(),
            y_label: "position error [mm]".to_owned(),
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            series: Vec::new(),
            refs: Vec::new(),
            first_index: 1,
            markers: None,
            means: false,
            y_range: AxisRange::Auto,
        }
    }

    /// Size in pixels.
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Replaces the axis titles.
    pub fn labels(mut self, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        self.x_label = x_label.into();
        self.y_label = y_label.into();
        self
    }

    /// Adds a series: the error at each pose, in millimetres (NaN: pose skipped).
    pub fn series(mut self, name: impl Into<String>, errors_mm: &[f64]) -> Self {
        self.series.push((name.into(), errors_mm.to_vec()));
        self
    }

    /// Adds a reference line.
    pub fn reference(mut self, line: RefLine) -> Self {
        self.refs.push(line);
        self
    }

    /// Adds a grey dashed line at the noise floor, listed in the legend with its value.
    pub fn noise_floor(self, value_mm: f64) -> Self {
        let label = format!("noise floor {value_mm:.2} mm");
        self.reference(
            RefLine::new(value_mm, label)
                .color(REF_GREY)
                .in_legend(true),
        )
    }

    /// Adds a dashed line at each series' mean, in the series' colour, listed in the
    /// legend with its value (default off).
    pub fn means(mut self, on: bool) -> Self {
        self.means = on;
        self
    }

    /// Index of the first pose (default 1).
    pub fn first_index(mut self, first: usize) -> Self {
        self.first_index = first;
        self
    }

    /// Markers at every pose (default: on up to 200 poses).
    pub fn markers(mut self, on: bool) -> Self {
        self.markers = Some(on);
        self
    }

    /// Y axis range (default [`AxisRange::Auto`], from 0).
    pub fn y_range(mut self, range: AxisRange) -> Self {
        self.y_range = range;
        self
    }

    /// The equivalent [`LineChart`] (for further customisation).
    pub fn to_line_chart(&self) -> LineChart {
        let n = self.series.iter().map(|s| s.1.len()).max().unwrap_or(0);
        let first = self.first_index as f64;
        let markers = self.markers.unwrap_or(n <= 200);
        let mut c = LineChart::new(self.title.clone())
            .size(self.width, self.height)
            .x_label(self.x_label.clone())
            .y_label(self.y_label.clone())
            .include_zero(true)
            .y_range(self.y_range);
        if n > 0 {
            c = c.x_range(AxisRange::Fixed(first - 0.5, first + n as f64 - 0.5));
        }
        for (i, (name, errors)) in self.series.iter().enumerate() {
            c.push_series(
                Series::from_values(name.clone(), errors, first)
                    .markers(markers)
                    .line_width(1.2),
            );
            if self.means {
                let finite: Vec<f64> = errors.iter().copied().filter(|v| v.is_finite()).collect();
                if !finite.is_empty() {
                    let mean = finite.iter().sum::<f64>() / finite.len() as f64;
                    c.push_reference(
                        RefLine::new(mean, format!("mean {name} {mean:.2} mm"))
                            .color(palette(i))
                            .in_legend(true),
                    );
                }
            }
        }
        for r in &self.refs {
            c.push_reference(r.clone());
        }
        c
    }

    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        self.to_line_chart().to_svg()
    }
}
