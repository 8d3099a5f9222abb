//! The restricted-range scenario of issue 8 (shared by `tests/select.rs` and
//! `examples/restricted_range.rs`): a Baxter arm (chain `base -> left_wrist`) measured on poses whose joints stay within the middle `fraction`
//! of their ranges, and validated on poses with some joint outside that band. The truth
//! is either the paper's (Table 3 positions, Table 1 orientations: errors up to 19 mrad)
//! with the paper's tool point, or a seeded random one (every origin coordinate and
//! orientation component off by N(0, 2 mm) and N(0, 2 mrad); a probe at (50, 40, 120) mm
//! in the wrist frame, off by N(0, 2 mm)).
#![allow(dead_code)]

use urdfcal::calibrate::{calibrate, CalibrateOptions, Calibration, CvOptions, Method};
use urdfcal::data::PoseSet;
use urdfcal::model::Chain;
use urdfcal::params::Group;
use urdfcal::report::estimation_bound;
use urdfcal::sim::{joint_ranges, paper_robot, random_robot, sample_poses_within, SimRobot};
use urdfcal::urdf::Urdf;

/// The data of one scenario.
pub struct Scenario {
    pub robot: SimRobot,
    pub identify: PoseSet,
    pub validate: PoseSet,
    pub sigma_m: f64,
}

/// `n` training poses within the middle `fraction` of every joint range (σ `sigma_m`),
/// and 300 validation poses over the full ranges with at least one joint outside it.
/// `fraction = 1` is the ordinary (unrestricted) case; then the validation poses are
/// simply drawn over the full ranges.
pub fn scenario(n: usize, fraction: f64, sigma_m: f64, seed: u64, paper: bool) -> Scenario {
    let robot = if paper {
        paper_robot(&Urdf::baxter(), true).expect("paper robot")
    } else {
        random_robot(
            &Urdf::baxter(),
            "base",
            urdfcal::sim::paper::TIP,
            nalgebra::Vector3::new(0.05, 0.04, 0.12),
            2e-3,
            2e-3,
            seed,
        )
        .expect("random robot")
    };
    let chain = &robot.chain;
    let truth = chain.kinematics(robot.true_params.as_slice());
    let full = joint_ranges(chain);
    let band: Vec<(f64, f64)> = full
        .iter()
        .map(|&(lo, hi)| {
            let mid = 0.5 * (lo + hi);
            let half = 0.5 * fraction * (hi - lo);
            (mid - half, mid + half)
        })
        .collect();
    let identify = sample_poses_within(chain, &truth, &band, n, sigma_m, seed, 11, "identify.csv");
    let all = sample_poses_within(
        chain,
        &truth,
        &full,
        1200,
        sigma_m,
        seed,
        12,
        "validate.csv",
    );
    let outside: Vec<usize> = (0..all.len())
        .filter(|&i| {
            fraction >= 1.0
                || all
                    .joints(i)
                    .iter()
                    .zip(&band)
                    .any(|(q, (lo, hi))| q < lo || q > hi)
        })
        .take(300)
        .collect();
    let validate = all.subset(&outside);
    Scenario {
        robot,
        identify,
        validate,
        sigma_m,
    }
}

/// The options of the full model (positions, orientations, tool) by `lm`.
pub fn full_model() -> CalibrateOptions {
    let mut o = CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = vec![Group::Positions, Group::Orientations, Group::Tool];
    o
}

/// Held-out figures of one fit (metres).
#[derive(Debug, Clone, Copy)]
pub struct HeldOut {
    pub rms_vs_measured: f64,
    pub rms_vs_truth: f64,
    pub mean_vs_truth: f64,
    pub estimated: usize,
}

pub fn fit(s: &Scenario, opts: &CalibrateOptions) -> (Calibration, HeldOut) {
    let chain = &s.robot.chain;
    let cal = calibrate(
        chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        opts,
    )
    .expect("calibration");
    let h = held_out(chain, &cal, &s.validate);
    (cal, h)
}

pub fn held_out(chain: &Chain, cal: &Calibration, v: &PoseSet) -> HeldOut {
    let kin = chain.kinematics(cal.params.as_slice());
    let truth = v.truth().expect("simulated truth");
    let (mut m2, mut t2, mut t1) = (0.0, 0.0, 0.0);
    for (i, t) in truth.iter().enumerate() {
        let p = kin.tool_position(v.joints(i));
        m2 += (p - v.measured()[i]).norm_squared();
        let e = (p - t).norm();
        t2 += e * e;
        t1 += e;
    }
    let n = v.len() as f64;
    HeldOut {
        rms_vs_measured: (m2 / n).sqrt(),
        rms_vs_truth: (t2 / n).sqrt(),
        mean_vs_truth: t1 / n,
        estimated: cal.estimated.len(),
    }
}

/// The three variants of issue 8: weak kept, weak fixed (default), cross-validated.
pub fn variants(s: &Scenario) -> [(&'static str, Calibration, HeldOut); 3] {
    let mut kept = full_model();
    kept.nonlinear.weak.keep = true;
    let fixed = full_model();
    let mut cv = full_model();
    cv.nonlinear.select = Some(CvOptions::default());
    let (a, ha) = fit(s, &kept);
    let (b, hb) = fit(s, &fixed);
    let (c, hc) = fit(s, &cv);
    [
        ("full model, weak kept (--keep-weak)", a, ha),
        ("full model, weak fixed (default)", b, hb),
        ("cross-validated (--select cv)", c, hc),
    ]
}

/// The estimation bound (mean error vs truth on the validation poses) of the full
/// model's identifiable parameters at the truth, from the training poses.
pub fn bound_mean_vs_truth(s: &Scenario, kept_model: &Calibration) -> Option<f64> {
    estimation_bound(
        &s.robot.chain,
        &s.robot.true_params,
        &kept_model.estimated,
        &s.identify,
        &s.validate,
        s.sigma_m,
    )
    .map(|b| b.vs_truth_mean_m)
}
