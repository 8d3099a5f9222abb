//! The result in every form (`--markdown`, `--xacro-properties`, `--yaml`) and the
//! progress bars (`--quiet`, terminals only).
//!
//! Independent references: the patched URDF read back by the library's URDF reader
//! (not by the code that writes the properties), the xacro file read as XML with
//! roxmltree, the YAML read by a strict line reader written here, and the JSON report
//! for the Markdown's numbers.

use super::helpers::*;
use std::collections::BTreeMap;
use std::path::Path;
use urdfcal::urdf::Urdf;

/// `urdfcal apply --urdf D/URDF --corrections D/CORRECTIONS --out D/OUT`.
fn apply(d: &Path, urdf: &str, corrections: &str, out: &str) -> assert_cmd::Command {
    let mut c = urdfcal();
    c.arg("apply")
        .arg("--urdf")
        .arg(d.join(urdf))
        .arg("--corrections")
        .arg(d.join(corrections))
        .arg("--out")
        .arg(d.join(out));
    c
}

/// `name -> [x, y, z]` of a string of three numbers.
fn three(v: &str) -> [f64; 3] {
    let n: Vec<f64> = v
        .split_whitespace()
        .map(|t| t.parse().expect("number"))
        .collect();
    assert_eq!(n.len(), 3, "{v}");
    [n[0], n[1], n[2]]
}

/// The `<xacro:property>` values of a xacro file, read as XML.
fn xacro_props(text: &str) -> BTreeMap<String, [f64; 3]> {
    let doc = roxmltree::Document::parse(text).expect("the xacro file is XML");
    let ns = "http://www.ros.org/wiki/xacro";
    let mut out = BTreeMap::new();
    for n in doc
        .descendants()
        .filter(|n| n.has_tag_name((ns, "property")))
    {
        let name = n.attribute("name").expect("name").to_string();
        let valid = name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !name.starts_with(|c: char| c.is_ascii_digit())
            && !name.starts_with("__");
        assert!(valid, "not a xacro identifier: {name}");
        assert!(
            out.insert(name, three(n.attribute("value").expect("value")))
                .is_none(),
            "property twice"
        );
    }
    out
}

/// A strict reader of the flat YAML mapping: comments, `key: "string"` lines, nothing else.
fn yaml_props(text: &str) -> BTreeMap<String, [f64; 3]> {
    let mut out = BTreeMap::new();
    for line in text.lines() {
        if line.starts_with('#') || line.trim().is_empty() || line == "{}" {
            continue;
        }
        let (k, v) = line.split_once(": ").expect("key: value");
        assert!(
            k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'),
            "{k}"
        );
        let v = v
            .strip_prefix('"')
            .and_then(|v| v.strip_suffix('"'))
            .expect("a double-quoted string");
        assert!(!v.contains(['"', '\\']), "{v}");
        assert!(out.insert(k.to_string(), three(v)).is_none(), "key twice");
    }
    out
}

/// The origins of `urdf`'s joints that differ from `nominal`'s, by joint name.
fn changed_origins(urdf: &Urdf, nominal: &Urdf) -> BTreeMap<String, ([f64; 3], [f64; 3])> {
    urdf.joints
        .iter()
        .filter(|j| {
            let n = nominal.joint(&j.name).expect("same joints");
            n.origin.xyz != j.origin.xyz || n.origin.rpy != j.origin.rpy
        })
        .map(|j| (j.name.clone(), (j.origin.xyz.into(), j.origin.rpy.into())))
        .collect()
}

fn assert_props_equal_origins(
    props: &BTreeMap<String, [f64; 3]>,
    origins: &BTreeMap<String, ([f64; 3], [f64; 3])>,
    stem: impl Fn(&str) -> String,
) {
    assert_eq!(props.len(), 2 * origins.len(), "{props:?}");
    for (joint, (xyz, rpy)) in origins {
        for (suffix, want) in [("xyz", xyz), ("rpy", rpy)] {
            let key = format!("{}_{suffix}", stem(joint));
            let got = props.get(&key).unwrap_or_else(|| panic!("no {key}"));
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-9,
                    "{key}[{k}]: {} vs the URDF's {}",
                    got[k],
                    want[k]
                );
            }
        }
    }
}

#[test]
fn calibrate_writes_every_form_and_they_equal_the_patched_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    simulate_into(d);
    calibrate_simulated(d)
        .arg("--out")
        .arg(d.join("cal.urdf"))
        .arg("--report")
        .arg(d.join("r.json"))
        .arg("--markdown")
        .arg(d.join("summary.md"))
        .arg("--xacro-properties")
        .arg(d.join("calib.xacro"))
        .arg("--yaml")
        .arg(d.join("calib.yaml"))
        .assert()
        .success();
    let nominal = Urdf::from_file(&d.join("nominal.urdf")).unwrap();
    let cal = Urdf::from_file(&d.join("cal.urdf")).unwrap();
    let origins = changed_origins(&cal, &nominal);
    assert!(origins.len() >= 5, "{origins:?}");
    let xacro = text(&d.join("calib.xacro"));
    assert!(xacro.contains("<origin xyz=\"${left_s0_xyz}\" rpy=\"${left_s0_rpy}\"/>"));
    assert_props_equal_origins(&xacro_props(&xacro), &origins, |j| j.to_string());
    let yaml = text(&d.join("calib.yaml"));
    assert_props_equal_origins(&yaml_props(&yaml), &origins, |j| j.to_string());

    // apply with the report's corrections writes the same values.
    apply(d, "nominal.urdf", "r.json", "applied.urdf")
        .arg("--xacro-properties")
        .arg(d.join("applied.xacro"))
        .arg("--yaml")
        .arg(d.join("applied.yaml"))
        .assert()
        .success();
    assert_eq!(read(&d.join("applied.urdf")), read(&d.join("cal.urdf")));
    assert_eq!(
        xacro_props(&text(&d.join("applied.xacro"))),
        xacro_props(&xacro)
    );
    assert_eq!(
        yaml_props(&text(&d.join("applied.yaml"))),
        yaml_props(&yaml)
    );

    // The Markdown: the verdict, the error table, every changed parameter in mm/mrad.
    let md = text(&d.join("summary.md"));
    let report: serde_json::Value = serde_json::from_str(&text(&d.join("r.json"))).unwrap();
    assert!(md.contains("**Verdict:** usable: "), "{md}");
    assert!(md.contains("no warnings."), "{md}");
    let v = &report["validate"];
    let before = v["before"]["vs_measured"]["mean_m"].as_f64().unwrap() * 1e3;
    let after = v["after"]["vs_measured"]["mean_m"].as_f64().unwrap() * 1e3;
    assert!(
        md.contains(&format!("{before:.3} mm before, {after:.3} mm after")),
        "{md}"
    );
    assert!(md.contains("| poses | vs | before mean | before max | before std | after mean | after max | after std |"));
    let mut changed = 0;
    for p in report["parameters"].as_array().unwrap() {
        let (nom, est) = (
            p["nominal"].as_f64().unwrap(),
            p["estimate"].as_f64().unwrap(),
        );
        if !p["estimated"].as_bool().unwrap() || nom == est {
            continue;
        }
        changed += 1;
        let unit = if p["unit"] == "rad" { "mrad" } else { "mm" };
        let se = p["std_error"].as_f64().unwrap();
        let row = format!(
            "| {} | {unit} | {:.3} | {:.3} | {:.3} | {:.3} |",
            p["name"].as_str().unwrap(),
            nom * 1e3,
            est * 1e3,
            (est - nom) * 1e3,
            se * 1e3
        );
        assert!(md.contains(&row), "no row {row} in\n{md}");
    }
    assert!(changed >= 10, "{changed}");
    assert_eq!(md.matches("\n| ").count() - 2 - 4 - 2, changed, "{md}");
}

/// Runs `cmd`, expects exit 2 naming both flags, and nothing new in `d`.
fn refused(d: &Path, mut cmd: assert_cmd::Command, flags: (&str, &str)) {
    let before: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let a = cmd.assert().code(2);
    let err = stderr_of(&a);
    let what = format!("{} and {} name the same file", flags.0, flags.1);
    assert!(err.contains(&what), "want '{what}' in\n{err}");
    let after: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(before.len(), after.len(), "{err}");
}

#[test]
fn the_new_outputs_never_name_an_input_or_another_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    simulate_into(d);
    let mut c = calibrate_simulated(d);
    c.arg("--out").arg(d.join("a.urdf"));
    c.arg("--markdown").arg(d.join("identify.csv"));
    refused(d, c, ("--markdown", "--poses"));
    let mut c = calibrate_simulated(d);
    c.arg("--out").arg(d.join("a.urdf"));
    c.arg("--xacro-properties").arg(d.join("a.urdf"));
    refused(d, c, ("--xacro-properties", "--out"));
    let mut c = calibrate_simulated(d);
    c.arg("--out").arg(d.join("a.urdf"));
    c.arg("--markdown").arg(d.join("s.md"));
    c.arg("--yaml").arg(d.join("s.md"));
    refused(d, c, ("--yaml", "--markdown"));
    let mut c = calibrate_simulated(d);
    c.arg("--out").arg(d.join("a.urdf"));
    c.arg("--yaml").arg(d.join("nominal.urdf"));
    refused(d, c, ("--yaml", "--urdf"));
    let mut c = apply(d, "nominal.urdf", "truth.json", "a.urdf");
    c.arg("--yaml").arg(d.join("truth.json"));
    refused(d, c, ("--yaml", "--corrections"));
    let mut c = on_simulated("compare", d);
    c.arg("--markdown").arg(d.join("validate.csv"));
    refused(d, c, ("--markdown", "--validate"));
}

const TWO_JOINTS: &str = r#"<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="JOINT1" type="revolute">
    <parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="JOINT2" type="revolute">
    <parent link="b"/><child link="c"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
"#;

fn apply_two(d: &Path, names: (&str, &str)) -> assert_cmd::Command {
    let urdf = TWO_JOINTS
        .replace("JOINT1", names.0)
        .replace("JOINT2", names.1);
    std::fs::write(d.join("r.urdf"), urdf).unwrap();
    let corr = format!(
        r#"{{"origins": {{"{}": {{"xyz": [0.001, 0.002, 0.1]}}, "{}": {{"rpy": [0.01, -0.02, 0.03]}}}}}}"#,
        names.0, names.1
    );
    std::fs::write(d.join("c.json"), corr).unwrap();
    let mut c = apply(d, "r.urdf", "c.json", "out.urdf");
    c.arg("--xacro-properties")
        .arg(d.join("p.xacro"))
        .arg("--yaml")
        .arg(d.join("p.yaml"));
    c
}

#[test]
fn joint_names_become_xacro_identifiers_and_collisions_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // '-', '.', a leading digit: replaced, prefixed; the values round-trip.
    apply_two(d, ("arm-1.a", "2nd joint")).assert().success();
    let nominal = Urdf::from_file(&d.join("r.urdf")).unwrap();
    let out = Urdf::from_file(&d.join("out.urdf")).unwrap();
    let origins = changed_origins(&out, &nominal);
    assert_eq!(origins.len(), 2);
    let stem = |j: &str| match j {
        "arm-1.a" => "arm_1_a".to_string(),
        "2nd joint" => "j_2nd_joint".to_string(),
        _ => panic!("{j}"),
    };
    assert_props_equal_origins(&xacro_props(&text(&d.join("p.xacro"))), &origins, stem);
    assert_props_equal_origins(&yaml_props(&text(&d.join("p.yaml"))), &origins, stem);

    // Two joints that give one name: exit 2, both named, nothing written.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let a = apply_two(d, ("left-s1", "left_s1")).assert().code(2);
    let err = stderr_of(&a);
    assert!(
        err.contains("joints 'left-s1' and 'left_s1' both give the property names left_s1_xyz"),
        "{err}"
    );
    assert!(err.contains("hint: "), "{err}");
    for f in ["out.urdf", "p.xacro", "p.yaml"] {
        assert!(!d.join(f).exists(), "{f} written");
    }
}

/// Bar characters of indicatif's default style.
fn has_bar(s: &str) -> bool {
    s.contains('█') || s.contains('░')
}

fn compare_args(d: &Path) -> String {
    format!(
        "compare --urdf {0}/nominal.urdf --tip left_hand_link --poses {0}/identify.csv \
         --validate {0}/validate.csv",
        d.display()
    )
}

#[test]
fn no_progress_when_stderr_is_not_a_terminal_or_with_quiet() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    simulate_into(d);
    for quiet in [false, true] {
        let mut c = urdfcal();
        if quiet {
            c.arg("--quiet");
        }
        let a = c
            .args([
                "study",
                "--trials",
                "2",
                "--n-identify",
                "30",
                "--n-validate",
                "10",
            ])
            .assert()
            .success();
        let err = stderr_of(&a);
        assert!(!has_bar(&err) && !err.contains("trials 0s"), "{err}");
        let mut c = urdfcal();
        c.args(compare_args(d).split(' '));
        if quiet {
            c.arg("--quiet");
        }
        let err = stderr_of(&c.assert().success());
        assert!(!has_bar(&err) && !err.contains("/9 methods"), "{err}");
    }
    // On a terminal (a pseudo-terminal from util-linux's `script`) the bar is drawn,
    // and --quiet removes it.
    if std::process::Command::new("script")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("note: no `script`: the terminal half of the test is skipped");
        return;
    }
    let bin = assert_cmd::cargo::cargo_bin!("urdfcal");
    for quiet in [false, true] {
        let cmd = format!(
            "{} {}{} > /dev/null",
            bin.display(),
            if quiet { "--quiet " } else { "" },
            compare_args(d)
        );
        let out = std::process::Command::new("script")
            .args(["-qec", &cmd, "/dev/null"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        let tty = String::from_utf8_lossy(&out.stdout);
        assert_eq!(has_bar(&tty), !quiet, "quiet {quiet}: {tty}");
    }
}
