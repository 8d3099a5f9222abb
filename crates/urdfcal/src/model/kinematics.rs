//! Forward kinematics of a chain for one parameter vector.
//!
//! Joint `j`'s child frame is (see [`super::layout`])
//!
//! ```text
//! F_j = F_{j-1} · P_j · Trans(t_j) · R(rpy_j) · Exp(dphi_j) · Motion(a_j, q_j + o_j)
//! F_{-1} = world_from_base = Trans(b) · Exp(br),    world_from_tip = F_{n-1} · L
//! ```
//!
//! with `P_j = prev_from_parent_j` and `L = last_from_tip`. Everything but the motion
//! is constant for a parameter vector, so [`Kinematics`] precomputes it. To make the
//! motion cheap, each joint frame is turned so that its axis is `z`: with `S_j` a
//! rotation taking `z` onto `a_j` (identity when `a_j = z`, as for all of Baxter's
//! joints), `Rot(a_j, θ) = S_j · Rz(θ) · S_jᵀ` and `Trans(a_j d) = S_j · Trans(z d) · S_jᵀ`.
//! The turned frames `G_j = F_j · S_j` follow
//!
//! ```text
//! G_j = G_{j-1} · T_j · Mz(θ_j),   T_j = S_{j-1}ᵀ · P_j · Trans(t_j) · R(rpy_j) · Exp(dphi_j) · S_j
//! ```
//!
//! (`S_{-1}ᵀ` replaced by `world_from_base`, so the base costs nothing per pose), where
//! `Mz` is `Rz(θ)` or `Trans(0, 0, θ)`. For a revolute joint with constant rotation
//! `C` (columns `c0, c1, c2`), `C · Rz(θ) = [c·c0 + s·c1, c·c1 − s·c0, c2]` is formed
//! first (it does not depend on the frames before), so each pose costs one 3x3 product
//! and one 3x3 matrix-vector product per joint on the chain of dependent operations.
//! The tool point alone is cheaper still, evaluated from the tip back to the base with
//! matrix-vector products only:
//!
//! ```text
//! v_n = S_{n-1}ᵀ · L · tool,    v_{j-1} = T_j · Mz(θ_j) · v_j,    tool_world = v_{-1}
//! ```
//!
//! and [`Kinematics::world_from_tip`] runs the same backward sweep for the translation
//! with unit quaternions for the rotation, `q <- (q_T ⊗ q_z(θ)) ⊗ q`, where
//! `q_T ⊗ q_z(θ) = cos(θ/2)·q_T + sin(θ/2)·(q_T ⊗ k)` (no matrix-to-quaternion
//! conversion at the end). Sines and cosines come from `model/trig.rs`. Measured with
//! the benchmarks in `benches/kinematics.rs` (Baxter, 7 joints): ~80-100 ns per tool
//! point, ~130-170 ns per tip frame, ~270-350 ns per 3 x 58 parameter Jacobian.
//!
//! No allocation and no dynamic dispatch happen per pose.

use nalgebra::{
    Isometry3, IsometryMatrix3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion,
    Vector3,
};

use super::chain::{Chain, Motion};
use super::layout::Layout;
use super::{so3, trig};

/// What the per-pose product needs for one movable joint (turned frames, see above).
#[derive(Debug, Clone, Copy)]
pub(super) struct JointFk {
    /// Rotation of `T_j`.
    pub rot: Matrix3<f64>,
    /// Translation of `T_j`.
    pub trans: Vector3<f64>,
    /// Rotation of `T_j` as a unit quaternion (for [`Kinematics::world_from_tip`]).
    pub quat: Quaternion<f64>,
    /// `quat ⊗ k` (k the unit quaternion of a half turn about z).
    pub quat_k: Quaternion<f64>,
    /// Joint offset `o_j`, added to `q_j`.
    pub offset: f64,
    pub prismatic: bool,
}

/// What the parameter Jacobian needs in addition, per movable joint.
#[derive(Debug, Clone, Copy)]
pub(super) struct JointJac {
    /// `S_{j-1}ᵀ · rot(P_j)`: `G_{j-1}` rotation times this = world rotation of the
    /// frame in which `t_j` acts.
    pub pre_rot: Matrix3<f64>,
    /// `R(rpy_j) · Exp(dphi_j) · Jr(dphi_j)`.
    pub dphi_rot: Matrix3<f64>,
    /// `R(rpy_j) · Exp(dphi_j) · a_j`.
    pub axis_pre: Vector3<f64>,
}

/// A chain link's constant transform from its anchor (turned frame `G_j`, or the world
/// for links before the first joint).
#[derive(Debug, Clone, Copy)]
struct LinkConst {
    after_joint: Option<usize>,
    rot: Matrix3<f64>,
    trans: Vector3<f64>,
}

/// Forward kinematics and Jacobians of one chain at one parameter vector. Built by
/// [`Chain::kinematics`]; cheap to evaluate for many joint vectors.
#[derive(Debug, Clone)]
pub struct Kinematics {
    pub(super) fk: Vec<JointFk>,
    pub(super) jac: Vec<JointJac>,
    /// `S_{n-1}ᵀ · L` (world-folded when there is no movable joint).
    pub(super) tip_rot: Matrix3<f64>,
    /// `tip_rot` is exactly the identity (saves a 3x3 product per pose).
    tip_rot_identity: bool,
    tip_quat: Quaternion<f64>,
    pub(super) tip_trans: Vector3<f64>,
    /// The tool point in the last turned frame `G_{n-1}`.
    pub(super) tool_in_last: Vector3<f64>,
    /// Every target's tool point in `G_{n-1}` (target 0 is `tool_in_last`); empty
    /// without targets ([`super::targets`]).
    pub(super) targets_in_last: Vec<Vector3<f64>>,
    pub(super) base_trans: Vector3<f64>,
    /// `Jl(br)`: world rotation per unit change of the base rotation vector.
    pub(super) base_jl: Matrix3<f64>,
    links: Vec<LinkConst>,
    pub(super) n_params: usize,
}

/// Hamilton product `a ⊗ b`, written out.
#[inline(always)]
fn quat_mul(a: &Quaternion<f64>, b: &Quaternion<f64>) -> Quaternion<f64> {
    Quaternion::new(
        a.w * b.w - a.i * b.i - a.j * b.j - a.k * b.k,
        a.w * b.i + a.i * b.w + a.j * b.k - a.k * b.j,
        a.w * b.j - a.i * b.k + a.j * b.w + a.k * b.i,
        a.w * b.k + a.i * b.j - a.j * b.i + a.k * b.w,
    )
}

fn quaternion_of(r: &Matrix3<f64>) -> Quaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)).into_inner()
}

fn rotation_of(iso: &Isometry3<f64>) -> Matrix3<f64> {
    iso.rotation.to_rotation_matrix().into_inner()
}

impl Kinematics {
    /// Precomputation; `params.len()` is checked by the caller.
    pub(super) fn new(chain: &Chain, params: &[f64]) -> Kinematics {
        let layout = chain.layout();
        let v3 = |i: usize| Vector3::new(params[i], params[i + 1], params[i + 2]);
        let b = v3(layout.base_xyz());
        let br = v3(layout.base_rot());
        let tool = v3(layout.tool());
        let world_rot = so3::exp(&br);
        let turn: Vec<Matrix3<f64>> = chain
            .joints
            .iter()
            .map(|j| so3::z_to_axis(&j.axis))
            .collect();
        // The rotation and translation that come before frame j's constant: the
        // inverse turn of the previous joint, or the base frame.
        let before = |j: Option<usize>| match j {
            None => (world_rot, b),
            Some(j) => (turn[j].transpose(), Vector3::zeros()),
        };

        let mut fk = Vec::with_capacity(chain.joints.len());
        let mut jac = Vec::with_capacity(chain.joints.len());
        for (j, joint) in chain.joints.iter().enumerate() {
            let (pre, pre_t) = before(j.checked_sub(1));
            let t = v3(layout.origin_xyz(j));
            let dphi = v3(layout.dphi(j));
            let pp_rot = rotation_of(&joint.prev_from_parent);
            let pp_trans = joint.prev_from_parent.translation.vector;
            let origin_rot = so3::rpy_matrix(&joint.origin.rpy) * so3::exp(&dphi);
            let rot = pre * pp_rot * origin_rot * turn[j];
            fk.push(JointFk {
                rot,
                quat: quaternion_of(&rot),
                quat_k: quat_mul(&quaternion_of(&rot), &Quaternion::new(0.0, 0.0, 0.0, 1.0)),
                trans: pre_t + pre * (pp_trans + pp_rot * t),
                offset: params[layout.offset(j)],
                prismatic: joint.motion == Motion::Prismatic,
            });
            jac.push(JointJac {
                pre_rot: pre * pp_rot,
                dphi_rot: origin_rot * so3::right_jacobian(&dphi),
                axis_pre: origin_rot * joint.axis.into_inner(),
            });
        }
        let last = chain.joints.len().checked_sub(1);
        let (pre, pre_t) = before(last);
        let tip_rot = pre * rotation_of(&chain.last_from_tip);
        let tip_trans = pre_t + pre * chain.last_from_tip.translation.vector;
        let links = chain
            .links
            .iter()
            .map(|l| {
                let (pre, pre_t) = before(l.after_joint);
                LinkConst {
                    after_joint: l.after_joint,
                    rot: pre * rotation_of(&l.anchor_from_link),
                    trans: pre_t + pre * l.anchor_from_link.translation.vector,
                }
            })
            .collect();
        Kinematics {
            fk,
            jac,
            tip_rot,
            tip_rot_identity: tip_rot == Matrix3::identity(),
            tip_quat: quaternion_of(&tip_rot),
            tip_trans,
            tool_in_last: tip_trans + tip_rot * tool,
            targets_in_last: (0..=layout.extra_tools)
                .filter(|_| layout.extra_tools > 0)
                .map(|k| tip_trans + tip_rot * v3(layout.extra_tool(k)))
                .collect(),
            base_trans: b,
            base_jl: so3::left_jacobian(&br),
            links,
            n_params: layout.len(),
        }
    }

    /// The layout of the parameter vector these kinematics were built from.
    pub fn layout(&self) -> Layout {
        Layout {
            n_joints: self.dof(),
            extra_tools: self.targets_in_last.len().saturating_sub(1),
        }
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.fk.len()
    }

    /// Length of the full parameter vector.
    pub fn n_params(&self) -> usize {
        self.n_params
    }

    /// Rotation and translation of the last turned frame `G_{n-1}` in the world.
    #[inline]
    pub(super) fn last_frame(&self, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
        assert_eq!(q.len(), self.fk.len(), "joint vector length");
        let Some((first, rest)) = self.fk.split_first() else {
            return (Matrix3::identity(), Vector3::zeros());
        };
        let mut r = first.rot;
        let mut p = first.trans;
        apply_motion(&mut r, &mut p, first, q[0]);
        for (j, &qj) in rest.iter().zip(&q[1..]) {
            step(&mut r, &mut p, j, qj);
        }
        (r, p)
    }

    /// World frame from tip link frame, as rotation matrix and translation.
    #[inline]
    pub fn world_from_tip_matrix(&self, q: &[f64]) -> IsometryMatrix3<f64> {
        let (r, p) = self.tip_frame(q);
        IsometryMatrix3::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(r))
    }

    /// Rotation and translation of the tip link in the world.
    #[inline]
    fn tip_frame(&self, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
        let (r, p) = self.last_frame(q);
        let p = p + r * self.tip_trans;
        if self.tip_rot_identity {
            (r, p)
        } else {
            (r * self.tip_rot, p)
        }
    }

    /// World frame from tip link frame.
    ///
    /// Evaluated from the tip back to the base with quaternions for the rotation
    /// (`q <- (q_T ⊗ q_z(θ)) ⊗ q`, half angles; `q_T ⊗ q_z(θ)` is a combination of
    /// two constant quaternions and stays off the dependency chain) and matrix-vector
    /// products for the translation; agrees with [`Kinematics::world_from_tip_matrix`]
    /// to rounding. The quaternion is not renormalised (its norm is 1 to ~1e-15).
    #[inline]
    pub fn world_from_tip(&self, q: &[f64]) -> Isometry3<f64> {
        assert_eq!(q.len(), self.fk.len(), "joint vector length");
        let mut v = self.tip_trans;
        let mut r = self.tip_quat;
        for (j, &qj) in self.fk.iter().zip(q).rev() {
            let theta = qj + j.offset;
            let g = if j.prismatic {
                v.z += theta;
                j.quat
            } else {
                let (sh, ch) = trig::sin_cos(0.5 * theta);
                let (s, c) = (2.0 * sh * ch, (ch - sh) * (ch + sh));
                v = Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z);
                // q_T ⊗ (ch + sh k) = ch q_T + sh (q_T ⊗ k)
                j.quat * ch + j.quat_k * sh
            };
            v = j.rot * v + j.trans;
            r = quat_mul(&g, &r);
        }
        Isometry3::from_parts(Translation3::from(v), UnitQuaternion::new_unchecked(r))
    }

    /// Tool point in the world frame.
    #[inline]
    pub fn tool_position(&self, q: &[f64]) -> Vector3<f64> {
        self.point_position(q, self.tool_in_last)
    }

    /// The point `v` of the last turned frame `G_{n-1}`, in the world frame.
    #[inline]
    pub(super) fn point_position(&self, q: &[f64], v: Vector3<f64>) -> Vector3<f64> {
        assert_eq!(q.len(), self.fk.len(), "joint vector length");
        let mut v = v;
        for (j, &qj) in self.fk.iter().zip(q).rev() {
            let theta = qj + j.offset;
            let w = if j.prismatic {
                Vector3::new(v.x, v.y, v.z + theta)
            } else {
                let (s, c) = trig::sin_cos(theta);
                Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
            };
            v = j.rot * w + j.trans;
        }
        v
    }

    /// Batched tool positions: `qs` holds `out.len()` joint vectors one after the
    /// other (`qs.len() == out.len() * dof`). No allocation.
    pub fn tool_positions(&self, qs: &[f64], out: &mut [Vector3<f64>]) {
        let dof = self.fk.len();
        assert_eq!(
            qs.len(),
            out.len() * dof,
            "qs.len() must be out.len() * dof"
        );
        if dof == 0 {
            out.fill(self.tool_in_last);
            return;
        }
        for (q, o) in qs.chunks_exact(dof).zip(out.iter_mut()) {
            *o = self.tool_position(q);
        }
    }

    /// World from every chain link ([`Chain::links`] order), into `out` (resized).
    pub fn world_from_links(&self, q: &[f64], out: &mut Vec<Isometry3<f64>>) {
        assert_eq!(q.len(), self.fk.len(), "joint vector length");
        out.clear();
        let mut links = self.links.iter().peekable();
        while let Some(l) = links.next_if(|l| l.after_joint.is_none()) {
            out.push(to_isometry(&l.rot, &l.trans));
        }
        let mut r = Matrix3::<f64>::identity();
        let mut p = Vector3::<f64>::zeros();
        for (i, (j, &qj)) in self.fk.iter().zip(q).enumerate() {
            step(&mut r, &mut p, j, qj);
            while let Some(l) = links.next_if(|l| l.after_joint == Some(i)) {
                out.push(to_isometry(&(r * l.rot), &(p + r * l.trans)));
            }
        }
    }
}

/// `(R, p) <- (R, p) · T_j · Mz(q + offset)`.
#[inline(always)]
pub(super) fn step(r: &mut Matrix3<f64>, p: &mut Vector3<f64>, j: &JointFk, q: f64) {
    *p += *r * j.trans;
    rotate_and_move(r, p, j, q);
}

/// `(R, p) <- (R, p) · rot(T_j) · Mz(q + offset)`, as `R · (C · Rz(θ))` for a revolute
/// joint: the constant times the motion does not depend on `R`, so only one 3x3
/// product per joint is on the dependency chain from joint to joint. Column 2 of the
/// new `R` is the world joint axis.
#[inline(always)]
pub(super) fn rotate_and_move(r: &mut Matrix3<f64>, p: &mut Vector3<f64>, j: &JointFk, q: f64) {
    let theta = q + j.offset;
    if j.prismatic {
        *r *= j.rot;
        *p += r.column(2) * theta;
    } else {
        let (s, c) = trig::sin_cos(theta);
        let c0 = j.rot.column(0);
        let c1 = j.rot.column(1);
        let k = Matrix3::from_columns(&[
            c0 * c + c1 * s,
            c1 * c - c0 * s,
            j.rot.column(2).into_owned(),
        ]);
        *r *= k;
    }
}

/// `(R, p) <- (R, p) · Mz(q + offset)`.
#[inline(always)]
fn apply_motion(r: &mut Matrix3<f64>, p: &mut Vector3<f64>, j: &JointFk, q: f64) {
    let theta = q + j.offset;
    if j.prismatic {
        *p += r.column(2) * theta;
    } else {
        let (s, c) = trig::sin_cos(theta);
        let c0 = r.column(0).into_owned();
        let c1 = r.column(1).into_owned();
        r.set_column(0, &(c0 * c + c1 * s));
        r.set_column(1, &(c1 * c - c0 * s));
    }
}

pub(super) fn to_isometry(r: &Matrix3<f64>, p: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(*p),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)),
    )
}
