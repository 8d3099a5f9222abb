//! Pose planning: the greedy gain against a direct log-det, the exchange never
//! decreasing the criterion, planned poses within the limits, margin and box, seeded
//! reproducibility, and planned poses beating random ones.

use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::calibrate::{CalibrateOptions, Method};
use urdfcal::plan::design::{self, Criterion};
use urdfcal::plan::{draw_poses, plan, plan_ranges, PlanOptions};
use urdfcal::sim::{joint_ranges, paper_robot};
use urdfcal::Urdf;

fn random_blocks(n: usize, p: usize, seed: u64) -> Vec<DMatrix<f64>> {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| DMatrix::from_fn(3, p, |_, _| r.random_range(-1.0..1.0)))
        .collect()
}

#[test]
fn gain_is_the_log_det_increase() {
    let p = 9;
    let b = random_blocks(30, p, 1);
    let m = design::information(&b, &[0, 1, 2, 5], p);
    let g = design::gains(&b, &m);
    let base = design::log_det(&m);
    for (c, bc) in b.iter().enumerate() {
        // Direct: log det(M + JᵀJ) by an eigen-decomposition (not Cholesky).
        let mc = &m + bc.transpose() * bc;
        let direct: f64 = mc
            .symmetric_eigenvalues()
            .iter()
            .map(|v| v.ln())
            .sum::<f64>()
            - m.clone()
                .symmetric_eigenvalues()
                .iter()
                .map(|v| v.ln())
                .sum::<f64>();
        assert!((g[c] - direct).abs() < 1e-9, "{c}: {} vs {direct}", g[c]);
        assert!((base + g[c] - design::log_det(&mc)).abs() < 1e-9);
    }
}

#[test]
fn greedy_and_exchange_never_decrease() {
    let p = 8;
    let b = random_blocks(80, p, 2);
    let g = design::greedy(&b, 6, p);
    let mut sorted = g.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), 6, "distinct poses");
    for crit in Criterion::ALL {
        for start in [g.clone(), vec![0, 1, 2, 3, 4, 5]] {
            let e = design::exchange(&b, &start, p, crit, 50);
            let before = design::criterion(&b, &start, p, crit);
            let after = design::criterion(&b, &e.design, p, crit);
            assert!((e.before - before).abs() < 1e-12);
            assert!(
                (e.after - after).abs() < 1e-9 * after.abs().max(1.0),
                "{crit:?}"
            );
            assert!(after >= before, "{crit:?}: {before} -> {after}");
            // The exchange stopped: no single swap improves the result (D).
            if crit == Criterion::D && e.passes < 50 {
                for k in 0..e.design.len() {
                    for c in (0..b.len()).filter(|c| !e.design.contains(c)) {
                        let mut d = e.design.clone();
                        d[k] = c;
                        assert!(design::criterion(&b, &d, p, crit) <= after + 1e-9);
                    }
                }
            }
        }
    }
    // Greedy beats a random start by the D-criterion on these blocks.
    let first: Vec<usize> = (0..6).collect();
    assert!(
        design::criterion(&b, &g, p, Criterion::D) > design::criterion(&b, &first, p, Criterion::D)
    );
}

fn cal() -> CalibrateOptions {
    CalibrateOptions {
        method: Method::Lm,
        ..CalibrateOptions::default()
    }
}

#[test]
fn planned_poses_within_limits_margin_and_box() {
    let robot = paper_robot(&Urdf::baxter(), false).unwrap();
    let (chain, nominal) = (&robot.chain, &robot.nominal_params);
    let margin = 0.2;
    // A box that cuts the workspace: z below the median of random tool points.
    let free = draw_poses(chain, nominal, &joint_ranges(chain), None, 101, 5, 3).unwrap();
    let kin = chain.kinematics(nominal.as_slice());
    let mut z: Vec<f64> = (0..free.len())
        .map(|i| kin.tool_position(free.joints(i)).z)
        .collect();
    z.sort_by(f64::total_cmp);
    let bounds = [-10.0, -10.0, -10.0, 10.0, 10.0, z[50]];
    let opts = PlanOptions {
        poses: 15,
        candidates: 120,
        bounds: Some(bounds),
        limit_margin_rad: margin,
        seed: 4,
        ..PlanOptions::default()
    };
    let p = plan(chain, nominal, &opts, &cal()).unwrap();
    assert_eq!(p.poses.len(), 15);
    let ranges = plan_ranges(chain, margin).unwrap();
    for set in [&p.poses, &p.candidates] {
        for i in 0..set.len() {
            let q = set.joints(i);
            for (j, joint) in chain.joints().iter().enumerate() {
                let l = joint.limit.unwrap();
                assert!(
                    q[j] >= l.lower + margin && q[j] <= l.upper - margin,
                    "{}",
                    joint.name
                );
                assert!(q[j] >= ranges[j].0 && q[j] <= ranges[j].1);
            }
            assert!(kin.tool_position(q).z <= z[50]);
        }
    }
    assert!(p.criterion >= p.greedy_criterion);
    // Seeded: the same seed gives the same poses, another seed other poses.
    let again = plan(chain, nominal, &opts, &cal()).unwrap();
    assert_eq!(again.poses.q(), p.poses.q());
    let other = plan(
        chain,
        nominal,
        &PlanOptions {
            seed: 5,
            ..opts.clone()
        },
        &cal(),
    )
    .unwrap();
    assert_ne!(other.poses.q(), p.poses.q());
    // A margin that leaves nothing is refused, naming the joint.
    let e = plan_ranges(chain, 4.0).unwrap_err().to_string();
    assert!(e.contains("left_s0"), "{e}");
}

#[test]
fn planned_poses_beat_random_ones() {
    // Small (debug build): 300 candidates, 4 noise draws; the README's figures come
    // from the plan_study example (2000 candidates, 20 draws).
    let robot = paper_robot(&Urdf::baxter(), false).unwrap();
    let opts = PlanOptions {
        poses: 40,
        candidates: 300,
        seed: 1,
        ..PlanOptions::default()
    };
    let s =
        urdfcal::plan::study::planned_vs_random(&robot, &opts, &cal(), 1e-3, 4, 200, 1).unwrap();
    assert!(s.bound_ratio() < 0.95, "bound ratio {}", s.bound_ratio());
    assert!(s.ratio() < 0.95, "ratio {}", s.ratio());
}
