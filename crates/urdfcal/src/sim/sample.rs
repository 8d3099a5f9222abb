//! Drawing poses and sweeps of a (true) robot.

use super::{SimError, SimOptions};
use crate::data::{PoseSet, Sweep, SweepSet};
use crate::model::{Chain, Kinematics, Motion};
use nalgebra::{Isometry3, Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

fn gauss3(rng: &mut ChaCha8Rng, sigma: f64) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    for k in 0..3 {
        let z: f64 = StandardNormal.sample(rng);
        v[k] = sigma * z;
    }
    v
}

/// The sampling interval of each joint: its limits, or [−π, π] for a joint without.
pub fn joint_ranges(chain: &Chain) -> Vec<(f64, f64)> {
    chain
        .joints
        .iter()
        .map(|j| match (j.limit, j.continuous) {
            (Some(l), false) if l.upper > l.lower => (l.lower, l.upper),
            _ => (-std::f64::consts::PI, std::f64::consts::PI),
        })
        .collect()
}

/// One joint vector drawn uniformly within the joint ranges.
pub fn uniform_joints(ranges: &[(f64, f64)], rng: &mut impl RngExt, out: &mut Vec<f64>) {
    out.clear();
    for &(lo, hi) in ranges {
        out.push(rng.random_range(lo..hi));
    }
}

/// `n` poses of the true robot `truth`, uniform within the limits, measured with
/// noise σ per axis (metres). Written with `sigma` (when σ > 0) and the noise-free
/// `x_true, y_true, z_true`.
pub fn sample_poses(
    chain: &Chain,
    truth: &Kinematics,
    n: usize,
    sigma: f64,
    seed: u64,
    stream: u64,
    file: &str,
) -> PoseSet {
    sample_poses_within(
        chain,
        truth,
        &joint_ranges(chain),
        n,
        sigma,
        seed,
        stream,
        file,
    )
}

/// As [`sample_poses`], uniform within `ranges` (one `(lower, upper)` per joint, e.g.
/// part of [`joint_ranges`]: a data set that covers only some of the joint space).
#[allow(clippy::too_many_arguments)]
pub fn sample_poses_within(
    chain: &Chain,
    truth: &Kinematics,
    ranges: &[(f64, f64)],
    n: usize,
    sigma: f64,
    seed: u64,
    stream: u64,
    file: &str,
) -> PoseSet {
    let mut r = rng(seed, stream);
    let dof = chain.dof();
    let mut set = empty_poses(chain, file, n, (sigma > 0.0).then(|| vec![sigma; n]));
    let mut q = Vec::with_capacity(dof);
    for _ in 0..n {
        uniform_joints(ranges, &mut r, &mut q);
        let p = truth.tool_position(&q);
        set.q.extend_from_slice(&q);
        set.measured.push(p + gauss3(&mut r, sigma));
        if let Some(t) = set.truth.as_mut() {
            t.push(p);
        }
    }
    set
}

/// Sweeps of every revolute joint of the true robot (prismatic joints are skipped: a
/// line defines no plane).
pub fn sample_sweeps(
    chain: &Chain,
    truth: &Kinematics,
    opts: &SimOptions,
) -> Result<SweepSet, SimError> {
    let mut r = rng(opts.seed, 3);
    let dof = chain.dof();
    let mut frames: Vec<Isometry3<f64>> = Vec::new();
    let mut sweeps = Vec::new();
    let mut line = 2;
    for st in sweep_starts(chain, opts)? {
        let (j, mut q) = (st.joint, st.rest);
        let mut s = empty_sweep(&chain.joints[j].name, opts.sweep_points, dof);
        for k in 0..opts.sweep_points {
            q[j] = st.first + k as f64 * opts.sweep_step_rad;
            truth.world_from_links(&q, &mut frames);
            let p = frames[st.child] * st.reflector
                + gauss3(&mut r, opts.tracker_noise_m)
                + gauss3(&mut r, opts.flex_noise_m);
            push_point(&mut s, &q, j, p, &mut line);
        }
        sweeps.push(s);
    }
    Ok(sweep_set(chain, sweeps))
}

/// An empty simulated poses set of `file` with room for `n` poses of `chain`'s joints
/// (with the truth; lines 2, 3, ...) and the given σ column.
pub(super) fn empty_poses(chain: &Chain, file: &str, n: usize, sigma: Option<Vec<f64>>) -> PoseSet {
    PoseSet {
        file: file.to_string(),
        joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        q: Vec::with_capacity(n * chain.dof()),
        measured: Vec::with_capacity(n),
        sigma,
        truth: Some(Vec::with_capacity(n)),
        lines: (2..n + 2).collect(),
        ignored_columns: vec![],
        extra: Default::default(),
    }
}

/// Where the sweep of one revolute joint starts (see [`sweep_starts`]).
pub(super) struct SweepStart {
    /// The joint's index in the chain.
    pub joint: usize,
    /// Its first angle (rad): the sweep is centred on 0 as far as the range allows.
    pub first: f64,
    /// The joint's child link (index into the link frames).
    pub child: usize,
    /// The reflector in the child frame ([`reflector`]).
    pub reflector: Point3<f64>,
    /// The other joints' values: 0 clamped into each range.
    pub rest: Vec<f64>,
}

/// The sweeps of every revolute joint (prismatic joints are skipped: a line defines no
/// plane) in chain order: `opts.sweep_points` angles `opts.sweep_step_rad` apart,
/// centred on 0 within the joint's range; an error names a joint whose range is
/// shorter than that.
pub(super) fn sweep_starts(chain: &Chain, opts: &SimOptions) -> Result<Vec<SweepStart>, SimError> {
    let ranges = joint_ranges(chain);
    let half = 0.5 * (opts.sweep_points.saturating_sub(1)) as f64 * opts.sweep_step_rad;
    let mut out = Vec::new();
    for (j, cj) in chain.joints.iter().enumerate() {
        if cj.motion != Motion::Revolute {
            continue;
        }
        let (lo, hi) = ranges[j];
        if hi - lo < 2.0 * half {
            return Err(SimError::Invalid(format!(
                "joint '{}': its range [{lo}, {hi}] is shorter than the sweep ({} points at {} rad)",
                cj.name, opts.sweep_points, opts.sweep_step_rad
            )));
        }
        let centre = 0f64.clamp(lo + half, hi - half);
        out.push(SweepStart {
            joint: j,
            first: centre - half,
            child: chain.child_link(j),
            reflector: reflector(&cj.axis.into_inner(), opts.reflector_radius_m),
            rest: ranges.iter().map(|&(lo, hi)| 0f64.clamp(lo, hi)).collect(),
        });
    }
    Ok(out)
}

/// The reflector of a sweep: `radius` off the joint's `axis` (and 50 mm along it), in
/// the child frame.
pub(super) fn reflector(axis: &Vector3<f64>, radius: f64) -> Point3<f64> {
    let a = axis;
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = (helper - a * a.dot(&helper)).normalize();
    Point3::from(u * radius + a * 0.05)
}

/// An empty sweep of joint `name` with room for `points` configurations of `dof` joints.
pub(super) fn empty_sweep(name: &str, points: usize, dof: usize) -> Sweep {
    Sweep {
        joint: name.to_string(),
        target: None,
        q: Vec::with_capacity(points * dof),
        angles: Vec::with_capacity(points),
        points: Vec::with_capacity(points),
        lines: Vec::with_capacity(points),
    }
}

/// Appends one point `p` of a sweep of joint `j` at the recorded joints `q`, on file
/// line `*line` (then advanced).
pub(super) fn push_point(s: &mut Sweep, q: &[f64], j: usize, p: Point3<f64>, line: &mut usize) {
    s.q.extend_from_slice(q);
    s.angles.push(q[j]);
    s.points.push(p);
    s.lines.push(*line);
    *line += 1;
}

/// The sweeps of `chain` as the set `sweeps.csv` holds.
pub(super) fn sweep_set(chain: &Chain, sweeps: Vec<Sweep>) -> SweepSet {
    SweepSet {
        file: "sweeps.csv".into(),
        joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        sweeps,
        ignored_columns: vec![],
    }
}
