//! Noise-free recovery with several targets per pose (some missing) and with 6-D
//! measurements, by LM and the EKF; noisy fits within the estimation bound.
use crate::nonlinear_common::*;
use urdfcal::calibrate::{calibrate, CalibrateOptions, Calibration, EkfConfig, Method};
use urdfcal::data::PoseSet;
use urdfcal::model::{Chain, Params};
use urdfcal::params::{Group, Registry};
use urdfcal::report::{estimation_bound, per_target, PoseErrors};
use urdfcal::sim::targets::{sample_multi, with_targets, MultiOptions};
use urdfcal::sim::SimRobot;
use urdfcal::urdf::Urdf;

const DEFAULT: [Group; 3] = [Group::Positions, Group::Orientations, Group::Tool];

fn robot(targets: bool) -> SimRobot {
    let urdf = Urdf::baxter();
    let chain = Chain::baxter_left_arm();
    let nominal = chain.nominal_params(v3(0.02, 0.0, 0.1));
    let r = robot_with_truth(&urdf, chain, nominal.clone(), nominal);
    if !targets {
        return r;
    }
    let t = [
        ("A".to_string(), v3(0.02, 0.0, 0.1), v3(0.02, 0.0, 0.1)),
        (
            "B".to_string(),
            v3(-0.03, 0.04, 0.08),
            v3(-0.03, 0.04, 0.08),
        ),
        ("C".to_string(), v3(0.0, -0.05, 0.12), v3(0.0, -0.05, 0.12)),
    ];
    with_targets(r, &t)
}

fn data(r: &SimRobot, truth: &Params, n: usize, opts: &MultiOptions, seed: u64) -> PoseSet {
    let kin = r.chain.kinematics(truth.as_slice());
    sample_multi(&r.chain, &kin, n, opts, seed, 1, "identify.csv")
}

fn fit(r: &SimRobot, poses: &PoseSet, method: Method, ekf: Option<EkfConfig>) -> Calibration {
    let mut o = CalibrateOptions {
        method,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = DEFAULT.to_vec();
    if let Some(e) = ekf {
        o.nonlinear.ekf = e;
    }
    calibrate(&r.chain, &r.nominal_params, Some(poses), None, &o).expect("calibration")
}

/// The identifiable parameters at nominal, and a truth 3 mm / 5 mrad off on them.
fn truth_of(r: &SimRobot, opts: &MultiOptions, seed: u64) -> (Vec<usize>, Params) {
    let probe = data(r, &r.nominal_params, 60, opts, seed);
    let kept = fit(r, &probe, Method::Lm, None)
        .identifiability
        .expect("analysis")
        .kept;
    let truth = perturbed(&r.chain, &r.nominal_params, &kept, 3e-3, 5e-3, seed + 1);
    (kept, truth)
}

fn tool_names(chain: &Chain, kept: &[usize]) -> Vec<String> {
    let reg = Registry::new(chain);
    kept.iter()
        .map(|&i| reg.params[i].name.clone())
        .filter(|n| n.starts_with("tool."))
        .collect()
}

#[test]
fn three_targets_with_gaps_recovered_noise_free_by_lm_and_ekf() {
    let r = robot(true);
    let opts = MultiOptions {
        sigma_m: 0.0,
        sigma_rot: None,
        missing_every: 3,
    };
    let (kept, truth) = truth_of(&r, &opts, 40);
    let tools = tool_names(&r.chain, &kept);
    println!("estimated tool points: {tools:?}");
    assert_eq!(tools.len(), 9, "every target's tool point is estimated");
    let poses = data(&r, &truth, 60, &opts, 42);
    assert!(
        poses.len() < 180 && poses.n_poses() == 60,
        "{} rows",
        poses.len()
    );
    let lm = fit(&r, &poses, Method::Lm, None);
    assert_eq!(lm.estimated, kept);
    let (w, name) = worst(&r.chain, &lm.params, &truth, &kept);
    println!("LM, 3 targets, noise-free: worst parameter error {w:.3e} ({name})");
    assert!(w < 1e-9, "{w:e} {name}");
    for k in 0..3 {
        assert!((lm.params.target_tool(k) - truth.target_tool(k)).norm() < 1e-9);
    }
    let ekf = fit(
        &r,
        &poses,
        Method::Ekf,
        Some(EkfConfig {
            passes: 6,
            prior_std_m: 30.0,
            prior_std_rad: 30.0,
            ..EkfConfig::default()
        }),
    );
    let (we, name) = worst(&r.chain, &ekf.params, &truth, &kept);
    println!("EKF (6 passes), 3 targets, noise-free: worst parameter error {we:.3e} ({name})");
    assert!(we < 1e-9, "{we:e} {name}");
}

#[test]
fn six_d_measurements_recovered_noise_free_by_lm_and_ekf() {
    let r = robot(false);
    let opts = MultiOptions {
        sigma_m: 0.0,
        sigma_rot: Some(0.0),
        missing_every: 0,
    };
    let (kept, truth) = truth_of(&r, &opts, 50);
    let poses = data(&r, &truth, 40, &opts, 52);
    let lm = fit(&r, &poses, Method::Lm, None);
    let (w, name) = worst(&r.chain, &lm.params, &truth, &kept);
    println!(
        "LM, 6-D, noise-free: {} parameters, worst error {w:.3e} ({name})",
        kept.len()
    );
    assert!(w < 1e-9, "{w:e} {name}");
    // The filter's innovation covariance H P Hᵀ + R is not positive definite in
    // floating point with σ at the 1 µm / 1 µrad floor and a 30 m prior: state a σ
    // (the data stay noise-free, so the solution is the same).
    let mut stated = poses.clone();
    stated.set_sigma(Some(vec![1e-4; stated.len()]));
    stated.set_extra(urdfcal::data::PoseExtra::new(
        vec![],
        vec![],
        vec![],
        poses.orientations().unwrap().to_vec(),
        vec![1e-4; poses.len()],
    ));
    let ekf = fit(
        &r,
        &stated,
        Method::Ekf,
        Some(EkfConfig {
            passes: 6,
            prior_std_m: 30.0,
            prior_std_rad: 30.0,
            ..EkfConfig::default()
        }),
    );
    let (we, name) = worst(&r.chain, &ekf.params, &truth, &kept);
    println!("EKF (6 passes), 6-D, noise-free, σ stated 0.1 mm / 0.1 mrad: worst error {we:.3e} ({name})");
    assert!(we < 1e-9, "{we:e} {name}");
}

#[test]
fn orientation_makes_more_parameters_identifiable() {
    // One point per pose cannot see every rotation of the last frame; the measured
    // orientation can.
    let r = robot(false);
    let pos = MultiOptions::default();
    let six = MultiOptions {
        sigma_rot: Some(1e-3),
        ..MultiOptions::default()
    };
    let (k3, _) = truth_of(&r, &pos, 60);
    let (k6, _) = truth_of(&r, &six, 60);
    let rt = robot(true);
    let (kt, _) = truth_of(&rt, &pos, 60);
    println!(
        "identifiable (positions, orientations, tool): one point {}, 6-D {}, 3 targets {} (of which 6 extra tool coordinates)",
        k3.len(),
        k6.len(),
        kt.len()
    );
    assert!(k6.len() > k3.len(), "{} vs {}", k6.len(), k3.len());
    // With free tool points, a common rotation of all of them trades with the last
    // joint's tilt, as for one point: targets add their own tool points, and the
    // same chain parameters stay identifiable.
    assert_eq!(kt.len(), k3.len() + 6, "{} vs {}", kt.len(), k3.len());
}

/// Mean validation error against the truth, averaged over seeds, and the bound.
fn noisy(r: &SimRobot, opts: &MultiOptions, seed: u64) -> (f64, f64) {
    let (kept, truth) = truth_of(
        r,
        &MultiOptions {
            sigma_m: 0.0,
            ..*opts
        },
        seed,
    );
    let kin = r.chain.kinematics(truth.as_slice());
    let validate = sample_multi(&r.chain, &kin, 100, opts, seed, 2, "validate.csv");
    let mut err = 0.0;
    let draws = 8;
    let mut bound = 0.0;
    for d in 0..draws {
        let poses = data(r, &truth, 60, opts, seed + 100 + d);
        let lm = fit(r, &poses, Method::Lm, None);
        assert_eq!(lm.estimated, kept);
        let e = PoseErrors::of(&r.chain.kinematics(lm.params.as_slice()), &validate);
        if d == 0 && !r.chain.targets().is_empty() {
            let per = per_target(&validate, &e);
            assert_eq!(per.len(), 3);
            for t in &per {
                println!(
                    "  target {}: {} rows, mean vs truth {:.4} mm",
                    t.target,
                    t.rows,
                    t.summary.vs_truth.unwrap().mean_m * 1e3
                );
            }
        }
        err += e.summary().vs_truth.unwrap().mean_m;
        bound += estimation_bound(&r.chain, &truth, &kept, &poses, &validate, 1e-3)
            .unwrap()
            .vs_truth_mean_m;
    }
    (err / draws as f64, bound / draws as f64)
}

#[test]
fn noisy_targets_and_6d_fits_are_at_their_bound() {
    for (label, r, opts) in [
        (
            "3 targets",
            robot(true),
            MultiOptions {
                sigma_m: 1e-3,
                sigma_rot: None,
                missing_every: 4,
            },
        ),
        (
            "6-D",
            robot(false),
            MultiOptions {
                sigma_m: 1e-3,
                sigma_rot: Some(1e-3),
                missing_every: 0,
            },
        ),
    ] {
        let (e, b) = noisy(&r, &opts, 70);
        println!(
            "{label}, σ = 1 mm{}: mean validation error vs truth {:.4} mm, bound {:.4} mm, ratio {:.3}",
            if opts.sigma_rot.is_some() { ", 1 mrad" } else { "" },
            e * 1e3,
            b * 1e3,
            e / b
        );
        // 8 draws of an efficient estimator: within 25 % of the bound.
        assert!(e / b > 0.75 && e / b < 1.25, "{label}: {e} vs {b}");
    }
}
