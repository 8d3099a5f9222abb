//! Identifiability analysis: exact dependencies, zero columns, scaling and permutation
//! invariance, too few rows, near-dependencies, and the arm model's along-axis parameter.

use crate::lm_common::{identifiable_params, stacked, Arm, Param};
use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::params::identifiability::{analyse, FixReason, IdentError, IdentOptions, IdentReport};

fn random_matrix(m: usize, n: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DMatrix::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0))
}

fn names(n: usize) -> Vec<String> {
    (0..n).map(|k| format!("p{k}")).collect()
}

fn run(j: &DMatrix<f64>, priority: &[usize]) -> IdentReport {
    analyse(j, &names(j.ncols()), priority, &IdentOptions::default()).unwrap()
}

fn fixed(rep: &IdentReport) -> Vec<usize> {
    rep.fixed.iter().map(|f| f.index).collect()
}

#[test]
fn exact_duplicate_fixes_the_higher_priority_column() {
    let mut j = random_matrix(20, 5, 1);
    let c1 = j.column(1).into_owned();
    j.set_column(4, &c1);
    let rep = run(&j, &[4, 1, 0, 2, 3]);
    assert_eq!(rep.rank, 4);
    assert_eq!(fixed(&rep), vec![4]);
    assert_eq!(rep.kept, vec![0, 1, 2, 3]);
    let f = &rep.fixed[0];
    assert_eq!(f.reason, FixReason::InSpan);
    assert_eq!(f.in_span_of.len(), 1);
    assert_eq!(f.in_span_of[0].index, 1);
    assert!((f.in_span_of[0].coefficient - 1.0).abs() < 1e-12);
    assert!(f.distance < 1e-14);
    assert!(f.message.contains("in the span of p1"), "{}", f.message);
    // The deficiency is (e4 − e1)/√2; P has ½ on both diagonals.
    let d = &rep.deficiencies[0].components;
    assert_eq!(d.len(), 2);
    assert!(d
        .iter()
        .all(|c| (c.coefficient.abs() - 0.5f64.sqrt()).abs() < 1e-12));
    assert!((rep.params[1].null_space_share - 0.5).abs() < 1e-12);
    assert_eq!(rep.params[1].confounded_with, vec![4]);
    assert_eq!(rep.params[4].confounded_with, vec![1]);
    for k in [0, 2, 3] {
        assert!(rep.params[k].null_space_share < 1e-20);
        assert!(rep.params[k].confounded_with.is_empty());
    }
    // Reversed priority between the two: the other one is fixed.
    assert_eq!(fixed(&run(&j, &[1, 4, 0, 2, 3])), vec![1]);
}

#[test]
fn linear_combination_of_two_columns() {
    let mut j = random_matrix(30, 5, 2);
    let comb = j.column(0) * 2.0 - j.column(2) * 0.5;
    j.set_column(3, &comb);
    let rep = run(&j, &[3, 0, 1, 2, 4]);
    assert_eq!(rep.rank, 4);
    assert_eq!(fixed(&rep), vec![3]);
    // In unit-norm columns: c_k = a_k |J e_k| / |J e_3|.
    let norm = |k: usize| j.column(k).norm();
    let expect = [(0, 2.0 * norm(0) / norm(3)), (2, -0.5 * norm(2) / norm(3))];
    let got = &rep.fixed[0].in_span_of;
    assert_eq!(got.len(), 2);
    for (k, c) in expect {
        let g = got.iter().find(|x| x.index == k).unwrap();
        assert!(
            (g.coefficient - c).abs() < 1e-12,
            "{k}: {} vs {c}",
            g.coefficient
        );
    }
    // Column 1 and 4 are independent of everything.
    assert!(rep.params[1].confounded_with.is_empty() && rep.params[4].confounded_with.is_empty());
    let mut conf = rep.params[3].confounded_with.clone();
    conf.sort();
    assert_eq!(conf, vec![0, 2]);
    // With column 0 first, column 0 is fixed instead (it is in the span of 2 and 3).
    let rep0 = run(&j, &[0, 3, 1, 2, 4]);
    assert_eq!(fixed(&rep0), vec![0]);
    // A column that is independent is never fixed, even at the head of the priority.
    assert_eq!(fixed(&run(&j, &[1, 4, 3, 0, 2])), vec![3]);
}

#[test]
fn zero_column_is_fixed_wherever_it_stands() {
    let mut j = random_matrix(15, 4, 3);
    j.column_mut(2).fill(0.0);
    let rep = run(&j, &[0, 1, 3, 2]);
    assert_eq!(rep.rank, 3);
    assert_eq!(rep.zero_columns, vec![2]);
    assert_eq!(fixed(&rep), vec![2]);
    assert_eq!(rep.fixed[0].reason, FixReason::ZeroColumn);
    assert!((rep.params[2].null_space_share - 1.0).abs() < 1e-12);
    assert!(rep.params[2].confounded_with.is_empty());
    // A column at 1e-14 of the others counts as zero as well.
    let mut j2 = j.clone();
    j2.set_column(2, &(random_matrix(15, 1, 4).column(0) * 1e-14));
    assert_eq!(fixed(&run(&j2, &[0, 1, 3, 2])), vec![2]);
}

/// Duplicate + combination + near-dependency, the test bed for invariances.
fn messy(seed: u64) -> DMatrix<f64> {
    let mut j = random_matrix(40, 7, seed);
    let c0 = j.column(0).into_owned();
    j.set_column(5, &(c0 * -3.0));
    let comb = j.column(1) + j.column(2) * 0.25;
    j.set_column(6, &comb);
    j
}

#[test]
fn decisions_are_invariant_to_column_scaling() {
    let j = messy(5);
    let priority = [6, 5, 0, 1, 2, 3, 4];
    let base = run(&j, &priority);
    assert_eq!(base.rank, 5);
    assert_eq!(fixed(&base), vec![6, 5]);
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for _ in 0..5 {
        let mut js = j.clone();
        for mut c in js.column_iter_mut() {
            c *= 10f64.powf(rng.random_range(-3.0..3.0));
        }
        let rep = run(&js, &priority);
        assert_eq!(rep.rank, base.rank);
        assert_eq!(fixed(&rep), fixed(&base));
        assert_eq!(rep.kept, base.kept);
        for (a, b) in rep
            .singular_values
            .iter()
            .zip(&base.singular_values)
            .take(rep.rank)
        {
            assert!(
                (a - b).abs() < 1e-12 * base.singular_values[0],
                "{a} vs {b}"
            );
        }
        for (fa, fb) in rep.fixed.iter().zip(&base.fixed) {
            for (ca, cb) in fa.in_span_of.iter().zip(&fb.in_span_of) {
                assert_eq!(ca.index, cb.index);
                assert!((ca.coefficient - cb.coefficient).abs() < 1e-10);
            }
        }
        let (ka, kb) = (
            rep.condition_number.unwrap(),
            base.condition_number.unwrap(),
        );
        assert!((ka / kb - 1.0).abs() < 1e-10);
    }
}

#[test]
fn too_few_rows_gives_rank_at_most_m() {
    let j = random_matrix(4, 7, 7);
    let priority = [6, 5, 4, 3, 2, 1, 0];
    let rep = run(&j, &priority);
    assert_eq!(rep.rank, 4);
    assert_eq!(rep.singular_values.len(), 7);
    assert_eq!(rep.fixed.len(), 3);
    // Any 4 generic columns span R⁴: the first three of the priority go.
    assert_eq!(fixed(&rep), vec![6, 5, 4]);
    assert_eq!(rep.kept, vec![0, 1, 2, 3]);
    // No rows at all: everything is a zero column.
    let rep0 = run(&DMatrix::zeros(0, 3), &[]);
    assert_eq!((rep0.rank, rep0.fixed.len()), (0, 3));
}

#[test]
fn random_full_rank_matrix_fixes_nothing() {
    let j = random_matrix(50, 8, 8);
    let rep = run(&j, &[0, 1, 2, 3, 4, 5, 6, 7]);
    assert_eq!(rep.rank, 8);
    assert!(rep.fixed.is_empty() && rep.deficiencies.is_empty());
    assert_eq!(rep.kept, (0..8).collect::<Vec<_>>());
    assert!(rep.near_unidentifiable.is_empty());
    let kappa = rep.condition_number.unwrap();
    assert!(kappa > 1.0 && kappa < 10.0, "{kappa}");
    assert!(rep
        .params
        .iter()
        .all(|p| p.null_space_share < 1e-20 && p.kept));
}

#[test]
fn output_is_deterministic_and_independent_of_column_order() {
    let j = messy(9);
    let priority = [5, 6, 0, 1, 2, 3, 4];
    let nm = names(7);
    let a = analyse(&j, &nm, &priority, &IdentOptions::default()).unwrap();
    let b = analyse(&j, &nm, &priority, &IdentOptions::default()).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    // Permute the columns (names travel with them, priority by name).
    let perm = [3, 6, 0, 5, 2, 4, 1]; // new column i = old column perm[i]
    let jp = j.select_columns(&perm);
    let np: Vec<String> = perm.iter().map(|k| nm[*k].clone()).collect();
    let pos = |old: usize| perm.iter().position(|p| *p == old).unwrap();
    let pp: Vec<usize> = priority.iter().map(|k| pos(*k)).collect();
    let c = analyse(&jp, &np, &pp, &IdentOptions::default()).unwrap();
    let by_name = |r: &IdentReport| -> (Vec<String>, Vec<String>) {
        let mut kept: Vec<String> = r.kept.iter().map(|k| r.params[*k].name.clone()).collect();
        kept.sort();
        (kept, r.fixed.iter().map(|f| f.name.clone()).collect())
    };
    assert_eq!(by_name(&a), by_name(&c));
    assert_eq!(a.rank, c.rank);
}

#[test]
fn near_dependency_is_kept_but_reported() {
    let mut j = random_matrix(40, 5, 10);
    let noise = random_matrix(40, 1, 11);
    let near = j.column(0) + noise.column(0) * 1e-4;
    j.set_column(3, &near);
    let rep = run(&j, &[3, 0, 1, 2, 4]);
    assert_eq!(rep.rank, 5);
    assert!(rep.fixed.is_empty());
    let worst = &rep.near_unidentifiable;
    assert!(worst.iter().any(|w| w.index == 3) && worst.iter().any(|w| w.index == 0));
    let w3 = worst.iter().find(|w| w.index == 3).unwrap();
    assert_eq!(w3.correlated_with[0].index, 0);
    // Inflation = 1 / distance of the unit column from the span of the others (via QR).
    let unit = |k: usize| j.column(k) / j.column(k).norm();
    let others = DMatrix::from_columns(&[unit(0), unit(1), unit(2), unit(4)]);
    let q = others.qr().q();
    let u3: DVector<f64> = unit(3);
    let dist = (&u3 - &q * (q.transpose() * &u3)).norm();
    assert!(
        (w3.inflation * dist - 1.0).abs() < 1e-6,
        "{} vs {}",
        w3.inflation,
        1.0 / dist
    );
    assert!(w3.inflation > 1e3);
}

#[test]
fn three_equal_columns_are_mutually_confounded() {
    let mut j = random_matrix(20, 5, 12);
    let c = j.column(1).into_owned();
    j.set_column(2, &(c.clone() * 2.0));
    j.set_column(4, &(c * -0.1));
    let rep = run(&j, &[4, 2, 1, 0, 3]);
    assert_eq!(rep.rank, 3);
    assert_eq!(fixed(&rep), vec![4, 2]);
    for (k, others) in [(1, vec![2, 4]), (2, vec![1, 4]), (4, vec![1, 2])] {
        assert_eq!(rep.params[k].confounded_with, others);
        assert!((rep.params[k].null_space_share - 2.0 / 3.0).abs() < 1e-12);
    }
}

#[test]
fn many_rows_take_the_qr_path_with_the_same_singular_values() {
    let mut j = random_matrix(30_000, 6, 13);
    let c = j.column(2) * 5.0 + j.column(3);
    j.set_column(5, &c);
    let rep = run(&j, &[5, 0, 1, 2, 3, 4]);
    assert_eq!((rep.rank, fixed(&rep)), (5, vec![5]));
    let mut js = j.clone();
    for mut col in js.column_iter_mut() {
        let n = col.norm();
        col /= n;
    }
    let direct = js.singular_values();
    for (a, b) in rep.singular_values.iter().zip(direct.iter()).take(5) {
        assert!((a - b).abs() < 1e-12 * direct[0], "{a} vs {b}");
    }
}

#[test]
fn arm_link_component_along_its_joint_axis_is_in_the_span_of_the_translation() {
    let mut free = identifiable_params(&[2, 1], false);
    free.push(Param::Link(0, 2));
    let (arm, truth) = Arm::random(vec![2, 1], free, 30, 0.0, 41);
    let (_, j) = stacked(&arm, &truth);
    let nm: Vec<String> = arm.free.iter().map(|p| format!("{p:?}")).collect();
    let along = nm.len() - 1;
    let mut priority = vec![along];
    priority.extend(0..along);
    let rep = analyse(&j, &nm, &priority, &IdentOptions::default()).unwrap();
    assert_eq!(rep.rank, 10);
    assert_eq!(fixed(&rep), vec![along]);
    let mut span: Vec<String> = rep.fixed[0]
        .in_span_of
        .iter()
        .map(|c| c.name.clone())
        .collect();
    span.sort();
    assert_eq!(span, vec!["Trans(0)", "Trans(1)", "Trans(2)"]);
    assert!(rep.fixed[0].distance < 1e-12);
}

#[test]
fn bad_input_is_an_error() {
    let j = random_matrix(5, 3, 14);
    let opts = IdentOptions::default();
    assert!(matches!(
        analyse(&j, &names(2), &[], &opts),
        Err(IdentError::NameCount {
            names: 2,
            columns: 3
        })
    ));
    assert!(matches!(
        analyse(&j, &names(3), &[0, 3], &opts),
        Err(IdentError::PriorityOutOfRange { index: 3, .. })
    ));
    let e = analyse(&j, &names(3), &[1, 1], &opts).unwrap_err();
    assert!(e.to_string().contains("p1"), "{e}");
    let mut jn = j.clone();
    jn[(2, 1)] = f64::NAN;
    let e = analyse(&jn, &names(3), &[], &opts).unwrap_err();
    assert!(e.to_string().contains("row 2, column 1 = p1"), "{e}");
    let bad = IdentOptions {
        rank_tol: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        analyse(&j, &names(3), &[], &bad),
        Err(IdentError::InvalidOption { .. })
    ));
}
