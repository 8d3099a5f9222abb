//! The window rules on hand-made joint states: dwell, speed threshold, speed span,
//! gaps, and the standard error of a window's mean.

use nalgebra::Vector3;
use urdfcal::data::import::{import, ImportError, ImportOptions, JointStates, TrackerSamples};

/// One joint sampled at `t` with values `q`.
fn states(t: &[f64], q: &[f64]) -> JointStates {
    JointStates {
        file: "js".into(),
        joint_names: vec!["a".into()],
        t: t.to_vec(),
        q: q.to_vec(),
        messages: t.len(),
        skipped: 0,
        receive_times: false,
        topic: None,
    }
}

fn tracker(t: &[f64], p: &[[f64; 3]]) -> TrackerSamples {
    TrackerSamples {
        file: "tr".into(),
        t: t.to_vec(),
        p: p.iter().map(|v| Vector3::from(*v)).collect(),
        lines: (2..t.len() + 2).collect(),
        ignored_columns: vec![],
    }
}

/// 100 Hz from 0 to `end` (inclusive).
fn grid(end: f64) -> Vec<f64> {
    (0..=(end * 100.0).round() as usize)
        .map(|k| k as f64 * 0.01)
        .collect()
}

fn dense_tracker(end: f64) -> TrackerSamples {
    let t: Vec<f64> = (0..(end * 20.0) as usize)
        .map(|k| 0.025 + k as f64 * 0.05)
        .collect();
    let p: Vec<[f64; 3]> = t.iter().map(|&t| [0.5, 0.1 * t, 0.0]).collect();
    tracker(&t, &p)
}

#[test]
fn a_hold_of_the_dwell_is_a_window_and_a_shorter_one_is_not() {
    // Holds at 0 for [0, 1.2], a ramp of 1 rad/s to 0.3 until 1.5, hold to 2.3 (0.8 s),
    // ramp to 0.6 until 2.6, hold to 4.0.
    let t = grid(4.0);
    let q: Vec<f64> = t
        .iter()
        .map(|&t| match t {
            t if t <= 1.2 => 0.0,
            t if t <= 1.5 => t - 1.2,
            t if t <= 2.3 => 0.3,
            t if t <= 2.6 => 0.3 + (t - 2.3),
            _ => 0.6,
        })
        .collect();
    let imp = import(
        &states(&t, &q),
        &dense_tracker(4.0),
        &ImportOptions::default(),
    )
    .unwrap();
    assert_eq!(imp.windows.len(), 2, "{:?}", imp.windows);
    let w = &imp.windows[0];
    // Sample k is still while q(k + 0.1 s) = q(k): up to 1.1 s.
    assert!(
        (w.start - 0.0).abs() < 1e-12 && (w.end - 1.1).abs() < 1e-9,
        "{w:?}"
    );
    assert_eq!(w.q, vec![0.0]);
    let w = &imp.windows[1];
    // The last hold: the samples have a span ahead until 3.9 s.
    assert!(
        (w.start - 2.6).abs() < 1e-9 && (w.end - 3.9).abs() < 1e-9,
        "{w:?}"
    );
    assert!((w.q[0] - 0.6).abs() < 1e-12);
    // The 0.8 s hold becomes a window with a shorter dwell.
    let o = ImportOptions {
        dwell: 0.6,
        ..Default::default()
    };
    assert_eq!(
        import(&states(&t, &q), &dense_tracker(4.0), &o)
            .unwrap()
            .windows
            .len(),
        3
    );
}

#[test]
fn speed_threshold_and_encoder_steps() {
    // A drift of 0.005 rad/s is still, 0.02 rad/s is not.
    let t = grid(3.0);
    let slow: Vec<f64> = t.iter().map(|&t| 0.005 * t).collect();
    let fast: Vec<f64> = t.iter().map(|&t| 0.02 * t).collect();
    let tr = dense_tracker(3.0);
    let o = ImportOptions::default();
    assert_eq!(
        import(&states(&t, &slow), &tr, &o).unwrap().windows.len(),
        1
    );
    let e = import(&states(&t, &fast), &tr, &o).unwrap_err();
    assert!(matches!(e, ImportError::Unusable { .. }), "{e}");
    assert!(e.to_string().contains("no stationary window"), "{e}");
    // Encoder steps of 3.8e-4 rad between two messages 10 ms apart (0.038 rad/s over
    // that step) do not count as motion: the speed is measured over 0.1 s.
    let steps: Vec<f64> = (0..t.len())
        .map(|k| if k % 7 == 3 { 3.8e-4 } else { 0.0 })
        .collect();
    let imp = import(&states(&t, &steps), &tr, &o).unwrap();
    assert_eq!(imp.windows.len(), 1);
    // With a span of 10 ms they would.
    let o = ImportOptions {
        speed_span: 0.01,
        ..Default::default()
    };
    assert!(import(&states(&t, &steps), &tr, &o).is_err());
}

#[test]
fn a_gap_between_messages_ends_a_window() {
    // Still throughout, but no message between 1.5 s and 2.5 s: two windows, and the
    // joint may have moved during the gap.
    let t: Vec<f64> = grid(4.0)
        .into_iter()
        .filter(|&t| !(t > 1.5 && t < 2.5))
        .collect();
    let q: Vec<f64> = t.iter().map(|&t| if t < 2.0 { 0.0 } else { 1.0 }).collect();
    let imp = import(&states(&t, &q), &dense_tracker(4.0), &Default::default()).unwrap();
    assert_eq!(imp.windows.len(), 2);
    assert!(imp.windows[0].end < 1.5 && imp.windows[1].start >= 2.5);
    assert_eq!((imp.windows[0].q[0], imp.windows[1].q[0]), (0.0, 1.0));
}

#[test]
fn sigma_is_the_standard_error_of_the_mean() {
    let t = grid(2.0);
    let q = vec![0.0; t.len()];
    // Three samples: x = 1, 2, 6 (mean 3, s² = 7, s/√3 = 1.5275...); y spread less.
    let tr = tracker(
        &[0.5, 0.6, 0.7],
        &[[1.0, 0.0, 0.0], [2.0, 0.1, 0.0], [6.0, 0.2, 0.0]],
    );
    let imp = import(&states(&t, &q), &tr, &Default::default()).unwrap();
    assert!((imp.poses.measured()[0] - Vector3::new(3.0, 0.1, 0.0)).norm() < 1e-15);
    let expected = (7.0f64 / 3.0).sqrt();
    assert!((imp.poses.sigma().unwrap()[0] - expected).abs() < 1e-15);
    // One sample: no standard error, no pose; refused with the reason.
    let one = tracker(&[0.5], &[[1.0, 0.0, 0.0]]);
    let e = import(&states(&t, &q), &one, &Default::default()).unwrap_err();
    assert!(e.to_string().contains("2 or more tracker samples"), "{e}");
    // A tracker offset moves the samples into or out of the window.
    let late = tracker(&[10.5, 10.6], &[[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
    assert!(import(&states(&t, &q), &late, &Default::default()).is_err());
    let o = ImportOptions {
        time_offset: -10.0,
        ..Default::default()
    };
    assert_eq!(import(&states(&t, &q), &late, &o).unwrap().poses.len(), 1);
}

#[test]
fn bad_options_are_refused() {
    let t = grid(2.0);
    let q = vec![0.0; t.len()];
    for o in [
        ImportOptions {
            dwell: 0.0,
            ..Default::default()
        },
        ImportOptions {
            max_joint_speed: f64::NAN,
            ..Default::default()
        },
        ImportOptions {
            time_offset: f64::INFINITY,
            ..Default::default()
        },
    ] {
        assert!(
            import(&states(&t, &q), &dense_tracker(2.0), &o).is_err(),
            "{o:?}"
        );
    }
}
