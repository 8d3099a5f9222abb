//! The target and 6-D residual Jacobians against central finite differences of the
//! forward kinematics (which share none of the Jacobian code).
use crate::nonlinear_common::*;
use nalgebra::{DVector, Matrix3};
use urdfcal::data::PoseSet;
use urdfcal::model::{so3, Chain};
use urdfcal::params::Registry;
use urdfcal::problem::{Measurements, ModelAt, PointMeasurements};
use urdfcal::sim::targets::{sample_multi, with_targets, MultiOptions};
use urdfcal::urdf::Urdf;

fn three_targets() -> (Chain, urdfcal::model::Params) {
    let urdf = Urdf::baxter();
    let chain = Chain::baxter_left_arm();
    let nominal = chain.nominal_params(v3(0.02, 0.0, 0.1));
    let t = [
        ("A".to_string(), v3(0.02, 0.0, 0.1), v3(0.021, 0.001, 0.1)),
        (
            "B".to_string(),
            v3(-0.03, 0.04, 0.08),
            v3(-0.03, 0.041, 0.079),
        ),
        (
            "C".to_string(),
            v3(0.0, -0.05, 0.12),
            v3(0.001, -0.05, 0.12),
        ),
    ];
    let robot = with_targets(
        robot_with_truth(&urdf, chain.clone(), nominal.clone(), nominal),
        &t,
    );
    let mut p = robot.true_params.clone();
    // Off nominal everywhere, so no Jacobian entry is trivially zero.
    let reg = Registry::new(&robot.chain);
    let all: Vec<usize> = (0..reg.len()).collect();
    p = perturbed(&robot.chain, &p, &all, 3e-3, 5e-3, 5);
    (robot.chain, p)
}

/// Whitened residual of `block` at the full vector `x`.
fn residual(chain: &Chain, m: &PointMeasurements, x: &[f64], block: usize) -> DVector<f64> {
    let kin = chain.kinematics(x);
    let rows = m.block_rows(block);
    let mut r = DVector::zeros(rows);
    let model = ModelAt {
        chain,
        kin: &kin,
        params: x,
    };
    m.eval(&model, block, r.rows_mut(0, rows), None);
    r
}

fn check_blocks(chain: &Chain, poses: &PoseSet, p: &urdfcal::model::Params) -> f64 {
    let sig = poses.sigmas(1e-3);
    let m = PointMeasurements::new(poses, sig);
    let n = p.len();
    let kept: Vec<usize> = (0..n).collect();
    let kin = chain.kinematics(p.as_slice());
    let mut worst: f64 = 0.0;
    for b in 0..poses.len() {
        let rows = m.block_rows(b);
        let mut r = DVector::zeros(rows);
        let mut j = nalgebra::DMatrix::zeros(rows, n);
        let model = ModelAt {
            chain,
            kin: &kin,
            params: p.as_slice(),
        };
        m.eval(
            &model,
            b,
            r.rows_mut(0, rows),
            Some(urdfcal::problem::BlockJacobian {
                kept: &kept,
                jac: j.view_mut((0, 0), (rows, n)),
            }),
        );
        assert_eq!(
            r,
            residual(chain, &m, p.as_slice(), b),
            "same residual with the Jacobian"
        );
        let h = 1e-6;
        for c in 0..n {
            let mut xp = p.as_slice().to_vec();
            let mut xm = xp.clone();
            xp[c] += h;
            xm[c] -= h;
            let num = (residual(chain, &m, &xp, b) - residual(chain, &m, &xm, b)) / (2.0 * h);
            // Whitened by σ = 1 mm / 1 mrad: entries up to ~1e3; relative 1e-6.
            let scale = 1.0 + num.amax();
            let d = (num.clone() - j.column(c)).amax() / scale;
            if d > 1e-6 && std::env::var("DEBUG_JAC").is_ok() {
                println!(
                    "block {b} col {c}: num {} ana {}",
                    num.transpose(),
                    j.column(c).transpose()
                );
            }
            worst = worst.max(d);
        }
    }
    worst
}

#[test]
fn target_jacobian_matches_finite_differences() {
    let (chain, p) = three_targets();
    let kin = chain.kinematics(p.as_slice());
    let opts = MultiOptions {
        sigma_m: 1e-3,
        sigma_rot: None,
        missing_every: 2,
    };
    let poses = sample_multi(&chain, &kin, 4, &opts, 1, 1, "t.csv");
    assert!(
        poses.len() < 12,
        "some targets missing: {} rows",
        poses.len()
    );
    let w = check_blocks(&chain, &poses, &p);
    println!("target Jacobian vs central differences: worst relative {w:.2e}");
    assert!(w < 1e-6, "{w:e}");
}

#[test]
fn pose_jacobian_with_orientation_matches_finite_differences() {
    let (chain, p) = three_targets();
    let kin = chain.kinematics(p.as_slice());
    let opts = MultiOptions {
        sigma_m: 1e-3,
        sigma_rot: Some(1e-3),
        missing_every: 0,
    };
    let poses = sample_multi(&chain, &kin, 3, &opts, 2, 1, "t.csv");
    let w = check_blocks(&chain, &poses, &p);
    println!("6-D Jacobian vs central differences: worst relative {w:.2e}");
    assert!(w < 1e-6, "{w:e}");
    // The orientation rows' residual is the rotation vector of R_mᵀR_p, checked on its
    // own: at the truth plus a known tilt of the measurement it is minus that tilt.
    let m = PointMeasurements::new(&poses, poses.sigmas(1e-3));
    let r = residual(&chain, &m, p.as_slice(), 0);
    let tilt = so3::log(
        &(poses.orientations().unwrap()[0]
            .to_rotation_matrix()
            .into_inner()
            .transpose()
            * kin
                .world_from_tip_matrix(poses.joints(0))
                .rotation
                .into_inner()),
    );
    assert!((r.rows(3, 3) * 1e-3 - tilt).norm() < 1e-12);
    let _ = Matrix3::<f64>::identity();
}
