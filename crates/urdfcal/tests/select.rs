//! Model selection of the nonlinear fit (issue 8, item 1): the weak rule, `fix`/`free`
//! names, parameter priors (MAP) and cross-validation, on the restricted-range
//! simulation of `select_common` and on ordinary data.

mod select_common;

use nalgebra::{DVector, Vector3};
use select_common::*;
use urdfcal::calibrate::select::{family, fold_assignment};
use urdfcal::calibrate::{calibrate, CalibError, CvOptions, GroupPriors, Method};
use urdfcal::estimate::lm::LeastSquaresProblem;
use urdfcal::model::Chain;
use urdfcal::params::{Group, Registry};
use urdfcal::problem::{Measurements, ParamPriors, Problem};

fn mm(v: f64) -> f64 {
    v * 1e3
}

/// Restricted range (middle 30 % of every joint, 37 poses, σ 1 mm): fixing the weak
/// parameters predicts the poses outside the band better than keeping them, on each
/// of three seeds; the figures are those of `examples/restricted_range.rs`.
#[test]
fn weak_parameters_fixed_extrapolate_better_on_a_restricted_range() {
    let mut kept_sum = 0.0;
    let mut fixed_sum = 0.0;
    for seed in 1..=3 {
        let s = scenario(37, 0.3, 1e-3, seed, false);
        let mut keep = full_model();
        keep.nonlinear.weak.keep = true;
        let (ck, hk) = fit(&s, &keep);
        let (cf, hf) = fit(&s, &full_model());
        // Something is weak there, and the default fixes it (and lists it).
        assert!(
            !ck.weak.is_empty() && ck.weak.iter().all(|w| !w.fixed),
            "seed {seed}"
        );
        assert!(cf.weak.iter().any(|w| w.fixed), "seed {seed}");
        assert!(cf.estimated.len() < ck.estimated.len());
        for w in cf.weak.iter().filter(|w| w.fixed) {
            assert!(w.std_error > w.threshold, "{}", w.name);
            let i = cf.registry.index_of(&w.name).unwrap();
            assert!(!cf.estimated.contains(&i));
            assert_eq!(cf.params[i], cf.nominal[i]);
        }
        println!(
            "seed {seed}: held-out rms vs measured: kept {:.3} mm, fixed {:.3} mm",
            mm(hk.rms_vs_measured),
            mm(hf.rms_vs_measured)
        );
        assert!(hf.rms_vs_measured < hk.rms_vs_measured, "seed {seed}");
        kept_sum += hk.rms_vs_truth;
        fixed_sum += hf.rms_vs_truth;
    }
    assert!(fixed_sum < 0.9 * kept_sum, "{fixed_sum} vs {kept_sum}");
}

/// `--select cv` on the restricted range: every model of the family is scored, the
/// chosen one has the smallest held-out RMS, and the final fit is that model's on all
/// poses; it is no worse outside the band than the full model with weak kept.
#[test]
fn cross_validation_chooses_the_smallest_held_out_rms() {
    let s = scenario(37, 0.3, 1e-3, 1, false);
    let [(_, kept, hk), (_, fixed, hf), (_, cv, hc)] = variants(&s);
    let ms = cv.model_selection.as_ref().expect("model selection");
    assert_eq!(ms.folds, 5);
    let names: Vec<&str> = ms.candidates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "tool (weak fixed)",
            "tool (weak kept)",
            "tool+positions (weak fixed)",
            "tool+positions (weak kept)",
            "positions+orientations+tool (weak fixed)"
                .replace("positions+orientations+tool", "tool+positions+orientations")
                .as_str(),
            "tool+positions+orientations (weak kept)",
        ]
    );
    let best = ms
        .candidates
        .iter()
        .filter_map(|c| c.cv_rms_m)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(ms.chosen().cv_rms_m, Some(best));
    // The fold scores are real held-out errors: the tool-only model (which cannot fit
    // the geometry) scores far worse than the full one.
    assert!(ms.candidates[0].cv_rms_m.unwrap() > 2.0 * best);
    // The final fit is the chosen model fitted on all poses.
    let mut o = full_model();
    o.nonlinear = ms.apply(&o.nonlinear);
    let (again, _) = fit(&s, &o);
    assert_eq!(again.params, cv.params);
    assert_eq!(again.estimated, cv.estimated);
    // Here the chosen model is the full one with weak fixed.
    assert!(!ms.chosen().keep_weak);
    assert_eq!(cv.estimated, fixed.estimated);
    assert!(hc.rms_vs_measured <= hk.rms_vs_measured + 1e-12);
    assert!(hf.rms_vs_measured <= hk.rms_vs_measured);
    assert!(kept.estimated.len() > cv.estimated.len());
    let b = bound_mean_vs_truth(&s, &kept).expect("bound");
    assert!(b > 0.0);
}

/// Ordinary data (150 poses over the full ranges): fixing weak parameters and choosing
/// by cross-validation cost nothing beyond noise (0.05 σ) against keeping everything.
#[test]
fn on_ordinary_data_weak_fixing_and_cv_cost_nothing() {
    for seed in [1, 2] {
        let s = scenario(150, 1.0, 1e-3, seed, false);
        let [(_, _, hk), (_, _, hf), (_, cv, hc)] = variants(&s);
        println!(
            "seed {seed}: kept {:.4} fixed {:.4} cv {:.4} mm ({})",
            mm(hk.rms_vs_measured),
            mm(hf.rms_vs_measured),
            mm(hc.rms_vs_measured),
            cv.model_selection.as_ref().unwrap().chosen().name
        );
        assert!(
            hf.rms_vs_measured <= hk.rms_vs_measured + 0.05e-3,
            "seed {seed}"
        );
        assert!(
            hc.rms_vs_measured <= hk.rms_vs_measured + 0.05e-3,
            "seed {seed}"
        );
    }
}

/// Noise-free restricted-range data are recovered to 1e-9 with the default settings:
/// the a-posteriori σ is zero, so the weak rule fixes nothing.
#[test]
fn noise_free_restricted_data_are_recovered_with_the_defaults() {
    let s = scenario(37, 0.3, 0.0, 1, false);
    for select in [None, Some(CvOptions::default())] {
        let mut o = full_model();
        o.nonlinear.select = select;
        let (cal, h) = fit(&s, &o);
        assert!(cal.weak.is_empty(), "{:?}", cal.weak);
        assert_eq!(cal.estimated.len(), 31);
        // Parameters the data cannot tell apart from others (along-axis coordinates,
        // turns about the own axis) are fixed at nominal where the truth moved them, so
        // the estimate is the truth's equivalent: compare the tool points everywhere.
        let truth = s.validate.truth().unwrap();
        let kin = s.robot.chain.kinematics(cal.params.as_slice());
        let worst = (0..s.validate.len())
            .map(|i| (kin.tool_position(s.validate.joints(i)) - truth[i]).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{worst:e}");
        assert!(h.rms_vs_truth < 1e-9);
    }
}

fn data(n: usize, sigma: f64) -> (Scenario, Chain) {
    let s = scenario(n, 1.0, sigma, 3, false);
    let chain = s.robot.chain.clone();
    (s, chain)
}

/// The prior rows and their analytic Jacobian against central differences.
#[test]
fn parameter_prior_jacobian_matches_finite_differences() {
    let (s, chain) = data(10, 1e-3);
    let reg = Registry::new(&chain);
    let nominal = &s.robot.nominal_params;
    let kept: Vec<usize> = reg.groups(&[Group::Positions, Group::Orientations, Group::Tool]);
    // Priors on some kept slots and on one that is not kept (base.x).
    let base_x = reg.index_of("base.x").unwrap();
    let mut slots: Vec<(usize, f64, f64)> = kept
        .iter()
        .step_by(3)
        .map(|&i| (i, nominal[i] + 1e-3, 2e-3))
        .collect();
    slots.push((base_x, 0.01, 0.5));
    let pri = ParamPriors::new(slots.clone());
    let kinds: Vec<&dyn Measurements> = vec![&pri];
    let problem = Problem::new(&chain, nominal, kept.clone(), kinds).unwrap();
    let x = DVector::from_iterator(
        kept.len(),
        kept.iter()
            .enumerate()
            .map(|(k, &i)| nominal[i] + 1e-3 * ((k as f64) * 0.7).sin()),
    );
    let j = problem.stacked_jacobian(&x);
    let resid = |x: &DVector<f64>| {
        let mut r = DVector::zeros(problem.n_blocks());
        for b in 0..problem.n_blocks() {
            let mut rb = DVector::zeros(1);
            problem.eval_block(x, b, rb.rows_mut(0, 1), None);
            r[b] = rb[0];
        }
        r
    };
    let r0 = resid(&x);
    for (b, &(i, m, sd)) in slots.iter().enumerate() {
        let v = kept
            .iter()
            .position(|&k| k == i)
            .map_or(nominal[i], |c| x[c]);
        assert!((r0[b] - (v - m) / sd).abs() < 1e-12);
    }
    let h = 1e-6;
    for c in 0..kept.len() {
        let mut xp = x.clone();
        let mut xm = x.clone();
        xp[c] += h;
        xm[c] -= h;
        let fd = (resid(&xp) - resid(&xm)) / (2.0 * h);
        for b in 0..slots.len() {
            assert!((fd[b] - j[(b, c)]).abs() < 1e-6, "block {b}, column {c}");
        }
    }
}

/// With a prior on the tool point only, MAP equals the closed form of the linear
/// problem `p_i = a_i + R_i t` (the tool point enters the kinematics linearly):
/// `t = (Σ R_iᵀR_i/σ² + I/σ_p²)⁻¹ (Σ R_iᵀ(z_i − a_i)/σ² + t_0/σ_p²)`, with `a_i`, `R_i`
/// read off the forward kinematics at four tool points.
#[test]
fn map_with_a_tool_prior_equals_the_closed_form() {
    let (s, chain) = data(8, 1e-3);
    let nominal = &s.robot.nominal_params;
    let mut o = full_model();
    o.nonlinear.groups = vec![Group::Tool];
    o.nonlinear.priors = Some("tool=2mm".parse::<GroupPriors>().unwrap());
    let cal = calibrate(&chain, nominal, Some(&s.identify), None, &o).unwrap();
    assert_eq!(cal.priors, o.nonlinear.priors);
    let (sigma, sp) = (1e-3, 2e-3);
    let t0 = nominal.tool();
    let at = |t: Vector3<f64>, q: &[f64]| {
        let mut p = nominal.clone();
        p.set_tool(&t);
        chain.kinematics(p.as_slice()).tool_position(q)
    };
    let mut a_mat = nalgebra::Matrix3::identity() / (sp * sp);
    let mut b_vec = t0 / (sp * sp);
    for i in 0..s.identify.len() {
        let q = s.identify.joints(i);
        let a = at(Vector3::zeros(), q);
        let r = nalgebra::Matrix3::from_columns(&[
            at(Vector3::x(), q) - a,
            at(Vector3::y(), q) - a,
            at(Vector3::z(), q) - a,
        ]);
        a_mat += r.transpose() * r / (sigma * sigma);
        b_vec += r.transpose() * (s.identify.measured()[i] - a) / (sigma * sigma);
    }
    let want = a_mat.try_inverse().unwrap() * b_vec;
    assert!(
        (cal.params.tool() - want).amax() < 1e-9,
        "{:?} vs {want:?}",
        cal.params.tool()
    );
    // A vague prior gives the maximum-likelihood fit; a tight one keeps nominal.
    o.nonlinear.priors = Some("tool=1000m".parse().unwrap());
    let vague = calibrate(&chain, nominal, Some(&s.identify), None, &o).unwrap();
    o.nonlinear.priors = None;
    let ml = calibrate(&chain, nominal, Some(&s.identify), None, &o).unwrap();
    assert!((vague.params.tool() - ml.params.tool()).amax() < 1e-9);
    o.nonlinear.priors = Some("tool=1e-6mm".parse().unwrap());
    let tight = calibrate(&chain, nominal, Some(&s.identify), None, &o).unwrap();
    assert!((tight.params.tool() - t0).amax() < 1e-8);
}

/// With priors the weak parameters are kept (the prior regularises them), and the EKF
/// takes the prior σ as its P0.
#[test]
fn priors_keep_weak_parameters_and_reach_the_ekf() {
    let s = scenario(37, 0.3, 1e-3, 1, false);
    let mut o = full_model();
    o.nonlinear.priors = Some(
        "positions=5mm,orientations=10mrad,tool=5mm"
            .parse()
            .unwrap(),
    );
    let (cal, _) = fit(&s, &o);
    assert!(cal.weak.iter().all(|w| !w.fixed));
    assert_eq!(
        cal.estimated.len(),
        45 - 14 + 14,
        "every candidate has a prior"
    );
    o.method = Method::Ekf;
    o.nonlinear.priors = Some(
        "positions=1e-6mm,orientations=1e-6mrad,tool=1e-6mm"
            .parse()
            .unwrap(),
    );
    let (ekf, _) = fit(&s, &o);
    assert!((&ekf.params - &ekf.nominal).amax() < 1e-8);
}

#[test]
fn fix_and_free_take_names_and_globs_and_refuse_unknown_ones() {
    let s = scenario(60, 1.0, 1e-3, 4, false);
    let chain = &s.robot.chain;
    let reg = Registry::new(chain);
    let mut o = full_model();
    o.nonlinear.fix = vec!["left_w2.dphi.*".into(), "tool.z".into()];
    o.nonlinear.free = vec!["base.r?".into()];
    let (cal, _) = fit(&s, &o);
    let sel = cal.identifiability.as_ref().unwrap();
    for n in [
        "left_w2.dphi.x",
        "left_w2.dphi.y",
        "left_w2.dphi.z",
        "tool.z",
    ] {
        assert!(!sel.candidates.contains(&reg.index_of(n).unwrap()), "{n}");
    }
    for n in ["base.rx", "base.ry", "base.rz"] {
        assert!(sel.candidates.contains(&reg.index_of(n).unwrap()), "{n}");
    }
    assert!(!sel.candidates.contains(&reg.index_of("base.x").unwrap()));
    // Unknown names are errors naming the option, with a suggestion.
    let mut bad = full_model();
    bad.nonlinear.fix = vec!["left_w9.dphi.*".into()];
    let e = calibrate(
        chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        &bad,
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, CalibError::Invalid(_)));
    assert!(
        msg.contains("--fix left_w9.dphi.*") && msg.contains("hint: did you mean"),
        "{msg}"
    );
    let mut bad = full_model();
    bad.nonlinear.free = vec!["tool.w".into()];
    let msg = calibrate(
        chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        &bad,
    )
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("--free tool.w") && msg.contains("tool.x"),
        "{msg}"
    );
    let mut both = full_model();
    both.nonlinear.fix = vec!["tool.*".into()];
    both.nonlinear.free = vec!["tool.x".into()];
    let msg = calibrate(
        chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        &both,
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("both name tool.x"), "{msg}");
}

#[test]
fn the_family_is_nested_within_the_allowed_groups() {
    let all = family(&Group::ALL, false);
    let names: Vec<Vec<Group>> = all.iter().step_by(2).map(|f| f.0.clone()).collect();
    assert_eq!(
        names,
        vec![
            vec![Group::Base, Group::Tool],
            vec![Group::Base, Group::Tool, Group::Offsets],
            vec![Group::Base, Group::Tool, Group::Offsets, Group::Positions],
            vec![
                Group::Base,
                Group::Tool,
                Group::Offsets,
                Group::Positions,
                Group::Orientations
            ],
        ]
    );
    assert_eq!(all.len(), 8);
    assert_eq!(family(&Group::ALL, true).len(), 4);
    assert_eq!(family(&[Group::Positions], false).len(), 2);
    // Folds: every pose once, balanced, seeded.
    let f = fold_assignment(23, 5, 7);
    assert_eq!(f, fold_assignment(23, 5, 7));
    assert_ne!(f, fold_assignment(23, 5, 8));
    for k in 0..5 {
        let c = f.iter().filter(|&&x| x == k).count();
        assert!(c == 4 || c == 5);
    }
    // Too few poses for the folds is an error.
    let s = scenario(9, 1.0, 1e-3, 1, false);
    let mut o = full_model();
    o.nonlinear.select = Some(CvOptions::default());
    let e = calibrate(
        &s.robot.chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        &o,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("at least 10 poses"), "{e}");
}
