//! Recovery of known compliances (and geometry) from data simulated the independent
//! way: measured point = rigid FK of the truth at `q − C τ_truth(q)`, `τ` from
//! `model::gravity`.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::calibrate::{calibrate, CalibrateOptions, Calibration, EkfConfig, Method};
use urdfcal::data::PoseSet;
use urdfcal::model::gravity::{gravity_torques, Payload};
use urdfcal::model::{Chain, ComplianceModel, Params};
use urdfcal::params::{Group, Registry};
use urdfcal::sim::{joint_ranges, uniform_joints};
use urdfcal::urdf::Urdf;

pub const G: [f64; 3] = [0.0, 0.0, -9.81];

/// SEA-like compliances of Baxter's seven left-arm joints (rad/(N·m)). s0 is vertical
/// at nominal, so the analysis fixes its compliance at 0; its truth is 0 because the
/// truth's tilt of s0 (its `dphi.x, dphi.y`, a few mrad) would give it a small torque
/// the fixed model could not follow. w2 carries almost no torque (the hand's
/// mass is near its axis: standard error 0.05 rad/(N·m) on 80 poses, so the fit fixes
/// it after the solution check), so its truth is 0.
pub const BAXTER_C: [f64; 7] = [0.0, 1.2e-3, 1.0e-3, 1.5e-3, 2.0e-3, 4.0e-3, 0.0];

/// `n` poses within the limits; measured = truth FK at the deflected joints (+ noise σ).
pub fn compliant_poses(
    urdf: &Urdf,
    chain: &Chain,
    truth: &Params,
    payload_point: Option<Vector3<f64>>,
    n: usize,
    sigma: f64,
    seed: u64,
) -> PoseSet {
    let layout = chain.layout();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let ranges = joint_ranges(chain);
    let kin = chain.kinematics(truth.as_slice());
    let payload = Payload {
        mass: truth[layout.payload_mass()],
        point: payload_point,
    };
    let names = chain.joint_names();
    let mut csv = format!("{},x,y,z\n", names.join(","));
    let mut q = Vec::new();
    for _ in 0..n {
        uniform_joints(&ranges, &mut rng, &mut q);
        let tau = gravity_torques(
            urdf,
            chain,
            truth.as_slice(),
            &q,
            Vector3::from(G),
            Some(payload),
        )
        .unwrap();
        let qd: Vec<f64> = (0..q.len())
            .map(|i| q[i] - truth[layout.compliance(i)] * tau[i])
            .collect();
        let mut p = kin.tool_position(&qd);
        if sigma > 0.0 {
            for k in 0..3 {
                // Box–Muller, seeded.
                let (u1, u2): (f64, f64) = (rng.random_range(1e-12..1.0), rng.random());
                p[k] += sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            }
        }
        let row: Vec<String> = q.iter().map(|v| v.to_string()).collect();
        csv.push_str(&format!("{},{},{},{}\n", row.join(","), p.x, p.y, p.z));
    }
    PoseSet::read(csv.as_bytes(), "compliant.csv", &names).unwrap()
}

pub struct Setup {
    pub urdf: Urdf,
    pub chain: Chain,
    pub nominal: Params,
    pub truth: Params,
}

/// Baxter's left arm: truth = nominal with ±2 mm / ±5 mrad on positions and
/// orientations, the compliances of [`BAXTER_C`] and `payload` kg at the tool point.
pub fn baxter(payload: f64, seed: u64) -> Setup {
    let urdf = Urdf::baxter();
    let chain = Chain::new(&urdf, "base", "left_hand_link").unwrap();
    let nominal = chain.nominal_params(Vector3::new(0.02, 0.0, 0.1));
    let reg = Registry::new(&chain);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut truth = nominal.clone();
    // Only the geometry the data can identify is perturbed (the rest is fixed at
    // nominal by the analysis, so its truth must be nominal to be recovered).
    let geometric = identifiable_geometry(&urdf, &chain, &nominal);
    for i in reg
        .groups(&[Group::Positions, Group::Orientations])
        .into_iter()
        .filter(|i| geometric.contains(i))
    {
        let d = if reg.params[i].group == Group::Positions {
            2e-3
        } else {
            5e-3
        };
        truth[i] += rng.random_range(-d..d);
    }
    let layout = chain.layout();
    for (j, c) in BAXTER_C.iter().enumerate() {
        truth[layout.compliance(j)] = *c;
    }
    truth[layout.payload_mass()] = payload;
    Setup {
        urdf,
        chain,
        nominal,
        truth,
    }
}

/// The positions and orientations the identifiability analysis keeps at nominal on
/// compliant data.
fn identifiable_geometry(urdf: &Urdf, chain: &Chain, nominal: &Params) -> Vec<usize> {
    let poses = compliant_poses(urdf, chain, nominal, None, 60, 0.0, 99);
    let mut o = CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = vec![Group::Positions, Group::Orientations, Group::Tool];
    urdfcal::calibrate::identifiability(chain, nominal, &poses, &[], &o)
        .unwrap()
        .kept
}

pub fn options(s: &Setup, method: Method, groups: &[Group], sigma_m: f64) -> CalibrateOptions {
    let mut o = CalibrateOptions {
        method,
        sigma_m,
        sigma_fixed: true,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = groups.to_vec();
    o.nonlinear.compliance =
        Some(ComplianceModel::new(&s.urdf, &s.chain, Vector3::from(G), None).unwrap());
    o
}

pub fn fit(s: &Setup, poses: &PoseSet, o: &CalibrateOptions) -> Calibration {
    calibrate(&s.chain, &s.nominal, Some(poses), None, o).expect("calibration")
}

/// Largest |estimate − truth| over the estimated slots of `group`, with the name.
pub fn worst_in(s: &Setup, cal: &Calibration, group: Group) -> (f64, String) {
    cal.estimated
        .iter()
        .filter(|&&i| cal.registry.params[i].group == group)
        .map(|&i| {
            (
                (cal.params[i] - s.truth[i]).abs(),
                cal.registry.params[i].name.clone(),
            )
        })
        .fold((0.0, String::new()), |w, x| if x.0 > w.0 { x } else { w })
}

const GEOMETRY_AND_COMPLIANCE: [Group; 4] = [
    Group::Positions,
    Group::Orientations,
    Group::Tool,
    Group::Compliance,
];

#[test]
fn lm_recovers_compliance_and_geometry_noise_free() {
    let s = baxter(0.0, 7);
    let poses = compliant_poses(&s.urdf, &s.chain, &s.truth, None, 80, 0.0, 11);
    let cal = fit(
        &s,
        &poses,
        &options(&s, Method::Lm, &GEOMETRY_AND_COMPLIANCE, 1e-4),
    );
    assert!(cal.lm.as_ref().unwrap().converged);
    let (ec, nc) = worst_in(&s, &cal, Group::Compliance);
    let (ep, np) = worst_in(&s, &cal, Group::Positions);
    let (eo, no) = worst_in(&s, &cal, Group::Orientations);
    let n_c = cal
        .estimated
        .iter()
        .filter(|&&i| cal.registry.params[i].group == Group::Compliance)
        .count();
    println!(
        "lm noise-free: {n_c} compliances, worst error {ec:.2e} rad/(N m) ({nc}); positions {ep:.2e} m ({np}); orientations {eo:.2e} rad ({no})"
    );
    {
        let sel = cal.identifiability.as_ref().unwrap();
        for f in &sel.report.fixed {
            println!("fixed: {}", f.message);
        }
        let lm = cal.lm.as_ref().unwrap();
        println!(
            "lm: {:?} iterations {} cost {:.3e} rank {} of {}",
            lm.termination,
            lm.iterations,
            lm.cost,
            lm.rank,
            cal.estimated.len()
        );
        if let Some(r) = lm.refit.as_ref() {
            println!(
                "refit fixed {:?} poorly {:?} weak {:?}",
                r.fixed, r.poorly_determined, r.weak
            );
        }
    }
    assert!(
        n_c >= 5,
        "all but the vertical s0 (and w2, nearly torque-free)"
    );
    assert!(ec < 1e-9 && ep < 1e-9 && eo < 1e-9);
    // The vertical joint's compliance is fixed by the analysis at the start vector,
    // with the reason in words. (The fit's re-linearisation decides again at the folded
    // estimate, where s0 is tilted by the truth's few mrad: there it is estimated, at
    // its true 0.)
    let at_start = urdfcal::calibrate::identifiability(
        &s.chain,
        &s.nominal,
        &poses,
        &[],
        &options(&s, Method::Lm, &GEOMETRY_AND_COMPLIANCE, 1e-4),
    )
    .unwrap();
    let s0_slot = s.chain.layout().compliance(0);
    assert!(cal.lm.as_ref().unwrap().passes > 1);
    assert!(cal.estimated.contains(&s0_slot));
    assert!(cal.params[s0_slot].abs() < 1e-9, "{}", cal.params[s0_slot]);
    let sel = &at_start;
    let s0 = sel
        .report
        .fixed
        .iter()
        .find(|f| f.name == "left_s0.compliance")
        .expect("left_s0.compliance fixed");
    for f in &sel.report.fixed {
        println!("fixed: {}", f.message);
    }
    if let Some(r) = cal.lm.as_ref().unwrap().refit.as_ref() {
        println!("refit fixed {:?} poorly {:?}", r.fixed, r.poorly_determined);
    }
    assert!(
        s0.message.contains("carries no gravity torque"),
        "{}",
        s0.message
    );
    assert!(s0.message.contains("parallel"));
    // The report carries compliance and stiffness.
    let rep = urdfcal::calibrate::report::CalibrationReport::new(
        &s.chain,
        &cal,
        None,
        1e-4,
        Some(&poses),
        Some(&poses),
    );
    let c = rep.compliance.as_ref().expect("compliance key");
    let s1 = &c.joints[1];
    assert_eq!(s1.joint, "left_s1");
    assert!((s1.stiffness.unwrap() - 1.0 / BAXTER_C[1]).abs() < 1e-3);
    // s0: estimated at the folded point (above), so no fixed reason in the file.
    assert!(c.joints[0].fixed_reason.is_none());
    assert!(c.joints[0].estimated);
    assert!(rep.identify.as_ref().unwrap().after.vs_measured.mean_m < 1e-10);
}

#[test]
fn lm_recovers_payload_with_compliance() {
    let s = baxter(2.5, 8);
    let poses = compliant_poses(&s.urdf, &s.chain, &s.truth, None, 80, 0.0, 12);
    let mut groups = GEOMETRY_AND_COMPLIANCE.to_vec();
    groups.push(Group::Payload);
    let cal = fit(&s, &poses, &options(&s, Method::Lm, &groups, 1e-4));
    let (ec, nc) = worst_in(&s, &cal, Group::Compliance);
    let (em, _) = worst_in(&s, &cal, Group::Payload);
    println!("lm payload: compliance error {ec:.2e} ({nc}), payload error {em:.2e} kg");
    assert!(cal.estimated.contains(&s.chain.layout().payload_mass()));
    assert!(ec < 1e-9 && em < 1e-7);
}

#[test]
fn ekf_recovers_compliance_to_its_accuracy() {
    let s = baxter(0.0, 9);
    let poses = compliant_poses(&s.urdf, &s.chain, &s.truth, None, 80, 0.0, 13);
    let mut o = options(&s, Method::Ekf, &GEOMETRY_AND_COMPLIANCE, 1e-6);
    o.nonlinear.ekf = EkfConfig {
        passes: 6,
        ..EkfConfig::default()
    };
    let cal = fit(&s, &poses, &o);
    let (ec, nc) = worst_in(&s, &cal, Group::Compliance);
    let (ep, _) = worst_in(&s, &cal, Group::Positions);
    println!(
        "ekf noise-free (6 passes, σ 1 µm): compliance error {ec:.2e} ({nc}), positions {ep:.2e} m"
    );
    // The well-determined compliances and the geometry to 1e-8; w2's (nearly no
    // torque, standard error 0.05 rad/(N·m) at σ = 0.1 mm) stays near its prior.
    assert!(ec < 1e-6 && ep < 1e-8);
}

#[test]
fn noisy_compliance_within_the_statistical_bound() {
    let s = baxter(0.0, 10);
    let sigma = 50e-6;
    let poses = compliant_poses(&s.urdf, &s.chain, &s.truth, None, 150, sigma, 14);
    let cal = fit(
        &s,
        &poses,
        &options(&s, Method::Lm, &GEOMETRY_AND_COMPLIANCE, sigma),
    );
    let se = cal.std_errors().unwrap();
    let mut worst: f64 = 0.0;
    for (k, &i) in cal.estimated.iter().enumerate() {
        let z = (cal.params[i] - s.truth[i]).abs() / se[k];
        worst = worst.max(z);
        if cal.registry.params[i].group == Group::Compliance {
            println!(
                "{}: {:.4e} ± {:.1e} (truth {:.4e}, {z:.2} σ)",
                cal.registry.params[i].name, cal.params[i], se[k], s.truth[i]
            );
        }
    }
    println!(
        "noisy (σ 50 µm): worst |error| / std error over all {} estimates = {worst:.2}",
        cal.estimated.len()
    );
    assert!(worst < 4.5, "worst z {worst}");
}

#[test]
fn linear_methods_refuse_the_compliance_group() {
    let s = baxter(0.0, 1);
    let poses = compliant_poses(&s.urdf, &s.chain, &s.truth, None, 20, 0.0, 1);
    for m in [Method::Kf, Method::Lsq] {
        let o = options(&s, m, &GEOMETRY_AND_COMPLIANCE, 1e-4);
        let e = calibrate(&s.chain, &s.nominal, Some(&poses), None, &o).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("--method lm") && msg.contains("ekf"), "{msg}");
    }
    // Without the masses the group is refused too.
    let mut o = options(&s, Method::Lm, &GEOMETRY_AND_COMPLIANCE, 1e-4);
    o.nonlinear.compliance = None;
    let e = calibrate(&s.chain, &s.nominal, Some(&poses), None, &o).unwrap_err();
    assert!(e.to_string().contains("masses"), "{e}");
}

/// Data whose joint columns hold the link side (after the spring: the encoder already
/// sees the deflection) look rigid: the compliances then come out as 0.
#[test]
fn link_side_angles_give_zero_compliance() {
    let s = baxter(0.0, 7);
    let layout = s.chain.layout();
    let mut rigid = s.truth.clone();
    for j in 0..s.chain.dof() {
        rigid[layout.compliance(j)] = 0.0;
    }
    // Link-side readings q' = q − Cτ(q) with the true points: FK(q') exactly.
    let poses = compliant_poses(&s.urdf, &s.chain, &rigid, None, 80, 0.0, 11);
    let cal = fit(
        &s,
        &poses,
        &options(&s, Method::Lm, &GEOMETRY_AND_COMPLIANCE, 1e-4),
    );
    let worst = (0..s.chain.dof())
        .map(|j| cal.params[layout.compliance(j)].abs())
        .fold(0.0, f64::max);
    println!("link-side data: largest fitted compliance {worst:.2e} rad/(N m)");
    assert!(worst < 1e-12);
}
