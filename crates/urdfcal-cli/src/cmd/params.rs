//! `urdfcal params`: the paper's parameter extraction for any serial chain.

use crate::common::CliResult;
use crate::table::Table;
use serde_json::json;
use urdfcal::params::scheme::{axis_name, paper_scheme};
use urdfcal::params::Registry;

/// The same flags as `info`: the arm, its tool point and `--json`.
pub use crate::cmd::info::Args;

pub fn run(a: Args) -> CliResult {
    let r = a.robot.load()?;
    let chain = &r.chain;
    let scheme = paper_scheme(chain);
    let reg = Registry::new(chain);
    let nominal = chain.nominal_params(a.tool.single()?);
    let names = |idx: &[usize]| -> Vec<String> {
        idx.iter().map(|&i| reg.params[i].name.clone()).collect()
    };
    if a.json {
        let out = json!({
            "base": chain.base_link(),
            "tip": chain.tip_link(),
            "rows": scheme.rows,
            "n_orientation": scheme.n_orientation,
            "n_position": scheme.n_position,
            "n_total": scheme.n_orientation + scheme.n_position,
            "identifiable": names(&scheme.identifiable),
            "fixed": names(&scheme.fixed),
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    println!(
        "chain {} -> {}: the paper's parameter extraction (§2)",
        chain.base_link(),
        chain.tip_link()
    );
    let mut t = Table::new([
        "row",
        "joint",
        "axis in parent",
        "fixed",
        "x [mm]",
        "y [mm]",
        "z [mm]",
    ]);
    let mm = |v: f64, fixed: bool| {
        let s = format!("{:.3}", v * 1e3);
        if fixed {
            format!("{s} (x)")
        } else {
            s
        }
    };
    for (k, row) in scheme.rows.iter().enumerate() {
        let o = nominal.origin(k);
        let a3 = row.axis_in_parent;
        t.row([
            (k + 1).to_string(),
            row.joint.clone(),
            format!("{:.3} {:.3} {:.3}", a3[0], a3[1], a3[2]).replace("-0.000", "0.000"),
            if row.prismatic {
                "xyz (prismatic)".to_string()
            } else {
                format!(
                    "{}{}",
                    axis_name(row.fixed),
                    if row.aligned {
                        ""
                    } else {
                        " (largest component)"
                    }
                )
            },
            mm(o.x, row.prismatic || row.fixed == 0),
            mm(o.y, row.prismatic || row.fixed == 1),
            mm(o.z, row.prismatic || row.fixed == 2),
        ]);
    }
    let tool = nominal.tool();
    t.row([
        (scheme.rows.len() + 1).to_string(),
        "tool point".to_string(),
        "-".to_string(),
        "-".to_string(),
        mm(tool.x, false),
        mm(tool.y, false),
        mm(tool.z, false),
    ]);
    print!("{}", t.render());
    println!(
        "(x) = fixed at nominal (along the joint axis; all of a prismatic joint's origin): not identifiable from end-point positions"
    );
    for row in scheme.rows.iter().filter(|r| r.prismatic) {
        println!(
            "note: '{}' is prismatic: its origin and the next frame's are redundant in all three directions; its whole origin is fixed",
            row.joint
        );
    }
    for row in scheme.rows.iter().filter(|r| !r.aligned && !r.prismatic) {
        println!(
            "note: the axis of '{}' is not aligned with a coordinate axis; its largest component ({}) is fixed",
            row.joint,
            axis_name(row.fixed)
        );
    }
    println!(
        "\nparameters: {} orientation (2 per joint frame) + {} position (3 per frame + tool) = {}",
        scheme.n_orientation,
        scheme.n_position,
        scheme.n_orientation + scheme.n_position
    );
    println!(
        "identifiable positions: {} - {} = {}: {}",
        scheme.n_position,
        scheme.fixed.len(),
        scheme.identifiable.len(),
        names(&scheme.identifiable).join(", ")
    );
    Ok(())
}
