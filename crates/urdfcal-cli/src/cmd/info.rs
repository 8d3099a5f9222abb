//! `urdfcal info`: the link tree, the chain, its joints and parameters.

use crate::common::{CliResult, RobotArgs, ToolArgs};
use crate::table::Table;
use serde_json::json;
use urdfcal::params::Registry;
use urdfcal::urdf::Urdf;

// The flags of `info`, and of `params` (the same).
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub(crate) robot: RobotArgs,
    #[command(flatten)]
    pub(crate) tool: ToolArgs,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub(crate) json: bool,
}

pub fn run(a: Args) -> CliResult {
    let r = a.robot.load()?;
    let chain = &r.chain;
    let reg = Registry::new(chain);
    let nominal = chain.nominal_params(a.tool.single()?);
    let joints: Vec<_> = chain
        .joints()
        .iter()
        .map(|j| {
            let uj = &r.urdf.joints[j.urdf_index];
            json!({
                "name": j.name,
                "type": uj.kind.as_str(),
                "parent": uj.parent,
                "child": uj.child,
                "xyz": j.origin.xyz.as_slice(),
                "rpy": j.origin.rpy.as_slice(),
                "axis": j.axis.as_slice(),
                // Continuous joints have no bounds, whatever their <limit> says.
                "lower": uj.bounds().map(|b| b.0),
                "upper": uj.bounds().map(|b| b.1),
            })
        })
        .collect();
    let tree = link_tree(&r.urdf);
    if a.json {
        let params: Vec<_> = reg
            .params
            .iter()
            .zip(nominal.iter())
            .map(|(p, v)| json!({"name": p.name, "group": p.group.as_str(), "nominal": v}))
            .collect();
        let out = json!({
            "robot": r.urdf.name,
            "file": r.urdf.file_name,
            "base": chain.base_link(),
            "tip": chain.tip_link(),
            "tree": tree
                .iter()
                .map(|e| json!({
                    "link": e.link,
                    "depth": e.depth,
                    "parent": e.joint.map(|j| &j.parent),
                    "joint": e.joint.map(|j| &j.name),
                    "type": e.joint.map(|j| j.kind.as_str()),
                }))
                .collect::<Vec<_>>(),
            "links": chain.links().iter().map(|l| &l.name).collect::<Vec<_>>(),
            "fixed_joints": chain.fixed_joints(),
            "joints": joints,
            "parameters": params,
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    println!("robot '{}' ({})", r.urdf.name, r.urdf.file_name);
    println!("\nlink tree:");
    print!("{}", render_tree(&tree));
    // Fixed joints before a movable joint are folded into its origin; those after the
    // last movable joint only carry the tip frame (and the tool point) along.
    let last = chain.dof().checked_sub(1);
    let after = chain
        .links()
        .iter()
        .filter(|l| l.after_joint == last)
        .count()
        .saturating_sub(1);
    let folded = chain.fixed_joints().len().saturating_sub(after);
    println!(
        "\nchain {} -> {}: {} movable joints, {} fixed joints ({folded} folded into the next \
         joint's origin, {after} after the last movable joint, up to the tip)",
        chain.base_link(),
        chain.tip_link(),
        chain.dof(),
        chain.fixed_joints().len()
    );
    println!(
        "links: {}",
        chain
            .links()
            .iter()
            .map(|l| l.name.as_str())
            .collect::<Vec<_>>()
            .join(" -> ")
    );
    let mut t = Table::new([
        "joint",
        "type",
        "origin xyz [m]",
        "rpy [rad]",
        "axis",
        "limits",
    ]);
    for (j, js) in chain.joints().iter().zip(&joints) {
        let uj = &r.urdf.joints[j.urdf_index];
        let v3 = |v: &nalgebra::Vector3<f64>| format!("{:.6} {:.6} {:.6}", v.x, v.y, v.z);
        t.row([
            j.name.clone(),
            js["type"].as_str().unwrap_or("").to_string(),
            v3(&j.origin.xyz),
            v3(&j.origin.rpy),
            format!("{:.4} {:.4} {:.4}", j.axis.x, j.axis.y, j.axis.z),
            match uj.bounds() {
                Some((lo, hi)) => format!("[{lo:.4}, {hi:.4}]"),
                None => "none".to_string(),
            },
        ]);
    }
    println!();
    print!("{}", t.render());
    let mut t = Table::new(["#", "parameter", "group", "nominal"]);
    for (i, (p, v)) in reg.params.iter().zip(nominal.iter()).enumerate() {
        let shown = match p.unit {
            urdfcal::params::Unit::Metre => format!("{:.3} mm", v * 1e3),
            urdfcal::params::Unit::Radian => format!("{:.4} deg", v.to_degrees()),
            u => format!("{v} {}", u.symbol()),
        };
        t.row([
            i.to_string(),
            p.name.clone(),
            p.group.as_str().to_string(),
            shown,
        ]);
    }
    println!("\n{} parameters:", reg.len());
    print!("{}", t.render());
    Ok(())
}

/// One line of the link tree: a link, its depth below its root, and the joint that
/// leads to it (none for a root).
struct TreeEntry<'a> {
    link: &'a str,
    depth: usize,
    joint: Option<&'a urdfcal::urdf::Joint>,
}

/// The link tree, depth first, children in file order, one tree per root link.
fn link_tree(urdf: &Urdf) -> Vec<TreeEntry<'_>> {
    let mut out = Vec::new();
    for root in urdf.root_links() {
        out.push(TreeEntry {
            link: root,
            depth: 0,
            joint: None,
        });
        urdf.walk(root, &mut |link, depth| {
            out.push(TreeEntry {
                link,
                depth,
                joint: urdf.parent_joint(link),
            })
        });
    }
    out
}

/// The link tree, indented, with the joint leading to each link.
fn render_tree(tree: &[TreeEntry]) -> String {
    let mut out = String::new();
    for e in tree {
        out.push_str(&"  ".repeat(e.depth));
        out.push_str(e.link);
        if let Some(j) = e.joint {
            out.push_str(&format!(" ({} {})", j.kind.as_str(), j.name));
        }
        out.push('\n');
    }
    out
}
