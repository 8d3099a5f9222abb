//! The HTML reports ([`urdfcal::export::html`]) on a seeded simulation of the paper's
//! Baxter arm: every inline SVG parses as XML and draws something, the page refers to
//! nothing outside itself (no URL, no `src=`, no `@import`, no script), the sections
//! that apply are there (and those that do not are left out), the numbers shown equal
//! the report's, and names from the data are escaped. The browser test is
//! `tests/browser/check.mjs` (run by `.ci/run`).

use urdfcal::calibrate::compare::{all_methods, compare, CompareData, MethodSpec};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::study::run_trials;
use urdfcal::calibrate::{calibrate, CalibrateOptions, Method};
use urdfcal::export::html::{
    calibration_html, comparison_html, esc, study_html, study_markdown, study_verdict_line,
    ComparisonPage, ComplianceRow, Evidence, StudyPage,
};
use urdfcal::export::CompareSummaryInput;
use urdfcal::sim::{self, SimOptions, Simulation};
use urdfcal::urdf::Urdf;

fn opts(n: usize) -> SimOptions {
    SimOptions {
        n_identify: n,
        n_validate: n,
        sweep_points: 24,
        sweep_step_rad: 2f64.to_radians(),
        seed: 7,
        ..SimOptions::default()
    }
}

fn simulation(n: usize) -> Simulation {
    sim::simulate(sim::paper_robot(&Urdf::baxter(), false).unwrap(), &opts(n)).unwrap()
}

/// The inline SVG documents of a page (each `<svg ...>...</svg>`).
fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(a) = rest.find("<svg") {
        let b = rest[a..].find("</svg>").expect("an <svg> is closed") + a + "</svg>".len();
        out.push(&rest[a..b]);
        rest = &rest[b..];
    }
    out
}

/// Every rule of a self-contained page, and every chart parses and draws marks.
/// Returns the number of charts.
fn check_page(html: &str) -> usize {
    assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..40]);
    let lower = html.to_lowercase();
    for bad in [
        "http:", "https:", "file:", "data:", "//", "src=", "href=", "@import", "<script", "<link",
        "<img", "<iframe", "<object", "<embed", "xlink:",
    ] {
        // `//` could be a comment or a URL without scheme; the page has neither.
        assert!(!lower.contains(bad), "the page contains {bad:?}");
    }
    // `url(...)` only for the charts' clip paths, in this document (`url(#id)`).
    for (at, _) in lower.match_indices("url(") {
        assert!(lower[at..].starts_with("url(#"), "{}", &html[at..at + 40]);
    }
    let charts = svgs(html);
    assert_eq!(
        charts.len(),
        html.matches("<figure class=\"chart\"").count(),
        "one inline SVG per figure"
    );
    for svg in &charts {
        let doc = roxmltree::Document::parse(svg)
            .unwrap_or_else(|e| panic!("inline SVG does not parse: {e}\n{svg}"));
        // The data layers (lines; boxes and bars) each hold marks.
        let layers: Vec<_> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("g")
                    && matches!(n.attribute("class"), Some("series-group" | "boxes"))
            })
            .collect();
        assert!(!layers.is_empty(), "a chart without data layers:\n{svg}");
        for g in layers {
            let marks = g.descendants().filter(|n| n.is_element()).count() - 1;
            assert!(marks > 0, "an empty data layer:\n{svg}");
        }
        assert!(!svg.contains(">no data<"), "a chart has no data:\n{svg}");
    }
    charts.len()
}

#[test]
fn a_calibration_page_has_the_verdict_the_charts_and_the_report_numbers() {
    let s = simulation(40);
    let chain = &s.robot.chain;
    let o = CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    };
    let cal = calibrate(
        chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        Some(&s.sweeps),
        &o,
    )
    .unwrap();
    let mut rep = CalibrationReport::new(
        chain,
        &cal,
        None,
        o.sigma_m,
        Some(&s.identify),
        Some(&s.validate),
    );
    rep.urdf_file = Some("a<b>&\"c'.urdf".into());
    let ev = Evidence::new(chain, &cal, Some(&s.identify), Some(&s.validate));
    assert_eq!(ev.validate.as_ref().unwrap().after.len(), s.validate.len());
    let html = calibration_html(&rep, &ev);
    // Per-pose, distribution, residuals, plane fits; no filter ran: no Fig. 5.
    assert_eq!(check_page(&html), 4);
    assert!(html.contains(r#"id="verdict""#));
    for id in ["errors", "parameters", "identifiability", "sweeps"] {
        assert!(html.contains(&format!(r#"<section id="{id}">"#)), "{id}");
    }
    for id in ["filter", "compliance", "cross-validation"] {
        assert!(!html.contains(&format!(r#"<section id="{id}">"#)), "{id}");
    }
    // The file name is escaped, never raw.
    assert!(html.contains("a&lt;b&gt;&amp;&quot;c&apos;.urdf"));
    assert!(!html.contains("a<b>"));
    // The mean errors shown are the report's, in mm.
    let v = rep.validate.as_ref().unwrap();
    for x in [v.before.vs_measured.mean_m, v.after.vs_measured.mean_m] {
        assert!(html.contains(&format!("{:.3} mm", x * 1e3)), "{x}");
    }
    // Each estimated parameter has a row with its estimate in mm or mrad.
    for p in rep.parameters.iter().filter(|p| p.estimated) {
        let row = format!(
            "<td>{}</td><td>{}</td>",
            esc(&p.name),
            match p.unit {
                urdfcal::params::Unit::Metre => "mm",
                urdfcal::params::Unit::Radian => "mrad",
                other => panic!("{}: a geometric fit estimated a {other:?}", p.name),
            }
        );
        let at = html.find(&row).unwrap_or_else(|| panic!("no row {row}"));
        let est = format!("<td class=\"n\">{:.3}</td>", p.estimate * 1e3);
        assert!(html[at..at + 400].contains(&est), "{row} {est}");
    }
    // Every parameter the analysis fixed is listed with why.
    let id = rep.identifiability.as_ref().unwrap();
    assert!(!id.fixed.is_empty());
    for f in &id.fixed {
        assert!(
            html.contains(&esc(&format!("fixed: {}", f.reason))),
            "{}",
            f.name
        );
    }
    // The compliance slot renders when the caller fills it.
    let mut ev2 = ev.clone();
    ev2.compliance.push(ComplianceRow {
        joint: "left_<s1>".into(),
        value: 0.25,
        std_error: Some(0.01),
        unit: "mrad/(N·m)".into(),
    });
    let html2 = calibration_html(&rep, &ev2);
    assert!(html2.contains(r#"<section id="compliance">"#));
    assert!(html2.contains("left_&lt;s1&gt;"));
    check_page(&html2);
}

#[test]
fn a_filter_page_draws_one_panel_per_estimated_parameter() {
    let s = simulation(30);
    let chain = &s.robot.chain;
    let o = CalibrateOptions {
        method: Method::AxisKf,
        ..CalibrateOptions::default()
    };
    let cal = calibrate(
        chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        Some(&s.sweeps),
        &o,
    )
    .unwrap();
    let rep = CalibrationReport::new(chain, &cal, Some(o.kf), o.sigma_m, Some(&s.identify), None);
    let html = calibration_html(&rep, &Evidence::new(chain, &cal, Some(&s.identify), None));
    assert_eq!(check_page(&html), 5);
    let fig5 = svgs(&html)
        .into_iter()
        .find(|s| s.contains("Fig. 5"))
        .expect("the filter's chart");
    let doc = roxmltree::Document::parse(fig5).unwrap();
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .count();
    assert_eq!(lines, cal.estimated.len());
    // No validation poses: the errors are shown on the identification poses.
    assert!(html.contains("Error per identification pose"));
}

#[test]
fn comparison_and_study_pages_are_self_contained() {
    let s = simulation(30);
    let methods: Vec<MethodSpec> = all_methods(1e-3);
    let c = compare(
        &s.robot.chain,
        &s.robot.nominal_params,
        &CompareData {
            identify: &s.identify,
            validate: &s.validate,
            sweeps: Some(&s.sweeps),
            truth: Some(&s.robot.true_params),
            sigma_m: 1e-3,
        },
        &methods,
    );
    // A prior calibration's row: mean 1.25, max 3.5, std 0.75, vs truth 0.5 mm.
    let stats = |mean_m: f64, max_m: f64, std_m: f64| urdfcal::report::ErrorStats {
        n: 3,
        mean_m,
        max_m,
        std_m,
        rms_m: mean_m,
    };
    let prior = urdfcal::report::ErrorSummary {
        vs_measured: stats(1.25e-3, 3.5e-3, 0.75e-3),
        vs_truth: Some(stats(0.5e-3, 1e-3, 0.1e-3)),
    };
    let page = ComparisonPage {
        title: "compare <all>",
        subtitle: "",
        comparison: &c,
        summary: CompareSummaryInput {
            identify_file: "i.csv",
            n_identify: s.identify.len(),
            validate_file: "v.csv",
            n_validate: s.validate.len(),
            noise_floor_m: 1.6e-3,
            prior: Some(("prior calibration (r.json)", prior)),
        },
        chain: &s.robot.chain,
        nominal: &s.robot.nominal_params,
        validate: &s.validate,
        truth: Some(&s.robot.true_params),
        trials: None,
        reference_rows: &[("published", [0.01, 0.02, f64::NAN])],
    };
    let html = comparison_html(&page);
    // Box plot per method, per pose, filter history, plane fits.
    assert_eq!(check_page(&html), 4);
    assert!(html.contains("<title>compare &lt;all&gt;</title>"));
    for m in &c.methods {
        assert!(html.contains(&esc(&m.name)), "{}", m.name);
    }
    assert!(html
        .contains("<td class=\"n\">10.000</td><td class=\"n\">20.000</td><td class=\"n\">-</td>"));
    assert!(html.contains(
        "<td>prior calibration (r.json)</td><td class=\"n\">1.250</td><td class=\"n\">3.500</td><td class=\"n\">0.750</td><td class=\"n\">0.500</td>"
    ));
    let md = urdfcal::export::comparison_markdown(&c, &page.summary);
    assert!(
        md.contains("| prior calibration (r.json) | 1.250 | 3.500 | 0.750 | 0.500 |"),
        "{md}"
    );
    let trials = run_trials(
        |_| sim::paper_robot(&Urdf::baxter(), false),
        &opts(25),
        &methods[..4],
        3,
        3,
        || {},
    )
    .unwrap();
    let html = study_html(
        &trials,
        &StudyPage {
            title: "study",
            subtitle: "3 trials",
            noise_floor_m: 1.6e-3,
        },
    );
    assert_eq!(check_page(&html), 1);
    assert!(html.contains("over 3 seeded trials"));
    // The Markdown: the same verdict, a row per model (the nominal and each method).
    let md = study_markdown(&trials, "a | b", 1.6e-3);
    assert!(md.starts_with("## a \\| b\n"), "{md}");
    let (line, some, _) = study_verdict_line(&trials, 1.6e-3);
    assert!(some);
    assert!(md.contains(&line) && html.contains(&esc(&line)), "{md}");
    let rows = md
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| model") && !l.starts_with("| ---"))
        .count();
    assert_eq!(rows, 1 + 4, "{md}");
    for m in &methods[..4] {
        assert!(html.contains(&esc(&m.name)), "{}", m.name);
    }
}

#[test]
fn an_effects_table_page_shows_its_figures_in_mm_and_escapes_its_labels() {
    use urdfcal::export::html::{effects_table_html, effects_table_markdown, EffectsTable};
    let rows = vec![
        ("all <x> | y".to_string(), vec![1.2345e-3, f64::NAN]),
        ("none".to_string(), vec![0.0, 2e-6]),
    ];
    let t = EffectsTable {
        title: "effects",
        subtitle: "1 trial",
        columns: &["lm", "bound"],
        rows: &rows,
        note: "σ floored",
    };
    let html = effects_table_html(&t);
    assert_eq!(check_page(&html), 0);
    assert!(html.contains("<th>effects</th><th class=\"n\">lm</th><th class=\"n\">bound</th>"));
    assert!(html.contains(
        "<td>all &lt;x&gt; | y</td><td class=\"n\">1.234</td><td class=\"n\">-</td></tr>"
    ));
    assert!(html.contains("<td>none</td><td class=\"n\">0.000</td><td class=\"n\">0.002</td>"));
    assert!(html.contains("σ floored"));
    let md = effects_table_markdown(&t);
    assert!(md.starts_with("## effects\n\n1 trial\n"), "{md}");
    assert!(
        md.contains("| effects | lm | bound |\n| --- | ---: | ---: |\n"),
        "{md}"
    );
    assert!(
        md.contains("| all <x> \\| y | 1.234 | - |\n| none | 0.000 | 0.002 |\n"),
        "{md}"
    );
    assert!(md.trim_end().ends_with("σ floored"), "{md}");
}
