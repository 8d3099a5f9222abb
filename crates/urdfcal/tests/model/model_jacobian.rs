//! Analytic Jacobians against central finite differences, at random poses and random
//! non-zero parameter vectors (orientation errors, offsets, base rotation included).
use crate::common::*;
use nalgebra::{Matrix3, Matrix3xX, Matrix6xX, UnitQuaternion, Vector3};
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

fn cases() -> Vec<(Urdf, &'static str, &'static str)> {
    all_cases()
}

const H: f64 = 1e-6;

fn close(analytic: f64, numeric: f64) -> bool {
    (analytic - numeric).abs() <= 1e-6 * (1.0 + numeric.abs())
}

fn rot(k: &urdfcal::model::Kinematics, q: &[f64]) -> Matrix3<f64> {
    k.world_from_tip(q)
        .rotation
        .to_rotation_matrix()
        .into_inner()
}

/// World rotation δθ with R(x+h) ≈ Exp(δθ) R(x−h), divided by 2h.
fn rotation_rate(plus: &Matrix3<f64>, minus: &Matrix3<f64>) -> Vector3<f64> {
    let d = plus * minus.transpose();
    UnitQuaternion::from_matrix(&d).scaled_axis() / (2.0 * H)
}

#[test]
fn parameter_jacobians_match_central_differences() {
    let mut rng = rng(10);
    let mut worst = 0.0f64;
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        for _ in 0..6 {
            let x = random_params(&mut rng, &chain, 0.05, 0.3);
            let q = random_q(&mut rng, chain.dof(), 2.5);
            let k = chain.kinematics(&x);
            let mut jp = Matrix3xX::zeros(0);
            let p = k.position_jacobian(&q, &mut jp);
            assert!((p - k.tool_position(&q)).abs().max() < 1e-14);
            let mut jf = Matrix6xX::zeros(0);
            let tip = k.pose_jacobian(&q, &mut jf);
            let (dt, dr) = iso_diff(&tip, &k.world_from_tip(&q));
            assert!(dt < 1e-14 && dr < 1e-14);
            assert_eq!(jp.ncols(), chain.layout().len());
            for i in 0..x.len() {
                let mut xp = x.clone();
                let mut xm = x.clone();
                xp[i] += H;
                xm[i] -= H;
                let (kp, km) = (chain.kinematics(&xp), chain.kinematics(&xm));
                let dp = (kp.tool_position(&q) - km.tool_position(&q)) / (2.0 * H);
                let dth = rotation_rate(&rot(&kp, &q), &rot(&km, &q));
                for r in 0..3 {
                    assert!(
                        close(jp[(r, i)], dp[r]),
                        "param {i} row {r}: {} vs {}",
                        jp[(r, i)],
                        dp[r]
                    );
                    assert_eq!(jf[(r, i)], jp[(r, i)]);
                    assert!(
                        close(jf[(r + 3, i)], dth[r]),
                        "param {i} orientation row {r}: {} vs {}",
                        jf[(r + 3, i)],
                        dth[r]
                    );
                    worst = worst
                        .max((jp[(r, i)] - dp[r]).abs())
                        .max((jf[(r + 3, i)] - dth[r]).abs());
                }
            }
        }
    }
    eprintln!("largest |analytic - numeric| = {worst:e}");
}

#[test]
fn joint_jacobian_matches_central_differences_and_offset_columns() {
    let mut rng = rng(11);
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let layout = chain.layout();
        for _ in 0..6 {
            let x = random_params(&mut rng, &chain, 0.05, 0.3);
            let q = random_q(&mut rng, chain.dof(), 2.5);
            let k = chain.kinematics(&x);
            let mut jq = Matrix6xX::zeros(0);
            k.joint_jacobian(&q, &mut jq);
            let mut jf = Matrix6xX::zeros(0);
            k.pose_jacobian(&q, &mut jf);
            for j in 0..chain.dof() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[j] += H;
                qm[j] -= H;
                let dp = (k.tool_position(&qp) - k.tool_position(&qm)) / (2.0 * H);
                let dth = rotation_rate(&rot(&k, &qp), &rot(&k, &qm));
                for r in 0..3 {
                    assert!(close(jq[(r, j)], dp[r]), "joint {j} row {r}");
                    assert!(close(jq[(r + 3, j)], dth[r]), "joint {j} row {}", r + 3);
                }
                for r in 0..6 {
                    assert!((jq[(r, j)] - jf[(r, layout.offset(j))]).abs() < 1e-14);
                }
            }
        }
    }
}

#[test]
fn jacobian_buffers_are_resized_and_reused() {
    let chain = Chain::new(&odd_robot(), "world", "tip").unwrap();
    let x = chain.nominal_params(Vector3::new(0.0, 0.0, 0.1));
    let k = chain.kinematics(x.as_slice());
    let mut jp = Matrix3xX::from_element(5, f64::NAN);
    let q = vec![0.3; chain.dof()];
    k.position_jacobian(&q, &mut jp);
    assert_eq!(jp.ncols(), chain.layout().len());
    assert!(jp.iter().all(|v| v.is_finite()));
    let first = jp.clone();
    jp.fill(f64::NAN);
    k.position_jacobian(&q, &mut jp);
    assert_eq!(jp, first);
    let mut jf = Matrix6xX::from_element(3, f64::NAN);
    k.pose_jacobian(&q, &mut jf);
    assert!(jf.iter().all(|v| v.is_finite()));
}
