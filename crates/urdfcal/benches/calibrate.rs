//! Whole calibrations on simulated Baxter data.
//!
//! * `lm solve`: Levenberg–Marquardt alone (the kept parameters given) over 31 parameters
//!   (positions, orientations, tool of Baxter's left arm, truth 5 mm / 10 mrad off,
//!   σ = 1 mm), 150 and 100,000 poses;
//! * `calibrate lm`: the same end to end (identifiability analysis, fit, solution check),
//!   and on the paper's Table 1 truth, whose tool point on w2's axis triggers a refit;
//! * `identifiability`: the analysis alone (45 candidates, 150 poses);
//! * `ekf`: the statistical EKF over the same 31 parameters, 150 poses;
//! * `paper trial`: simulate the paper's study (150 + 150 poses, sweeps) and run every
//!   method of `calibrate::compare::paper_methods`;
//! * `kinematics build`: what the per-thread kinematics cache of the LM problem saves
//!   per pose (compare with a pose Jacobian in `benches/kinematics.rs`).
//!
//! `cargo bench -p urdfcal --bench calibrate -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DVector, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use urdfcal::calibrate::compare::paper_methods;
use urdfcal::calibrate::study::run_trial;
use urdfcal::calibrate::{calibrate, identifiability, CalibrateOptions, Method};
use urdfcal::estimate::lm::{solve, LmOptions};
use urdfcal::model::{Chain, Params};
use urdfcal::params::{Registry, Unit};
use urdfcal::problem::{Measurements, PointMeasurements, Problem};
use urdfcal::sim::{paper_robot, simulate, SimOptions, SimRobot, Simulation};
use urdfcal::urdf::Urdf;

fn options(method: Method) -> CalibrateOptions {
    let mut o = CalibrateOptions {
        method,
        ..CalibrateOptions::default()
    };
    o.nonlinear.use_sweeps = false;
    o
}

/// Baxter with 5 mm / 10 mrad errors on the identifiable parameters, `n` poses.
fn baxter(n: usize) -> (Simulation, Vec<usize>) {
    let urdf = Urdf::baxter();
    let chain = Chain::baxter_left_arm();
    let nominal = chain.nominal_params(Vector3::new(0.03, 0.04, 0.1));
    let robot = |truth: Params| SimRobot {
        nominal: urdf.clone(),
        actual_text: String::new(),
        chain: chain.clone(),
        nominal_params: nominal.clone(),
        true_params: truth,
    };
    let sim_opts = SimOptions {
        n_identify: n,
        n_validate: 150,
        ..SimOptions::default()
    };
    let probe = simulate(
        robot(nominal.clone()),
        &SimOptions {
            n_identify: 150,
            ..sim_opts.clone()
        },
    )
    .unwrap();
    let kept = identifiability(&chain, &nominal, &probe.identify, &[], &options(Method::Lm))
        .unwrap()
        .kept;
    let reg = Registry::new(&chain);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut truth = nominal.clone();
    for &i in &kept {
        let d = if reg.params[i].unit == Unit::Metre {
            5e-3
        } else {
            10e-3
        };
        truth[i] += rng.random_range(-d..d);
    }
    (simulate(robot(truth), &sim_opts).unwrap(), kept)
}

fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<f64>().ok())
            })
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn bench_lm(c: &mut Criterion) {
    for n in [150, 100_000] {
        let (sim, kept) = baxter(n);
        let chain = &sim.robot.chain;
        let points = PointMeasurements::new(&sim.identify, vec![1e-3; n]);
        let kinds: Vec<&dyn Measurements> = vec![&points];
        let problem = Problem::new(chain, &sim.robot.nominal_params, kept.clone(), kinds).unwrap();
        let x0 = DVector::from_iterator(
            kept.len(),
            kept.iter().map(|&i| sim.robot.nominal_params[i]),
        );
        let lm_opts = LmOptions {
            sigma: Some(1.0),
            ..LmOptions::default()
        };
        let rep = solve(&problem, &x0, &lm_opts).unwrap();
        let cal = calibrate(
            chain,
            &sim.robot.nominal_params,
            Some(&sim.identify),
            None,
            &options(Method::Lm),
        )
        .unwrap();
        let lm = cal.lm.as_ref().unwrap();
        println!(
            "{n} poses, {} parameters: {:?}, {} trial steps, {} Jacobian passes; calibrate: {:?}, refit {}, peak RSS {:.0} MB",
            kept.len(),
            rep.termination,
            rep.iterations,
            rep.jacobian_evaluations,
            lm.termination,
            lm.refit.is_some(),
            peak_rss_mb()
        );
        let mut group = c.benchmark_group("nonlinear");
        if n > 10_000 {
            group.sample_size(10);
        }
        group.bench_function(
            format!("lm solve, {} params x {n} poses", kept.len()),
            |b| b.iter(|| solve(black_box(&problem), black_box(&x0), &lm_opts).unwrap()),
        );
        group.bench_function(format!("calibrate lm, {n} poses"), |b| {
            b.iter(|| {
                calibrate(
                    chain,
                    &sim.robot.nominal_params,
                    Some(black_box(&sim.identify)),
                    None,
                    &options(Method::Lm),
                )
                .unwrap()
            })
        });
        if n == 150 {
            group.bench_function("identifiability, 45 candidates x 150 poses", |b| {
                b.iter(|| {
                    identifiability(
                        chain,
                        &sim.robot.nominal_params,
                        black_box(&sim.identify),
                        &[],
                        &options(Method::Lm),
                    )
                    .unwrap()
                })
            });
            group.bench_function("calibrate ekf, 150 poses", |b| {
                b.iter(|| {
                    calibrate(
                        chain,
                        &sim.robot.nominal_params,
                        Some(black_box(&sim.identify)),
                        None,
                        &options(Method::Ekf),
                    )
                    .unwrap()
                })
            });
            let params = sim.robot.nominal_params.clone();
            group.bench_function("kinematics build", |b| {
                b.iter(|| chain.kinematics(black_box(params.as_slice())))
            });
        }
        group.finish();
    }
}

fn bench_paper(c: &mut Criterion) {
    let baxter = Urdf::baxter();
    let sim_opts = SimOptions::default();
    let sim = simulate(paper_robot(&baxter, true).unwrap(), &sim_opts).unwrap();
    let cal = calibrate(
        &sim.robot.chain,
        &sim.robot.nominal_params,
        Some(&sim.identify),
        None,
        &options(Method::Lm),
    )
    .unwrap();
    println!(
        "paper table 1, lm: refit {:?}",
        cal.lm
            .as_ref()
            .unwrap()
            .refit
            .as_ref()
            .map(|r| &r.poorly_determined)
    );
    let methods = paper_methods(1e-3);
    let mut group = c.benchmark_group("nonlinear");
    group.sample_size(10);
    group.bench_function("calibrate lm, paper table 1 (refit)", |b| {
        b.iter(|| {
            calibrate(
                &sim.robot.chain,
                &sim.robot.nominal_params,
                Some(black_box(&sim.identify)),
                None,
                &options(Method::Lm),
            )
            .unwrap()
        })
    });
    group.bench_function("paper trial: simulate + paper_methods", |b| {
        b.iter(|| {
            let sim = simulate(paper_robot(&baxter, true).unwrap(), &sim_opts).unwrap();
            run_trial(&sim, &methods, 0, 1e-3)
        })
    });
    group.finish();
}

criterion_group!(benches, bench_lm, bench_paper);
criterion_main!(benches);
