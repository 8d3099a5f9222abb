//! Nonlinear calibration (LM and EKF over the full parameter set): Jacobians,
//! identifiability, noise-free recovery, base registration, robust losses, axis
//! priors, URDF output, accuracy against the estimation bound.

mod lm_common;
mod nonlinear_common;

#[path = "nonlinear/nonlinear_accuracy.rs"]
mod nonlinear_accuracy;
#[path = "nonlinear/nonlinear_base.rs"]
mod nonlinear_base;
#[path = "nonlinear/nonlinear_ekf.rs"]
mod nonlinear_ekf;
#[path = "nonlinear/nonlinear_frame.rs"]
mod nonlinear_frame;
#[path = "nonlinear/nonlinear_ident.rs"]
mod nonlinear_ident;
#[path = "nonlinear/nonlinear_jacobian.rs"]
mod nonlinear_jacobian;
#[path = "nonlinear/nonlinear_kinds.rs"]
mod nonlinear_kinds;
#[path = "nonlinear/nonlinear_recovery.rs"]
mod nonlinear_recovery;
#[path = "nonlinear/nonlinear_robust.rs"]
mod nonlinear_robust;
#[path = "nonlinear/nonlinear_sigma.rs"]
mod nonlinear_sigma;
#[path = "nonlinear/nonlinear_sweeps.rs"]
mod nonlinear_sweeps;
#[path = "nonlinear/nonlinear_urdf.rs"]
mod nonlinear_urdf;
#[path = "nonlinear/params_identifiability.rs"]
mod params_identifiability;
