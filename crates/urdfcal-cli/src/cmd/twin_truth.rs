//! Reading a `simulate` truth.json for `compare --truth`: the true parameters and, for
//! the twin (`--scenario paper-experiment`), its joint-side noise and compliances.

use crate::common::{CliError, CliResult};
use nalgebra::{DVector, Vector3};
use serde_json::Value;
use std::path::Path;
use urdfcal::model::{Chain, Params};
use urdfcal::params::Registry;

/// The twin's part of a truth file.
pub struct TwinPart {
    /// Joint-side noise variance per chain joint (rad²).
    pub variance: Vec<f64>,
    /// The true compliance per chain joint (rad/(N·m); 0 = off).
    pub compliance: Vec<f64>,
    /// Gravity in the base frame (m/s²).
    pub gravity: Vector3<f64>,
}

/// A truth file.
pub struct Truth {
    /// The true full parameter vector of the chain.
    pub params: Params,
    /// The twin's part, when the file is the twin's.
    pub twin: Option<TwinPart>,
}

fn num(v: &Value, file: &str, what: &str) -> CliResult<f64> {
    v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
        CliError::with_hint(
            format!("{file}: {what} is not a finite number"),
            "--truth takes the truth.json that `urdfcal simulate` wrote",
        )
    })
}

/// Reads `path` for `chain` (every parameter of the chain must be there by name).
pub fn read(path: &Path, chain: &Chain) -> CliResult<Truth> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let hint = "--truth takes the truth.json that `urdfcal simulate` wrote";
    let v = crate::json::parse(&file, &text, hint)?;
    let params = v
        .get("parameters")
        .and_then(Value::as_object)
        .ok_or_else(|| CliError::with_hint(format!("{file}: no \"parameters\" object"), hint))?;
    let reg = Registry::new(chain);
    let mut values = DVector::zeros(reg.params.len());
    for (slot, p) in reg.params.iter().enumerate() {
        let x = params.get(&p.name).ok_or_else(|| {
            CliError::with_hint(
                format!("{file}: parameter '{}' of the chain is missing", p.name),
                "give the same --urdf/--base/--tip/--tool as the simulation (the twin: --urdf DIR/nominal.urdf --tip left_wrist --tool 0,0,0.1586)",
            )
        })?;
        values[slot] = num(x, &file, &format!("parameter '{}'", p.name))?;
    }
    let params = Params::new(chain.layout(), values).expect("registry length");
    let twin = match v.get("twin") {
        None | Some(Value::Null) => None,
        Some(t) => {
            let per_joint = |key: &str| -> CliResult<Vec<f64>> {
                let m = t.get(key).and_then(Value::as_object).ok_or_else(|| {
                    CliError::with_hint(format!("{file}: twin.{key} is missing"), hint)
                })?;
                chain
                    .joint_names()
                    .iter()
                    .map(|j| {
                        let x = m.get(*j).ok_or_else(|| {
                            CliError::with_hint(
                                format!("{file}: twin.{key} has no joint '{j}'"),
                                hint,
                            )
                        })?;
                        num(x, &file, &format!("twin.{key}.{j}"))
                    })
                    .collect()
            };
            let g = t
                .get("gravity_m_s2")
                .and_then(Value::as_array)
                .filter(|a| a.len() == 3)
                .ok_or_else(|| {
                    CliError::with_hint(format!("{file}: twin.gravity_m_s2 is missing"), hint)
                })?;
            let mut gravity = Vector3::zeros();
            for k in 0..3 {
                gravity[k] = num(&g[k], &file, "twin.gravity_m_s2")?;
            }
            Some(TwinPart {
                variance: per_joint("joint_noise_variance_rad2")?,
                compliance: per_joint("compliance_rad_per_nm")?,
                gravity,
            })
        }
    };
    Ok(Truth { params, twin })
}
