//! The HTML report of one calibration (`calibrate --html`).

use super::evidence::{norms_mm, Evidence};
use super::page::{milli, scaled, unit_display, Page, Tone};
use crate::calibrate::report::{CalibrationReport, SweepSummary};
use crate::export::markdown::{verdict_line, warnings};
use crate::report::ErrorStats;
use urdfcal_plot::{
    BoxChart, BoxStyle, LineChart, PoseErrorChart, RefLine, Series, SmallMultiples, Summary,
};

/// The verdict banner's colour: usable without warnings, usable with some, not usable.
pub(crate) fn tone_of(r: &CalibrationReport) -> (Tone, &'static str) {
    match &r.usability {
        Some(u) if !u.usable => (Tone::Bad, "NOT USABLE."),
        Some(_) if warnings(r).is_empty() => (Tone::Ok, "Usable."),
        Some(_) => (Tone::Warn, "Usable, with warnings."),
        None => (Tone::Warn, "Not tested."),
    }
}

/// The HTML report of a calibration (module docs of [`super`]): `r` is the JSON report,
/// `ev` the per-pose errors ([`Evidence::new`]).
pub fn calibration_html(r: &CalibrationReport, ev: &Evidence) -> String {
    let title = format!(
        "urdfcal calibration: {} on {} → {}",
        r.method, r.base, r.tip
    );
    let mut p = Page::new(
        &title,
        &format!(
            "URDF {}{}; σ {} mm per axis (stated){}",
            r.urdf_file.as_deref().unwrap_or("(not named)"),
            r.out_file
                .as_deref()
                .map(|f| format!(", calibrated URDF {f}"))
                .unwrap_or_else(|| ", no URDF written".into()),
            milli(r.sigma_m),
            r.sigma_posterior_m
                .map(|s| format!(", {} mm a posteriori", milli(s)))
                .unwrap_or_default()
        ),
    );
    let (tone, head) = tone_of(r);
    let line = verdict_line(r);
    // The banner's head says the verdict: the line without its first word.
    let text = ["usable: ", "NOT usable: ", "not tested: "]
        .iter()
        .find_map(|w| line.strip_prefix(w))
        .unwrap_or(&line);
    p.verdict(tone, head, text);
    let shown = r.validate.as_ref().or(r.identify.as_ref());
    let mut kpis = Vec::new();
    if let Some(ba) = shown {
        let set = if r.validate.is_some() {
            "validation"
        } else {
            "identification"
        };
        kpis.push((
            format!("{} mm", milli(ba.before.vs_measured.mean_m)),
            format!("mean error before ({set})"),
        ));
        kpis.push((
            format!("{} mm", milli(ba.after.vs_measured.mean_m)),
            format!("mean error after ({set})"),
        ));
    }
    kpis.push((
        format!("{} mm", milli(r.noise_floor_mean_m)),
        "noise floor 2σ√(2/π)".into(),
    ));
    if let Some(b) = r.bound {
        kpis.push((
            format!("{} mm", milli(b.vs_measured_mean_m)),
            "estimation bound (vs measurements)".into(),
        ));
    }
    p.kpis(&kpis);
    let w = warnings(r);
    if !w.is_empty() {
        p.open("warnings", "Warnings");
        p.warnings(&w);
        if let Some(u) = r.usability.as_ref().filter(|u| !u.usable) {
            p.para("Likely causes, most likely first:");
            p.warnings(&u.causes);
        }
        p.close();
    }
    errors_section(&mut p, r, ev);
    parameters_section(&mut p, r);
    identifiability_section(&mut p, r);
    kf_section(&mut p, r);
    sweeps_section(&mut p, &r.sweeps, None);
    selection_section(&mut p, r);
    compliance_section(&mut p, r, ev);
    p.finish(
        &title,
        &format!(
            "Written by urdfcal {}. Every number in the JSON report is SI (m, rad); this page shows mm and mrad.",
            r.urdfcal_version
        ),
    )
}

fn stats_row(label: &str, vs: &str, b: &ErrorStats, a: &ErrorStats) -> Vec<String> {
    let (set, file) = label.split_once('\u{2}').unwrap_or((label, ""));
    vec![
        set.to_string(),
        file.to_string(),
        vs.to_string(),
        milli(b.mean_m),
        milli(b.max_m),
        milli(b.std_m),
        milli(a.mean_m),
        milli(a.max_m),
        milli(a.std_m),
    ]
}

fn errors_section(p: &mut Page, r: &CalibrationReport, ev: &Evidence) {
    p.open("errors", "Position error before and after calibration");
    let mut rows = Vec::new();
    for (set, ba) in [("identification", &r.identify), ("validation", &r.validate)] {
        let Some(ba) = ba else { continue };
        let label = format!("{set}\u{2}{} ({} poses)", ba.file, ba.n_poses);
        rows.push(stats_row(
            &label,
            "measured",
            &ba.before.vs_measured,
            &ba.after.vs_measured,
        ));
        if let (Some(b), Some(a)) = (ba.before.vs_truth, ba.after.vs_truth) {
            rows.push(stats_row(&label, "truth", &b, &a));
        }
    }
    if rows.is_empty() {
        p.para("No poses were given: no position errors.");
        p.close();
        return;
    }
    p.column_groups(&[
        ("", 3),
        ("before (nominal) [mm]", 3),
        ("after (calibrated) [mm]", 3),
    ]);
    p.table(
        &[
            "poses", "file", "vs", "mean", "max", "std", "mean", "max", "std",
        ],
        3,
        &rows,
    );
    p.para(&format!(
        "Noise floor (a perfect model against these measurements): {} mm{}.",
        milli(r.noise_floor_mean_m),
        r.bound
            .map(|b| format!(
                "; estimation bound for the estimated parameters on the validation poses: {} mm against the measurements, {} mm against the truth",
                milli(b.vs_measured_mean_m),
                milli(b.vs_truth_mean_m)
            ))
            .unwrap_or_default()
    ));
    let shown = ev.validate.as_ref().or(ev.identify.as_ref());
    if let Some(s) = shown {
        let which = if ev.validate.is_some() {
            "validation"
        } else {
            "identification"
        };
        let chart = PoseErrorChart::new(format!("Error per {which} pose ({})", s.file))
            .labels(
                format!("{which} pose"),
                "position error vs measurement [mm]",
            )
            .series("nominal (before)", &norms_mm(&s.before))
            .series("calibrated (after)", &norms_mm(&s.after))
            .noise_floor(r.noise_floor_mean_m * 1e3)
            .means(true)
            .size(1100.0, 380.0);
        p.figure(
            &chart.to_svg(),
            &format!(
                "Position error of every {which} pose before and after (cf. the paper's Fig. 6/7); dashed: the means and the noise floor."
            ),
        );
    }
    p.grid();
    let mut dist = BoxChart::new("Error distribution")
        .y_label("position error [mm]")
        .size(560.0, 340.0);
    for (set, s) in [
        ("identification", &ev.identify),
        ("validation", &ev.validate),
    ] {
        if let Some(s) = s {
            dist.push(set, "before", &norms_mm(&s.before));
            dist.push(set, "after", &norms_mm(&s.after));
        }
    }
    p.figure(
        &dist.to_svg(),
        "Box: quartiles; whiskers: 5–95 %; diamond: mean; circles: min and max.",
    );
    if !ev.residuals.is_empty() {
        let mut res = BoxChart::new("Residuals per axis after calibration")
            .y_label("residual (model − measured) [mm]")
            .size(560.0, 340.0);
        for (label, v) in &ev.residuals {
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                let c: Vec<f64> = v.iter().map(|e| e[k] * 1e3).collect();
                res.push(axis, label, &c);
            }
        }
        p.figure(
            &res.to_svg(),
            "Identification poses, in the measurement frame: a box off zero is a bias the model does not explain.",
        );
    }
    p.end_grid();
    p.close();
}

fn parameters_section(p: &mut Page, r: &CalibrationReport) {
    p.open("parameters", "Parameters");
    let mut why: Vec<(String, String)> = Vec::new();
    if let Some(id) = &r.identifiability {
        for f in &id.fixed {
            why.push((f.name.clone(), f.reason.clone()));
        }
        for f in &id.fixed_after_fit {
            let reason = id
                .weak
                .iter()
                .find(|w| &w.name == f)
                .map(|w| {
                    format!(
                        "weakly determined: standard error {} above the threshold {}",
                        milli(w.std_error),
                        milli(w.threshold)
                    )
                })
                .unwrap_or_else(|| {
                    "not determined by the data at the solution (standard error too large)".into()
                });
            why.push((f.clone(), reason));
        }
    }
    let mut rows = Vec::new();
    for e in &r.parameters {
        let fixed = why.iter().find(|(n, _)| *n == e.name);
        if !e.estimated && fixed.is_none() {
            continue;
        }
        let (u, f) = unit_display(e.unit);
        let row = if e.estimated {
            vec![
                e.name.clone(),
                u.into(),
                scaled(e.nominal, f),
                scaled(e.estimate, f),
                scaled(e.estimate - e.nominal, f),
                e.std_error
                    .map(|s| scaled(s, f))
                    .unwrap_or_else(|| "-".into()),
                "estimated".into(),
            ]
        } else {
            vec![
                format!("\u{1}fixed\u{1}{}", e.name),
                u.into(),
                scaled(e.nominal, f),
                scaled(e.estimate, f),
                "".into(),
                "".into(),
                format!("fixed: {}", fixed.map_or("", |f| f.1.as_str())),
            ]
        };
        rows.push(row);
    }
    let n_est = r.parameters.iter().filter(|e| e.estimated).count();
    let others = r.parameters.len() - rows.len();
    p.para(&format!(
        "{n_est} of {} parameters estimated; {} fixed at nominal by the analysis; {others} not in the estimated groups (kept at nominal). Lengths in mm, angles in mrad.",
        r.parameters.len(),
        rows.len() - n_est
    ));
    if !rows.is_empty() {
        p.table_cols(
            &[&crate::export::PARAMETER_COLUMNS[..], &["status"]].concat(),
            2..6,
            &rows,
        );
    }
    if !r.origins.is_empty() {
        p.para(&format!(
            "{} joint origin(s) corrected in the URDF: {}.",
            r.origins.len(),
            r.origins.keys().cloned().collect::<Vec<_>>().join(", ")
        ));
    }
    if let Some(b) = &r.base_frame {
        p.para(&format!(
            "Estimated base frame (world_from_base, in the report, not the URDF): xyz [{}] mm, rotation vector [{}] mrad.",
            b.xyz.iter().map(|x| milli(*x)).collect::<Vec<_>>().join(", "),
            b.rotation_vector
                .iter()
                .map(|x| milli(*x))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    p.para(&format!(
        "Tool point in the tip frame: [{}] mm.",
        r.tool
            .iter()
            .map(|x| milli(*x))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    p.close();
}

fn identifiability_section(p: &mut Page, r: &CalibrationReport) {
    p.open("identifiability", "Identifiability");
    let n_est = r.parameters.iter().filter(|e| e.estimated).count();
    match &r.identifiability {
        Some(id) => {
            let mut s = format!(
                "The analysis considered {} candidate parameters. The identification poses determine {} independent combinations of them (rank {}; the model itself allows {}), so {} were estimated and {} kept at their nominal values{}.",
                id.candidates.len(),
                id.rank,
                id.rank,
                id.structural_rank,
                n_est,
                id.fixed.len() + id.fixed_after_fit.len(),
                id.condition_number
                    .map(|c| format!("; the condition number of the scaled Jacobian is {c:.3e}"))
                    .unwrap_or_default()
            );
            if id.rank < id.structural_rank {
                s.push_str(" The data see fewer combinations than the model allows: more varied poses would determine more.");
            }
            p.para(&s);
            if let Some(u) = &id.unseen {
                p.warnings(std::slice::from_ref(u));
            }
            if !id.near_unidentifiable.is_empty() {
                p.para(&format!(
                    "Poorly determined but kept (their standard errors are inflated by near-dependence): {}.",
                    id.near_unidentifiable.join(", ")
                ));
            }
        }
        None => p.para(&format!(
            "The method {} estimates a fixed set of {} parameters; it runs no identifiability analysis (methods lm and ekf do).",
            r.method, n_est
        )),
    }
    if let Some(lm) = &r.lm {
        p.para(&format!(
            "Levenberg–Marquardt: {:?} after {} iterations, cost {:.4e} → {:.4e}{}; {} pose(s) down-weighted by the robust loss.",
            lm.termination,
            lm.iterations,
            lm.initial_cost,
            lm.cost,
            if lm.converged { "" } else { " (NOT converged)" },
            lm.downweighted.len()
        ));
    }
    if let (Some(post), Some(scale)) = (r.sigma_posterior_m, r.residual_scale) {
        p.para(&format!(
            "σ per axis: stated {} mm, a posteriori {} mm (residual scale {:.3}); the standard errors, the bound and the noise floor use the {} one.",
            milli(post / scale),
            milli(post),
            scale,
            if r.sigma_fixed { "stated" } else { "a-posteriori" }
        ));
    }
    p.close();
}

fn kf_section(p: &mut Page, r: &CalibrationReport) {
    let Some(h) = &r.kf_history else { return };
    if h.steps.is_empty() {
        return;
    }
    p.open("filter", "The filter's estimates over its steps");
    let panels: Vec<LineChart> = h
        .parameters
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let e = r.parameters.iter().find(|e| &e.name == name);
            let (u, f) = e.map_or(("mm", 1e3), |e| unit_display(e.unit));
            // A short row (a hand-edited report) leaves a gap, not a panic.
            let v: Vec<f64> = h
                .steps
                .iter()
                .map(|s| s.get(i).map_or(f64::NAN, |x| x * f))
                .collect();
            let mut c = LineChart::new(name.clone())
                .x_label("pose")
                .y_label(u)
                .series(Series::from_values("estimate", &v, 0.0));
            if let Some(e) = e {
                c = c.reference(RefLine::new(e.nominal * f, "nominal").in_legend(true));
            }
            c
        })
        .collect();
    let n = panels.len();
    p.figure(
        &SmallMultiples::new(
            format!("Parameter estimates after each pose: {} (cf. the paper's Fig. 5)", r.method),
            panels,
        )
        .columns(4)
        .to_svg(),
        &format!(
            "{n} parameters; dashed: the nominal value. A curve still moving at the last pose has not settled: more poses would change it."
        ),
    );
    p.close();
}

/// The plane-fit table and chart of the sweeps (the paper's Table 2).
pub(crate) fn sweeps_section(p: &mut Page, sweeps: &[SweepSummary], method: Option<&str>) {
    if sweeps.is_empty() {
        return;
    }
    p.open(
        "sweeps",
        &match method {
            Some(m) => format!("Joint axes from the sweeps: plane-fit quality ({m})"),
            None => "Joint axes from the sweeps: plane-fit quality".into(),
        },
    );
    let label = |s: &SweepSummary| match &s.target {
        Some(t) => format!("{} ({t})", s.joint),
        None => s.joint.clone(),
    };
    let rows: Vec<Vec<String>> = sweeps
        .iter()
        .map(|s| {
            vec![
                label(s),
                s.n_points.to_string(),
                format!("{:.1}", s.sweep_rad.to_degrees()),
                milli(s.radius_m),
                format!("{:.4}", s.fit_rms_m * 1e3),
                format!("{:.4}", s.flatness_m * 1e3),
                format!("{:.4}", s.circle_rms_m * 1e3),
                format!("{:.3}", s.direction_std_rad * 1e3),
            ]
        })
        .collect();
    p.table(
        &[
            "joint",
            "points",
            "swept [deg]",
            "radius [mm]",
            "plane rms [mm]",
            "flatness [mm]",
            "circle rms [mm]",
            "axis std [mrad]",
        ],
        1,
        &rows,
    );
    let warned: Vec<String> = sweeps
        .iter()
        .flat_map(|s| s.warnings.iter().map(move |w| format!("{}: {w}", label(s))))
        .collect();
    p.warnings(&warned);
    let mut chart = BoxChart::new("Plane and circle fit per swept joint")
        .style(BoxStyle::Bar)
        .y_label("RMS distance [mm]")
        .size(1100.0, 320.0);
    for s in sweeps {
        let l = label(s);
        chart.push_summary(
            &l,
            "plane rms",
            Summary::mean_max(s.fit_rms_m * 1e3, f64::NAN),
        );
        chart.push_summary(
            &l,
            "circle rms",
            Summary::mean_max(s.circle_rms_m * 1e3, f64::NAN),
        );
    }
    p.figure(
        &chart.to_svg(),
        "RMS distance of each sweep's points to its fitted plane and circle (cf. the paper's Table 2): a bar far above the tracker noise is a wobbling joint or a bad sweep.",
    );
    p.close();
}

fn selection_section(p: &mut Page, r: &CalibrationReport) {
    let Some(m) = &r.model_selection else { return };
    p.open("cross-validation", "Model choice by cross-validation");
    p.para(&format!(
        "{} folds (seed {}); the model with the smallest held-out RMS error (or the smallest within its noise) was chosen: {}.",
        m.folds,
        m.seed,
        m.chosen().name
    ));
    let rows: Vec<Vec<String>> = m
        .candidates
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let name = if k == m.chosen {
                format!("\u{1}best\u{1}{} (chosen)", c.name)
            } else {
                c.name.clone()
            };
            vec![
                name,
                c.groups
                    .iter()
                    .map(|g| g.as_str())
                    .collect::<Vec<_>>()
                    .join(","),
                if c.keep_weak { "kept" } else { "fixed" }.into(),
                c.error.clone().unwrap_or_default(),
                c.parameters_per_fold
                    .iter()
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
                    .join("/"),
                c.cv_rms_m.map(milli).unwrap_or_else(|| "-".into()),
            ]
        })
        .collect();
    p.table(
        &[
            "model",
            "groups",
            "weak",
            "failure",
            "parameters per fold",
            "held-out rms [mm]",
        ],
        4,
        &rows,
    );
    p.close();
}

fn compliance_section(p: &mut Page, r: &CalibrationReport, ev: &Evidence) {
    if let Some(c) = &r.compliance {
        p.open("compliance", "Joint compliance");
        p.para(&format!(
            "Each joint stands at q − c·τ(q) when its encoder reads q (τ the gravity torque, gravity {:.3}, {:.3}, {:.3} m/s² in the base frame). Compliance c in mrad/(N·m) (mm/N for a prismatic joint), stiffness 1/c in N·m/rad (N/m).",
            c.gravity[0], c.gravity[1], c.gravity[2]
        ));
        let opt = |x: Option<f64>, f: f64| x.map(|v| scaled(v, f)).unwrap_or_else(|| "-".into());
        let rows: Vec<Vec<String>> = c
            .joints
            .iter()
            .map(|j| {
                let status = if j.estimated {
                    "estimated".to_string()
                } else {
                    match &j.fixed_reason {
                        Some(why) => format!("fixed: {why}"),
                        None => "not estimated".to_string(),
                    }
                };
                vec![
                    j.joint.clone(),
                    scaled(j.compliance, 1e3),
                    opt(j.std_error, 1e3),
                    opt(j.stiffness, 1.0),
                    opt(j.stiffness_std_error, 1.0),
                    status,
                ]
            })
            .collect();
        p.table_cols(
            &[
                "joint",
                "compliance [mrad/(N·m)]",
                "std error",
                "stiffness [N·m/rad]",
                "std error",
                "status",
            ],
            1..5,
            &rows,
        );
        let pl = &c.payload;
        p.para(&format!(
            "Payload {} kg{}{}.",
            scaled(pl.mass_kg, 1.0),
            pl.std_error_kg
                .map(|s| format!(" ± {} kg", scaled(s, 1.0)))
                .unwrap_or_default(),
            if pl.estimated {
                " (estimated)"
            } else {
                " (given)"
            }
        ));
        p.close();
        return;
    }
    if ev.compliance.is_empty() {
        return;
    }
    p.open("compliance", "Joint compliance");
    let rows: Vec<Vec<String>> = ev
        .compliance
        .iter()
        .map(|c| {
            vec![
                c.joint.clone(),
                c.unit.clone(),
                format!("{:.4}", c.value),
                c.std_error
                    .map(|s| format!("{s:.4}"))
                    .unwrap_or_else(|| "-".into()),
            ]
        })
        .collect();
    p.table(&["joint", "unit", "estimate", "std error"], 2, &rows);
    p.close();
}
