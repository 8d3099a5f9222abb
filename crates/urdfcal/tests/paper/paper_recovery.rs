//! Noise-free recovery on the paper's Table 3 scenario, and the statistical Kalman
//! filter against least squares on noisy data.
//!
//! Table 3's truth keeps every along-axis coordinate at its nominal value, so the 17
//! identifiable parameters are the whole difference: noise-free poses must give them
//! back exactly (to 1e-9 m), and the calibrated model must then predict the noise-free
//! validation positions to 1e-9 m.

use urdfcal::calibrate::{calibrate, CalibrateOptions, Calibration, KfConfig, KfPreset, Method};
use urdfcal::params::scheme::paper_scheme;
use urdfcal::params::Registry;
use urdfcal::report::PoseErrors;
use urdfcal::sim::{paper_robot, simulate, SimOptions, Simulation};
use urdfcal::urdf::Urdf;

fn table3(noise_m: f64, seed: u64) -> Simulation {
    let robot = paper_robot(&Urdf::baxter(), false).unwrap();
    simulate(
        robot,
        &SimOptions {
            noise_m,
            seed,
            ..SimOptions::default()
        },
    )
    .unwrap()
}

fn run(sim: &Simulation, method: Method, kf: KfConfig) -> Calibration {
    let opts = CalibrateOptions {
        method,
        kf,
        ..CalibrateOptions::default()
    };
    calibrate(
        &sim.robot.chain,
        &sim.robot.nominal_params,
        Some(&sim.identify),
        Some(&sim.sweeps),
        &opts,
    )
    .unwrap()
}

#[test]
fn table3_truth_differs_only_in_identifiable_parameters() {
    let sim = table3(0.0, 0);
    let r = &sim.robot;
    let s = paper_scheme(&r.chain);
    let reg = Registry::new(&r.chain);
    for i in 0..r.true_params.len() {
        let d = (r.true_params[i] - r.nominal_params[i]).abs();
        if !s.identifiable.contains(&i) {
            assert!(d < 1e-12, "{} differs by {d}", reg.params[i].name);
        }
    }
    // ... and the difference is large (the test below is not vacuous).
    let moved = s
        .identifiable
        .iter()
        .filter(|&&i| (r.true_params[i] - r.nominal_params[i]).abs() > 1e-3)
        .count();
    assert!(moved >= 12, "{moved}");
}

#[test]
fn noise_free_lsq_and_statistical_kf_recover_all_17_parameters() {
    let sim = table3(0.0, 3);
    assert!(
        sim.identify.sigma().is_none(),
        "noise-free poses carry no sigma column"
    );
    let reg = Registry::new(&sim.robot.chain);
    for (method, kf) in [
        (Method::Lsq, KfConfig::default()),
        (Method::Kf, KfConfig::preset(KfPreset::Statistical)),
    ] {
        let cal = run(&sim, method, kf);
        assert_eq!(cal.estimated.len(), 17);
        let mut worst: f64 = 0.0;
        for &i in &cal.estimated {
            let e = (cal.params[i] - sim.robot.true_params[i]).abs();
            assert!(
                e < 1e-9,
                "{:?}: {} off by {e:e} m",
                method,
                reg.params[i].name
            );
            worst = worst.max(e);
        }
        // The whole vector equals the truth (orientations and fixed coordinates too).
        let all = (&cal.params - &sim.robot.true_params).amax();
        assert!(all < 1e-9, "{method:?}: {all:e}");
        let kin = sim.robot.chain.kinematics(cal.params.as_slice());
        let v = PoseErrors::of(&kin, &sim.validate).summary();
        let vt = v.vs_truth.expect("simulated poses have the truth");
        assert!(
            vt.max_m < 1e-9,
            "{method:?}: validation vs truth {:e}",
            vt.max_m
        );
        // Noise-free: the measurements are the truth.
        assert!(v.vs_measured.max_m < 1e-9);
        // The nominal model is far off (the check can fail).
        let before = PoseErrors::of(
            &sim.robot
                .chain
                .kinematics(sim.robot.nominal_params.as_slice()),
            &sim.validate,
        )
        .summary();
        assert!(before.vs_measured.mean_m > 5e-3);
        // Measured (seed 3): lsq 3.9e-16 m (validation 7.4e-16 m); statistical kf
        // 7.6e-11 m (validation 2.2e-10 m; the bias of the vague prior P0 = 1 m²).
        assert!(worst < 1e-9);
    }
}

#[test]
fn statistical_kf_equals_lsq_on_noisy_data() {
    for seed in [0, 1, 2] {
        let sim = table3(1e-3, seed);
        let lsq = run(&sim, Method::Lsq, KfConfig::default());
        let kf = run(&sim, Method::Kf, KfConfig::preset(KfPreset::Statistical));
        assert_eq!(lsq.estimated, kf.estimated);
        let d = (&lsq.params - &kf.params).amax();
        assert!(d < 1e-9, "seed {seed}: kf - lsq = {d:e} m");
        // And both moved away from the truth by the noise (σ = 1 mm): they are not
        // trivially equal to it.
        let e = (&lsq.params - &sim.robot.true_params).amax();
        assert!(e > 1e-5, "seed {seed}: {e:e}");
        // Both report a covariance, and it is the same.
        let (cl, ck) = (lsq.covariance.unwrap(), kf.covariance.unwrap());
        let rel = (&cl - &ck).amax() / cl.amax();
        assert!(
            rel < 1e-6,
            "seed {seed}: covariances differ by {rel:e} (relative)"
        );
    }
}

#[test]
fn paper_kf_settings_do_not_recover_the_truth() {
    // The paper's P0 = Q = 1e-4, R = 1e-2: the random walk keeps the gain up and the
    // estimate converges only slowly, so even noise-free data leave an error far above
    // 1e-9 (the recovery check above can fail for a filter that is not least squares).
    let sim = table3(0.0, 3);
    let cal = run(&sim, Method::Kf, KfConfig::preset(KfPreset::Paper));
    let e = (&cal.params - &sim.robot.true_params).amax();
    // Measured (seed 3): 3.0e-6 m.
    assert!(e > 1e-7 && e < 1e-3, "{e:e}");
    assert!(
        cal.covariance.is_none(),
        "P is no covariance with these settings"
    );
}

#[test]
fn noise_free_lsq_on_a_chain_with_tilted_axes_and_a_prismatic_joint() {
    // The test robot (tilted axes, prismatic j3), every translation and the tool
    // perturbed by 2 mm, orientations exact: the along-axis slides (and j3's whole
    // origin) are invisible, so the scheme's 13 parameters reproduce the truth's end
    // points exactly. Before the scheme fixed j3's whole origin, its columns were
    // rank-deficient (13 of 15).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_robot.urdf");
    let urdf = Urdf::from_file(std::path::Path::new(path)).unwrap();
    let tool = nalgebra::Vector3::new(0.01, 0.02, 0.05);
    let robot =
        urdfcal::sim::random_robot(&urdf, "world", "tool_link", tool, 2e-3, 0.0, 9).unwrap();
    let opts = SimOptions {
        noise_m: 0.0,
        sweep_points: 10,
        ..SimOptions::default()
    };
    let sim = simulate(robot, &opts).unwrap();
    let cal = run(&sim, Method::Lsq, KfConfig::default());
    assert_eq!(cal.estimated.len(), 13);
    let kin = sim.robot.chain.kinematics(cal.params.as_slice());
    let v = PoseErrors::of(&kin, &sim.validate)
        .summary()
        .vs_truth
        .unwrap();
    assert!(v.max_m < 1e-9, "{:e}", v.max_m);
    let before = PoseErrors::of(
        &sim.robot
            .chain
            .kinematics(sim.robot.nominal_params.as_slice()),
        &sim.validate,
    )
    .summary();
    assert!(before.vs_measured.mean_m > 1e-3);
}
