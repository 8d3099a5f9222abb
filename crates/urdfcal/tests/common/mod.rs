//! Test helpers: hand-built URDFs, a naive forward kinematics and random vectors.
#![allow(dead_code)]
// The URDF numbers (1.57079632679, 0.7854) are what the file says, not π/2, π/4.
#![allow(clippy::approx_constant)]

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::model::{Chain, Layout};
use urdfcal::urdf::{Joint, JointKind, Limit, Link, Loc, Mimic, Origin, OriginLoc, Urdf};

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A `Urdf` built in memory (no source text).
pub struct Builder {
    urdf: Urdf,
}

impl Builder {
    pub fn new(name: &str) -> Builder {
        Builder {
            urdf: Urdf::in_memory(name, &format!("{name}.urdf"), vec![], vec![]),
        }
    }

    pub fn link(mut self, name: &str) -> Builder {
        self.urdf.links.push(Link {
            name: name.into(),
            inertial: None,
            loc: Loc::default(),
        });
        self
    }

    /// Adds a joint and its child link (if not yet there).
    #[allow(clippy::too_many_arguments)]
    pub fn joint(
        mut self,
        name: &str,
        kind: JointKind,
        parent: &str,
        child: &str,
        xyz: [f64; 3],
        rpy: [f64; 3],
        axis: [f64; 3],
    ) -> Builder {
        if self.urdf.link(child).is_none() {
            self = self.link(child);
        }
        let line = 10 + self.urdf.joints.len() as u32;
        self.urdf.joints.push(Joint {
            name: name.into(),
            kind,
            parent: parent.into(),
            child: child.into(),
            origin: Origin {
                xyz: Vector3::from(xyz),
                rpy: Vector3::from(rpy),
            },
            axis: Unit::new_normalize(Vector3::from(axis)),
            limit: kind.is_movable().then_some(Limit {
                lower: -2.0,
                upper: 2.0,
                effort: 10.0,
                velocity: 1.0,
            }),
            mimic: None,
            loc: Loc::at(line, 3),
            origin_loc: OriginLoc::default(),
        });
        self
    }

    pub fn mimic(mut self, of: &str) -> Builder {
        let j = self.urdf.joints.last_mut().unwrap();
        j.mimic = Some(Mimic {
            joint: of.into(),
            multiplier: -1.0,
            offset: 0.0,
        });
        self
    }

    pub fn build(self) -> Urdf {
        self.urdf
    }
}

const Z: [f64; 3] = [0.0, 0.0, 1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];
const O: [f64; 3] = [0.0, 0.0, 0.0];
const H: f64 = 1.57079632679;

/// Baxter's left arm (and a stub of the rest) from the numbers of `baxter.urdf`.
pub fn baxter_by_hand() -> Urdf {
    use JointKind::*;
    Builder::new("baxter_by_hand")
        .link("base")
        .joint("torso_t0", Fixed, "base", "torso", O, O, X)
        .joint(
            "head_pan",
            Revolute,
            "torso",
            "head",
            [0.06, 0.0, 0.686],
            O,
            Z,
        )
        .joint(
            "left_torso_arm_mount",
            Fixed,
            "torso",
            "left_arm_mount",
            [0.024645, 0.219645, 0.118588],
            [0.0, 0.0, 0.7854],
            X,
        )
        .joint(
            "left_s0",
            Revolute,
            "left_arm_mount",
            "left_upper_shoulder",
            [0.055695, 0.0, 0.011038],
            O,
            Z,
        )
        .joint(
            "left_s1",
            Revolute,
            "left_upper_shoulder",
            "left_lower_shoulder",
            [0.069, 0.0, 0.27035],
            [-H, 0.0, 0.0],
            Z,
        )
        .joint(
            "left_e0",
            Revolute,
            "left_lower_shoulder",
            "left_upper_elbow",
            [0.102, 0.0, 0.0],
            [H, 0.0, H],
            Z,
        )
        .joint(
            "left_e0_fixed",
            Fixed,
            "left_lower_shoulder",
            "left_upper_elbow_visual",
            [0.107, 0.0, 0.0],
            [H, 0.0, H],
            Z,
        )
        .joint(
            "left_e1",
            Revolute,
            "left_upper_elbow",
            "left_lower_elbow",
            [0.069, 0.0, 0.26242],
            [-H, -H, 0.0],
            Z,
        )
        .joint(
            "left_w0",
            Revolute,
            "left_lower_elbow",
            "left_upper_forearm",
            [0.10359, 0.0, 0.0],
            [H, 0.0, H],
            Z,
        )
        .joint(
            "left_w1",
            Revolute,
            "left_upper_forearm",
            "left_lower_forearm",
            [0.01, 0.0, 0.2707],
            [-H, -H, 0.0],
            Z,
        )
        .joint(
            "left_w2",
            Revolute,
            "left_lower_forearm",
            "left_wrist",
            [0.115975, 0.0, 0.0],
            [H, 0.0, H],
            Z,
        )
        .joint(
            "left_hand_joint",
            Fixed,
            "left_wrist",
            "left_hand_link",
            [0.0, 0.0, 0.11355],
            O,
            Z,
        )
        .joint(
            "left_gripper_base_joint",
            Fixed,
            "left_hand_link",
            "left_gripper_base_link",
            [0.0, 0.0, 0.025],
            O,
            X,
        )
        .joint(
            "l_gripper_l_finger_joint",
            Prismatic,
            "left_gripper_base_link",
            "l_gripper_l_finger",
            [0.0, -0.0015, 0.02],
            O,
            [0.0, 1.0, 0.0],
        )
        .joint(
            "l_gripper_r_finger_joint",
            Prismatic,
            "left_gripper_base_link",
            "l_gripper_r_finger",
            [0.0, 0.0015, 0.02],
            O,
            [0.0, 1.0, 0.0],
        )
        .mimic("l_gripper_l_finger_joint")
        .build()
}

/// A robot with revolute, continuous and prismatic joints, non-axis-aligned and
/// negative axes, fixed joints before, between and after the movable ones, a pitch at
/// +π/2, and side branches with floating, planar and mimic joints.
pub fn odd_robot() -> Urdf {
    use JointKind::*;
    Builder::new("odd_robot")
        .link("world")
        .joint(
            "world_to_base",
            Fixed,
            "world",
            "base",
            [0.3, -0.2, 0.1],
            [0.0, 0.0, 0.5],
            X,
        )
        .joint(
            "base_to_plate",
            Fixed,
            "base",
            "plate",
            [0.0, 0.0, 0.05],
            [0.02, -0.01, 0.3],
            X,
        )
        .joint(
            "j1",
            Revolute,
            "plate",
            "l1",
            [0.1, 0.0, 0.2],
            [0.1, -0.2, 0.3],
            Z,
        )
        .joint(
            "f1",
            Fixed,
            "l1",
            "l1b",
            [0.0, 0.05, 0.1],
            [0.3, 0.0, 0.2],
            X,
        )
        .joint(
            "j2",
            Revolute,
            "l1b",
            "l2",
            [0.0, 0.1, 0.3],
            [-0.5, 0.4, 0.1],
            [1.0, 1.0, 0.0],
        )
        .joint(
            "j3",
            Prismatic,
            "l2",
            "l3",
            [0.2, 0.0, 0.0],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
            [0.2, -0.3, 1.0],
        )
        .joint(
            "j4",
            Continuous,
            "l3",
            "l4",
            [0.05, 0.05, 0.25],
            [3.0, 0.2, -2.9],
            [0.0, 0.0, -1.0],
        )
        .joint(
            "f2",
            Fixed,
            "l4",
            "l4b",
            [0.01, 0.0, 0.02],
            [0.0, 0.1, 0.0],
            X,
        )
        .joint(
            "f3",
            Fixed,
            "l4b",
            "l4c",
            [0.0, 0.03, 0.0],
            [0.0, 0.0, -0.4],
            X,
        )
        .joint(
            "j5",
            Revolute,
            "l4c",
            "l5",
            [0.0, 0.0, 0.15],
            [0.0, -H, 0.0],
            [0.0, 1.0, 0.0],
        )
        .joint(
            "j6",
            Prismatic,
            "l5",
            "l6",
            [0.02, 0.0, 0.1],
            [0.2, 0.0, 0.0],
            [0.0, 0.0, 1.0],
        )
        .joint(
            "f_end1",
            Fixed,
            "l6",
            "l6b",
            [0.0, 0.0, 0.07],
            [0.0, 0.0, 1.0],
            X,
        )
        .joint(
            "f_end2",
            Fixed,
            "l6b",
            "tip",
            [0.01, 0.02, 0.03],
            [0.5, -0.5, 0.5],
            X,
        )
        // side branches
        .joint("side", Fixed, "base", "side_link", [0.0, 1.0, 0.0], O, X)
        .joint("mimic_j", Revolute, "l2", "mimic_link", O, O, Z)
        .mimic("j3")
        .joint(
            "after_mimic",
            Revolute,
            "mimic_link",
            "mimic_child",
            O,
            O,
            Z,
        )
        .joint("float_j", Floating, "l1", "float_link", O, O, X)
        .joint(
            "after_float",
            Revolute,
            "float_link",
            "float_child",
            O,
            O,
            Z,
        )
        .joint("planar_j", Planar, "l3", "planar_link", O, O, Z)
        .build()
}

/// Joint motion of a URDF joint kind.
fn motion(kind: JointKind, axis: &Unit<Vector3<f64>>, q: f64) -> Isometry3<f64> {
    match kind {
        JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(axis, q),
        ),
        JointKind::Prismatic => Isometry3::translation(axis.x * q, axis.y * q, axis.z * q),
        _ => Isometry3::identity(),
    }
}

/// URDF joint indices from `base` to `tip`, walking child -> parent by name.
pub fn path(urdf: &Urdf, base: &str, tip: &str) -> Vec<usize> {
    let mut out = vec![];
    let mut link = tip.to_string();
    while link != base {
        let i = urdf
            .joints
            .iter()
            .position(|j| j.child == link)
            .expect("path exists");
        out.push(i);
        link = urdf.joints[i].parent.clone();
    }
    out.reverse();
    out
}

/// Names of the movable joints on the path, base to tip.
pub fn movable_names(urdf: &Urdf, base: &str, tip: &str) -> Vec<String> {
    path(urdf, base, tip)
        .into_iter()
        .filter(|&i| urdf.joints[i].kind.is_movable())
        .map(|i| urdf.joints[i].name.clone())
        .collect()
}

/// Naive forward kinematics: world frame of every link on the path (base first),
/// composing each URDF joint's origin, the parameter corrections and its motion as
/// `Isometry3`s, walking the URDF joints by name. `params` uses the documented layout
/// (per movable joint t, dphi, offset; then base b, br; then tool).
pub fn naive_link_frames(
    urdf: &Urdf,
    base: &str,
    tip: &str,
    q: &[f64],
    params: &[f64],
) -> Vec<(String, Isometry3<f64>)> {
    let p = |i: usize| Vector3::new(params[i], params[i + 1], params[i + 2]);
    let movable = movable_names(urdf, base, tip);
    let layout = Layout {
        n_joints: movable.len(),
        extra_tools: 0,
    };
    assert_eq!(params.len(), layout.len());
    let mut frame = Isometry3::from_parts(
        Translation3::from(p(layout.base_xyz())),
        UnitQuaternion::from_scaled_axis(p(layout.base_rot())),
    );
    let mut out = vec![(base.to_string(), frame)];
    let mut m = 0;
    for i in path(urdf, base, tip) {
        let j = &urdf.joints[i];
        if j.kind.is_movable() {
            let t = p(layout.origin_xyz(m));
            let dphi = p(layout.dphi(m));
            let offset = params[layout.offset(m)];
            let origin = Origin {
                xyz: t,
                rpy: j.origin.rpy,
            }
            .isometry();
            let err = Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_scaled_axis(dphi),
            );
            frame = frame * origin * err * motion(j.kind, &j.axis, q[m] + offset);
            m += 1;
        } else {
            frame *= j.origin.isometry();
        }
        out.push((j.child.clone(), frame));
    }
    out
}

/// Naive world frame of the tip.
pub fn naive_tip(urdf: &Urdf, base: &str, tip: &str, q: &[f64], params: &[f64]) -> Isometry3<f64> {
    naive_link_frames(urdf, base, tip, q, params)
        .last()
        .unwrap()
        .1
}

/// Naive tool point.
pub fn naive_tool(urdf: &Urdf, base: &str, tip: &str, q: &[f64], params: &[f64]) -> Vector3<f64> {
    let layout = Layout {
        n_joints: movable_names(urdf, base, tip).len(),
        extra_tools: 0,
    };
    let t = layout.tool();
    let tool = Vector3::new(params[t], params[t + 1], params[t + 2]);
    (naive_tip(urdf, base, tip, q, params) * nalgebra::Point3::from(tool)).coords
}

/// Random joint vector within `[-lim, lim]`.
pub fn random_q(rng: &mut ChaCha8Rng, dof: usize, lim: f64) -> Vec<f64> {
    (0..dof).map(|_| rng.random_range(-lim..lim)).collect()
}

/// The nominal parameter vector plus random perturbations: translations ± `dt` m,
/// orientation errors, offsets and base rotation ± `dr` rad, base ± `dt`, tool.
pub fn random_params(rng: &mut ChaCha8Rng, chain: &Chain, dt: f64, dr: f64) -> Vec<f64> {
    let tool = Vector3::new(
        rng.random_range(-0.1..0.1),
        rng.random_range(-0.1..0.1),
        rng.random_range(0.0..0.2),
    );
    let layout = chain.layout();
    let mut p: Vec<f64> = chain.nominal_params(tool).iter().copied().collect();
    for j in 0..layout.n_joints {
        for k in 0..3 {
            p[layout.origin_xyz(j) + k] += rng.random_range(-dt..dt);
            p[layout.dphi(j) + k] += rng.random_range(-dr..dr);
        }
        p[layout.offset(j)] += rng.random_range(-dr..dr);
    }
    for k in 0..3 {
        p[layout.base_xyz() + k] += rng.random_range(-dt..dt);
        p[layout.base_rot() + k] += rng.random_range(-dr..dr);
    }
    p
}

/// Largest absolute difference of the rotation matrices and of the translations.
pub fn iso_diff(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let ra = a.rotation.to_rotation_matrix().into_inner();
    let rb = b.rotation.to_rotation_matrix().into_inner();
    (
        (a.translation.vector - b.translation.vector).abs().max(),
        (ra - rb).abs().max(),
    )
}

/// `tests/data/test_robot.urdf`, parsed.
pub fn test_robot() -> Urdf {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/test_robot.urdf");
    Urdf::from_file(&path).expect("test robot parses")
}

/// The robots and chains every kinematics test runs on: the embedded Baxter (both
/// the hand and the paper's wrist tip), the test robot, and the hand-built ones.
pub fn all_cases() -> Vec<(Urdf, &'static str, &'static str)> {
    vec![
        (Urdf::baxter(), "base", "left_hand_link"),
        (Urdf::baxter(), "base", "left_wrist"),
        (Urdf::baxter(), "base", "right_gripper"),
        (test_robot(), "world", "tool_link"),
        (test_robot(), "base_link", "link4a"),
        (baxter_by_hand(), "base", "left_hand_link"),
        (odd_robot(), "world", "tip"),
        (odd_robot(), "l1", "l6"),
    ]
}
