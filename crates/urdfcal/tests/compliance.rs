//! Joint compliance under gravity (`model::compliance`, the `compliance` and `payload`
//! parameter groups): analytic Jacobians against central differences of an independent
//! evaluation (rigid forward kinematics at `q − C τ(q)`, with the torques of
//! `model::gravity`, which are checked against Pinocchio), and recovery of known
//! compliances from simulated data.

mod common;

#[path = "compliance/compliance_jacobians.rs"]
mod compliance_jacobians;

#[path = "compliance/compliance_recovery.rs"]
mod compliance_recovery;
