//! The summary rows of a study (`calibrate::study_rows`, `urdfcal study`'s table) on
//! three seeded trials of the paper's simulation: each row's median and 5–95 % band
//! against the closed form for three values (sorted a ≤ b ≤ c: median b, 5 %
//! a + 0.1 (b − a), 95 % b + 0.9 (c − b)), the rows' order and labels.

use urdfcal::calibrate::compare::{MethodId, MethodSpec};
use urdfcal::calibrate::study::{run_trials, Trial};
use urdfcal::calibrate::study_rows::study_rows;
use urdfcal::sim::{paper_robot, SimOptions};
use urdfcal::urdf::Urdf;

fn band_of_three(mut v: Vec<f64>) -> (f64, f64, f64) {
    assert_eq!(v.len(), 3);
    v.sort_by(f64::total_cmp);
    let [a, b, c] = [v[0], v[1], v[2]];
    (b, a + 0.1 * (b - a), b + 0.9 * (c - b))
}

fn assert_band(got: (f64, f64, f64), want: (f64, f64, f64), what: &str) {
    for (g, w) in [(got.0, want.0), (got.1, want.1), (got.2, want.2)] {
        assert!(
            (g - w).abs() <= 1e-15 + 1e-12 * w.abs(),
            "{what}: {got:?} {want:?}"
        );
    }
}

#[test]
fn the_rows_are_the_trials_medians_and_bands_with_the_bounds_last() {
    // lm without the sweeps' axis priors: the trials then have lm's bound.
    let method = |id: MethodId| MethodSpec::new(id.label(), id.options(1e-3));
    let methods = [method(MethodId::Lsq), method(MethodId::Lm)];
    let opts = SimOptions {
        n_identify: 40,
        n_validate: 20,
        ..SimOptions::default()
    };
    let trials: Vec<Trial> = run_trials(
        |_| paper_robot(&Urdf::baxter(), false),
        &opts,
        &methods,
        3,
        3,
        || {},
    )
    .unwrap();
    let rows = study_rows(&trials);
    let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
    let k = trials[0].nonlinear_bound_params.expect("lm ran");
    assert!(trials.iter().all(|t| t.nonlinear_bound_params == Some(k)));
    assert_eq!(
        names,
        [
            "nominal (before)".to_string(),
            "lsq".into(),
            "lm".into(),
            format!("estimation bound (lm's {k} parameters)"),
            format!(
                "estimation bound (paper's {} positions)",
                trials[0].bound_params
            ),
        ]
    );
    let per = |f: &dyn Fn(&Trial) -> f64| band_of_three(trials.iter().map(f).collect());
    assert_band(
        rows[0].meas,
        per(&|t| t.before.vs_measured.mean_m),
        "nominal",
    );
    assert_band(
        rows[0].truth,
        per(&|t| t.before.vs_truth.unwrap().mean_m),
        "nominal vs truth",
    );
    for (i, name) in [(1, "lsq"), (2, "lm")] {
        let of = |t: &Trial| t.methods[i - 1].result.as_ref().unwrap().1;
        assert_band(rows[i].meas, per(&|t| of(t).vs_measured.mean_m), name);
        assert_band(
            rows[i].truth,
            per(&|t| of(t).vs_truth.unwrap().mean_m),
            name,
        );
        assert_eq!((rows[i].failed, rows[i].error.is_none()), (0, true));
    }
    let lm_b = |t: &Trial| t.nonlinear_bound.unwrap();
    assert_band(
        rows[3].meas,
        per(&|t| lm_b(t).vs_measured_mean_m),
        "lm bound",
    );
    assert_band(rows[3].truth, per(&|t| lm_b(t).vs_truth_mean_m), "lm bound");
    let b = |t: &Trial| t.bound.unwrap();
    assert_band(rows[4].meas, per(&|t| b(t).vs_measured_mean_m), "bound");
    assert_band(rows[4].truth, per(&|t| b(t).vs_truth_mean_m), "bound");
    // The calibrated models are far below the nominal one.
    assert!(rows[1].meas.0 < rows[0].meas.0 / 2.0, "{rows:?}");
    assert!(study_rows(&[]).is_empty());
}
