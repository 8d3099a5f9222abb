//! Plausibility limits on inputs, and warnings about what would otherwise pass
//! unnoticed. The functions return findings (message and hint); the command line
//! prints them and exits 2 (or prints `warning: ...` and goes on), the Python bindings
//! raise (or issue a Python warning).
//!
//! Limits (a value beyond one is almost surely in other units or garbage):
//! * a URDF joint origin coordinate, a tool coordinate or a corrections `xyz` beyond
//!   [`MAX_COORD_M`] (100 m);
//! * a URDF origin `rpy` angle, a joint value in a poses or sweeps file or array, or a
//!   corrections `rpy` angle beyond ±[`MAX_JOINT_VALUE`] (1e4 rad, or m for prismatic
//!   joints);
//! * a noise or σ beyond [`MAX_SIGMA_MM`] (1 m); an orientation σ beyond
//!   [`MAX_SIGMA_MRAD`] (1 rad).
//!
//! Warnings ([`urdf_warnings`]): `xacro:` elements in a URDF (they are not expanded:
//! macros, properties and includes are ignored), a revolute joint without `<limit>`
//! (its range is unknown).

use crate::data::{PoseSet, SweepSet};
use crate::show::fmt_num;
use crate::urdf::{JointKind, Urdf};

/// Largest plausible coordinate of a URDF origin, the tool point or a correction, m.
pub const MAX_COORD_M: f64 = 100.0;
/// Largest plausible joint value or angle (rad, or m for prismatic joints).
pub const MAX_JOINT_VALUE: f64 = 1e4;
/// Largest plausible noise or σ, millimetres (1 m).
pub const MAX_SIGMA_MM: f64 = 1000.0;
/// Largest plausible orientation σ, milliradians (1 rad).
pub const MAX_SIGMA_MRAD: f64 = 1000.0;

/// What a check found: the message (naming the file, line and joint) and, where the
/// fix is known, a hint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Finding {
    /// What is wrong, and where.
    pub message: String,
    /// How to fix it.
    pub hint: Option<String>,
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// The first coordinate of `v` beyond [`MAX_COORD_M`] (or not finite).
pub fn beyond_coord(v: &[f64]) -> Option<f64> {
    v.iter()
        .copied()
        .find(|x| !x.is_finite() || x.abs() > MAX_COORD_M)
}

/// Refuses a URDF with a joint origin coordinate beyond [`MAX_COORD_M`] or an origin
/// angle beyond [`MAX_JOINT_VALUE`]: the first such joint, in file order.
pub fn urdf_origins(urdf: &Urdf) -> Result<(), Finding> {
    for j in &urdf.joints {
        let at = format!(
            "{}:{}:{}: joint '{}'",
            urdf.file_name,
            j.loc.line(),
            j.loc.col(),
            j.name
        );
        if let Some(v) = j.origin.xyz.iter().find(|v| v.abs() > MAX_COORD_M) {
            return Err(Finding {
                message: format!(
                    "{at}: origin coordinate {} m is beyond the plausibility limit of {} m",
                    fmt_num(*v),
                    fmt_num(MAX_COORD_M)
                ),
                hint: Some(
                    "URDF origins are in metres: fix the <origin xyz=...> of that joint".into(),
                ),
            });
        }
        if let Some(v) = j.origin.rpy.iter().find(|v| v.abs() > MAX_JOINT_VALUE) {
            return Err(Finding {
                message: format!(
                    "{at}: origin angle {} rad is beyond the plausibility limit of {} rad",
                    fmt_num(*v),
                    fmt_num(MAX_JOINT_VALUE)
                ),
                hint: Some(
                    "URDF rpy angles are in radians: fix the <origin rpy=...> of that joint".into(),
                ),
            });
        }
    }
    Ok(())
}

/// The warnings about a URDF that is read anyway: [`xacro_warning`], then one per
/// revolute joint without `<limit>` ([`missing_limits`]).
pub fn urdf_warnings(urdf: &Urdf) -> Vec<Finding> {
    xacro_warning(urdf)
        .into_iter()
        .chain(missing_limits(urdf))
        .collect()
}

/// `xacro:` elements in the URDF text: how many, the first one's line and tag, and the
/// command that expands the file (to `NAME.expanded.urdf`).
pub fn xacro_warning(urdf: &Urdf) -> Option<Finding> {
    let text = urdf.source();
    let count = text.matches("<xacro:").count();
    let first = text.find("<xacro:")?;
    let line = text[..first].matches('\n').count() + 1;
    let tag: String = text[first + 1..]
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != '>' && *c != '/')
        .collect();
    let stem = urdf
        .file_name
        .strip_suffix(".xacro")
        .unwrap_or(&urdf.file_name);
    let out = format!(
        "{}.expanded.urdf",
        stem.strip_suffix(".urdf").unwrap_or(stem)
    );
    Some(Finding {
        message: format!(
            "{}:{line}: {count} xacro element(s) (first <{tag}>) are not expanded and are \
             ignored; expand the file first: xacro {} > {out}",
            urdf.file_name, urdf.file_name
        ),
        hint: None,
    })
}

/// One warning per revolute joint without `<limit>`, in file order.
pub fn missing_limits(urdf: &Urdf) -> Vec<Finding> {
    urdf.joints
        .iter()
        .filter(|j| j.kind == JointKind::Revolute && j.limit.is_none())
        .map(|j| Finding {
            message: format!(
                "{}:{}:{}: revolute joint '{}' has no <limit>: its range is unknown (random \
                 and simulated poses use [-pi, pi]); add <limit lower=... upper=.../> or make \
                 it type=\"continuous\"",
                urdf.file_name,
                j.loc.line(),
                j.loc.col(),
                j.name
            ),
            hint: None,
        })
        .collect()
}

/// A joint value beyond ±[`MAX_JOINT_VALUE`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointValue {
    /// The file (or the array's name).
    pub file: String,
    /// The file's line (1-based); `None` for an array.
    pub line: Option<usize>,
    /// The row (0-based) of an array; for a file, the pose's or point's index.
    pub row: usize,
    /// The joint's index in the joint vector.
    pub column: usize,
    /// The joint (the column).
    pub joint: String,
    /// The value.
    pub value: f64,
}

impl JointValue {
    /// The message: `FILE:LINE: column 'J': joint value V is beyond ...` (an array:
    /// `NAME[ROW, COLUMN]: joint 'J': ...`).
    pub fn message(&self) -> String {
        let at = match self.line {
            Some(l) => format!("{}:{l}: column '{}'", self.file, self.joint),
            None => format!(
                "{}[{}, {}]: joint '{}'",
                self.file, self.row, self.column, self.joint
            ),
        };
        format!(
            "{at}: joint value {} is beyond the plausibility limit of ±{} (rad, or m for \
             prismatic joints)",
            fmt_num(self.value),
            fmt_num(MAX_JOINT_VALUE)
        )
    }

    /// The finding, its hint saying that `what` (e.g. "the file given with --poses")
    /// must hold joint values in radians (metres).
    pub fn finding(&self, what: &str) -> Finding {
        Finding {
            message: self.message(),
            hint: Some(format!("{what} must hold joint values in radians (metres)")),
        }
    }
}

/// The first joint value beyond ±[`MAX_JOINT_VALUE`] of row-major
/// joint vectors `q` of the joints `names`.
fn first_beyond(q: &[f64], names: &[String]) -> Option<(usize, usize, f64)> {
    let dof = names.len().max(1);
    q.chunks_exact(dof).enumerate().find_map(|(i, row)| {
        row.iter()
            .position(|v| v.abs() > MAX_JOINT_VALUE)
            .map(|k| (i, k, row[k]))
    })
}

/// Refuses a joint value beyond ±[`MAX_JOINT_VALUE`] in a poses file.
pub fn pose_joint_values(poses: &PoseSet) -> Result<(), JointValue> {
    match first_beyond(poses.q(), poses.joint_names()) {
        None => Ok(()),
        Some((i, k, value)) => Err(JointValue {
            file: poses.file().to_string(),
            line: Some(poses.lines().get(i).copied().unwrap_or(0)),
            row: i,
            column: k,
            joint: poses.joint_names()[k].clone(),
            value,
        }),
    }
}

/// [`pose_joint_values`] for joint vectors given as an array named `name` (row-major,
/// one row per pose, columns `names`).
pub fn array_joint_values(name: &str, q: &[f64], names: &[String]) -> Result<(), JointValue> {
    match first_beyond(q, names) {
        None => Ok(()),
        Some((i, k, value)) => Err(JointValue {
            file: name.to_string(),
            line: None,
            row: i,
            column: k,
            joint: names[k].clone(),
            value,
        }),
    }
}

/// [`pose_joint_values`] for a sweeps file.
pub fn sweep_joint_values(sweeps: &SweepSet) -> Result<(), JointValue> {
    for s in &sweeps.sweeps {
        if let Some((i, k, value)) = first_beyond(&s.q, &sweeps.joint_names) {
            return Err(JointValue {
                file: sweeps.file.clone(),
                line: Some(s.lines.get(i).copied().unwrap_or(0)),
                row: i,
                column: k,
                joint: sweeps.joint_names[k].clone(),
                value,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn urdf(joints: &str) -> Urdf {
        let xml =
            format!("<robot name=\"r\">\n<link name=\"a\"/><link name=\"b\"/>\n{joints}\n</robot>");
        Urdf::parse(&xml, "r.urdf").unwrap()
    }

    #[test]
    fn origins_beyond_the_limits_are_refused() {
        let ok = urdf(
            r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="100 0 0" rpy="0 0 10000"/></joint>"#,
        );
        assert_eq!(urdf_origins(&ok), Ok(()));
        let far = urdf(
            r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 150 0"/></joint>"#,
        );
        let f = urdf_origins(&far).unwrap_err();
        assert_eq!(
            f.message,
            "r.urdf:3:1: joint 'j': origin coordinate 150 m is beyond the plausibility limit of 100 m"
        );
        assert!(f.hint.unwrap().contains("<origin xyz=...>"));
        let turned = urdf(
            r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin rpy="0 -20000 0"/></joint>"#,
        );
        let f = urdf_origins(&turned).unwrap_err();
        assert!(
            f.message
                .ends_with("origin angle -20000 rad is beyond the plausibility limit of 10000 rad"),
            "{}",
            f.message
        );
    }

    #[test]
    fn warnings_for_xacro_and_missing_limits() {
        let xml = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
<link name="a"/><link name="b"/>
<xacro:property name="l" value="1"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
<xacro:include filename="x"/>
</robot>"#;
        let u = Urdf::parse(xml, "r.urdf").unwrap();
        let w = urdf_warnings(&u);
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(
            w[0].message,
            "r.urdf:3: 2 xacro element(s) (first <xacro:property>) are not expanded and are \
             ignored; expand the file first: xacro r.urdf > r.expanded.urdf"
        );
        assert!(w[1]
            .message
            .starts_with("r.urdf:4:1: revolute joint 'j' has no <limit>"));
        let limited = urdf(
            r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
        );
        assert!(urdf_warnings(&limited).is_empty());
        let cont = urdf(
            r#"<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>"#,
        );
        assert!(missing_limits(&cont).is_empty());
    }

    #[test]
    fn joint_values_beyond_the_limit() {
        let names = vec!["j1".to_string(), "j2".to_string()];
        assert_eq!(
            array_joint_values("q", &[0.0, 1e4, -1e4, 3.0], &names),
            Ok(())
        );
        let e = array_joint_values("q", &[0.0, 1.0, 2.0, -1e4 - 1.0], &names).unwrap_err();
        assert_eq!((e.row, e.joint.as_str(), e.line), (1, "j2", None));
        assert_eq!(
            e.message(),
            "q[1, 1]: joint 'j2': joint value -10001 is beyond the plausibility limit of ±10000 \
             (rad, or m for prismatic joints)"
        );
        let first = array_joint_values("q", &[2e4, 0.0, 0.0, 3e4], &names).unwrap_err();
        assert_eq!((first.row, first.column, first.value), (0, 0, 2e4));
        let csv = "j1,j2,x,y,z\n0,0,0,0,0\n0,20000,0,0,0\n";
        let poses = PoseSet::read(csv.as_bytes(), "p.csv", &["j1", "j2"]).unwrap();
        let e = pose_joint_values(&poses).unwrap_err();
        let f = e.finding("the file given with --poses");
        assert_eq!(
            f.message,
            "p.csv:3: column 'j2': joint value 20000 is beyond the plausibility limit of ±10000 \
             (rad, or m for prismatic joints)"
        );
        assert_eq!(
            f.hint.as_deref(),
            Some("the file given with --poses must hold joint values in radians (metres)")
        );
    }
}
