//! Each effect of the twin on its own, checked against a recomputation that does not
//! share the simulator's code (forward kinematics and gravity torques called directly).

use nalgebra::Vector3;
use urdfcal::model::gravity::gravity_torques;
use urdfcal::model::Params;
use urdfcal::sim::twin::*;
use urdfcal::sim::{simulate, SimOptions, SimRobot, Simulation};
use urdfcal::urdf::Urdf;

pub fn robot(frame: Option<[f64; 6]>) -> SimRobot {
    let r = paper_experiment_robot(&Urdf::baxter()).unwrap();
    let f = frame.unwrap_or([0.0; 6]);
    with_tracker_frame(
        r,
        &Vector3::new(f[0], f[1], f[2]),
        &Vector3::new(f[3], f[4], f[5]),
    )
}

pub fn twin(effects: &[Effect], frame: Option<[f64; 6]>, seed: u64) -> Simulation {
    let opts = SimOptions {
        seed,
        ..SimOptions::default()
    };
    let t = TwinOptions {
        effects: effects.to_vec(),
        ..TwinOptions::default()
    };
    simulate_twin(robot(frame), &Urdf::baxter(), &opts, &t)
        .unwrap()
        .0
}

/// The largest distance between the measured points and `fk(link(q_recorded, k))`.
fn worst(s: &Simulation, link: &dyn Fn(&[f64], usize) -> Vec<f64>) -> f64 {
    let kin = s.robot.chain.kinematics(s.robot.true_params.as_slice());
    let mut w: f64 = 0.0;
    for set in [&s.identify, &s.validate] {
        for i in 0..set.len() {
            let p = kin.tool_position(&link(set.joints(i), i));
            w = w.max((p - set.measured()[i]).norm());
        }
    }
    w
}

#[test]
fn the_same_seed_gives_the_same_data_and_another_seed_other_data() {
    let a = twin(&Effect::ALL, None, 3);
    let b = twin(&Effect::ALL, None, 3);
    let c = twin(&Effect::ALL, None, 4);
    assert_eq!(a.identify.measured(), b.identify.measured());
    assert_eq!(a.validate.measured(), b.validate.measured());
    assert_eq!(a.sweeps.sweeps, b.sweeps.sweeps);
    assert_ne!(a.identify.measured(), c.identify.measured());
}

#[test]
fn without_effects_and_frame_the_twin_is_the_noise_free_truth() {
    let s = twin(&[], None, 5);
    assert_eq!(
        s.robot.true_params.world_from_base(),
        nalgebra::Isometry3::identity()
    );
    assert!(s.identify.sigma().is_none());
    // Exactly what the plain simulator gives for the same truth without noise.
    let plain = simulate(
        robot(None),
        &SimOptions {
            seed: 5,
            noise_m: 0.0,
            ..SimOptions::default()
        },
    )
    .unwrap();
    for (set, p) in [
        (&s.identify, &plain.identify),
        (&s.validate, &plain.validate),
    ] {
        for i in 0..set.len() {
            assert_eq!(set.joints(i), p.joints(i));
            assert!((set.measured()[i] - p.measured()[i]).norm() < 1e-12);
            assert!((set.measured()[i] - set.truth().unwrap()[i]).norm() < 1e-12);
        }
    }
    assert!(worst(&s, &|q, _| q.to_vec()) < 1e-12);
}

#[test]
fn compliance_alone_is_the_sag_of_the_true_gravity_torques_at_the_reading() {
    let s = twin(&[Effect::Compliance], None, 6);
    let c = TwinOptions::default().compliance;
    let u = Urdf::baxter();
    let sag = |q: &[f64], _: usize| -> Vec<f64> {
        let g = gravity_torques(
            &u,
            &s.robot.chain,
            s.robot.true_params.as_slice(),
            q,
            Vector3::new(0.0, 0.0, -9.81),
            None,
        )
        .unwrap();
        q.iter()
            .zip(&g)
            .zip(&c)
            .map(|((q, g), c)| q - c * g)
            .collect()
    };
    assert!(worst(&s, &sag) < 1e-12, "{:e}", worst(&s, &sag));
    // And the effect is there: millimetres, not nothing.
    let none = worst(&s, &|q, _| q.to_vec());
    assert!(none > 5e-3, "{none}");
}

#[test]
fn quantised_readings_are_multiples_of_the_encoder_step() {
    let s = twin(&[Effect::Quantisation], None, 7);
    let plain = twin(&[], None, 7);
    let step = ENCODER_STEP_RAD;
    for i in 0..s.identify.len() {
        for (k, (&q, &qm)) in s
            .identify
            .joints(i)
            .iter()
            .zip(plain.identify.joints(i))
            .enumerate()
        {
            let n = q / step;
            assert!((n - n.round()).abs() < 1e-9, "pose {i} joint {k}: {n}");
            assert!((q - qm).abs() <= 0.5 * step + 1e-15);
        }
        // The arm stands at the unquantised angles.
        assert_eq!(s.identify.measured()[i], plain.identify.measured()[i]);
    }
    for (a, b) in s.sweeps.sweeps.iter().zip(&plain.sweeps.sweeps) {
        assert!(a
            .q
            .iter()
            .all(|q| ((q / step) - (q / step).round()).abs() < 1e-9));
        assert_eq!(a.points, b.points);
    }
}

#[test]
fn backlash_depends_on_the_direction_the_joint_last_moved() {
    let s = twin(&[Effect::Backlash], None, 8);
    let b = TwinOptions::default().backlash_rad;
    // Within one set, pose k is approached from pose k − 1 (the first from the sweeps or
    // the other set: skipped).
    let kin = s.robot.chain.kinematics(s.robot.true_params.as_slice());
    for set in [&s.identify, &s.validate] {
        for i in 1..set.len() {
            let (q, prev) = (set.joints(i), set.joints(i - 1));
            let link: Vec<f64> = (0..7)
                .map(|k| q[k] - 0.5 * b[k] * (q[k] - prev[k]).signum())
                .collect();
            let d = (kin.tool_position(&link) - set.measured()[i]).norm();
            assert!(d < 1e-12, "pose {i}: {d:e}");
            // From the other side the same reading stands elsewhere.
            let other: Vec<f64> = (0..7)
                .map(|k| q[k] + 0.5 * b[k] * (q[k] - prev[k]).signum())
                .collect();
            assert!((kin.tool_position(&other) - set.measured()[i]).norm() > 1e-4);
        }
    }
}

#[test]
fn jitter_and_tracker_noise_have_their_magnitudes() {
    let j = twin(&[Effect::Jitter], None, 9);
    let plain = twin(&[], None, 9);
    assert_eq!(j.identify.joints(3), plain.identify.joints(3));
    let d: f64 = (0..j.identify.len())
        .map(|i| (j.identify.measured()[i] - plain.identify.measured()[i]).norm())
        .sum::<f64>()
        / j.identify.len() as f64;
    // 0.3 mrad per joint over lever arms of up to a metre: a few tenths of a millimetre.
    assert!(d > 5e-5 && d < 1e-3, "{d}");
    let t = twin(&[Effect::TrackerNoise], None, 9);
    let o = TwinOptions::default();
    let base_from_world = t.robot.true_params.world_from_base().inverse();
    let (mut z2, mut n) = (0.0, 0);
    for i in 0..t.identify.len() {
        let truth = t.identify.truth().unwrap()[i];
        let s = t.identify.sigma().unwrap()[i];
        let want = o.tracker_sigma(&(base_from_world * nalgebra::Point3::from(truth)).coords);
        assert!(
            (s - want).abs() < 1e-18 && (12e-6..=25e-6).contains(&s),
            "{s}"
        );
        let e = (t.identify.measured()[i] - truth) / s;
        z2 += e.norm_squared();
        n += 3;
    }
    let ratio = (z2 / n as f64).sqrt();
    assert!((ratio - 1.0).abs() < 0.1, "{ratio}");
}

#[test]
fn the_tracker_frame_is_what_the_base_group_estimates() {
    use urdfcal::calibrate::{calibrate, CalibrateOptions, Method};
    use urdfcal::params::Group;
    let frame = [0.8, -0.5, 0.2, 0.1, -0.05, 0.4];
    let s = twin(&[], Some(frame), 10);
    let chain = &s.robot.chain;
    // The base's pose in the tracker frame is the inverse of the tracker frame's.
    let want = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(frame[0], frame[1], frame[2]),
        nalgebra::UnitQuaternion::from_rotation_matrix(&urdfcal::urdf::rpy::rotation_from_rpy(
            &Vector3::new(frame[3], frame[4], frame[5]),
        )),
    )
    .inverse();
    let mut start: Params = s.robot.true_params.clone();
    start.set_base(&Vector3::zeros(), &Vector3::zeros());
    let mut o = CalibrateOptions {
        method: Method::Lm,
        sigma_m: 1e-5,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = vec![Group::Base];
    o.nonlinear.use_sweeps = false;
    let cal = calibrate(chain, &start, Some(&s.identify), None, &o).unwrap();
    let got = cal.world_from_base().unwrap();
    let d = (got.to_homogeneous() - want.to_homogeneous()).amax();
    assert!(d < 1e-9, "{d:e}");
}
