//! Choosing a chain: the default base and tip links, and the `hint:` that says how to
//! choose them when [`Chain::new`](super::Chain::new) fails.
//!
//! The command line and the Python bindings give the same advice in their own words:
//! [`Naming::Flags`] names the flags (`--base`, `--tip`), [`Naming::Keywords`] the
//! keyword arguments (`base=`, `tip=`).
//!
//! Rules:
//! * default base ([`default_base`]): the only root link; while that link's only child
//!   joint is floating or planar (a mobile base, a free-flying body: no calibrated chain
//!   can contain it), its child link (the skipped joints are returned, for a note);
//! * default tip: the only leaf link below the base;
//! * hints ([`chain_hint`]): the root links for an unknown base, the links reachable
//!   from the base for an unknown tip (the error's message gives only similar names), a
//!   swap for a tip above the base, the link below a floating or planar joint on the
//!   path; at most [`MAX_LISTED`] names are listed ([`name_list`]).

use super::ChainError;
use crate::show::short_list;
use crate::urdf::{JointKind, Urdf};

/// At most this many link names are listed in a hint ([`name_list`]).
pub const MAX_LISTED: usize = 25;

/// How the chain's ends are named in a hint: as command-line flags or as Python
/// keyword arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naming {
    /// `--base`, `--tip`, `--base LINK`.
    Flags,
    /// `base=`, `tip=`, `base='LINK'`.
    Keywords,
}

impl Naming {
    /// `--base` or `base=`.
    pub fn base(self) -> &'static str {
        match self {
            Naming::Flags => "--base",
            Naming::Keywords => "base=",
        }
    }

    /// `--tip` or `tip=`.
    pub fn tip(self) -> &'static str {
        match self {
            Naming::Flags => "--tip",
            Naming::Keywords => "tip=",
        }
    }

    /// The base given as `link`: `--base link` or `base='link'`.
    pub fn base_is(self, link: &str) -> String {
        match self {
            Naming::Flags => format!("--base {link}"),
            Naming::Keywords => format!("base='{link}'"),
        }
    }

    /// The placeholder form: `--base LINK` or `base=LINK` (`which` is `base` or `tip`).
    fn placeholder(self, which: &str) -> String {
        match self {
            Naming::Flags => format!("--{which} LINK"),
            Naming::Keywords => format!("{which}=LINK"),
        }
    }
}

/// `'a', 'b', ...`: the names quoted, at most [`MAX_LISTED`] of them, then
/// "and N more".
pub fn name_list<S: AsRef<str>>(names: &[S]) -> String {
    let shown: Vec<String> = names
        .iter()
        .take(MAX_LISTED)
        .map(|s| format!("'{}'", s.as_ref()))
        .collect();
    let more = names.len().saturating_sub(MAX_LISTED);
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

/// The `hint:` for a chain error, or `None` where the error's message says all: how to
/// choose the base or the tip (see the module rules). `base` is the base link given to
/// [`Chain::new`](super::Chain::new).
pub fn chain_hint(urdf: &Urdf, base: &str, e: &ChainError, naming: Naming) -> Option<String> {
    let (b, t) = (naming.base(), naming.tip());
    let nothing_below = || format!("no link hangs below the base '{base}': choose another {b}");
    match e {
        ChainError::UnknownLink { role: "base", .. } => Some(format!(
            "choose {b} among the links of {}; root link(s): {}",
            urdf.file_name,
            name_list(&urdf.root_links())
        )),
        ChainError::UnknownLink { .. } => Some(match urdf.descendants(base).as_slice() {
            [] => nothing_below(),
            links => format!(
                "choose {t} among the links reachable from '{base}': {}",
                name_list(links)
            ),
        }),
        ChainError::NoPath { tip, .. } if urdf.descendants(tip).iter().any(|l| l == base) => {
            Some(format!("swap {b} and {t}"))
        }
        ChainError::NoPath { reachable, .. } if reachable.is_empty() => Some(nothing_below()),
        ChainError::UnsupportedJoint { joint, .. } => {
            let j = urdf.joint(joint);
            let below = j.map(|j| j.child.clone()).unwrap_or_default();
            Some(format!(
                "a chain cannot contain the {} joint '{joint}': start it below, with {}",
                j.map_or("floating", |j| j.kind.as_str()),
                naming.base_is(&below)
            ))
        }
        ChainError::NoPath { .. } => Some(format!(
            "choose {t} among the links reachable from '{base}' (listed above)"
        )),
        _ => None,
    }
}

/// A floating or planar joint the default base skipped ([`default_base`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedJoint {
    /// The joint's name.
    pub joint: String,
    /// Floating or planar.
    pub kind: JointKind,
    /// Its child link (the base, or the next link down).
    pub child: String,
}

/// The default base below root link `root`: while the link's only child joint is
/// floating or planar, that joint's child. Returns the base and the skipped joints,
/// from the root down.
pub fn default_base(urdf: &Urdf, root: &str) -> (String, Vec<SkippedJoint>) {
    let mut base = root.to_string();
    let mut skipped = vec![];
    loop {
        let children: Vec<_> = urdf.child_joints(&base).collect();
        match children.as_slice() {
            [j] if matches!(j.kind, JointKind::Floating | JointKind::Planar) => {
                skipped.push(SkippedJoint {
                    joint: j.name.clone(),
                    kind: j.kind,
                    child: j.child.clone(),
                });
                base = j.child.clone();
            }
            _ => return (base, skipped),
        }
    }
}

/// Why the chain's ends cannot be chosen by default ([`chain_ends`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EndsError {
    /// The URDF has several root links (or none): no default base.
    #[error("{file}: has {} root links: {}", .roots.len(), .roots.join(", "))]
    Roots {
        /// Name of the URDF file.
        file: String,
        /// Its root links.
        roots: Vec<String>,
    },
    /// Several leaf links (or none) below the base: no default tip.
    #[error("{file}: {} leaf links below '{base}': {}", .leaves.len(), short_list(.leaves))]
    Leaves {
        /// Name of the URDF file.
        file: String,
        /// The base link.
        base: String,
        /// The leaf links below it.
        leaves: Vec<String>,
        /// The floating or planar joints the default base skipped.
        skipped: Vec<SkippedJoint>,
    },
}

impl EndsError {
    /// The floating or planar joints the default base skipped before the error.
    pub fn skipped(&self) -> &[SkippedJoint] {
        match self {
            EndsError::Roots { .. } => &[],
            EndsError::Leaves { skipped, .. } => skipped,
        }
    }

    /// The `hint:`: choose the base (or tip) with the flag or keyword of `naming`.
    pub fn hint(&self, naming: Naming) -> String {
        let which = match self {
            EndsError::Roots { .. } => "base",
            EndsError::Leaves { .. } => "tip",
        };
        format!(
            "choose the chain's {which} with {}",
            naming.placeholder(which)
        )
    }
}

/// The chain's ends ([`chain_ends`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainEnds {
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
    /// The floating or planar joints the default base skipped.
    pub skipped: Vec<SkippedJoint>,
}

/// The base and tip links: `base` and `tip` when given; else for the embedded Baxter
/// (`embedded`) its left arm ([`BAXTER_LEFT_BASE`](super::BAXTER_LEFT_BASE) ->
/// [`BAXTER_LEFT_TIP`](super::BAXTER_LEFT_TIP)), for any other URDF the defaults of the
/// module rules.
pub fn chain_ends(
    urdf: &Urdf,
    embedded: bool,
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<ChainEnds, EndsError> {
    let mut skipped = vec![];
    let base = match (base, embedded) {
        (Some(b), _) => b.to_string(),
        (None, true) => super::BAXTER_LEFT_BASE.to_string(),
        (None, false) => match urdf.root_links().as_slice() {
            [r] => {
                let (b, s) = default_base(urdf, r);
                skipped = s;
                b
            }
            roots => {
                return Err(EndsError::Roots {
                    file: urdf.file_name.clone(),
                    roots: roots.iter().map(|r| r.to_string()).collect(),
                })
            }
        },
    };
    let tip = match (tip, embedded) {
        (Some(t), _) => t.to_string(),
        (None, true) => super::BAXTER_LEFT_TIP.to_string(),
        (None, false) => {
            let leaves = urdf.leaves_below(&base);
            match leaves.as_slice() {
                [l] => l.clone(),
                _ => {
                    return Err(EndsError::Leaves {
                        file: urdf.file_name.clone(),
                        base,
                        leaves,
                        skipped,
                    })
                }
            }
        }
    };
    Ok(ChainEnds { base, tip, skipped })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Chain;

    /// world -(floating)-> body -(revolute)-> a -(revolute)-> b, body -(fixed)-> c;
    /// a second root `stray`.
    fn robot(stray: bool) -> Urdf {
        let extra = if stray { r#"<link name="stray"/>"# } else { "" };
        let xml = format!(
            r#"<robot name="r">
  <link name="world"/> <link name="body"/> <link name="a"/> <link name="b"/>
  <link name="c"/> {extra}
  <joint name="free" type="floating"><parent link="world"/><child link="body"/></joint>
  <joint name="ja" type="revolute"><parent link="body"/><child link="a"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jb" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jc" type="fixed"><parent link="body"/><child link="c"/></joint>
</robot>"#
        );
        Urdf::parse(&xml, "r.urdf").unwrap()
    }

    fn hint(urdf: &Urdf, base: &str, tip: &str, naming: Naming) -> Option<String> {
        let e = Chain::new(urdf, base, tip).unwrap_err();
        chain_hint(urdf, base, &e, naming)
    }

    #[test]
    fn name_list_quotes_and_cuts_at_the_limit() {
        assert_eq!(name_list(&["a", "b"]), "'a', 'b'");
        assert_eq!(name_list::<&str>(&[]), "");
        let many: Vec<String> = (0..MAX_LISTED + 3).map(|i| format!("l{i}")).collect();
        let s = name_list(&many);
        assert!(s.ends_with("'l24' and 3 more"), "{s}");
        assert_eq!(s.matches('\'').count(), 2 * MAX_LISTED);
    }

    #[test]
    fn unknown_base_lists_the_roots() {
        let u = robot(false);
        assert_eq!(
            hint(&u, "nope", "b", Naming::Flags).unwrap(),
            "choose --base among the links of r.urdf; root link(s): 'world'"
        );
        assert_eq!(
            hint(&u, "nope", "b", Naming::Keywords).unwrap(),
            "choose base= among the links of r.urdf; root link(s): 'world'"
        );
    }

    #[test]
    fn unknown_tip_lists_the_reachable_links() {
        let u = robot(false);
        assert_eq!(
            hint(&u, "body", "nope", Naming::Flags).unwrap(),
            "choose --tip among the links reachable from 'body': 'a', 'b', 'c'"
        );
        assert_eq!(
            hint(&u, "b", "nope", Naming::Keywords).unwrap(),
            "no link hangs below the base 'b': choose another base="
        );
    }

    #[test]
    fn tip_above_base_is_a_swap() {
        let u = robot(false);
        assert_eq!(
            hint(&u, "b", "body", Naming::Flags).unwrap(),
            "swap --base and --tip"
        );
        assert_eq!(
            hint(&u, "b", "body", Naming::Keywords).unwrap(),
            "swap base= and tip="
        );
        // A sibling: not reachable, not above.
        assert_eq!(
            hint(&u, "a", "c", Naming::Flags).unwrap(),
            "choose --tip among the links reachable from 'a' (listed above)"
        );
        // A leaf base reaches nothing.
        assert_eq!(
            hint(&u, "c", "a", Naming::Keywords).unwrap(),
            "no link hangs below the base 'c': choose another base="
        );
    }

    #[test]
    fn floating_joint_on_the_path_names_the_link_below() {
        let u = robot(false);
        assert_eq!(
            hint(&u, "world", "b", Naming::Flags).unwrap(),
            "a chain cannot contain the floating joint 'free': start it below, with --base body"
        );
        assert_eq!(
            hint(&u, "world", "b", Naming::Keywords).unwrap(),
            "a chain cannot contain the floating joint 'free': start it below, with base='body'"
        );
    }

    #[test]
    fn defaults_skip_the_floating_root_joint() {
        let u = robot(false);
        let (base, skipped) = default_base(&u, "world");
        assert_eq!(base, "body");
        assert_eq!(skipped.len(), 1);
        assert_eq!(skipped[0].joint, "free");
        assert_eq!(skipped[0].kind, JointKind::Floating);
        // body has two leaves below it (b, c): no default tip.
        let e = chain_ends(&u, false, None, None).unwrap_err();
        assert_eq!(e.to_string(), "r.urdf: 2 leaf links below 'body': b, c");
        assert_eq!(
            e.hint(Naming::Flags),
            "choose the chain's tip with --tip LINK"
        );
        assert_eq!(
            e.hint(Naming::Keywords),
            "choose the chain's tip with tip=LINK"
        );
        assert_eq!(e.skipped(), skipped.as_slice());
        let ends = chain_ends(&u, false, Some("a"), None).unwrap();
        assert_eq!((ends.base.as_str(), ends.tip.as_str()), ("a", "b"));
        assert!(ends.skipped.is_empty());
        let ends = chain_ends(&u, false, None, Some("b")).unwrap();
        assert_eq!(ends.base, "body");
        assert_eq!(ends.skipped, skipped);
    }

    #[test]
    fn several_roots_have_no_default_base() {
        let u = robot(true);
        let e = chain_ends(&u, false, None, None).unwrap_err();
        assert_eq!(e.to_string(), "r.urdf: has 2 root links: world, stray");
        assert_eq!(
            e.hint(Naming::Keywords),
            "choose the chain's base with base=LINK"
        );
    }

    #[test]
    fn embedded_defaults_are_baxter_left_arm() {
        let u = Urdf::baxter();
        let ends = chain_ends(&u, true, None, None).unwrap();
        assert_eq!(ends.base, crate::model::BAXTER_LEFT_BASE);
        assert_eq!(ends.tip, crate::model::BAXTER_LEFT_TIP);
    }
}
