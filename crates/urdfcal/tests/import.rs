//! `urdfcal::data::import` on the committed recordings of
//! `scripts/make_import_fixtures.py` (a ROS 2 bag, a `rostopic echo -p` CSV and two
//! tracker files of one schedule of 24 poses), and on hand-made files.
//!
//! Independent references: the schedule's joint values and its true tool points
//! (`expected.csv`, forward kinematics in numpy), the bag's CDR as the Python
//! `mcap-ros2-support` package wrote it, and the window means and standard errors
//! recomputed here from the tracker file's rows with the schedule's window times.

#[path = "import/bad_files.rs"]
mod bad_files;
#[path = "import/fixtures.rs"]
mod fixtures;
#[path = "import/rules.rs"]
mod rules;

use fixtures::*;
use urdfcal::data::import::{import, ImportError, ImportOptions, JointStates};
use urdfcal::data::LengthUnit;

#[test]
fn bag_folder_gives_the_schedule() {
    let js = bag();
    assert_eq!(js.topic.as_deref(), Some("/robot/joint_states"));
    // 602 arm messages and one gripper-only message every second (60).
    assert_eq!((js.len(), js.skipped, js.messages), (602, 60, 662));
    assert!(!js.receive_times);
    let tracker = tracker("tracker.csv", LengthUnit::M);
    let imp = import(&js, &tracker, &ImportOptions::default()).unwrap();
    let expected = expected();
    assert_eq!(imp.windows.len(), expected.len());
    let rows = tracker_rows("tracker.csv");
    let mut poses = 0;
    for (w, e) in imp.windows.iter().zip(&expected) {
        assert!(
            (w.start - e.start).abs() < 1e-6 && (w.end - e.end).abs() < 1e-6,
            "pose {}",
            e.pose
        );
        assert_eq!(w.tracker_samples, e.tracker_samples, "pose {}", e.pose);
        for (a, b) in w.q.iter().zip(&e.q) {
            assert!((a - b).abs() < 1e-12, "pose {}: {a} vs {b}", e.pose);
        }
        // The mean and standard error, recomputed from the file's rows.
        let inside: Vec<[f64; 3]> = rows
            .iter()
            .filter(|(t, _)| *t >= e.start - 1e-6 && *t <= e.end + 1e-6)
            .map(|(_, p)| *p)
            .collect();
        assert_eq!(inside.len(), e.tracker_samples);
        match w.pose {
            None => assert_eq!(e.tracker_samples, 0, "pose {}", e.pose),
            Some(i) => {
                assert_eq!(i, poses);
                poses += 1;
                let n = inside.len() as f64;
                let mut sem: f64 = 0.0;
                for k in 0..3 {
                    let mean = inside.iter().map(|p| p[k]).sum::<f64>() / n;
                    let var = inside.iter().map(|p| (p[k] - mean).powi(2)).sum::<f64>() / (n - 1.0);
                    let se = (var / n).sqrt();
                    sem = sem.max(se);
                    let got = imp.poses.measured()[i][k];
                    assert!((got - mean).abs() < 1e-12, "pose {} axis {k}", e.pose);
                    // Against the truth: the noise is N(0, 0.05 mm), within 4.5 standard errors.
                    assert!(
                        (got - e.truth[k]).abs() < 4.5 * se,
                        "pose {} axis {k}",
                        e.pose
                    );
                }
                let sigma = imp.poses.sigma().unwrap()[i];
                assert!((sigma - sem).abs() < 1e-15, "pose {}", e.pose);
                // σ/√n = 0.05 mm / √14 ≈ 13 µm; the estimate is within a factor 2.
                let nominal = 5e-5 / n.sqrt();
                assert!(
                    sigma > 0.5 * nominal && sigma < 2.0 * nominal,
                    "pose {}: {sigma}",
                    e.pose
                );
                assert_eq!(imp.poses.joints(i), w.q.as_slice());
            }
        }
    }
    assert_eq!(poses, 23);
    assert_eq!(imp.poses.len(), 23);
}

#[test]
fn window_without_tracker_samples_is_reported() {
    let imp = import(
        &bag(),
        &tracker("tracker.csv", LengthUnit::M),
        &ImportOptions::default(),
    )
    .unwrap();
    let empty: Vec<usize> = imp
        .windows
        .iter()
        .enumerate()
        .filter(|(_, w)| w.pose.is_none())
        .map(|(k, _)| k)
        .collect();
    assert_eq!(empty, [5]);
    assert_eq!(imp.windows[5].tracker_samples, 0);
    // Outside: everything not in a window, of which those before the first joint state
    // (at 1766361600 s) and after the last (60.1 s later).
    let rows = tracker_rows("tracker.csv");
    let inside: usize = imp.windows.iter().map(|w| w.tracker_samples).sum();
    assert_eq!(imp.outside.len(), rows.len() - inside);
    let before = rows.iter().filter(|(t, _)| *t < 1766361600.0).count();
    let after = rows.iter().filter(|(t, _)| *t > 1766361660.1).count();
    assert_eq!((before, after), (5, 6));
    assert_eq!(imp.outside_recording, (before, after));
}

#[test]
fn mcap_file_reads_as_the_bag_folder() {
    let path = data("bag/bag_0.mcap");
    let names = chain_names();
    let js = JointStates::from_path(&path, &names, &Default::default(), None).unwrap();
    let folder = bag();
    assert_eq!((&js.t, &js.q), (&folder.t, &folder.q));
}

#[test]
fn time_offset_and_millimetres_give_the_true_points() {
    let expected = expected();
    let tr = tracker("tracker_mm.csv", LengthUnit::Mm);
    let o = ImportOptions {
        time_offset: 1766361590.0,
        ..Default::default()
    };
    let imp = import(&bag(), &tr, &o).unwrap();
    assert_eq!(imp.poses.len(), 23);
    for (w, e) in imp.windows.iter().zip(&expected) {
        let Some(i) = w.pose else { continue };
        let p = imp.poses.measured()[i];
        for k in 0..3 {
            // Noise-free, written to 1e-7 mm.
            assert!(
                (p[k] - e.truth[k]).abs() < 1e-9,
                "pose {}: {} vs {}",
                e.pose,
                p[k],
                e.truth[k]
            );
        }
        assert!(imp.poses.sigma().unwrap()[i] < 1e-9);
    }
    // Without the offset no sample falls in a window: refused, with the hint.
    let e = import(&bag(), &tr, &ImportOptions::default()).unwrap_err();
    let ImportError::Unusable { reasons, hint } = &e else {
        panic!("{e}")
    };
    assert!(reasons[0].contains("none of the 597 samples"), "{e}");
    let hint = hint.as_deref().unwrap();
    assert!(
        hint.contains("--time-offset") && hint.contains("1766361590.463"),
        "{hint}"
    );
}

#[test]
fn rostopic_csv_matches_the_bag() {
    let names = chain_names();
    let csv = JointStates::from_path(&data("joint_states.csv"), &names, &Default::default(), None)
        .unwrap();
    let folder = bag();
    assert_eq!(csv.len(), 114);
    assert_eq!((csv.skipped, csv.receive_times), (0, false));
    for k in 0..csv.len() {
        assert!((csv.t[k] - folder.t[k]).abs() < 1e-6);
        for (a, b) in csv.joints(k).iter().zip(folder.joints(k)) {
            assert!((a - b).abs() < 1e-11, "sample {k}");
        }
    }
    let imp = import(
        &csv,
        &tracker("tracker.csv", LengthUnit::M),
        &Default::default(),
    )
    .unwrap();
    // Poses 0..3; the recording ends 0.8 s into the dwell of pose 4: no window there.
    assert_eq!(imp.windows.len(), 4);
    let expected = expected();
    for (w, e) in imp.windows.iter().zip(&expected) {
        assert!((w.start - e.start).abs() < 1e-6 && (w.end - e.end).abs() < 1e-6);
        for (a, b) in w.q.iter().zip(&e.q) {
            assert!((a - b).abs() < 1e-12);
        }
    }
    let after = tracker_rows("tracker.csv")
        .iter()
        .filter(|(t, _)| *t > csv.t[csv.len() - 1])
        .count();
    assert_eq!(imp.outside_recording.1, after);
}
