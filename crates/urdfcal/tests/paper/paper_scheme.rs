//! The paper's parameter extraction (§2, Table 3), checked against the kinematics.
//!
//! * Baxter's left arm fixes z, y, x, y, x, y, x for s0..w2 (Table 3's "×" marks),
//!   17 identifiable positions with the tool point, 38 = 14 + 24 parameters.
//! * The test robot (non-aligned axes) fixes the largest component and says so.
//! * The claim behind the scheme: sliding a joint origin along its axis, compensated in
//!   the next joint's origin (or the tool point), leaves the tool position unchanged;
//!   the 17-column position Jacobian over 150 random poses has rank 17, and adding any
//!   fixed coordinate makes it rank-deficient (singular values from
//!   `urdfcal::params::identifiability::singular_values`, not nalgebra's).

use nalgebra::{DMatrix, DVector, Matrix3xX, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::model::{Chain, Motion};
use urdfcal::params::scheme::paper_scheme;
use urdfcal::params::Registry;
use urdfcal::sim::paper::{TABLE3_FIXED_AXIS, TIP};
use urdfcal::urdf::rpy::rotation_from_rpy;
use urdfcal::urdf::Urdf;

fn test_robot() -> Chain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_robot.urdf");
    let urdf = Urdf::from_file(std::path::Path::new(path)).unwrap();
    Chain::new(&urdf, "world", "tool_link").unwrap()
}

fn paper_chain() -> Chain {
    Chain::new(&Urdf::baxter(), "base", TIP).unwrap()
}

/// Uniform joint vectors within the limits ([-π, π] without limits).
fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| match (j.limit, j.continuous) {
            (Some(l), false) if l.upper > l.lower => rng.random_range(l.lower..l.upper),
            _ => rng.random_range(-3.1..3.1),
        })
        .collect()
}

/// The stacked position Jacobian columns `cols` over `n` random poses (3n x cols).
fn stacked_jacobian(
    chain: &Chain,
    params: &DVector<f64>,
    cols: &[usize],
    n: usize,
) -> DMatrix<f64> {
    let kin = chain.kinematics(params.as_slice());
    let mut rng = ChaCha8Rng::seed_from_u64(150);
    let mut jac = Matrix3xX::zeros(params.len());
    let mut h = DMatrix::zeros(3 * n, cols.len());
    for i in 0..n {
        let q = random_q(chain, &mut rng);
        kin.position_jacobian(&q, &mut jac);
        for (c, &k) in cols.iter().enumerate() {
            for r in 0..3 {
                h[(3 * i + r, c)] = jac[(r, k)];
            }
        }
    }
    h
}

/// Singular values relative to the largest, descending.
fn relative_singular_values(h: &DMatrix<f64>) -> Vec<f64> {
    let s = urdfcal::params::identifiability::singular_values(h);
    s.iter().map(|v| v / s[0]).collect()
}

#[test]
fn baxter_fixes_table3_coordinates_and_counts_38() {
    for chain in [Chain::baxter_left_arm(), paper_chain()] {
        let s = paper_scheme(&chain);
        let fixed: Vec<usize> = s.rows.iter().map(|r| r.fixed).collect();
        // z, y, x, y, x, y, x for s0..w2.
        assert_eq!(fixed, TABLE3_FIXED_AXIS.to_vec());
        assert_eq!(fixed, vec![2, 1, 0, 1, 0, 1, 0]);
        assert!(
            s.rows.iter().all(|r| r.aligned),
            "Baxter's axes are aligned"
        );
        assert_eq!(s.n_orientation, 14);
        assert_eq!(s.n_position, 24);
        assert_eq!(s.n_orientation + s.n_position, 38);
        assert_eq!(s.identifiable.len(), 17);
        assert_eq!(s.fixed.len(), 7);
        let reg = Registry::new(&chain);
        let names: Vec<&str> = s
            .identifiable
            .iter()
            .map(|&i| reg.params[i].name.as_str())
            .collect();
        assert_eq!(
            names,
            [
                "left_s0.origin.x",
                "left_s0.origin.y",
                "left_s1.origin.x",
                "left_s1.origin.z",
                "left_e0.origin.y",
                "left_e0.origin.z",
                "left_e1.origin.x",
                "left_e1.origin.z",
                "left_w0.origin.y",
                "left_w0.origin.z",
                "left_w1.origin.x",
                "left_w1.origin.z",
                "left_w2.origin.y",
                "left_w2.origin.z",
                "tool.x",
                "tool.y",
                "tool.z",
            ]
        );
        // Fixed and identifiable are disjoint and together all translations + tool.
        let lay = chain.layout();
        let mut all: Vec<usize> = s.identifiable.iter().chain(&s.fixed).copied().collect();
        all.sort_unstable();
        let mut want: Vec<usize> = (0..7)
            .flat_map(|j| lay.origin_xyz(j)..lay.origin_xyz(j) + 3)
            .collect();
        want.extend(lay.tool()..lay.tool() + 3);
        assert_eq!(all, want);
    }
}

#[test]
fn test_robot_fixes_largest_component_and_says_so() {
    let chain = test_robot();
    let s = paper_scheme(&chain);
    assert_eq!(s.rows.len(), 6);
    for (row, cj) in s.rows.iter().zip(chain.joints()) {
        // Independent: the axis in the parent frame from the URDF rpy.
        let v = rotation_from_rpy(&cj.origin.rpy) * cj.axis.into_inner();
        for k in 0..3 {
            assert!(
                (row.axis_in_parent[k] - v[k]).abs() < 1e-12,
                "{}",
                row.joint
            );
        }
        let big = v.iter().map(|c| c.abs()).fold(0.0, f64::max);
        assert_eq!(
            v[row.fixed].abs(),
            big,
            "{}: fixes the largest component",
            row.joint
        );
        let aligned = v.iter().filter(|c| c.abs() > 1e-9).count() == 1;
        assert_eq!(row.aligned, aligned, "{}", row.joint);
    }
    assert!(
        s.rows.iter().any(|r| !r.aligned),
        "the test robot has tilted axes"
    );
    // j3 is prismatic: its whole origin is fixed (it is redundant with j4's in all three
    // directions); the five revolute joints fix one coordinate each.
    for (row, cj) in s.rows.iter().zip(chain.joints()) {
        assert_eq!(row.prismatic, cj.motion == Motion::Prismatic);
        assert_eq!(
            row.free.len(),
            if row.prismatic { 0 } else { 2 },
            "{}",
            row.joint
        );
    }
    assert_eq!(s.fixed.len(), 5 + 3);
    assert_eq!(s.identifiable.len(), 3 * 6 + 3 - 8);
}

/// `t_i += δ·C_i a_i`, `t_{i+1} -= δ·Pᵀ a_i` (`P` the fixed joints folded between),
/// or `tool -= δ·Lᵀ a_i` for the last joint (`L = last_from_tip`).
fn slide(
    chain: &Chain,
    params: &DVector<f64>,
    i: usize,
    delta: f64,
    compensate: bool,
) -> DVector<f64> {
    let lay = chain.layout();
    let cj = &chain.joints()[i];
    let a = cj.axis.into_inner();
    let mut p = params.clone();
    let along = rotation_from_rpy(&cj.origin.rpy) * a * delta;
    for k in 0..3 {
        p[lay.origin_xyz(i) + k] += along[k];
    }
    if compensate {
        let (slot, rot) = if i + 1 < chain.dof() {
            (
                lay.origin_xyz(i + 1),
                chain.joints()[i + 1].prev_from_parent.rotation,
            )
        } else {
            (lay.tool(), chain.last_from_tip().rotation)
        };
        let back: Vector3<f64> = rot.inverse() * a * delta;
        for k in 0..3 {
            p[slot + k] -= back[k];
        }
    }
    p
}

#[test]
fn sliding_an_origin_along_its_axis_is_invisible() {
    for chain in [Chain::baxter_left_arm(), paper_chain(), test_robot()] {
        let nominal = chain.nominal_params(Vector3::new(0.003, 0.004, 0.162));
        let k0 = chain.kinematics(nominal.as_slice());
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for i in 0..chain.dof() {
            let moved = slide(&chain, &nominal, i, 0.05, true);
            let uncompensated = slide(&chain, &nominal, i, 0.05, false);
            let k1 = chain.kinematics(moved.as_slice());
            let k2 = chain.kinematics(uncompensated.as_slice());
            let mut worst_uncompensated: f64 = 0.0;
            for _ in 0..20 {
                let q = random_q(&chain, &mut rng);
                let d = (k1.tool_position(&q) - k0.tool_position(&q)).norm();
                assert!(
                    d < 1e-12,
                    "{} joint {}: moved tool by {d}",
                    chain.tip_link(),
                    chain.joints()[i].name
                );
                if i + 1 < chain.dof() {
                    // Every frame after the next joint's origin is unchanged too.
                    let a = k0.world_from_tip(&q);
                    let b = k1.world_from_tip(&q);
                    assert!((a.translation.vector - b.translation.vector).norm() < 1e-12);
                    assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
                }
                worst_uncompensated =
                    worst_uncompensated.max((k2.tool_position(&q) - k0.tool_position(&q)).norm());
            }
            // Without the compensation the 50 mm slide shows (the test can fail).
            assert!(
                worst_uncompensated > 0.04,
                "{}: {worst_uncompensated}",
                chain.joints()[i].name
            );
        }
    }
}

#[test]
fn baxter_jacobian_rank_17_and_every_fixed_coordinate_is_deficient() {
    for chain in [Chain::baxter_left_arm(), paper_chain()] {
        let s = paper_scheme(&chain);
        let nominal = chain.nominal_params(Vector3::new(0.003, 0.004, 0.162));
        let h = stacked_jacobian(&chain, &nominal, &s.identifiable, 150);
        let sv = relative_singular_values(&h);
        // Measured: the smallest relative singular value is 0.297 (both tips).
        assert!(sv[16] > 1e-3, "rank 17: smallest relative σ = {:e}", sv[16]);
        for &f in &s.fixed {
            let mut cols = s.identifiable.clone();
            cols.push(f);
            let sv = relative_singular_values(&stacked_jacobian(&chain, &nominal, &cols, 150));
            assert!(
                sv[17] < 1e-12,
                "adding {f}: smallest relative σ = {:e}",
                sv[17]
            );
            assert!(sv[16] > 1e-3);
        }
        // Swapping a free coordinate for its joint's fixed one loses rank as well.
        let mut cols = s.identifiable.clone();
        cols[0] = s.fixed[0];
        cols.sort_unstable();
        let sv = relative_singular_values(&stacked_jacobian(&chain, &nominal, &cols, 150));
        assert!(sv[16] < 1e-12, "s0 y and z: {:e}", sv[16]);
    }
}

/// Found by this test: with one fixed coordinate per joint the prismatic j3 left two
/// null directions (rank 13 of 15, relative σ 1.4e-16); fixed by fixing its whole origin.
#[test]
fn test_robot_identifiable_columns_have_full_rank() {
    let chain = test_robot();
    let s = paper_scheme(&chain);
    let nominal = chain.nominal_params(Vector3::new(0.01, 0.02, 0.03));
    let h = stacked_jacobian(&chain, &nominal, &s.identifiable, 150);
    let sv = relative_singular_values(&h);
    let n = s.identifiable.len();
    let prismatic: Vec<&str> = chain
        .joints()
        .iter()
        .filter(|j| j.motion == Motion::Prismatic)
        .map(|j| j.name.as_str())
        .collect();
    assert!(
        sv[n - 1] > 1e-6,
        "{n} identifiable columns, relative σ {:?} (prismatic joints: {prismatic:?})",
        sv.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>()
    );
    // Any further coordinate is redundant.
    for &f in &s.fixed {
        let mut cols = s.identifiable.clone();
        cols.push(f);
        let sv = relative_singular_values(&stacked_jacobian(&chain, &nominal, &cols, 150));
        assert!(sv[n] < 1e-12, "adding {f}: {:e}", sv[n]);
    }
}
