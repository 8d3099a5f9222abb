//! Joint compliance on the command line: `--gravity` and `--payload` of the nonlinear
//! methods (`--params ...,compliance[,payload]`), the `compliance.json` written next to
//! the calibrated URDF, and the `--compliance FILE` that `fk` and `validate` apply (a
//! `compliance.json`, or a `calibrate` report with a `compliance` key).

use crate::common::{CliError, CliResult};
use crate::table::Table;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use urdfcal::calibrate::compliance::{ComplianceFile, COMPLIANCE_FORMAT};
use urdfcal::calibrate::CalibrateOptions;
use urdfcal::model::{Chain, ComplianceModel, Params};
use urdfcal::params::Group;
use urdfcal::urdf::Urdf;

/// Largest plausible payload (kg): above it the number is a unit mistake (grams?).
pub const MAX_PAYLOAD_KG: f64 = 1000.0;

/// Gravity when `--gravity` is not given (base link frame, m/s²).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// `--gravity`, `--payload` of `lm` and `ekf`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ComplianceArgs {
    /// lm, ekf with --params ...,compliance: gravity in the base link frame, m/s²
    /// (default 0,0,-9.81).
    #[arg(long, value_name = "X,Y,Z", value_parser = crate::common::parse_vec3, allow_hyphen_values = true)]
    pub gravity: Option<[f64; 3]>,
    /// lm, ekf with --params ...,compliance: a payload of KG kilograms at the tool point,
    /// or at X,Y,Z (metres, tip link frame), e.g. `2.5` or `2.5@0,0,0.1`; its mass is
    /// the start value of `payload.mass` (estimated with --params ...,payload).
    #[arg(long, value_name = "KG[@X,Y,Z]", value_parser = crate::cmd::torques::parse_payload)]
    pub payload: Option<(f64, Option<[f64; 3]>)>,
    /// calibrate with --params ...,compliance: where the joint compliances go (default
    /// compliance.json next to --out; never into the URDF).
    #[arg(long, value_name = "C.json")]
    pub compliance_out: Option<PathBuf>,
}

impl ComplianceArgs {
    /// Sets the compliance model of `opts` (and the payload mass of `nominal`) when the
    /// groups need it; refuses `--gravity`/`--payload` without them, absurd values
    /// and a URDF without masses.
    pub fn apply(
        &self,
        urdf: &Urdf,
        chain: &Chain,
        opts: &mut CalibrateOptions,
        nominal: &mut Params,
    ) -> CliResult {
        let groups = &opts.nonlinear.groups;
        let wanted = groups.iter().any(|g| g.is_non_geometric())
            || opts
                .nonlinear
                .free
                .iter()
                .any(|n| n.contains("compliance") || n.starts_with("payload"));
        if !wanted {
            if let Some(flag) = [
                ("--gravity", self.gravity.is_some()),
                ("--payload", self.payload.is_some()),
            ]
            .into_iter()
            .find_map(|(f, g)| g.then_some(f))
            {
                return Err(CliError::with_hint(
                    format!("{flag} acts only on the joint compliances, and --params has no 'compliance'"),
                    "add compliance to --params (e.g. --params positions,orientations,tool,compliance)",
                ));
            }
            return Ok(());
        }
        if groups.contains(&Group::Payload) && !groups.contains(&Group::Compliance) {
            return Err(CliError::with_hint(
                "--params: 'payload' needs 'compliance' too: the payload mass shows only through the joints' deflection",
                "e.g. --params positions,orientations,tool,compliance,payload",
            ));
        }
        let gravity = self.gravity.unwrap_or(DEFAULT_GRAVITY);
        let g = Vector3::from(gravity);
        if !(g.iter().all(|x| x.is_finite()) && g.norm() > 0.0 && g.norm() < 100.0) {
            return Err(CliError::with_hint(
                format!(
                    "--gravity {gravity:?}: not a plausible gravity vector (m/s², |g| in (0, 100))"
                ),
                "gravity in the base link frame in m/s², e.g. --gravity 0,0,-9.81",
            ));
        }
        let (mass, point) = match self.payload {
            Some((m, p)) => (m, p),
            None => (0.0, None),
        };
        if mass > MAX_PAYLOAD_KG {
            return Err(CliError::with_hint(
                format!(
                    "--payload {mass} kg: more than {MAX_PAYLOAD_KG} kg is not a plausible payload"
                ),
                "the payload is in kilograms (2.5 for 2.5 kg, not 2500 g)",
            ));
        }
        let model = ComplianceModel::new(urdf, chain, g, point.map(Vector3::from))
            .map_err(|e| CliError::input(e.to_string()))?;
        if model.mass_model().carried_mass() <= 0.0 && mass == 0.0 {
            return Err(CliError::with_hint(
                format!(
                    "{}: the links the chain {} -> {} carries have no <inertial> mass: no gravity torque, so no compliance to identify",
                    urdf.file_name,
                    chain.base_link(),
                    chain.tip_link()
                ),
                "use a URDF with <inertial> elements, or give a payload with --payload KG",
            ));
        }
        nominal[chain.layout().payload_mass()] = mass;
        opts.nonlinear.compliance = Some(model);
        Ok(())
    }
}

/// Where `compliance.json` goes: next to the calibrated URDF `out`.
pub fn compliance_path(out: &Path) -> PathBuf {
    out.with_file_name("compliance.json")
}

/// Reads `--compliance FILE`: a `compliance.json`, or a `calibrate` report whose
/// `compliance` key is set.
pub fn read_compliance(path: &Path) -> CliResult<ComplianceFile> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("--compliance {file}: cannot read: {e}")))?;
    // Syntax, truncation and duplicate keys, with the line.
    let v = crate::json::parse(
        &file,
        &text,
        "pass the compliance.json written by `urdfcal calibrate` (or its --report)",
    )?;
    if !v.is_object() {
        return Err(CliError::with_hint(
            format!("{file}: not a compliance file (a JSON object)"),
            format!("pass the compliance.json written by `urdfcal calibrate` (format '{COMPLIANCE_FORMAT}')"),
        ));
    }
    let inner = if v.get("format").is_some() {
        v
    } else if let Some(c) = v.get("compliance") {
        if c.is_null() {
            return Err(CliError::with_hint(
                format!("{file}: the report has no compliances (its fit did not use --params ...,compliance)"),
                "calibrate with --params ...,compliance, or leave --compliance out",
            ));
        }
        c.clone()
    } else {
        return Err(CliError::with_hint(
            format!("{file}: neither a compliance file (no 'format' key) nor a calibrate report with a 'compliance' key"),
            format!("pass the compliance.json written by `urdfcal calibrate` (format '{COMPLIANCE_FORMAT}')"),
        ));
    };
    serde_json::from_value(inner).map_err(|e| {
        CliError::with_hint(
            format!("{file}: not a compliance file: {e}"),
            format!("pass the compliance.json written by `urdfcal calibrate` (format '{COMPLIANCE_FORMAT}')"),
        )
    })
}

/// The compliance model of `c` on `chain` (masses from `urdf`), with its values
/// written into `params`.
pub fn model_of(
    c: &ComplianceFile,
    path: &Path,
    urdf: &Urdf,
    chain: &Chain,
    params: &mut Params,
) -> CliResult<ComplianceModel> {
    c.apply(chain, params)
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
    ComplianceModel::new(urdf, chain, c.gravity_vector(), c.payload_point())
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

/// `--compliance FILE` of `fk` and `validate`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ApplyComplianceArgs {
    /// Joint compliances to apply: the compliance.json written by `calibrate` (or a
    /// calibrate report with a `compliance` key). The joints then stand at
    /// q − C τ(q), τ the gravity torques from this URDF's masses.
    #[arg(long, value_name = "C.json")]
    pub compliance: Option<PathBuf>,
}

/// The poses as a compliant model sees them: deflected by the compliances of
/// `--compliance` (else of `report_compliance`, from the report at `report_path`),
/// their values written into `params`; unchanged without compliances.
pub fn deflect(
    args: &ApplyComplianceArgs,
    report_compliance: Option<(&ComplianceFile, &Path)>,
    urdf: &Urdf,
    chain: &Chain,
    params: &mut Params,
    poses: urdfcal::data::PoseSet,
) -> CliResult<urdfcal::data::PoseSet> {
    let read;
    let (c, path) = match (&args.compliance, report_compliance) {
        (Some(p), _) => {
            read = read_compliance(p)?;
            (&read, p.as_path())
        }
        (None, Some((c, p))) => (c, p),
        (None, None) => return Ok(poses),
    };
    let model = model_of(c, path, urdf, chain, params)?;
    eprintln!(
        "note: applying the joint compliances of {} (the joints stand at q - C g(q))",
        path.display()
    );
    Ok(model.deflect_poses(chain, params.as_slice(), &poses))
}

/// The printed table of the compliances (SI: rad/(N·m) and N·m/rad).
pub fn print_compliance(c: &ComplianceFile) {
    let mut t = Table::new([
        "joint",
        "compliance",
        "± std",
        "stiffness",
        "± std",
        "status",
    ]);
    let num = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.4e}"));
    for j in &c.joints {
        t.row([
            j.joint.clone(),
            format!("{:.4e}", j.compliance),
            num(j.std_error),
            j.stiffness.map_or("-".into(), |k| format!("{k:.1}")),
            j.stiffness_std_error
                .map_or("-".into(), |k| format!("{k:.1}")),
            if j.estimated {
                "estimated".to_string()
            } else {
                j.fixed_reason
                    .as_deref()
                    .map_or("not estimated", |r| {
                        if r.contains("no gravity torque") {
                            "fixed: no gravity torque"
                        } else {
                            "fixed"
                        }
                    })
                    .to_string()
            },
        ]);
    }
    println!(
        "\njoint compliance (rad/(N m); stiffness N m/rad; gravity {:?} m/s² in the base frame; payload {} kg{}):",
        c.gravity,
        c.payload.mass_kg,
        c.payload
            .std_error_kg
            .map(|s| format!(" ± {s:.3}"))
            .unwrap_or_default()
    );
    print!("{}", t.render());
}
