//! `--html` end to end: the file is written beside the other outputs, its inline SVGs
//! parse as XML, it names nothing outside itself, and the numbers it shows are the JSON
//! report's (read back with serde, not by the code that writes the page). The browser
//! check is `tests/browser/check.mjs` (in `.ci/run`).

use super::helpers::*;

fn inline_svgs(html: &str) -> usize {
    let mut n = 0;
    let mut rest = html;
    while let Some(a) = rest.find("<svg") {
        let b = rest[a..].find("</svg>").expect("closed") + a + 6;
        roxmltree::Document::parse(&rest[a..b])
            .unwrap_or_else(|e| panic!("inline SVG does not parse: {e}"));
        n += 1;
        rest = &rest[b..];
    }
    n
}

fn self_contained(html: &str) {
    let l = html.to_lowercase();
    for bad in [
        "http", "src=", "href=", "@import", "<script", "<link", "<img",
    ] {
        assert!(!l.contains(bad), "{bad}");
    }
}

/// `c` with each flag given its file in `d`.
fn with_files<'c>(
    c: &'c mut assert_cmd::Command,
    d: &std::path::Path,
    files: &[(&str, &str)],
) -> &'c mut assert_cmd::Command {
    for (flag, name) in files {
        c.arg(flag).arg(d.join(name));
    }
    c
}

/// Simulates into `d` and calibrates its poses: `o.urdf`, `r.json` and the further
/// outputs `files` (flag, file name) in `d`.
fn simulate_and_calibrate(d: &std::path::Path, files: &[(&str, &str)]) {
    simulate_into(d);
    let mut c = calibrate_simulated(d);
    let out = [("--out", "o.urdf"), ("--report", "r.json")];
    with_files(&mut c, d, &out);
    with_files(&mut c, d, files).assert().success();
}

#[test]
fn calibrate_and_compare_write_a_self_contained_page_with_the_report_numbers() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    simulate_and_calibrate(d, &[("--html", "r.html")]);
    let html = text(&d.join("r.html"));
    let rep: serde_json::Value = serde_json::from_str(&text(&d.join("r.json"))).unwrap();
    self_contained(&html);
    // Per pose, distribution, residuals (no sweeps, no filter).
    assert_eq!(inline_svgs(&html), 3);
    let v = &rep["validate"];
    for key in ["before", "after"] {
        let m = v[key]["vs_measured"]["mean_m"].as_f64().unwrap();
        assert!(html.contains(&format!("{:.3} mm", m * 1e3)), "{key} {m}");
    }
    assert!(html.contains(r#"class="verdict ok""#) || html.contains(r#"class="verdict warn""#));

    let c = on_simulated("compare", d)
        .arg("--json")
        .arg("--html")
        .arg(d.join("c.html"))
        .assert()
        .success();
    let j = json_of(&c);
    let html = text(&d.join("c.html"));
    self_contained(&html);
    // Box plot per method and per pose; the paper's kf has a history (Fig. 5).
    assert_eq!(inline_svgs(&html), 3);
    for m in j["methods"].as_array().unwrap() {
        let Some(mean) = m["vs_measured"]["mean_m"].as_f64() else {
            continue;
        };
        assert!(
            html.contains(&format!("<td class=\"n\">{:.3}</td>", mean * 1e3)),
            "{m}"
        );
    }
}

#[test]
fn demo_writes_html_and_markdown() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    urdfcal()
        .arg("demo")
        .arg("--out")
        .arg(d.join("dd"))
        .args(["--n-identify", "30", "--n-validate", "10"])
        .arg("--html")
        .arg(d.join("demo.html"))
        .arg("--markdown")
        .arg(d.join("demo.md"))
        .assert()
        .success();
    let html = text(&d.join("demo.html"));
    self_contained(&html);
    // Per method, per pose, Fig. 5, plane fits.
    assert_eq!(inline_svgs(&html), 4);
    assert!(html.contains("paper Table 4, after"));
    let md = text(&d.join("demo.md"));
    assert!(md.starts_with("## urdfcal comparison of 9 methods"), "{md}");
}

#[test]
fn with_several_targets_the_residuals_are_drawn_per_target() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    simulate_into_with(d, &["--targets", "A=0,0,0.1,B=0.05,0,0.1"]);
    calibrate_simulated(d)
        .arg("--out")
        .arg(d.join("o.urdf"))
        .arg("--html")
        .arg(d.join("r.html"))
        .assert()
        .success();
    let html = std::fs::read_to_string(d.join("r.html")).unwrap();
    self_contained(&html);
    assert!(inline_svgs(&html) > 0);
    for label in ["target A", "target B"] {
        assert!(html.contains(label), "no residuals for {label}");
    }
    assert!(!html.contains("all poses"));
}

#[test]
fn compare_pages_show_the_prior_calibrations_row_with_the_json_figures() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    simulate_and_calibrate(d, &[]);
    let mut c = on_simulated("compare", d);
    let files = [
        ("--report", "r.json"),
        ("--html", "c.html"),
        ("--markdown", "c.md"),
    ];
    let c = with_files(&mut c, d, &files)
        .arg("--json")
        .assert()
        .success();
    let j = json_of(&c);
    let p = &j["prior_calibration"];
    let label = "prior calibration (r.json)";
    assert_eq!(p["name"], label);
    let html = text(&d.join("c.html"));
    self_contained(&html);
    let md = text(&d.join("c.md"));
    let h = assert_cells_are_the_json(&html_row(&html, label), p, "HTML");
    let m = assert_cells_are_the_json(&markdown_row(&md, label), p, "Markdown");
    println!("prior calibration row [mm]: HTML {h:?}, Markdown {m:?}");
    // The calibrated model is well below the nominal model's error on these poses.
    let nominal = assert_cells_are_the_json(
        &html_row(&html, "nominal model (before)"),
        &j["methods"][0],
        "HTML nominal",
    );
    assert!(h[0] < nominal[0] / 2.0, "{h:?} {nominal:?}");
    // Without --report: no such row on either page.
    let mut c = on_simulated("compare", d);
    with_files(&mut c, d, &[("--html", "n.html"), ("--markdown", "n.md")])
        .assert()
        .success();
    for f in ["n.html", "n.md"] {
        assert!(!text(&d.join(f)).contains("prior calibration"), "{f}");
    }
}
