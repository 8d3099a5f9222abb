//! Joint compliance under gravity: the joint stands where the spring lets it.
//!
//! **Model.** When the encoder of movable joint `i` reads `q_i` (motor side, before the
//! spring), the joint really stands at
//!
//! ```text
//! q'_i = q_i − c_i · τ_i(q; x)        p(q; x) = FK(q'; x)
//! ```
//!
//! with `c_i` its compliance (rad/(N·m), m/N for a prismatic joint; the slots
//! [`super::Layout::compliance`]) and `τ(q; x)` the gravity torques of
//! [`super::gravity`] evaluated **at the encoder reading** `q`, with the geometry of the
//! parameter vector `x` itself (the estimate during a fit, the calibrated URDF
//! afterwards) and the payload mass of slot [`super::Layout::payload_mass`] at the
//! payload point (the tool point unless given). `τ` is the holding torque, so with
//! `c > 0` the arm sags the way gravity pulls it. The model is first order: `τ` is not
//! re-evaluated at the deflected pose (the difference is `c² τ ∂τ/∂q`, second order).
//!
//! **Jacobian.** With `J_x`, `J_q` the kinematic Jacobians at `q'` (the joint columns
//! equal the offset columns) and `C = diag(c)`:
//!
//! ```text
//! ∂p/∂x_geometry = J_x(q') − J_q(q') · C · ∂τ/∂x     ∂p/∂c_i = −J_q(q')[:, i] · τ_i(q)
//! ∂p/∂m_payload  = −J_q(q') · C · ∂τ/∂m
//! ```
//!
//! where `∂τ/∂x` includes the offsets (`τ` depends on `q + o`: `∂τ/∂o_j = ∂τ/∂q_j`).
//! **Torque Jacobian** ([`ComplianceModel::torque_jacobian`]): every geometric
//! parameter of joint `j` (origin, orientation error, offset) moves the frames from
//! joint `j` on as one rigid body, by the twist `(v, ω)` of its column of
//! [`Kinematics::pose_jacobian`] (`v` the velocity of the tool point `p_t`). With, per
//! joint `i`, the world axis `a_i`, origin `o_i`, carried mass `M_i` and first moment
//! `S_i` (payload included), `w_i = a_i × (S_i − M_i o_i)` and `τ_i = −gᵀ w_i`:
//!
//! ```text
//! i ≥ j (joint i moves with the body)   ∂τ_i = −gᵀ (ω × w_i)            (prismatic: −M_i gᵀ (ω × a_i))
//! i < j (only the masses move)          ∂τ_i = −gᵀ (a_i × (M_j v + ω × (S_j − M_j p_t)))   (prismatic: 0)
//! ```
//!
//! The base frame moves gravity with the robot (gravity is given in the base link
//! frame), so `∂τ/∂base = 0`; a payload at the tool point moves with the tool columns
//! (`∂τ_i = −m gᵀ (a_i × R_tip e_k)`); `∂τ_i/∂m = −gᵀ (a_i × (p_m − o_i))`. Every
//! formula is checked against finite differences (tests `compliance.rs`).
//!
//! **Identifiability.** A joint whose axis is parallel to gravity in every pose
//! carries no gravity torque (`τ_i ≡ 0`), so its compliance column is zero: the
//! analysis fixes it ([`no_torque_reason`] words the reason).

use std::cell::RefCell;

use nalgebra::{DMatrix, Isometry3, Matrix3xX, Matrix6xX, Point3, Vector3};

use super::chain::{Chain, Motion};
use super::gravity::{GravityError, MassModel};
use super::kinematics::Kinematics;
use super::layout::Layout;
use super::so3;
use crate::data::PoseSet;
use crate::urdf::Urdf;

/// The masses, gravity and payload point the compliance model needs (the compliances
/// and payload mass themselves are slots of the parameter vector).
#[derive(Debug, Clone, PartialEq)]
pub struct ComplianceModel {
    mass: MassModel,
    gravity: Vector3<f64>,
    payload_point: Option<Vector3<f64>>,
}

/// Per movable joint, at one joint vector.
#[derive(Debug, Clone, Copy)]
struct Terms {
    a: Vector3<f64>,
    o: Vector3<f64>,
    mass: f64,
    first: Vector3<f64>,
    w: Vector3<f64>,
    revolute: bool,
}

/// What [`ComplianceModel::terms`] finds besides the per-joint terms.
struct Global {
    gravity: Vector3<f64>,
    payload_mass: f64,
    payload_world: Vector3<f64>,
    payload_joint: Option<usize>,
}

#[derive(Default)]
struct Scratch {
    frames: Vec<Isometry3<f64>>,
    terms: Vec<Terms>,
    j6: Matrix6xX<f64>,
    dtau: DMatrix<f64>,
    tau: Vec<f64>,
    qd: Vec<f64>,
    jq: Vec<Vector3<f64>>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

fn v3(p: &[f64], i: usize) -> Vector3<f64> {
    Vector3::new(p[i], p[i + 1], p[i + 2])
}

/// Whether any compliance of `params` (full vector of a chain of `n_joints`) is not 0.
pub fn any_compliance(layout: Layout, params: &[f64]) -> bool {
    (0..layout.n_joints).any(|j| params[layout.compliance(j)] != 0.0)
}

/// The reason a compliance is fixed when its joint carries no gravity torque.
pub fn no_torque_reason(name: &str) -> String {
    format!(
        "{name}: the joint carries no gravity torque in any pose (its axis is parallel \
         to gravity, or it carries no mass), so its compliance has no effect on the \
         measurements: not identifiable, fixed"
    )
}

impl ComplianceModel {
    /// The masses of `chain` from `urdf` (see [`MassModel::new`]), gravity in the base
    /// link frame (m/s²) and the payload point in the tip frame (`None`: the tool
    /// point of the parameter vector).
    pub fn new(
        urdf: &Urdf,
        chain: &Chain,
        gravity: Vector3<f64>,
        payload_point: Option<Vector3<f64>>,
    ) -> Result<ComplianceModel, GravityError> {
        if !gravity.iter().all(|x| x.is_finite()) {
            return Err(GravityError::Gravity(format!("not finite: {gravity:?}")));
        }
        if let Some(p) = payload_point.filter(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(GravityError::Payload(format!("point not finite: {p:?}")));
        }
        Ok(ComplianceModel {
            mass: MassModel::new(urdf, chain)?,
            gravity,
            payload_point,
        })
    }

    /// The masses.
    pub fn mass_model(&self) -> &MassModel {
        &self.mass
    }

    /// Gravity in the base link frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The payload point in the tip frame (`None`: the tool point).
    pub fn payload_point(&self) -> Option<Vector3<f64>> {
        self.payload_point
    }

    fn terms(
        &self,
        kin: &Kinematics,
        params: &[f64],
        q: &[f64],
        frames: &mut Vec<Isometry3<f64>>,
        terms: &mut Vec<Terms>,
    ) -> Global {
        let layout = kin.layout();
        kin.world_from_links(q, frames);
        let gravity = so3::exp(&v3(params, layout.base_rot())) * self.gravity;
        let payload_mass = params[layout.payload_mass()];
        let point = self
            .payload_point
            .unwrap_or_else(|| v3(params, layout.tool()));
        let tip = frames.len() - 1;
        let payload_world = (frames[tip] * Point3::from(point)).coords;
        let payload_joint = self.mass.after_joint[tip];
        terms.clear();
        terms.extend(self.mass.joints.iter().map(|&(child, axis, motion)| {
            let f = &frames[child];
            Terms {
                a: f.rotation * axis,
                o: f.translation.vector,
                mass: 0.0,
                first: Vector3::zeros(),
                w: Vector3::zeros(),
                revolute: motion == Motion::Revolute,
            }
        }));
        for m in self.mass.masses() {
            if let Some(j) = self.mass.after_joint[m.link] {
                let p = frames[m.link] * Point3::from(m.com);
                terms[j].mass += m.mass;
                terms[j].first += p.coords * m.mass;
            }
        }
        if let Some(j) = payload_joint {
            terms[j].mass += payload_mass;
            terms[j].first += payload_world * payload_mass;
        }
        let (mut mass, mut first) = (0.0, Vector3::zeros());
        for t in terms.iter_mut().rev() {
            mass += t.mass;
            first += t.first;
            t.mass = mass;
            t.first = first;
            t.w = t.a.cross(&(first - t.o * mass));
        }
        Global {
            gravity,
            payload_mass,
            payload_world,
            payload_joint,
        }
    }

    fn torques_of(g: &Global, terms: &[Terms], out: &mut Vec<f64>) {
        out.clear();
        out.extend(terms.iter().map(|t| {
            if t.revolute {
                -g.gravity.dot(&t.w)
            } else {
                -t.mass * g.gravity.dot(&t.a)
            }
        }));
    }

    /// Gravity torques `τ(q; x)` (N·m, N) at the full parameter vector `params`
    /// (`kin` its kinematics), payload mass from `params`.
    pub fn torques(&self, kin: &Kinematics, params: &[f64], q: &[f64]) -> Vec<f64> {
        SCRATCH.with(|s| {
            let s = &mut *s.borrow_mut();
            let g = self.terms(kin, params, q, &mut s.frames, &mut s.terms);
            let mut out = Vec::new();
            Self::torques_of(&g, &s.terms, &mut out);
            out
        })
    }

    /// `τ(q; x)` into `tau` and `∂τ/∂x` (dof × full length, resized if needed) into
    /// `dtau` (module docs). `∂τ/∂q_j` is the column of joint `j`'s offset.
    pub fn torque_jacobian(
        &self,
        kin: &Kinematics,
        params: &[f64],
        q: &[f64],
        tau: &mut Vec<f64>,
        dtau: &mut DMatrix<f64>,
    ) {
        SCRATCH.with(|s| {
            let s = &mut *s.borrow_mut();
            let Scratch {
                frames, terms, j6, ..
            } = s;
            self.torque_jacobian_with(kin, params, q, frames, terms, j6, tau, dtau);
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn torque_jacobian_with(
        &self,
        kin: &Kinematics,
        params: &[f64],
        q: &[f64],
        frames: &mut Vec<Isometry3<f64>>,
        terms: &mut Vec<Terms>,
        j6: &mut Matrix6xX<f64>,
        tau: &mut Vec<f64>,
        dtau: &mut DMatrix<f64>,
    ) {
        let n = kin.dof();
        let layout = kin.layout();
        let len = layout.len();
        let g = self.terms(kin, params, q, frames, terms);
        Self::torques_of(&g, terms, tau);
        if dtau.nrows() != n || dtau.ncols() != len {
            *dtau = DMatrix::zeros(n, len);
        } else {
            dtau.fill(0.0);
        }
        kin.pose_jacobian(q, j6);
        let p_t = kin.tool_position(q);
        let grav = g.gravity;
        let twist = |c: usize| {
            (
                Vector3::new(j6[(0, c)], j6[(1, c)], j6[(2, c)]),
                Vector3::new(j6[(3, c)], j6[(4, c)], j6[(5, c)]),
            )
        };
        for j in 0..n {
            let (mj, sj) = (terms[j].mass, terms[j].first);
            let cols = (layout.origin_xyz(j)..layout.origin_xyz(j) + 6).chain([layout.offset(j)]);
            for c in cols {
                let (v, w) = twist(c);
                let moved = v * mj + w.cross(&(sj - p_t * mj));
                for (i, t) in terms.iter().enumerate() {
                    dtau[(i, c)] = match (i >= j, t.revolute) {
                        (true, true) => -grav.dot(&w.cross(&t.w)),
                        (true, false) => -t.mass * grav.dot(&w.cross(&t.a)),
                        (false, true) => -grav.dot(&t.a.cross(&moved)),
                        (false, false) => 0.0,
                    };
                }
            }
        }
        let Some(pj) = g.payload_joint else { return };
        if self.payload_point.is_none() {
            for k in 0..3 {
                let c = layout.tool() + k;
                let (v, _) = twist(c);
                for (i, t) in terms.iter().enumerate().take(pj + 1) {
                    if t.revolute {
                        dtau[(i, c)] = -g.payload_mass * grav.dot(&t.a.cross(&v));
                    }
                }
            }
        }
        let c = layout.payload_mass();
        for (i, t) in terms.iter().enumerate().take(pj + 1) {
            dtau[(i, c)] = if t.revolute {
                -grav.dot(&t.a.cross(&(g.payload_world - t.o)))
            } else {
                -grav.dot(&t.a)
            };
        }
    }

    /// The joint values the joints stand at, `q − C τ(q; x)`, into `out`.
    pub fn deflected(&self, kin: &Kinematics, params: &[f64], q: &[f64], out: &mut Vec<f64>) {
        let layout = kin.layout();
        out.clear();
        out.extend_from_slice(q);
        if !any_compliance(layout, params) {
            return;
        }
        let tau = self.torques(kin, params, q);
        for (j, x) in out.iter_mut().enumerate() {
            *x -= params[layout.compliance(j)] * tau[j];
        }
    }

    /// The tool point of the compliant model at encoder reading `q`.
    pub fn tool_position(&self, kin: &Kinematics, params: &[f64], q: &[f64]) -> Vector3<f64> {
        let mut qd = Vec::with_capacity(q.len());
        self.deflected(kin, params, q, &mut qd);
        kin.tool_position(&qd)
    }

    /// The tool point of the compliant model at `q` and its Jacobian with respect to
    /// the full parameter vector (3 × full length, resized if needed) into `jac`
    /// (module docs). The position is [`ComplianceModel::tool_position`]'s, bit for bit.
    pub fn position_jacobian(
        &self,
        kin: &Kinematics,
        params: &[f64],
        q: &[f64],
        jac: &mut Matrix3xX<f64>,
    ) -> Vector3<f64> {
        let n = kin.dof();
        let layout = kin.layout();
        SCRATCH.with(|s| {
            let s = &mut *s.borrow_mut();
            let Scratch {
                frames,
                terms,
                j6,
                dtau,
                tau,
                qd,
                jq,
            } = s;
            self.torque_jacobian_with(kin, params, q, frames, terms, j6, tau, dtau);
            qd.clear();
            qd.extend_from_slice(q);
            let any = any_compliance(layout, params);
            if any {
                for (j, x) in qd.iter_mut().enumerate() {
                    *x -= params[layout.compliance(j)] * tau[j];
                }
            }
            kin.position_jacobian(qd, jac);
            jq.clear();
            jq.extend((0..n).map(|i| jac.column(layout.offset(i)).into_owned()));
            for (i, jqi) in jq.iter().enumerate() {
                let ci = params[layout.compliance(i)];
                if ci != 0.0 {
                    for c in 0..layout.len() {
                        let d = dtau[(i, c)];
                        if d != 0.0 {
                            let mut col = jac.column_mut(c);
                            col -= jqi * (ci * d);
                        }
                    }
                }
                jac.set_column(layout.compliance(i), &(-jqi * tau[i]));
            }
            kin.tool_position(qd)
        })
    }

    /// The poses with every joint vector replaced by the deflected one at `params`
    /// (for evaluating a compliant model with the rigid kinematics).
    pub fn deflect_poses(&self, chain: &Chain, params: &[f64], poses: &PoseSet) -> PoseSet {
        let kin = chain.kinematics(params);
        let mut out = poses.clone();
        let dof = poses.dof();
        let mut qd = Vec::with_capacity(dof);
        for i in 0..poses.len() {
            self.deflected(&kin, params, poses.joints(i), &mut qd);
            out.q[i * dof..(i + 1) * dof].copy_from_slice(&qd);
        }
        out
    }
}
