//! `urdfcal demo`: the paper's study in one command, and its `commands.sh`.

use crate::helpers::*;
use std::collections::BTreeMap;
use std::path::Path;

const METHODS: [&str; 9] = [
    "kf (paper settings)",
    "kf (paper-table4 units)",
    "kf (statistical, default)",
    "lsq",
    "axis+kf (paper: regression, paper kf)",
    "axis+kf (tls, statistical kf)",
    "lm",
    "lm + sweeps",
    "ekf",
];

/// The demo table's rows: name -> the numbers printed after it.
fn table(out: &str) -> BTreeMap<String, Vec<String>> {
    let mut rows = BTreeMap::new();
    for line in out.lines() {
        // Columns are separated by at least two spaces.
        let fields: Vec<&str> = line
            .split("  ")
            .map(str::trim)
            .filter(|f| !f.is_empty())
            .collect();
        if fields.len() > 1 && fields[1..].iter().all(|n| n.parse::<f64>().is_ok()) {
            let nums = fields[1..].iter().map(|n| n.to_string()).collect();
            rows.insert(fields[0].to_string(), nums);
        }
    }
    rows
}

#[test]
fn demo_prints_every_method_and_its_commands_reproduce_it() {
    let dir = tempfile::tempdir().unwrap();
    let a = urdfcal()
        .args(["demo", "--seed", "0", "--out"])
        .arg(dir.path())
        .assert()
        .success();
    let out = stdout_of(&a);
    let rows = table(&out);
    for m in METHODS
        .iter()
        .chain(&["nominal (before)", "paper Table 4, after"])
    {
        assert!(rows.contains_key(*m), "row '{m}' missing:\n{out}");
    }
    let floor = rows
        .iter()
        .find(|(k, _)| k.starts_with("noise floor"))
        .expect("noise floor row")
        .1;
    assert_eq!(floor[0], "1.596");
    let bound = rows
        .iter()
        .find(|(k, _)| k.starts_with("estimation bound"))
        .expect("bound row")
        .1;
    let b: f64 = bound[0].parse().unwrap();
    assert!(b > 1.596 && b < 1.7, "{out}");
    // The files.
    let files = files_in(dir.path());
    for f in [
        "nominal.urdf",
        "actual.urdf",
        "truth.json",
        "identify.csv",
        "validate.csv",
        "sweeps.csv",
        "errors.svg",
        "kf_history.svg",
        "commands.sh",
        "lsq.urdf",
        "lsq.json",
    ] {
        assert!(files.contains(&f.to_string()), "{f} missing: {files:?}");
    }
    assert_eq!(
        files.iter().filter(|f| f.ends_with(".json")).count(),
        METHODS.len() + 1
    );
    // commands.sh: a comment naming the method, `calibrate`, `validate`.
    let script = text(&dir.path().join("commands.sh"));
    let lines: Vec<&str> = script.lines().collect();
    let mut checked = 0;
    for (i, l) in lines.iter().enumerate() {
        let Some(name) = l.strip_prefix("# ") else {
            continue;
        };
        if !METHODS.contains(&name) {
            continue;
        }
        let (cal, val) = (lines[i + 1], lines[i + 2]);
        assert!(
            cal.starts_with("urdfcal calibrate ") && val.starts_with("urdfcal validate "),
            "{cal}\n{val}"
        );
        run_line(cal, dir.path());
        let v = stdout_of(&run_line(val, dir.path()));
        // validate prints "vs measurements mean max std rms" and "vs truth ...".
        let got = |what: &str| -> Vec<String> {
            let l = v
                .lines()
                .find(|l| l.starts_with(what))
                .unwrap_or_else(|| panic!("{v}"));
            l[what.len()..]
                .split_whitespace()
                .map(str::to_string)
                .collect()
        };
        let (meas, truth) = (got("vs measurements"), got("vs truth"));
        let demo = &rows[name];
        assert_eq!(
            &meas[..3],
            &demo[..3],
            "{name}: mean, max, std vs measurements"
        );
        assert_eq!(&truth[..2], &demo[3..5], "{name}: mean, max vs truth");
        checked += 1;
    }
    assert_eq!(checked, METHODS.len());
}

/// Runs one line of commands.sh with the built binary in place of `urdfcal`; a line
/// ending in `|| [ $? -eq 3 ]` (a fit `calibrate` refuses, written with --force) must
/// exit 3.
fn run_line(line: &str, cwd: &Path) -> assert_cmd::assert::Assert {
    let (line, refused) = match line.strip_suffix(" || [ $? -eq 3 ]") {
        Some(l) => (l, true),
        None => (line, false),
    };
    let args: Vec<&str> = line.split_whitespace().skip(1).collect();
    let a = urdfcal().current_dir(cwd).args(&args).assert();
    if refused {
        assert!(args.contains(&"--force"), "{line}");
        a.code(3)
            .stderr(predicates::str::contains("--force: wrote"))
    } else {
        a.success()
    }
}

#[test]
fn commands_sh_runs_as_a_script() {
    // The whole script with `urdfcal` on PATH: every command succeeds.
    let dir = tempfile::tempdir().unwrap();
    urdfcal()
        .args([
            "demo",
            "--seed",
            "3",
            "--n-identify",
            "40",
            "--n-validate",
            "40",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let bin = Path::new(env!("CARGO_BIN_EXE_urdfcal"))
        .parent()
        .unwrap()
        .to_path_buf();
    let path = std::env::join_paths(std::iter::once(bin).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .unwrap();
    let st = std::process::Command::new("sh")
        .arg(dir.path().join("commands.sh"))
        .env("PATH", path)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let out = String::from_utf8_lossy(&st.stdout);
    let validations = out.lines().filter(|l| l.starts_with("vs measurements"));
    assert_eq!(validations.count(), METHODS.len(), "{out}");
}
