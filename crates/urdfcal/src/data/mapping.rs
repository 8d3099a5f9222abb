//! Files as they come: other column names, other joint names, degrees, millimetres and
//! coupled joints ([`ReadOptions`]).
//!
//! Every mapping is written `urdfcal-name=file-name`:
//!
//! * **columns** (`x=x1,y=y1,z=z1,sigma=s`): the file column holding one of the
//!   measured columns (`x`, `y`, `z`, `sigma`, `x_true`, `y_true`, `z_true`, and for
//!   sweeps `joint`, `target`);
//! * **joint map** (`joint_1=j1,joint_2=j2`): the file column holding a URDF joint's
//!   value;
//! * **couplings** (`joint_3=j3+j2`): a URDF joint's value as a signed sum of file
//!   columns, `q_joint = Σ_k s_k c_k` with `s_k = ±1` (for a controller that reports J3
//!   relative to J2, as Fanuc's do). A coupled joint needs no joint-map entry.
//!
//! Units: with [`AngleUnit::Deg`] the values of every revolute joint are multiplied by
//! `π/180`; with [`LengthUnit::Mm`] the positions, `sigma`, and the values of the joints
//! listed in [`ReadOptions::linear_joints`] (prismatic) are multiplied by `1e-3`. The
//! conversion is applied to each cell as it is read (a coupling's terms are converted,
//! then summed), and every check that follows (plausible metres, σ, joint limits) sees
//! SI values. A joint or column without a mapping is read under its own name.

use super::DataError;
use std::str::FromStr;

/// Unit of the revolute joints' values in the input files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AngleUnit {
    /// Radians (the default).
    #[default]
    Rad,
    /// Degrees.
    Deg,
}

impl AngleUnit {
    /// Factor to radians.
    pub fn to_rad(self) -> f64 {
        match self {
            AngleUnit::Rad => 1.0,
            AngleUnit::Deg => std::f64::consts::PI / 180.0,
        }
    }
}

impl FromStr for AngleUnit {
    type Err = MappingError;
    /// `rad` or `deg` (case-insensitive; `radians`, `degrees` too).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rad" | "radian" | "radians" => Ok(AngleUnit::Rad),
            "deg" | "degree" | "degrees" => Ok(AngleUnit::Deg),
            _ => Err(MappingError::new("angles", s, "expected 'rad' or 'deg'")),
        }
    }
}

/// Unit of the positions, σ and prismatic joint values in the input files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LengthUnit {
    /// Metres (the default).
    #[default]
    M,
    /// Millimetres.
    Mm,
}

impl LengthUnit {
    /// Factor to metres.
    pub fn to_m(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Mm => 1e-3,
        }
    }
}

impl FromStr for LengthUnit {
    type Err = MappingError;
    /// `m` or `mm` (case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m" | "metre" | "metres" | "meter" | "meters" => Ok(LengthUnit::M),
            "mm" | "millimetre" | "millimetres" | "millimeter" | "millimeters" => {
                Ok(LengthUnit::Mm)
            }
            _ => Err(MappingError::new("units", s, "expected 'm' or 'mm'")),
        }
    }
}

/// A mapping option that cannot be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{option} '{entry}': {message}")]
#[non_exhaustive]
pub struct MappingError {
    /// The option: `columns`, `joint_map`, `couple`, `angles` or `units`.
    pub option: &'static str,
    /// The entry that is wrong.
    pub entry: String,
    /// What is wrong with it.
    pub message: String,
}

impl MappingError {
    fn new(option: &'static str, entry: &str, message: impl Into<String>) -> MappingError {
        MappingError {
            option,
            entry: entry.to_string(),
            message: message.into(),
        }
    }
}

/// A URDF joint's value as a signed sum of file columns: `joint = Σ sign_k · column_k`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// The URDF joint.
    pub joint: String,
    /// `(sign, file column)`, sign `+1.0` or `-1.0`, in the order written.
    pub terms: Vec<(f64, String)>,
}

impl FromStr for Coupling {
    type Err = MappingError;
    /// `joint=a+b`, `joint=a-b`, `joint=-a+b+c`, ... (blanks ignored).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |m: &str| MappingError::new("couple", s, m);
        let (joint, sum) = s
            .split_once('=')
            .ok_or_else(|| bad("expected JOINT=COLUMN+COLUMN (e.g. joint_3=j3+j2)"))?;
        let joint = joint.trim();
        if joint.is_empty() {
            return Err(bad("the URDF joint name before '=' is empty"));
        }
        let mut terms = Vec::new();
        let mut sign = 1.0;
        let mut name = String::new();
        let mut seen_sign = false;
        let push = |terms: &mut Vec<(f64, String)>, sign: f64, name: &mut String| {
            let n = name.trim().to_string();
            name.clear();
            if n.is_empty() {
                return Err(bad(
                    "a term is empty: expected COLUMN+COLUMN or COLUMN-COLUMN",
                ));
            }
            terms.push((sign, n));
            Ok(())
        };
        for c in sum.chars() {
            match c {
                '+' | '-' if name.trim().is_empty() && !seen_sign && terms.is_empty() => {
                    // A leading sign.
                    sign = if c == '-' { -1.0 } else { 1.0 };
                    seen_sign = true;
                }
                '+' | '-' => {
                    push(&mut terms, sign, &mut name)?;
                    sign = if c == '-' { -1.0 } else { 1.0 };
                }
                c => name.push(c),
            }
        }
        push(&mut terms, sign, &mut name)?;
        Ok(Coupling {
            joint: joint.to_string(),
            terms,
        })
    }
}

impl std::fmt::Display for Coupling {
    /// As written on the command line: `joint_3=j3+j2`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}=", self.joint)?;
        for (k, (s, c)) in self.terms.iter().enumerate() {
            match (k, *s < 0.0) {
                (_, true) => write!(f, "-{c}")?,
                (0, false) => write!(f, "{c}")?,
                (_, false) => write!(f, "+{c}")?,
            }
        }
        Ok(())
    }
}

/// Parses `a=b,c=d` into `[(a, b), (c, d)]` (blanks around names ignored), for the
/// option `option` (named in errors).
pub fn parse_pairs(option: &'static str, s: &str) -> Result<Vec<(String, String)>, MappingError> {
    let mut out: Vec<(String, String)> = Vec::new();
    for entry in s.split(',') {
        let Some((k, v)) = entry.split_once('=') else {
            return Err(MappingError::new(
                option,
                entry,
                "expected URDFCAL_NAME=FILE_COLUMN",
            ));
        };
        let (k, v) = (k.trim(), v.trim());
        if k.is_empty() || v.is_empty() {
            return Err(MappingError::new(
                option,
                entry,
                "a name is empty: expected URDFCAL_NAME=FILE_COLUMN",
            ));
        }
        if out.iter().any(|(a, _)| a == k) {
            return Err(MappingError::new(
                option,
                entry,
                format!("'{k}' is mapped twice"),
            ));
        }
        out.push((k.to_string(), v.to_string()));
    }
    Ok(out)
}

/// The measured columns `--columns` may rename.
pub const MAPPABLE_COLUMNS: [&str; 15] = [
    "x",
    "y",
    "z",
    "sigma",
    "x_true",
    "y_true",
    "z_true",
    "joint",
    "target",
    "pose",
    "qx",
    "qy",
    "qz",
    "qw",
    "sigma_rot",
];

/// How to read a poses or sweeps file whose columns, joint names or units differ from
/// urdfcal's (module docs). `ReadOptions::default()` reads the files as documented in
/// [`crate::data`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadOptions {
    /// `(urdfcal column, file column)`, e.g. `("x", "x1")`.
    pub columns: Vec<(String, String)>,
    /// `(URDF joint, file column)`, e.g. `("joint_1", "j1")`.
    pub joint_map: Vec<(String, String)>,
    /// Joints computed from several columns.
    pub couplings: Vec<Coupling>,
    /// Unit of the revolute joints' values.
    pub angles: AngleUnit,
    /// Unit of positions, σ and of the values of [`ReadOptions::linear_joints`].
    pub lengths: LengthUnit,
    /// The joints whose values are lengths (prismatic joints): converted with
    /// [`ReadOptions::lengths`], not [`ReadOptions::angles`]. Set by
    /// [`ReadOptions::for_chain`].
    pub linear_joints: Vec<String>,
}

/// Where a URDF joint's value comes from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum JointSource<'a> {
    /// One file column.
    Column(&'a str),
    /// A signed sum of file columns.
    Sum(&'a [(f64, String)]),
}

impl ReadOptions {
    /// Parses a `columns` option (`x=x1,y=y1,z=z1,sigma=s`), checking the urdfcal names.
    pub fn parse_columns(s: &str) -> Result<Vec<(String, String)>, MappingError> {
        let pairs = parse_pairs("columns", s)?;
        for (k, v) in &pairs {
            if !MAPPABLE_COLUMNS.contains(&k.as_str()) {
                let near = crate::names::suggest(k, MAPPABLE_COLUMNS.iter().copied());
                return Err(MappingError::new(
                    "columns",
                    &format!("{k}={v}"),
                    format!(
                        "'{k}' is not a column urdfcal reads{}; the columns are {}",
                        did_you_mean(&near),
                        MAPPABLE_COLUMNS.join(", ")
                    ),
                ));
            }
        }
        Ok(pairs)
    }

    /// Parses a `joint_map` option (`joint_1=j1,joint_2=j2`).
    pub fn parse_joint_map(s: &str) -> Result<Vec<(String, String)>, MappingError> {
        parse_pairs("joint_map", s)
    }

    /// These options with the prismatic joints of `chain` as
    /// [`ReadOptions::linear_joints`].
    pub fn for_chain(mut self, chain: &crate::model::Chain) -> ReadOptions {
        self.linear_joints = chain
            .joints
            .iter()
            .filter(|j| j.motion == crate::model::Motion::Prismatic)
            .map(|j| j.name.clone())
            .collect();
        self
    }

    /// The file column read for the urdfcal column `name` (`x`, `sigma`, ...).
    pub(crate) fn column<'a>(&'a self, name: &'a str) -> &'a str {
        self.columns
            .iter()
            .find(|(k, _)| k == name)
            .map_or(name, |(_, v)| v.as_str())
    }

    /// Where the value of URDF joint `joint` comes from.
    pub(crate) fn joint_source<'a>(&'a self, joint: &'a str) -> JointSource<'a> {
        if let Some(c) = self.couplings.iter().find(|c| c.joint == joint) {
            return JointSource::Sum(&c.terms);
        }
        JointSource::Column(
            self.joint_map
                .iter()
                .find(|(k, _)| k == joint)
                .map_or(joint, |(_, v)| v.as_str()),
        )
    }

    /// The factor from the file's unit to SI of URDF joint `joint`'s values.
    pub(crate) fn joint_scale(&self, joint: &str) -> f64 {
        if self.linear_joints.iter().any(|j| j == joint) {
            self.lengths.to_m()
        } else {
            self.angles.to_rad()
        }
    }

    /// Checks that every joint named by the joint map and the couplings is one of
    /// `joint_names` (the chain's), naming the closest ones otherwise; and that no
    /// joint is both mapped and coupled, or coupled twice.
    pub(crate) fn check_joints(&self, file: &str, joint_names: &[&str]) -> Result<(), DataError> {
        let unknown = |option: &'static str, entry: String, joint: &str| {
            let near = crate::names::suggest(joint, joint_names.iter().copied());
            DataError::Mapping {
                file: file.to_string(),
                option,
                entry,
                message: format!("the chain has no joint '{joint}'{}", did_you_mean(&near)),
            }
        };
        for (k, v) in &self.joint_map {
            if !joint_names.contains(&k.as_str()) {
                return Err(unknown("joint_map", format!("{k}={v}"), k));
            }
        }
        for (i, c) in self.couplings.iter().enumerate() {
            if !joint_names.contains(&c.joint.as_str()) {
                return Err(unknown("couple", c.to_string(), &c.joint));
            }
            if self.couplings[..i].iter().any(|d| d.joint == c.joint) {
                return Err(DataError::Mapping {
                    file: file.to_string(),
                    option: "couple",
                    entry: c.to_string(),
                    message: format!("joint '{}' is coupled twice", c.joint),
                });
            }
            if let Some((k, v)) = self.joint_map.iter().find(|(k, _)| *k == c.joint) {
                return Err(DataError::Mapping {
                    file: file.to_string(),
                    option: "joint_map",
                    entry: format!("{k}={v}"),
                    message: format!(
                        "joint '{k}' is also coupled ({c}): a coupled joint needs no \
                         joint-map entry"
                    ),
                });
            }
        }
        Ok(())
    }

    /// The index in `header` of the file column `column`, which the mapping `entry` of
    /// `option` names; an error naming the file and suggesting the closest header names
    /// when the file has no such column.
    pub(crate) fn find(
        file: &str,
        header: &[String],
        option: &'static str,
        entry: &str,
        column: &str,
    ) -> Result<usize, DataError> {
        header.iter().position(|h| h == column).ok_or_else(|| {
            let near = crate::names::suggest(column, header.iter().map(String::as_str));
            DataError::Mapping {
                file: file.to_string(),
                option,
                entry: entry.to_string(),
                message: format!("the file has no column '{column}'{}", did_you_mean(&near)),
            }
        })
    }

    /// The mapping entry that names the file column of urdfcal column `name`, when
    /// there is one (for messages).
    pub(crate) fn column_entry(&self, name: &str) -> Option<String> {
        self.columns
            .iter()
            .find(|(k, _)| k == name)
            .map(|(k, v)| format!("{k}={v}"))
    }

    /// The mapping entry that names the file column of joint `joint`, when there is
    /// one (for messages).
    pub(crate) fn joint_entry(&self, joint: &str) -> Option<(&'static str, String)> {
        if let Some(c) = self.couplings.iter().find(|c| c.joint == joint) {
            return Some(("couple", c.to_string()));
        }
        self.joint_map
            .iter()
            .find(|(k, _)| k == joint)
            .map(|(k, v)| ("joint_map", format!("{k}={v}")))
    }

    /// The URDF joint a sweeps file's `joint` cell names: a URDF joint name, else the
    /// joint whose joint-map column it is, else the first coupled joint whose first
    /// term it is.
    pub(crate) fn joint_named<'a>(&'a self, cell: &'a str, joint_names: &[String]) -> &'a str {
        if joint_names.iter().any(|n| n == cell) {
            return cell;
        }
        if let Some((k, _)) = self.joint_map.iter().find(|(_, v)| v == cell) {
            return k;
        }
        if let Some(c) = self
            .couplings
            .iter()
            .find(|c| c.terms.first().is_some_and(|(_, t)| t == cell))
        {
            return &c.joint;
        }
        cell
    }
}

/// ` (did you mean 'a' or 'b'?)`, or empty.
pub(crate) fn did_you_mean(near: &[String]) -> String {
    if near.is_empty() {
        return String::new();
    }
    let quoted: Vec<String> = near.iter().map(|n| format!("'{n}'")).collect();
    format!(" (did you mean {}?)", quoted.join(" or "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn couplings_parse_signs_and_terms() {
        let c: Coupling = "joint_3=j3+j2".parse().unwrap();
        assert_eq!(c.joint, "joint_3");
        assert_eq!(c.terms, vec![(1.0, "j3".into()), (1.0, "j2".into())]);
        let c: Coupling = " joint_3 = j3 - j2 + j1 ".parse().unwrap();
        assert_eq!(
            c.terms,
            vec![(1.0, "j3".into()), (-1.0, "j2".into()), (1.0, "j1".into())]
        );
        assert_eq!(c.to_string(), "joint_3=j3-j2+j1");
        let c: Coupling = "a=-b+c".parse().unwrap();
        assert_eq!(c.terms, vec![(-1.0, "b".into()), (1.0, "c".into())]);
        for bad in ["joint_3", "=j3+j2", "joint_3=j3+", "joint_3=", "a=b++c"] {
            let e = bad.parse::<Coupling>().unwrap_err();
            assert_eq!(e.option, "couple", "{bad}");
        }
    }

    #[test]
    fn pairs_and_columns_are_checked() {
        let p = ReadOptions::parse_columns("x=x1, y=y1,z=z1,sigma=s").unwrap();
        assert_eq!(p[3], ("sigma".to_string(), "s".to_string()));
        let e = ReadOptions::parse_columns("xx=x1").unwrap_err();
        assert!(
            e.message.contains("did you mean") && e.message.contains("'x'"),
            "{e}"
        );
        let e = ReadOptions::parse_joint_map("a=b,a=c").unwrap_err();
        assert!(e.message.contains("twice"), "{e}");
        let e = ReadOptions::parse_joint_map("a").unwrap_err();
        assert!(e.to_string().starts_with("joint_map 'a'"), "{e}");
        assert_eq!("DEG".parse::<AngleUnit>().unwrap(), AngleUnit::Deg);
        assert_eq!("mm".parse::<LengthUnit>().unwrap(), LengthUnit::Mm);
        assert!("grad".parse::<AngleUnit>().is_err());
    }

    #[test]
    fn joints_resolve_through_map_then_coupling() {
        let o = ReadOptions {
            joint_map: vec![("a".into(), "j1".into())],
            couplings: vec!["b=j2+j1".parse().unwrap()],
            ..Default::default()
        };
        assert_eq!(o.joint_source("a"), JointSource::Column("j1"));
        assert_eq!(o.joint_source("c"), JointSource::Column("c"));
        assert!(matches!(o.joint_source("b"), JointSource::Sum(t) if t.len() == 2));
        let names = ["a".to_string(), "b".to_string()];
        assert_eq!(o.joint_named("j1", &names), "a");
        assert_eq!(o.joint_named("j2", &names), "b");
        assert_eq!(o.joint_named("b", &names), "b");
        o.check_joints("f", &["a", "b"]).unwrap();
        let e = o.check_joints("f", &["a", "bb"]).unwrap_err().to_string();
        assert!(e.contains("no joint 'b'") && e.contains("'bb'"), "{e}");
        let both = ReadOptions {
            joint_map: vec![("b".into(), "j2".into())],
            ..o.clone()
        };
        let e = both.check_joints("f", &["a", "b"]).unwrap_err().to_string();
        assert!(e.contains("also coupled"), "{e}");
    }
}
