//! The bad-input catalogue of issue 13 as tests, table-driven, one table per command
//! (fk, apply, calibrate, validate, compare, simulate, demo, study, axes, info, params,
//! compensate):
//! each case is a command line run in a fresh folder holding the fixture files it
//! names, with the exit code and the key words of its message checked, and every file
//! of the folder byte-identical afterwards (a refused run writes nothing, not even a
//! temporary file; a successful one leaves its inputs as they were).
//!
//! Every case is also checked for what must never be printed: a panic, `NaN` (unless
//! the case quotes a NaN cell of its input), and a number of more than 15 digits in a
//! row (the 309-digit decimals of `1e308`).

#[path = "cli_catalogue/cases.rs"]
mod cases;
#[path = "cli_catalogue/compensate_cases.rs"]
mod compensate_cases;
#[path = "cli_catalogue/fixture.rs"]
mod fixture;
#[path = "cli_core/helpers.rs"]
#[allow(dead_code)]
mod helpers;
#[path = "cli_catalogue/import_cases.rs"]
mod import_cases;
#[path = "cli_catalogue/targets.rs"]
mod targets;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One command line of the catalogue.
pub struct Case {
    /// What the case shows.
    pub name: &'static str,
    /// The words after `urdfcal` (run in the case's folder).
    pub args: Vec<String>,
    /// The expected exit code.
    pub code: i32,
    /// Words stderr must contain.
    pub stderr: Vec<&'static str>,
    /// Words stdout must contain.
    pub stdout: Vec<&'static str>,
    /// Words neither may contain.
    pub not: Vec<&'static str>,
    /// Longest stderr in bytes, when bounded.
    pub max_stderr: Option<usize>,
}

/// The simulated robot's chain: `--urdf nominal.urdf --tip left_wrist --tool ...`.
pub const R: &str = "--urdf nominal.urdf --tip left_wrist --tool 0.003,0.004,0.162";

/// A case: `line` split at spaces (`{R}` is [`R`]), the exit code, stderr's words.
pub fn case(name: &'static str, line: &str, code: i32, stderr: &[&'static str]) -> Case {
    Case {
        name,
        args: line
            .replace("{R}", R)
            .split_whitespace()
            .map(str::to_string)
            .collect(),
        code,
        stderr: stderr.to_vec(),
        stdout: Vec::new(),
        not: Vec::new(),
        max_stderr: None,
    }
}

impl Case {
    pub fn stdout(mut self, words: &[&'static str]) -> Case {
        self.stdout = words.to_vec();
        self
    }
    pub fn not(mut self, words: &[&'static str]) -> Case {
        self.not = words.to_vec();
        self
    }
    pub fn max_stderr(mut self, bytes: usize) -> Case {
        self.max_stderr = Some(bytes);
        self
    }
}

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// The longest run of ASCII digits in `s`.
fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// Runs every case of `table` with the files of `fixture`; panics listing every case
/// that failed.
pub fn run_table(fixture: &Path, table: Vec<Case>) {
    let mut failures = Vec::new();
    for c in &table {
        let dir = tempfile::tempdir().unwrap();
        for e in std::fs::read_dir(fixture).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if c.args.iter().any(|a| a.contains(&name)) {
                std::fs::copy(&p, dir.path().join(&name)).unwrap();
            }
        }
        let before = snapshot(dir.path());
        let out = helpers::urdfcal()
            .current_dir(dir.path())
            .args(&c.args)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let mut wrong = Vec::new();
        if out.status.code() != Some(c.code) {
            wrong.push(format!("exit {:?}, expected {}", out.status.code(), c.code));
        }
        for w in &c.stderr {
            if !stderr.contains(w) {
                wrong.push(format!("stderr lacks {w:?}"));
            }
        }
        for w in &c.stdout {
            if !stdout.contains(w) {
                wrong.push(format!("stdout lacks {w:?}"));
            }
        }
        for w in c.not.iter().chain(&["panicked"]) {
            if stderr.contains(w) || stdout.contains(w) {
                wrong.push(format!("output contains {w:?}"));
            }
        }
        // A NaN is never a result; stderr may quote a NaN cell of the input.
        let quotes_nan = c.stderr.iter().any(|w| w.contains("NaN"));
        if stdout.contains("NaN") || (!quotes_nan && stderr.contains("NaN")) {
            wrong.push("output contains NaN".into());
        }
        if longest_digit_run(&stderr) > 15 {
            wrong.push("stderr has a number of more than 15 digits".into());
        }
        if let Some(max) = c.max_stderr {
            if stderr.len() > max {
                wrong.push(format!("stderr is {} bytes (at most {max})", stderr.len()));
            }
        }
        let after = snapshot(dir.path());
        for (p, bytes) in &before {
            if after.get(p) != Some(bytes) {
                wrong.push(format!("input {} changed", p.display()));
            }
        }
        if c.code != 0 {
            for p in after.keys().filter(|p| !before.contains_key(*p)) {
                wrong.push(format!("a refused run left {}", p.display()));
            }
        }
        if !wrong.is_empty() {
            let err: String = stderr.chars().take(2000).collect();
            failures.push(format!(
                "{}: urdfcal {}\n  {}\n  stderr: {err}",
                c.name,
                c.args.join(" "),
                wrong.join("\n  ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        table.len(),
        failures.join("\n")
    );
}

#[test]
fn catalogue_fk() {
    let f = fixture::build(true);
    run_table(f.path(), cases::fk());
}

#[test]
fn catalogue_compliance() {
    let f = fixture::build(false);
    run_table(f.path(), cases::calibrate_compliance());
    run_table(f.path(), cases::apply_compliance());
}

#[test]
fn catalogue_apply() {
    let f = fixture::build(false);
    run_table(f.path(), cases::apply());
}

#[test]
fn catalogue_calibrate() {
    let f = fixture::build(false);
    run_table(f.path(), cases::calibrate());
}

#[test]
fn catalogue_validate() {
    let f = fixture::build(false);
    run_table(f.path(), cases::validate());
}

#[test]
fn catalogue_compare() {
    let f = fixture::build(false);
    run_table(f.path(), cases::compare());
}

#[test]
fn catalogue_simulate_demo_study() {
    let f = fixture::build(false);
    run_table(f.path(), cases::simulate());
    run_table(f.path(), cases::demo());
    run_table(f.path(), cases::study());
    run_table(f.path(), cases::study_twin());
}

#[test]
fn catalogue_axes_info_params() {
    let f = fixture::build(false);
    run_table(f.path(), cases::axes());
    run_table(f.path(), cases::info());
    run_table(f.path(), cases::params());
}

#[test]
fn catalogue_targets() {
    let f = fixture::build(false);
    run_table(f.path(), targets::targets());
}

#[test]
fn catalogue_import() {
    let f = import_cases::build();
    run_table(f.path(), import_cases::import());
}

#[test]
fn catalogue_compensate() {
    let f = fixture::build(false);
    compensate_cases::add_files(f.path());
    run_table(f.path(), compensate_cases::compensate());
}
