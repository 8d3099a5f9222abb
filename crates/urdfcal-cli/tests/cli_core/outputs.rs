//! No output over an input: every command refuses an output path that names one of its
//! inputs or another output (through `..`, symbolic and hard links too); `--in-place`
//! follows symbolic links and never overwrites a backup; `calibrate` writes its URDF
//! and its report together or not at all; counts below 1 are refused before anything
//! is written.

use super::helpers::*;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Every file under `dir` (recursively, following no links) with its bytes, sorted:
/// what must be byte-identical after a refused run.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let meta = std::fs::symlink_metadata(&p).unwrap();
            if meta.is_dir() {
                stack.push(p);
            } else if meta.is_file() {
                let bytes = read(&p);
                out.push((p, bytes));
            } else {
                // A symbolic link: its target as its content.
                let target = std::fs::read_link(&p).unwrap();
                out.push((p, target.into_os_string().into_encoded_bytes()));
            }
        }
    }
    out.sort();
    out
}

/// A simulated data set in `d`: nominal.urdf, identify.csv, validate.csv, sweeps.csv,
/// truth.json, and r.json (a calibrate report).
fn data_set(d: &Path) {
    urdfcal()
        .arg("simulate")
        .arg("--out")
        .arg(d)
        .args(["--n-identify", "30", "--n-validate", "10"])
        .assert()
        .success();
    urdfcal()
        .args(robot(d))
        .args(["--poses"])
        .arg(d.join("identify.csv"))
        .arg("--report")
        .arg(d.join("r.json"))
        .arg("--out")
        .arg(d.join("first.urdf"))
        .assert()
        .success();
    std::fs::remove_file(d.join("first.urdf")).unwrap();
}

/// `calibrate` of the simulated robot: `--urdf`, `--tip`, `--tool`.
fn robot(d: &Path) -> Vec<OsString> {
    vec![
        "calibrate".into(),
        "--urdf".into(),
        d.join("nominal.urdf").into(),
        "--tip".into(),
        "left_wrist".into(),
        "--tool".into(),
        "0.003,0.004,0.162".into(),
    ]
}

fn os(args: &[&str], d: &Path) -> Vec<OsString> {
    // Words naming a file of the data set become its path.
    args.iter()
        .map(|a| {
            if a.contains('.') && !a.starts_with('-') && !a.contains(',') {
                d.join(a).into_os_string()
            } else {
                OsString::from(a)
            }
        })
        .collect()
}

/// Runs `args` (file names relative to `d`), expects exit 2 with both flags named and a
/// hint, and every file under `d` unchanged (nothing written, nothing removed).
fn refused(d: &Path, args: &[OsString], flags: (&str, &str)) {
    let before = snapshot(d);
    let a = urdfcal().args(args).assert().code(2);
    let err = stderr_of(&a);
    let what = format!("{} and {} name the same file", flags.0, flags.1);
    assert!(err.contains(&what), "{args:?}: want '{what}' in\n{err}");
    assert!(err.contains("\nhint: "), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(
        snapshot(d) == before,
        "{args:?}: the files under the folder changed"
    );
}

#[test]
fn every_output_over_an_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    data_set(d);
    copy_into(d, &baxter_urdf(), "baxter.urdf");
    std::fs::write(
        d.join("q.csv"),
        "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2\n0,0,0,0,0,0,0\n",
    )
    .unwrap();
    std::fs::write(
        d.join("c.json"),
        r#"{"origins": {"left_s1": {"xyz": [0.07, 0, 0.27]}}}"#,
    )
    .unwrap();

    // fk: --joints, --urdf vs --out.
    let fk = |out: &str| {
        os(
            &[
                "fk",
                "--urdf",
                "baxter.urdf",
                "--joints",
                "q.csv",
                "--out",
                out,
            ],
            d,
        )
    };
    refused(d, &fk("q.csv"), ("--out", "--joints"));
    refused(d, &fk("baxter.urdf"), ("--out", "--urdf"));

    // apply: --urdf, --corrections vs --out; --in-place allows --urdf only.
    let apply = |out: &str, in_place: bool| {
        let mut v = os(
            &[
                "apply",
                "--urdf",
                "baxter.urdf",
                "--corrections",
                "c.json",
                "--out",
                out,
            ],
            d,
        );
        if in_place {
            v.push("--in-place".into());
        }
        v
    };
    refused(d, &apply("c.json", false), ("--out", "--corrections"));
    refused(d, &apply("c.json", true), ("--out", "--corrections"));
    refused(d, &apply("baxter.urdf", false), ("--out", "--urdf"));

    // calibrate: --urdf, --poses, --sweeps, --validate vs --out, --report; --report vs --out.
    let calibrate = |out: &str, report: &str, in_place: bool| {
        let mut v = robot(d);
        v.extend(os(
            &[
                "--poses",
                "identify.csv",
                "--sweeps",
                "sweeps.csv",
                "--validate",
                "validate.csv",
                "--out",
                out,
                "--report",
                report,
            ],
            d,
        ));
        if in_place {
            v.push("--in-place".into());
        }
        v
    };
    for (file, flag) in [
        ("identify.csv", "--poses"),
        ("sweeps.csv", "--sweeps"),
        ("validate.csv", "--validate"),
        ("nominal.urdf", "--urdf"),
    ] {
        refused(d, &calibrate(file, "new.json", false), ("--out", flag));
        refused(d, &calibrate("new.urdf", file, false), ("--report", flag));
        // --in-place lets --out be the URDF, nothing else.
        refused(
            d,
            &calibrate("nominal.urdf", file, true),
            ("--report", flag),
        );
        if flag != "--urdf" {
            refused(d, &calibrate(file, "new.json", true), ("--out", flag));
        }
    }
    refused(
        d,
        &calibrate("new.urdf", "new.urdf", false),
        ("--report", "--out"),
    );
    refused(
        d,
        &calibrate("r.json", "r.json", false),
        ("--report", "--out"),
    );

    // validate: --urdf, --report, --poses vs --out.
    let validate = |out: &str| {
        let mut v = robot(d);
        v[0] = "validate".into();
        v.extend(os(
            &[
                "--report",
                "r.json",
                "--poses",
                "validate.csv",
                "--out",
                out,
            ],
            d,
        ));
        // --tool and --report together are refused: keep only the report's tool.
        let k = v.iter().position(|a| a == "--tool").unwrap();
        v.drain(k..k + 2);
        v
    };
    refused(d, &validate("validate.csv"), ("--out", "--poses"));
    refused(d, &validate("r.json"), ("--out", "--report"));
    refused(d, &validate("nominal.urdf"), ("--out", "--urdf"));

    // The valid runs next to the refused ones work, and write only what they name.
    let a = urdfcal().args(validate("errors.csv")).assert().success();
    assert!(stdout_of(&a).contains("vs measurements"));
    assert!(d.join("errors.csv").exists());
    urdfcal()
        .args(calibrate("new.urdf", "new.json", false))
        .assert()
        .success();
    assert!(d.join("new.urdf").exists() && d.join("new.json").exists());
}

#[test]
fn the_same_file_through_dotdot_and_links_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    data_set(d);
    std::fs::create_dir(d.join("sub")).unwrap();
    let poses = d.join("identify.csv");

    let cal = |report: &Path| {
        let mut v = robot(d);
        v.extend(os(&["--poses", "identify.csv", "--out", "new.urdf"], d));
        v.push("--report".into());
        v.push(report.into());
        v
    };
    // Through `..`.
    refused(
        d,
        &cal(&d.join("sub/../identify.csv")),
        ("--report", "--poses"),
    );
    // Through a hard link: another name, the same inode.
    let hard = d.join("sub/hard.csv");
    std::fs::hard_link(&poses, &hard).unwrap();
    refused(d, &cal(&hard), ("--report", "--poses"));
    // fk too.
    let fk = |joints: &Path, out: &Path| -> Vec<OsString> {
        vec![
            "fk".into(),
            "--urdf".into(),
            d.join("nominal.urdf").into(),
            "--tip".into(),
            "left_wrist".into(),
            "--joints".into(),
            joints.into(),
            "--out".into(),
            out.into(),
        ]
    };
    refused(d, &fk(&poses, &hard), ("--out", "--joints"));
    refused(d, &fk(&hard, &poses), ("--out", "--joints"));
    // Two outputs through a hard link of an existing file.
    std::fs::write(d.join("old.urdf"), "old").unwrap();
    std::fs::hard_link(d.join("old.urdf"), d.join("sub/old.json")).unwrap();
    let mut v = robot(d);
    v.extend(os(&["--poses", "identify.csv", "--out", "old.urdf"], d));
    v.extend(["--report".into(), d.join("sub/old.json").into()]);
    refused(d, &v, ("--report", "--out"));
    // Two outputs spelt differently that do not exist yet.
    let mut v = robot(d);
    v.extend(os(&["--poses", "identify.csv", "--out", "x.urdf"], d));
    v.extend(["--report".into(), d.join("sub/../x.urdf").into()]);
    refused(d, &v, ("--report", "--out"));

    #[cfg(unix)]
    {
        // Through a symbolic link (and a link to a link).
        let link = d.join("sub/link.csv");
        std::os::unix::fs::symlink(&poses, &link).unwrap();
        let link2 = d.join("link2.csv");
        std::os::unix::fs::symlink("sub/link.csv", &link2).unwrap();
        refused(d, &cal(&link), ("--report", "--poses"));
        refused(d, &cal(&link2), ("--report", "--poses"));
        refused(d, &fk(&link, &poses), ("--out", "--joints"));
        // A link to the URDF is the URDF: without --in-place, refused.
        let ulink = d.join("u.urdf");
        std::os::unix::fs::symlink("nominal.urdf", &ulink).unwrap();
        let mut v = robot(d);
        v.extend(os(&["--poses", "identify.csv", "--out", "u.urdf"], d));
        refused(d, &v, ("--out", "--urdf"));
    }
}

fn apply_in_place(urdf: &Path, corrections: &Path, out: &Path) -> assert_cmd::assert::Assert {
    urdfcal()
        .args(["apply", "--in-place", "--urdf"])
        .arg(urdf)
        .arg("--corrections")
        .arg(corrections)
        .arg("--out")
        .arg(out)
        .assert()
}

fn corrections(d: &Path, name: &str, x: f64) -> PathBuf {
    let p = d.join(name);
    std::fs::write(
        &p,
        format!(r#"{{"origins": {{"left_s1": {{"xyz": [{x}, 0, 0.27]}}}}}}"#),
    )
    .unwrap();
    p
}

#[test]
fn in_place_never_overwrites_a_backup() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let f = copy_into(d, &baxter_urdf(), "baxter.urdf");
    let original = read(&f);
    let c1 = corrections(d, "c1.json", 0.07);
    let c2 = corrections(d, "c2.json", 0.08);
    let c3 = corrections(d, "c3.json", 0.09);

    let a = apply_in_place(&f, &c1, &f).success();
    assert!(
        stderr_of(&a).contains("baxter.urdf.bak"),
        "{}",
        stderr_of(&a)
    );
    let first = read(&f);
    assert_ne!(first, original);
    assert_eq!(read(&d.join("baxter.urdf.bak")), original);

    let a = apply_in_place(&f, &c2, &f).success();
    assert!(
        stderr_of(&a).contains("baxter.urdf.bak.1"),
        "{}",
        stderr_of(&a)
    );
    let second = read(&f);
    assert_ne!(second, first);
    assert_eq!(read(&d.join("baxter.urdf.bak")), original, "original kept");
    assert_eq!(
        read(&d.join("baxter.urdf.bak.1")),
        first,
        "first output kept"
    );

    apply_in_place(&f, &c3, &f).success();
    assert_eq!(read(&d.join("baxter.urdf.bak")), original);
    assert_eq!(read(&d.join("baxter.urdf.bak.1")), first);
    assert_eq!(read(&d.join("baxter.urdf.bak.2")), second);
    assert_eq!(
        files_in(d),
        [
            "baxter.urdf",
            "baxter.urdf.bak",
            "baxter.urdf.bak.1",
            "baxter.urdf.bak.2",
            "c1.json",
            "c2.json",
            "c3.json"
        ],
        "no temporary files left"
    );
}

#[test]
fn calibrate_in_place_twice_keeps_the_original_and_the_first_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    data_set(d);
    let f = d.join("nominal.urdf");
    let original = read(&f);
    let run = || {
        let mut v = robot(d);
        v.extend(os(
            &[
                "--poses",
                "identify.csv",
                "--out",
                "nominal.urdf",
                "--in-place",
            ],
            d,
        ));
        urdfcal().args(&v).assert().success();
    };
    run();
    let first = read(&f);
    assert_ne!(first, original);
    run();
    assert_eq!(read(&d.join("nominal.urdf.bak")), original);
    assert_eq!(read(&d.join("nominal.urdf.bak.1")), first);
    assert!(!d.join("nominal.urdf.bak.2").exists());
    assert!(
        files_in(d).iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        files_in(d)
    );
}

#[cfg(unix)]
#[test]
fn in_place_follows_a_symbolic_link() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("real")).unwrap();
    let target = copy_into(&d.join("real"), &baxter_urdf(), "baxter.urdf");
    let original = read(&target);
    let link = d.join("link.urdf");
    std::os::unix::fs::symlink("real/baxter.urdf", &link).unwrap();
    let c = corrections(d, "c.json", 0.07);
    let expected = d.join("expected.urdf");
    urdfcal()
        .args(["apply", "--urdf"])
        .arg(&target)
        .arg("--corrections")
        .arg(&c)
        .arg("--out")
        .arg(&expected)
        .assert()
        .success();

    apply_in_place(&link, &c, &link).success();
    let meta = std::fs::symlink_metadata(&link).unwrap();
    assert!(meta.file_type().is_symlink(), "the link is still a link");
    assert_eq!(
        std::fs::read_link(&link).unwrap(),
        Path::new("real/baxter.urdf")
    );
    assert_eq!(read(&target), read(&expected), "the target is edited");
    assert_eq!(read(&d.join("real/baxter.urdf.bak")), original);
    assert_eq!(
        files_in(d),
        ["c.json", "expected.urdf", "link.urdf", "real"]
    );
    assert_eq!(
        files_in(&d.join("real")),
        ["baxter.urdf", "baxter.urdf.bak"]
    );

    // The URDF given by its real name, --out through the link: the same.
    let c2 = corrections(d, "c2.json", 0.08);
    apply_in_place(&target, &c2, &link).success();
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(read(&d.join("real/baxter.urdf.bak")), original);
    assert_eq!(read(&d.join("real/baxter.urdf.bak.1")), read(&expected));
}

#[test]
fn calibrate_writes_the_urdf_and_the_report_or_neither() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    data_set(d);
    std::fs::write(d.join("out.urdf"), "old urdf").unwrap();
    std::fs::create_dir(d.join("folder.json")).unwrap();
    let run = |out: &str, report: &str, in_place: bool| {
        let mut v = robot(d);
        v.extend(os(&["--poses", "identify.csv", "--out", out], d));
        v.push("--report".into());
        v.push(d.join(report).into());
        if in_place {
            v.push("--in-place".into());
        }
        urdfcal().args(&v).assert()
    };
    for report in ["no/such/dir/r.json", "folder.json"] {
        for (out, in_place) in [("out.urdf", false), ("nominal.urdf", true)] {
            let before = snapshot(d);
            let a = run(out, report, in_place).code(2);
            let err = stderr_of(&a);
            assert!(err.contains("cannot write"), "{err}");
            assert!(err.contains(report), "{err}");
            assert!(
                snapshot(d) == before,
                "{report}, {out}: a file changed, or a temporary file or backup was left"
            );
        }
    }
    assert_eq!(read(&d.join("out.urdf")), b"old urdf");
    // Both written when both can be.
    run("out.urdf", "new.json", false).success();
    assert!(text(&d.join("out.urdf")).contains("<robot"));
    assert!(text(&d.join("new.json")).contains("\"parameters\""));
}

#[test]
fn counts_below_one_are_refused_before_any_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: &[(&str, &str)] = &[
        ("demo", "--n-identify"),
        ("demo", "--n-validate"),
        ("demo", "--trials"),
        ("simulate", "--n-identify"),
        ("simulate", "--n-validate"),
        ("study", "--n-identify"),
        ("study", "--n-validate"),
        ("study", "--trials"),
    ];
    for (cmd, flag) in cases {
        let out = d.join(format!("{cmd}{flag}"));
        let mut c = urdfcal();
        c.args([cmd, flag, "0"]);
        if *cmd != "study" {
            c.arg("--out").arg(&out);
        } else if *flag != "--trials" {
            c.args(["--trials", "2"]);
        }
        let a = c.assert().code(2);
        let err = stderr_of(&a);
        assert!(
            err.contains(&format!("{flag} must be at least 1")),
            "{cmd} {flag} 0: {err}"
        );
        assert!(!err.contains("panicked"), "{cmd} {flag} 0: {err}");
        assert!(!out.exists(), "{cmd} {flag} 0: {} created", out.display());
    }
    assert!(files_in(d).is_empty(), "{:?}", files_in(d));
}
