//! Accuracy against the estimation bound: the paper's simulation with the Table 1
//! orientations in the truth, σ = 1 mm, 150 identification + 150 validation poses,
//! 20 seeded trials (`URDFCAL_TRIALS=100 cargo test --release --test nonlinear
//! nonlinear_accuracy -- --nocapture` for more).
//!
//! LM over positions, orientations and the tool point must reach a median validation
//! error vs the truth within 10 % of the bound's median (the bound `σ²(JᵀJ)⁻¹` over the
//! parameters LM kept, propagated to the validation poses) and at most 1.70 mm vs the
//! measurements (noise floor 1.596 mm). The position-only methods cannot absorb the
//! orientation errors and stay far above (SPEC §6: ≈ 13 mm).
use urdfcal::calibrate::compare::MethodSpec;
use urdfcal::calibrate::study::{median_band, run_trials};
use urdfcal::calibrate::{CalibrateOptions, KfConfig, KfPreset, Method};
use urdfcal::sim::{paper_robot, SimOptions};
use urdfcal::urdf::Urdf;

#[test]
fn lm_reaches_the_bound_on_the_paper_table1_simulation() {
    let sigma = 1e-3;
    let with = |method| CalibrateOptions {
        method,
        sigma_m: sigma,
        kf: KfConfig::preset(KfPreset::Statistical),
        ..CalibrateOptions::default()
    };
    let mut lm = with(Method::Lm);
    lm.nonlinear.use_sweeps = false;
    let methods = vec![
        MethodSpec::new("lm", lm),
        MethodSpec::new("kf", with(Method::Kf)),
        MethodSpec::new("lsq", with(Method::Lsq)),
    ];
    let baxter = Urdf::baxter();
    let n: usize = std::env::var("URDFCAL_TRIALS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let trials = run_trials(
        |_| paper_robot(&baxter, true),
        &SimOptions {
            noise_m: sigma,
            ..SimOptions::default()
        },
        &methods,
        0,
        n,
        || {},
    )
    .unwrap();
    let pick = |k: usize, truth: bool| -> Vec<f64> {
        trials
            .iter()
            .map(|t| {
                let (_, s) = t.methods[k].result.as_ref().expect("method ran");
                if truth {
                    s.vs_truth.unwrap().mean_m
                } else {
                    s.vs_measured.mean_m
                }
            })
            .collect()
    };
    let bound: Vec<f64> = trials
        .iter()
        .map(|t| t.nonlinear_bound.unwrap().vs_truth_mean_m)
        .collect();
    let (b, lm_t, lm_m) = (
        median_band(&bound).0,
        median_band(&pick(0, true)).0,
        median_band(&pick(0, false)).0,
    );
    let (kf_t, lsq_t) = (median_band(&pick(1, true)).0, median_band(&pick(2, true)).0);
    println!(
        "{n} trials, medians (mm): bound {:.4}, LM vs truth {:.4} (ratio {:.3}), LM vs measured {:.4}, kf {:.2}, lsq {:.2}",
        b * 1e3, lm_t * 1e3, lm_t / b, lm_m * 1e3, kf_t * 1e3, lsq_t * 1e3
    );
    assert!((lm_t / b - 1.0).abs() < 0.10, "LM {lm_t} vs bound {b}");
    assert!(lm_m < 1.70e-3, "{lm_m}");
    assert!(kf_t > 5e-3 && lsq_t > 5e-3, "{kf_t} {lsq_t}");
    // The bound itself is what SPEC quotes for this set-up (0.414 mm).
    assert!((b - 0.414e-3).abs() < 0.02e-3, "{b}");
}
