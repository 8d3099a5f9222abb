//! Error statistics, the noise floor and the estimation bound: the yardsticks of every
//! report (the report of a calibration itself is assembled in
//! [`crate::calibrate::report`]).
//!
//! The position error of a model at a pose is `e = p_model(q) − p_measured` (or against
//! the noise-free truth when it is known). Statistics over poses are the mean, maximum,
//! standard deviation (of the error norms, with the `n − 1` denominator as the paper's
//! Table 4 does) and RMS of `‖e‖`.
//!
//! Two yardsticks go with every table:
//! * the **noise floor**: a perfect model measured with isotropic noise σ per axis has
//!   `‖e‖ ~ σ·χ₃`, whose mean is `2σ√(2/π) ≈ 1.596 σ`;
//! * the **estimation bound**: an efficient estimator's parameter covariance is
//!   `C = σ²(JᵀJ)⁻¹` (J the identification Jacobian); at a validation pose with Jacobian
//!   `J_v` the predicted position error is `N(0, J_v C J_vᵀ)`, and its expected norm
//!   (computed exactly by one-dimensional quadrature over the chi-like distribution, see
//!   [`expected_norm`]) averaged over the validation poses is the best mean error any
//!   estimator can reach against the truth (against measurements, add σ² I).

mod compliant_bound;
mod errors;
pub mod full_model;
mod information;
mod stats;
mod targets;

pub use compliant_bound::compliant_estimation_bound;
pub use errors::{ErrorSummary, PoseErrors};
pub use full_model::{full_model_bound, JointSide};
pub use information::{estimation_bound, Bound, Covariance, Information, BOUND_RANK_TOL};
pub use stats::{expected_norm, noise_floor_mean, ErrorStats};
pub use targets::{
    orientation_before_after, orientation_chi2, orientation_errors, orientation_stats, per_target,
    targets_before_after, OrientationBeforeAfter, OrientationStats, TargetBeforeAfter,
    TargetSummary,
};
