//! Gravity torques: the joint torques that hold a chain still against gravity.
//!
//! Every link `k` with an `<inertial>` is a point mass `m_k` at its centre of mass `p_k`
//! (the rotational inertia does not matter to gravity). With gravity `g` (m/s²) the
//! potential energy is `V(q) = −Σ_k m_k gᵀ p_k(q)`, and the gravity torque of movable
//! chain joint `i` is
//!
//! ```text
//! τ_i(q) = ∂V/∂q_i = −Σ_{k carried by i} m_k gᵀ ∂p_k/∂q_i
//! ∂p_k/∂q_i = a_i × (p_k − o_i)   (revolute, continuous)      a_i   (prismatic)
//! ```
//!
//! with `a_i` the joint's world axis and `o_i` its world origin. Summed per joint from
//! the tip back, with `M_i = Σ m_k` and `S_i = Σ m_k p_k` over the masses joint `i`
//! carries: `τ_i = −gᵀ (a_i × (S_i − M_i o_i))` for a revolute joint, `−M_i gᵀ a_i` for a
//! prismatic one (N·m, or N).
//!
//! Sign: `τ` is the generalized gravity `g(q)` of the equations of motion
//! `M(q) q̈ + C(q, q̇) q̇ + g(q) = τ_motor` — what Pinocchio's
//! `computeGeneralizedGravity` returns. It is the torque the motor must apply to hold the
//! pose (`τ_motor = g(q)` at rest); the torque gravity itself exerts on the joint is
//! `−g(q)`. Example: a horizontal arm with joint axis `+y` and its mass at `+x`,
//! gravity `−z`: gravity turns it towards `−z`, i.e. positively about `+y`, so the motor
//! pushes back and `τ < 0`.
//!
//! What joint `i` carries ([`MassModel::new`]): every link of the chain after it, and
//! every link of the subtrees that hang off those chain links (fixed-joint subtrees,
//! grippers, cameras). Movable joints inside such a subtree are held at 0 (position 0,
//! a mimic joint too) and listed by [`MassModel::held_joints`]; links without
//! `<inertial>` count as massless and are listed by [`MassModel::massless_links`].
//! Links that no chain joint carries (before the first movable joint, other branches of
//! the robot) produce no chain torque and are not kept.
//!
//! Frames: positions come from the chain's forward kinematics at a parameter vector
//! ([`super::layout`]), so a calibrated geometry moves the masses with it; gravity is
//! given in the chain's base link frame and turned into the world (measurement) frame by
//! the base rotation of the parameter vector (the base translation changes `V` by a
//! constant only). An optional payload is a point mass fixed in the tip link frame.

use nalgebra::{Isometry3, Point3, Vector3};

use super::chain::{Chain, Motion};
use super::kinematics::Kinematics;
use super::so3;
use crate::urdf::{JointKind, Urdf};

/// A point mass fixed in the frame of a chain link.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// URDF link whose `<inertial>` this is.
    pub source: String,
    /// Index into [`Chain::links`] of the chain link it is fixed to (the link itself, or
    /// the chain link its subtree hangs from).
    pub link: usize,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the frame of that chain link, m.
    pub com: Vector3<f64>,
}

/// A payload: a point mass fixed in the tip link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass, kg (finite, ≥ 0).
    pub mass: f64,
    /// Position in the tip link frame, m; `None`: the tool point of the parameter vector.
    pub point: Option<Vector3<f64>>,
}

/// What is wrong with the inputs of a gravity computation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GravityError {
    /// A link of the chain is not in the URDF given (the chain came from another file).
    #[error("{file}: no link named '{link}' (a link of the chain {chain}): the chain comes from another URDF")]
    UnknownLink {
        /// Name of the URDF file.
        file: String,
        /// The chain link that is missing.
        link: String,
        /// `base -> tip`.
        chain: String,
    },
    /// The payload mass is negative or not finite, or its point is not finite.
    #[error("payload: {0}")]
    Payload(String),
    /// The gravity vector is not finite.
    #[error("gravity: {0}")]
    Gravity(String),
    /// The parameter vector does not fit the chain.
    #[error(transparent)]
    Model(#[from] super::error::ModelError),
}

/// The masses a chain's movable joints carry, built once per URDF and chain.
#[derive(Debug, Clone, PartialEq)]
pub struct MassModel {
    masses: Vec<PointMass>,
    /// Per movable joint: index of its child link in [`Chain::links`], unit axis in the
    /// joint frame, motion.
    pub(super) joints: Vec<(usize, Vector3<f64>, Motion)>,
    /// Per chain link: the movable joint it hangs after.
    pub(super) after_joint: Vec<Option<usize>>,
    massless: Vec<String>,
    held: Vec<(String, JointKind)>,
}

impl MassModel {
    /// Collects the point masses carried by `chain`'s movable joints from `urdf` (the
    /// file the chain was extracted from): every chain link after the first movable
    /// joint and every link of the subtrees hanging off those links, each subtree
    /// placed by its joints' origins with movable joints at 0.
    pub fn new(urdf: &Urdf, chain: &Chain) -> Result<MassModel, GravityError> {
        let links = chain.links();
        let mut masses = Vec::new();
        let mut massless = Vec::new();
        let mut held = Vec::new();
        for (li, cl) in links.iter().enumerate() {
            if cl.after_joint.is_none() {
                continue;
            }
            let Some(link) = urdf.link(&cl.name) else {
                return Err(GravityError::UnknownLink {
                    file: urdf.file_name.clone(),
                    link: cl.name.clone(),
                    chain: format!("{} -> {}", chain.base_link(), chain.tip_link()),
                });
            };
            let next = links.get(li + 1).map(|l| l.name.as_str());
            // (URDF link, transform from chain link li to it), depth first.
            let mut stack: Vec<(&str, Isometry3<f64>)> =
                vec![(link.name.as_str(), Isometry3::identity())];
            let mut seen: Vec<&str> = Vec::new();
            while let Some((name, from_chain)) = stack.pop() {
                if seen.contains(&name) {
                    continue;
                }
                seen.push(name);
                match urdf.link(name).and_then(|l| l.inertial.as_ref()) {
                    Some(inertial) => masses.push(PointMass {
                        source: name.to_string(),
                        link: li,
                        mass: inertial.mass,
                        com: (from_chain * Point3::from(inertial.origin.xyz)).coords,
                    }),
                    None => massless.push(name.to_string()),
                }
                let children: Vec<_> = urdf
                    .child_joints(name)
                    .filter(|j| !(name == cl.name && Some(j.child.as_str()) == next))
                    .collect();
                for j in &children {
                    if j.kind != JointKind::Fixed {
                        held.push((j.name.clone(), j.kind));
                    }
                }
                for j in children.into_iter().rev() {
                    stack.push((j.child.as_str(), from_chain * j.origin.isometry()));
                }
            }
        }
        let joints = chain
            .joints()
            .iter()
            .enumerate()
            .map(|(j, cj)| (chain.child_link(j), cj.axis.into_inner(), cj.motion))
            .collect();
        Ok(MassModel {
            masses,
            joints,
            after_joint: links.iter().map(|l| l.after_joint).collect(),
            massless,
            held,
        })
    }

    /// The point masses, in chain order (a chain link, then its subtrees depth first).
    pub fn masses(&self) -> &[PointMass] {
        &self.masses
    }

    /// Links carried by a movable chain joint that have no `<inertial>` (massless).
    pub fn massless_links(&self) -> &[String] {
        &self.massless
    }

    /// Movable (or floating, planar) joints off the chain inside a carried subtree, with
    /// their type: they are held at position 0.
    pub fn held_joints(&self) -> &[(String, JointKind)] {
        &self.held
    }

    /// Total mass carried by the first movable joint, kg (without payload).
    pub fn carried_mass(&self) -> f64 {
        self.masses.iter().map(|m| m.mass).sum()
    }

    /// Prepares the torques at one parameter vector (full layout, see
    /// [`super::layout`]), for gravity `gravity` in the base link frame (m/s²) and an
    /// optional payload.
    pub fn at(
        &self,
        chain: &Chain,
        params: &[f64],
        gravity: Vector3<f64>,
        payload: Option<Payload>,
    ) -> Result<GravityTorques<'_>, GravityError> {
        if !gravity.iter().all(|x| x.is_finite()) {
            return Err(GravityError::Gravity(format!("not finite: {gravity:?}")));
        }
        let kin = chain.try_kinematics(params)?;
        let layout = chain.layout();
        let v3 = |i: usize| Vector3::new(params[i], params[i + 1], params[i + 2]);
        let payload = match payload {
            None => None,
            Some(p) => {
                if !(p.mass.is_finite() && p.mass >= 0.0) {
                    return Err(GravityError::Payload(format!(
                        "mass {} kg: must be finite and >= 0",
                        p.mass
                    )));
                }
                let point = p.point.unwrap_or_else(|| v3(layout.tool()));
                if !point.iter().all(|x| x.is_finite()) {
                    return Err(GravityError::Payload(format!(
                        "point not finite: {point:?}"
                    )));
                }
                Some((p.mass, point))
            }
        };
        Ok(GravityTorques {
            model: self,
            kin,
            gravity: so3::exp(&v3(layout.base_rot())) * gravity,
            payload,
            frames: Vec::new(),
            sums: vec![(0.0, Vector3::zeros()); self.joints.len()],
        })
    }
}

/// Gravity torques of one chain at one parameter vector, gravity and payload, for many
/// joint vectors (built by [`MassModel::at`]).
#[derive(Debug, Clone)]
pub struct GravityTorques<'a> {
    model: &'a MassModel,
    kin: Kinematics,
    /// Gravity in the world frame.
    gravity: Vector3<f64>,
    /// Payload mass and point in the tip link frame.
    payload: Option<(f64, Vector3<f64>)>,
    frames: Vec<Isometry3<f64>>,
    /// Per movable joint: mass and first moment `Σ m p` of what hangs directly after it.
    sums: Vec<(f64, Vector3<f64>)>,
}

impl GravityTorques<'_> {
    /// Gravity in the world (measurement) frame, m/s².
    pub fn world_gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// `τ = ∂V/∂q` at joint vector `q` (chain order) into `out` (one entry per movable
    /// joint: N·m, or N for prismatic joints).
    ///
    /// # Panics
    /// If `q` or `out` does not have one entry per movable joint.
    pub fn torques(&mut self, q: &[f64], out: &mut [f64]) {
        let n = self.model.joints.len();
        assert_eq!(out.len(), n, "torque vector length");
        self.kin.world_from_links(q, &mut self.frames);
        self.sums.fill((0.0, Vector3::zeros()));
        for m in &self.model.masses {
            if let Some(j) = self.model.after_joint[m.link] {
                let p = self.frames[m.link] * Point3::from(m.com);
                self.sums[j].0 += m.mass;
                self.sums[j].1 += p.coords * m.mass;
            }
        }
        if let Some((mass, point)) = self.payload {
            let tip = self.frames.len() - 1;
            if let Some(j) = self.model.after_joint[tip] {
                let p = self.frames[tip] * Point3::from(point);
                self.sums[j].0 += mass;
                self.sums[j].1 += p.coords * mass;
            }
        }
        let (mut mass, mut first) = (0.0, Vector3::zeros());
        for j in (0..n).rev() {
            mass += self.sums[j].0;
            first += self.sums[j].1;
            let (child, axis, motion) = &self.model.joints[j];
            let frame = &self.frames[*child];
            let a = frame.rotation * axis;
            out[j] = match motion {
                Motion::Revolute => -self
                    .gravity
                    .dot(&a.cross(&(first - frame.translation.vector * mass))),
                Motion::Prismatic => -mass * self.gravity.dot(&a),
            };
        }
    }
}

/// Convenience: gravity torques of `chain` (from `urdf`) at one joint vector.
pub fn gravity_torques(
    urdf: &Urdf,
    chain: &Chain,
    params: &[f64],
    q: &[f64],
    gravity: Vector3<f64>,
    payload: Option<Payload>,
) -> Result<Vec<f64>, GravityError> {
    let model = MassModel::new(urdf, chain)?;
    let mut g = model.at(chain, params, gravity, payload)?;
    let mut out = vec![0.0; chain.dof()];
    g.torques(q, &mut out);
    Ok(out)
}
