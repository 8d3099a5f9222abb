//! Several targets per pose and 6-D (position and orientation) measurements: the
//! reader, the analytic Jacobians against finite differences, noise-free recovery by
//! LM and the EKF, noisy fits against the bound.

mod lm_common;
mod nonlinear_common;

#[path = "targets/targets_jacobian.rs"]
mod targets_jacobian;
#[path = "targets/targets_read.rs"]
mod targets_read;
#[path = "targets/targets_recovery.rs"]
mod targets_recovery;
