//! Reading a poses file takes at most 3x the file's size in memory: the file's bytes
//! once, and the poses in flat `f64` arrays (no per-row allocation). A counting global
//! allocator (this test binary only) tracks the bytes live on the test's own thread and
//! their peak while `PoseSet::from_path` reads a generated file of 10^5 poses, written
//! as `write_poses` writes (17 significant digits).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicIsize, AtomicUsize, Ordering};

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::data::{write_poses, PoseSet};

struct Counting;
static LIVE: AtomicIsize = AtomicIsize::new(0);
static PEAK: AtomicIsize = AtomicIsize::new(0);
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
}

fn counting(on: bool) {
    ON.with(|c| c.set(on));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.with(|c| c.get()) {
            let live =
                LIVE.fetch_add(layout.size() as isize, Ordering::SeqCst) + layout.size() as isize;
            PEAK.fetch_max(live, Ordering::SeqCst);
            ALLOCS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if ON.with(|c| c.get()) {
            LIVE.fetch_sub(layout.size() as isize, Ordering::SeqCst);
        }
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const JOINTS: [&str; 7] = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"];

#[test]
fn reading_1e5_poses_takes_at_most_3x_the_file_size() {
    let n = 100_000;
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let q: Vec<f64> = (0..n * JOINTS.len())
        .map(|_| rng.random_range(-3.0..3.0))
        .collect();
    let mut set = PoseSet::unmeasured(
        "gen",
        JOINTS.iter().map(|s| s.to_string()).collect(),
        q.clone(),
    );
    for p in set.measured_mut() {
        *p = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(0.0..1.5),
        );
    }
    set.set_sigma(Some((0..n).map(|_| rng.random_range(1e-4..1e-3)).collect()));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("poses.csv");
    let mut bytes = Vec::new();
    write_poses(&mut bytes, &set).unwrap();
    std::fs::write(&path, &bytes).unwrap();
    let size = bytes.len();
    drop(bytes);

    // Positive control: the counter sees a 1 MB allocation.
    counting(true);
    let probe = std::hint::black_box(vec![0u8; 1 << 20]);
    counting(false);
    assert!(PEAK.load(Ordering::SeqCst) >= 1 << 20);
    drop(probe);

    LIVE.store(0, Ordering::SeqCst);
    PEAK.store(0, Ordering::SeqCst);
    ALLOCS.store(0, Ordering::SeqCst);
    counting(true);
    let read = PoseSet::from_path(&path, &JOINTS).unwrap();
    counting(false);
    let peak = PEAK.load(Ordering::SeqCst) as f64;
    let kept = LIVE.load(Ordering::SeqCst) as f64;
    let allocs = ALLOCS.load(Ordering::SeqCst);
    println!(
        "{n} poses, file {size} B ({:.1} B/pose): peak {peak:.0} B ({:.2}x the file), \
         kept {kept:.0} B ({:.1} B/pose), {allocs} allocations",
        size as f64 / n as f64,
        peak / size as f64,
        kept / n as f64
    );
    assert_eq!(read.len(), n);
    assert_eq!(read.q(), q.as_slice());
    assert_eq!(read.measured(), set.measured());
    assert!(
        peak <= 3.0 * size as f64,
        "peak {peak} B for a {size} B file"
    );
    // No per-row allocation: a few dozen allocations whatever the number of rows.
    assert!(allocs < 100, "{allocs} allocations for {n} rows");
}
