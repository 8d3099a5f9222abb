//! `urdfcal apply`: patch corrected joint origins into a URDF.

use crate::common::{write_all, CliError, CliResult, Files, Output};
use std::path::PathBuf;
use urdfcal::urdf::write::{patch, Corrections};

#[derive(clap::Args)]
pub struct Args {
    /// URDF file to correct. Default: the embedded Baxter.
    #[arg(long, value_name = "FILE")]
    urdf: Option<PathBuf>,
    /// Corrections: {"origins": {"<joint>": {"xyz": [x, y, z], "rpy": [r, p, y]}}},
    /// absolute values in metres and radians; either key may be left out. A
    /// `calibrate --report` file or a `simulate` truth.json works too: of a file with
    /// other keys, only `origins` is read.
    #[arg(long, value_name = "C.json")]
    corrections: PathBuf,
    /// Output URDF (written atomically).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Allow --out to be the input file (through a symbolic link: its target); the
    /// original is kept as FILE.bak, or FILE.bak.1, FILE.bak.2, ... if that exists.
    #[arg(long)]
    in_place: bool,
}

pub fn run(a: Args) -> CliResult {
    let files = Files::new()
        .input("--urdf", a.urdf.as_deref())
        .input("--corrections", Some(&a.corrections))
        .output("--out", Some(&a.out))
        .in_place("--out", "--urdf", a.in_place)
        .check()?;
    let urdf = match &a.urdf {
        None => urdfcal::urdf::Urdf::baxter(),
        Some(p) => urdfcal::urdf::Urdf::from_file(p)?,
    };
    let file = a.corrections.display().to_string();
    let text = std::fs::read_to_string(&a.corrections)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let hint = r#"expected {"origins": {"<joint name>": {"xyz": [x, y, z], "rpy": [r, p, y]}}}"#;
    let value = crate::json::parse(&file, &text, hint)?;
    if let Some(origins) = value.get("origins") {
        crate::json::check_origins(&file, origins)?;
    }
    let corr: Corrections = match report_origins(&value) {
        Some(origins) => serde_json::from_value(origins).map_err(|e| {
            CliError::with_hint(
                format!("{file}: key 'origins': {e}"),
                r#"expected "origins": {"<joint name>": {"xyz": [x, y, z], "rpy": [r, p, y]}}"#,
            )
        })?,
        None => serde_json::from_value(value)
            .map_err(|e| CliError::with_hint(format!("{file}: {e}"), hint))?,
    };
    let edits = corr.edits(&urdf)?;
    let out = patch(&urdf, &edits)?;
    write_all(&[Output {
        path: &a.out,
        bytes: out.as_bytes(),
        in_place: files.is_in_place("--out"),
    }])?;
    eprintln!(
        "wrote {} ({} joint origin(s) corrected)",
        a.out.display(),
        edits.len()
    );
    Ok(())
}

/// The `origins` key of a JSON object that has other keys too (a `calibrate --report`
/// or a `simulate` truth.json): `{"origins": ...}` alone, as a corrections file. A
/// corrections file proper (`None`) is read strictly: unknown keys are errors (typos
/// must not pass silently).
fn report_origins(v: &serde_json::Value) -> Option<serde_json::Value> {
    let obj = v.as_object()?;
    let origins = obj.get("origins")?;
    (obj.len() > 1).then(|| serde_json::json!({ "origins": origins }))
}
