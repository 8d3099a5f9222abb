//! The corrected joint origins as xacro properties and as YAML.
//!
//! Each changed origin gives two values, `<name>_xyz` (metres) and `<name>_rpy`
//! (radians, fixed-axis roll, pitch, yaw as in URDF), each a string of three numbers
//! written with [`format_number`] (9 decimals, the URDF patcher's format), so the values
//! equal those of the patched URDF.
//!
//! **Names.** `<name>` is [`property_base`] of the joint name: every character other than
//! `A-Z`, `a-z`, `0-9` and `_` becomes `_`, and `j_` is put in front of a name that
//! starts with a digit or with `__` (xacro property names must be Python identifiers
//! that do not start with `__`). The suffixes `_xyz`/`_rpy` keep every name clear of
//! Python keywords and of YAML's special words (`true`, `null`, ...). Two joints whose
//! names give the same `<name>` (`left-s1` and `left_s1`) are refused
//! ([`ExportError::NameCollision`]) rather than one overwriting the other.

use crate::urdf::format_number;
use crate::urdf::write::OriginEdit;
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Why the properties could not be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ExportError {
    /// Two joints give the same property name.
    #[error(
        "joints '{first}' and '{second}' both give the property names {name}_xyz and \
         {name}_rpy (every character other than A-Z, a-z, 0-9, _ becomes _)"
    )]
    NameCollision {
        /// The first joint (in the order of the edits).
        first: String,
        /// The second joint.
        second: String,
        /// The shared property name stem.
        name: String,
    },
}

/// The property name stem of a joint (module docs): `left-s1` → `left_s1`,
/// `2nd joint` → `j_2nd_joint`.
///
/// ```
/// use urdfcal::export::property_base;
/// assert_eq!(property_base("left_s1"), "left_s1");
/// assert_eq!(property_base("arm/joint-1.a"), "arm_joint_1_a");
/// assert_eq!(property_base("1st"), "j_1st");
/// assert_eq!(property_base("__x"), "j___x");
/// ```
pub fn property_base(joint: &str) -> String {
    let s: String = joint
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) || s.starts_with("__") {
        format!("j_{s}")
    } else {
        s
    }
}

/// `(joint, stem)` of each edit, in the order given; refuses two joints with one stem.
pub fn property_names(edits: &[OriginEdit]) -> Result<Vec<(String, String)>, ExportError> {
    let mut seen: BTreeMap<String, &str> = BTreeMap::new();
    let mut out = Vec::with_capacity(edits.len());
    for e in edits {
        let base = property_base(&e.joint);
        if let Some(first) = seen.insert(base.clone(), &e.joint) {
            return Err(ExportError::NameCollision {
                first: first.to_string(),
                second: e.joint.clone(),
                name: base,
            });
        }
        out.push((e.joint.clone(), base));
    }
    Ok(out)
}

fn triple(v: &Vector3<f64>) -> String {
    format!(
        "{} {} {}",
        format_number(v.x),
        format_number(v.y),
        format_number(v.z)
    )
}

/// `text` safe inside an XML comment: control characters as `?`, no `--`, no final `-`.
fn comment_safe(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    while s.contains("--") {
        s = s.replace("--", "- -");
    }
    if s.ends_with('-') {
        s.push(' ');
    }
    s
}

/// A xacro file of two `<xacro:property>` per edit (module docs), with a comment
/// showing how a joint uses them. `source` names where the values came from (e.g. the
/// URDF file), for the header comment.
pub fn xacro_properties(edits: &[OriginEdit], source: &str) -> Result<String, ExportError> {
    let names = property_names(edits)?;
    let example = names
        .first()
        .map(|(j, b)| (comment_safe(j), b.clone()))
        .unwrap_or_else(|| ("my_joint".into(), "my_joint".into()));
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    let _ = write!(
        s,
        "<!-- Calibrated joint origins from urdfcal {} ({}): {} changed origin(s).\n\
         \x20    xyz in metres, rpy in radians (roll, pitch, yaw as in URDF), the values of the patched URDF.\n\
         \x20    Property names: the joint name with every character other than A-Z a-z 0-9 _ replaced by _,\n\
         \x20    then _xyz and _rpy (j_ in front of a name that starts with a digit or __).\n\
         \x20    Use: include this file and put the properties in each corrected joint:\n\
         \x20      <xacro:include filename=\"calib.xacro\"/>\n\
         \x20      <joint name=\"{}\" ...>\n\
         \x20        <origin xyz=\"${{{}_xyz}}\" rpy=\"${{{}_rpy}}\"/>\n\
         \x20      </joint> -->\n",
        env!("CARGO_PKG_VERSION"),
        comment_safe(source),
        edits.len(),
        example.0,
        example.1,
        example.1
    );
    s.push_str("<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n");
    for (e, (joint, base)) in edits.iter().zip(&names) {
        let _ = writeln!(s, "  <!-- joint {} -->", comment_safe(joint));
        let _ = writeln!(
            s,
            "  <xacro:property name=\"{base}_xyz\" value=\"{}\"/>",
            triple(&e.origin.xyz)
        );
        let _ = writeln!(
            s,
            "  <xacro:property name=\"{base}_rpy\" value=\"{}\"/>",
            triple(&e.origin.rpy)
        );
    }
    s.push_str("</robot>\n");
    Ok(s)
}

/// `text` safe in a YAML comment line: control characters (line breaks) as `?`.
fn line_safe(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect()
}

/// The same values as [`xacro_properties`] as a flat YAML mapping, one
/// `<name>_xyz: "x y z"` and `<name>_rpy: "r p y"` per edit (double-quoted strings; the
/// keys need no quoting: `[A-Za-z0-9_]` only, never a YAML special word).
pub fn yaml_properties(edits: &[OriginEdit], source: &str) -> Result<String, ExportError> {
    let names = property_names(edits)?;
    let example = names
        .first()
        .map(|(_, b)| b.clone())
        .unwrap_or_else(|| "my_joint".into());
    let mut s = String::new();
    let _ = write!(
        s,
        "# Calibrated joint origins from urdfcal {} ({}): {} changed origin(s).\n\
         # xyz in metres, rpy in radians (roll, pitch, yaw as in URDF), the values of the patched URDF.\n\
         # Keys: the joint name with every character other than A-Z a-z 0-9 _ replaced by _, then _xyz, _rpy.\n\
         # In a xacro: <xacro:property name=\"calib\" value=\"${{xacro.load_yaml('calib.yaml')}}\"/>\n\
         #             <origin xyz=\"${{calib['{example}_xyz']}}\" rpy=\"${{calib['{example}_rpy']}}\"/>\n",
        env!("CARGO_PKG_VERSION"),
        line_safe(source),
        edits.len(),
    );
    if edits.is_empty() {
        s.push_str("{}\n");
    }
    for (e, (joint, base)) in edits.iter().zip(&names) {
        let _ = writeln!(s, "# joint {}", line_safe(joint));
        let _ = writeln!(s, "{base}_xyz: \"{}\"", triple(&e.origin.xyz));
        let _ = writeln!(s, "{base}_rpy: \"{}\"", triple(&e.origin.rpy));
    }
    Ok(s)
}
