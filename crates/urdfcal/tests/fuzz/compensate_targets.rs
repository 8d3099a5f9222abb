//! The targets reader of `urdfcal compensate` (`TargetSet`), and compensation on what
//! it accepts.
//!
//! | target | entry point | then |
//! | --- | --- | --- |
//! | `targets` | `TargetSet::read_with` (Baxter's left arm) | sizes, lines increasing from 2, finite points within the metres limit, unit quaternions, finite joint values; `compensate` of the first row on the nominal model: finite errors, commands within the limits |
//!
//! A refusal must name the file (`fuzz.csv`).

use nalgebra::Vector3;
use urdfcal::compensate::ik::joint_bounds;
use urdfcal::compensate::{compensate, ArmModel, CompensateOptions};
use urdfcal::data::{PoseSet, ReadOptions, TargetRows, TargetSet, MAX_PLAUSIBLE_COORDINATE_M};
use urdfcal::model::Chain;

use super::engine::{Checked, Target, Verdict};

const CSV_FILE: &str = "fuzz.csv";

pub const TARGETS: Target = Target {
    name: "targets",
    check: check_targets,
    generate: None,
    dictionary: &[
        "target,",
        "x,y,z",
        ",qx,qy,qz,qw",
        "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2",
        "\n",
        ",",
        "NaN",
        "1e308",
        "-0",
        "0.7071067811865476",
        "3000",
        "\r\n",
        "#",
    ],
};

fn chain() -> &'static Chain {
    static C: std::sync::OnceLock<Chain> = std::sync::OnceLock::new();
    C.get_or_init(Chain::baxter_left_arm)
}

fn check_targets(input: &[u8]) -> Checked {
    let chain = chain();
    let names = chain.joint_names();
    let t = match TargetSet::read_with(input, CSV_FILE, &names, &ReadOptions::default()) {
        Ok(t) => t,
        Err(e) => {
            let m = e.to_string();
            return if m.contains(CSV_FILE) {
                Ok(Verdict::Rejected)
            } else {
                Err(format!("a refusal that does not name the file: {m}"))
            };
        }
    };
    let n = t.len();
    let bad = |what: &str| Err(format!("targets: {what}"));
    if n == 0 || t.lines.len() != n || t.names.as_ref().is_some_and(|v| v.len() != n) {
        return bad("sizes");
    }
    if t.lines.windows(2).any(|w| w[0] >= w[1]) || t.lines[0] < 2 {
        return bad("lines not increasing from 2");
    }
    if t.names
        .as_ref()
        .is_some_and(|v| v.iter().any(String::is_empty))
    {
        return bad("an empty name accepted");
    }
    match &t.rows {
        TargetRows::Points {
            positions,
            orientations,
        } => {
            if positions.len() != n || !(orientations.is_empty() || orientations.len() == n) {
                return bad("point counts");
            }
            let ok = |p: &Vector3<f64>| {
                p.iter()
                    .all(|x| x.is_finite() && x.abs() <= MAX_PLAUSIBLE_COORDINATE_M)
            };
            if !positions.iter().all(ok) {
                return bad("a point not finite or beyond the metres limit");
            }
            if orientations
                .iter()
                .any(|q| (q.norm() - 1.0).abs().is_nan() || (q.norm() - 1.0).abs() >= 1e-12)
            {
                return bad("a quaternion not normalised");
            }
        }
        TargetRows::Joints(set) => {
            if set.len() != n || !set.q().iter().all(|x| x.is_finite()) {
                return bad("joint values");
            }
        }
    }
    // Compensation of the first row on the nominal model (as the command runs it).
    let model = ArmModel::rigid(chain, chain.nominal_params(Vector3::new(0.0, 0.0, 0.1)));
    let mut first = t.clone();
    match &mut first.rows {
        TargetRows::Points {
            positions,
            orientations,
        } => {
            positions.truncate(1);
            orientations.truncate(1);
        }
        TargetRows::Joints(set) => {
            let names = set.joint_names().to_vec();
            **set = PoseSet::unmeasured(CSV_FILE, names, set.joints(0).to_vec());
        }
    }
    first.lines.truncate(1);
    let opts = CompensateOptions {
        seeds: 1,
        ..CompensateOptions::default()
    };
    let bounds = joint_bounds(&model);
    for r in compensate(&model, &model, &first, &opts) {
        let s = &r.solution;
        if !s.position_error_m.is_finite()
            || s.orientation_error_rad.is_some_and(|e| !e.is_finite())
        {
            return bad("a non-finite remaining error");
        }
        if s.q
            .iter()
            .zip(&bounds)
            .any(|(q, (lo, hi))| !(lo..=hi).contains(&q))
        {
            return bad("a command beyond the joint limits");
        }
        if r.refused.is_none() && s.position_error_m > opts.tolerance_m {
            return bad("a target reached with an error above the tolerance");
        }
    }
    Ok(Verdict::Accepted)
}
