//! The generic estimators: linear Kalman filter, weighted least squares, extended
//! Kalman filter and Levenberg–Marquardt.
//!
//! The allocation and memory measurements (`estimate_alloc.rs`,
//! `estimate_lm_memory.rs`) install a counting global allocator and stay separate
//! binaries.

mod estimate_common;
mod lm_common;

#[path = "estimate/estimate_ekf.rs"]
mod estimate_ekf;
#[path = "estimate/estimate_kf.rs"]
mod estimate_kf;
#[path = "estimate/estimate_lm.rs"]
mod estimate_lm;
#[path = "estimate/estimate_lsq.rs"]
mod estimate_lsq;
