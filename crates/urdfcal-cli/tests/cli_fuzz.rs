//! The readers through the real `urdfcal` binary: mutated corpus files (the mutations
//! of the library's fuzzer, `crates/urdfcal/tests/fuzz/mutate.rs`) given to `apply
//! --corrections`, `validate --report`, `validate --poses`, `axes --sweeps`,
//! `info --urdf` and `fk --compliance`. Each run must exit 0 or 2 (never 1 or a panic's 101), print no panic,
//! finish within 10 s, and leave its input file byte-identical.
//!
//! A process per input is slow (tens per second), so this is a smoke test over the
//! CLI's own reading code (BOM handling, the two ways `apply` reads a corrections file,
//! the report check of `validate`); the library's `--test fuzz` does the volume. Time
//! budget: `URDFCAL_FUZZ_SECS` / 4 per command (default 3 s / 4), seed
//! `URDFCAL_FUZZ_SEED` (default 13); a failing input is kept in the printed folder.

#[path = "../../urdfcal/tests/fuzz/mutate.rs"]
mod mutate;

use assert_cmd::Command;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

fn corpus(name: &str) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../urdfcal/tests/fuzz_corpus")
        .join(name);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

const DICTIONARY: &[&str] = &[
    "\u{feff}",
    "\"origins\"",
    "{\"xyz\": [0, 0, 0]}",
    "\"left_s0\"",
    ",",
    "\n",
    "\"",
    "<joint name=\"x\" type=\"fixed\"/>",
    "<link name=\"x\"/>",
    "1e308",
];

/// Runs `args` (with `{}` replaced by the mutated file) on mutants of the corpus
/// `name` for the time budget.
/// Whether an accepted input holds a value the command line must refuse (its
/// plausibility limits, `crates/urdfcal-cli/src/checks.rs`), and which.
type Absurd = fn(&[u8]) -> Option<String>;

/// A URDF origin beyond 100 m or 1e4 rad, as the library reads it.
fn absurd_urdf(bytes: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(bytes).ok()?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let u = urdfcal::urdf::Urdf::parse(text, "input.urdf").ok()?;
    u.joints.iter().find_map(|j| {
        let xyz = j.origin.xyz.iter().find(|v| v.abs() > 100.0);
        let rpy = j.origin.rpy.iter().find(|v| v.abs() > 1e4);
        xyz.or(rpy)
            .map(|v| format!("joint '{}': origin value {v}", j.name))
    })
}

/// A joint value beyond ±1e4 rad in a poses file of the embedded Baxter's left arm.
fn absurd_poses(bytes: &[u8]) -> Option<String> {
    let chain = urdfcal::Chain::baxter_left_arm();
    let names = chain.joint_names();
    let p = urdfcal::PoseSet::read(bytes, "input.csv", &names).ok()?;
    p.q()
        .iter()
        .find(|v| v.abs() > 1e4)
        .map(|v| format!("joint value {v}"))
}

fn fuzz_command(name: &str, ext: &str, args: &[&str]) {
    fuzz_command_with(name, ext, args, None)
}

fn fuzz_command_with(name: &str, ext: &str, args: &[&str], absurd: Option<Absurd>) {
    let secs: f64 = env_or("URDFCAL_FUZZ_SECS", 3.0) / 4.0;
    let seed: u64 = env_or("URDFCAL_FUZZ_SEED", 13);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ name.len() as u64 ^ (args.len() as u64) << 8);
    let corpus = corpus(name);
    let dir = tempfile::tempdir().unwrap();
    let good_poses = dir.path().join("good_poses.csv");
    std::fs::write(&good_poses, corpus_file("poses", "identify.csv")).unwrap();
    let input = dir.path().join(format!("input.{ext}"));
    let start = Instant::now();
    let mut n = 0;
    let mut codes = [0usize; 3];
    while n < 5 || start.elapsed().as_secs_f64() < secs {
        let parent = &corpus[rng.random_range(0..corpus.len())];
        let other = &corpus[rng.random_range(0..corpus.len())];
        let bytes = mutate::mutate(&mut rng, parent, other, DICTIONARY, 64 * 1024);
        std::fs::write(&input, &bytes).unwrap();
        let argv: Vec<String> = args
            .iter()
            .map(|a| {
                a.replace("{}", &input.display().to_string())
                    .replace("{poses}", &good_poses.display().to_string())
                    .replace("{out}", &dir.path().join("out").display().to_string())
            })
            .collect();
        let out = Command::cargo_bin("urdfcal")
            .unwrap()
            .args(&argv)
            .timeout(Duration::from_secs(10))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        let code = out.status.code();
        let accepted_absurd = (code == Some(0))
            .then(|| absurd.and_then(|f| f(&bytes)))
            .flatten();
        if let Some(what) = &accepted_absurd {
            let keep = dir.keep();
            panic!(
                "urdfcal {argv:?}: exit 0 on an absurd value ({what}); input kept in {}",
                keep.display()
            );
        }
        let ok = matches!(code, Some(0) | Some(2))
            && !stderr.contains("panicked")
            && std::fs::read(&input).unwrap() == bytes;
        if !ok {
            let keep = dir.keep();
            panic!(
                "urdfcal {argv:?}: exit {code:?} (0 or 2 expected), input changed or a panic; \
                 input kept in {}\nstderr: {}",
                keep.display(),
                stderr.chars().take(2000).collect::<String>()
            );
        }
        codes[if code == Some(0) { 0 } else { 1 }] += 1;
        n += 1;
    }
    println!(
        "cli fuzz {args:?}: seed {seed}, {n} runs in {:.1} s ({} exit 0, {} exit 2)",
        start.elapsed().as_secs_f64(),
        codes[0],
        codes[1]
    );
}

fn corpus_file(name: &str, file: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../urdfcal/tests/fuzz_corpus")
            .join(name)
            .join(file),
    )
    .unwrap()
}

#[test]
fn cli_fuzz_apply_corrections() {
    fuzz_command(
        "corrections",
        "json",
        &["apply", "--corrections", "{}", "--out", "{out}"],
    );
}

#[test]
fn cli_fuzz_validate_report() {
    fuzz_command(
        "report",
        "json",
        &["validate", "--report", "{}", "--poses", "{poses}"],
    );
}

#[test]
fn cli_fuzz_validate_poses() {
    fuzz_command_with(
        "poses",
        "csv",
        &["validate", "--poses", "{}"],
        Some(absurd_poses),
    );
}

#[test]
fn cli_fuzz_axes_sweeps() {
    fuzz_command("sweeps", "csv", &["axes", "--sweeps", "{}"]);
}

#[test]
fn cli_fuzz_info_urdf() {
    fuzz_command_with("urdf", "urdf", &["info", "--urdf", "{}"], Some(absurd_urdf));
}

#[test]
fn cli_fuzz_fk_compliance() {
    fuzz_command(
        "compliance",
        "json",
        &["fk", "--joints", "{poses}", "--compliance", "{}"],
    );
}
