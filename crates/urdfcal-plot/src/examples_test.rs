//! Writes one example of each chart to `target/plot-examples/` (not committed) so that
//! they can be looked at in a browser or converted to PNG (`rsvg-convert`); each file
//! is read back and parsed.

use super::tests::{assert_compact_numbers, kalman_like_panels, noise, parse};
use super::*;
use rand::SeedableRng;

fn example_dir() -> std::path::PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    target.join("plot-examples")
}

fn write_example(name: &str, svg: &str) {
    let dir = example_dir();
    std::fs::create_dir_all(&dir).expect("create target/plot-examples");
    std::fs::write(dir.join(name), svg).expect("write example SVG");
}

#[test]
fn write_example_charts() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);

    let panels = kalman_like_panels(17);
    write_example(
        "fig5_small_multiples.svg",
        &SmallMultiples::new(
            "Kalman filter: parameter estimates over the filter steps",
            panels,
        )
        .to_svg(),
    );

    let mut chart = LineChart::new("Kalman filter estimate of left_s0.origin.x")
        .x_label("filter step")
        .y_label("left_s0.origin.x [mm]");
    for (i, tau) in [8.0, 20.0, 45.0].iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..=150)
            .map(|k| {
                let d = (-(k as f64) / tau).exp();
                (
                    k as f64,
                    69.0 + 6.0 * d * (1.0 + 0.2 * i as f64) + 0.1 * noise(&mut rng),
                )
            })
            .collect();
        chart.push_series(Series::new(format!("R = 1e-{} m²", i + 2), pts));
    }
    chart.push_reference(RefLine::new(69.0, "true value 69.00 mm"));
    write_example("line_chart.svg", &chart.to_svg());

    let before: Vec<f64> = (0..150)
        .map(|_| (11.83 + 4.4 * noise(&mut rng)).max(0.5))
        .collect();
    let after: Vec<f64> = (0..150)
        .map(|_| {
            let v: [f64; 3] = [noise(&mut rng), noise(&mut rng), noise(&mut rng)];
            1.0 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
        })
        .collect();
    let svg = PoseErrorChart::new("Position error per validation pose")
        .series("before calibration", &before)
        .series("after calibration", &after)
        // urdfcal's noise floor for σ = 1 mm: 2σ√(2/π).
        .noise_floor(2.0 * (2.0 / std::f64::consts::PI).sqrt())
        .means(true)
        .to_svg();
    assert_compact_numbers(&svg);
    write_example("fig6_pose_errors.svg", &svg);

    let mut boxes = BoxChart::new("Validation error per method")
        .y_label("position error [mm]")
        .x_label("method");
    for (name, scale) in [
        ("axis + KF", 6.3),
        ("least squares", 13.4),
        ("EKF", 16.1),
        ("axis only", 18.5),
    ] {
        for (group, f) in [("identification", 0.9), ("validation", 1.0)] {
            let s: Vec<f64> = (0..150)
                .map(|_| {
                    let v: [f64; 3] = [noise(&mut rng), noise(&mut rng), noise(&mut rng)];
                    f * scale / 1.596 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
                })
                .collect();
            boxes.push(name, group, &s);
        }
    }
    let svg = boxes.to_svg();
    assert_compact_numbers(&svg);
    write_example("table6_boxes.svg", &svg);

    let svg = BoxChart::new("Experiment (paper Table 6): mean and max error")
        .style(BoxStyle::MeanMax)
        .y_label("position error [mm]")
        .add_summary("axis + KF", "", Summary::mean_max(6.26, 14.9))
        .add_summary("least squares", "", Summary::mean_max(13.43, 31.0))
        .add_summary("EKF", "", Summary::mean_max(16.11, 60.18))
        .add_summary("axis only", "", Summary::mean_max(18.46, 40.2))
        .to_svg();
    write_example("table6_mean_max.svg", &svg);

    write_example(
        "empty.svg",
        &LineChart::new("No data <yet> & empty")
            .x_label("x [mm]")
            .y_label("y [mm]")
            .to_svg(),
    );

    let mut rotated = BoxChart::new("Small chart, long method names")
        .size(420.0, 320.0)
        .y_label("error [mm]");
    for i in 0..6 {
        let s: Vec<f64> = (0..50)
            .map(|_| (3.0 + i as f64 + noise(&mut rng)).abs())
            .collect();
        rotated.push(&format!("method variant {i} (tuned)"), "", &s);
    }
    write_example("rotated_labels.svg", &rotated.to_svg());
    write_example(
        "single_point_large_values.svg",
        &LineChart::new("One point at 3.2e7, one series of flat values")
            .size(500.0, 300.0)
            .series(Series::new("single", [(2.0, 3.2e7)]))
            .series(Series::new("flat", (0..5).map(|i| (i as f64, 3.0e7))).markers(true))
            .to_svg(),
    );
    write_example(
        "panels_own_legends.svg",
        &SmallMultiples::new("Own legends", kalman_like_panels(4))
            .columns(2)
            .shared_legend(false)
            .to_svg(),
    );

    for name in [
        "rotated_labels.svg",
        "single_point_large_values.svg",
        "panels_own_legends.svg",
        "fig5_small_multiples.svg",
        "line_chart.svg",
        "fig6_pose_errors.svg",
        "table6_boxes.svg",
        "table6_mean_max.svg",
        "empty.svg",
    ] {
        let text = std::fs::read_to_string(example_dir().join(name)).expect("read back");
        parse(&text);
    }
}
