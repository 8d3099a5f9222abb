//! Import of a recorded campaign: joint states from ROS and tracker samples, turned
//! into one pose per stationary window (`urdfcal import`).
//!
//! **Inputs.** Joint states ([`JointStates`]) come from
//!
//! * a CSV of `rostopic echo -p /robot/joint_states` (columns `%time` and
//!   `field.header.stamp` in integer nanoseconds, `field.name0..`, `field.position0..`;
//!   velocity and effort columns are not read);
//! * an MCAP file or a ROS 2 bag folder (its `metadata.yaml` and the `.mcap` files it
//!   lists), whose `sensor_msgs/msg/JointState` messages are CDR ([`cdr`]). A sqlite
//!   (`.db3`) bag is refused with the `ros2 bag convert` hint.
//!
//! Each message's names are matched to the chain's joints by the mapping rules of
//! [`super::mapping`] (`--joint-map joint=name`, `--couple joint=a+b`, where the "file
//! columns" are the names in the messages); joints not in the chain (grippers, the other
//! arm, the head) are ignored. A message that names none of the chain's joints is
//! skipped (counted); one that names some of them but not all, or lacks their
//! positions, is an error naming the message. A sample's time is `header.stamp`, or the
//! receive time (`%time`, the MCAP log time) when some message of the file has a zero
//! stamp. Samples are sorted by time.
//!
//! Tracker samples ([`TrackerSamples`], [`tracker`]) are a CSV with a time column
//! (seconds) and `x,y,z` (metres, or millimetres with [`LengthUnit::Mm`]). The tracker's
//! time plus [`ImportOptions::time_offset`] is the joint states' time.
//!
//! **Windows** ([`windows`]). The robot stops at each pose. The speed of a joint at
//! sample `k` is `|q(m) − q(k)| / (t(m) − t(k))`, with `m` the first sample at least
//! [`ImportOptions::speed_span`] later (to 0.1 %, for the rounding of epoch times); sample `k` is *still* when every chain joint's
//! speed is below [`ImportOptions::max_joint_speed`] (rad/s, m/s for prismatic joints),
//! and it is not still when no such `m` exists (the end of the recording) or when the
//! span contains a gap between messages longer than [`ImportOptions::max_gap`]. A window
//! is a run of consecutive still samples, without such a gap, lasting (first to last
//! sample) at least [`ImportOptions::dwell`].
//!
//! **Poses.** Each window gives the mean of its joint values and the mean `p̄` of the
//! tracker samples whose time lies in `[first, last]` of the window; `sigma` is the
//! standard error of that mean, `max over x,y,z of s/√n` (`s` the sample standard
//! deviation, `n − 1` in its denominator). A window with fewer than
//! [`ImportOptions::min_samples`] tracker samples gives no pose and is reported
//! ([`Imported::windows`]), as are the tracker samples outside every window
//! ([`Imported::outside`]). Nothing usable (no window, or no window with tracker
//! samples) is an [`ImportError::Unusable`] that gives the reasons.

pub mod cdr;
mod csv_states;
mod mcap_states;
pub mod tracker;
pub mod windows;

use super::mapping::{JointSource, ReadOptions};
use super::DataError;
pub use super::LengthUnit;
pub use tracker::TrackerSamples;
pub use windows::{import, ImportOptions, Imported, Window};

/// Everything that can be wrong with the files of an import.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ImportError {
    /// A CSV file (joint states or tracker) is wrong: a missing column, a bad cell, ...
    #[error(transparent)]
    Data(#[from] DataError),
    /// One message (a bag's message or a CSV row) cannot be used.
    #[error("{location}: {message}{}", super::hint_suffix(.hint))]
    Message {
        /// The file.
        file: String,
        /// The file and the message: `js.csv:12` or `bag_0.mcap: message 5 of
        /// /robot/joint_states (log time 1766361600.1 s)`.
        location: String,
        /// What is wrong.
        message: String,
        /// How to fix it, when known.
        hint: Option<String>,
    },
    /// A bag or MCAP file as a whole cannot be read (not MCAP, a sqlite bag, no
    /// joint-state topic, ...).
    #[error("{file}: {message}{}", super::hint_suffix(.hint))]
    Bag {
        /// The file or folder.
        file: String,
        /// What is wrong.
        message: String,
        /// How to fix it, when known.
        hint: Option<String>,
    },
    /// Nothing can be imported: the reasons, and what to try.
    #[error("nothing to import: {}{}", .reasons.join("; "), super::hint_suffix(.hint))]
    Unusable {
        /// Why each kind of pose is missing.
        reasons: Vec<String>,
        /// What to try.
        hint: Option<String>,
    },
}

/// Joint-state samples of the chain's joints, sorted by time.
#[derive(Debug, Clone, PartialEq)]
pub struct JointStates {
    /// The file (or bag folder) they come from, for messages.
    pub file: String,
    /// The chain's joints, in chain order (the column order of `q`).
    pub joint_names: Vec<String>,
    /// Sample times (seconds, the joint states' clock), non-decreasing.
    pub t: Vec<f64>,
    /// Joint values, row-major: sample `k` is `q[k * dof .. (k + 1) * dof]` (SI).
    pub q: Vec<f64>,
    /// Messages read (those used plus those skipped).
    pub messages: usize,
    /// Messages skipped because they name none of the chain's joints.
    pub skipped: usize,
    /// Whether the times are receive times (`%time`, MCAP log time) because some
    /// message has a zero `header.stamp`.
    pub receive_times: bool,
    /// The topic read (bags), when known.
    pub topic: Option<String>,
}

impl JointStates {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Number of joints per sample.
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// Joint values of sample `k`.
    pub fn joints(&self, k: usize) -> &[f64] {
        let n = self.dof();
        &self.q[k * n..(k + 1) * n]
    }

    /// Reads joint states from `path`: a ROS 2 bag folder, an MCAP file (by its magic
    /// bytes), or else a `rostopic echo -p` CSV file. `topic` chooses the topic of a
    /// bag with several joint-state topics.
    pub fn from_path(
        path: &std::path::Path,
        joint_names: &[&str],
        opts: &ReadOptions,
        topic: Option<&str>,
    ) -> Result<JointStates, ImportError> {
        let file = path.display().to_string();
        if path.is_dir() {
            return mcap_states::read_bag_folder(path, joint_names, opts, topic);
        }
        if path.extension().is_some_and(|e| e == "db3") {
            return Err(mcap_states::sqlite_refusal(&file));
        }
        let bytes = std::fs::read(path).map_err(|e| DataError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        if bytes.starts_with(mcap::MAGIC) {
            Self::read_mcap(&bytes, &file, joint_names, opts, topic)
        } else if bytes.starts_with(b"SQLite format 3\0") {
            Err(mcap_states::sqlite_refusal(&file))
        } else {
            Self::read_csv(bytes, &file, joint_names, opts)
        }
    }

    /// Reads the `sensor_msgs/msg/JointState` messages of an MCAP file's bytes.
    pub fn read_mcap(
        bytes: &[u8],
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
        topic: Option<&str>,
    ) -> Result<JointStates, ImportError> {
        let map = NameMap::new(file, joint_names, opts)?;
        let mut s = Samples::new(file, joint_names);
        mcap_states::read_into(&mut s, &map, bytes, file, topic)?;
        s.finish(&map.sources())
    }

    /// Reads a `rostopic echo -p` CSV file's bytes.
    pub fn read_csv(
        bytes: Vec<u8>,
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<JointStates, ImportError> {
        csv_states::read(bytes, file, joint_names, opts)
    }
}

/// What a message's names give for the chain's joints.
#[derive(Debug, PartialEq)]
pub(crate) enum Mapped {
    /// Every chain joint's value was appended.
    All,
    /// The message names none of the chain's joints (nothing appended).
    None,
    /// Some are named, these are not (nothing appended).
    Missing(Vec<String>),
}

/// The chain's joints as sums of message names ([`super::mapping`]).
pub(crate) struct NameMap {
    /// Per chain joint: its name, its `(sign, message name)` terms and the factor to SI.
    joints: Vec<(String, Terms, f64)>,
}

/// `(sign, message name)` terms of a joint's value.
type Terms = Vec<(f64, String)>;

impl NameMap {
    pub(crate) fn new(
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<NameMap, DataError> {
        opts.check_joints(file, joint_names)?;
        let joints = joint_names
            .iter()
            .map(|&j| {
                let terms = match opts.joint_source(j) {
                    JointSource::Column(c) => vec![(1.0, c.to_string())],
                    JointSource::Sum(t) => t.to_vec(),
                };
                (j.to_string(), terms, opts.joint_scale(j))
            })
            .collect();
        Ok(NameMap { joints })
    }

    /// Appends the chain's joint values to `out` from a message's `names` and the
    /// position of name `k` (`position(k)`, which may fail: a missing or bad value).
    pub(crate) fn map<E>(
        &self,
        names: &[&str],
        mut position: impl FnMut(usize) -> Result<f64, E>,
        out: &mut Vec<f64>,
    ) -> Result<Mapped, E> {
        let start = out.len();
        let mut missing = Vec::new();
        let mut found = 0;
        for (joint, terms, scale) in &self.joints {
            let mut v = 0.0;
            let mut ok = true;
            for (sign, name) in terms {
                match names.iter().position(|n| n == name) {
                    Some(k) => {
                        found += 1;
                        v += sign * position(k)?;
                    }
                    None => ok = false,
                }
            }
            if ok {
                out.push(v * scale);
            } else {
                missing.push(joint.clone());
            }
        }
        if missing.is_empty() {
            return Ok(Mapped::All);
        }
        out.truncate(start);
        Ok(if found == 0 {
            Mapped::None
        } else {
            Mapped::Missing(missing)
        })
    }

    /// The message names the chain's joints are read from (for hints).
    pub(crate) fn sources(&self) -> Vec<&str> {
        self.joints
            .iter()
            .flat_map(|(_, t, _)| t.iter().map(|(_, n)| n.as_str()))
            .collect()
    }
}

/// Samples collected in file order, then sorted by time ([`Samples::finish`]).
pub(crate) struct Samples {
    pub file: String,
    pub joint_names: Vec<String>,
    pub stamp: Vec<f64>,
    pub receive: Vec<f64>,
    pub any_zero_stamp: bool,
    pub q: Vec<f64>,
    pub messages: usize,
    pub skipped: usize,
    pub topic: Option<String>,
    /// A few names seen in skipped messages (for the hint when nothing matches).
    pub seen_names: Vec<String>,
}

impl Samples {
    pub(crate) fn new(file: &str, joint_names: &[&str]) -> Samples {
        Samples {
            file: file.to_string(),
            joint_names: joint_names.iter().map(|s| s.to_string()).collect(),
            stamp: vec![],
            receive: vec![],
            any_zero_stamp: false,
            q: vec![],
            messages: 0,
            skipped: 0,
            topic: None,
            seen_names: vec![],
        }
    }

    /// Notes the names of a skipped message (at most 20 distinct ones are kept).
    pub(crate) fn saw(&mut self, names: &[&str]) {
        for n in names {
            if self.seen_names.len() < 20 && !self.seen_names.iter().any(|s| s == n) {
                self.seen_names.push(n.to_string());
            }
        }
    }

    /// The samples sorted by time (stamps, or receive times when a stamp is zero);
    /// no sample at all is an error naming what the messages held.
    pub(crate) fn finish(self, sources: &[&str]) -> Result<JointStates, ImportError> {
        if self.stamp.is_empty() {
            let what = if self.messages == 0 {
                "no joint-state message".to_string()
            } else {
                format!(
                    "none of its {} joint-state messages names a joint of the chain ({}); \
                     they name {}",
                    self.messages,
                    sources.join(", "),
                    self.seen_names.join(", ")
                )
            };
            return Err(ImportError::Bag {
                file: self.file,
                message: what,
                hint: (self.messages > 0).then(|| {
                    "map the chain's joints to the recorded names with --joint-map \
                     urdf_joint=recorded_name,..., or choose the chain with --base/--tip"
                        .to_string()
                }),
            });
        }
        let receive_times = self.any_zero_stamp;
        let times = if receive_times {
            self.receive
        } else {
            self.stamp
        };
        let dof = self.joint_names.len();
        let mut order: Vec<usize> = (0..times.len()).collect();
        order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
        let t = order.iter().map(|&k| times[k]).collect();
        let q = order
            .iter()
            .flat_map(|&k| self.q[k * dof..(k + 1) * dof].iter().copied())
            .collect();
        Ok(JointStates {
            file: self.file,
            joint_names: self.joint_names,
            t,
            q,
            messages: self.messages,
            skipped: self.skipped,
            receive_times,
            topic: self.topic,
        })
    }
}

/// Seconds from integer nanoseconds, exact to the f64 nearest.
pub(crate) fn seconds_from_ns(ns: i128) -> f64 {
    let s = ns.div_euclid(1_000_000_000);
    let r = ns.rem_euclid(1_000_000_000);
    s as f64 + r as f64 * 1e-9
}

/// A time in seconds as messages show it: to the millisecond, trailing zeros dropped
/// (`1766361600.1`; an epoch time keeps its digits, unlike [`crate::show::fmt_num`]).
pub fn fmt_seconds(t: f64) -> String {
    if !t.is_finite() || t.abs() >= 1e15 {
        return crate::show::fmt_num(t);
    }
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}
