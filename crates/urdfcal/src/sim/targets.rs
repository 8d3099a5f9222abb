//! Simulated measurements of several targets per pose and of the tip orientation.
//!
//! [`sample_multi`] draws `n` joint vectors uniformly within the limits (as
//! [`super::sample_poses`]) and, at each, measures every target of the chain
//! ([`crate::model::targets`]; the single tool point for a chain without targets) with
//! noise σ per axis, and optionally the tip orientation `R_tip · Exp(n)`, `n ~ N(0,
//! σ_rot² I)`. With `missing_every = m > 0`, pose `i` with `i % m == 0` lacks target
//! `i % T` (T targets, T ≥ 2), so a file has gaps. [`with_targets`] gives a simulated
//! robot one tool point per target.

use super::sample::{joint_ranges, uniform_joints};
use super::SimRobot;
use crate::data::{PoseExtra, PoseSet};
use crate::model::{so3, Chain, Kinematics};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Noise and gaps of [`sample_multi`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MultiOptions {
    /// Position noise σ per axis (m).
    pub sigma_m: f64,
    /// Measure the tip orientation with this σ per axis (rad); `None`: positions only.
    pub sigma_rot: Option<f64>,
    /// Every `missing_every`-th pose lacks one target (0: none missing).
    pub missing_every: usize,
}

fn gauss3(rng: &mut ChaCha8Rng, sigma: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| {
        let z: f64 = StandardNormal.sample(rng);
        sigma * z
    })
}

/// `n` poses of the true robot `truth`, each with a row per target (module docs).
#[allow(clippy::too_many_arguments)]
pub fn sample_multi(
    chain: &Chain,
    truth: &Kinematics,
    n: usize,
    opts: &MultiOptions,
    seed: u64,
    stream: u64,
    file: &str,
) -> PoseSet {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    let ranges = joint_ranges(chain);
    let names: Vec<String> = chain.joint_names().iter().map(|s| s.to_string()).collect();
    let t = chain.targets().len().max(1);
    let (mut q_all, mut measured, mut true_p) = (Vec::new(), Vec::new(), Vec::new());
    let (mut target, mut pose, mut orient, mut srot) = (vec![], vec![], vec![], vec![]);
    let mut q = Vec::new();
    for i in 0..n {
        uniform_joints(&ranges, &mut r, &mut q);
        let tip = truth.world_from_tip_matrix(&q).rotation.into_inner();
        for k in 0..t {
            if t > 1 && opts.missing_every > 0 && i % opts.missing_every == 0 && k == i % t {
                continue;
            }
            let p = truth.target_position(&q, k);
            q_all.extend_from_slice(&q);
            measured.push(p + gauss3(&mut r, opts.sigma_m));
            true_p.push(p);
            if !chain.targets().is_empty() {
                target.push(k);
                pose.push(i);
            }
            if let Some(s) = opts.sigma_rot {
                let m = tip * so3::exp(&gauss3(&mut r, s));
                orient.push(UnitQuaternion::from_rotation_matrix(
                    &Rotation3::from_matrix_unchecked(m),
                ));
                srot.push(s);
            }
        }
    }
    let rows = measured.len();
    let mut set = PoseSet::unmeasured(file, names, q_all);
    *set.measured_mut_vec() = measured;
    set.set_sigma((opts.sigma_m > 0.0).then(|| vec![opts.sigma_m; rows]));
    set.set_truth(Some(true_p));
    set.set_lines((2..rows + 2).collect());
    set.set_extra(PoseExtra::new(
        chain.targets().to_vec(),
        target,
        pose,
        orient,
        srot,
    ));
    set
}

/// `robot` with the targets `targets` (name, nominal tool point, true tool point): its
/// chain, nominal and true parameters get one tool point per target.
pub fn with_targets(
    mut robot: SimRobot,
    targets: &[(String, Vector3<f64>, Vector3<f64>)],
) -> SimRobot {
    let names: Vec<String> = targets.iter().map(|t| t.0.clone()).collect();
    let chain = robot.chain.with_targets(&names);
    let extend = |p: &crate::model::Params, pick: &dyn Fn(usize) -> Vector3<f64>| {
        let mut v = p.as_slice().to_vec();
        v.resize(chain.layout().len(), 0.0);
        let mut out = crate::model::Params::new(chain.layout(), v.into())
            .unwrap_or_else(|e| unreachable!("the vector was resized to the layout: {e}"));
        for k in 0..targets.len() {
            out.set_target_tool(k, &pick(k));
        }
        out
    };
    robot.nominal_params = extend(&robot.nominal_params, &|k| targets[k].1);
    robot.true_params = extend(&robot.true_params, &|k| targets[k].2);
    robot.chain = chain;
    robot
}
