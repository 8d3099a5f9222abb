//! Screw-axis (axis measurement) method: joint axes from points swept by one joint.
//!
//! One joint moves in small steps from a low to a high angle while a laser tracker
//! measures a reflector on its child link. The points lie on a circle in a plane
//! perpendicular to the joint axis. [`fit_axis`] recovers, in the measurement frame:
//!
//! 1. the plane ([`fit_plane`], total least squares by default; the paper's regression
//!    `z = λ1 x + λ2 y + λ3` is [`PlaneMethod::Regression`] and degenerates for vertical
//!    planes); its normal is the axis direction;
//! 2. the sign of the direction by the right-hand rule: with `c` the circle centre and
//!    the points ordered by **increasing joint angle**, the signed angle
//!    `φ = Σ_k atan2(((q_k - c) × (q_{k+1} - c)) · n, (q_k - c) · (q_{k+1} - c))` over all
//!    consecutive pairs must be positive (the paper's eq. 7-8 use three points only);
//!    `|φ|` is the swept angle. When the recorded joint angles are given, each step
//!    (which `atan2` folds into `(-π, π]`) is first unwrapped to the multiple of 2π
//!    nearest the recorded step, so steps beyond 180° and sweeps beyond 360° are read
//!    as recorded (`fit::unwrap_steps`);
//! 3. the circle in plane coordinates ([`fit_circle_2d`]): centre = a point on the axis,
//!    radius, RMS residual;
//! 4. the direction covariance. To first order the TLS normal error is
//!    `δn = -S^{-1} Σ_i q_i (e_i · n)` in the plane's tangent basis, with `q_i` the
//!    centred in-plane coordinates, `S = Σ_i q_i q_i^T` (2 x 2 in-plane scatter) and
//!    `e_i` the point errors. For isotropic noise of standard deviation `σ` per
//!    coordinate, `Cov(δn) = σ² S^{-1}` (rad²). `σ` is [`AxisFitOptions::sigma`] if
//!    given, else `σ̂² = Σ_i d_i² / (N - 3)` from the distances `d_i` to the plane. The
//!    3 x 3 form is `B σ² S^{-1} B^T` with `B = [u v]`.
//!
//! Units: metres and radians. Several estimates of the same axis (several reflectors
//! during one sweep) are merged by [`combine`]. Converting axes to URDF `rpy` needs the
//! kinematic chain and is done elsewhere.
//!
//! ```
//! use nalgebra::{Point3, Vector3};
//! use urdfcal::axis::{fit_axis, AxisFitOptions};
//!
//! // A reflector 0.1 m from the z axis, swept from 0 to 60 deg in 1 deg steps.
//! let angles: Vec<f64> = (0..=60).map(|k| f64::from(k).to_radians()).collect();
//! let points: Vec<_> = angles
//!     .iter()
//!     .map(|t| Point3::new(0.1 * t.cos(), 0.1 * t.sin(), 0.5))
//!     .collect();
//! let fit = fit_axis(&points, Some(&angles), &AxisFitOptions::default()).unwrap();
//! assert!((fit.direction.into_inner() - Vector3::z()).norm() < 1e-12);
//! assert!((fit.point_on_axis - Point3::new(0.0, 0.0, 0.5)).norm() < 1e-12);
//! assert!((fit.radius - 0.1).abs() < 1e-12);
//! assert!((fit.sweep - 60f64.to_radians()).abs() < 1e-12);
//! ```

mod circle;
mod combine;
mod error;
mod fit;
pub mod orient;
mod plane;
pub mod sweeps;

pub use circle::{fit_circle_2d, CircleFit};
pub use combine::{
    angle_between, chi2_upper_tail_even, combine, tangent_basis, Agreement, AxisEstimate,
    CombinedAxis,
};
pub use error::AxisError;
pub use fit::{fit_axis, AxisFit, AxisFitOptions, AxisWarning};
pub use plane::{
    fit_plane, PlaneFit, PlaneMethod, RegressionInfo, COLLINEAR_TOLERANCE,
    REGRESSION_SINGULAR_CONDITION,
};
pub use sweeps::{
    fit_each_sweep, fit_sweeps, measure_axes, orient_joints, EachSweep, JointAxis,
    JointMeasurement, SkippedSweep, SweepAxes, SweepError, SweepFit,
};
