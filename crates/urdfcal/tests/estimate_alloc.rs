//! The filter steps do not allocate: a counting global allocator (this test binary
//! only) watches `LinearKf::update` after `reserve`. It counts the allocations of the
//! test's own thread only (a thread-local switch), so the test harness's threads, which
//! may allocate at any time on a loaded machine, do not disturb the count.

mod estimate_common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use estimate_common::problem;
use nalgebra::DMatrix;
use urdfcal::estimate::{kf::LinearKf, KfSettings, StepNoise};

struct Counting;
static COUNT: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Counting is on for this thread (const-initialised: reading it never allocates).
    static ON: Cell<bool> = const { Cell::new(false) };
}

fn counting(on: bool) {
    ON.with(|c| c.set(on));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.with(|c| c.get()) {
            COUNT.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn kf_updates_do_not_allocate_after_reserve() {
    let p = problem(3, 150, 1e-3);
    let r = DMatrix::identity(3, 3) * 1e-6;
    let sig = [1e-3; 3];
    // Positive control: the counter sees an allocation.
    counting(true);
    let boxed = std::hint::black_box(Box::new([0u8; 64]));
    counting(false);
    drop(boxed);
    assert!(COUNT.load(Ordering::SeqCst) >= 1);
    for settings in [KfSettings::statistical(1e-3), KfSettings::paper()] {
        let mut kf = LinearKf::new(p.x0.clone(), &settings.with_p_diag_history(true)).unwrap();
        kf.reserve(150, 3);
        COUNT.store(0, Ordering::SeqCst);
        counting(true);
        for k in 0..150 {
            let noise = match k % 3 {
                0 => StepNoise::Default,
                1 => StepNoise::Sigma(&sig),
                _ => StepNoise::Covariance(r.as_view()),
            };
            kf.update(&p.sys.h_step(k), &p.sys.d_step(k), &p.sys.z_step(k), noise)
                .unwrap();
        }
        counting(false);
        assert_eq!(
            COUNT.load(Ordering::SeqCst),
            0,
            "allocations in 150 updates"
        );
        assert_eq!(kf.steps(), 150);
    }
}
