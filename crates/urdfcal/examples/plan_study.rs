//! Issue 10's planning goal: at equal N, planned poses against poses drawn uniformly
//! within the limits, on the paper's Baxter (`--tip left_wrist --tool 0.003,0.004,0.162`,
//! Table 3 truth), `lm` over positions, orientations and tool. Seeded; run with
//!
//! ```text
//! cargo run -p urdfcal --example plan_study [-- N DRAWS CANDIDATES SIGMA_MM SEED CRITERION]
//! ```
//!
//! (defaults 40 poses, 20 noise draws, 2000 candidates, σ 1 mm, seed 1, criterion d).

use urdfcal::calibrate::{CalibrateOptions, Method};
use urdfcal::plan::study::{mean, planned_vs_random};
use urdfcal::plan::{Criterion, PlanOptions};
use urdfcal::sim::paper_robot;
use urdfcal::Urdf;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, d: f64| a.get(k).and_then(|s| s.parse().ok()).unwrap_or(d);
    let n = arg(0, 40.0) as usize;
    let draws = arg(1, 20.0) as usize;
    let candidates = arg(2, 2000.0) as usize;
    let sigma = arg(3, 1.0) * 1e-3;
    let seed = arg(4, 1.0) as u64;
    let criterion: Criterion = a
        .get(5)
        .map_or(Criterion::D, |s| s.parse().expect("criterion"));
    let robot = paper_robot(&Urdf::baxter(), false).expect("paper robot");
    let opts = PlanOptions {
        poses: n,
        candidates,
        seed,
        criterion,
        ..PlanOptions::default()
    };
    let cal = CalibrateOptions {
        method: Method::Lm,
        sigma_m: sigma,
        ..CalibrateOptions::default()
    };
    let s = planned_vs_random(&robot, &opts, &cal, sigma, draws, 1000, seed).expect("study");
    println!(
        "Baxter (paper's Table 3 truth, tip left_wrist, tool 3,4,162 mm), lm over \
         positions,orientations,tool ({} identifiable), N = {n}, {candidates} candidates, \
         criterion {}, σ {:.2} mm, {draws} noise draws, seed {seed}",
        s.plan.kept.len(),
        criterion.as_str(),
        sigma * 1e3
    );
    println!(
        "plan: criterion {:.3} after greedy, {:.3} after {} exchange passes ({} swaps)",
        s.plan.greedy_criterion, s.plan.criterion, s.plan.passes, s.plan.swaps
    );
    println!(
        "validation error vs truth (mean over 1000 poses, mean over draws): planned {:.4} mm, random {:.4} mm, ratio {:.3}",
        mean(&s.planned_m) * 1e3,
        mean(&s.random_m) * 1e3,
        s.ratio()
    );
    println!(
        "bound vs truth: planned {:.4} mm, random {:.4} mm, ratio {:.3}",
        s.planned_bound_m * 1e3,
        s.random_bound_m * 1e3,
        s.bound_ratio()
    );
}
