//! urdfcal-plot: the SVG charts of urdfcal's human-facing reports (the `demo` command's
//! figures, and the inline charts of the HTML reports, `urdfcal::export::html`).
//!
//! Every chart is a self-contained SVG document written with the standard library
//! alone: nothing is fetched over the network, no font is embedded or read (text uses
//! the viewer's sans-serif, and its width is estimated from the characters to lay out
//! margins and legends), no scripts. The charts take plain data (`f64` values,
//! `(x, y)` points and strings) and know nothing of robots or of the calibration
//! library.
//!
//! Three charts, each with `to_svg() -> String` (a standalone `<svg>` document, without
//! an XML declaration, so it can also be inlined in an HTML page):
//! * [`LineChart`]: named series of `(x, y)` points as polylines (optionally with
//!   markers) and dashed horizontal [`RefLine`]s, e.g. the Kalman filter's estimate of
//!   a parameter over the filter steps with its true value; [`SmallMultiples`] (or
//!   [`small_multiples`]) lays out one panel per parameter (the paper's Fig. 5);
//! * [`PoseErrorChart`]: error in millimetres per pose index for several models, with
//!   the noise floor and means as reference lines (Fig. 6);
//! * [`BoxChart`]: error distributions per method (box plots, or mean bars with a
//!   whisker to the maximum, as in Table 6), or plain bars of one value per cell
//!   ([`BoxStyle::Bar`], e.g. a plane fit's RMS per joint).
//!
//! Axes take "nice" ticks: steps of 1, 2 or 5 times a power of ten (see
//! [`loose_ticks`]); automatic ranges pad the data by 4 % and end on a tick, or the
//! caller fixes them with [`AxisRange::Fixed`]. A pixel position is the affine map
//! `px = left + (x − lo)/(hi − lo) · (right − left)` (y flipped), and every number in the
//! file is rounded to two decimals. Colours are the colour-blind-safe Okabe–Ito palette
//! ([`OKABE_ITO`]) and series also differ by marker shape. Text is XML-escaped.
//!
//! Bad input never panics: non-finite points are skipped (and break the line), empty
//! charts draw their axes with "no data", equal values get a range around them, sizes
//! below 160×120 are raised.
//!
//! ```
//! use urdfcal_plot::{LineChart, RefLine, Series};
//! let estimate: Vec<(f64, f64)> = (0..=50).map(|k| (k as f64, 2.0 - (-(k as f64) / 8.0).exp())).collect();
//! let svg = LineChart::new("left_s0.origin.x")
//!     .x_label("filter step")
//!     .y_label("estimate [mm]")
//!     .series(Series::new("estimate", estimate))
//!     .reference(RefLine::new(2.0, "true value"))
//!     .to_svg();
//! let doc = roxmltree::Document::parse(&svg).unwrap();
//! let polylines = doc.descendants().filter(|n| n.has_tag_name("polyline")).count();
//! assert_eq!(polylines, 1);
//! assert!(svg.contains(">true value</text>"));
//! ```

#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod boxplot;
mod frame;
mod line;
mod marks;
mod multiples;
mod pose;
mod svg;
mod ticks;

#[cfg(test)]
mod examples_test;
#[cfg(test)]
mod tests;

pub use boxplot::{quantile, BoxChart, BoxStyle, Summary};
pub use line::{LineChart, RefLine, Series, DEFAULT_HEIGHT, DEFAULT_WIDTH};
pub use marks::{palette, Marker, OKABE_ITO};
pub use multiples::{small_multiples, Panel, SmallMultiples};
pub use pose::PoseErrorChart;
pub use svg::{escape_xml, fmt_num};
pub use ticks::{inner_ticks, loose_ticks, nice_step, tick_labels, AxisRange, Ticks};
