//! URDF reader: text → [`Urdf`], keeping the byte position of every joint's origin.
//!
//! Only direct children of `<robot>` are read, and only `<link>` and `<joint>` among
//! them (in the namespace of `<robot>`, normally none); `visual`, `collision`,
//! `material`, `gazebo`, `transmission`, sensors, `xacro:*` elements, comments, CDATA
//! and processing instructions are skipped. Inside a joint, `origin`, `axis`, `limit`,
//! `mimic`, `parent` and `child` are read (each at most once); inside a link only
//! `inertial`.
//!
//! Defaults and tolerances (urdfdom's where it has one):
//! - `origin`: `xyz = rpy = 0`, each exactly three numbers.
//! - `axis`: `(1, 0, 0)` if absent; normalised; a length below [`MIN_AXIS_NORM`] is an
//!   error, except for fixed and floating joints (which do not use it: exporters write
//!   `<axis xyz="0 0 0"/>` there), which then get the default.
//! - `limit`: `lower = upper = effort = velocity = 0` when an attribute is absent. A
//!   revolute or prismatic joint without `<limit>` (required by the URDF spec) is
//!   accepted with `limit: None`; whoever needs bounds must refuse it. `lower > upper`
//!   is an error for revolute and prismatic joints. For continuous joints `lower` and
//!   `upper` are kept as written but mean nothing (see [`Joint::bounds`]).
//! - `mimic`: `multiplier = 1`, `offset = 0`; the mimicked joint must exist.
//! - `inertial`: `origin` optional, `mass value` and all six `inertia` attributes
//!   required; negative mass or a negative diagonal moment is an error.
//!
//! Graph checks: unique link and joint names, parent and child links exist, no link is
//! the child of two joints, no cycles. Several root links are allowed.
//!
//! [`Joint::bounds`]: super::Joint::bounds

mod graph;
mod values;

use super::{
    Inertial, Joint, JointKind, Limit, Link, Loc, Mimic, Origin, OriginLoc, Urdf, UrdfError,
};
use nalgebra::{Unit, Vector3};
use roxmltree::{Document, Node, ParsingOptions};
use std::collections::HashMap;
use std::ops::Range;
use values::{parse_numbers, LineIndex};

/// Axes shorter than this (before normalisation) are refused as zero.
pub const MIN_AXIS_NORM: f64 = 1e-6;

pub(super) fn parse(text: &str, file_name: &str) -> Result<Urdf, UrdfError> {
    let lines = LineIndex::new(text);
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options)
        .map_err(|e| xml_error(file_name, text, &lines, &e))?;
    let root = doc.root_element();
    let cx = Cx {
        file: file_name,
        text,
        lines,
        ns: root.tag_name().namespace().map(str::to_string),
    };
    if root.tag_name().name() != "robot" {
        let tag = root.tag_name().name();
        let hint = if tag == "sdf" {
            " (this is an SDF file, not a URDF)"
        } else {
            ""
        };
        return Err(cx.err(
            root.range().start,
            &format!("<{tag}>"),
            format!("the root element must be <robot>, found <{tag}>{hint}"),
        ));
    }
    let (name, _) = cx.name(root, "robot")?;

    let mut links: Vec<Link> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    let mut refs: Vec<graph::JointRefs> = Vec::new();
    let mut link_index: HashMap<String, usize> = HashMap::new();
    let mut joint_index: HashMap<String, usize> = HashMap::new();
    for node in root.children().filter(|n| n.is_element()) {
        if cx.is(node, "link") {
            let (link, name_at) = cx.link(node)?;
            if let Some(&first) = link_index.get(&link.name) {
                return Err(cx.duplicate(name_at, "link", &link.name, &links[first].loc));
            }
            link_index.insert(link.name.clone(), links.len());
            links.push(link);
        } else if cx.is(node, "joint") {
            let (joint, r) = cx.joint(node)?;
            if let Some(&first) = joint_index.get(&joint.name) {
                return Err(cx.duplicate(r.name_at, "joint", &joint.name, &joints[first].loc));
            }
            joint_index.insert(joint.name.clone(), joints.len());
            joints.push(joint);
            refs.push(r);
        }
    }
    if links.is_empty() {
        let message = if text.contains("<xacro:") {
            "the robot has no <link>: the file holds only xacro macros, it is a xacro file; \
             expand it first with `xacro in.urdf.xacro > out.urdf` and give out.urdf"
        } else {
            "the robot has no <link>"
        };
        return Err(cx.err(root.range().start, &format!("robot '{name}'"), message));
    }
    graph::check(&cx, &links, &joints, &refs, &link_index, &joint_index)?;
    Ok(Urdf {
        name: name.to_string(),
        file_name: file_name.to_string(),
        source: text.to_string(),
        links,
        joints,
    })
}

/// Maps a roxmltree error to [`UrdfError::Xml`], with its position moved out of the
/// message (and to the end of the text where roxmltree has none).
fn xml_error(file: &str, text: &str, lines: &LineIndex, e: &roxmltree::Error) -> UrdfError {
    let pos = e.pos();
    let (line, col) = match e {
        roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => {
            lines.pos(text, text.len())
        }
        _ => (pos.row, pos.col),
    };
    let message = e.to_string().replace(&format!(" at {pos}"), "");
    UrdfError::Xml {
        file: file.to_string(),
        line,
        col,
        message: format!("malformed XML: {message}"),
    }
}

/// Parsing context: file name and text for error positions, and the namespace of
/// `<robot>` (elements in other namespaces, e.g. `xacro:`, are ignored).
pub(super) struct Cx<'t> {
    file: &'t str,
    text: &'t str,
    lines: LineIndex,
    ns: Option<String>,
}

/// An origin with the byte ranges of its `xyz` and `rpy` values.
type ParsedOrigin = (Origin, Option<Range<usize>>, Option<Range<usize>>);

/// An attribute's value and the byte range of that value in the source.
type Value<'a> = (&'a str, Range<usize>);

impl Cx<'_> {
    pub(super) fn err(&self, byte: usize, element: &str, message: impl Into<String>) -> UrdfError {
        let (line, col) = self.lines.pos(self.text, byte);
        UrdfError::Invalid {
            file: self.file.to_string(),
            line,
            col,
            element: element.to_string(),
            message: message.into(),
        }
    }

    pub(super) fn line_col(&self, byte: usize) -> String {
        let (line, col) = self.lines.pos(self.text, byte);
        format!("{line}:{col}")
    }

    fn loc(&self, node: Node) -> Loc {
        let bytes = node.range();
        let (line, col) = self.lines.pos(self.text, bytes.start);
        Loc { line, col, bytes }
    }

    fn duplicate(&self, at: usize, what: &str, name: &str, first: &Loc) -> UrdfError {
        self.err(
            at,
            &format!("{what} '{name}'"),
            format!(
                "duplicate {what} name '{name}' (first defined at {}:{})",
                first.line, first.col
            ),
        )
    }

    /// An element of ours (the robot's namespace) called `name`.
    fn is(&self, node: Node, name: &str) -> bool {
        node.is_element()
            && node.tag_name().name() == name
            && node.tag_name().namespace() == self.ns.as_deref()
    }

    /// The only child element called `tag`, if any; a second one is an error.
    fn unique_child<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        element: &str,
    ) -> Result<Option<Node<'a, 'i>>, UrdfError> {
        let mut found = node.children().filter(|c| self.is(*c, tag));
        let first = found.next();
        if let (Some(first), Some(second)) = (first, found.next()) {
            return Err(self.err(
                second.range().start,
                element,
                format!(
                    "more than one <{tag}> (the first is at {})",
                    self.line_col(first.range().start)
                ),
            ));
        }
        Ok(first)
    }

    fn required_child<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        element: &str,
        hint: &str,
    ) -> Result<Node<'a, 'i>, UrdfError> {
        self.unique_child(node, tag, element)?.ok_or_else(|| {
            let parent = node.tag_name().name();
            self.err(
                node.range().start,
                element,
                format!("<{parent}> has no <{tag}> element{hint}"),
            )
        })
    }

    fn attr<'a>(&self, node: Node<'a, '_>, attr: &str) -> Option<Value<'a>> {
        node.attribute_node(attr)
            .map(|a| (a.value(), a.range_value()))
    }

    /// A required, non-empty string attribute.
    fn required<'a>(
        &self,
        node: Node<'a, '_>,
        attr: &str,
        element: &str,
    ) -> Result<Value<'a>, UrdfError> {
        let tag = node.tag_name().name();
        match self.attr(node, attr) {
            None => Err(self.err(
                node.range().start,
                element,
                format!("<{tag}> has no '{attr}' attribute"),
            )),
            Some((v, r)) if v.trim().is_empty() => Err(self.err(
                r.start,
                element,
                format!("<{tag}> has an empty '{attr}' attribute"),
            )),
            Some(value) => Ok(value),
        }
    }

    /// The `name` of a `<link>`, `<joint>` or `<robot>`.
    fn name<'a>(&self, node: Node<'a, '_>, what: &str) -> Result<Value<'a>, UrdfError> {
        self.required(node, "name", what)
    }

    /// `N` numbers from attribute `attr`, or `default` if it is absent (an error if
    /// `default` is `None`). Also returns the value's byte range.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attr: &str,
        element: &str,
        default: Option<[f64; N]>,
    ) -> Result<([f64; N], Option<Range<usize>>), UrdfError> {
        let tag = node.tag_name().name();
        let Some((value, range)) = self.attr(node, attr) else {
            return default.map(|d| (d, None)).ok_or_else(|| {
                self.err(
                    node.range().start,
                    element,
                    format!("<{tag}> has no '{attr}' attribute"),
                )
            });
        };
        match parse_numbers::<N>(value) {
            Ok(x) => Ok((x, Some(range))),
            Err(e) => {
                // Point at the offending number if the raw text is the value (no
                // entities or normalised line breaks), else at the value's start.
                let at = if self.text.get(range.clone()) == Some(value) {
                    range.start + e.offset
                } else {
                    range.start
                };
                Err(self.err(at, element, format!("<{tag}> {attr}: {}", e.message)))
            }
        }
    }

    fn number(
        &self,
        node: Node,
        attr: &str,
        element: &str,
        default: Option<f64>,
    ) -> Result<(f64, Option<Range<usize>>), UrdfError> {
        let ([x], r) = self.numbers::<1>(node, attr, element, default.map(|d| [d]))?;
        Ok((x, r))
    }

    /// An `<origin>` (or the identity if absent), with its xyz and rpy value ranges.
    fn origin(&self, node: Option<Node>, element: &str) -> Result<ParsedOrigin, UrdfError> {
        let Some(node) = node else {
            return Ok((Origin::default(), None, None));
        };
        let (xyz, xyz_r) = self.numbers::<3>(node, "xyz", element, Some([0.0; 3]))?;
        let (rpy, rpy_r) = self.numbers::<3>(node, "rpy", element, Some([0.0; 3]))?;
        let origin = Origin {
            xyz: Vector3::from(xyz),
            rpy: Vector3::from(rpy),
        };
        Ok((origin, xyz_r, rpy_r))
    }

    /// A `<link>` and the byte offset of its name (for duplicate errors).
    fn link(&self, node: Node) -> Result<(Link, usize), UrdfError> {
        let (name, name_r) = self.name(node, "link")?;
        let el = format!("link '{name}'");
        let inertial = match self.unique_child(node, "inertial", &el)? {
            None => None,
            Some(inertial) => Some(self.inertial(inertial, &el)?),
        };
        let link = Link {
            name: name.to_string(),
            inertial,
            loc: self.loc(node),
        };
        Ok((link, name_r.start))
    }

    fn inertial(&self, node: Node, el: &str) -> Result<Inertial, UrdfError> {
        let (origin, _, _) = self.origin(self.unique_child(node, "origin", el)?, el)?;
        let mass_node = self.required_child(node, "mass", el, " (write <mass value=\"...\"/>)")?;
        let (mass, mass_r) = self.number(mass_node, "value", el, None)?;
        if mass < 0.0 {
            let at = mass_r.map_or(mass_node.range().start, |r| r.start);
            return Err(self.err(at, el, format!("<mass> value: negative mass {mass} kg")));
        }
        let inertia_node = self.required_child(node, "inertia", el, "")?;
        let mut inertia = [0.0; 6];
        for (k, attr) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
            .into_iter()
            .enumerate()
        {
            let (x, r) = self.number(inertia_node, attr, el, None)?;
            if matches!(attr, "ixx" | "iyy" | "izz") && x < 0.0 {
                let at = r.map_or(inertia_node.range().start, |r| r.start);
                return Err(self.err(
                    at,
                    el,
                    format!(
                        "<inertia> {attr}: negative moment of inertia {} kg·m²",
                        crate::show::fmt_num(x)
                    ),
                ));
            }
            inertia[k] = x;
        }
        Ok(Inertial {
            origin,
            mass,
            inertia,
        })
    }

    /// A `<joint>` and the positions of its references to links and joints.
    fn joint(&self, node: Node) -> Result<(Joint, graph::JointRefs), UrdfError> {
        let (name, name_r) = self.name(node, "joint")?;
        let el = format!("joint '{name}'");
        let (ty, ty_r) = self.required(node, "type", &el)?;
        let kind = match ty {
            "revolute" => JointKind::Revolute,
            "continuous" => JointKind::Continuous,
            "prismatic" => JointKind::Prismatic,
            "fixed" => JointKind::Fixed,
            "floating" => JointKind::Floating,
            "planar" => JointKind::Planar,
            other => {
                return Err(self.err(
                    ty_r.start,
                    &el,
                    format!(
                        "<joint> type: unknown joint type '{other}' (expected revolute, \
                         continuous, prismatic, fixed, floating or planar)"
                    ),
                ))
            }
        };
        let parent_node =
            self.required_child(node, "parent", &el, " (write <parent link=\"...\"/>)")?;
        let (parent, parent_r) = self.required(parent_node, "link", &el)?;
        let child_node =
            self.required_child(node, "child", &el, " (write <child link=\"...\"/>)")?;
        let (child, child_r) = self.required(child_node, "link", &el)?;

        let origin_node = self.unique_child(node, "origin", &el)?;
        let (origin, xyz_value, rpy_value) = self.origin(origin_node, &el)?;
        let origin_loc = OriginLoc {
            element: origin_node.map(|o| o.range()),
            xyz_value,
            rpy_value,
            after_tag_name: origin_node.map(|o| self.after_tag_name(o)),
            first_child: Some(self.first_child(node)),
        };

        let axis = self.axis(node, kind, &el)?;
        let limit = match self.unique_child(node, "limit", &el)? {
            None => None,
            Some(l) => Some(self.limit(l, kind, &el)?),
        };
        let (mimic, mimic_at) = match self.unique_child(node, "mimic", &el)? {
            None => (None, None),
            Some(m) => {
                let (joint, joint_r) = self.required(m, "joint", &el)?;
                let (multiplier, _) = self.number(m, "multiplier", &el, Some(1.0))?;
                let (offset, _) = self.number(m, "offset", &el, Some(0.0))?;
                let mimic = Mimic {
                    joint: joint.to_string(),
                    multiplier,
                    offset,
                };
                (Some(mimic), Some(joint_r.start))
            }
        };
        let joint = Joint {
            name: name.to_string(),
            kind,
            parent: parent.to_string(),
            child: child.to_string(),
            origin,
            axis,
            limit,
            mimic,
            loc: self.loc(node),
            origin_loc,
        };
        let refs = graph::JointRefs {
            name_at: name_r.start,
            parent_at: parent_r.start,
            child_at: child_r.start,
            mimic_at,
        };
        Ok((joint, refs))
    }

    fn axis(
        &self,
        joint: Node,
        kind: JointKind,
        el: &str,
    ) -> Result<Unit<Vector3<f64>>, UrdfError> {
        let Some(node) = self.unique_child(joint, "axis", el)? else {
            return Ok(Vector3::x_axis());
        };
        let Some((value, _)) = self.attr(node, "xyz") else {
            return Err(self.err(
                node.range().start,
                el,
                "<axis> has no 'xyz' attribute (write xyz=\"1 0 0\", or remove <axis> for \
                 the default (1, 0, 0))",
            ));
        };
        let (xyz, r) = self.numbers::<3>(node, "xyz", el, None)?;
        let v = Vector3::from(xyz);
        // Scaled first: the norm of components near f64::MAX overflows to infinity
        // (and v / inf is the zero vector).
        let largest = v.amax();
        let unit = if largest > 0.0 { v / largest } else { v };
        let norm = unit.norm() * largest;
        if norm >= MIN_AXIS_NORM {
            return Ok(Unit::new_normalize(unit));
        }
        if matches!(kind, JointKind::Fixed | JointKind::Floating) {
            return Ok(Vector3::x_axis());
        }
        let at = r.map_or(node.range().start, |r| r.start);
        Err(self.err(
            at,
            el,
            format!(
                "<axis> xyz: '{}' has zero length (below {MIN_AXIS_NORM:e}); a {} joint \
                 needs a direction, e.g. xyz=\"0 0 1\"",
                value.trim(),
                kind.as_str()
            ),
        ))
    }

    fn limit(&self, node: Node, kind: JointKind, el: &str) -> Result<Limit, UrdfError> {
        let (lower, lower_r) = self.number(node, "lower", el, Some(0.0))?;
        let (upper, _) = self.number(node, "upper", el, Some(0.0))?;
        let (effort, _) = self.number(node, "effort", el, Some(0.0))?;
        let (velocity, _) = self.number(node, "velocity", el, Some(0.0))?;
        if matches!(kind, JointKind::Revolute | JointKind::Prismatic) && lower > upper {
            let at = lower_r.map_or(node.range().start, |r| r.start);
            return Err(self.err(
                at,
                el,
                format!("<limit>: lower ({lower}) is greater than upper ({upper})"),
            ));
        }
        Ok(Limit {
            lower,
            upper,
            effort,
            velocity,
        })
    }

    /// Byte offset just after `<origin` (after the qualified tag name).
    fn after_tag_name(&self, node: Node) -> usize {
        let start = node.range().start;
        let rest = &self.text[start + 1..];
        let len = rest
            .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
            .unwrap_or(rest.len());
        start + 1 + len
    }

    /// Where a missing `<origin/>` goes: the start of the first child element, or the
    /// `/>` of an empty `<joint/>` (the `</joint>` of one without child elements).
    fn first_child(&self, node: Node) -> usize {
        if let Some(child) = node.first_element_child() {
            return child.range().start;
        }
        let r = node.range();
        let element = &self.text[r.clone()];
        if element.ends_with("/>") {
            r.end - 2
        } else {
            r.start + element.rfind("</").unwrap_or(element.len())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cx(text: &str) -> Cx<'_> {
        Cx {
            file: "t.urdf",
            text,
            lines: LineIndex::new(text),
            ns: None,
        }
    }

    /// Joints without child elements cannot be valid URDF (no parent, no child), so
    /// this part of `OriginLoc::first_child` is only reachable from here.
    #[test]
    fn first_child_of_joints_without_child_elements() {
        for (text, expected) in [
            (
                "<robot><joint name='j' type='fixed'/></robot>",
                "/></robot>",
            ),
            (
                "<robot><joint name='j' type='fixed' /></robot>",
                "/></robot>",
            ),
            (
                "<robot><joint name='j'>\n  <!-- </x> -->\n</joint></robot>",
                "</joint></robot>",
            ),
            (
                "<robot><joint name='j'>text<parent link='a'/></joint></robot>",
                "<parent",
            ),
        ] {
            let doc = Document::parse(text).unwrap();
            let joint = doc.root_element().first_element_child().unwrap();
            let at = cx(text).first_child(joint);
            assert!(text[at..].starts_with(expected), "{text}: {}", &text[at..]);
        }
    }

    #[test]
    fn after_tag_name_of_bare_and_spaced_origins() {
        for text in [
            "<origin/>",
            "<origin />",
            "<origin\txyz='0 0 0'/>",
            "<origin></origin>",
        ] {
            let doc = Document::parse(text).unwrap();
            assert_eq!(cx(text).after_tag_name(doc.root_element()), "<origin".len());
        }
    }
}
