//! The committed recordings and the schedule they were made from.

use std::path::{Path, PathBuf};
use urdfcal::data::import::{JointStates, TrackerSamples};
use urdfcal::data::LengthUnit;

pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/import")
        .join(name)
}

pub fn chain_names() -> Vec<&'static str> {
    vec![
        "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
    ]
}

pub fn bag() -> JointStates {
    JointStates::from_path(&data("bag"), &chain_names(), &Default::default(), None).unwrap()
}

/// A tracker file.
pub fn tracker(name: &str, unit: LengthUnit) -> TrackerSamples {
    TrackerSamples::from_path(&data(name), unit).unwrap()
}

/// `(time, point)` of every row of a tracker file in metres, read here by splitting.
pub fn tracker_rows(name: &str) -> Vec<(f64, [f64; 3])> {
    let text = std::fs::read_to_string(data(name)).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            (v[0], [v[1], v[2], v[3]])
        })
        .collect()
}

/// One window of the schedule.
pub struct Expected {
    pub pose: usize,
    pub start: f64,
    pub end: f64,
    pub tracker_samples: usize,
    pub q: Vec<f64>,
    pub truth: [f64; 3],
}

pub fn expected() -> Vec<Expected> {
    let text = std::fs::read_to_string(data("expected.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            Expected {
                pose: v[0] as usize,
                start: v[1],
                end: v[2],
                tracker_samples: v[3] as usize,
                q: v[4..11].to_vec(),
                truth: [v[11], v[12], v[13]],
            }
        })
        .collect()
}
