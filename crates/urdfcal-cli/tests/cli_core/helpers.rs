//! What the end-to-end tests share: running the binary, fixtures, URDF text search.

use assert_cmd::cargo::cargo_bin_cmd;
use serde_json::Value;
use std::path::{Path, PathBuf};

pub fn urdfcal() -> assert_cmd::Command {
    cargo_bin_cmd!("urdfcal")
}

/// A fixture of the library crate (`crates/urdfcal/tests/data/NAME`).
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../urdfcal/tests/data")
        .join(name)
}

/// The Baxter URDF the embedded model is built from.
pub fn baxter_urdf() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdfcal/robots/baxter.urdf")
}

pub fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

pub fn text(p: &Path) -> String {
    String::from_utf8(read(p)).expect("utf-8")
}

/// Copies `src` into `dir` under `name` and returns the new path.
pub fn copy_into(dir: &Path, src: &Path, name: &str) -> PathBuf {
    let dst = dir.join(name);
    std::fs::copy(src, &dst).expect("copy fixture");
    dst
}

pub fn stdout_of(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(a.get_output().stdout.clone()).expect("utf-8 stdout")
}

pub fn stderr_of(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(a.get_output().stderr.clone()).expect("utf-8 stderr")
}

pub fn json_of(a: &assert_cmd::assert::Assert) -> Value {
    serde_json::from_slice(&a.get_output().stdout).expect("stdout is JSON")
}

pub fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// The numbers of attribute `attr` in an XML line (`xyz="0.1 0 0.2"`), if present.
pub fn attr(line: &str, attr: &str) -> Option<Vec<f64>> {
    let key = format!(" {attr}=\"");
    let start = line.find(&key)? + key.len();
    let len = line[start..].find('"')?;
    Some(
        line[start..start + len]
            .split_whitespace()
            .map(|s| s.parse().expect("number in attribute"))
            .collect(),
    )
}

/// Index of the `<origin` line of joint `name` in the URDF lines, if it has one.
pub fn origin_line(lines: &[&str], name: &str) -> Option<usize> {
    let open = format!("<joint name=\"{name}\"");
    let start = lines.iter().position(|l| l.contains(&open))?;
    lines[start..]
        .iter()
        .take_while(|l| !l.contains("</joint>"))
        .position(|l| l.trim_start().starts_with("<origin"))
        .map(|k| start + k)
}

/// The `xyz` and `rpy` of joint `name` written in the URDF text (zeros if absent).
pub fn urdf_origin(urdf_text: &str, name: &str) -> ([f64; 3], [f64; 3]) {
    let lines: Vec<&str> = urdf_text.lines().collect();
    let Some(i) = origin_line(&lines, name) else {
        return ([0.0; 3], [0.0; 3]);
    };
    let get = |a: &str| -> [f64; 3] {
        attr(lines[i], a).map_or([0.0; 3], |v| v.try_into().expect("three numbers"))
    };
    (get("xyz"), get("rpy"))
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub const BAXTER_LEFT: [&str; 7] = [
    "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
];

/// File names in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

/// A simulated data set in `d` (`urdfcal simulate`: nominal.urdf, identify.csv,
/// validate.csv, ...), 40 identification and 15 validation poses, with the flags
/// `extra`.
pub fn simulate_into_with(d: &Path, extra: &[&str]) {
    urdfcal()
        .arg("simulate")
        .arg("--out")
        .arg(d)
        .args(["--n-identify", "40", "--n-validate", "15"])
        .args(extra)
        .assert()
        .success();
}

/// [`simulate_into_with`] without further flags.
pub fn simulate_into(d: &Path) {
    simulate_into_with(d, &[]);
}

/// `urdfcal COMMAND` (calibrate, compare) on the data set of [`simulate_into`] in `d`: its
/// nominal URDF, the chain to `left_hand_link`, its identification and validation poses.
pub fn on_simulated(command: &str, d: &Path) -> assert_cmd::Command {
    let mut c = urdfcal();
    c.arg(command)
        .arg("--urdf")
        .arg(d.join("nominal.urdf"))
        .args(["--tip", "left_hand_link"])
        .arg("--poses")
        .arg(d.join("identify.csv"))
        .arg("--validate")
        .arg(d.join("validate.csv"));
    c
}

/// [`on_simulated`] `calibrate`.
pub fn calibrate_simulated(d: &Path) -> assert_cmd::Command {
    on_simulated("calibrate", d)
}

/// The cells after the first of the HTML table row whose first cell is `label`
/// (`<tr><td>label</td><td class="n">1.234</td>…</tr>`, one row a line as the pages
/// write them); panics when there is no such row.
pub fn html_row(html: &str, label: &str) -> Vec<String> {
    let first = format!("<td>{label}</td>");
    let line = html
        .lines()
        .find(|l| l.starts_with("<tr") && l.contains(&first))
        .unwrap_or_else(|| panic!("no HTML row {label}"));
    let rest = &line[line.find(&first).expect("found") + first.len()..];
    rest.split("</td>")
        .filter_map(|c| {
            let c = &c[c.find("<td")?..];
            c.find('>').map(|k| c[k + 1..].to_string())
        })
        .collect()
}

/// The cells after the first of the Markdown table row `| label | a | b |`; panics when
/// there is no such row.
pub fn markdown_row(md: &str, label: &str) -> Vec<String> {
    let first = format!("| {label} |");
    let line = md
        .lines()
        .find(|l| l.starts_with(&first))
        .unwrap_or_else(|| panic!("no Markdown row {label}: {md}"));
    line[first.len()..]
        .trim_end_matches('|')
        .split(" | ")
        .map(|c| c.trim().to_string())
        .collect()
}

/// Checks that a page's row (mean, max, std, mean vs truth in mm with 3 decimals; `-`
/// where there is no truth) shows the figures of a JSON row's `vs_measured` and
/// `vs_truth` (m); returns the cells as numbers (NaN for `-`).
pub fn assert_cells_are_the_json(cells: &[String], row: &Value, what: &str) -> Vec<f64> {
    assert!(cells.len() >= 4, "{what}: {cells:?}");
    let m = &row["vs_measured"];
    let want = [
        m["mean_m"].as_f64(),
        m["max_m"].as_f64(),
        m["std_m"].as_f64(),
        row["vs_truth"]["mean_m"].as_f64(),
    ];
    cells
        .iter()
        .zip(want)
        .enumerate()
        .map(|(k, (cell, w))| cell_is(cell, w, &format!("{what}: cell {k}")))
        .collect()
}

/// Checks that a page's cell (mm with 3 decimals, `-` for none) shows `want` (m);
/// returns the cell's number (NaN for `-`).
pub fn cell_is(cell: &str, want: Option<f64>, what: &str) -> f64 {
    match want {
        Some(w) => {
            let x: f64 = cell
                .parse()
                .unwrap_or_else(|e| panic!("{what}: '{cell}': {e}"));
            assert!(
                (x - w * 1e3).abs() <= 5.0001e-4,
                "{what}: {x} mm, JSON {w} m"
            );
            x
        }
        None => {
            assert_eq!(cell, "-", "{what}: without a JSON figure");
            f64::NAN
        }
    }
}
