//! Re-linearisation of `lm` at the folded estimate (`calibrate/relin.rs`): noise-free
//! twin data (the paper's Table 1 orientations, tens of mrad) are recovered to 1e-9 by
//! one `calibrate`, geometry alone and with the joint compliances (to 2e-9 with the
//! tracker frame and `base` as well: 1.2e-9 m measured, see the test). The truth is checked
//! against the simulator's true parameters and the twin's compliances, the predictions
//! against the truth's forward kinematics (not the fit's residuals).

use nalgebra::Vector3;
use urdfcal::calibrate::{calibrate, CalibrateOptions, Calibration, Method};
use urdfcal::data::PoseSet;
use urdfcal::model::ComplianceModel;
use urdfcal::params::Group;
use urdfcal::sim::twin::{
    paper_experiment_robot, simulate_twin, with_tracker_frame, Effect, TwinOptions, TwinTruth,
};
use urdfcal::sim::{SimOptions, Simulation};
use urdfcal::urdf::Urdf;

const GEOMETRY: [Group; 4] = [
    Group::Positions,
    Group::Orientations,
    Group::Offsets,
    Group::Tool,
];

/// The twin with only `effects` (no noise of any kind among them), the tracker frame
/// at identity or at the twin's default registration residual.
fn twin(effects: &[Effect], default_frame: bool) -> (Simulation, TwinTruth) {
    let urdf = Urdf::baxter();
    let mut robot = paper_experiment_robot(&urdf).unwrap();
    if !default_frame {
        robot = with_tracker_frame(robot, &Vector3::zeros(), &Vector3::zeros());
    }
    let t = TwinOptions {
        effects: effects.to_vec(),
        ..TwinOptions::default()
    };
    simulate_twin(robot, &urdf, &SimOptions::default(), &t).unwrap()
}

/// `calibrate` on the simulation's identification poses from its nominal parameters.
fn calibrate_on(s: &Simulation, o: &CalibrateOptions) -> Calibration {
    calibrate(
        &s.robot.chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        o,
    )
    .unwrap()
}

fn fit(s: &Simulation, method: Method, groups: &[Group], compliance: bool) -> Calibration {
    let mut o = CalibrateOptions {
        method,
        // The a-posteriori σ (the default): on noise-free data nothing is weak.
        sigma_m: 1e-6,
        sigma_fixed: false,
        ..CalibrateOptions::default()
    };
    o.nonlinear.groups = groups.to_vec();
    if compliance {
        o.nonlinear.compliance = Some(
            ComplianceModel::new(
                &Urdf::baxter(),
                &s.robot.chain,
                Vector3::new(0.0, 0.0, -9.81),
                None,
            )
            .unwrap(),
        );
    }
    let cal = calibrate_on(s, &o);
    let lm = cal.lm.as_ref();
    println!(
        "{method:?} {groups:?}: passes {:?}, changes {:?}, legs {:?}",
        lm.map(|l| l.passes),
        lm.map(|l| &l.pass_changes),
        lm.map(|l| l
            .legs
            .iter()
            .map(|g| (g.role.clone(), g.iterations, g.cost))
            .collect::<Vec<_>>())
    );
    cal
}

/// Largest distance on `poses` between the calibrated model's prediction (at the
/// deflected joints when compliance was estimated) and the measured points, which the
/// noise-free twin makes the truth's.
fn worst_prediction(s: &Simulation, cal: &Calibration, poses: &PoseSet) -> f64 {
    assert!(poses.sigma().is_none(), "noise-free twin");
    let kin = s.robot.chain.kinematics(cal.params.as_slice());
    let seen = cal.model_poses(&s.robot.chain, poses);
    (0..poses.len())
        .map(|i| (kin.tool_position(seen.joints(i)) - poses.measured()[i]).norm())
        .fold(0.0, f64::max)
}

/// Without compliance the same against the truth's forward kinematics directly.
fn worst_vs_truth_fk(s: &Simulation, cal: &Calibration) -> f64 {
    let kin = s.robot.chain.kinematics(cal.params.as_slice());
    let truth = s.robot.chain.kinematics(s.robot.true_params.as_slice());
    (0..s.validate.len())
        .map(|i| {
            let q = s.validate.joints(i);
            (kin.tool_position(q) - truth.tool_position(q)).norm()
        })
        .fold(0.0, f64::max)
}

#[test]
fn noise_free_twin_geometry_is_recovered_to_1e_9_in_one_calibrate() {
    let (s, _) = twin(&[], false);
    for groups in [&GEOMETRY[..], &[&GEOMETRY[..], &[Group::Base]].concat()] {
        let cal = fit(&s, Method::Lm, groups, false);
        let lm = cal.lm.as_ref().unwrap();
        let e = worst_vs_truth_fk(&s, &cal);
        let ev = worst_prediction(&s, &cal, &s.validate);
        println!("{groups:?}: worst validation error vs truth {e:.3e} m ({ev:.3e} vs measured)");
        assert!(lm.converged);
        // One fit stops at 0.034 mm (mean) here; the folded refit must be the one that
        // gets there, and a last pass confirms nothing moves any more.
        assert!(lm.passes >= 3 && lm.passes <= 6, "{}", lm.passes);
        assert!(lm.pass_changes[0] > 1e-4, "{:?}", lm.pass_changes);
        assert!(
            *lm.pass_changes.last().unwrap() < 1e-12,
            "{:?}",
            lm.pass_changes
        );
        assert!(lm.legs.len() >= lm.passes, "{:?}", lm.legs);
        assert!(e < 1e-9, "{e}");
        assert!(ev < 1e-9, "{ev}");
    }
}

#[test]
fn noise_free_compliant_twin_recovers_the_compliances_with_lm() {
    for default_frame in [false, true] {
        let (s, truth) = twin(&[Effect::Compliance], default_frame);
        let mut groups = GEOMETRY.to_vec();
        groups.push(Group::Compliance);
        if default_frame {
            groups.push(Group::Base);
        }
        let cal = fit(&s, Method::Lm, &groups, true);
        let lm = cal.lm.as_ref().unwrap();
        assert!(lm.converged);
        let layout = s.robot.chain.layout();
        let mut n = 0;
        for j in 0..s.robot.chain.dof() {
            let slot = layout.compliance(j);
            let name = &cal.registry.params[slot].name;
            if !cal.estimated.contains(&slot) {
                println!("{name}: not estimated");
                continue;
            }
            n += 1;
            let err = (cal.params[slot] - truth.compliance[j]).abs();
            // The deflection error this leaves at the largest torque of the poses.
            let torque = truth.max_deflection_rad[j] / truth.compliance[j];
            println!(
                "{name}: {:.6e} vs {:.6e}, error {err:.2e} rad/(N m) ({:.2e} relative), {:.2e} rad at {torque:.2} N m",
                cal.params[slot],
                truth.compliance[j],
                err / truth.compliance[j],
                err * torque
            );
            // Absolute: w2 carries ~0.03 N m, so its relative error is far larger
            // than s1's at the same deflection error. With the tracker frame and `base`
            // the gravity direction in the arm is seen only through the deflections, and
            // `left_e0`'s offset/tilt pair is determined only to ~0.8 rad per µm of
            // noise: the check holds it (undetermined), which leaves 2.3e-9 rad/(N m)
            // on s0 (0.79 N m) and 3e-8 on w2 (0.03 N m).
            let tol = match (default_frame, torque < 0.1) {
                (false, _) => 1e-9,
                (true, false) => 5e-9,
                (true, true) => 1e-7,
            };
            assert!(err < tol, "{name}: {err} rad/(N m)");
        }
        // Every joint carries gravity torque somewhere in the twin's poses (s0 is
        // tilted in truth, and the folded analysis sees it).
        assert!(n >= 6, "{n} compliances estimated");
        let ev = worst_prediction(&s, &cal, &s.validate);
        println!(
            "frame {default_frame}: worst validation error {ev:.3e} m, held {:?}",
            lm.held
        );
        // 1.2e-9 m measured with the frame (what the held offset leaves), 2.5e-13 without.
        let tol_m = if default_frame { 2e-9 } else { 1e-9 };
        assert!(ev < tol_m, "{ev}");
    }
}

/// On noisy data (the default `simulate` scenario: σ = 1 mm, the tool point on w2's axis)
/// a pass lowers χ² by less than the noise: it is discarded and the first fit stands,
/// bit for bit. Its cost is one capped fit (the folded analysis frees w2's tilt, which
/// the check then finds undetermined) and a one-iteration refit.
#[test]
fn on_noisy_data_the_passes_are_discarded_and_the_first_fit_stands() {
    let s = urdfcal::sim::simulate(
        urdfcal::sim::paper_robot(&Urdf::baxter(), false).unwrap(),
        &SimOptions::default(),
    )
    .unwrap();
    let o = CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    };
    let cal = calibrate_on(&s, &o);
    let lm = cal.lm.as_ref().unwrap();
    let legs: Vec<_> = lm
        .legs
        .iter()
        .map(|g| (g.role.as_str(), g.iterations, g.cost))
        .collect();
    println!(
        "noisy: passes {}, changes {:?}, iterations {}, legs {legs:?}, held {:?}",
        lm.passes, lm.pass_changes, lm.iterations, lm.held
    );
    assert!(lm.converged);
    // The first fit's legs (capped fit, its refit), then the pass's.
    let n_first = legs.iter().take_while(|l| l.0 != "relinearised").count();
    assert!(n_first >= 1 && n_first < legs.len(), "{legs:?}");
    let first_iterations: usize = legs[..n_first].iter().map(|l| l.1).sum();
    // One pass ran and was discarded: the reported fit is the first one, bit for bit.
    assert_eq!(lm.passes, 2, "{legs:?}");
    assert_eq!(lm.cost, legs[n_first - 1].2, "{legs:?}");
    assert!(lm.held.is_empty() && lm.pass_fixed.is_none());
    // A pass costs at most its capped fit (30) and a refit, not the full budget (100).
    assert!(
        lm.iterations <= first_iterations + 31,
        "{} after {first_iterations}",
        lm.iterations
    );
}
