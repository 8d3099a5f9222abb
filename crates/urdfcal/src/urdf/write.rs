//! Patching corrected joint origins back into the URDF text.
//!
//! The calibrated URDF is the user's file with only the changed numbers replaced:
//! comments, CDATA, `gazebo` and `transmission` tags, attribute order, quotes, line
//! endings and indentation stay byte for byte. [`patch`] works on the byte ranges the
//! parser recorded in [`OriginLoc`](super::OriginLoc):
//!
//! - a component whose new value is within [`KEEP_TOLERANCE`] of the parsed value keeps
//!   its original token; a changed component has just its token replaced by
//!   [`format_number`] (separators are kept);
//! - a missing `xyz` or `rpy` attribute that becomes non-zero is inserted right after
//!   `<origin`;
//! - a joint without `<origin>` gets `<origin xyz=".." rpy=".."/>` before its first
//!   child element, followed by a line break and the indentation of that child when
//!   the child starts its line. An empty `<joint .../>` becomes
//!   `<joint ...><origin .../></joint>`.
//!
//! All replacements refer to offsets in the original text and are applied in one pass
//! (equivalent to splicing from the end backwards), so they never disturb each other.
//!
//! ```
//! use urdfcal::urdf::format_number;
//! assert_eq!(format_number(std::f64::consts::FRAC_PI_2), "1.570796327");
//! assert_eq!(format_number(-1e-12), "0");
//! assert_eq!(format_number(0.1 + 0.2), "0.3");
//! ```

use super::{rpy, Joint, Origin, Urdf, UrdfError};
use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::ops::Range;
use std::path::Path;

/// Decimals written by [`format_number`].
pub const DECIMALS: usize = 9;

/// A component whose new value differs from the parsed one by at most this keeps its
/// original token: half a unit in the last written decimal, so every written value is
/// within 5e-10 of the requested one whichever token is kept.
pub const KEEP_TOLERANCE: f64 = 5e-10;

/// A new absolute origin for one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct OriginEdit {
    /// URDF name of the joint.
    pub joint: String,
    /// The new origin: pose of the joint frame in its parent link frame (m, rad).
    pub origin: Origin,
}

impl OriginEdit {
    /// The edit that sets `joint`'s origin to `parent_from_joint`, with the rpy branch
    /// nearest the joint's current rpy (see [`rpy::rpy_nearest`]).
    pub fn from_isometry(joint: &Joint, parent_from_joint: &Isometry3<f64>) -> OriginEdit {
        let rotation = parent_from_joint.rotation.to_rotation_matrix();
        OriginEdit {
            joint: joint.name.clone(),
            origin: Origin {
                xyz: parent_from_joint.translation.vector,
                rpy: rpy::rpy_nearest(&rotation, &joint.origin.rpy),
            },
        }
    }
}

/// Formats a number for a URDF attribute: plain decimal (never an exponent), rounded
/// to [`DECIMALS`] decimals, trailing zeros and a trailing `.` removed, and `0` for
/// anything that rounds to zero (no `-0`).
///
/// `x` must be finite; checking is the caller's job ([`patch`] and
/// [`Corrections::edits`] return an error for NaN or infinity). A non-finite `x` fails
/// a debug assertion and formats as `NaN`/`inf` in release builds.
pub fn format_number(x: f64) -> String {
    debug_assert!(x.is_finite(), "format_number({x}): not finite");
    if !x.is_finite() {
        return x.to_string();
    }
    // `{:.N}` rounds the exact binary value correctly and never uses an exponent.
    let mut s = format!("{x:.DECIMALS$}");
    if s.contains('.') {
        let trimmed = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(trimmed);
    }
    if s == "-0" {
        s = "0".to_string();
    }
    s
}

/// The original text with the origins of the edited joints replaced (see the module
/// docs for the rules). No edits, or edits equal to the current values, give the text
/// back byte for byte.
///
/// Errors: a joint the URDF does not have ([`UrdfError::UnknownJoint`], with the most
/// similar name), a joint edited twice, a non-finite value, or byte positions that do
/// not fit the text (a hand-built [`Urdf`]).
pub fn patch(urdf: &Urdf, edits: &[OriginEdit]) -> Result<String, UrdfError> {
    if urdf.source.is_empty() && !edits.is_empty() {
        return Err(UrdfError::Io {
            file: urdf.file_name.clone(),
            message: "built in memory, without text to patch".into(),
        });
    }
    let mut splices: Vec<Splice> = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for edit in edits {
        let joint = find_joint(urdf, &edit.joint)?;
        if seen.contains(&edit.joint.as_str()) {
            return Err(invalid(urdf, joint, "edited more than once".into()));
        }
        seen.push(&edit.joint);
        check_finite(urdf, joint, "new origin", &edit.origin)?;
        joint_splices(urdf, joint, &edit.origin, &mut splices)?;
    }
    apply(urdf, splices)
}

/// Finds a joint by name, or says which name was probably meant.
fn find_joint<'a>(urdf: &'a Urdf, name: &str) -> Result<&'a Joint, UrdfError> {
    urdf.joint(name).ok_or_else(|| UrdfError::UnknownJoint {
        file: urdf.file_name.clone(),
        joint: name.to_string(),
        suggestion: crate::names::suggest(name, urdf.joints.iter().map(|j| j.name.as_str()))
            .into_iter()
            .next(),
    })
}

fn invalid(urdf: &Urdf, joint: &Joint, message: String) -> UrdfError {
    UrdfError::Invalid {
        file: urdf.file_name.clone(),
        line: joint.loc.line,
        col: joint.loc.col,
        element: format!("joint '{}'", joint.name),
        message,
    }
}

fn check_finite(urdf: &Urdf, joint: &Joint, what: &str, o: &Origin) -> Result<(), UrdfError> {
    for (attr, v) in [("xyz", &o.xyz), ("rpy", &o.rpy)] {
        if let Some(i) = v.iter().position(|c| !c.is_finite()) {
            let msg = format!("{what}: {attr}[{i}] is {}, not a finite number", v[i]);
            return Err(invalid(urdf, joint, msg));
        }
    }
    Ok(())
}

/// A replacement of `range` (empty for an insertion) in the original text.
#[derive(Debug)]
struct Splice {
    range: Range<usize>,
    text: String,
}

fn changed(old: &Vector3<f64>, new: &Vector3<f64>) -> [bool; 3] {
    // A NaN old value counts as changed.
    [0, 1, 2].map(|i| {
        let d = (new[i] - old[i]).abs();
        d.is_nan() || d > KEEP_TOLERANCE
    })
}

fn formatted(v: &Vector3<f64>) -> String {
    format!(
        "{} {} {}",
        format_number(v.x),
        format_number(v.y),
        format_number(v.z)
    )
}

fn joint_splices(
    urdf: &Urdf,
    joint: &Joint,
    new: &Origin,
    out: &mut Vec<Splice>,
) -> Result<(), UrdfError> {
    let old = &joint.origin;
    let loc = &joint.origin_loc;
    let attrs = [
        ("xyz", &loc.xyz_value, &old.xyz, &new.xyz),
        ("rpy", &loc.rpy_value, &old.rpy, &new.rpy),
    ];
    let bad_loc = |what: &str| invalid(urdf, joint, format!("no byte position of {what}"));

    if loc.element.is_none() {
        let any = attrs
            .iter()
            .any(|(_, _, o, n)| changed(o, n).contains(&true));
        if any {
            let at = loc.first_child.ok_or_else(|| bad_loc("the first child"))?;
            out.push(insert_origin_element(urdf, joint, at, new)?);
        }
        return Ok(());
    }

    let mut inserted = String::new();
    for (name, range, o, n) in attrs {
        let mask = changed(o, n);
        if !mask.contains(&true) {
            continue;
        }
        match range {
            None => inserted.push_str(&format!(" {name}=\"{}\"", formatted(n))),
            Some(range) => {
                let value = text_at(urdf, joint, range)?;
                match tokens(value) {
                    Some(tok) => {
                        for i in (0..3).filter(|&i| mask[i]) {
                            let r = range.start + tok[i].start..range.start + tok[i].end;
                            out.push(Splice {
                                range: r,
                                text: format_number(n[i]),
                            });
                        }
                    }
                    None => out.push(Splice {
                        range: range.clone(),
                        text: formatted(n),
                    }),
                }
            }
        }
    }
    if !inserted.is_empty() {
        let at = loc.after_tag_name.ok_or_else(|| bad_loc("`<origin`"))?;
        out.push(Splice {
            range: at..at,
            text: inserted,
        });
    }
    Ok(())
}

fn text_at<'a>(urdf: &'a Urdf, joint: &Joint, r: &Range<usize>) -> Result<&'a str, UrdfError> {
    urdf.source.get(r.clone()).ok_or_else(|| {
        let msg = format!("byte range {r:?} does not fit the text");
        invalid(urdf, joint, msg)
    })
}

/// Byte ranges of exactly three whitespace-separated numbers in `value`, else `None`.
fn tokens(value: &str) -> Option<[Range<usize>; 3]> {
    let mut found = Vec::with_capacity(3);
    let mut start = None;
    for (i, c) in value
        .char_indices()
        .chain(std::iter::once((value.len(), ' ')))
    {
        let ws = matches!(c, ' ' | '\t' | '\n' | '\r');
        match (start, ws) {
            (None, false) => start = Some(i),
            (Some(s), true) => {
                found.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    if found.len() != 3
        || found
            .iter()
            .any(|r| value[r.clone()].parse::<f64>().is_err())
    {
        return None;
    }
    Some([found[0].clone(), found[1].clone(), found[2].clone()])
}

/// `<origin .../>` for a joint that has none, at `at` (its first child, the `/>` of an
/// empty `<joint/>`, or the `</joint>` of a joint without child elements).
fn insert_origin_element(
    urdf: &Urdf,
    joint: &Joint,
    at: usize,
    new: &Origin,
) -> Result<Splice, UrdfError> {
    let src = &urdf.source;
    if !src.is_char_boundary(at) || at > src.len() {
        return Err(invalid(
            urdf,
            joint,
            format!("byte offset {at} does not fit"),
        ));
    }
    let element = format!(
        "<origin xyz=\"{}\" rpy=\"{}\"/>",
        formatted(&new.xyz),
        formatted(&new.rpy)
    );
    if src[at..].starts_with("/>") {
        return Ok(Splice {
            range: at..at + 2,
            text: format!(">{element}</joint>"),
        });
    }
    // Copy the child's indentation if it starts its line.
    let line_start = src[..at].rfind('\n').map_or(0, |i| i + 1);
    let indent = &src[line_start..at];
    let text = if line_start > 0 && indent.chars().all(|c| c == ' ' || c == '\t') {
        let newline = if src[..line_start].ends_with("\r\n") {
            "\r\n"
        } else {
            "\n"
        };
        format!("{element}{newline}{indent}")
    } else {
        element
    };
    Ok(Splice {
        range: at..at,
        text,
    })
}

fn apply(urdf: &Urdf, mut splices: Vec<Splice>) -> Result<String, UrdfError> {
    let src = &urdf.source;
    splices.sort_by_key(|s| (s.range.start, s.range.end));
    let mut out = String::with_capacity(src.len() + 64 * splices.len());
    let mut cursor = 0;
    for s in &splices {
        let r = &s.range;
        let fits = cursor <= r.start && r.end <= src.len();
        if !fits || !src.is_char_boundary(r.start) || !src.is_char_boundary(r.end) {
            return Err(UrdfError::Invalid {
                file: urdf.file_name.clone(),
                line: 0,
                col: 0,
                element: "origin".into(),
                message: format!("byte range {r:?} overlaps another edit or does not fit"),
            });
        }
        out.push_str(&src[cursor..r.start]);
        out.push_str(&s.text);
        cursor = r.end;
    }
    out.push_str(&src[cursor..]);
    Ok(out)
}

/// The corrections file of `urdfcal apply --corrections C.json`, and the block a
/// calibration report emits: absolute origins per joint, metres and radians.
///
/// ```json
/// {"origins": {"left_e1": {"xyz": [0.107, 0, 0], "rpy": [-1.5708, -1.5708, 0]}}}
/// ```
///
/// Either key of a joint may be left out (that part stays as it is).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Corrections {
    /// New origin per joint name; a file without `origins` corrects nothing.
    #[serde(default)]
    pub origins: BTreeMap<String, OriginCorrection>,
}

/// New absolute `xyz` (metres) and/or `rpy` (radians) of one joint's origin.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OriginCorrection {
    /// Translation of the joint frame in its parent link frame (m); `None` keeps it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xyz: Option<[f64; 3]>,
    /// Fixed-axis roll, pitch, yaw of the joint frame (rad); `None` keeps them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpy: Option<[f64; 3]>,
}

impl Corrections {
    /// One edit per joint, in name order; a missing `xyz` or `rpy` keeps the joint's
    /// current value. Errors: unknown joint, non-finite value.
    pub fn edits(&self, urdf: &Urdf) -> Result<Vec<OriginEdit>, UrdfError> {
        let mut edits = Vec::with_capacity(self.origins.len());
        for (name, c) in &self.origins {
            let joint = find_joint(urdf, name)?;
            let mut origin = joint.origin;
            if let Some(xyz) = c.xyz {
                origin.xyz = Vector3::from(xyz);
            }
            if let Some(rpy) = c.rpy {
                origin.rpy = Vector3::from(rpy);
            }
            check_finite(urdf, joint, "correction", &origin)?;
            edits.push(OriginEdit {
                joint: name.clone(),
                origin,
            });
        }
        Ok(edits)
    }

    /// The corrections that perform `edits` (both `xyz` and `rpy` of each joint; a later
    /// edit of the same joint wins).
    pub fn from_edits(edits: &[OriginEdit]) -> Corrections {
        let origins = edits
            .iter()
            .map(|e| {
                let c = OriginCorrection {
                    xyz: Some(e.origin.xyz.into()),
                    rpy: Some(e.origin.rpy.into()),
                };
                (e.joint.clone(), c)
            })
            .collect();
        Corrections { origins }
    }
}

/// Writes `contents` to `path` atomically: a temporary file in the same directory,
/// flushed to disk, then renamed over `path` (keeping the permissions of an existing
/// `path`). Readers see the old or the new file, never a partial one.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let file_name = path.file_name().ok_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{}: not a file path", path.display()),
        )
    })?;
    let (tmp_path, mut file) = create_temp(dir, &file_name.to_string_lossy())?;
    let result = (|| {
        file.write_all(contents)?;
        if let Ok(meta) = std::fs::metadata(path) {
            file.set_permissions(meta.permissions())?;
        }
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp_path, path)?;
        // Make the rename itself durable (best effort: not every platform can open a
        // directory).
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp_path);
    }
    result
}

fn create_temp(dir: &Path, name: &str) -> std::io::Result<(std::path::PathBuf, std::fs::File)> {
    let pid = std::process::id();
    let mut last_err = None;
    for n in 0..100u32 {
        let p = dir.join(format!(".{name}.{pid}.{n}.tmp"));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&p)
        {
            Ok(f) => return Ok((p, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last_err = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last_err.unwrap_or_else(|| std::io::Error::other("no temporary file name free")))
}

#[cfg(test)]
mod tests;
