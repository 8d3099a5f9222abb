//! The nonlinear problem's analytic block Jacobians (pose rows and axis-prior rows)
//! against central finite differences, on the test robot (tilted axes, a prismatic
//! joint, fixed joints in between) and on Baxter, at perturbed parameters (offsets and
//! base rotation included).
use crate::nonlinear_common::*;
use nalgebra::{DMatrix, DVector, DVectorViewMut, Matrix3, Unit, Vector3};
use urdfcal::estimate::lm::LeastSquaresProblem;
use urdfcal::model::AxisGeometry;
use urdfcal::model::Chain;
use urdfcal::problem::{AxisPrior, AxisPriors, Measurements, PointMeasurements, Problem};
use urdfcal::urdf::Urdf;

fn check(urdf: &Urdf, base: &str, tip: &str, seed: u64) -> f64 {
    let chain = Chain::new(urdf, base, tip).unwrap();
    let nominal = chain.nominal_params(v3(0.02, -0.03, 0.12));
    let all: Vec<usize> = (0..nominal.len()).collect();
    let params = perturbed(&chain, &nominal, &all, 0.02, 0.2, seed);
    let s = sim(
        robot_with_truth(urdf, chain.clone(), nominal.clone(), params.clone()),
        1e-3,
        6,
        seed,
    );
    let dof = chain.dof();
    // One prior per joint, with some direction and a rank-2 covariance.
    let priors: Vec<AxisPrior> = (0..dof)
        .map(|j| {
            let d = Unit::new_normalize(Vector3::new(0.3, -0.2 + j as f64 * 0.1, 0.9));
            let a = Matrix3::new(1.0, 0.2, 0.0, 0.2, 2.0, 0.1, 0.0, 0.1, 0.5) * 1e-6;
            let p = Matrix3::identity() - d.into_inner() * d.transpose();
            AxisPrior::new(j, s.identify.joints(j % 6).to_vec(), d, &(p * a * p), 1e-5)
        })
        .collect();
    let sigma = vec![1e-3; s.identify.len()];
    let points = PointMeasurements::new(&s.identify, sigma);
    let prior_rows = AxisPriors::new(&chain, &priors);
    let kinds: Vec<&dyn Measurements> = vec![&points, &prior_rows];
    let problem = Problem::new(&chain, &params, all.clone(), kinds).unwrap();
    let x = DVector::from_iterator(all.len(), all.iter().map(|&i| params[i]));
    let n = x.len();
    let mut worst: f64 = 0.0;
    for b in 0..problem.n_blocks() {
        let rows = problem.block_rows(b);
        let mut r = vec![0.0; rows];
        let mut jac = DMatrix::zeros(rows, n);
        problem.eval_block(
            &x,
            b,
            DVectorViewMut::from_slice(&mut r, rows),
            Some(jac.view_mut((0, 0), (rows, n))),
        );
        let mut r_only = vec![0.0; rows];
        problem.eval_block(&x, b, DVectorViewMut::from_slice(&mut r_only, rows), None);
        assert_eq!(r, r_only, "block {b}: residual with and without Jacobian");
        for k in 0..n {
            let h = 1e-6;
            let mut xp = x.clone();
            xp[k] += h;
            let mut xm = x.clone();
            xm[k] -= h;
            let (mut rp, mut rm) = (vec![0.0; rows], vec![0.0; rows]);
            problem.eval_block(&xp, b, DVectorViewMut::from_slice(&mut rp, rows), None);
            problem.eval_block(&xm, b, DVectorViewMut::from_slice(&mut rm, rows), None);
            for i in 0..rows {
                let num = (rp[i] - rm[i]) / (2.0 * h);
                let scale = 1.0 + jac.column(k).amax();
                let e = (num - jac[(i, k)]).abs() / scale;
                assert!(
                    e < 1e-5,
                    "{base}->{tip} block {b} row {i} column {k}: {num} vs {}",
                    jac[(i, k)]
                );
                worst = worst.max(e);
            }
        }
    }
    worst
}

#[test]
fn pose_and_axis_prior_jacobians_match_finite_differences() {
    let w1 = check(&test_robot(), "world", "tool_link", 3);
    let w2 = check(&Urdf::baxter(), "base", "left_wrist", 4);
    // Central differences with h = 1e-6 on residuals of order 1e2 (in σ): ~1e-8.
    assert!(w1 < 1e-6 && w2 < 1e-6, "{w1:e} {w2:e}");
}

#[test]
fn world_axis_is_the_joint_axis_of_the_link_frames() {
    // Independent of the Jacobian: the child link's frame rotates the joint axis.
    let urdf = test_robot();
    let chain = Chain::new(&urdf, "world", "tool_link").unwrap();
    let nominal = chain.nominal_params(v3(0.0, 0.0, 0.1));
    let all: Vec<usize> = (0..nominal.len()).collect();
    let params = perturbed(&chain, &nominal, &all, 0.02, 0.3, 9);
    let kin = chain.kinematics(params.as_slice());
    let geometry = AxisGeometry::new(&chain);
    let q = vec![0.3, -0.4, 0.05, 1.0, -0.7, 0.2];
    let mut frames = Vec::new();
    for j in 0..chain.dof() {
        let z = geometry.world_axis(&kin, params.as_slice(), &q, j, &mut frames, None);
        // Moving the joint itself does not move its axis.
        let mut q2 = q.clone();
        q2[j] += 0.5;
        let z2 = geometry.world_axis(&kin, params.as_slice(), &q2, j, &mut frames, None);
        assert!((z - z2).norm() < 1e-14);
        // A revolute joint's axis is fixed by its own motion: points on it do not move.
        let mut f = Vec::new();
        kin.world_from_links(&q, &mut f);
        let child = chain
            .links()
            .iter()
            .position(|l| l.after_joint == Some(j))
            .unwrap();
        let axis = f[child].rotation * chain.joints()[j].axis.into_inner();
        assert!((axis - z).norm() < 1e-14);
        assert!((z.norm() - 1.0).abs() < 1e-14);
    }
}
