//! The CLI's calibration sequence (`urdfcal-cli/src/cmd/calibrate.rs`) on library
//! calls, shared by `calibrate` and `calibrate_files`: the tracker-frame check (which
//! adds the group `base` when `params` is not given), the calibration, the byte-exact
//! URDF patch, the JSON report, the usability verdict (a fit that is not usable raises
//! `UnusableFitError` unless `force=True`) and the fingerprints. The GIL is released for
//! all of it.

use crate::calib::Calibration;
use crate::errors::{unusable, LibError};
use nalgebra::Vector3;
use pyo3::prelude::*;
use std::sync::Arc;
use urdfcal::calibrate::fingerprint::Fingerprints;
use urdfcal::calibrate::frame::{base_frame_decision, check_frame, BaseFrameDecision, FrameCheck};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::verdict::Usability;
use urdfcal::calibrate::{
    calibrate as lib_calibrate, CalibrateOptions, Calibration as LibCalibration,
};
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::model::patch::origin_edits;
use urdfcal::model::Chain as LibChain;
use urdfcal::urdf::write::patch;
use urdfcal::urdf::Urdf;

/// What the flow needs of the input.
pub struct Inputs {
    pub urdf: Arc<Urdf>,
    pub chain: Arc<LibChain>,
    pub tool: Vector3<f64>,
    pub poses: Option<PoseSet>,
    pub sweeps: Option<SweepSet>,
    pub validate: Option<PoseSet>,
    pub params_given: bool,
    pub out_file: Option<String>,
}

/// The CLI's `measurement_frame`: the default fit estimates the base frame; the notes
/// and warnings it prints are returned.
fn measurement_frame(
    f: &FrameCheck,
    opts: &mut CalibrateOptions,
    params_given: bool,
    chain: &LibChain,
) -> Vec<String> {
    let method = opts.method;
    let (decision, what) = base_frame_decision(f, opts, params_given, chain);
    match decision {
        BaseFrameDecision::AlreadyEstimated => vec![],
        BaseFrameDecision::Added => vec![format!(
            "note: {what}; estimating the base frame too (group 'base'): it goes into the report, not the URDF"
        )],
        BaseFrameDecision::NotSelected => vec![format!(
            "warning: {what}; params has no 'base', so the URDF will absorb that frame (hint: add base to params)"
        )],
        BaseFrameDecision::CannotEstimate => vec![format!(
            "warning: {what}; '{}' cannot estimate a base frame (hint: use method='lm')",
            method.as_str()
        )],
    }
}

/// Everything after the inputs are read, without the GIL.
fn flow(inp: &Inputs, mut opts: CalibrateOptions, force: bool) -> Result<Flow, LibError> {
    let chain = &inp.chain;
    let method = opts.method;
    if method.needs_poses() && inp.poses.is_none() {
        return Err(LibError::Other(
            "CalibrationError",
            format!("method '{}' needs measured poses", method.as_str()),
            Some("pass poses (or method='axis' with sweeps)".into()),
        ));
    }
    if method.needs_sweeps() && inp.sweeps.is_none() {
        return Err(LibError::Other(
            "CalibrationError",
            format!("method '{}' needs sweeps", method.as_str()),
            Some("pass sweeps, or use method='lm'".into()),
        ));
    }
    let nominal = chain.nominal_params(inp.tool);
    let frame = inp
        .poses
        .as_ref()
        .and_then(|p| check_frame(chain, &nominal, p, opts.sigma_m));
    let mut notes = vec![];
    if let Some(f) = frame.as_ref().filter(|f| f.another_frame) {
        notes = measurement_frame(f, &mut opts, inp.params_given, chain);
    }
    let cal = lib_calibrate(
        chain,
        &nominal,
        inp.poses.as_ref(),
        inp.sweeps.as_ref(),
        &opts,
    )?;
    let edits = origin_edits(chain, &cal.nominal, &cal.params);
    let text = patch(&inp.urdf, &edits)?;
    let kf = method.uses_kf().then_some(opts.kf);
    let mut report = CalibrationReport::new(
        chain,
        &cal,
        kf,
        opts.sigma_m,
        inp.poses.as_ref(),
        inp.validate.as_ref(),
    );
    let verdict = Usability::of(
        chain,
        &cal,
        inp.poses.as_ref(),
        inp.validate.as_ref(),
        opts.sigma_m,
        frame.as_ref(),
    );
    // As the CLI: the outputs are written for a usable fit or with --force, and the
    // report says which.
    let refused = !verdict.usable;
    let writes = !refused || force;
    report.usability = Some(Usability {
        forced: refused && force,
        ..verdict.clone()
    });
    report.frame_check = frame;
    report.urdf_file = Some(inp.urdf.file_name.clone());
    report.out_file = inp.out_file.clone().filter(|_| writes);
    report.fingerprint = Some(Fingerprints::new(
        inp.urdf.source(),
        chain,
        &inp.tool,
        writes.then_some(text.as_str()),
    ));
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    Ok(Flow {
        cal,
        text,
        report,
        json,
        verdict,
        notes,
        edits,
    })
}

/// What [`flow`] produced.
struct Flow {
    cal: LibCalibration,
    text: String,
    report: CalibrationReport,
    json: String,
    verdict: Usability,
    notes: Vec<String>,
    edits: Vec<urdfcal::urdf::write::OriginEdit>,
}

/// Runs the flow and applies the verdict (`force`).
pub fn run(
    py: Python<'_>,
    inp: Inputs,
    opts: CalibrateOptions,
    force: bool,
) -> PyResult<Calibration> {
    let method = opts.method;
    let Flow {
        cal,
        text,
        report,
        json,
        verdict,
        notes,
        edits,
    } = py
        .detach(|| flow(&inp, opts, force))
        .map_err(|e| e.into_py(py))?;
    if !verdict.usable && !force {
        let mut hint = vec!["likely causes, most likely first:".to_string()];
        for (k, c) in verdict.causes.iter().enumerate() {
            hint.push(format!("  {}. {c}", k + 1));
        }
        hint.push("force=True returns the calibration anyway".into());
        return Err(unusable(
            py,
            format!(
                "the fit ({}) is not usable: {}",
                method.as_str(),
                verdict.reasons.join("; ")
            ),
            hint.join("\n"),
            verdict.causes.clone(),
        ));
    }
    let warnings = py.import("warnings")?;
    for n in &notes {
        warnings.call_method1("warn", (n.as_str(),))?;
    }
    let kin = inp.chain.kinematics(cal.params.as_slice());
    Ok(Calibration {
        chain: inp.chain,
        cal,
        kin,
        report_json: json,
        report,
        edits,
        source: inp.urdf.file_name.clone(),
        urdf_text: text,
        usable: verdict.usable,
        notes,
    })
}
