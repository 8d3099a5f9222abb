//! The paper's simulation study (Table 3 truth, σ = 1 mm, 150 + 150 poses) over seeded
//! trials: the filter presets and least squares against SPEC §6's re-computation and
//! the paper's Table 4.
//!
//! Medians over 100 trials (seeds 0..100), validation mean error, millimetres.
//! Measured (debug build, 0.5 s):
//!
//! | method                       | vs measurements | vs truth |
//! |------------------------------|-----------------|----------|
//! | nominal                      | 10.828          |          |
//! | lsq (= statistical kf)       | 1.631           | 0.319    |
//! | kf, paper settings (SI)      | 1.785           | 0.797    |
//! | kf, paper-table4 unit mix    | 2.466           | 1.930    |
//! | estimation bound             | 1.627           | 0.314    |
//!
//! (SPEC §6: lsq ≈ 1.63 mm, paper settings ≈ 1.79 mm; paper Table 4: 2.49 mm; noise
//! floor 1.596 mm.)

use urdfcal::calibrate::compare::MethodSpec;
use urdfcal::calibrate::study::{median_band, run_trials, Trial};
use urdfcal::calibrate::{CalibrateOptions, KfConfig, KfPreset, Method};
use urdfcal::report::noise_floor_mean;
use urdfcal::sim::{paper_robot, SimOptions};
use urdfcal::urdf::Urdf;

const TRIALS: usize = 100;

fn methods() -> Vec<MethodSpec> {
    let m = |name: &str, method, preset| {
        MethodSpec::new(
            name,
            CalibrateOptions {
                method,
                kf: KfConfig::preset(preset),
                sigma_m: 1e-3,
                ..CalibrateOptions::default()
            },
        )
    };
    vec![
        m("lsq", Method::Lsq, KfPreset::Statistical),
        m("kf statistical", Method::Kf, KfPreset::Statistical),
        m("kf paper", Method::Kf, KfPreset::Paper),
        m("kf paper-table4", Method::Kf, KfPreset::PaperTable4),
    ]
}

struct Medians {
    nominal: f64,
    /// Per method: (vs measurements, vs truth), metres.
    methods: Vec<(f64, f64)>,
    bound: (f64, f64),
}

fn medians(trials: &[Trial]) -> Medians {
    let med = |v: Vec<f64>| {
        assert_eq!(v.len(), TRIALS, "every trial succeeded");
        median_band(&v).0
    };
    let n = trials[0].methods.len();
    Medians {
        nominal: med(trials.iter().map(|t| t.before.vs_measured.mean_m).collect()),
        methods: (0..n)
            .map(|k| {
                let ok = || {
                    trials
                        .iter()
                        .map(|t| t.methods[k].result.as_ref().unwrap().1)
                };
                (
                    med(ok().map(|s| s.vs_measured.mean_m).collect()),
                    med(ok().map(|s| s.vs_truth.unwrap().mean_m).collect()),
                )
            })
            .collect(),
        bound: (
            med(trials
                .iter()
                .map(|t| t.bound.unwrap().vs_measured_mean_m)
                .collect()),
            med(trials
                .iter()
                .map(|t| t.bound.unwrap().vs_truth_mean_m)
                .collect()),
        ),
    }
}

#[test]
fn table3_study_100_trials_lsq_1_631_paper_1_785_table4_2_466() {
    let opts = SimOptions::default();
    assert_eq!(
        (opts.n_identify, opts.n_validate, opts.noise_m),
        (150, 150, 1e-3)
    );
    let trials = run_trials(
        |_| paper_robot(&Urdf::baxter(), false),
        &opts,
        &methods(),
        0,
        TRIALS,
        || {},
    )
    .unwrap();
    let m = medians(&trials);
    let mm = |x: f64| x * 1e3;
    let report = format!(
        "nominal {:.3}; lsq {:.3} / {:.3}; kf statistical {:.3} / {:.3}; kf paper {:.3} / {:.3}; \
         kf paper-table4 {:.3} / {:.3}; bound {:.3} / {:.3} (mm, vs measurements / vs truth)",
        mm(m.nominal),
        mm(m.methods[0].0),
        mm(m.methods[0].1),
        mm(m.methods[1].0),
        mm(m.methods[1].1),
        mm(m.methods[2].0),
        mm(m.methods[2].1),
        mm(m.methods[3].0),
        mm(m.methods[3].1),
        mm(m.bound.0),
        mm(m.bound.1),
    );
    eprintln!("{report}");
    let (lsq, lsq_t) = m.methods[0];
    let (stat, stat_t) = m.methods[1];
    let (paper, _) = m.methods[2];
    let (table4, _) = m.methods[3];
    let floor = noise_floor_mean(1e-3);
    assert!((floor - 1.596e-3).abs() < 5e-7, "{floor}");
    assert!(m.nominal > 9e-3 && m.nominal < 13e-3, "{report}");
    assert!(lsq <= 1.70e-3 && lsq > floor, "{report}");
    assert!(lsq_t <= 0.35e-3, "{report}");
    assert!(
        (stat - lsq).abs() < 1e-9 && (stat_t - lsq_t).abs() < 1e-9,
        "{report}"
    );
    assert!(paper > 1.70e-3 && paper < 1.95e-3, "{report}");
    assert!(table4 > 2.2e-3 && table4 < 2.8e-3, "{report}");
    // The medians of the table in this file's docs, to the printed digits (the trials
    // are seeded, so they are reproducible).
    let printed = [
        ("nominal", m.nominal, 10.828),
        ("lsq", lsq, 1.631),
        ("lsq vs truth", lsq_t, 0.319),
        ("kf paper", paper, 1.785),
        ("kf paper vs truth", m.methods[2].1, 0.797),
        ("kf paper-table4", table4, 2.466),
        ("kf paper-table4 vs truth", m.methods[3].1, 1.930),
        ("bound", m.bound.0, 1.627),
        ("bound vs truth", m.bound.1, 0.314),
    ];
    for (name, got, want_mm) in printed {
        assert!(
            (mm(got) - want_mm).abs() <= 0.0005 + 1e-9,
            "{name}: {:.4} mm, the docs say {want_mm} ({report})",
            mm(got)
        );
    }
    // Least squares sits at the bound (the bound is an expectation; within 5 %).
    assert!((lsq - m.bound.0).abs() < 0.05 * m.bound.0, "{report}");
    assert!((lsq_t - m.bound.1).abs() < 0.15 * m.bound.1, "{report}");
}
