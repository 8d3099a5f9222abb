//! Compensation (`urdfcal::compensate`): the composite Jacobian against finite
//! differences, noise-free calibrate-then-compensate checked on the true arm, the
//! compliant arm checked with the gravity torques of `model::gravity` (not the
//! compliance model's), refusals by name and joint limits.

use nalgebra::{Matrix6xX, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::compensate::ik::{self, joint_bounds};
use urdfcal::compensate::{
    compensate, compensate_goal, models_of_report, ArmModel, CompensateOptions, Goal, TargetFrame,
};
use urdfcal::data::{PoseSet, ReadOptions, TargetRows, TargetSet};
use urdfcal::model::gravity::gravity_torques;
use urdfcal::model::{so3, Chain, ComplianceModel, Params};
use urdfcal::sim::{joint_ranges, paper_robot, simulate, uniform_joints, SimOptions};
use urdfcal::urdf::Urdf;
use urdfcal::{calibrate, CalibrateOptions, Method};

const C: [f64; 7] = [0.0, 1.2e-3, 1.0e-3, 1.5e-3, 2.0e-3, 4.0e-3, 0.0];
const G: [f64; 3] = [0.0, 0.0, -9.81];

/// Joint vectors uniform in the middle 80 % of each range (seeded).
fn inner_joints(chain: &Chain, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let ranges: Vec<(f64, f64)> = joint_ranges(chain)
        .into_iter()
        .map(|(lo, hi)| (lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut q = Vec::new();
    (0..n)
        .map(|_| {
            uniform_joints(&ranges, &mut rng, &mut q);
            q.clone()
        })
        .collect()
}

/// A perturbed Baxter left arm with compliances `C`.
fn compliant_arm() -> (Urdf, Chain, Params, ComplianceModel) {
    let urdf = Urdf::baxter();
    let chain = Chain::new(&urdf, "base", "left_hand_link").unwrap();
    let mut p = chain.nominal_params(Vector3::new(0.02, 0.0, 0.1));
    let layout = chain.layout();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for j in 0..chain.dof() {
        for k in 0..7 {
            let s = layout.origin_xyz(j) + k;
            p[s] += 2e-3 * (rng.random::<f64>() - 0.5);
        }
        p[layout.compliance(j)] = C[j];
    }
    let m = ComplianceModel::new(&urdf, &chain, Vector3::from(G), None).unwrap();
    (urdf, chain, p, m)
}

#[test]
fn composite_jacobian_matches_finite_differences() {
    let (_, chain, p, m) = compliant_arm();
    for compliant in [false, true] {
        let model = if compliant {
            ArmModel::new(&chain, p.clone(), Some(m.clone()))
        } else {
            ArmModel::rigid(&chain, p.clone())
        };
        assert_eq!(model.compliance().is_some(), compliant);
        let mut worst: f64 = 0.0;
        for q in inner_joints(&chain, 5, 1) {
            let mut jac = Matrix6xX::zeros(0);
            model.jacobian(&q, &mut jac);
            let h = 1e-6;
            for j in 0..q.len() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                let (a, b) = (model.pose(&qp), model.pose(&qm));
                let dp = (a.tool - b.tool) / (2.0 * h);
                let rel = a.tip.rotation * b.tip.rotation.inverse();
                let dr = so3::log(rel.to_rotation_matrix().matrix()) / (2.0 * h);
                for r in 0..3 {
                    worst = worst.max((jac[(r, j)] - dp[r]).abs());
                    worst = worst.max((jac[(r + 3, j)] - dr[r]).abs());
                }
            }
        }
        println!("compliant {compliant}: max |J - J_fd| = {worst:.3e}");
        assert!(worst < 1e-7, "compliant {compliant}: {worst}");
    }
    // The compliance term matters: the compliant Jacobian differs from the rigid one
    // at the standing pose by more than the check's tolerance.
    let q = &inner_joints(&chain, 1, 2)[0];
    let cm = ArmModel::new(&chain, p.clone(), Some(m));
    let mut jc = Matrix6xX::zeros(0);
    let s = cm.jacobian(q, &mut jc);
    let mut jr = Matrix6xX::zeros(0);
    ArmModel::rigid(&chain, p).jacobian(&s.standing, &mut jr);
    assert!((jc - jr).amax() > 1e-4);
}

/// The paper's Baxter simulated without noise and calibrated by `lm`.
fn calibrated_paper() -> (urdfcal::sim::Simulation, CalibrationReport) {
    let robot = paper_robot(&Urdf::baxter(), false).unwrap();
    let sim = simulate(
        robot,
        &SimOptions {
            n_identify: 80,
            n_validate: 20,
            noise_m: 0.0,
            tracker_noise_m: 0.0,
            ..SimOptions::default()
        },
    )
    .unwrap();
    let chain = &sim.robot.chain;
    let opts = CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    };
    let cal = calibrate(
        chain,
        &sim.robot.nominal_params,
        Some(&sim.identify),
        None,
        &opts,
    )
    .unwrap();
    let report = CalibrationReport::new(chain, &cal, None, 1e-3, Some(&sim.identify), None);
    (sim, report)
}

#[test]
fn noise_free_calibration_compensates_the_true_arm_to_far_below_0_01_mm() {
    let (sim, report) = calibrated_paper();
    let chain = &sim.robot.chain;
    let (nominal, cal) =
        models_of_report(&report, &sim.robot.nominal, chain, None, TargetFrame::Base).unwrap();
    let truth = ArmModel::rigid(chain, sim.robot.true_params.clone()).without_base();
    let opts = CompensateOptions::default();
    let bounds = joint_bounds(&cal);
    // Joint targets planned with the nominal model; point targets the true arm reaches.
    let planned = inner_joints(chain, 25, 7);
    let names = chain.joint_names();
    let qflat: Vec<f64> = planned.iter().flatten().copied().collect();
    let names_s = names.iter().map(|s| s.to_string()).collect();
    let joints = TargetSet {
        file: "planned".into(),
        rows: TargetRows::Joints(Box::new(PoseSet::unmeasured("planned", names_s, qflat))),
        names: None,
        lines: (2..27).collect(),
        ignored_columns: vec![],
    };
    let points: Vec<Vector3<f64>> = inner_joints(chain, 25, 8)
        .iter()
        .map(|q| truth.pose(q).tool)
        .collect();
    let point_set = TargetSet {
        file: "points".into(),
        rows: TargetRows::Points {
            positions: points.clone(),
            orientations: vec![],
        },
        names: None,
        lines: (2..27).collect(),
        ignored_columns: vec![],
    };
    for (kind, set) in [("joints", &joints), ("points", &point_set)] {
        let res = compensate(&nominal, &cal, set, &opts);
        let (mut worst, mut before, mut worst_model): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for (i, r) in res.iter().enumerate() {
            assert!(r.refused.is_none(), "{kind} {i}: {:?}", r.refused);
            for (k, &(lo, hi)) in bounds.iter().enumerate() {
                assert!((lo..=hi).contains(&r.solution.q[k]));
            }
            let target = match kind {
                "joints" => nominal.pose(&planned[i]).tool,
                _ => points[i],
            };
            assert!((r.goal.position - target).norm() == 0.0);
            // The true arm at the command, and at the uncompensated nominal command.
            worst = worst.max((truth.pose(&r.solution.q).tool - target).norm());
            before = before.max((truth.pose(&r.nominal_q).tool - target).norm());
            worst_model = worst_model.max(r.solution.position_error_m);
        }
        println!(
            "{kind}: true arm max error {:.3e} mm compensated, {:.3} mm at the nominal commands (model {:.3e} mm)",
            worst * 1e3,
            before * 1e3,
            worst_model * 1e3
        );
        assert!(worst < 1e-8, "{kind}: {worst}");
        assert!(
            before > 1e-3,
            "{kind}: the nominal commands miss by {before}"
        );
    }
    // Joint targets with the nominal tip orientation kept too (6 constraints).
    let six = CompensateOptions {
        joint_orientation: true,
        ..opts
    };
    // A nominal pose may lie beyond what the calibrated arm reaches (near full
    // extension its links are other lengths): a refused target must be unreachable
    // from 64 further starts too.
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut refused = 0;
    for (i, r) in compensate(&nominal, &cal, &joints, &six).iter().enumerate() {
        if let Some(why) = &r.refused {
            refused += 1;
            let alt = urdfcal::compensate::nominal_solution(
                &cal,
                &r.goal,
                &CompensateOptions { seeds: 64, ..six },
            );
            println!(
                "joint target {i} with orientation refused: {why}; best of 65 starts {:.4} mm",
                alt.position_error_m * 1e3
            );
            assert!(
                alt.position_error_m > six.tolerance_m,
                "{i}: reachable from other starts"
            );
            continue;
        }
        let want = nominal.pose(&planned[i]);
        let got = cal.pose(&r.solution.q);
        worst.0 = worst
            .0
            .max((truth.pose(&r.solution.q).tool - want.tool).norm());
        worst.1 = worst
            .1
            .max((got.tip.rotation * want.tip.rotation.inverse()).angle());
    }
    println!(
        "joints with orientation: {} of 25 reached, true arm max {:.3e} mm, model orientation max {:.3e} mrad",
        25 - refused,
        worst.0 * 1e3,
        worst.1 * 1e3
    );
    assert!(refused <= 3, "{refused} refused");
    assert!(worst.0 < 1e-8 && worst.1 < 1e-9, "{worst:?}");
}

#[test]
fn point_targets_with_orientation_are_reached_in_position_and_orientation() {
    let (_, chain, p, m) = compliant_arm();
    let cal = ArmModel::new(&chain, p.clone(), Some(m));
    let nominal = ArmModel::rigid(&chain, chain.nominal_params(p.tool()));
    let opts = CompensateOptions::default();
    for q in inner_joints(&chain, 6, 11) {
        let s = cal.pose(&q);
        let goal = Goal {
            position: s.tool,
            orientation: Some(s.tip.rotation),
        };
        let n = urdfcal::compensate::nominal_solution(&nominal, &goal, &opts);
        assert!(
            n.position_error_m < 1e-9,
            "nominal IK {}",
            n.position_error_m
        );
        let r = compensate_goal(n.q, goal, &cal, &opts);
        assert!(r.refused.is_none(), "{:?}", r.refused);
        let e = r.solution.orientation_error_rad.unwrap();
        assert!(r.solution.position_error_m < 1e-10 && e < 1e-10, "{r:?}");
    }
}

#[test]
fn compliant_arm_reaches_targets_by_independent_torques() {
    let (urdf, chain, p, m) = compliant_arm();
    let cal = ArmModel::new(&chain, p.clone(), Some(m));
    let nominal = ArmModel::rigid(&chain, chain.nominal_params(p.tool()));
    let rigid_kin = chain.kinematics(p.as_slice());
    let opts = CompensateOptions::default();
    let (mut worst, mut sag): (f64, f64) = (0.0, 0.0);
    for q in inner_joints(&chain, 20, 5) {
        let target = nominal.pose(&q).tool;
        let r = compensate_goal(
            q.clone(),
            Goal {
                position: target,
                orientation: None,
            },
            &cal,
            &opts,
        );
        assert!(r.refused.is_none(), "{:?}", r.refused);
        // The true arm: joints at q − C τ(q), τ from model::gravity.
        let stand = |q: &[f64]| {
            let tau =
                gravity_torques(&urdf, &chain, p.as_slice(), q, Vector3::from(G), None).unwrap();
            let qd: Vec<f64> = (0..7).map(|i| q[i] - C[i] * tau[i]).collect();
            rigid_kin.tool_position(&qd)
        };
        worst = worst.max((stand(&r.solution.q) - target).norm());
        // Without the compliance term, the rigid calibrated model's command sags.
        let rigid = ArmModel::rigid(&chain, {
            let mut pr = p.clone();
            for j in 0..7 {
                pr[chain.layout().compliance(j)] = 0.0;
            }
            pr
        });
        let rr = compensate_goal(
            q,
            Goal {
                position: target,
                orientation: None,
            },
            &rigid,
            &opts,
        );
        sag = sag.max((stand(&rr.solution.q) - target).norm());
    }
    println!(
        "compliant: true arm max error {:.3e} mm; rigid compensation leaves {:.3} mm",
        worst * 1e3,
        sag * 1e3
    );
    assert!(worst < 1e-8, "{worst}");
    assert!(sag > 1e-4, "{sag}");
}

const PLANAR: &str = r#"<robot name="planar">
  <link name="base"/> <link name="l1"/> <link name="l2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

#[test]
fn unreachable_targets_are_refused_with_the_reason_and_limits_hold() {
    let urdf = Urdf::parse(PLANAR, "planar.urdf").unwrap();
    let chain = Chain::new(&urdf, "base", "l2").unwrap();
    let model = ArmModel::rigid(&chain, chain.nominal_params(Vector3::new(1.0, 0.0, 0.0)));
    let opts = CompensateOptions::default();
    let bounds = joint_bounds(&model);
    assert_eq!(bounds, vec![(-3.0, 3.0), (0.0, 1.0)]);
    let goal = |x: f64, y: f64| Goal {
        position: Vector3::new(x, y, 0.0),
        orientation: None,
    };
    // Reachable: j2 = 0.5.
    let p = model.pose(&[0.3, 0.5]).tool;
    let r = compensate_goal(vec![0.0, 0.2], goal(p.x, p.y), &model, &opts);
    assert!(r.refused.is_none(), "{:?}", r.refused);
    assert!((r.solution.q[1] - 0.5).abs() < 1e-9, "{:?}", r.solution.q);
    // Beyond the arm's length: out of reach.
    let r = compensate_goal(vec![0.0, 0.2], goal(3.0, 0.0), &model, &opts);
    let why = r.refused.unwrap();
    assert!(why.contains("out of reach") || why.contains("j2"), "{why}");
    // Needs j2 = 1.5 (distance 2 cos 0.75 from the base): held at j2's upper limit.
    let p = model.pose(&[0.0, 1.5]).tool;
    let r = compensate_goal(vec![0.0, 0.5], goal(p.x, p.y), &model, &opts);
    let why = r.refused.clone().unwrap();
    assert!(why.contains("joint limit of j2"), "{why}");
    assert_eq!(r.solution.q[1], 1.0);
    assert!(r.solution.position_error_m > 0.1);
    let s = ik::solve(
        &model,
        &goal(p.x, p.y),
        &[0.0, 5.0],
        &bounds,
        &Default::default(),
    );
    assert!(s.q[1] <= 1.0 && s.at_limit == vec![1]);
}

#[test]
fn targets_file_points_joints_and_bad_inputs() {
    let names = ["j1", "j2"];
    let o = ReadOptions::default();
    let t = TargetSet::read_with(
        &b"target,x,y,z,qx,qy,qz,qw\na,1,0,0,0,0,0,1\nb,0,1,0,0,0,0.7071068,0.7071068\n"[..],
        "t.csv",
        &names,
        &o,
    )
    .unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!(t.name(1), "b");
    let TargetRows::Points {
        positions,
        orientations,
    } = &t.rows
    else {
        panic!()
    };
    assert_eq!(positions[1], Vector3::new(0.0, 1.0, 0.0));
    assert!((orientations[1].angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    let t = TargetSet::read_with(&b"j1,j2,note\n0.1,0.2,x\n"[..], "j.csv", &names, &o).unwrap();
    assert_eq!(t.name(0), "line 2");
    assert_eq!(t.ignored_columns, vec!["note".to_string()]);
    assert!(matches!(&t.rows, TargetRows::Joints(p) if p.joints(0) == [0.1, 0.2]));
    for (text, want) in [
        ("j1,j2,x,y,z\n0,0,1,1,1\n", "both joint columns and x,y,z"),
        ("a,b\n1,2\n", "missing column 'x'"),
        ("x,y\n1,2\n", "missing column 'z'"),
        ("x,y,z,qx\n1,2,3,0\n", "missing column 'qy'"),
        (
            "x,y,z,qx,qy,qz,qw\n1,2,3,0,0,0,2\n",
            "t.csv:2: column 'qx,qy,qz,qw'",
        ),
        ("x,y,z\n1,2,3000\n", "t.csv:2: column 'z'"),
        ("x,y,z\n1,2,nan\n", "t.csv:2: column 'z'"),
        ("target,x,y,z\n,1,2,3\n", "empty target name"),
        ("x,y,z\n", "no data rows"),
        ("j1\n0.1\n", "missing column 'j2'"),
    ] {
        let e = TargetSet::read_with(text.as_bytes(), "t.csv", &names, &o)
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{text:?}: {e}");
    }
}
