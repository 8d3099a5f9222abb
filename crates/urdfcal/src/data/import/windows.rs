//! Stationary windows and the poses they give (the rules are in [`super`]).

use super::{fmt_seconds, ImportError, JointStates, TrackerSamples};
use crate::data::PoseSet;
use crate::show::fmt_num;
use nalgebra::Vector3;

/// How windows are found and turned into poses.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// Shortest window, seconds (first to last still sample). Default 1.
    pub dwell: f64,
    /// A joint is still below this speed, rad/s (m/s for prismatic joints). Default 0.01.
    pub max_joint_speed: f64,
    /// Speeds are measured over at least this time, seconds, so that encoder steps
    /// between two close messages do not count as motion. Default 0.1.
    pub speed_span: f64,
    /// A longer gap between two messages ends a window, seconds. Default 0.5.
    pub max_gap: f64,
    /// Added to the tracker's times to put them on the joint states' clock, seconds.
    /// Default 0.
    pub time_offset: f64,
    /// Fewest tracker samples in a window for a pose (the standard error needs two).
    /// Default 2.
    pub min_samples: usize,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            dwell: 1.0,
            max_joint_speed: 0.01,
            speed_span: 0.1,
            max_gap: 0.5,
            time_offset: 0.0,
            min_samples: 2,
        }
    }
}

/// One stationary window.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Time of its first and last joint-state sample (the joint states' clock).
    pub start: f64,
    /// See [`Window::start`].
    pub end: f64,
    /// Joint-state samples in it.
    pub samples: usize,
    /// The mean joint values (chain order).
    pub q: Vec<f64>,
    /// Tracker samples in it.
    pub tracker_samples: usize,
    /// The mean tracker point, with at least one sample.
    pub mean: Option<Vector3<f64>>,
    /// The standard error of the mean (largest axis), with at least two samples.
    pub sigma: Option<f64>,
    /// The index of its pose in [`Imported::poses`], when it gave one.
    pub pose: Option<usize>,
}

/// The result of an import.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// One pose per window with enough tracker samples, in time order, with `sigma`.
    pub poses: PoseSet,
    /// Every window, in time order.
    pub windows: Vec<Window>,
    /// Times of the tracker samples outside every window (joint states' clock).
    pub outside: Vec<f64>,
    /// Of those, how many are before the first and after the last joint state.
    pub outside_recording: (usize, usize),
    /// The longest run of still samples (seconds), for messages.
    pub longest_still: f64,
}

/// A sample counts as [`ImportOptions::speed_span`] later when it is at least this
/// fraction of the span later.
const SPAN_TOLERANCE: f64 = 0.999;

/// Marks each sample still or not ([`super`]'s rule).
fn still_samples(js: &JointStates, o: &ImportOptions) -> Vec<bool> {
    let n = js.len();
    let t = &js.t;
    // gaps_before[k]: number of long gaps between samples 0..k.
    let mut gaps_before = vec![0usize; n];
    for k in 1..n {
        gaps_before[k] = gaps_before[k - 1] + usize::from(t[k] - t[k - 1] > o.max_gap);
    }
    let mut still = vec![false; n];
    let mut m = 0;
    for k in 0..n {
        m = m.max(k + 1);
        // 0.1 % below the span: times of a regular 10 Hz stream on an epoch clock
        // differ by 0.1 s only to about 2e-7 s.
        while m < n && t[m] - t[k] < o.speed_span * SPAN_TOLERANCE {
            m += 1;
        }
        if m >= n || gaps_before[m] != gaps_before[k] {
            continue;
        }
        let dt = t[m] - t[k];
        still[k] = js
            .joints(k)
            .iter()
            .zip(js.joints(m))
            .all(|(a, b)| (b - a).abs() < o.max_joint_speed * dt);
    }
    still
}

/// `(first, last)` sample of every run of still samples without a long gap.
fn runs(js: &JointStates, still: &[bool], o: &ImportOptions) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for (k, &is_still) in still.iter().enumerate() {
        let joined = k > 0 && js.t[k] - js.t[k - 1] <= o.max_gap;
        if let Some(s) = start {
            if !(is_still && joined) {
                out.push((s, k - 1));
                start = None;
            }
        }
        if start.is_none() && is_still {
            start = Some(k);
        }
    }
    if let Some(s) = start {
        out.push((s, still.len() - 1));
    }
    out
}

fn check_options(o: &ImportOptions) -> Result<(), ImportError> {
    let bad = |what: &str, v: f64| ImportError::Unusable {
        reasons: vec![format!(
            "{what} must be a positive number, got {}",
            fmt_num(v)
        )],
        hint: None,
    };
    for (what, v) in [
        ("the dwell", o.dwell),
        ("the joint speed threshold", o.max_joint_speed),
        ("the speed span", o.speed_span),
        ("the longest gap", o.max_gap),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(what, v));
        }
    }
    if !o.time_offset.is_finite() {
        return Err(bad("the time offset", o.time_offset));
    }
    Ok(())
}

/// Finds the stationary windows of `js` and averages them and the tracker samples
/// into poses (see [`super`] for the rules).
pub fn import(
    js: &JointStates,
    tracker: &TrackerSamples,
    o: &ImportOptions,
) -> Result<Imported, ImportError> {
    check_options(o)?;
    let dof = js.dof();
    let still = still_samples(js, o);
    let all_runs = runs(js, &still, o);
    let longest_still = all_runs
        .iter()
        .map(|&(a, b)| js.t[b] - js.t[a])
        .fold(0.0, f64::max);
    let tt: Vec<f64> = tracker.t.iter().map(|t| t + o.time_offset).collect();
    let mut in_window = vec![false; tt.len()];
    let mut windows = Vec::new();
    for &(a, b) in all_runs
        .iter()
        .filter(|&&(a, b)| js.t[b] - js.t[a] >= o.dwell)
    {
        let (start, end) = (js.t[a], js.t[b]);
        let mut q = vec![0.0; dof];
        for k in a..=b {
            for (s, v) in q.iter_mut().zip(js.joints(k)) {
                *s += v;
            }
        }
        let samples = b - a + 1;
        q.iter_mut().for_each(|s| *s /= samples as f64);
        let lo = tt.partition_point(|&t| t < start);
        let hi = tt.partition_point(|&t| t <= end);
        in_window[lo..hi].iter_mut().for_each(|f| *f = true);
        let pts = &tracker.p[lo..hi];
        let n = pts.len();
        let mean = (n > 0).then(|| pts.iter().sum::<Vector3<f64>>() / n as f64);
        let sigma = match mean {
            Some(m) if n >= 2 => {
                let var = pts
                    .iter()
                    .map(|p| (p - m).component_mul(&(p - m)))
                    .sum::<Vector3<f64>>()
                    / (n - 1) as f64;
                Some((var / n as f64).map(f64::sqrt).max())
            }
            _ => None,
        };
        windows.push(Window {
            start,
            end,
            samples,
            q,
            tracker_samples: n,
            mean,
            sigma,
            pose: None,
        });
    }
    let outside: Vec<f64> = tt
        .iter()
        .zip(&in_window)
        .filter(|(_, w)| !**w)
        .map(|(t, _)| *t)
        .collect();
    let (first, last) = match (js.t.first(), js.t.last()) {
        (Some(&f), Some(&l)) => (f, l),
        _ => (0.0, 0.0),
    };
    let outside_recording = (
        outside.iter().filter(|&&t| t < first).count(),
        outside.iter().filter(|&&t| t > last).count(),
    );
    let min = o.min_samples.max(2);
    let mut q = Vec::new();
    let mut measured = Vec::new();
    let mut sigma = Vec::new();
    for w in windows.iter_mut() {
        if w.tracker_samples >= min {
            w.pose = Some(measured.len());
            q.extend_from_slice(&w.q);
            measured.push(w.mean.expect("samples"));
            sigma.push(w.sigma.expect("two samples"));
        }
    }
    if measured.is_empty() {
        return Err(unusable(js, tracker, o, &windows, &tt, longest_still, min));
    }
    let mut poses = PoseSet::unmeasured(&js.file, js.joint_names.clone(), q);
    poses.measured = measured;
    poses.sigma = Some(sigma);
    Ok(Imported {
        poses,
        windows,
        outside,
        outside_recording,
        longest_still,
    })
}

/// Why no pose came out, and what to try.
fn unusable(
    js: &JointStates,
    tracker: &TrackerSamples,
    o: &ImportOptions,
    windows: &[Window],
    tt: &[f64],
    longest_still: f64,
    min: usize,
) -> ImportError {
    let span = |v: &[f64]| match (v.first(), v.last()) {
        (Some(a), Some(b)) => format!("{} to {} s", fmt_seconds(*a), fmt_seconds(*b)),
        _ => "none".into(),
    };
    if windows.is_empty() {
        return ImportError::Unusable {
            reasons: vec![format!(
                "{}: no stationary window: the longest time with every chain joint slower \
                 than {} rad/s is {} s, shorter than the dwell of {} s ({} samples from {})",
                js.file,
                fmt_num(o.max_joint_speed),
                fmt_num(longest_still),
                fmt_num(o.dwell),
                js.len(),
                span(&js.t)
            )],
            hint: Some("lower --dwell or raise --max-joint-speed if the robot did stop".into()),
        };
    }
    let with: usize = windows.iter().map(|w| w.tracker_samples).sum();
    if with == 0 {
        let offset = js.t[0] - tracker.t[0];
        return ImportError::Unusable {
            reasons: vec![format!(
                "none of the {} samples of {} (times {}, after the time offset) falls in one \
                 of the {} stationary windows of {} (times {})",
                tt.len(),
                tracker.file,
                span(tt),
                windows.len(),
                js.file,
                span(&[windows[0].start, windows[windows.len() - 1].end])
            )],
            hint: Some(format!(
                "the tracker's times must be on the joint states' clock: --time-offset S adds \
                 S seconds to them (the first samples of the two files are {} s apart)",
                fmt_seconds(offset)
            )),
        };
    }
    ImportError::Unusable {
        reasons: vec![format!(
            "no stationary window has {min} or more tracker samples (the {} windows have \
             {with} in all)",
            windows.len()
        )],
        hint: Some("a pose needs two tracker samples for its standard error: record longer dwells or sample the tracker faster".into()),
    }
}
