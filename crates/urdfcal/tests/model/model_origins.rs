//! `Chain::origins` round trip: a URDF carrying the corrected origins has, at its
//! nominal parameters, the forward kinematics of the perturbed parameter vector.
use crate::common::*;
use nalgebra::Vector3;
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

fn cases() -> Vec<(Urdf, &'static str, &'static str)> {
    all_cases()
}

#[test]
fn corrected_origins_reproduce_the_perturbed_kinematics() {
    let mut rng = rng(20);
    let mut worst = (0.0f64, 0.0f64);
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let layout = chain.layout();
        for trial in 0..10 {
            // Small errors, and a few large ones (offsets up to ±1.5 rad).
            let dr = if trial < 7 { 0.02 } else { 1.5 };
            let x = random_params(&mut rng, &chain, 0.02, dr);
            let origins = chain.origins(&x);
            assert_eq!(origins.len(), chain.dof());
            let mut edited = urdf.clone();
            for (name, origin) in &origins {
                let j = edited.joints.iter_mut().find(|j| &j.name == name).unwrap();
                j.origin = *origin;
            }
            let rebuilt = Chain::new(&edited, base, tip).unwrap();
            // Same base frame and tool point, nominal everything else.
            let tool = Vector3::new(x[layout.tool()], x[layout.tool() + 1], x[layout.tool() + 2]);
            let mut nominal = rebuilt.nominal_params(tool);
            for k in 0..6 {
                nominal[layout.base_xyz() + k] = x[layout.base_xyz() + k];
            }
            let (k_pert, k_new) = (chain.kinematics(&x), rebuilt.kinematics(nominal.as_slice()));
            for _ in 0..5 {
                let q = random_q(&mut rng, chain.dof(), 3.0);
                let (dt, dr) = iso_diff(&k_pert.world_from_tip(&q), &k_new.world_from_tip(&q));
                worst = (worst.0.max(dt), worst.1.max(dr));
                // Independent check with the naive composition of the edited URDF.
                let naive = naive_tip(&edited, base, tip, &q, nominal.as_slice());
                let (dt, dr) = iso_diff(&k_pert.world_from_tip(&q), &naive);
                worst = (worst.0.max(dt), worst.1.max(dr));
            }
            // rpy stays on the nominal branch for small errors (away from gimbal lock,
            // where roll and yaw alone are ill-conditioned).
            if trial < 7 {
                for ((_, o), j) in origins.iter().zip(chain.joints()) {
                    if j.origin.rpy.y.cos() < 0.5 {
                        continue;
                    }
                    assert!(
                        (o.rpy - j.origin.rpy).abs().max() < 0.2,
                        "{} vs {}",
                        o.rpy,
                        j.origin.rpy
                    );
                }
            }
        }
    }
    eprintln!("max |dt| = {:e} m, max |dR| = {:e}", worst.0, worst.1);
    assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "worst {worst:?}");
}

#[test]
fn nominal_parameters_give_the_nominal_origins() {
    for (urdf, base, tip) in cases() {
        let chain = Chain::new(&urdf, base, tip).unwrap();
        let x = chain.nominal_params(Vector3::zeros());
        for ((name, o), j) in chain.origins(x.as_slice()).iter().zip(chain.joints()) {
            assert_eq!(name, &j.name);
            assert_eq!(o.xyz, j.origin.xyz);
            assert!(
                (o.rpy - j.origin.rpy).abs().max() < 1e-15,
                "{name}: {} vs {}",
                o.rpy,
                j.origin.rpy
            );
        }
    }
}

#[test]
fn prismatic_offset_moves_the_origin_along_the_axis() {
    let urdf = odd_robot();
    let chain = Chain::new(&urdf, "world", "tip").unwrap();
    let layout = chain.layout();
    let j = chain.joint_index("j3").unwrap();
    let mut x = chain.nominal_params(Vector3::zeros());
    x[layout.offset(j)] = 0.1;
    let o = chain.origins(x.as_slice())[j].1;
    let nominal = chain.joints()[j].origin;
    let shift = nominal.isometry().rotation * chain.joints()[j].axis.into_inner() * 0.1;
    assert!((o.xyz - nominal.xyz - shift).abs().max() < 1e-15);
    assert!((o.rpy - nominal.rpy).abs().max() < 1e-15);
}
