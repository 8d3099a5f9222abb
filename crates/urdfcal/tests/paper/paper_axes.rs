//! The screw-axis method end to end, noise-free: sweeps of the true robot, plane fits,
//! and the walk down the chain that turns measured axes into joint-frame orientations.
//!
//! What the axis method can and cannot recover: a sweep fixes the direction of a joint
//! axis, not the frame's angle about it (that is a joint offset); the walk keeps that
//! angle from nominal. So:
//!
//! * with a truth whose orientation errors are pure tilts (`dφ ⊥ axis`, no twist about
//!   the axis), the joint rotations are recovered exactly (1e-12);
//! * with the paper's Table 1 truth (its rpy also twist the frames about the axes) the
//!   calibrated model is equivalent to the truth: every joint axis in the world agrees
//!   at every joint vector (1e-12), and each link frame differs from the true one by a
//!   constant rotation about its joint axis.

use nalgebra::{DVector, Isometry3, Point3, Rotation3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::axis::{AxisFitOptions, AxisWarning, PlaneMethod};
use urdfcal::axis::{JointAxis, SweepError, SweepFit};
use urdfcal::calibrate::{calibrate, CalibrateOptions, Method};
use urdfcal::data::{Sweep, SweepSet};
use urdfcal::model::patch::origin_edits;
use urdfcal::model::Params;
use urdfcal::model::{Chain, Kinematics};
use urdfcal::sim::{paper_robot, simulate, SimOptions, SimRobot};
use urdfcal::urdf::rpy::rotation_from_rpy;
use urdfcal::urdf::write::{patch, OriginEdit};
use urdfcal::urdf::Urdf;

/// The sweeps' fits, the axes and the unswept joints of [`urdfcal::axis::measure_axes`].
#[allow(clippy::result_large_err, clippy::type_complexity)]
fn measure(
    chain: &Chain,
    params: &mut Params,
    sweeps: &SweepSet,
    opts: &AxisFitOptions,
) -> Result<(Vec<SweepFit>, Vec<JointAxis>, Vec<String>), SweepError> {
    urdfcal::axis::measure_axes(chain, params, sweeps, opts).map(|(m, a)| (m.fits, a, m.unswept))
}

fn noise_free() -> SimOptions {
    SimOptions {
        noise_m: 0.0,
        tracker_noise_m: 0.0,
        ..SimOptions::default()
    }
}

/// The angle between two vectors, accurate for tiny angles (`Vector3::angle` uses
/// `acos` and bottoms out at ~1.5e-8 rad).
fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The angle of `R1ᵀ R2`, accurate for tiny angles: `‖R1 − R2‖_F / √2` is
/// `2 sin(θ/2)`.
fn rot_angle(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    2.0 * ((a.matrix() - b.matrix()).norm() / 8f64.sqrt())
        .min(1.0)
        .asin()
}

fn child_link(chain: &Chain, j: usize) -> usize {
    chain
        .links()
        .iter()
        .position(|l| l.after_joint == Some(j))
        .unwrap()
}

/// Joint `j`'s axis in the world at `q`.
fn world_axis(chain: &Chain, kin: &Kinematics, q: &[f64], j: usize) -> Vector3<f64> {
    let mut frames = Vec::new();
    kin.world_from_links(q, &mut frames);
    frames[child_link(chain, j)].rotation * chain.joints()[j].axis.into_inner()
}

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| {
            let l = j.limit.unwrap();
            rng.random_range(l.lower..l.upper)
        })
        .collect()
}

/// A truth on the paper's nominal chain whose orientation errors are pure tilts
/// (`dφ_j ⊥ axis_j`, ~10 mrad), positions as in Table 3.
fn tilted_robot(seed: u64) -> SimRobot {
    let mut r = paper_robot(&Urdf::baxter(), false).unwrap();
    let lay = r.chain.layout();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for (j, cj) in r.chain.joints().iter().enumerate() {
        let a = cj.axis.into_inner();
        let v = Vector3::new(
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
        );
        let tilt = v - a * a.dot(&v);
        for k in 0..3 {
            r.true_params[lay.dphi(j) + k] = tilt[k];
        }
    }
    let edits: Vec<OriginEdit> = r
        .chain
        .origins(r.true_params.as_slice())
        .into_iter()
        .map(|(joint, origin)| OriginEdit { joint, origin })
        .collect();
    r.actual_text = patch(&r.nominal, &edits).unwrap();
    r
}

/// Sweeps of every joint with the other joints at random fixed values (not zero).
fn sweeps_elsewhere(chain: &Chain, truth: &Kinematics, seed: u64) -> SweepSet {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let dof = chain.dof();
    let mut frames: Vec<Isometry3<f64>> = Vec::new();
    let mut sweeps = Vec::new();
    let mut line = 2;
    for (j, cj) in chain.joints().iter().enumerate() {
        let mut q = random_q(chain, &mut rng);
        let l = cj.limit.unwrap();
        let half = 30f64.to_radians();
        let centre = rng.random_range(l.lower + half..l.upper - half);
        let child = child_link(chain, j);
        let a = cj.axis.into_inner();
        let u = (Vector3::x() - a * a.x).normalize();
        let reflector = Point3::from(u * 0.08 + a * 0.03);
        let mut s = Sweep {
            joint: cj.name.clone(),
            target: None,
            q: vec![],
            angles: vec![],
            points: vec![],
            lines: vec![],
        };
        for k in 0..61 {
            q[j] = centre - half + f64::from(k) * 1f64.to_radians();
            truth.world_from_links(&q, &mut frames);
            s.q.extend_from_slice(&q);
            s.angles.push(q[j]);
            s.points.push(frames[child] * reflector);
            s.lines.push(line);
            line += 1;
        }
        assert_eq!(s.q.len(), 61 * dof);
        sweeps.push(s);
    }
    SweepSet {
        file: "elsewhere.csv".into(),
        joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        sweeps,
        ignored_columns: vec![],
    }
}

/// Checks that `est` is the truth up to a constant rotation of each link about its
/// joint axis; returns those angles. Joint axes in the world must agree to 1e-12 rad.
fn assert_equivalent(chain: &Chain, est: &DVector<f64>, truth: &DVector<f64>) -> Vec<f64> {
    let ke = chain.kinematics(est.as_slice());
    let kt = chain.kinematics(truth.as_slice());
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut twists: Vec<Option<f64>> = vec![None; chain.dof()];
    let (mut fe, mut ft) = (Vec::new(), Vec::new());
    for _ in 0..20 {
        let q = random_q(chain, &mut rng);
        ke.world_from_links(&q, &mut fe);
        kt.world_from_links(&q, &mut ft);
        for (j, cj) in chain.joints().iter().enumerate() {
            let c = child_link(chain, j);
            let a = cj.axis.into_inner();
            let (me, mt) = (fe[c].rotation * a, ft[c].rotation * a);
            let angle = angle(&me, &mt);
            assert!(angle < 1e-12, "{}: world axes {angle:e} rad apart", cj.name);
            // The frame difference is a rotation about the joint axis, the same at every q.
            let d: Rotation3<f64> =
                (ft[c].rotation.inverse() * fe[c].rotation).to_rotation_matrix();
            let off = (d * a - a).norm();
            assert!(
                off < 1e-12,
                "{}: the frames differ off the axis ({off:e})",
                cj.name
            );
            let u = a.cross(&Vector3::x()).normalize();
            let du = d * u;
            let ang = a.dot(&u.cross(&du)).atan2(u.dot(&du));
            match twists[j] {
                None => twists[j] = Some(ang),
                Some(g) => assert!((g - ang).abs() < 1e-12, "{}: twist varies with q", cj.name),
            }
        }
    }
    twists.into_iter().map(Option::unwrap).collect()
}

#[test]
fn table1_axes_recovered_exactly_and_model_equivalent() {
    let sim = simulate(paper_robot(&Urdf::baxter(), true).unwrap(), &noise_free()).unwrap();
    let chain = &sim.robot.chain;
    let truth = chain.kinematics(sim.robot.true_params.as_slice());
    let mut params = sim.robot.nominal_params.clone();
    let (fits, axes, unswept) =
        measure(chain, &mut params, &sim.sweeps, &AxisFitOptions::default()).unwrap();
    assert_eq!(fits.len(), 7);
    assert!(unswept.is_empty());
    for (ax, s) in axes.iter().zip(&sim.sweeps.sweeps) {
        let j = chain.joint_index(&ax.joint).unwrap();
        assert_eq!(s.joint, ax.joint);
        let want = world_axis(chain, &truth, s.joints(0, 7), j);
        let got = Vector3::from(ax.direction);
        let e = angle(&got, &want);
        assert!(
            e < 1e-12,
            "{}: measured axis {e:e} rad from the true one",
            ax.joint
        );
        // The nominal axis is 11..33 mrad away: the correction is real.
        assert!(ax.correction.angle_rad > 1e-3, "{}", ax.joint);
    }
    let twists = assert_equivalent(chain, &params, &sim.robot.true_params);
    // Measured: axes within 1.5e-15 rad of the truth; corrections 1.4 (e1) to 21 (w0)
    // mrad. Table 1's rpy also twist the frames about the axes, which no sweep can see:
    // the recovered rotations differ from the true URDF's by those twists (measured:
    // 0.41 mrad for s0, whose Table 1 yaw is 0.785 against 0.7854, at most 0.09 mrad
    // for the others), not by 1e-12. Positions stay nominal.
    assert!(twists.iter().any(|g| g.abs() > 1e-4), "{twists:?}");
    let lay = chain.layout();
    for j in 0..7 {
        for k in 0..3 {
            assert_eq!(
                params[lay.origin_xyz(j) + k],
                sim.robot.nominal_params[lay.origin_xyz(j) + k]
            );
        }
    }
}

#[test]
fn tilted_truth_orientations_recovered_exactly() {
    let robot = tilted_robot(5);
    let sim = simulate(robot, &noise_free()).unwrap();
    let chain = &sim.robot.chain;
    let mut params = sim.robot.nominal_params.clone();
    measure(chain, &mut params, &sim.sweeps, &AxisFitOptions::default()).unwrap();
    let truth_origins = chain.origins(sim.robot.true_params.as_slice());
    let actual = Urdf::parse(&sim.robot.actual_text, "actual.urdf").unwrap();
    let nominal = chain.origins(sim.robot.nominal_params.as_slice());
    for (((name, o), (_, t)), (_, n)) in chain
        .origins(params.as_slice())
        .iter()
        .zip(&truth_origins)
        .zip(&nominal)
    {
        let r = rotation_from_rpy(&o.rpy);
        let e_mem = rot_angle(&r, &rotation_from_rpy(&t.rpy));
        assert!(
            e_mem < 1e-12,
            "{name}: {e_mem:e} rad from the in-memory truth"
        );
        let file = rotation_from_rpy(&actual.joint(name).unwrap().origin.rpy);
        let e_file = rot_angle(&r, &file);
        assert!(
            e_file < 1e-9,
            "{name}: {e_file:e} rad from the true URDF's rotation"
        );
        assert!(
            rot_angle(&r, &rotation_from_rpy(&n.rpy)) > 1e-3,
            "{name}: nominal is off"
        );
    }
    // Measured: 2.5e-14 rad from the in-memory truth, 5.2e-10 rad from the written
    // (9-decimal) true URDF.
    let tw = assert_equivalent(chain, &params, &sim.robot.true_params);
    assert!(tw.iter().all(|g| g.abs() < 1e-12), "{tw:?}");
}

#[test]
fn other_joints_away_from_zero_during_the_sweeps() {
    // Table 1 truth: equivalence; tilted truth: exact rotations.
    for (table1, seed) in [(true, 11), (false, 12)] {
        let robot = if table1 {
            paper_robot(&Urdf::baxter(), true).unwrap()
        } else {
            tilted_robot(seed)
        };
        let chain = robot.chain.clone();
        let truth = chain.kinematics(robot.true_params.as_slice());
        let set = sweeps_elsewhere(&chain, &truth, seed);
        // The sweeps really are elsewhere: every other joint is away from zero.
        for s in &set.sweeps {
            let j = chain.joint_index(&s.joint).unwrap();
            let q0 = s.joints(0, 7);
            assert!(q0
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != j)
                .all(|(_, v)| v.abs() > 1e-3));
        }
        let mut params = robot.nominal_params.clone();
        let (_, axes, _) = measure(&chain, &mut params, &set, &AxisFitOptions::default()).unwrap();
        for (ax, s) in axes.iter().zip(&set.sweeps) {
            let j = chain.joint_index(&ax.joint).unwrap();
            let want = world_axis(&chain, &truth, s.joints(0, 7), j);
            assert!(
                angle(&Vector3::from(ax.direction), &want) < 1e-12,
                "{}",
                ax.joint
            );
        }
        let tw = assert_equivalent(&chain, &params, &robot.true_params);
        if !table1 {
            assert!(tw.iter().all(|g| g.abs() < 1e-12), "{tw:?}");
            for ((name, o), (_, t)) in chain
                .origins(params.as_slice())
                .iter()
                .zip(chain.origins(robot.true_params.as_slice()))
            {
                let e = rot_angle(&rotation_from_rpy(&o.rpy), &rotation_from_rpy(&t.rpy));
                assert!(e < 1e-12, "{name}: {e:e}");
            }
        }
    }
}

#[test]
fn the_walk_uses_the_recorded_joint_vector() {
    // The same sweeps with their recorded joint vectors replaced by zeros: the walk
    // then expresses the axes in the wrong parent frames and the result is wrong
    // (shows that the test above can fail).
    let robot = tilted_robot(12);
    let chain = robot.chain.clone();
    let truth = chain.kinematics(robot.true_params.as_slice());
    let mut set = sweeps_elsewhere(&chain, &truth, 12);
    for s in &mut set.sweeps {
        let j = chain.joint_index(&s.joint).unwrap();
        for (i, v) in s.q.iter_mut().enumerate() {
            if i % 7 != j {
                *v = 0.0;
            }
        }
    }
    let mut params = robot.nominal_params.clone();
    // Either the walk refuses (an axis ends up more than 90° from the model's) or the
    // rotations are wrong.
    if measure(&chain, &mut params, &set, &AxisFitOptions::default()).is_ok() {
        let worst = chain
            .origins(params.as_slice())
            .iter()
            .zip(chain.origins(robot.true_params.as_slice()))
            .map(|((_, o), (_, t))| {
                rot_angle(&rotation_from_rpy(&o.rpy), &rotation_from_rpy(&t.rpy))
            })
            .fold(0.0, f64::max);
        assert!(worst > 1e-2, "{worst}");
    }
}

#[test]
fn written_rpy_round_trips() {
    // Calibrate (axis method) on the Table 1 truth, write the URDF, parse it again: the
    // re-parsed model's frames equal the in-memory calibrated model's to 1e-9 (9
    // decimals written).
    let sim = simulate(paper_robot(&Urdf::baxter(), true).unwrap(), &noise_free()).unwrap();
    let chain = &sim.robot.chain;
    let opts = CalibrateOptions {
        method: Method::Axis,
        ..CalibrateOptions::default()
    };
    let cal = calibrate(
        chain,
        &sim.robot.nominal_params,
        None,
        Some(&sim.sweeps),
        &opts,
    )
    .unwrap();
    let edits = origin_edits(chain, &cal.nominal, &cal.params);
    assert_eq!(edits.len(), 7);
    let text = patch(&sim.robot.nominal, &edits).unwrap();
    let reparsed = Urdf::parse(&text, "calibrated.urdf").unwrap();
    for (name, o) in chain.origins(cal.params.as_slice()) {
        let w = &reparsed.joint(&name).unwrap().origin;
        let e = rot_angle(&rotation_from_rpy(&o.rpy), &rotation_from_rpy(&w.rpy));
        assert!(e < 1e-9, "{name}: {e:e}");
        assert!((o.xyz - w.xyz).amax() < 1e-9);
    }
    let c2 = Chain::new(&reparsed, "base", chain.tip_link()).unwrap();
    let lay = chain.layout();
    let tool = cal.params.fixed_rows::<3>(lay.tool()).into_owned();
    let k2 = c2.kinematics(c2.nominal_params(tool).as_slice());
    let k1 = chain.kinematics(cal.params.as_slice());
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..20 {
        let q = random_q(chain, &mut rng);
        let (a, b) = (k1.world_from_tip(&q), k2.world_from_tip(&q));
        let e = rot_angle(
            &a.rotation.to_rotation_matrix(),
            &b.rotation.to_rotation_matrix(),
        );
        assert!(e < 1e-8, "{e:e}");
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-8);
    }
}

#[test]
fn regression_planes_warn_when_vertical() {
    // With the default tracker noise (0.02 mm): noise-free vertical planes make the
    // regression singular, which is an error (tested below).
    let sim = simulate(
        paper_robot(&Urdf::baxter(), false).unwrap(),
        &SimOptions::default(),
    )
    .unwrap();
    let sweeps = &sim.sweeps;
    let reg = AxisFitOptions {
        plane_method: PlaneMethod::Regression,
        ..AxisFitOptions::default()
    };
    let mut params = sim.robot.nominal_params.clone();
    let (fits, _, _) = measure(&sim.robot.chain, &mut params, sweeps, &reg).unwrap();
    let vertical = |f: &SweepFit| {
        f.fit
            .warnings
            .iter()
            .any(|w| matches!(w, AxisWarning::RegressionNearlyVertical { .. }))
    };
    // s0's plane is horizontal at the zero pose; the other six are vertical (SPEC §3).
    let warned: Vec<&str> = fits
        .iter()
        .filter(|f| vertical(f))
        .map(|f| f.joint.as_str())
        .collect();
    assert_eq!(
        warned,
        ["left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]
    );
    // Total least squares: no such warning.
    let mut params = sim.robot.nominal_params.clone();
    let (fits, _, _) = measure(
        &sim.robot.chain,
        &mut params,
        sweeps,
        &AxisFitOptions::default(),
    )
    .unwrap();
    assert!(!fits.iter().any(vertical));
    // Noise-free, an exactly vertical plane is refused by the regression, not silently
    // fitted: each such sweep is skipped, naming the joint and the reason, and the one
    // usable sweep (left_s0, a horizontal plane) is used.
    let exact = simulate(paper_robot(&Urdf::baxter(), false).unwrap(), &noise_free()).unwrap();
    let mut params = exact.robot.nominal_params.clone();
    let m = urdfcal::axis::fit_sweeps(&exact.robot.chain, &exact.sweeps, &reg).unwrap();
    let used: Vec<&str> = m.fits.iter().map(|f| f.joint.as_str()).collect();
    assert_eq!(used, ["left_s0"]);
    let skipped: Vec<&str> = m.skipped.iter().map(|s| s.joint.as_str()).collect();
    assert_eq!(
        skipped,
        ["left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]
    );
    let msg = m.skipped[0].to_string();
    assert!(
        msg.starts_with("the sweep of 'left_s1' (lines ") && msg.contains("is skipped: "),
        "{msg}"
    );
    assert_eq!(m.unswept, skipped);
    measure(&exact.robot.chain, &mut params, &exact.sweeps, &reg).unwrap();
}
