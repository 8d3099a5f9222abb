//! Robust LM: gross outliers among the poses are down-weighted, listed, and do not
//! spoil the estimate.
use crate::nonlinear_common::*;
use urdfcal::estimate::lm::Loss;
use urdfcal::params::Group;
use urdfcal::report::PoseErrors;
use urdfcal::sim::paper_robot;
use urdfcal::urdf::Urdf;

#[test]
fn huber_and_cauchy_list_and_discount_outliers() {
    let groups = [Group::Positions, Group::Orientations, Group::Tool];
    let clean = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 1e-3, 150, 11);
    let mut dirty = clean.clone();
    let outliers = [3usize, 40, 77, 101, 130, 149];
    for (k, &i) in outliers.iter().enumerate() {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        dirty.identify.measured_mut()[i] += v3(0.02, -0.01, 0.015) * sign;
    }
    let chain = &clean.robot.chain;
    let err = |s: &urdfcal::sim::Simulation, loss: Loss| {
        let mut o = lm_options(&groups, false);
        o.nonlinear.loss = loss;
        let cal = run(s, &o);
        let e = PoseErrors::of(&chain.kinematics(cal.params.as_slice()), &clean.validate).summary();
        (e.vs_truth.unwrap().mean_m, cal)
    };
    let (e_clean, _) = err(&clean, Loss::None);
    let (e_plain, plain) = err(&dirty, Loss::None);
    assert!(plain.lm.as_ref().unwrap().downweighted.is_empty());
    for loss in [Loss::Huber(3.5), Loss::Cauchy(3.5)] {
        let (e, cal) = err(&dirty, loss);
        let lm = cal.lm.as_ref().unwrap();
        assert!(lm.converged, "{loss:?}: {:?}", lm.termination);
        let listed: Vec<usize> = lm.downweighted.iter().map(|d| d.pose).collect();
        for i in outliers {
            assert!(
                listed.contains(&i),
                "{loss:?}: pose {i} not listed in {listed:?}"
            );
        }
        // Few inliers beyond 3.5 σ (χ₃: 0.7 %, about 1 of 144).
        assert!(listed.len() <= outliers.len() + 5, "{loss:?}: {listed:?}");
        for d in lm
            .downweighted
            .iter()
            .filter(|d| outliers.contains(&d.pose))
        {
            assert!(
                d.residual_sigmas > 15.0 && d.weight < 0.25,
                "{loss:?}: {d:?}"
            );
            assert_eq!(d.line, dirty.identify.lines()[d.pose]);
        }
        println!(
            "{loss:?}: clean {:.3} mm, plain {:.3} mm, robust {:.3} mm",
            e_clean * 1e3,
            e_plain * 1e3,
            e * 1e3
        );
        assert!(e < 1.5 * e_clean, "{loss:?}: {e} vs clean {e_clean}");
        assert!(e < 0.6 * e_plain, "{loss:?}: {e} vs plain {e_plain}");
    }
}

#[test]
fn not_converging_is_a_result() {
    let s = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 1e-3, 150, 12);
    let mut o = lm_options(&[Group::Positions, Group::Orientations, Group::Tool], false);
    o.nonlinear.max_iterations = 1;
    let cal = run(&s, &o);
    let lm = cal.lm.as_ref().unwrap();
    assert!(!lm.converged);
    assert_eq!(
        lm.termination,
        urdfcal::estimate::lm::Termination::MaxIterations
    );
    // Every leg (the first fit, and the refit when the check fixed something) stops
    // after its one iteration; the summary counts them all.
    assert!(lm.legs.iter().all(|l| l.iterations == 1), "{:?}", lm.legs);
    assert_eq!(lm.iterations, lm.legs.len());
    // The last iterate is returned, with its covariance.
    assert!(cal.covariance.is_some());
    assert!(lm.cost < lm.initial_cost);
}
