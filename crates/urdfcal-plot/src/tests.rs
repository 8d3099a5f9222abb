//! Whole-chart tests: the SVG parses as XML, holds the expected elements, places data
//! where the ticks say, and survives bad input. One example of each chart is written
//! to `target/plot-examples/` for looking at.

use super::*;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use roxmltree::{Document, Node};

pub(super) fn parse(svg: &str) -> Document<'_> {
    Document::parse(svg).unwrap_or_else(|e| panic!("SVG does not parse: {e}\n{svg}"))
}

pub(super) fn with_class<'a, 'i>(
    doc: &'a Document<'i>,
    tag: &str,
    class: &str,
) -> Vec<Node<'a, 'i>> {
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute("class") == Some(class))
        .collect()
}

pub(super) fn texts(doc: &Document, class: &str) -> Vec<String> {
    with_class(doc, "text", class)
        .iter()
        .map(|n| n.text().unwrap_or("").to_owned())
        .collect()
}

fn attr(n: &Node, name: &str) -> f64 {
    n.attribute(name)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("attribute {name} missing or not a number"))
}

/// Pixel row of the horizontal grid line at the y tick labelled `label`.
fn grid_y(doc: &Document, label: &str) -> f64 {
    let labels = with_class(doc, "text", "tick-label");
    let l = labels
        .iter()
        .find(|n| {
            n.attribute("text-anchor") == Some("end")
                && n.text().and_then(|t| t.parse::<f64>().ok()) == label.parse::<f64>().ok()
        })
        .unwrap_or_else(|| panic!("no y tick {label}"));
    // Tick label baseline is 0.35 font below the tick.
    let y = attr(l, "y") - 0.35 * attr(l, "font-size");
    let best = with_class(doc, "line", "grid-line")
        .iter()
        .filter(|g| attr(g, "y1") == attr(g, "y2"))
        .map(|g| attr(g, "y1"))
        .min_by(|a, b| (a - y).abs().total_cmp(&(b - y).abs()))
        .unwrap_or(f64::NAN);
    assert!(
        (best - y).abs() < 0.02,
        "grid line for {label} at {best}, label at {y}"
    );
    best
}

/// Pixel row of value `v`, interpolated between the grid lines of the lowest and
/// highest y ticks.
fn y_of(doc: &Document, v: f64) -> f64 {
    let ticks: Vec<f64> = with_class(doc, "text", "tick-label")
        .iter()
        .filter(|n| n.attribute("text-anchor") == Some("end"))
        .filter_map(|n| n.text().and_then(|t| t.parse().ok()))
        .collect();
    let (lo, hi) = (ticks[0], ticks[ticks.len() - 1]);
    let (ylo, yhi) = (grid_y(doc, &lo.to_string()), grid_y(doc, &hi.to_string()));
    ylo + (v - lo) / (hi - lo) * (yhi - ylo)
}

fn polyline_points(n: &Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split(' ')
        .filter(|s| !s.is_empty())
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap_or(("nan", "nan"));
            (x.parse().unwrap_or(f64::NAN), y.parse().unwrap_or(f64::NAN))
        })
        .collect()
}

/// Every number in every attribute has at most two decimals, and none is NaN/inf.
pub(super) fn assert_compact_numbers(svg: &str) {
    let doc = parse(svg);
    for n in doc.descendants().filter(|n| n.is_element()) {
        for a in n.attributes() {
            if matches!(
                a.name(),
                "class" | "font-family" | "fill" | "stroke" | "id" | "clip-path"
            ) {
                continue;
            }
            let v = a.value();
            assert!(!v.contains("NaN") && !v.contains("inf"), "{}={v}", a.name());
            for tok in v.split(|c: char| !(c.is_ascii_digit() || c == '.')) {
                if let Some((_, dec)) = tok.split_once('.') {
                    assert!(
                        dec.len() <= 2,
                        "{}=\"{v}\" has a long number {tok}",
                        a.name()
                    );
                }
            }
        }
    }
}

pub(super) fn noise(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

// ---------------------------------------------------------------- line charts

#[test]
fn line_chart_has_one_polyline_per_series_and_a_legend_entry_each() {
    let c = LineChart::new("three series")
        .x_label("step")
        .y_label("value [mm]")
        .series(Series::new("a", (0..20).map(|i| (i as f64, i as f64))))
        .series(Series::new("b", (0..20).map(|i| (i as f64, 2.0 * i as f64))).markers(true))
        .series(Series::new(
            "c",
            (0..20).map(|i| (i as f64, 30.0 - i as f64)),
        ));
    let svg = c.to_svg();
    let doc = parse(&svg);
    let root = doc.root_element();
    assert_eq!(root.attribute("width"), Some("800"));
    assert_eq!(root.attribute("height"), Some("450"));
    assert_eq!(with_class(&doc, "polyline", "series").len(), 3);
    assert_eq!(with_class(&doc, "path", "markers").len(), 1);
    assert_eq!(texts(&doc, "legend-label"), ["a", "b", "c"]);
    assert_eq!(texts(&doc, "title"), ["three series"]);
    assert_eq!(texts(&doc, "axis-title"), ["step", "value [mm]"]);
    // Distinct colours from the palette.
    let colors: Vec<_> = with_class(&doc, "polyline", "series")
        .iter()
        .map(|n| n.attribute("stroke").unwrap_or("").to_owned())
        .collect();
    assert_eq!(colors, [palette(0), palette(1), palette(2)]);
    // y: data 0..38 -> nice ticks with step 5 or 10, all labels integers.
    let ticks = texts(&doc, "tick-label");
    assert!(ticks.iter().all(|t| t.parse::<i64>().is_ok()), "{ticks:?}");
    assert_compact_numbers(&svg);
}

#[test]
fn data_land_on_the_pixels_of_their_ticks() {
    // y values 0, 10, 20 must sit exactly on the grid lines labelled 0, 10, 20.
    let c = LineChart::new("")
        .series(Series::new("s", [(0.0, 0.0), (1.0, 10.0), (2.0, 20.0)]))
        .y_range(AxisRange::Fixed(0.0, 20.0));
    let svg = c.to_svg();
    let doc = parse(&svg);
    let pts = polyline_points(&with_class(&doc, "polyline", "series")[0]);
    assert_eq!(pts.len(), 3);
    for (p, label) in pts.iter().zip(["0", "10", "20"]) {
        assert!(
            (p.1 - grid_y(&doc, label)).abs() < 0.02,
            "{p:?} vs tick {label}"
        );
    }
    // x is tight: first and last points on the axis ends, the middle one halfway.
    assert!((pts[1].0 - 0.5 * (pts[0].0 + pts[2].0)).abs() < 0.02);
}

#[test]
fn title_with_markup_characters_is_escaped() {
    let title = r#"<b>& "quoted" 'x' </svg>"#;
    let svg = LineChart::new(title)
        .x_label("a < b")
        .series(Series::new("s&t", [(0.0, 1.0), (1.0, 2.0)]))
        .reference(RefLine::new(1.5, "<ref>"))
        .to_svg();
    let doc = parse(&svg);
    assert_eq!(texts(&doc, "title"), [title]);
    assert_eq!(texts(&doc, "axis-title"), ["a < b"]);
    assert_eq!(texts(&doc, "legend-label"), ["s&t"]);
    assert_eq!(texts(&doc, "ref-label"), ["<ref>"]);
    // Hostile colours cannot break out of the attribute either.
    let svg = LineChart::new("")
        .series(Series::new("s", [(0.0, 1.0), (1.0, 2.0)]).color(r#"red" onload="x"#))
        .to_svg();
    let doc = parse(&svg);
    let s = &with_class(&doc, "polyline", "series")[0];
    assert_eq!(s.attribute("stroke"), Some(r#"red" onload="x"#));
    assert_eq!(s.attribute("onload"), None);
}

#[test]
fn nan_points_are_skipped_and_break_the_line() {
    let pts = vec![
        (0.0, 1.0),
        (1.0, 2.0),
        (2.0, f64::NAN),
        (3.0, 3.0),
        (4.0, 2.5),
        (f64::INFINITY, 1.0),
        (6.0, 1.0),
    ];
    let svg = LineChart::new("gaps")
        .series(Series::new("s", pts))
        .to_svg();
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    let doc = parse(&svg);
    let lines = with_class(&doc, "polyline", "series");
    let lens: Vec<_> = lines.iter().map(|n| polyline_points(n).len()).collect();
    assert_eq!(lens, [2, 2]);
    // The lone last point is drawn as a dot so it does not vanish.
    assert_eq!(with_class(&doc, "path", "lone-points").len(), 1);
    assert_compact_numbers(&svg);
}

#[test]
fn empty_charts_draw_axes_and_say_no_data() {
    for svg in [
        LineChart::new("empty").to_svg(),
        LineChart::new("empty series")
            .series(Series::new("s", Vec::new()))
            .series(Series::new("nan", [(f64::NAN, f64::NAN)]))
            .to_svg(),
        PoseErrorChart::new("no poses").to_svg(),
        PoseErrorChart::new("no poses")
            .series("before", &[])
            .to_svg(),
        BoxChart::new("no methods").to_svg(),
        BoxChart::new("nan only")
            .add("m", "g", &[f64::NAN])
            .to_svg(),
    ] {
        let doc = parse(&svg);
        assert_eq!(texts(&doc, "no-data"), ["no data"], "{svg}");
        assert_eq!(with_class(&doc, "line", "axis").len(), 2);
        assert!(with_class(&doc, "polyline", "series").is_empty());
        assert_compact_numbers(&svg);
    }
    let svg = SmallMultiples::new("none", Vec::new()).to_svg();
    assert_eq!(texts(&parse(&svg), "no-data"), ["no data"]);
}

#[test]
fn a_single_point_and_equal_values_get_a_range_around_them() {
    let svg = LineChart::new("one")
        .series(Series::new("s", [(3.0, 7.0)]))
        .to_svg();
    let doc = parse(&svg);
    assert!(with_class(&doc, "polyline", "series").is_empty());
    assert_eq!(with_class(&doc, "path", "lone-points").len(), 1);
    assert!(texts(&doc, "tick-label").len() >= 4);

    let svg = LineChart::new("flat")
        .series(Series::new("s", (0..10).map(|i| (i as f64, 5.0))))
        .to_svg();
    let doc = parse(&svg);
    let y_labels: Vec<f64> = with_class(&doc, "text", "tick-label")
        .iter()
        .filter(|n| n.attribute("text-anchor") == Some("end"))
        .map(|n| n.text().unwrap_or("").parse().unwrap_or(f64::NAN))
        .collect();
    assert!(y_labels.len() >= 2);
    assert!(y_labels.iter().any(|&v| v < 5.0) && y_labels.iter().any(|&v| v > 5.0));
    // The flat line sits strictly inside the plot, on the grid line of its value.
    let pts = polyline_points(&with_class(&doc, "polyline", "series")[0]);
    assert!((pts[0].1 - grid_y(&doc, "5")).abs() < 0.02, "{y_labels:?}");
}

#[test]
fn small_magnitudes_get_decimal_labels_and_huge_ones_exponents() {
    let svg = LineChart::new("")
        .series(Series::new("s", [(0.0, 0.0012), (1.0, 0.0031)]))
        .to_svg();
    let ys: Vec<String> = with_class(&parse(&svg), "text", "tick-label")
        .iter()
        .filter(|n| n.attribute("text-anchor") == Some("end"))
        .map(|n| n.text().unwrap_or("").to_owned())
        .collect();
    assert!(
        ys.iter().all(|t| t.starts_with("0.00") && t.len() == 6),
        "{ys:?}"
    );
    let svg = LineChart::new("")
        .series(Series::new("s", [(0.0, 0.0), (1.0, 4.2e9)]))
        .to_svg();
    let ys = texts(&parse(&svg), "tick-label");
    assert!(ys.iter().any(|t| t.contains("e9")), "{ys:?}");
    assert!(ys.iter().all(|t| t.len() <= 5), "{ys:?}");
}

#[test]
fn extreme_values_give_no_nan_or_infinite_text() {
    for pts in [
        vec![(0.0, -1e308), (1.0, 1e308)],
        vec![(0.0, f64::MAX), (1.0, f64::MAX)],
        vec![(-1e300, 1.0), (1e300, 2.0)],
        vec![(0.0, 1e-300), (1.0, 2e-300)],
    ] {
        let svg = LineChart::new("").series(Series::new("s", pts)).to_svg();
        let doc = parse(&svg);
        for t in doc.descendants().filter_map(|n| n.text()) {
            assert!(!t.contains("NaN") && !t.contains("inf"), "{t}");
        }
        assert_compact_numbers(&svg);
    }
}

#[test]
fn fixed_ranges_clip_and_skip_markers_outside() {
    let svg = LineChart::new("")
        .series(Series::new("s", (0..10).map(|i| (i as f64, i as f64))).markers(true))
        .x_range(AxisRange::Fixed(2.0, 5.0))
        .y_range(AxisRange::Fixed(0.0, 4.0))
        .to_svg();
    let doc = parse(&svg);
    let g = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("series-group"))
        .expect("series group");
    let clip = g.attribute("clip-path").unwrap_or("");
    let id = clip.trim_start_matches("url(#").trim_end_matches(')');
    assert!(doc
        .descendants()
        .any(|n| n.has_tag_name("clipPath") && n.attribute("id") == Some(id)));
    // Only x = 2, 3, 4 are inside both ranges: three markers (three "M" moves).
    let d = with_class(&doc, "path", "markers")[0]
        .attribute("d")
        .unwrap_or("");
    assert_eq!(d.matches('M').count(), 3);
}

#[test]
fn legend_moves_away_from_the_data() {
    // A diagonal through the top-right (and bottom-left) corner: the legend must sit
    // in one of the two free corners and cover no part of the line.
    let svg = LineChart::new("")
        .series(Series::new("diagonal", [(0.0, 0.0), (100.0, 100.0)]))
        .y_range(AxisRange::Fixed(0.0, 100.0))
        .to_svg();
    let doc = parse(&svg);
    let r = with_class(&doc, "rect", "legend-box")[0];
    let (x, y, w, h) = (
        attr(&r, "x"),
        attr(&r, "y"),
        attr(&r, "width"),
        attr(&r, "height"),
    );
    let pts = polyline_points(&with_class(&doc, "polyline", "series")[0]);
    let (a, b) = (pts[0], pts[1]);
    for k in 0..=1000 {
        let t = k as f64 / 1000.0;
        let (px, py) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        assert!(
            !(px >= x && px <= x + w && py >= y && py <= y + h),
            "legend [{x}, {}] x [{y}, {}] covers the line at ({px}, {py})",
            x + w,
            y + h
        );
    }
}

#[test]
fn tiny_and_nonfinite_sizes_are_raised_to_the_minimum() {
    for (w, h) in [(0.0, 0.0), (f64::NAN, -5.0), (10.0, 1e9)] {
        let svg = LineChart::new("t")
            .size(w, h)
            .series(Series::new("s", [(0.0, 1.0), (1.0, 2.0)]))
            .to_svg();
        let doc = parse(&svg);
        assert!(attr(&doc.root_element(), "width") >= 160.0);
        assert!(attr(&doc.root_element(), "height") >= 120.0);
    }
}

// ---------------------------------------------------------------- pose errors

#[test]
fn pose_error_chart_draws_series_markers_and_reference_lines() {
    let before: Vec<f64> = (0..30).map(|i| 10.0 + (i % 7) as f64).collect();
    let after: Vec<f64> = (0..30).map(|i| 2.0 + 0.1 * (i % 5) as f64).collect();
    let c = PoseErrorChart::new("pose errors")
        .series("before", &before)
        .series("after", &after)
        .noise_floor(1.6)
        .means(true)
        .reference(RefLine::new(4.0, "threshold"));
    let svg = c.to_svg();
    let doc = parse(&svg);
    assert_eq!(with_class(&doc, "polyline", "series").len(), 2);
    assert_eq!(with_class(&doc, "path", "markers").len(), 2);
    assert_eq!(with_class(&doc, "line", "ref-line").len(), 4);
    // Noise floor and means are listed in the legend, the plain reference on its line.
    assert_eq!(texts(&doc, "ref-label"), ["threshold"]);
    assert_eq!(
        texts(&doc, "legend-label"),
        [
            "before",
            "after",
            "mean before 12.83 mm",
            "mean after 2.20 mm",
            "noise floor 1.60 mm"
        ]
    );
    // The mean line of "after" is drawn in its colour at 2.2 mm.
    let mean_after = with_class(&doc, "line", "ref-line")
        .into_iter()
        .find(|n| n.attribute("stroke") == Some(palette(1)))
        .expect("mean line in the series colour");
    assert!((attr(&mean_after, "y1") - y_of(&doc, 2.2)).abs() < 0.02);
    // The y axis starts at 0; the x ticks are integer pose indices, pose 1 at the
    // left end (range 0.5 ... 30.5).
    let ticks = texts(&doc, "tick-label");
    assert!(ticks.contains(&"0".to_owned()));
    assert!(ticks.iter().all(|t| t.parse::<i64>().is_ok()), "{ticks:?}");
    let pts = polyline_points(&with_class(&doc, "polyline", "series")[0]);
    assert_eq!(pts.len(), 30);
    let dx = pts[1].0 - pts[0].0;
    let axis_left = with_class(&doc, "line", "axis")
        .iter()
        .map(|n| attr(n, "x1"))
        .fold(f64::INFINITY, f64::min);
    assert!((pts[0].0 - axis_left - 0.5 * dx).abs() < 0.02);
    assert_compact_numbers(&svg);
}

#[test]
fn reference_labels_of_nearby_lines_do_not_overlap() {
    let svg = LineChart::new("")
        .series(Series::new("s", (0..10).map(|i| (i as f64, i as f64))))
        .reference(RefLine::new(1.6, "noise floor"))
        .reference(RefLine::new(2.1, "mean a"))
        .reference(RefLine::new(2.2, "mean b"))
        .reference(RefLine::new(9.0, "top"))
        .to_svg();
    let doc = parse(&svg);
    let labels = with_class(&doc, "text", "ref-label");
    assert_eq!(labels.len(), 4);
    let font = attr(&labels[0], "font-size");
    for side in ["start", "end"] {
        let mut ys: Vec<f64> = labels
            .iter()
            .filter(|n| n.attribute("text-anchor") == Some(side))
            .map(|n| attr(n, "y"))
            .collect();
        ys.sort_by(f64::total_cmp);
        for w in ys.windows(2) {
            assert!(w[1] - w[0] >= font, "ref labels overlap: {ys:?}");
        }
    }
    // Labels are drawn after (over) the data.
    let order: Vec<_> = doc
        .descendants()
        .filter_map(|n| n.attribute("class"))
        .filter(|c| *c == "series" || *c == "ref-label")
        .collect();
    assert_eq!(order.first(), Some(&"series"));
}

#[test]
fn legend_goes_above_the_plot_when_every_corner_is_full() {
    // Noise filling the whole plot area.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<(f64, f64)> = (0..400).map(|i| (i as f64, noise(&mut rng))).collect();
    let svg = LineChart::new("noise")
        .series(Series::new("noise", pts))
        .y_range(AxisRange::Fixed(-1.5, 1.5))
        .to_svg();
    let doc = parse(&svg);
    assert!(with_class(&doc, "rect", "legend-box").is_empty());
    let label = with_class(&doc, "text", "legend-label")[0];
    let title = with_class(&doc, "text", "title")[0];
    let top_grid = with_class(&doc, "line", "grid-line")
        .iter()
        .filter(|g| attr(g, "y1") == attr(g, "y2"))
        .map(|g| attr(g, "y1"))
        .fold(f64::INFINITY, f64::min);
    assert!(attr(&label, "y") > attr(&title, "y") && attr(&label, "y") < top_grid);
}

// ---------------------------------------------------------------- box charts

#[test]
fn quantiles_match_the_type_7_definition() {
    assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.25), 1.75);
    assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.5);
    assert_eq!(quantile(&[5.0], 0.9), 5.0);
    assert!(quantile(&[], 0.5).is_nan());
    let v: Vec<f64> = (1..=100).map(f64::from).collect();
    let s = Summary::of(&v).expect("non-empty");
    // NumPy: np.percentile(np.arange(1, 101), [5, 25, 50, 75, 95]).
    assert!((s.p5 - 5.95).abs() < 1e-12);
    assert!((s.q1 - 25.75).abs() < 1e-12);
    assert!((s.median - 50.5).abs() < 1e-12);
    assert!((s.q3 - 75.25).abs() < 1e-12);
    assert!((s.p95 - 95.05).abs() < 1e-12);
    assert_eq!((s.min, s.max, s.mean, s.n), (1.0, 100.0, 50.5, 100));
    let s = Summary::of(&[f64::NAN, 3.0, 1.0]).expect("finite values remain");
    assert_eq!((s.n, s.median), (2, 2.0));
    assert!(Summary::of(&[f64::NAN]).is_none());
}

#[test]
fn box_chart_elements_sit_on_their_quantiles() {
    let samples: Vec<f64> = (0..=40).map(f64::from).collect(); // q1 10, median 20, q3 30
    let svg = BoxChart::new("methods")
        .y_label("error [mm]")
        .add("A", "validation", &samples)
        .add(
            "B",
            "validation",
            &samples.iter().map(|v| v * 0.5).collect::<Vec<_>>(),
        )
        .add("C", "validation", &[1.0, 2.0])
        .y_range(AxisRange::Fixed(0.0, 40.0))
        .to_svg();
    let doc = parse(&svg);
    let boxes = with_class(&doc, "rect", "box");
    assert_eq!(boxes.len(), 3);
    assert_eq!(with_class(&doc, "line", "median").len(), 3);
    assert_eq!(with_class(&doc, "path", "mean").len(), 3);
    assert_eq!(with_class(&doc, "path", "extreme").len(), 3);
    // Two whiskers per box, each a stem and a cap.
    assert_eq!(with_class(&doc, "line", "whisker").len(), 12);
    let b = boxes[0];
    assert!((attr(&b, "y") - grid_y(&doc, "30")).abs() < 0.02);
    assert!((attr(&b, "y") + attr(&b, "height") - grid_y(&doc, "10")).abs() < 0.02);
    let m = with_class(&doc, "line", "median")[0];
    assert!((attr(&m, "y1") - grid_y(&doc, "20")).abs() < 0.02);
    // One group: colours by category; the legend is the glyph key.
    let colors: Vec<_> = boxes
        .iter()
        .map(|n| n.attribute("fill").unwrap_or(""))
        .collect();
    assert_eq!(colors, [palette(0), palette(1), palette(2)]);
    assert_eq!(
        texts(&doc, "legend-label"),
        ["median", "25–75 %", "5–95 %", "mean", "min, max"]
    );
    let cats: Vec<_> = texts(&doc, "tick-label")
        .into_iter()
        .filter(|t| t.len() == 1 && t.chars().all(|c| c.is_ascii_uppercase()))
        .collect();
    assert_eq!(cats, ["A", "B", "C"]);
    assert_compact_numbers(&svg);
}

#[test]
fn mean_max_bars_with_groups_from_a_published_table() {
    // Paper Table 6 style: mean and max only.
    let svg = BoxChart::new("Table 6")
        .style(BoxStyle::MeanMax)
        .add_summary("axis + KF", "validation", Summary::mean_max(6.26, 14.0))
        .add_summary("LSQ", "validation", Summary::mean_max(13.43, 30.0))
        .add_summary("EKF", "validation", Summary::mean_max(16.11, 60.18))
        .add_summary(
            "EKF",
            "identification",
            Summary::mean_max(f64::NAN, f64::NAN),
        )
        .to_svg();
    let doc = parse(&svg);
    assert_eq!(with_class(&doc, "rect", "bar").len(), 3);
    assert_eq!(with_class(&doc, "line", "whisker").len(), 6);
    assert!(with_class(&doc, "rect", "box").is_empty());
    assert_eq!(
        texts(&doc, "legend-label"),
        ["validation", "identification", "mean", "max"]
    );
    // Max 60.18 fits: the top tick is at least that.
    let top: f64 = texts(&doc, "tick-label")
        .iter()
        .filter_map(|t| t.parse().ok())
        .fold(0.0, f64::max);
    assert!(top >= 60.18, "top tick {top}");
}

#[test]
fn plain_bars_have_no_whiskers_and_a_legend_of_groups_only() {
    // One value per joint and group (a plane fit's RMS): bar heights follow the values.
    let svg = BoxChart::new("plane fits")
        .style(BoxStyle::Bar)
        .add_summary("s0", "fit rms", Summary::mean_max(0.02, f64::NAN))
        .add_summary("s0", "circle rms", Summary::mean_max(0.04, f64::NAN))
        .add_summary("e1", "fit rms", Summary::mean_max(0.01, f64::NAN))
        .to_svg();
    let doc = parse(&svg);
    let bars = with_class(&doc, "rect", "bar");
    assert_eq!(bars.len(), 3);
    assert!(with_class(&doc, "line", "whisker").is_empty());
    assert_eq!(texts(&doc, "legend-label"), ["fit rms", "circle rms"]);
    let h: Vec<f64> = bars
        .iter()
        .map(|b| b.attribute("height").unwrap().parse().unwrap())
        .collect();
    // Heights are proportional to the values from a zero baseline (2 decimals).
    assert!((h[1] / h[0] - 2.0).abs() < 0.02, "{h:?}");
    assert!((h[0] / h[2] - 2.0).abs() < 0.02, "{h:?}");
}

#[test]
fn long_category_labels_are_rotated() {
    let mut c = BoxChart::new("rotated").size(400.0, 300.0);
    for i in 0..8 {
        c.push(
            &format!("a rather long method name {i}"),
            "",
            &[1.0, 2.0, 3.0],
        );
    }
    let svg = c.to_svg();
    let doc = parse(&svg);
    let rotated = with_class(&doc, "text", "tick-label")
        .iter()
        .filter(|n| {
            n.attribute("transform")
                .is_some_and(|t| t.starts_with("rotate(-35"))
        })
        .count();
    assert_eq!(rotated, 8);
}

// ---------------------------------------------------------------- small multiples

pub(super) fn kalman_like_panels(n: usize) -> Vec<Panel> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    (0..n)
        .map(|p| {
            let truth = 3.0 * noise(&mut rng);
            let start = truth + 2.0 * noise(&mut rng);
            let tau = 5.0 + 3.0 * p as f64;
            let pts: Vec<(f64, f64)> = (0..=150)
                .map(|k| {
                    let k = k as f64;
                    let decay = (-k / tau).exp();
                    (
                        k,
                        truth + (start - truth) * decay + 0.05 * decay.sqrt() * noise(&mut rng),
                    )
                })
                .collect();
            LineChart::new(format!(
                "joint {} origin.{} [mm]",
                p / 3,
                ["x", "y", "z"][p % 3]
            ))
            .x_label("filter step")
            .series(Series::new("estimate", pts))
            .reference(RefLine::new(truth, "true").in_legend(true))
        })
        .collect()
}

#[test]
fn small_multiples_lay_out_every_panel_with_one_shared_legend() {
    let panels = kalman_like_panels(17);
    let svg = SmallMultiples::new("Kalman filter estimates", panels.clone())
        .columns(3)
        .to_svg();
    let doc = parse(&svg);
    let groups: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("panel"))
        .collect();
    assert_eq!(groups.len(), 17);
    assert_eq!(with_class(&doc, "polyline", "series").len(), 17);
    assert_eq!(with_class(&doc, "line", "ref-line").len(), 17);
    assert_eq!(texts(&doc, "legend-label"), ["estimate", "true"]);
    assert_eq!(texts(&doc, "title").len(), 18);
    // 6 rows of 220 px plus the header; 3 columns of 330 px.
    let root = doc.root_element();
    assert_eq!(attr(&root, "width"), 990.0);
    let h = attr(&root, "height");
    assert!(h > 6.0 * 220.0 && h < 6.0 * 220.0 + 80.0, "height {h}");
    // Panels 0 and 3 are in the same column, one row apart.
    let t = |n: &Node| n.attribute("transform").unwrap_or("").to_owned();
    let offset = |n: &Node| -> (f64, f64) {
        let t = t(n);
        let inner = t.trim_start_matches("translate(").trim_end_matches(')');
        let (x, y) = inner.split_once(',').unwrap_or(("nan", "nan"));
        (x.parse().unwrap_or(f64::NAN), y.parse().unwrap_or(f64::NAN))
    };
    let (o0, o1, o3, o16) = (
        offset(&groups[0]),
        offset(&groups[1]),
        offset(&groups[3]),
        offset(&groups[16]),
    );
    assert_eq!((o1.0 - o0.0, o1.1 - o0.1), (330.0, 0.0));
    assert_eq!((o3.0 - o0.0, o3.1 - o0.1), (0.0, 220.0));
    assert_eq!((o16.0, o16.1 - o0.1), (330.0, 5.0 * 220.0));
    // Clip-path ids are unique across panels.
    let mut ids: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("clipPath"))
        .filter_map(|n| n.attribute("id"))
        .collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 17);
    // Without the shared legend, every panel has its own.
    let svg = small_multiples(&panels[..4], 2);
    let doc = parse(&svg);
    assert_eq!(with_class(&doc, "rect", "legend-box").len(), 0);
    let svg = SmallMultiples::new("", panels[..4].to_vec())
        .shared_legend(false)
        .to_svg();
    assert_eq!(with_class(&parse(&svg), "rect", "legend-box").len(), 4);
}
