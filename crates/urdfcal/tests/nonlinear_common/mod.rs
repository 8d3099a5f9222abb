//! Helpers of the nonlinear-calibration tests: simulated robots and data.
#![allow(dead_code)]

use nalgebra::{DVector, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::calibrate::{calibrate, CalibrateOptions, Calibration, Method};
use urdfcal::model::{Chain, Params};
use urdfcal::params::{Group, Registry, Unit};
use urdfcal::sim::{simulate, SimOptions, SimRobot, Simulation};
use urdfcal::urdf::Urdf;

pub fn test_robot() -> Urdf {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/test_robot.urdf");
    Urdf::from_file(&path).expect("test robot parses")
}

/// A robot whose truth is `truth` (full vector) on `chain` of `urdf`.
pub fn robot_with_truth(urdf: &Urdf, chain: Chain, nominal: Params, truth: Params) -> SimRobot {
    SimRobot {
        nominal: urdf.clone(),
        actual_text: String::new(),
        chain,
        nominal_params: nominal,
        true_params: truth,
    }
}

/// Simulated data with noise σ (metres), `n` identification and validation poses.
pub fn sim(robot: SimRobot, sigma: f64, n: usize, seed: u64) -> Simulation {
    simulate(
        robot,
        &SimOptions {
            n_identify: n,
            n_validate: n,
            noise_m: sigma,
            tracker_noise_m: if sigma > 0.0 { 2e-5 } else { 0.0 },
            seed,
            ..SimOptions::default()
        },
    )
    .expect("simulation")
}

pub fn lm_options(groups: &[Group], sweeps: bool) -> CalibrateOptions {
    let mut o = CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = groups.to_vec();
    o.nonlinear.use_sweeps = sweeps;
    o
}

pub fn run(sim: &Simulation, opts: &CalibrateOptions) -> Calibration {
    calibrate(
        &sim.robot.chain,
        &sim.robot.nominal_params,
        Some(&sim.identify),
        Some(&sim.sweeps),
        opts,
    )
    .expect("calibration")
}

/// Largest |estimate − truth| over `indices`, with the parameter's name.
pub fn worst(
    chain: &Chain,
    a: &DVector<f64>,
    b: &DVector<f64>,
    indices: &[usize],
) -> (f64, String) {
    let reg = Registry::new(chain);
    indices
        .iter()
        .map(|&i| ((a[i] - b[i]).abs(), reg.params[i].name.clone()))
        .fold((0.0, String::new()), |w, x| if x.0 > w.0 { x } else { w })
}

/// Largest tool-point difference of two parameter vectors over `n` random joint vectors.
pub fn fk_difference(
    chain: &Chain,
    a: &DVector<f64>,
    b: &DVector<f64>,
    n: usize,
    seed: u64,
) -> f64 {
    let (ka, kb) = (
        chain.kinematics(a.as_slice()),
        chain.kinematics(b.as_slice()),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let q: Vec<f64> = chain
                .joints()
                .iter()
                .map(|j| match j.limit {
                    Some(l) if l.upper > l.lower => rng.random_range(l.lower..l.upper),
                    _ => rng.random_range(-3.0..3.0),
                })
                .collect();
            (ka.tool_position(&q) - kb.tool_position(&q)).norm()
        })
        .fold(0.0, f64::max)
}

/// `nominal` with uniform perturbations of ± `dt` m / ± `dr` rad on the slots `which`.
pub fn perturbed(
    chain: &Chain,
    nominal: &Params,
    which: &[usize],
    dt: f64,
    dr: f64,
    seed: u64,
) -> Params {
    let reg = Registry::new(chain);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = nominal.clone();
    for &i in which {
        let d = match reg.params[i].unit {
            Unit::Metre => dt,
            Unit::Radian => dr,
            // Compliances and the payload mass (after the geometry): left alone.
            _ => continue,
        };
        p[i] += rng.random_range(-d..d);
    }
    p
}

pub fn v3(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}
