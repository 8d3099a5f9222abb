//! Colours, marker shapes and legends.
//!
//! Colours are the Okabe–Ito palette (Okabe & Ito, *Color Universal Design*, 2008),
//! distinguishable under the common forms of colour blindness, reordered so that the
//! first colours have the best contrast on white (yellow comes last). Series also cycle
//! through marker shapes, so that two series stay apart even in greyscale print.

use super::svg::{fmt_num, text_width, Anchor, Stroke, Svg, TextStyle};

/// The Okabe–Ito palette: blue, vermillion, bluish green, orange, reddish purple, sky
/// blue, black, yellow.
pub const OKABE_ITO: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#56B4E9", "#000000", "#F0E442",
];

/// Colour of the `i`-th series (cycles through [`OKABE_ITO`]).
pub fn palette(i: usize) -> &'static str {
    OKABE_ITO[i % OKABE_ITO.len()]
}

/// Colour of reference lines that were not given one.
pub(crate) const REF_GREY: &str = "#555555";

/// Marker shape drawn at each data point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle pointing up.
    Triangle,
    /// Filled diamond (a square on its corner).
    Diamond,
    /// Filled triangle pointing down.
    TriangleDown,
}

impl Marker {
    /// Marker of the `i`-th series (cycles through the five shapes).
    pub fn nth(i: usize) -> Marker {
        [
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Diamond,
            Marker::TriangleDown,
        ][i % 5]
    }

    /// Appends this marker centred at `(x, y)` with "radius" `r` to a path's `d`.
    pub(crate) fn push_path(self, d: &mut String, x: f64, y: f64, r: f64) {
        let n = fmt_num;
        match self {
            Marker::Circle => d.push_str(&format!(
                "M{},{}a{r},{r} 0 1,0 {},0a{r},{r} 0 1,0 -{},0",
                n(x - r),
                n(y),
                n(2.0 * r),
                n(2.0 * r),
                r = n(r)
            )),
            Marker::Square => {
                let s = 0.9 * r;
                d.push_str(&format!(
                    "M{},{}h{}v{}h-{}z",
                    n(x - s),
                    n(y - s),
                    n(2.0 * s),
                    n(2.0 * s),
                    n(2.0 * s)
                ))
            }
            Marker::Triangle => d.push_str(&format!(
                "M{},{}l{},{}h-{}z",
                n(x),
                n(y - 1.2 * r),
                n(1.15 * r),
                n(2.0 * r),
                n(2.3 * r)
            )),
            Marker::TriangleDown => d.push_str(&format!(
                "M{},{}l{},-{}h-{}z",
                n(x),
                n(y + 1.2 * r),
                n(1.15 * r),
                n(2.0 * r),
                n(2.3 * r)
            )),
            Marker::Diamond => {
                let s = 1.3 * r;
                d.push_str(&format!(
                    "M{},{}l{s},{s}l-{s},{s}l-{s},-{s}z",
                    n(x),
                    n(y - s),
                    s = n(s)
                ))
            }
        }
    }
}

/// The small picture in front of a legend label.
#[derive(Clone, Debug)]
pub(crate) enum Glyph {
    /// A line sample, optionally dashed and with a marker in the middle.
    Line {
        color: String,
        width: f64,
        dash: Option<String>,
        marker: Option<Marker>,
    },
    /// A filled box with an outline (box plots, bars).
    Box { color: String, opacity: f64 },
    /// A vertical whisker with caps.
    Whisker { color: String },
    /// A lone marker.
    Point {
        marker: Marker,
        color: String,
        filled: bool,
    },
}

/// One legend row.
#[derive(Clone, Debug)]
pub(crate) struct LegendEntry {
    pub label: String,
    pub glyph: Glyph,
}

/// Legend metrics for a font size.
pub(crate) struct LegendLayout {
    pub font: f64,
    pub pad: f64,
    pub row: f64,
    pub glyph_w: f64,
    pub gap: f64,
}

impl LegendLayout {
    pub fn new(font: f64) -> Self {
        LegendLayout {
            font,
            pad: 0.6 * font,
            row: 1.55 * font,
            glyph_w: 2.2 * font,
            gap: 0.5 * font,
        }
    }

    /// Width and height of a vertical legend box.
    pub fn size(&self, entries: &[LegendEntry]) -> (f64, f64) {
        let text = entries
            .iter()
            .map(|e| text_width(&e.label, self.font))
            .fold(0.0, f64::max);
        (
            2.0 * self.pad + self.glyph_w + self.gap + text,
            2.0 * self.pad + self.row * entries.len() as f64,
        )
    }

    /// Width of one entry in a horizontal legend row.
    pub fn entry_width(&self, e: &LegendEntry) -> f64 {
        self.glyph_w + self.gap + text_width(&e.label, self.font) + 2.2 * self.font
    }
}

/// Draws the glyph of an entry in the box `[x, x + w] × [cy − h/2, cy + h/2]`.
pub(crate) fn draw_glyph(svg: &mut Svg, glyph: &Glyph, x: f64, cy: f64, w: f64, font: f64) {
    match glyph {
        Glyph::Line {
            color,
            width,
            dash,
            marker,
        } => {
            let mut s = Stroke::new(color, *width);
            if let Some(d) = dash {
                s = s.dash(d);
            }
            svg.line(x, cy, x + w, cy, s, "legend-glyph");
            if let Some(m) = marker {
                let mut d = String::new();
                m.push_path(&mut d, x + 0.5 * w, cy, 0.28 * font);
                svg.path(&d, color, None, "legend-glyph");
            }
        }
        Glyph::Box { color, opacity } => {
            let h = 0.75 * font;
            svg.rect(
                x + 0.15 * w,
                cy - 0.5 * h,
                0.7 * w,
                h,
                color,
                Some(*opacity),
                Some(Stroke::new(color, 1.2)),
                "legend-glyph",
            );
        }
        Glyph::Whisker { color } => {
            let h = 0.5 * font;
            let s = Stroke::new(color, 1.2);
            svg.line(x + 0.2 * w, cy, x + 0.8 * w, cy, s, "legend-glyph");
            svg.line(x + 0.2 * w, cy - h, x + 0.2 * w, cy + h, s, "legend-glyph");
            svg.line(x + 0.8 * w, cy - h, x + 0.8 * w, cy + h, s, "legend-glyph");
        }
        Glyph::Point {
            marker,
            color,
            filled,
        } => {
            let mut d = String::new();
            marker.push_path(&mut d, x + 0.5 * w, cy, 0.3 * font);
            if *filled {
                svg.path(&d, color, None, "legend-glyph");
            } else {
                svg.path(&d, "white", Some(Stroke::new(color, 1.2)), "legend-glyph");
            }
        }
    }
}

/// Draws a vertical legend whose box has its top-left corner at `(x, y)`.
pub(crate) fn draw_legend(
    svg: &mut Svg,
    x: f64,
    y: f64,
    entries: &[LegendEntry],
    l: &LegendLayout,
) {
    if entries.is_empty() {
        return;
    }
    let (w, h) = l.size(entries);
    svg.open_group(r#"class="legend""#);
    svg.raw(&format!(
        "<rect class=\"legend-box\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" rx=\"3\" fill=\"white\" fill-opacity=\"0.88\" stroke=\"#cccccc\" stroke-width=\"1\"/>\n",
        fmt_num(x),
        fmt_num(y),
        fmt_num(w),
        fmt_num(h)
    ));
    for (i, e) in entries.iter().enumerate() {
        let cy = y + l.pad + l.row * (i as f64 + 0.5);
        draw_glyph(svg, &e.glyph, x + l.pad, cy, l.glyph_w, l.font);
        svg.text(
            x + l.pad + l.glyph_w + l.gap,
            cy + 0.35 * l.font,
            &e.label,
            TextStyle::new(l.font, Anchor::Start, "legend-label"),
        );
    }
    svg.close_group();
}

/// Draws a horizontal legend centred at `cx` (wrapping to more rows when wider than
/// `max_w`), with the first row's centre line at `y`. Returns the height used.
pub(crate) fn draw_legend_row(
    svg: &mut Svg,
    cx: f64,
    y: f64,
    max_w: f64,
    entries: &[LegendEntry],
    l: &LegendLayout,
) -> f64 {
    let rows = legend_rows(entries, max_w, l);
    svg.open_group(r#"class="legend""#);
    for (r, row) in rows.iter().enumerate() {
        let total: f64 = row.iter().map(|&i| l.entry_width(&entries[i])).sum();
        let mut x = cx - 0.5 * total;
        let cy = y + r as f64 * l.row;
        for &i in row {
            let e = &entries[i];
            draw_glyph(svg, &e.glyph, x, cy, l.glyph_w, l.font);
            svg.text(
                x + l.glyph_w + l.gap,
                cy + 0.35 * l.font,
                &e.label,
                TextStyle::new(l.font, Anchor::Start, "legend-label"),
            );
            x += l.entry_width(e);
        }
    }
    svg.close_group();
    rows.len() as f64 * l.row
}

/// Splits entries into rows no wider than `max_w` (at least one entry per row).
pub(crate) fn legend_rows(
    entries: &[LegendEntry],
    max_w: f64,
    l: &LegendLayout,
) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut w = 0.0;
    for (i, e) in entries.iter().enumerate() {
        let ew = l.entry_width(e);
        match rows.last_mut() {
            Some(row) if w + ew <= max_w => {
                row.push(i);
                w += ew;
            }
            _ => {
                rows.push(vec![i]);
                w = ew;
            }
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_cycles_and_is_okabe_ito() {
        assert_eq!(palette(0), "#0072B2");
        assert_eq!(palette(8), palette(0));
        let mut c: Vec<_> = OKABE_ITO.to_vec();
        c.sort();
        c.dedup();
        assert_eq!(c.len(), 8);
    }

    #[test]
    fn legend_rows_wrap_when_too_wide() {
        let l = LegendLayout::new(12.0);
        let e = |s: &str| LegendEntry {
            label: s.to_owned(),
            glyph: Glyph::Box {
                color: "#000".into(),
                opacity: 1.0,
            },
        };
        let entries: Vec<_> = (0..6).map(|i| e(&format!("series number {i}"))).collect();
        let one = l.entry_width(&entries[0]);
        assert_eq!(legend_rows(&entries, 1e6, &l).len(), 1);
        let rows = legend_rows(&entries, 2.5 * one, &l);
        assert_eq!(rows, vec![vec![0, 1], vec![2, 3], vec![4, 5]]);
        // Narrower than one entry: one per row, never an empty row.
        assert_eq!(legend_rows(&entries, 1.0, &l).len(), 6);
    }
}
