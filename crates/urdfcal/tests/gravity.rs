//! Gravity torques (`model::gravity`): against Pinocchio's `computeGeneralizedGravity`
//! (tests/data/golden_gravity.json, made by scripts/golden_gravity.py), against central
//! differences of a potential energy computed here from a naive forward kinematics of
//! every link's centre of mass, and against the closed form of a planar two-link arm.

mod common;

#[path = "gravity/gravity_checks.rs"]
mod gravity_checks;
