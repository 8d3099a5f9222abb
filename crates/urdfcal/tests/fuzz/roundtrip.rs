//! The property tests of `apply` on the corpus URDFs and on random valid trees:
//!
//! - a generated file parses to the model it was generated from;
//! - no corrections (or corrections equal to the current values) give the file back
//!   byte for byte;
//! - corrections (random decimal origins, some parts left out, on random movable and
//!   fixed joints) re-read give the FK of the in-memory model with those origins,
//!   to 1e-9;
//! - the edits of a calibration (`origin_edits` of perturbed parameters), written and
//!   re-read, give the FK of the perturbed parameters to the precision of the 9
//!   written decimals.

use nalgebra::{Isometry3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};
use urdfcal::model::patch::origin_edits;
use urdfcal::model::{Chain, Motion};
use urdfcal::urdf::{patch, Corrections, OriginCorrection, Urdf};

use super::engine::{corpus, fnv, Settings};
use super::gen_urdf::{random_urdf, Generated};
use super::targets::{decimal, same_except_origins};

/// Cases at least, whatever the time budget.
const MIN_CASES: usize = 30;

/// Runs `case` on the corpus URDFs, then on random trees until the time budget is
/// spent (at least [`MIN_CASES`] of them); prints the count.
fn for_urdfs(what: &str, case: impl Fn(&str, &Urdf, Option<&Generated>, &mut ChaCha8Rng) -> usize) {
    let s = Settings::from_env();
    let seed = s.seed ^ fnv(what.as_bytes());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut n = 0;
    let mut checks = 0;
    for (name, bytes) in corpus("urdf") {
        let text = String::from_utf8(bytes).unwrap();
        let u = Urdf::parse(&text, &name).unwrap();
        checks += case(&text, &u, None, &mut rng);
        n += 1;
    }
    let start = Instant::now();
    let budget = Duration::from_secs_f64(s.secs / 4.0);
    let mut generated = 0;
    while generated < MIN_CASES || start.elapsed() < budget {
        let g = random_urdf(&mut rng);
        let u = Urdf::parse(&g.text, "generated.urdf")
            .unwrap_or_else(|e| panic!("a generated URDF is refused: {e}\n{}", g.text));
        checks += case(&g.text, &u, Some(&g), &mut rng);
        generated += 1;
        n += 1;
    }
    println!(
        "{what}: seed {seed} (URDFCAL_FUZZ_SEED={}), {n} URDFs ({generated} generated), \
         {checks} checks in {:.1} s",
        s.seed,
        start.elapsed().as_secs_f64()
    );
}

#[test]
fn prop_generated_urdfs_parse_to_their_model() {
    for_urdfs("parse", |text, u, g, _| {
        let Some(g) = g else { return 0 };
        let names: Vec<&str> = u.links.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, g.links, "{text}");
        assert_eq!(u.joints.len(), g.joints.len(), "{text}");
        for (j, w) in u.joints.iter().zip(&g.joints) {
            let ctx = || format!("joint {}\n{text}", w.name);
            assert_eq!(
                (j.name.as_str(), j.kind, j.parent.as_str(), j.child.as_str()),
                (w.name.as_str(), w.kind, w.parent.as_str(), w.child.as_str()),
                "{}",
                ctx()
            );
            assert_eq!(j.origin.xyz, Vector3::from(w.xyz()), "{}", ctx());
            assert_eq!(j.origin.rpy, Vector3::from(w.rpy()), "{}", ctx());
            let axis = w
                .axis
                .map_or(Vector3::x(), |a| Vector3::from(a).normalize());
            assert!((j.axis.into_inner() - axis).amax() < 1e-15, "{}", ctx());
            assert_eq!(j.limit.map(|l| (l.lower, l.upper)), w.limit, "{}", ctx());
        }
        u.joints.len()
    });
}

#[test]
fn prop_apply_without_corrections_is_byte_for_byte() {
    for_urdfs("identity", |text, u, _, _| {
        let none = Corrections::default().edits(u).unwrap();
        assert!(none.is_empty());
        assert_eq!(patch(u, &none).unwrap(), text);
        // Corrections stating every current origin (a report of an unchanged robot).
        let current = Corrections {
            origins: u
                .joints
                .iter()
                .map(|j| {
                    let c = OriginCorrection {
                        xyz: Some(j.origin.xyz.into()),
                        rpy: Some(j.origin.rpy.into()),
                    };
                    (j.name.clone(), c)
                })
                .collect(),
        };
        assert_eq!(patch(u, &current.edits(u).unwrap()).unwrap(), text);
        2
    });
}

/// Chains from each root (at most 2) to its leaves (at most 4).
fn chains(u: &Urdf) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for root in u.root_links().into_iter().take(2) {
        for tip in u.leaves_below(root).into_iter().take(4) {
            if Chain::new(u, root, &tip).is_ok() {
                out.push((root.to_string(), tip));
            }
        }
    }
    out
}

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| match j.motion {
            Motion::Revolute => rng.random_range(-3.2..3.2),
            Motion::Prismatic => rng.random_range(-0.5..0.5),
        })
        .collect()
}

fn distance(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

#[test]
fn prop_corrections_give_the_fk_they_promise() {
    for_urdfs("corrections", |_, u, _, rng| {
        if u.joints.is_empty() {
            return 0;
        }
        let mut origins = BTreeMap::new();
        for _ in 0..rng.random_range(1..=4) {
            let j = &u.joints[rng.random_range(0..u.joints.len())];
            let d = rng.random_range(0..=9);
            let xyz = [0; 3].map(|_| decimal(rng, 1.5, d));
            let rpy = [0; 3].map(|_| decimal(rng, 3.2, d));
            let c = match rng.random_range(0..3) {
                0 => OriginCorrection {
                    xyz: Some(xyz),
                    rpy: None,
                },
                1 => OriginCorrection {
                    xyz: None,
                    rpy: Some(rpy),
                },
                _ => OriginCorrection {
                    xyz: Some(xyz),
                    rpy: Some(rpy),
                },
            };
            origins.insert(j.name.clone(), c);
        }
        let corrections = Corrections { origins };
        let edits = corrections.edits(u).unwrap();
        let text = patch(u, &edits).unwrap();
        let re = Urdf::parse(&text, "patched.urdf").unwrap();
        same_except_origins(u, &re, &edits).unwrap();
        // The model the corrections promise, built in memory.
        let mut promised = u.clone();
        for e in &edits {
            let j = promised
                .joints
                .iter_mut()
                .find(|j| j.name == e.joint)
                .unwrap();
            j.origin = e.origin;
        }
        let mut checks = 0;
        for (base, tip) in chains(u) {
            let c_re = Chain::new(&re, &base, &tip).unwrap();
            let c_pr = Chain::new(&promised, &base, &tip).unwrap();
            let tool = Vector3::new(0.01, 0.02, 0.1);
            let k_re = c_re.kinematics(c_re.nominal_params(tool).as_slice());
            let k_pr = c_pr.kinematics(c_pr.nominal_params(tool).as_slice());
            for _ in 0..5 {
                let q = random_q(&c_re, rng);
                let (dt, dr) = distance(&k_re.world_from_tip(&q), &k_pr.world_from_tip(&q));
                assert!(
                    dt < 1e-9 && dr < 1e-9,
                    "{base} -> {tip}: {dt:e} m, {dr:e} rad\n{corrections:?}\n{text}"
                );
                checks += 1;
            }
        }
        checks
    });
}

#[test]
fn prop_calibration_edits_give_the_fk_they_promise() {
    for_urdfs("origin_edits", |_, u, _, rng| {
        let mut checks = 0;
        for (base, tip) in chains(u).into_iter().take(2) {
            let chain = Chain::new(u, &base, &tip).unwrap();
            let tool = Vector3::new(0.01, 0.02, 0.1);
            let nominal = chain.nominal_params(tool);
            let lay = chain.layout();
            let mut p = nominal.clone();
            for j in 0..chain.dof() {
                for k in 0..3 {
                    p[lay.origin_xyz(j) + k] += rng.random_range(-0.01..0.01);
                    p[lay.dphi(j) + k] += rng.random_range(-0.01..0.01);
                }
                p[lay.offset(j)] += rng.random_range(-0.01..0.01);
            }
            let edits = origin_edits(&chain, &nominal, &p);
            assert_eq!(edits.len(), chain.dof());
            let text = patch(u, &edits).unwrap();
            let re = Urdf::parse(&text, "calibrated.urdf").unwrap();
            let c2 = Chain::new(&re, &base, &tip).unwrap();
            let k2 = c2.kinematics(c2.nominal_params(tool).as_slice());
            let k1 = chain.kinematics(p.as_slice());
            // Each written number is within 5e-10 of the exact one: per joint 5e-10·√3
            // in translation and at most 3·5e-10 rad in rotation, times the distance
            // to the tip.
            let reach: f64 = 1.0
                + tool.norm()
                + u.joints
                    .iter()
                    .map(|j| j.origin.xyz.norm() + 0.05)
                    .sum::<f64>();
            let n = chain.dof() as f64;
            for _ in 0..5 {
                let q = random_q(&chain, rng);
                let travel: f64 = q.iter().map(|v| v.abs()).sum();
                let tol_t = 5e-10 * n * (3f64.sqrt() + 3.0 * (reach + travel));
                let tol_r = 5e-10 * 3.0 * n + 1e-12;
                let (dt, dr) = distance(&k1.world_from_tip(&q), &k2.world_from_tip(&q));
                assert!(
                    dt <= tol_t && dr <= tol_r,
                    "{base} -> {tip}: {dt:e} m (tol {tol_t:e}), {dr:e} rad (tol {tol_r:e})"
                );
                checks += 1;
            }
        }
        checks
    });
}
