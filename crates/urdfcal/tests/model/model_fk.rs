//! Forward kinematics against a naive, independent implementation.
use crate::common::*;
use nalgebra::Vector3;
use urdfcal::model::{Chain, Kinematics};
use urdfcal::urdf::Urdf;

/// (robot, base, tip) cases used below.
fn cases() -> Vec<(Urdf, &'static str, &'static str)> {
    let mut cases = all_cases();
    cases.push((baxter_by_hand(), "left_arm_mount", "left_wrist"));
    cases.push((odd_robot(), "base", "l4c"));
    cases.push((odd_robot(), "l2", "l3"));
    cases
}

#[test]
fn fk_matches_naive_composition_at_random_poses_and_parameters() {
    let mut rng = rng(1);
    let mut worst = (0.0f64, 0.0f64);
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let names: Vec<String> = chain.joint_names().iter().map(|s| s.to_string()).collect();
        assert_eq!(names, movable_names(&urdf, base, tip));
        for trial in 0..20 {
            // Nominal first, then perturbed parameter vectors.
            let params: Vec<f64> = if trial == 0 {
                chain
                    .nominal_params(Vector3::new(0.01, 0.02, 0.1))
                    .iter()
                    .copied()
                    .collect()
            } else {
                random_params(&mut rng, &chain, 0.05, 0.2)
            };
            let k = chain.kinematics(&params);
            let q = random_q(&mut rng, chain.dof(), 3.0);
            let naive = naive_tip(&urdf, base, tip, &q, &params);
            let (dt, dr) = iso_diff(&k.world_from_tip(&q), &naive);
            worst = (worst.0.max(dt), worst.1.max(dr));
            let m = k.world_from_tip_matrix(&q);
            let (dtm, drm) = iso_diff(
                &nalgebra::Isometry3::from_parts(m.translation, m.rotation.into()),
                &naive,
            );
            worst = (worst.0.max(dtm), worst.1.max(drm));
            let dp = (k.tool_position(&q) - naive_tool(&urdf, base, tip, &q, &params))
                .abs()
                .max();
            worst.0 = worst.0.max(dp);
        }
    }
    eprintln!("max |dt| = {:e} m, max |dR| = {:e}", worst.0, worst.1);
    assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "worst {worst:?}");
}

#[test]
fn world_from_links_matches_naive_frames_of_every_link() {
    let mut rng = rng(2);
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let params = random_params(&mut rng, &chain, 0.05, 0.2);
        let k = chain.kinematics(&params);
        let q = random_q(&mut rng, chain.dof(), 3.0);
        let naive = naive_link_frames(&urdf, base, tip, &q, &params);
        let mut frames = vec![];
        k.world_from_links(&q, &mut frames);
        assert_eq!(frames.len(), naive.len());
        assert_eq!(chain.links().len(), naive.len());
        for ((link, frame), (name, expected)) in chain.links().iter().zip(&frames).zip(&naive) {
            assert_eq!(&link.name, name);
            let (dt, dr) = iso_diff(frame, expected);
            assert!(dt < 1e-12 && dr < 1e-12, "{name}: {dt:e} {dr:e}");
        }
        // The last link is the tip.
        let (dt, dr) = iso_diff(frames.last().unwrap(), &k.world_from_tip(&q));
        assert!(dt < 1e-14 && dr < 1e-14);
    }
}

#[test]
fn tool_positions_batch_equals_single_calls() {
    let mut rng = rng(3);
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let params = random_params(&mut rng, &chain, 0.05, 0.2);
        let k = chain.kinematics(&params);
        let n = 37;
        let qs = random_q(&mut rng, n * chain.dof(), 3.0);
        let mut out = vec![Vector3::zeros(); n];
        k.tool_positions(&qs, &mut out);
        for (i, p) in out.iter().enumerate() {
            let q = &qs[i * chain.dof()..(i + 1) * chain.dof()];
            assert_eq!(*p, k.tool_position(q));
        }
    }
}

#[test]
fn tool_position_is_affine_in_origin_translations_and_tool_point() {
    // p(x) = p(x0) + J (x − x0) exactly when only translations and the tool change.
    let mut rng = rng(4);
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let layout = chain.layout();
        let x0 = random_params(&mut rng, &chain, 0.05, 0.2);
        let k0 = chain.kinematics(&x0);
        let mut jac = nalgebra::Matrix3xX::zeros(0);
        for _ in 0..5 {
            let q = random_q(&mut rng, chain.dof(), 3.0);
            let p0 = k0.position_jacobian(&q, &mut jac);
            let mut x = x0.clone();
            let mut slots: Vec<usize> = (0..layout.n_joints)
                .flat_map(|j| (0..3).map(move |k| layout.origin_xyz(j) + k))
                .collect();
            slots.extend((0..3).map(|k| layout.base_xyz() + k));
            slots.extend((0..3).map(|k| layout.tool() + k));
            for &s in &slots {
                x[s] += rng.random_range(-0.3..0.3);
            }
            let dx =
                nalgebra::DVector::from_iterator(x.len(), x.iter().zip(&x0).map(|(a, b)| a - b));
            let predicted = p0 + &jac * dx;
            let actual = chain.kinematics(&x).tool_position(&q);
            assert!(
                (predicted - actual).abs().max() < 1e-12,
                "{:e}",
                (predicted - actual).abs().max()
            );
        }
    }
}

use rand::RngExt;

#[test]
fn zero_dof_chain_is_the_fixed_transform() {
    let urdf = odd_robot();
    let chain = Chain::new(&urdf, "world", "plate").unwrap();
    assert_eq!(chain.dof(), 0);
    let mut rng = rng(5);
    let params = random_params(&mut rng, &chain, 0.05, 0.2);
    let k = chain.kinematics(&params);
    let (dt, dr) = iso_diff(
        &k.world_from_tip(&[]),
        &naive_tip(&urdf, "world", "plate", &[], &params),
    );
    assert!(dt < 1e-14 && dr < 1e-14);
    let mut frames = vec![];
    k.world_from_links(&[], &mut frames);
    let naive = naive_link_frames(&urdf, "world", "plate", &[], &params);
    assert_eq!(frames.len(), 3);
    for (f, (_, n)) in frames.iter().zip(&naive) {
        let (dt, dr) = iso_diff(f, n);
        assert!(dt < 1e-14 && dr < 1e-14);
    }
    let mut out = vec![Vector3::zeros(); 3];
    k.tool_positions(&[], &mut out);
    assert_eq!(out[2], k.tool_position(&[]));
    let same = Chain::new(&urdf, "l3", "l3").unwrap();
    assert_eq!(same.dof(), 0);
    assert_eq!(same.links().len(), 1);
}

#[test]
fn wrong_parameter_count_is_an_error() {
    let chain = Chain::new(&odd_robot(), "world", "tip").unwrap();
    let err = chain.try_kinematics(&[0.0; 10]).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("10") && msg.contains(&chain.layout().len().to_string()),
        "{msg}"
    );
}

#[test]
fn kinematics_can_be_shared_across_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Kinematics>();
    send_sync::<Chain>();
}
