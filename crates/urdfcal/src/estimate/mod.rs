//! Generic estimators: they take matrices, not robots.
//!
//! * [`kf`]: the paper's linear Kalman filter (random-walk state, linear measurement
//!   `z = H x + d + v`, Joseph covariance update by default).
//! * [`lsq`]: weighted linear least squares by Householder QR with covariance, a
//!   singular-value rank check and a prior-augmented variant.
//! * [`ekf`]: an (iterated) extended Kalman filter for a nonlinear
//!   [`ekf::MeasurementModel`].
//!
//! Shared pieces: [`LinearSystem`] (stacked per-step measurements), [`KfSettings`]
//! (`P0`, `Q`, `R` and the update form), [`StepNoise`] (per-step `R`) and
//! [`EstimateError`].
//!
//! The key identity, tested in `tests/estimate/estimate_kf.rs`: with `Q = 0` the Kalman filter
//! from `x0` with prior `P0` is the batch solution of
//! `min ‖x − x0‖²_{P0⁻¹} + Σ_k ‖z_k − H_k x − d_k‖²_{R_k⁻¹}`
//! ([`lsq::solve_with_prior`]); with a vague `P0` it is ordinary least squares.
//!
//! ```
//! use nalgebra::{DMatrix, DVector};
//! use urdfcal::estimate::{kf, lsq, KfSettings, LinearSystem};
//!
//! let h = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, -1.0]);
//! let z = DVector::from_row_slice(&[0.30, 0.10, 0.41, 0.19]);
//! let sys = LinearSystem::uniform(h, DVector::zeros(4), z, 2).unwrap();
//! let settings = KfSettings::statistical(0.01);
//! let filt = kf::run(DVector::zeros(2), &settings, &sys).unwrap();
//! // Exactly the prior-augmented batch solution ...
//! let p0 = DMatrix::identity(2, 2) * KfSettings::VAGUE_PRIOR_VARIANCE;
//! let opts = lsq::LsqOptions::default();
//! let map = lsq::solve_with_prior(&sys, &DVector::zeros(2), &p0, 0.01, &opts).unwrap();
//! assert!((&filt.estimate - &map.estimate).amax() < 1e-14);
//! assert!((&filt.covariance - &map.covariance).amax() < 1e-15);
//! // ... and, the prior being vague, nearly ordinary least squares.
//! let ls = lsq::solve(&sys, &opts).unwrap();
//! assert!((&filt.estimate - &ls.estimate).amax() < 1e-4);
//! ```

pub mod ekf;
mod error;
pub mod kf;
pub mod lm;
pub mod lsq;
mod settings;
mod system;
mod update;

pub use error::{DependentColumn, EstimateError, Result};
pub use settings::{Covariance, CovarianceUpdate, KfSettings, StepNoise};
pub use system::LinearSystem;
