use crate::common::*;
use nalgebra::{DMatrix, Matrix3xX, Vector3};
use rand::RngExt;
use urdfcal::model::compliance::ComplianceModel;
use urdfcal::model::gravity::{gravity_torques, Payload};
use urdfcal::model::{Chain, Layout};
use urdfcal::urdf::Urdf;

pub fn gravity_robot() -> Urdf {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gravity_robot.urdf");
    Urdf::from_file(&path).expect("gravity robot parses")
}

/// Random geometry (±5 mm, ±20 mrad), compliances in [0.5, 3]e-3 rad/(N·m) and a
/// payload of 1.3 kg.
fn random_full(rng: &mut rand_chacha::ChaCha8Rng, chain: &Chain) -> Vec<f64> {
    let layout = chain.layout();
    let mut p = random_params(rng, chain, 5e-3, 0.02);
    for j in 0..chain.dof() {
        p[layout.compliance(j)] = rng.random_range(0.5e-3..3e-3);
    }
    p[layout.payload_mass()] = 1.3;
    p
}

/// τ by `model::gravity` (the Pinocchio-checked path), payload mass from the vector.
fn torques_ref(
    urdf: &Urdf,
    chain: &Chain,
    p: &[f64],
    q: &[f64],
    g: Vector3<f64>,
    point: Option<Vector3<f64>>,
) -> Vec<f64> {
    let m = p[chain.layout().payload_mass()];
    gravity_torques(urdf, chain, p, q, g, Some(Payload { mass: m, point })).unwrap()
}

/// The compliant tool point the independent way: rigid FK at `q − C τ(q)`.
fn position_ref(
    urdf: &Urdf,
    chain: &Chain,
    p: &[f64],
    q: &[f64],
    g: Vector3<f64>,
    point: Option<Vector3<f64>>,
) -> Vector3<f64> {
    let l: Layout = chain.layout();
    let tau = torques_ref(urdf, chain, p, q, g, point);
    let qd: Vec<f64> = (0..q.len())
        .map(|i| q[i] - p[l.compliance(i)] * tau[i])
        .collect();
    chain.kinematics(p).tool_position(&qd)
}

fn step(layout: Layout, i: usize) -> f64 {
    if i >= layout.payload_mass() {
        1e-4
    } else if i >= layout.compliance(0) {
        1e-7
    } else {
        1e-6
    }
}

struct Worst {
    tau: f64,
    tau_q: f64,
    pos: f64,
    tau_value: f64,
}

fn check_case(urdf: &Urdf, base: &str, tip: &str, point: Option<Vector3<f64>>, seed: u64) -> Worst {
    let chain = Chain::new(urdf, base, tip).unwrap();
    let layout = chain.layout();
    let g = Vector3::new(0.3, -0.4, -9.81);
    let model = ComplianceModel::new(urdf, &chain, g, point).unwrap();
    let mut rng = rng(seed);
    let mut w = Worst {
        tau: 0.0,
        tau_q: 0.0,
        pos: 0.0,
        tau_value: 0.0,
    };
    for _ in 0..5 {
        let p = random_full(&mut rng, &chain);
        let q = random_q(&mut rng, chain.dof(), 1.5);
        let kin = chain.kinematics(&p);
        // τ: the compliance code against model::gravity.
        let tau_ref = torques_ref(urdf, &chain, &p, &q, g, point);
        let mut tau = Vec::new();
        let mut dtau = DMatrix::zeros(0, 0);
        model.torque_jacobian(&kin, &p, &q, &mut tau, &mut dtau);
        for (a, b) in tau.iter().zip(&tau_ref) {
            w.tau_value = w.tau_value.max((a - b).abs() / (1.0 + b.abs()));
        }
        // ∂τ/∂x against central differences of model::gravity.
        for c in 0..layout.len() {
            let h = step(layout, c);
            let (mut hi, mut lo) = (p.clone(), p.clone());
            hi[c] += h;
            lo[c] -= h;
            let th = torques_ref(urdf, &chain, &hi, &q, g, point);
            let tl = torques_ref(urdf, &chain, &lo, &q, g, point);
            for i in 0..chain.dof() {
                let fd = (th[i] - tl[i]) / (2.0 * h);
                let e = (dtau[(i, c)] - fd).abs() / (1.0 + fd.abs());
                assert!(
                    e < 1e-6,
                    "{base}->{tip} dτ{i}/dx{c}: {} vs {fd}",
                    dtau[(i, c)]
                );
                w.tau = w.tau.max(e);
            }
        }
        // ∂τ/∂q (the offset columns) against central differences in q.
        for j in 0..chain.dof() {
            let h = 1e-6;
            let (mut qh, mut ql) = (q.clone(), q.clone());
            qh[j] += h;
            ql[j] -= h;
            let th = torques_ref(urdf, &chain, &p, &qh, g, point);
            let tl = torques_ref(urdf, &chain, &p, &ql, g, point);
            for i in 0..chain.dof() {
                let fd = (th[i] - tl[i]) / (2.0 * h);
                let e = (dtau[(i, layout.offset(j))] - fd).abs() / (1.0 + fd.abs());
                assert!(e < 1e-6, "{base}->{tip} dτ{i}/dq{j}");
                w.tau_q = w.tau_q.max(e);
            }
        }
        // The compliant position and its Jacobian against central differences of FK at
        // q − C τ(q).
        let mut jac = Matrix3xX::zeros(0);
        let pos = model.position_jacobian(&kin, &p, &q, &mut jac);
        assert_eq!(
            pos,
            model.tool_position(&kin, &p, &q),
            "bit-identical positions"
        );
        assert!((pos - position_ref(urdf, &chain, &p, &q, g, point)).norm() < 1e-12);
        for c in 0..layout.len() {
            let h = step(layout, c);
            let (mut hi, mut lo) = (p.clone(), p.clone());
            hi[c] += h;
            lo[c] -= h;
            let fd = (position_ref(urdf, &chain, &hi, &q, g, point)
                - position_ref(urdf, &chain, &lo, &q, g, point))
                / (2.0 * h);
            let a = jac.column(c);
            let e = (a - fd).norm() / (1.0 + fd.norm());
            assert!(e < 1e-6, "{base}->{tip} dp/dx{c}: {a:?} vs {fd:?}");
            w.pos = w.pos.max(e);
        }
    }
    w
}

#[test]
fn compliance_jacobians_match_finite_differences() {
    let cases: Vec<(Urdf, &str, &str, Option<Vector3<f64>>)> = vec![
        (gravity_robot(), "world", "tool_link", None),
        (
            gravity_robot(),
            "world",
            "tool_link",
            Some(Vector3::new(0.02, -0.01, 0.05)),
        ),
        (Urdf::baxter(), "base", "left_hand_link", None),
        (
            Urdf::baxter(),
            "base",
            "right_hand_link",
            Some(Vector3::new(0.0, 0.0, 0.1)),
        ),
    ];
    let mut all = Worst {
        tau: 0.0,
        tau_q: 0.0,
        pos: 0.0,
        tau_value: 0.0,
    };
    for (k, (urdf, base, tip, point)) in cases.iter().enumerate() {
        let w = check_case(urdf, base, tip, *point, 40 + k as u64);
        all.tau = all.tau.max(w.tau);
        all.tau_q = all.tau_q.max(w.tau_q);
        all.pos = all.pos.max(w.pos);
        all.tau_value = all.tau_value.max(w.tau_value);
    }
    println!(
        "worst relative error vs central differences: dτ/dx {:.2e}, dτ/dq {:.2e}, dp/dx {:.2e}; τ vs model::gravity {:.2e}",
        all.tau, all.tau_q, all.pos, all.tau_value
    );
    assert!(all.tau_value < 1e-12);
}
