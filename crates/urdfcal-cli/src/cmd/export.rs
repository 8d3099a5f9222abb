//! `--xacro-properties` and `--yaml` of `calibrate` and `apply`: the corrected joint
//! origins in the forms robot descriptions are kept in ([`urdfcal::export::description`]).

use crate::common::{CliError, CliResult};
use std::path::PathBuf;
use urdfcal::urdf::write::OriginEdit;

/// The corrected origins as xacro properties and as YAML.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DescriptionArgs {
    /// Also write the corrected origins as a xacro file of <xacro:property> values,
    /// <joint>_xyz and <joint>_rpy per changed origin (use them as
    /// <origin xyz="${<joint>_xyz}" rpy="${<joint>_rpy}"/>).
    #[arg(long, value_name = "FILE.xacro")]
    pub xacro_properties: Option<PathBuf>,
    /// Also write the same values as YAML (<joint>_xyz: "x y z", <joint>_rpy: "r p y")
    /// for launch files.
    #[arg(long, value_name = "FILE.yaml")]
    pub yaml: Option<PathBuf>,
}

impl DescriptionArgs {
    /// The files to write with their text, for the edits of URDF `source` (a file
    /// name): none when neither flag was given. Two joints that give the same property
    /// name are refused (exit 2).
    pub fn texts(&self, edits: &[OriginEdit], source: &str) -> CliResult<Vec<(&PathBuf, String)>> {
        let fail = |flag: &str, e: urdfcal::export::ExportError| {
            CliError::with_hint(
                format!("{flag}: {e}"),
                "rename one of the joints in the URDF (or leave the flag out)",
            )
        };
        let mut out = Vec::new();
        if let Some(p) = &self.xacro_properties {
            let t = urdfcal::export::xacro_properties(edits, source)
                .map_err(|e| fail("--xacro-properties", e))?;
            out.push((p, t));
        }
        if let Some(p) = &self.yaml {
            let t =
                urdfcal::export::yaml_properties(edits, source).map_err(|e| fail("--yaml", e))?;
            out.push((p, t));
        }
        Ok(out)
    }
}
