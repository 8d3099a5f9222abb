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
    #[command(flatten)]
    forms: crate::cmd::export::DescriptionArgs,
}

pub fn run(a: Args) -> CliResult {
    let files = Files::new()
        .input("--urdf", a.urdf.as_deref())
        .input("--corrections", Some(&a.corrections))
        .output("--out", Some(&a.out))
        .output("--xacro-properties", a.forms.xacro_properties.as_deref())
        .output("--yaml", a.forms.yaml.as_deref())
        .in_place("--out", "--urdf", a.in_place)
        .check()?;
    let urdf = match &a.urdf {
        None => urdfcal::urdf::Urdf::baxter(),
        Some(p) => {
            let urdf = urdfcal::urdf::Urdf::from_file(p)?;
            crate::checks::urdf(&urdf)?;
            urdf
        }
    };
    let file = a.corrections.display().to_string();
    let text = std::fs::read_to_string(&a.corrections)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let hint = r#"expected {"origins": {"<joint name>": {"xyz": [x, y, z], "rpy": [r, p, y]}}}"#;
    let value = crate::json::parse(&file, &text, hint)?;
    let problem = value.get("origins").and_then(crate::json::origins_problem);
    let corr: Corrections = match report_origins(&value) {
        Some(origins) => serde_json::from_value(origins).map_err(|e| match &problem {
            Some((what, h)) => CliError::with_hint(format!("{file}: key 'origins': {what}"), h),
            None => CliError::with_hint(
                format!("{file}: key 'origins': {e}"),
                r#"expected "origins": {"<joint name>": {"xyz": [x, y, z], "rpy": [r, p, y]}}"#,
            ),
        })?,
        None => strict(
            text.strip_prefix('\u{feff}').unwrap_or(&text),
            &file,
            problem.as_ref(),
        )?,
    };
    if let Some((what, h)) = problem {
        return Err(CliError::with_hint(format!("{file}: {what}"), h));
    }
    let edits = corr.edits(&urdf)?;
    let out = patch(&urdf, &edits)?;
    let forms = a.forms.texts(&edits, &urdf.file_name)?;
    let mut outputs = vec![Output {
        path: &a.out,
        bytes: out.as_bytes(),
        in_place: files.is_in_place("--out"),
    }];
    outputs.extend(forms.iter().map(|(p, text)| Output {
        path: p,
        bytes: text.as_bytes(),
        in_place: false,
    }));
    // The URDF and the other forms together, or none.
    write_all(&outputs)?;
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

/// A corrections file proper: unknown keys are errors (typos must not pass silently);
/// read from the text again for the line and column of a shape error, said in the words
/// of `problem` when [`crate::json::origins_problem`] found one.
fn strict(text: &str, file: &str, problem: Option<&(String, String)>) -> CliResult<Corrections> {
    serde_json::from_str(text).map_err(|e| {
        // serde_json's message ends with " at line L column C": say it once, up front.
        let full = e.to_string();
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        let what = full.strip_suffix(&suffix).unwrap_or(&full);
        let (what, hint) = match problem {
            Some((w, h)) => (w.as_str(), h.as_str()),
            None => (
                what,
                r#"expected {"origins": {"<joint name>": {"xyz": [x, y, z], "rpy": [r, p, y]}}}"#,
            ),
        };
        CliError::with_hint(format!("{file}:{}:{}: {what}", e.line(), e.column()), hint)
    })
}
