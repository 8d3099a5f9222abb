//! The fuzz loop: seeded mutation of a committed corpus, every input run through a
//! target in a worker thread under `catch_unwind`, with a per-input time limit.
//!
//! Settings (environment variables, all optional):
//!
//! | variable | default | meaning |
//! | --- | --- | --- |
//! | `URDFCAL_FUZZ_SECS` | 3 | time budget per target, seconds (0: the corpus only) |
//! | `URDFCAL_FUZZ_SEED` | 13 | seed of the mutation stream (each target mixes in its name) |
//! | `URDFCAL_FUZZ_TIMEOUT_MS` | 5000 | an input taking longer, twice, is a hang |
//! | `URDFCAL_FUZZ_OUT` | `<target tmp>/fuzz_failures` | where failing inputs are written |
//!
//! An input whose check panics, hangs or breaks an invariant is written to
//! `URDFCAL_FUZZ_OUT/<target>-seed<S>-<n>.bin` and the test fails naming that file;
//! `URDFCAL_FUZZ_REPLAY=<file> cargo test -p urdfcal --test fuzz replay_<target>` runs
//! one saved input again (an absolute path: tests run in the package folder).
//!
//! Accepted mutants join a bounded pool of parents (so mutations reach past the first
//! error), the only feedback this fuzzer has: there is no coverage instrumentation on
//! stable Rust.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use super::mutate;

/// What a target made of one input.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// The reader refused it (with an error message that passed the target's checks).
    Rejected,
    /// The reader accepted it and every invariant held.
    Accepted,
    /// Accepted, invariants held, but a value is beyond a plausibility limit (see
    /// `targets::LIMITS_ENFORCED`): counted and shown, a failure once the readers
    /// enforce the limits.
    Absurd(String),
}

/// A check's result: `Err` is a broken invariant (a reader bug).
pub type Checked = Result<Verdict, String>;

/// One reader under test.
pub struct Target {
    /// Name, also the corpus subfolder `tests/fuzz_corpus/<name>/`.
    pub name: &'static str,
    /// Runs the reader (and what consumes its output) on one input.
    pub check: fn(&[u8]) -> Checked,
    /// Tokens worth inserting (element names, keys, delimiters).
    pub dictionary: &'static [&'static str],
    /// Random valid inputs, used as parents now and then besides the corpus.
    pub generate: Option<fn(&mut ChaCha8Rng) -> Vec<u8>>,
}

/// The run's settings, from the environment.
#[derive(Debug, Clone)]
pub struct Settings {
    pub secs: f64,
    pub seed: u64,
    pub timeout: Duration,
    pub out: PathBuf,
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v}: not a valid value")),
        Err(_) => default,
    }
}

impl Settings {
    pub fn from_env() -> Settings {
        Settings {
            secs: env_or("URDFCAL_FUZZ_SECS", 3.0),
            seed: env_or("URDFCAL_FUZZ_SEED", 13),
            timeout: Duration::from_millis(env_or("URDFCAL_FUZZ_TIMEOUT_MS", 5000)),
            out: std::env::var_os("URDFCAL_FUZZ_OUT")
                .map(PathBuf::from)
                .unwrap_or_else(|| Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz_failures")),
        }
    }
}

/// The corpus folder of a target.
pub fn corpus_dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_corpus")
        .join(name)
}

/// The corpus files of a target, sorted by name.
pub fn corpus(name: &str) -> Vec<(String, Vec<u8>)> {
    let dir = corpus_dir(name);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: empty corpus", dir.display());
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// FNV-1a of a name: mixes the target into the seed.
pub fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

enum Outcome {
    Done(Checked),
    Panicked(String),
}

/// A thread that runs the target's check on the inputs it is sent.
struct Worker {
    tx: mpsc::Sender<Vec<u8>>,
    rx: mpsc::Receiver<Outcome>,
}

impl Worker {
    fn new(check: fn(&[u8]) -> Checked) -> Worker {
        let (tx, inputs) = mpsc::channel::<Vec<u8>>();
        let (results, rx) = mpsc::channel();
        std::thread::Builder::new()
            .name("fuzz-worker".into())
            .spawn(move || {
                for input in inputs {
                    let r = catch_unwind(AssertUnwindSafe(|| check(&input)));
                    let out = match r {
                        Ok(c) => Outcome::Done(c),
                        Err(e) => Outcome::Panicked(panic_message(&e)),
                    };
                    if results.send(out).is_err() {
                        return;
                    }
                }
            })
            .expect("spawn the fuzz worker");
        Worker { tx, rx }
    }

    /// The outcome, and whether it came later than `timeout`. `None`: no answer within
    /// a grace period after that either (the worker is stuck and abandoned). The grace
    /// period tells a slow panic (printing a backtrace can take longer than the limit)
    /// from a hang.
    fn run(&self, input: Vec<u8>, timeout: Duration) -> Option<(Outcome, bool)> {
        self.tx.send(input).ok()?;
        if let Ok(o) = self.rx.recv_timeout(timeout) {
            return Some((o, false));
        }
        let grace = (timeout * 5).max(Duration::from_secs(5));
        self.rx.recv_timeout(grace).ok().map(|o| (o, true))
    }
}

fn panic_message(e: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = e.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = e.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".into()
    }
}

/// Counts of one run, printed at its end.
#[derive(Debug, Default)]
pub struct Stats {
    pub execs: u64,
    pub accepted: u64,
    pub rejected: u64,
    pub absurd: u64,
    /// Inputs that finished after the time limit and were run again.
    pub retried: u64,
    pub failures: Vec<String>,
    pub absurd_examples: Vec<String>,
}

/// Largest input the mutator produces (bytes): far above any corpus file, small
/// enough that a legitimate parse stays well below the time limit.
pub const MAX_LEN: usize = 256 * 1024;
const POOL: usize = 512;

/// Saves a failing input and returns the line that describes it.
fn record(
    s: &Settings,
    target: &str,
    n: impl std::fmt::Display,
    input: &[u8],
    what: &str,
) -> String {
    std::fs::create_dir_all(&s.out).unwrap();
    let path = s.out.join(format!("{target}-seed{}-{n}.bin", s.seed));
    std::fs::write(&path, input).unwrap();
    format!("{what}: input saved as {}", path.display())
}

/// Fuzzes `t` for the configured time; panics (fails the test) on any crash, hang or
/// broken invariant, naming the saved inputs.
pub fn run(t: &Target) -> Stats {
    let s = Settings::from_env();
    let stats = run_with(t, &s);
    assert!(
        stats.failures.is_empty(),
        "fuzz {}: {} failure(s) (reproduce with URDFCAL_FUZZ_SEED={} URDFCAL_FUZZ_SECS={} \
         or URDFCAL_FUZZ_REPLAY=<file>):\n{}",
        t.name,
        stats.failures.len(),
        s.seed,
        s.secs,
        stats.failures.join("\n")
    );
    stats
}

/// [`run`] with explicit settings, returning the failures instead of failing.
pub fn run_with(t: &Target, s: &Settings) -> Stats {
    let s = s.clone();
    let seed = s.seed ^ fnv(t.name.as_bytes());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let corpus: Vec<Vec<u8>> = corpus(t.name).into_iter().map(|(_, b)| b).collect();
    let mut pool: Vec<Vec<u8>> = corpus.clone();
    let mut stats = Stats::default();
    let mut worker = Worker::new(t.check);
    let start = Instant::now();
    let budget = Duration::from_secs_f64(s.secs);
    let mut slowest = Duration::ZERO;
    let mut slowest_input = Vec::new();
    let mut n: u64 = 0;
    loop {
        let input = if (n as usize) < corpus.len() {
            corpus[n as usize].clone()
        } else {
            if start.elapsed() >= budget {
                break;
            }
            // The corpus, an accepted mutant, or a generated input, as the parent.
            let generated = match t.generate {
                Some(g) if rng.random_bool(0.1) => Some(g(&mut rng)),
                _ => None,
            };
            let parent = match &generated {
                Some(g) => g,
                None if rng.random_bool(0.5) => &corpus[rng.random_range(0..corpus.len())],
                None => &pool[rng.random_range(0..pool.len())],
            };
            let other = &corpus[rng.random_range(0..corpus.len())];
            mutate::mutate(&mut rng, parent, other, t.dictionary, MAX_LEN)
        };
        n += 1;
        let t0 = Instant::now();
        let mut result = worker.run(input.clone(), s.timeout);
        if let Some((Outcome::Done(_), true)) = result {
            // Late but finished: once more, so that a loaded machine is not a hang.
            stats.retried += 1;
            result = worker.run(input.clone(), s.timeout);
        }
        if t0.elapsed() > slowest {
            slowest = t0.elapsed();
            slowest_input.clone_from(&input);
        }
        match result {
            None => {
                let what = format!("hang: no result after {:?}", s.timeout);
                stats.failures.push(record(&s, t.name, n, &input, &what));
                worker = Worker::new(t.check);
            }
            Some((Outcome::Panicked(msg), _)) => {
                let what = format!("panic: {msg}");
                stats.failures.push(record(&s, t.name, n, &input, &what));
            }
            Some((Outcome::Done(_), true)) => {
                let what = format!(
                    "hang: took {:.2} s (two runs), more than the limit of {:?} each",
                    t0.elapsed().as_secs_f64(),
                    s.timeout
                );
                stats.failures.push(record(&s, t.name, n, &input, &what));
            }
            Some((Outcome::Done(Err(msg)), false)) => {
                let what = format!("invariant: {msg}");
                stats.failures.push(record(&s, t.name, n, &input, &what));
            }
            Some((Outcome::Done(Ok(v)), false)) => {
                let keep = !matches!(v, Verdict::Rejected) && (n as usize) > corpus.len();
                match v {
                    Verdict::Rejected => stats.rejected += 1,
                    Verdict::Accepted => stats.accepted += 1,
                    Verdict::Absurd(what) => {
                        stats.absurd += 1;
                        if stats.absurd_examples.len() < 5 {
                            stats.absurd_examples.push(what.chars().take(200).collect());
                        }
                    }
                }
                if keep {
                    if pool.len() < POOL {
                        pool.push(input);
                    } else {
                        let k = rng.random_range(0..POOL);
                        pool[k] = input;
                    }
                }
            }
        }
        stats.execs += 1;
        if stats.failures.len() >= 5 {
            break;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "fuzz {}: seed {} (URDFCAL_FUZZ_SEED={}), {} inputs in {:.1} s = {:.0} exec/s; \
         {} accepted, {} rejected, {} absurd accepted, slowest {:.1} ms ({} run twice), \
         {} failures",
        t.name,
        seed,
        s.seed,
        stats.execs,
        secs,
        stats.execs as f64 / secs.max(1e-9),
        stats.accepted,
        stats.rejected,
        stats.absurd,
        slowest.as_secs_f64() * 1e3,
        stats.retried,
        stats.failures.len()
    );
    for a in &stats.absurd_examples {
        println!("  absurd accepted: {a}");
    }
    if slowest > s.timeout / 10 {
        let what = format!("slowest input ({:.1} ms)", slowest.as_secs_f64() * 1e3);
        println!("  {}", record(&s, t.name, "slowest", &slowest_input, &what));
    }
    stats
}

/// Runs the file named by `URDFCAL_FUZZ_REPLAY` (if set) through `t` and prints the
/// verdict; a panic propagates with its backtrace.
pub fn replay(t: &Target) {
    let Some(path) = std::env::var_os("URDFCAL_FUZZ_REPLAY") else {
        return;
    };
    let input = std::fs::read(&path).unwrap();
    let v = (t.check)(&input);
    println!("{}: {:?}", Path::new(&path).display(), v);
    assert!(v.is_ok(), "{v:?}");
}
