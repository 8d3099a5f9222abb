//! The model-selection options of `calibrate` (`--keep-weak`, `--fix`, `--free`,
//! `--prior`, `--select`) and what they print.

use crate::common::{CliError, CliResult};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::{CvOptions, GroupPriors, NonlinearOptions};
use urdfcal::params::Unit;

/// The model-selection flags of the estimation options.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelArgs {
    /// lm: keep weakly determined parameters (standard error above 0.5 × 10 mm or
    /// 0.5 × 20 mrad) instead of fixing them at nominal.
    #[arg(long)]
    pub keep_weak: bool,
    /// lm, ekf: parameters never to estimate: names as `urdfcal info` lists them, globs
    /// with * and ? (e.g. left_w2.dphi.*,tool.z).
    #[arg(long, value_name = "NAMES")]
    pub fix: Option<String>,
    /// lm, ekf: parameters to estimate whatever --params says, never fixed as weak
    /// (names or globs as for --fix).
    #[arg(long, value_name = "NAMES")]
    pub free: Option<String>,
    /// lm, ekf: Gaussian priors on the parameters around nominal, per group
    /// (positions, orientations, offsets, base, tool) with a unit (mm, m, mrad, rad,
    /// deg): the fit is then a maximum a posteriori estimate, e.g.
    /// positions=5mm,orientations=10mrad,base=20mm,base=20mrad.
    #[arg(long, value_name = "SPEC")]
    pub prior: Option<String>,
    /// lm, ekf: choose the model by K-fold cross-validation (cv = 5 folds, seeded) over
    /// nested --params groups, weak parameters fixed or kept: cv or cv:K.
    #[arg(long, value_name = "cv[:K]")]
    pub select: Option<String>,
}

fn names(list: &Option<String>) -> Vec<String> {
    list.as_deref()
        .unwrap_or("")
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// Puts the model-selection flags into `nl` (the names are checked against the chain
/// by the library, which names the flag).
pub fn apply_model_args(a: &ModelArgs, nl: &mut NonlinearOptions) -> CliResult {
    nl.weak.keep = a.keep_weak;
    nl.fix = names(&a.fix);
    nl.free = names(&a.free);
    for (flag, v) in [("--fix", &a.fix), ("--free", &a.free)] {
        if v.is_some() && names(v).is_empty() {
            return Err(CliError::with_hint(
                format!("{flag}: no parameter named"),
                format!("e.g. {flag} left_w2.dphi.*,tool.z"),
            ));
        }
    }
    if let Some(p) = &a.prior {
        nl.priors = Some(p.parse::<GroupPriors>().map_err(|e| {
            CliError::with_hint(
                format!("--prior: {e}"),
                "e.g. --prior positions=5mm,orientations=10mrad,tool=5mm",
            )
        })?);
    }
    if let Some(s) = &a.select {
        nl.select = Some(s.parse::<CvOptions>().map_err(|e| {
            CliError::with_hint(
                format!("--select: {e}"),
                "e.g. --select cv or --select cv:10",
            )
        })?);
    }
    Ok(())
}

/// Warnings on stderr: parameters the data cannot see.
pub fn warn_model(rep: &CalibrationReport) {
    if let Some(u) = rep.identifiability.as_ref().and_then(|i| i.unseen.as_ref()) {
        eprintln!("warning: {u}");
    }
}

fn value(v: f64, threshold_m_or_rad: f64, unit_is_m: bool) -> String {
    let u = if unit_is_m { "mm" } else { "mrad" };
    format!(
        "{:.3} {u} (threshold {:.3} {u})",
        v * 1e3,
        threshold_m_or_rad * 1e3
    )
}

/// The weak parameters, the priors and the cross-validation, after the summary.
pub fn print_model(rep: &CalibrationReport) {
    if let Some(id) = &rep.identifiability {
        if let Some(u) = &id.unseen {
            println!("\nnot seen by the data (fixed, listed above): {u}");
        }
        if !id.weak.is_empty() {
            println!("\nweakly determined parameters (standard error > 0.5 × 10 mm / 20 mrad):");
            for w in &id.weak {
                let unit_is_m = rep
                    .parameters
                    .iter()
                    .find(|p| p.name == w.name)
                    .is_some_and(|p| p.unit == Unit::Metre);
                println!(
                    "  {} {}: std error {}{}",
                    if w.fixed { "fixed" } else { "kept" },
                    w.name,
                    value(w.std_error, w.threshold, unit_is_m),
                    if w.fixed { "" } else { " (--keep-weak)" }
                );
            }
            if id.weak.iter().any(|w| w.fixed) {
                println!("  (--keep-weak to estimate them)");
            }
        }
    }
    if let Some(p) = &rep.priors {
        println!(
            "\nmaximum a posteriori with priors {} (around nominal; weak parameters with a prior are kept)",
            p.describe()
        );
    }
    if let Some(ms) = &rep.model_selection {
        println!(
            "\nmodel selection: {}-fold cross-validation (seed {}), held-out RMS of the tool point:",
            ms.folds, ms.seed
        );
        let mut t = crate::table::Table::new(["", "model", "parameters", "cv rms [mm]"]);
        for (k, c) in ms.candidates.iter().enumerate() {
            let (lo, hi) = (
                c.parameters_per_fold.iter().min().copied().unwrap_or(0),
                c.parameters_per_fold.iter().max().copied().unwrap_or(0),
            );
            t.row([
                if k == ms.chosen { "*" } else { "" }.to_string(),
                c.name.clone(),
                if lo == hi {
                    lo.to_string()
                } else {
                    format!("{lo}-{hi}")
                },
                c.cv_rms_m
                    .map(|r| format!("{:.3}", r * 1e3))
                    .unwrap_or_else(|| format!("failed: {}", c.error.clone().unwrap_or_default())),
            ]);
        }
        print!("{}", t.render());
        println!(
            "chosen: {} (then fitted on all poses)",
            ms.candidates[ms.chosen].name
        );
    }
}
