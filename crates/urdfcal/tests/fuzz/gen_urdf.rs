//! Random valid URDF trees, written with random formatting (attribute and element
//! order, quotes, whitespace, comments, number forms, CRLF, BOM, ignored elements),
//! together with the model they state, so that a parse can be checked against it.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use urdfcal::urdf::JointKind;

use super::targets::decimal;

/// An `<origin>`'s `xyz` and `rpy`, each of which may be left out.
pub type GenOrigin = (Option<[f64; 3]>, Option<[f64; 3]>);

/// A joint as the generator meant it.
#[derive(Debug, Clone)]
pub struct GenJoint {
    pub name: String,
    pub kind: JointKind,
    pub parent: String,
    pub child: String,
    /// `None`: no `<origin>`; else its `xyz` and `rpy` (each may be left out).
    pub origin: Option<GenOrigin>,
    /// `None`: no `<axis>`.
    pub axis: Option<[f64; 3]>,
    /// `(lower, upper)` of a `<limit>`.
    pub limit: Option<(f64, f64)>,
}

impl GenJoint {
    pub fn xyz(&self) -> [f64; 3] {
        self.origin.and_then(|o| o.0).unwrap_or([0.0; 3])
    }
    pub fn rpy(&self) -> [f64; 3] {
        self.origin.and_then(|o| o.1).unwrap_or([0.0; 3])
    }
}

/// A generated file and what it says.
#[derive(Debug, Clone)]
pub struct Generated {
    pub text: String,
    /// Link names in file order.
    pub links: Vec<String>,
    /// Joints in file order.
    pub joints: Vec<GenJoint>,
}

struct Style {
    nl: &'static str,
    quote: char,
    eq: &'static str,
    indent: &'static str,
}

impl Style {
    fn attr(&self, name: &str, value: &str) -> String {
        let q = self.quote;
        format!(" {name}{}{q}{value}{q}", self.eq)
    }
}

fn pick<T: Copy>(rng: &mut ChaCha8Rng, xs: &[T]) -> T {
    xs[rng.random_range(0..xs.len())]
}

/// `x` (a decimal-exact value) in one of the forms `f64::from_str` reads back exactly.
fn number(rng: &mut ChaCha8Rng, x: f64) -> String {
    match rng.random_range(0..6) {
        0 => format!("{x:e}"),
        1 if x >= 0.0 => format!("+{x}"),
        2 => format!("{x:.12}"),
        3 if x.abs() < 1.0 && x != 0.0 => {
            let s = format!("{x}");
            s.replacen("0.", ".", 1)
        }
        4 if x == 0.0 => "-0".into(),
        _ => format!("{x}"),
    }
}

fn numbers(rng: &mut ChaCha8Rng, v: &[f64; 3]) -> String {
    let sep = pick(rng, &[" ", " ", "  ", "\t", "\n      "]);
    let lead = pick(rng, &["", "", " ", "\t"]);
    let trail = pick(rng, &["", "", " ", "\n"]);
    let parts: Vec<String> = v.iter().map(|&x| number(rng, x)).collect();
    format!("{lead}{}{trail}", parts.join(sep))
}

fn vec3(rng: &mut ChaCha8Rng, max: f64) -> [f64; 3] {
    let d = rng.random_range(0..=6);
    [0; 3].map(|_| {
        if rng.random_bool(0.3) {
            0.0
        } else {
            decimal(rng, max, d)
        }
    })
}

fn axis(rng: &mut ChaCha8Rng) -> [f64; 3] {
    loop {
        let a = if rng.random_bool(0.5) {
            let mut a = [0.0; 3];
            a[rng.random_range(0..3)] = pick(rng, &[1.0, -1.0]);
            a
        } else {
            vec3(rng, 1.5)
        };
        if a.iter().map(|x| x * x).sum::<f64>() > 0.01 {
            return a;
        }
    }
}

fn comment(rng: &mut ChaCha8Rng) -> &'static str {
    const COMMENTS: [&str; 4] = [
        "<!-- a comment with <origin xyz=\"9 9 9\"/> inside -->",
        "<!---->",
        "<?ignored processing instruction?>",
        "<!-- multi\n     line -->",
    ];
    pick(rng, &COMMENTS)
}

/// A random valid URDF of 1 to 12 links.
pub fn random_urdf(rng: &mut ChaCha8Rng) -> Generated {
    let st = Style {
        nl: pick(rng, &["\n", "\r\n"]),
        quote: pick(rng, &['"', '\'']),
        eq: pick(rng, &["=", "=", " = "]),
        indent: pick(rng, &["  ", "\t", "", "    "]),
    };
    let n_links = rng.random_range(1..=12);
    let links: Vec<String> = (0..n_links)
        .map(|i| format!("{}{i}", pick(rng, &["link", "l_", "Link-", "ü"])))
        .collect();
    let mut joints = Vec::new();
    for (i, child) in links.iter().enumerate().skip(1) {
        let kind = pick(
            rng,
            &[
                JointKind::Revolute,
                JointKind::Revolute,
                JointKind::Continuous,
                JointKind::Prismatic,
                JointKind::Fixed,
                JointKind::Fixed,
                JointKind::Floating,
                JointKind::Planar,
            ],
        );
        let origin = match rng.random_range(0..5) {
            0 => None,
            1 => Some((None, None)),
            2 => Some((Some(vec3(rng, 2.0)), None)),
            3 => Some((None, Some(vec3(rng, 3.2)))),
            _ => Some((Some(vec3(rng, 2.0)), Some(vec3(rng, 3.2)))),
        };
        let limit = match kind {
            JointKind::Revolute | JointKind::Prismatic if rng.random_bool(0.9) => {
                let lo = decimal(rng, 3.0, 3);
                let hi: f64 = format!("{:.3}", lo + decimal(rng, 3.0, 3).abs())
                    .parse()
                    .unwrap();
                Some((lo, hi))
            }
            _ => None,
        };
        joints.push(GenJoint {
            name: format!("{}{i}", pick(rng, &["j", "joint_", "J.", "é"])),
            kind,
            parent: links[rng.random_range(0..i)].clone(),
            child: child.clone(),
            origin,
            axis: rng.random_bool(0.8).then(|| axis(rng)),
            limit,
        });
    }
    // Elements in a random interleaving that keeps each kind in order.
    let mut order: Vec<bool> = (0..links.len())
        .map(|_| true)
        .chain(joints.iter().map(|_| false))
        .collect();
    for i in (1..order.len()).rev() {
        let k = rng.random_range(0..=i);
        order.swap(i, k);
    }
    let nl = st.nl;
    let ind = st.indent;
    let mut out = String::new();
    if rng.random_bool(0.2) {
        out.push('\u{feff}');
    }
    if rng.random_bool(0.6) {
        out.push_str(&format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>{nl}"));
    }
    let xacro = rng.random_bool(0.3);
    out.push_str("<robot");
    out.push_str(&st.attr("name", "generated"));
    if xacro {
        out.push_str(&st.attr("xmlns:xacro", "http://www.ros.org/wiki/xacro"));
    }
    out.push('>');
    out.push_str(nl);
    let (mut li, mut ji) = (0, 0);
    for is_link in order {
        if rng.random_bool(0.15) {
            out.push_str(&format!("{ind}{}{nl}", comment(rng)));
        }
        if xacro && rng.random_bool(0.1) {
            out.push_str(&format!(
                "{ind}<xacro:property{}{}/>{nl}",
                st.attr("name", "p"),
                st.attr("value", "1")
            ));
        }
        if is_link {
            let name = &links[li];
            li += 1;
            match rng.random_range(0..3) {
                0 => out.push_str(&format!("{ind}<link{}/>{nl}", st.attr("name", name))),
                1 => out.push_str(&format!("{ind}<link{}></link>{nl}", st.attr("name", name))),
                _ => out.push_str(&format!(
                    "{ind}<link{}>{nl}{ind}{ind}<visual><geometry><box{}/></geometry></visual>{nl}{ind}</link>{nl}",
                    st.attr("name", name),
                    st.attr("size", "1 2 3")
                )),
            }
        } else {
            let j = &joints[ji];
            ji += 1;
            out.push_str(&joint_text(rng, &st, j));
        }
    }
    if rng.random_bool(0.3) {
        out.push_str(&format!(
            "{ind}<gazebo><plugin{}/></gazebo>{nl}",
            st.attr("name", "x")
        ));
    }
    out.push_str("</robot>");
    if rng.random_bool(0.7) {
        out.push_str(nl);
    }
    Generated {
        text: out,
        links,
        joints,
    }
}

fn joint_text(rng: &mut ChaCha8Rng, st: &Style, j: &GenJoint) -> String {
    let nl = st.nl;
    let ind = st.indent;
    let mut head = [st.attr("name", &j.name), st.attr("type", j.kind.as_str())];
    if rng.random_bool(0.5) {
        head.swap(0, 1);
    }
    let close = |rng: &mut ChaCha8Rng, tag: &str| {
        if rng.random_bool(0.8) {
            "/>".to_string()
        } else {
            format!("></{tag}>")
        }
    };
    let mut children: Vec<String> = vec![
        format!(
            "<parent{}{}",
            st.attr("link", &j.parent),
            close(rng, "parent")
        ),
        format!("<child{}{}", st.attr("link", &j.child), close(rng, "child")),
    ];
    if let Some((xyz, rpy)) = j.origin {
        let mut attrs = Vec::new();
        if let Some(v) = xyz {
            attrs.push(st.attr("xyz", &numbers(rng, &v)));
        }
        if let Some(v) = rpy {
            attrs.push(st.attr("rpy", &numbers(rng, &v)));
        }
        if rng.random_bool(0.5) {
            attrs.reverse();
        }
        let sp = if rng.random_bool(0.3) { " " } else { "" };
        children.push(format!(
            "<origin{}{sp}{}",
            attrs.concat(),
            close(rng, "origin")
        ));
    }
    if let Some(a) = j.axis {
        children.push(format!(
            "<axis{}{}",
            st.attr("xyz", &numbers(rng, &a)),
            close(rng, "axis")
        ));
    }
    if let Some((lo, hi)) = j.limit {
        children.push(format!(
            "<limit{}{}{}{}/>",
            st.attr("effort", "10"),
            st.attr("lower", &number(rng, lo)),
            st.attr("upper", &number(rng, hi)),
            st.attr("velocity", "1.5")
        ));
    }
    if rng.random_bool(0.2) {
        children.push(format!("<dynamics{}/>", st.attr("damping", "0.1")));
    }
    for i in (1..children.len()).rev() {
        let k = rng.random_range(0..=i);
        children.swap(i, k);
    }
    if rng.random_bool(0.2) {
        let at = rng.random_range(0..=children.len());
        children.insert(at, comment(rng).to_string());
    }
    let inner: String = if rng.random_bool(0.2) {
        children.concat()
    } else {
        children
            .iter()
            .map(|c| format!("{nl}{ind}{ind}{c}"))
            .collect::<String>()
            + nl
            + ind
    };
    format!("{ind}<joint{}>{inner}</joint>{nl}", head.concat())
}
