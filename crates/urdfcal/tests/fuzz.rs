//! Fuzzing of every reader on stable Rust, inside `cargo test` (`cargo fuzz` needs a
//! nightly toolchain): a seeded mutation fuzzer over the committed corpus in
//! `tests/fuzz_corpus/<target>/` (see `fuzz/engine.rs` for the settings), the property
//! tests of `apply` (no corrections: the file byte for byte; corrections: the FK they
//! promise) on the corpus and on random valid URDF trees, and the regression tests of
//! what the fuzzer found.
//!
//! `URDFCAL_FUZZ_SECS=30 cargo test --release -p urdfcal --test fuzz -- --nocapture`
//! prints, per target, the seed, inputs tried and executions per second.

#[path = "common/mod.rs"]
mod common;
#[path = "fuzz/compensate_targets.rs"]
mod compensate_targets;
#[path = "fuzz/engine.rs"]
mod engine;
#[path = "fuzz/gen_urdf.rs"]
mod gen_urdf;
#[path = "fuzz/import_targets.rs"]
mod import_targets;
#[path = "fuzz/mutate.rs"]
mod mutate;
#[path = "fuzz/regressions.rs"]
mod regressions;
#[path = "fuzz/roundtrip.rs"]
mod roundtrip;
#[path = "fuzz/targets.rs"]
mod targets;

use engine::{corpus, Verdict};

#[test]
fn fuzz_urdf() {
    engine::run(&targets::URDF);
}

#[test]
fn fuzz_poses() {
    engine::run(&targets::POSES);
}

#[test]
fn fuzz_sweeps() {
    engine::run(&targets::SWEEPS);
}

#[test]
fn fuzz_cdr() {
    engine::run(&import_targets::CDR);
}

#[test]
fn fuzz_import() {
    engine::run(&import_targets::IMPORT);
}

#[test]
fn fuzz_corrections() {
    engine::run(&targets::CORRECTIONS);
}

#[test]
fn fuzz_report() {
    engine::run(&targets::REPORT);
}

#[test]
fn fuzz_compliance() {
    engine::run(&targets::COMPLIANCE);
}

#[test]
fn fuzz_targets() {
    engine::run(&compensate_targets::TARGETS);
}

/// Every corpus file is a valid input that its reader accepts: the fuzzer starts from
/// real files, not from noise.
#[test]
fn corpus_files_are_accepted() {
    for t in [
        &targets::URDF,
        &targets::POSES,
        &targets::SWEEPS,
        &targets::CORRECTIONS,
        &targets::REPORT,
        &targets::COMPLIANCE,
        &compensate_targets::TARGETS,
        &import_targets::CDR,
        &import_targets::IMPORT,
    ] {
        for (name, bytes) in corpus(t.name) {
            let v = (t.check)(&bytes);
            assert!(
                matches!(v, Ok(Verdict::Accepted)),
                "{}/{name}: {v:?}",
                t.name
            );
        }
    }
}

#[test]
fn replay_urdf() {
    engine::replay(&targets::URDF);
}

#[test]
fn replay_poses() {
    engine::replay(&targets::POSES);
}

#[test]
fn replay_sweeps() {
    engine::replay(&targets::SWEEPS);
}

#[test]
fn replay_cdr() {
    engine::replay(&import_targets::CDR);
}

#[test]
fn replay_import() {
    engine::replay(&import_targets::IMPORT);
}

#[test]
fn replay_corrections() {
    engine::replay(&targets::CORRECTIONS);
}

#[test]
fn replay_report() {
    engine::replay(&targets::REPORT);
}

#[test]
fn replay_compliance() {
    engine::replay(&targets::COMPLIANCE);
}

/// The sweeps corpus reaches the axis fit (the consumer the sweeps target runs), not
/// just the reader.
#[test]
fn corpus_sweeps_reach_the_axis_fit() {
    let chain = urdfcal::Chain::baxter_left_arm();
    let names = chain.joint_names();
    for (name, bytes) in corpus("sweeps") {
        let s = urdfcal::SweepSet::read(&bytes[..], &name, Some(&names)).unwrap();
        let fit = urdfcal::axis::sweeps::fit_sweeps(&chain, &s, &Default::default());
        assert!(fit.is_ok(), "{name}: {:?}", fit.err());
    }
}

/// The harness itself: a panic, a hang and a broken invariant are each caught, counted
/// as failures and saved; the other inputs go on.
#[test]
fn engine_catches_panics_hangs_and_invariants() {
    fn check(input: &[u8]) -> engine::Checked {
        if input.starts_with(b"# measured") {
            std::thread::sleep(std::time::Duration::from_millis(1500));
        }
        if input.starts_with(b"left_s0") && input.len() < 700 {
            panic!("boom (an intended panic: the self-test of the fuzz harness)");
        }
        if input.starts_with(b"left_s0") {
            return Err("broken".into());
        }
        Ok(Verdict::Rejected)
    }
    let target = engine::Target {
        name: "poses",
        check,
        dictionary: &["x"],
        generate: None,
    };
    let out = tempfile::tempdir().unwrap();
    let settings = engine::Settings {
        secs: 0.0,
        seed: 1,
        timeout: std::time::Duration::from_millis(300),
        out: out.path().to_path_buf(),
    };
    // The corpus in name order: crlf_comment_extra.csv (hangs), identify.csv (1389
    // bytes: invariant), no_sigma.csv (642 bytes: panics), six.csv and targets.csv
    // (short: panic).
    let stats = engine::run_with(&target, &settings);
    assert_eq!(stats.execs, 5);
    assert_eq!(stats.failures.len(), 5, "{:?}", stats.failures);
    assert!(
        stats.failures[0].starts_with("hang"),
        "{:?}",
        stats.failures
    );
    assert!(stats.failures[1].starts_with("invariant: broken"));
    assert!(
        stats.failures[2].starts_with("panic: boom"),
        "{:?}",
        stats.failures
    );
    let saved: Vec<String> = std::fs::read_dir(out.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.contains("slowest"))
        .collect();
    assert_eq!(saved.len(), 5, "{saved:?}");
}
