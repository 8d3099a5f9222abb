//! The catalogue's cases, one table per command (files: see `fixture.rs`).

use super::{case, Case};

pub fn fk() -> Vec<Case> {
    vec![
        case("fk on good joints", "fk {R} --joints joints.csv", 0, &[]).stdout(&["x,y,z"]),
        case(
            "a joint value of 1e5 rad",
            "fk --joints bigjoints.csv",
            2,
            &[
                "bigjoints.csv:2",
                "left_w2",
                "100000",
                "plausibility limit of ±10000",
                "--joints",
            ],
        ),
        case(
            "a 1 MB cell is not echoed whole",
            "fk --joints longcell.csv",
            2,
            &["longcell.csv:2", "left_e1", "(1000000 characters)"],
        )
        .max_stderr(500),
        case(
            "20,000 ignored columns: the note is short",
            "fk --joints manycols.csv",
            0,
            &["ignoring column(s) extra_column_0", "... and 19990 more"],
        )
        .max_stderr(1000),
        case(
            "--tool of 1e308 m",
            "fk --joints joints.csv --tool 1e308,0,0",
            2,
            &["--tool", "1e308", "plausibility limit of 100 m"],
        ),
        case(
            "a NaN cell (already right)",
            "fk --joints nan.csv",
            2,
            &["nan.csv:2", "left_e0", "'NaN' is not a finite number"],
        ),
        case(
            "a column given twice (already right)",
            "fk --joints dupcol.csv",
            2,
            &["dupcol.csv", "left_e0"],
        ),
        case(
            "a missing joint column (already right)",
            "fk --joints nocol.csv",
            2,
            &["nocol.csv", "missing column", "left_e0"],
        ),
        case(
            "--out over --urdf",
            "fk {R} --joints joints.csv --out nominal.urdf",
            2,
            &["--out", "--urdf", "same file"],
        ),
        case(
            "a URDF origin of 1e15 m",
            "fk --urdf far.urdf --tip left_wrist --joints joints.csv",
            2,
            &["far.urdf:", "1e15", "plausibility limit of 100 m"],
        ),
    ]
}

pub fn apply() -> Vec<Case> {
    let u = "apply --urdf nominal.urdf --out out.urdf --corrections";
    let c = |name, file: &str, code, words: &[&'static str]| {
        case(name, &format!("{u} {file}"), code, words)
    };
    vec![
        c(
            "good corrections with a BOM",
            "c_bom.json",
            0,
            &["wrote out.urdf"],
        ),
        c(
            "xyz of 1e308 m: no 309-digit decimals",
            "c_far.json",
            2,
            &[
                "c_far.json",
                "left_s1",
                "1e308",
                "plausibility limit of 100 m",
            ],
        ),
        c(
            "rpy of 1e300 rad",
            "c_rpy.json",
            2,
            &[
                "c_rpy.json",
                "rpy",
                "1e300",
                "plausibility limit of 10000 rad",
            ],
        ),
        c(
            "a 4-number xyz",
            "c_four.json",
            2,
            &["c_four.json:1:", "expected 3 numbers", "got 4 values"],
        ),
        c(
            "a truncated file",
            "c_trunc.json",
            2,
            &["c_trunc.json:1:", "unexpected end of file", "truncated"],
        ),
        c(
            "a duplicate key",
            "c_dup.json",
            2,
            &["c_dup.json:1:", "duplicate key 'left_s1'"],
        ),
        c(
            "a calibrate report as corrections",
            "r.json",
            0,
            &["wrote out.urdf"],
        ),
        case(
            "a URDF origin of 1e15 m",
            "apply --urdf far.urdf --corrections c_bom.json --out out.urdf",
            2,
            &["far.urdf:", "1e15"],
        ),
        case(
            "--out over --corrections",
            "apply --urdf nominal.urdf --corrections c_bom.json --out c_bom.json",
            2,
            &["--out", "--corrections"],
        ),
        case(
            "--out over --urdf without --in-place",
            "apply --urdf nominal.urdf --corrections c_bom.json --out nominal.urdf",
            2,
            &["--in-place"],
        ),
    ]
}

pub fn calibrate() -> Vec<Case> {
    let mut v = Vec::new();
    for (m, name) in [
        ("kf", "kf on 150 identical poses"),
        ("lsq", "lsq on 150 identical poses"),
        ("lm", "lm on 150 identical poses"),
        ("ekf", "ekf on 150 identical poses"),
    ] {
        v.push(case(
            name,
            &format!("calibrate {{R}} --poses same.csv --method {m} --out o.urdf"),
            2,
            &[
                "same.csv",
                "150 poses",
                "determine only 3",
                "measure more poses",
            ],
        ));
    }
    for (m, name) in [
        ("kf", "kf with sigma 0 in the file"),
        ("lsq", "lsq with sigma 0 in the file"),
        ("lm", "lm with sigma 0 in the file"),
        ("ekf", "ekf with sigma 0 in the file"),
    ] {
        v.push(
            case(
                name,
                &format!("calibrate {{R}} --poses sig0.csv --method {m} --out o.urdf"),
                0,
                &["wrote o.urdf"],
            )
            .not(&["inf"]),
        );
    }
    v.extend([
        case(
            "--sigma-mm 0 is noise-free",
            "calibrate {R} --poses identify.csv --method lm --sigma-mm 0 --out o.urdf",
            0,
            &["wrote o.urdf"],
        ),
        case(
            "sigma 0 claimed for noisy data: refused as not usable",
            "calibrate {R} --poses sig0noisy.csv --method lm --out o.urdf",
            3,
            &["not usable", "the wrong σ", "nothing was written"],
        ),
        case(
            "a position in millimetres: the hint names the flag",
            "calibrate {R} --poses xmm.csv --out o.urdf",
            2,
            &["xmm.csv:3", "millimetres", "hint:", "(in the file of --poses)"],
        ),
        case(
            "a joint value in degrees in --validate: the hint names the flag",
            "calibrate {R} --poses identify.csv --validate qdeg.csv --out o.urdf",
            2,
            &["qdeg.csv:4", "--angles deg", "(in the file of --validate)"],
        ),
        case(
            "a negative sigma in the file",
            "calibrate {R} --poses negsig.csv --method lm --out o.urdf",
            2,
            &["negsig.csv:3", "sigma", "-0.001"],
        ),
        case(
            "--sigma-mm beyond 1 m",
            "calibrate {R} --poses identify.csv --sigma-mm 2000 --out o.urdf",
            2,
            &["--sigma-mm", "2000", "plausibility limit of 1000 mm"],
        ),
        case(
            "--sigma-mm -1 reaches the check",
            "calibrate {R} --poses identify.csv --sigma-mm -1 --out o.urdf",
            2,
            &["--sigma-mm must be a non-negative number, got -1"],
        ),
        case(
            "--kf-r 0 gets a hint about --kf-r",
            "calibrate {R} --poses identify.csv --method kf --kf-r 0 --out o.urdf",
            2,
            &["--kf-r must be positive", "hint: --kf-r is the filter's R"],
        ),
        case(
            "--robust with kf",
            "calibrate {R} --poses identify.csv --method kf --robust huber:2 --out o.urdf",
            2,
            &["--robust does not apply to --method kf", "lm"],
        ),
        case(
            "--kf-q with lm",
            "calibrate {R} --poses identify.csv --method lm --kf-q 1e-6 --out o.urdf",
            2,
            &["--kf-q does not apply to --method lm", "kf, axis+kf"],
        ),
        case(
            "--ekf-passes with lm",
            "calibrate {R} --poses identify.csv --method lm --ekf-passes 3 --out o.urdf",
            2,
            &["--ekf-passes does not apply to --method lm", "ekf"],
        ),
        case(
            "--params with kf",
            "calibrate {R} --poses identify.csv --method kf --params positions --out o.urdf",
            2,
            &["--params does not apply to --method kf"],
        ),
        case(
            "a joint value of 1e308 rad",
            "calibrate {R} --poses bigq.csv --method lm --out o.urdf",
            2,
            &["bigq.csv:4", "left_s1", "1e308", "--poses"],
        ),
        case(
            "a sweep joint value of 12345.6 rad",
            "calibrate {R} --sweeps bigsweep.csv --method axis --out o.urdf",
            2,
            &["bigsweep.csv:3", "12345.6", "--sweeps"],
        ),
        case(
            "a URDF origin of 1e15 m",
            "calibrate --urdf far.urdf --tip left_wrist --poses identify.csv --out o.urdf",
            2,
            &["far.urdf:", "1e15"],
        ),
        case(
            "--tool of 1e308 m",
            "calibrate --urdf nominal.urdf --tip left_wrist --tool 1e308,0,0 --poses identify.csv --out o.urdf",
            2,
            &["--tool", "plausibility limit"],
        ),
        case(
            "--report over --poses",
            "calibrate {R} --poses identify.csv --method lm --report identify.csv --out o.urdf",
            2,
            &["--report", "--poses"],
        ),
        case(
            "--report over --out",
            "calibrate {R} --poses identify.csv --method lm --report o.urdf --out o.urdf",
            2,
            &["--report", "--out"],
        ),
        case(
            "--out over --validate",
            "calibrate {R} --poses identify.csv --method lm --validate validate.csv --out validate.csv",
            2,
            &["--out", "--validate"],
        ),
        case(
            "--html beside the outputs: written, the inputs untouched",
            "calibrate {R} --poses identify.csv --validate validate.csv --method lm --out o.urdf --html r.html",
            0,
            &["wrote o.urdf"],
        ),
        case(
            "--html over --poses",
            "calibrate {R} --poses identify.csv --method lm --html identify.csv --out o.urdf",
            2,
            &["--html and --poses name the same file", "refusing to overwrite"],
        ),
        case(
            "--html over --out",
            "calibrate {R} --poses identify.csv --method lm --html o.urdf --out o.urdf",
            2,
            &["--html and --out name the same file"],
        ),
        case(
            "--html in a folder that does not exist: nothing written, not even the URDF",
            "calibrate {R} --poses identify.csv --method lm --out o.urdf --html nodir/r.html",
            2,
            &["nodir/r.html", "cannot write"],
        ),
    ]);
    v
}

/// Joint compliance (`--params ...,compliance`, `--payload`, `--gravity`,
/// `--compliance-out`) given wrong.
pub fn calibrate_compliance() -> Vec<Case> {
    let c = "calibrate {R} --poses identify.csv --out o.urdf";
    let cp = "calibrate {R} --poses identify.csv --out o.urdf --params positions,compliance";
    vec![
        case(
            "the compliance group with kf",
            &format!("{c} --method kf --params positions,compliance"),
            2,
            &["--params", "--method kf", "lm, ekf"],
        ),
        case(
            "--payload with kf",
            &format!("{c} --method kf --payload 2"),
            2,
            &["--payload", "--method kf", "lm, ekf"],
        ),
        case(
            "a negative payload",
            &format!("{cp} --payload=-1"),
            2,
            &["--payload", "not a mass in kg"],
        ),
        case(
            "an absurd payload",
            &format!("{cp} --payload 5000"),
            2,
            &["5000 kg", "not a plausible payload", "kilograms"],
        ),
        case(
            "a payload without the compliance group",
            &format!("{c} --payload 2"),
            2,
            &["--payload", "compliance", "--params"],
        ),
        case(
            "the payload group without compliance",
            &format!("{c} --params positions,payload"),
            2,
            &["'payload' needs 'compliance'"],
        ),
        case(
            "zero gravity",
            &format!("{cp} --gravity 0,0,0"),
            2,
            &["--gravity", "plausible gravity"],
        ),
        case(
            "--compliance-out over --poses",
            &format!("{cp} --compliance-out identify.csv"),
            2,
            &["--compliance-out", "--poses"],
        ),
        case(
            "a misspelt group",
            &format!("{c} --params positions,complaince"),
            2,
            &["complaince", "compliance, payload"],
        ),
    ]
}

/// `--compliance FILE` of fk and validate given a file without compliances.
pub fn apply_compliance() -> Vec<Case> {
    vec![
        case(
            "validate --compliance with a report without compliances",
            "validate {R} --poses validate.csv --compliance r.json",
            2,
            &["r.json", "no compliances"],
        ),
        case(
            "fk --compliance with a CSV",
            "fk {R} --joints joints.csv --compliance joints.csv",
            2,
            &["joints.csv"],
        ),
        case(
            "fk --compliance over --out",
            "fk {R} --joints joints.csv --compliance r.json --out r.json",
            2,
            &["--out", "--compliance"],
        ),
    ]
}

pub fn validate() -> Vec<Case> {
    let v = "validate {R} --poses validate.csv";
    let rv = "validate --urdf nominal.urdf --tip left_wrist --poses validate.csv --report";
    vec![
        case("the nominal model", v, 0, &[]).stdout(&["validate.csv"]),
        case(
            "sigma 0 in the file",
            "validate {R} --poses vsig0.csv",
            0,
            &[],
        ),
        case("a report with a BOM", &format!("{rv} r_bom.json"), 0, &[]),
        case(
            "a truncated report",
            &format!("{rv} r_trunc.json"),
            2,
            &["r_trunc.json:", "truncated"],
        ),
        case(
            "a report with a duplicate key",
            &format!("{rv} r_dup.json"),
            2,
            &["r_dup.json:", "duplicate key 'method'"],
        ),
        case(
            "--out over --poses",
            &format!("{v} --out validate.csv"),
            2,
            &["--out", "--poses"],
        ),
        case(
            "--out over --report",
            &format!("{rv} r.json --out r.json"),
            2,
            &["--out", "--report"],
        ),
        case(
            "a joint value of 1e308 rad",
            "validate {R} --poses bigq.csv",
            2,
            &["bigq.csv:4", "1e308", "--poses"],
        ),
    ]
}

pub fn compare() -> Vec<Case> {
    vec![
        case(
            "sigma 0 in both files: every method works",
            "compare {R} --poses sig0.csv --validate vsig0.csv --sweeps sweeps.csv",
            0,
            &[],
        )
        .stdout(&["lm", "noise floor"])
        .not(&["failed"]),
        case(
            "--sigma-mm 0",
            "compare {R} --poses identify.csv --validate validate.csv --sigma-mm 0",
            0,
            &[],
        ),
        case(
            "every method failed exits 2",
            "compare {R} --poses same.csv --validate validate.csv",
            2,
            &["every method failed"],
        ),
        case(
            "--sigma-mm beyond 1 m",
            "compare {R} --poses identify.csv --validate validate.csv --sigma-mm 1e308",
            2,
            &["--sigma-mm", "1e308", "plausibility limit"],
        ),
        case(
            "--truth: a missing file",
            "compare {R} --poses identify.csv --validate validate.csv --truth nothere.json",
            2,
            &["nothere.json"],
        ),
        case(
            "--html over --validate",
            "compare {R} --poses identify.csv --validate validate.csv --html validate.csv",
            2,
            &["--html and --validate name the same file"],
        ),
        case(
            "--html and --markdown the same file",
            "compare {R} --poses identify.csv --validate validate.csv --markdown r.html --html r.html",
            2,
            &["--html and --markdown name the same file"],
        ),
        case(
            "--html in a folder that does not exist",
            "compare {R} --poses identify.csv --validate validate.csv --html nodir/c.html",
            2,
            &["nodir/c.html", "cannot write"],
        ),
        case(
            "--report: a prior calibration's row",
            "compare {R} --poses identify.csv --validate validate.csv --report r.json",
            0,
            &[],
        )
        .stdout(&["prior calibration (r.json)"]),
        case(
            "--report: a missing file",
            "compare {R} --poses identify.csv --validate validate.csv --report nothere.json",
            2,
            &["nothere.json", "cannot read"],
        ),
        case(
            "--report: a poses file, not a report",
            "compare {R} --poses identify.csv --validate validate.csv --report identify.csv",
            2,
            &["identify.csv:1:1", "hint: pass a report written by `urdfcal calibrate --report`"],
        ),
        case(
            "--report: a truncated report",
            "compare {R} --poses identify.csv --validate validate.csv --report r_trunc.json",
            2,
            &["r_trunc.json:", "truncated"],
        ),
        case(
            "--report made for another chain",
            "compare --urdf nominal.urdf --tip left_lower_forearm --tool 0,0,0.1 --poses identify.csv --validate validate.csv --report r.json",
            2,
            &[
                "r.json: the report is for the chain base -> left_wrist, not base -> left_lower_forearm",
                "hint: pass --base base --tip left_wrist",
                "--force",
            ],
        ),
        case(
            "--report for another chain with --force: used anyway",
            "compare --urdf nominal.urdf --tip left_lower_forearm --tool 0,0,0.1 --poses identify.csv --validate validate.csv --report r.json --force",
            0,
            &["warning: r.json", "--force: used anyway"],
        ),
        case(
            "--compliance: a report without compliances",
            "compare {R} --poses identify.csv --validate validate.csv --compliance r.json",
            2,
            &["r.json: the report has no compliances", "hint:"],
        ),
        case(
            "--compliance: a missing file",
            "compare {R} --poses identify.csv --validate validate.csv --compliance nothere.json",
            2,
            &["nothere.json", "cannot read"],
        ),
        case(
            "--markdown over --report",
            "compare {R} --poses identify.csv --validate validate.csv --report r.json --markdown r.json",
            2,
            &["--markdown and --report name the same file"],
        ),
    ]
}

pub fn study_twin() -> Vec<Case> {
    vec![
        case(
            "--effects-table on a scenario without effects",
            "study --trials 1 --effects-table",
            2,
            &[
                "--effects-table applies to --scenario paper-experiment only",
                "hint:",
            ],
        ),
        case(
            "--effects-table with --without",
            "study --scenario paper-experiment --trials 1 --effects-table --without backlash",
            2,
            &["--without does not apply with --effects-table", "hint:"],
        ),
        case(
            "--effects-table --html in a folder that does not exist: refused before the trials",
            "study --scenario paper-experiment --trials 1 --effects-table --html nodir/t.html",
            2,
            &["nodir/t.html", "cannot write", "does not exist", "hint:"],
        ),
        case(
            "--effects-table --markdown over the --urdf",
            "study --scenario paper-experiment --trials 1 --effects-table --urdf nominal.urdf --markdown nominal.urdf",
            2,
            &["--markdown and --urdf name the same file"],
        ),
        case(
            "the twin's study with --urdf",
            "study --scenario paper-experiment --trials 1 --urdf nominal.urdf",
            2,
            &["the paper scenarios use the embedded Baxter", "hint:"],
        ),
        case(
            "the twin's study: an unknown effect",
            "study --scenario paper-experiment --trials 1 --effects compliance,wobble",
            2,
            &["--effects", "unknown effect 'wobble'"],
        ),
        case(
            "the twin's study: --trials 0",
            "study --scenario paper-experiment --trials 0 --effects-table",
            2,
            &["--trials must be at least 1, got 0"],
        ),
    ]
}

pub fn simulate() -> Vec<Case> {
    vec![
        case(
            "--noise-mm 0",
            "simulate --out s --n-identify 20 --n-validate 5 --noise-mm 0",
            0,
            &["wrote s"],
        ),
        case(
            "--noise-mm 1e308",
            "simulate --out s --noise-mm 1e308",
            2,
            &["--noise-mm", "1e308", "plausibility limit of 1000 mm"],
        ),
        case(
            "--noise-mm -1",
            "simulate --out s --noise-mm -1",
            2,
            &["--noise-mm must be a non-negative number, got -1"],
        ),
        case(
            "--n-identify 0",
            "simulate --out s --n-identify 0",
            2,
            &["--n-identify must be at least 1"],
        ),
        case(
            "--sigma-rot-mrad beyond 1 rad",
            "simulate --out s --scenario random --sigma-rot-mrad 1e5",
            2,
            &["--sigma-rot-mrad", "100000", "1000 mrad"],
        ),
        case(
            "--sigma-pos-mm beyond 1 m",
            "simulate --out s --scenario random --sigma-pos-mm 5000",
            2,
            &["--sigma-pos-mm", "5000"],
        ),
        case(
            "the twin, some effects off",
            "simulate --out s --scenario paper-experiment --n-identify 20 --n-validate 5 --without backlash,jitter",
            0,
            &["wrote s"],
        ),
        case(
            "--effects: an unknown effect",
            "simulate --out s --scenario paper-experiment --effects compliance,wobble",
            2,
            &["--effects", "unknown effect 'wobble'", "hint:"],
        ),
        case(
            "--effects on a scenario without effects",
            "simulate --out s --scenario paper-table3 --effects none",
            2,
            &["--effects applies to --scenario paper-experiment only", "hint:"],
        ),
        case(
            "--tracker-frame with three numbers",
            "simulate --out s --tracker-frame 1,2,3",
            2,
            &["--tracker-frame", "six numbers"],
        ),
        case(
            "--tracker-frame beyond 100 m",
            "simulate --out s --tracker-frame 1e5,0,0,0,0,0",
            2,
            &["--tracker-frame", "plausibility limit"],
        ),
        case(
            "--compliance-scale negative",
            "simulate --out s --scenario paper-experiment --compliance-scale -1",
            2,
            &["--compliance-scale must be a number in [0, 100], got -1"],
        ),
    ]
}

pub fn demo() -> Vec<Case> {
    vec![
        case(
            "--n-identify 0: no panic, nothing written",
            "demo --out dd --n-identify 0",
            2,
            &["--n-identify must be at least 1"],
        ),
        case(
            "--n-validate 0",
            "demo --out dd --n-validate 0",
            2,
            &["--n-validate must be at least 1"],
        ),
        case(
            "--n-identify 3: every method fails, nothing written",
            "demo --out dd --n-identify 3 --n-validate 10",
            2,
            &["every method failed", "at least 6 poses", "--n-identify"],
        ),
        case(
            "--noise-mm 0: noise-free",
            "demo --out dd --noise-mm 0 --n-identify 40 --n-validate 10",
            0,
            &[],
        )
        .stdout(&["lm", "noise floor"]),
        case(
            "--trials 0",
            "demo --out dd --trials 0",
            2,
            &["--trials must be at least 1"],
        ),
        case(
            "--html in a folder that does not exist: refused before the demo writes its folder",
            "demo --out dd --html nodir/d.html",
            2,
            &["nodir/d.html", "cannot write", "does not exist", "hint:"],
        ),
        case(
            "--html and --markdown the same file",
            "demo --out dd --html r.md --markdown r.md",
            2,
            &["--markdown and --html name the same file"],
        ),
    ]
}

pub fn study() -> Vec<Case> {
    vec![
        case(
            "--trials 0",
            "study --trials 0",
            2,
            &["--trials must be at least 1"],
        ),
        case(
            "--n-identify 3: every method fails",
            "study --trials 2 --n-identify 3 --n-validate 5",
            2,
            &["every method failed", "--n-identify"],
        ),
        case(
            "--n-identify 8: lm fails and says why, no NaN",
            "study --trials 2 --n-identify 8 --n-validate 5",
            0,
            &[],
        )
        .stdout(&["lm failed (2 trials)", "measure more poses"]),
        case(
            "--noise-mm 1e308",
            "study --trials 2 --noise-mm 1e308",
            2,
            &["plausibility limit"],
        ),
        case(
            "--html over --urdf",
            "study --urdf nominal.urdf --tip left_wrist --scenario random --trials 2 --html nominal.urdf",
            2,
            &["--html and --urdf name the same file"],
        ),
        case(
            "study --markdown and --html the same file",
            "study --trials 2 --html s.md --markdown s.md",
            2,
            &["--markdown and --html name the same file"],
        ),
        case(
            "study --markdown in a folder that does not exist",
            "study --trials 2 --markdown nodir/s.md",
            2,
            &["nodir/s.md", "cannot write", "does not exist"],
        ),
        case(
            "--html in a folder that does not exist: refused before the trials",
            "study --trials 2 --html nodir/s.html",
            2,
            &["nodir/s.html", "cannot write", "does not exist"],
        ),
    ]
}

pub fn axes() -> Vec<Case> {
    vec![
        case("the sweeps", "axes --sweeps sweeps.csv", 0, &[]),
        case(
            "a sweep joint value of 12345.6 rad",
            "axes --sweeps bigsweep.csv",
            2,
            &["bigsweep.csv:3", "12345.6", "--sweeps"],
        ),
    ]
}

pub fn info() -> Vec<Case> {
    vec![
        case(
            "a file of xacro macros only says it is xacro",
            "info --urdf macros.urdf",
            2,
            &[
                "macros.urdf",
                "xacro file",
                "xacro in.urdf.xacro > out.urdf",
            ],
        ),
        case(
            "xacro elements and a revolute joint without <limit> are warned about; a fixed \
             <mimic> joint is accepted",
            "info --urdf xacro.urdf",
            0,
            &[
                "warning: xacro.urdf:3: 1 xacro element(s)",
                "xacro xacro.urdf > xacro.expanded.urdf",
                "revolute joint 'j1' has no <limit>",
            ],
        )
        .stdout(&["chain a -> d: 2 movable joints, 1 fixed joints (1 folded into"]),
        case(
            "fixed joints after the last movable joint are not 'folded in'",
            "info",
            0,
            &[],
        )
        .stdout(&["after the last movable joint"]),
        case(
            "a floating root joint: the default base is its child",
            "info --urdf floating.urdf",
            0,
            &["root joint 'fl' is floating", "--base"],
        )
        .stdout(&["chain a -> d"]),
        case(
            "a chain through a floating joint suggests --base",
            "info --urdf floating.urdf --base world",
            2,
            &["floating", "--base a"],
        ),
        case(
            "malformed XML (already right)",
            "info --urdf broken.urdf",
            2,
            &["broken.urdf:"],
        ),
        case(
            "a zero axis (already right)",
            "info --urdf zeroaxis.urdf",
            2,
            &["zeroaxis.urdf:5:", "axis"],
        ),
        case(
            "a joint name given twice (already right)",
            "info --urdf dupjoint.urdf",
            2,
            &["dupjoint.urdf:", "j1"],
        ),
        case(
            "a URDF origin of 1e15 m",
            "info --urdf far.urdf",
            2,
            &["far.urdf:", "1e15", "100 m"],
        ),
        case(
            "--tool of 1e308 m",
            "info --tool 1e308,0,0",
            2,
            &["plausibility limit of 100 m"],
        ),
    ]
}

pub fn params() -> Vec<Case> {
    vec![
        case("the simulated robot", "params {R}", 0, &[]),
        case(
            "a URDF origin of 1e15 m",
            "params --urdf far.urdf --tip left_wrist",
            2,
            &["1e15", "plausibility limit"],
        ),
        case(
            "--tool of 1e308 m",
            "params --tool 1e308,0,0",
            2,
            &["plausibility limit"],
        ),
        case(
            "warnings for xacro elements",
            "params --urdf xacro.urdf",
            0,
            &["xacro element"],
        ),
    ]
}
