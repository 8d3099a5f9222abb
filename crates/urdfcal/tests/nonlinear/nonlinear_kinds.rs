//! A measurement kind of the test's own: distances from fixed tracker stations to the
//! tool point (as a multilateration laser tracker measures), added to the measurement
//! model through [`Measurements`] alone. Its blocks' Jacobians through [`Problem`]
//! match central differences, and LM recovers a noise-free truth from distances only,
//! and from distances and points together.
use crate::nonlinear_common::*;
use nalgebra::{DMatrix, DVector, DVectorViewMut, Vector3};
use urdfcal::calibrate::identifiability;
use urdfcal::data::PoseSet;
use urdfcal::estimate::lm::{solve, LeastSquaresProblem, LmOptions};
use urdfcal::model::{Chain, Params};
use urdfcal::params::Group;
use urdfcal::problem::{BlockJacobian, Measurements, ModelAt, PointMeasurements, Problem};
use urdfcal::sim::Simulation;
use urdfcal::urdf::Urdf;

/// Distances `d_ik = ‖p(q_i) − c_k‖` from every station `c_k` (measurement frame) at
/// every pose: one block of `stations` rows per pose, `r = (‖p − c‖ − d) / σ`.
struct Distances<'a> {
    poses: &'a PoseSet,
    stations: Vec<Vector3<f64>>,
    measured: Vec<Vec<f64>>,
    sigma: f64,
}

impl<'a> Distances<'a> {
    /// Noise-free distances of the true model at the poses.
    fn of_truth(chain: &Chain, truth: &Params, poses: &'a PoseSet, sigma: f64) -> Distances<'a> {
        let stations = vec![
            Vector3::new(2.0, 0.0, 0.5),
            Vector3::new(0.0, 2.0, 0.3),
            Vector3::new(-1.5, -1.5, 1.0),
            Vector3::new(0.5, -2.0, -0.5),
        ];
        let kin = chain.kinematics(truth.as_slice());
        let measured = (0..poses.len())
            .map(|i| {
                let p = kin.tool_position(poses.joints(i));
                stations.iter().map(|c| (p - c).norm()).collect()
            })
            .collect();
        Distances {
            poses,
            stations,
            measured,
            sigma,
        }
    }
}

impl Measurements for Distances<'_> {
    fn kind(&self) -> &'static str {
        "station distances"
    }

    fn n_blocks(&self) -> usize {
        self.poses.len()
    }

    fn block_rows(&self, _block: usize) -> usize {
        self.stations.len()
    }

    fn check(&self, chain: &Chain) -> Result<(), String> {
        if self.poses.dof() == chain.dof() {
            Ok(())
        } else {
            Err("the poses are another chain's".into())
        }
    }

    fn eval(
        &self,
        model: &ModelAt<'_>,
        block: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<BlockJacobian<'_>>,
    ) {
        let q = self.poses.joints(block);
        let mut full = nalgebra::Matrix3xX::zeros(model.params.len());
        let p = model.kin.position_jacobian(q, &mut full);
        let mut jac = jac;
        for (k, c) in self.stations.iter().enumerate() {
            let v = p - c;
            let d = v.norm();
            r[k] = (d - self.measured[block][k]) / self.sigma;
            if let Some(BlockJacobian { kept, jac }) = jac.as_mut() {
                let u = v / d;
                for (col, &i) in kept.iter().enumerate() {
                    jac[(k, col)] = u.dot(&full.column(i)) / self.sigma;
                }
            }
        }
    }
}

/// Baxter with a perturbed truth on the parameters the poses identify.
fn setup(seed: u64) -> (Simulation, Vec<usize>) {
    let chain = Chain::baxter_left_arm();
    let nominal = chain.nominal_params(v3(0.02, 0.03, 0.12));
    let probe = sim(
        robot_with_truth(
            &Urdf::baxter(),
            chain.clone(),
            nominal.clone(),
            nominal.clone(),
        ),
        0.0,
        60,
        seed,
    );
    let opts = lm_options(&[Group::Positions, Group::Orientations, Group::Tool], false);
    let kept = identifiability(&chain, &nominal, &probe.identify, &[], &opts)
        .unwrap()
        .kept;
    let truth = perturbed(&chain, &nominal, &kept, 3e-3, 5e-3, seed);
    let s = sim(
        robot_with_truth(&Urdf::baxter(), chain, nominal, truth),
        0.0,
        60,
        seed,
    );
    (s, kept)
}

#[test]
fn a_new_measurement_kind_has_exact_jacobians() {
    let (s, kept) = setup(3);
    let chain = &s.robot.chain;
    let d = Distances::of_truth(chain, &s.robot.true_params, &s.identify, 1e-4);
    let kinds: Vec<&dyn Measurements> = vec![&d];
    // At a point away from the truth, so the residuals are not zero.
    let at = perturbed(chain, &s.robot.nominal_params, &kept, 1e-2, 2e-2, 9);
    let problem = Problem::new(chain, &at, kept.clone(), kinds).unwrap();
    let x = at.select(&kept);
    let n = x.len();
    let rows = problem.block_rows(0);
    assert_eq!(rows, 4);
    let mut worst: f64 = 0.0;
    for b in [0, 7, 59] {
        let mut r = vec![0.0; rows];
        let mut jac = DMatrix::zeros(rows, n);
        problem.eval_block(
            &x,
            b,
            DVectorViewMut::from_slice(&mut r, rows),
            Some(jac.view_mut((0, 0), (rows, n))),
        );
        assert!(r.iter().any(|v| v.abs() > 1.0), "{r:?}");
        for k in 0..n {
            let h = 1e-7;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += h;
            xm[k] -= h;
            let (mut rp, mut rm) = (vec![0.0; rows], vec![0.0; rows]);
            problem.eval_block(&xp, b, DVectorViewMut::from_slice(&mut rp, rows), None);
            problem.eval_block(&xm, b, DVectorViewMut::from_slice(&mut rm, rows), None);
            for i in 0..rows {
                let num = (rp[i] - rm[i]) / (2.0 * h);
                let e = (num - jac[(i, k)]).abs() / (1.0 + jac.column(k).amax());
                worst = worst.max(e);
            }
        }
    }
    assert!(worst < 1e-5, "largest Jacobian error {worst:e}");
}

#[test]
fn lm_recovers_the_truth_from_a_new_measurement_kind() {
    let (s, kept) = setup(4);
    let chain = &s.robot.chain;
    let truth = &s.robot.true_params;
    let nominal = &s.robot.nominal_params;
    let d = Distances::of_truth(chain, truth, &s.identify, 1e-4);
    let lm = |kinds: Vec<&dyn Measurements>| -> DVector<f64> {
        let problem = Problem::new(chain, nominal, kept.clone(), kinds).unwrap();
        let rep = solve(
            &problem,
            &problem.select(nominal),
            &LmOptions {
                sigma: Some(1.0),
                ..LmOptions::default()
            },
        )
        .unwrap();
        assert!(rep.termination.converged(), "{:?}", rep.termination);
        let full = problem.full(rep.x.as_slice());
        (&full - truth).abs()
    };
    // Distances alone (the stations are in the base frame, so nothing is lost).
    let e = lm(vec![&d]);
    assert!(e.amax() < 1e-9, "distances only: {:e}", e.amax());
    // Distances and points (the same poses, measured both ways) in one estimate.
    let points = PointMeasurements::new(&s.identify, vec![1e-3; s.identify.len()]);
    let e = lm(vec![&d, &points]);
    assert!(e.amax() < 1e-9, "distances and points: {:e}", e.amax());
    // Wrong distances are seen: the same fit on distances of another truth misses.
    let other = perturbed(chain, nominal, &kept, 3e-3, 5e-3, 99);
    let wrong = Distances::of_truth(chain, &other, &s.identify, 1e-4);
    assert!(lm(vec![&wrong]).amax() > 1e-4);
}
