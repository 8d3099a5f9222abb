//! Errors of chain extraction and of parameter vectors that do not fit a chain.

use crate::urdf::JointKind;

/// Why a serial chain could not be extracted from a URDF.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// The base or tip link is not in the URDF.
    #[error("{file}: no link named '{link}' (the chain's {role}){}", did_you_mean(.suggestions))]
    UnknownLink {
        /// Name of the URDF file (see [`crate::urdf::Urdf::file_name`]).
        file: String,
        /// `"base"` or `"tip"`.
        role: &'static str,
        /// The link name that was given.
        link: String,
        /// Link names close to the one given (edit distance or substring).
        suggestions: Vec<String>,
    },
    /// The tip cannot be reached from the base by walking parent links.
    #[error("{file}: no chain from base '{base}' to tip '{tip}': {relation}; {}", reachable_list(.base, .reachable))]
    NoPath {
        /// Name of the URDF file (see [`crate::urdf::Urdf::file_name`]).
        file: String,
        /// The base link given.
        base: String,
        /// The tip link given.
        tip: String,
        /// Where the tip sits relative to the base, in words (e.g. "'base' hangs below
        /// 'torso', so the tip is above the base: swap them").
        relation: String,
        /// Links reachable from the base (its descendants), in URDF order.
        reachable: Vec<String>,
    },
    /// A floating or planar joint lies on the path.
    #[error("{}: joint '{joint}' on the chain {chain} is {}; only revolute, continuous, prismatic and fixed joints can be in a calibrated chain", at(.file, *.line, *.col), .kind.as_str())]
    UnsupportedJoint {
        /// Name of the URDF file (see [`crate::urdf::Urdf::file_name`]).
        file: String,
        /// Line (1-based) of the `<joint>` element; 0 when unknown.
        line: u32,
        /// Column (1-based) of the `<joint>` element.
        col: u32,
        /// Name of the offending joint.
        joint: String,
        /// Its type: floating or planar.
        kind: JointKind,
        /// `"base -> tip"`.
        chain: String,
    },
    /// A mimic joint lies on the path (its angle is not an independent coordinate).
    #[error("{}: joint '{joint}' ({}) on the chain {chain} mimics joint '{mimicked}'; mimic joints cannot be in a calibrated chain", at(.file, *.line, *.col), .kind.as_str())]
    MimicJoint {
        /// Name of the URDF file (see [`crate::urdf::Urdf::file_name`]).
        file: String,
        /// Line (1-based) of the `<joint>` element; 0 when unknown.
        line: u32,
        /// Column (1-based) of the `<joint>` element.
        col: u32,
        /// Name of the mimic joint.
        joint: String,
        /// Its type.
        kind: JointKind,
        /// Name of the joint it follows.
        mimicked: String,
        /// `"base -> tip"`.
        chain: String,
    },
    /// Walking up from the tip came back to a link already visited.
    #[error("{file}: the joints above link '{link}' form a loop")]
    Loop {
        /// Name of the URDF file (see [`crate::urdf::Urdf::file_name`]).
        file: String,
        /// The tip link the walk started from.
        link: String,
    },
}

/// A parameter vector or joint vector of the wrong length for a chain.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The parameter vector's length is not `7 n + 9` for the chain's `n` movable joints.
    #[error("parameter vector has {got} entries, the chain {base} -> {tip} needs {expected} (7 per movable joint + 9)")]
    ParamCount {
        /// Base link of the chain.
        base: String,
        /// Tip link of the chain.
        tip: String,
        /// Length the chain needs.
        expected: usize,
        /// Length given.
        got: usize,
    },
}

/// `file:line:col`, or just `file` when the position is unknown (line 0).
fn at(file: &str, line: u32, col: u32) -> String {
    if line == 0 {
        file.to_string()
    } else {
        format!("{file}:{line}:{col}")
    }
}

fn did_you_mean(suggestions: &[String]) -> String {
    match suggestions {
        [] => String::new(),
        [one] => format!("; did you mean '{one}'?"),
        many => format!(
            "; did you mean one of {}?",
            many.iter()
                .map(|s| format!("'{s}'"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// At most this many reachable links are named in a message.
const MAX_LISTED: usize = 25;

fn reachable_list(base: &str, reachable: &[String]) -> String {
    if reachable.is_empty() {
        return format!("no link hangs below '{base}'");
    }
    let shown: Vec<String> = reachable
        .iter()
        .take(MAX_LISTED)
        .map(|s| format!("'{s}'"))
        .collect();
    let more = reachable.len().saturating_sub(MAX_LISTED);
    let tail = if more > 0 {
        format!(" and {more} more")
    } else {
        String::new()
    };
    format!("links reachable from '{base}': {}{tail}", shown.join(", "))
}
