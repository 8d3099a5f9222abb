//! Small multiples: a grid of line-chart panels with one title and one shared legend
//! (the paper's Fig. 5 shows the filter's estimate of each of 17 parameters this way).

use super::frame::{clamp_size, Theme};
use super::line::LineChart;
use super::marks::{draw_legend_row, legend_rows, LegendEntry, LegendLayout};
use super::svg::{document, fmt_num, Anchor, Svg, TextStyle};

/// One panel of a [`SmallMultiples`] grid: a line chart with its own title.
pub type Panel = LineChart;

/// A grid of panels, filled row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct SmallMultiples {
    title: String,
    panels: Vec<Panel>,
    columns: usize,
    panel_width: f64,
    panel_height: f64,
    shared_legend: bool,
}

impl SmallMultiples {
    /// A grid with 3 columns of 330×220 panels and a shared legend (the defaults).
    pub fn new(title: impl Into<String>, panels: Vec<Panel>) -> Self {
        SmallMultiples {
            title: title.into(),
            panels,
            columns: 3,
            panel_width: 330.0,
            panel_height: 220.0,
            shared_legend: true,
        }
    }

    /// Number of columns (at least 1; at most the number of panels).
    pub fn columns(mut self, columns: usize) -> Self {
        self.columns = columns;
        self
    }

    /// Size of each panel in pixels (raised to at least 160×120); panel sizes set on
    /// the charts themselves are ignored.
    pub fn panel_size(mut self, width: f64, height: f64) -> Self {
        self.panel_width = width;
        self.panel_height = height;
        self
    }

    /// One legend under the title listing every distinct entry of the panels (default),
    /// instead of a legend in each panel.
    pub fn shared_legend(mut self, on: bool) -> Self {
        self.shared_legend = on;
        self
    }

    /// The grid as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (pw, ph) = clamp_size(self.panel_width, self.panel_height);
        let n = self.panels.len();
        let cols = self.columns.clamp(1, n.max(1));
        let rows = n.div_ceil(cols).max(1);
        let width = pw * cols as f64;
        let th = Theme::for_size(2.0 * width, 1000.0);

        let mut entries: Vec<LegendEntry> = Vec::new();
        if self.shared_legend {
            for p in &self.panels {
                for e in p.legend_entries() {
                    if !entries.iter().any(|f| f.label == e.label) {
                        entries.push(e);
                    }
                }
            }
        }
        let l = LegendLayout::new(th.legend);
        let mut svg = Svg::new();
        let mut y = 8.0;
        if !self.title.is_empty() {
            y += th.title;
            svg.text(
                0.5 * width,
                y,
                &self.title,
                TextStyle::new(th.title, Anchor::Middle, "title").bold(),
            );
            y += 0.6 * th.title;
        }
        if !entries.is_empty() {
            let max_w = width - 20.0;
            let n_rows = legend_rows(&entries, max_w, &l).len() as f64;
            y += 0.5 * l.row;
            draw_legend_row(&mut svg, 0.5 * width, y, max_w, &entries, &l);
            y += (n_rows - 0.5) * l.row;
        }
        let header = y + 4.0;
        if n == 0 {
            svg.text(
                0.5 * width,
                header + 0.5 * ph,
                "no data",
                TextStyle::new(th.label, Anchor::Middle, "no-data").fill("#888888"),
            );
        }
        for (k, p) in self.panels.iter().enumerate() {
            let (r, c) = (k / cols, k % cols);
            let body = p.render(pw, ph, !self.shared_legend);
            svg.open_group(&format!(
                r#"class="panel" transform="translate({},{})""#,
                fmt_num(c as f64 * pw),
                fmt_num(header + r as f64 * ph)
            ));
            svg.raw(&body);
            svg.close_group();
        }
        let height = header + rows as f64 * ph;
        document(width, height, svg.as_str())
    }
}

/// `columns` panels per row with the defaults of [`SmallMultiples`] and no overall title.
pub fn small_multiples(panels: &[Panel], columns: usize) -> String {
    SmallMultiples::new("", panels.to_vec())
        .columns(columns)
        .to_svg()
}
