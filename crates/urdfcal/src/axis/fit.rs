//! One sweep's axis: the plane, the sign, the circle and the direction's covariance
//! (the steps and formulas are in the [`crate::axis`] docs).

use super::circle::{fit_circle_2d, CircleFit};
use super::combine::AxisEstimate;
use super::error::AxisError;
use super::plane::{fit_plane, PlaneFit, PlaneMethod};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Point2, Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// Options of [`fit_axis`]. Each field's doc states its default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisFitOptions {
    /// Plane fit. Default [`PlaneMethod::TotalLeastSquares`].
    pub plane_method: PlaneMethod,
    /// Known standard deviation of the measurement noise per coordinate (m). Default
    /// `None`: estimated from the distances to the plane (needs at least 4 points).
    pub sigma: Option<f64>,
    /// Smallest accepted sweep, measured about the fitted circle and, if joint angles
    /// are given, commanded (rad). Default 5° (0.0873 rad).
    pub min_sweep: f64,
    /// With [`PlaneMethod::Regression`], warn when the TLS normal's `|n_z|` is below
    /// this. Default 0.1.
    pub vertical_threshold: f64,
    /// Warn when the measured and commanded sweeps differ by more than this fraction of
    /// the commanded one (catches degrees given as radians). Default 0.1.
    pub sweep_mismatch_tolerance: f64,
    /// Gauss–Newton iterations of the circle fit. Default 20.
    pub circle_max_iterations: usize,
}

impl Default for AxisFitOptions {
    fn default() -> Self {
        AxisFitOptions {
            plane_method: PlaneMethod::TotalLeastSquares,
            sigma: None,
            min_sweep: 5f64.to_radians(),
            vertical_threshold: 0.1,
            sweep_mismatch_tolerance: 0.1,
            circle_max_iterations: 20,
        }
    }
}

/// Something questionable about a fit that still produced a result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum AxisWarning {
    /// The regression plane was used on a nearly vertical plane: its normal is
    /// unreliable (errors of tens to hundreds of mrad).
    RegressionNearlyVertical {
        /// `|n_z|` of the TLS normal.
        normal_z: f64,
        /// Condition number of the regression's design matrix.
        condition: f64,
    },
    /// Some steps go against the overall rotation sense (points not ordered by angle?).
    NonMonotonicSweep {
        /// Number of backward steps.
        backward_steps: usize,
        /// Largest backward step (rad).
        largest: f64,
    },
    /// The measured and commanded sweeps differ (units, wrong joint, slipping?).
    SweepMismatch {
        /// Sweep about the fitted circle (rad).
        measured: f64,
        /// Range of the given joint angles (rad).
        commanded: f64,
    },
    /// The circle's Gauss–Newton iterations did not converge.
    CircleNotConverged {
        /// Iterations done.
        iterations: usize,
    },
}

impl std::fmt::Display for AxisWarning {
    /// The warning in words, angles in degrees.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AxisWarning::RegressionNearlyVertical {
                normal_z,
                condition,
            } => write!(
                f,
                "the sweep's plane is nearly vertical (its normal, the axis, is {:.2} deg \
                 from horizontal; condition number {condition:.1e}): the regression \
                 plane's normal is unreliable (errors of tens to hundreds of mrad); use the \
                 total least-squares fit (--plane-fit tls)",
                normal_z.clamp(0.0, 1.0).asin().to_degrees()
            ),
            AxisWarning::NonMonotonicSweep {
                backward_steps,
                largest,
            } => write!(
                f,
                "{backward_steps} step(s) go against the sweep's direction (largest \
                 {:.2} deg): are the rows ordered by increasing joint angle?",
                largest.to_degrees()
            ),
            AxisWarning::SweepMismatch {
                measured,
                commanded,
            } => write!(
                f,
                "the measured sweep ({:.2} deg about the fitted circle) differs from the \
                 commanded one ({:.2} deg): check the units, the joint, or slipping",
                measured.to_degrees(),
                commanded.to_degrees()
            ),
            AxisWarning::CircleNotConverged { iterations } => write!(
                f,
                "the circle fit did not converge in {iterations} iterations: the centre \
                 and radius may be off (the direction comes from the plane and is kept)"
            ),
        }
    }
}

/// Result of [`fit_axis`] (metres, radians).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct AxisFit {
    /// Axis direction, signed by the right-hand rule of increasing joint angle.
    pub direction: Unit<Vector3<f64>>,
    /// Circle centre: a point on the axis (m).
    pub point_on_axis: Point3<f64>,
    /// Circle radius (m).
    pub radius: f64,
    /// Max minus min signed distance to the plane (m).
    pub flatness: f64,
    /// RMS distance to the plane (m).
    pub fit_rms: f64,
    /// RMS of the in-plane circle residuals (m).
    pub circle_rms: f64,
    /// Number of points.
    pub n_points: usize,
    /// Angle swept about the axis from the first to the last point in angle order
    /// (rad): the sum of the steps between consecutive points, each unwrapped by the
    /// recorded joint angles when they are given (so a sweep may exceed 2π).
    pub sweep: f64,
    /// Range of the given joint angles (rad), if given.
    pub commanded_sweep: Option<f64>,
    /// Noise standard deviation used for the covariances (m).
    pub sigma: f64,
    /// Whether `sigma` was estimated from the residuals (else given).
    pub sigma_estimated: bool,
    /// Covariance of the direction (rad²), 3 x 3, rank 2: `B σ² S^{-1} B^T` (module
    /// docs). With [`PlaneMethod::Regression`] this is still the TLS formula, evaluated
    /// in the regression plane; it does not describe the regression's own (larger,
    /// biased) error.
    pub covariance: Matrix3<f64>,
    /// The same in the plane basis `(plane.u, plane.v)` (rad²): `σ² S^{-1}`.
    pub covariance_tangent: Matrix2<f64>,
    /// Covariance of `point_on_axis` across the axis (m²).
    pub point_covariance: Matrix3<f64>,
    /// Standard deviation of the radius (m).
    pub radius_std: f64,
    /// The plane, oriented so that `plane.normal == direction`.
    pub plane: PlaneFit,
    /// The circle in plane coordinates `(plane.u, plane.v)` about `plane.centroid`.
    pub circle: CircleFit,
    /// Warnings.
    pub warnings: Vec<AxisWarning>,
}

impl AxisFit {
    /// The direction, point and covariances as an [`AxisEstimate`] (for [`combine`](super::combine()) or
    /// as a prior).
    pub fn estimate(&self) -> AxisEstimate {
        AxisEstimate {
            direction: self.direction,
            covariance: self.covariance,
            point_on_axis: self.point_on_axis,
            point_covariance: self.point_covariance,
        }
    }
}

fn check_options(opts: &AxisFitOptions) -> Result<(), AxisError> {
    let bad = |name, value, reason| {
        Err(AxisError::InvalidOption {
            name,
            value,
            reason,
        })
    };
    if let Some(s) = opts.sigma {
        if !(s.is_finite() && s > 0.0) {
            return bad("sigma", s, "must be finite and > 0");
        }
    }
    if !(opts.min_sweep.is_finite() && opts.min_sweep >= 0.0) {
        return bad("min_sweep", opts.min_sweep, "must be finite and >= 0");
    }
    if !(opts.vertical_threshold >= 0.0 && opts.vertical_threshold <= 1.0) {
        return bad(
            "vertical_threshold",
            opts.vertical_threshold,
            "must be in [0, 1]",
        );
    }
    if opts.sweep_mismatch_tolerance.is_nan() || opts.sweep_mismatch_tolerance < 0.0 {
        return bad(
            "sweep_mismatch_tolerance",
            opts.sweep_mismatch_tolerance,
            "must be >= 0",
        );
    }
    if opts.circle_max_iterations == 0 {
        return bad("circle_max_iterations", 0.0, "must be >= 1");
    }
    Ok(())
}

/// The geometric steps `step` (each in `(-π, π]`, about the current plane normal,
/// between the points `order[k]` and `order[k + 1]`) unwrapped by the recorded joint
/// angles `a`: with `d_k = a[order[k+1]] - a[order[k]]` and the plane normal's sense
/// `s = ±1` relative to the joint axis, each step becomes
/// `φ_k + 2π·round((s·d_k − φ_k) / 2π)`, the value nearest the commanded step; `s` is
/// the sense whose unwrapped steps are nearer the commanded ones (least squares). A
/// step of more than 180° (a sweep at -360/-72/+216/+360°) is then read as recorded
/// instead of as its complement.
fn unwrap_steps(step: &[f64], order: &[usize], a: &[f64]) -> Vec<f64> {
    use std::f64::consts::TAU;
    let commanded: Vec<f64> = order.windows(2).map(|w| a[w[1]] - a[w[0]]).collect();
    let unwrap = |s: f64| -> (Vec<f64>, f64) {
        let mut cost = 0.0;
        let out = step
            .iter()
            .zip(&commanded)
            .map(|(&phi, &d)| {
                let u = phi + TAU * ((s * d - phi) / TAU).round();
                cost += (u - s * d).powi(2);
                u
            })
            .collect();
        (out, cost)
    };
    let (plus, cost_plus) = unwrap(1.0);
    let (minus, cost_minus) = unwrap(-1.0);
    if cost_plus <= cost_minus {
        plus
    } else {
        minus
    }
}

/// Fits a joint axis to the points swept by one joint (see the module docs).
///
/// `points` are in the measurement frame (m). The joint angle must increase along the
/// sweep: if `angles` is `None` the points must be given in order of increasing joint
/// angle; if the recorded joint angles are given (rad, one per point), the points are
/// ordered by them, so a sweep recorded with decreasing angle gives the same axis.
///
/// Errors: too few points (3, or 4 when `sigma` must be estimated), non-finite
/// coordinates or angles, a count mismatch, fewer than 3 distinct or collinear points
/// ([`COLLINEAR_TOLERANCE`](super::COLLINEAR_TOLERANCE)), a degenerate regression, a sweep below
/// [`AxisFitOptions::min_sweep`], a failed circle fit, an invalid option.
pub fn fit_axis(
    points: &[Point3<f64>],
    angles: Option<&[f64]>,
    opts: &AxisFitOptions,
) -> Result<AxisFit, AxisError> {
    check_options(opts)?;
    let n = points.len();
    if opts.sigma.is_none() && n < 4 {
        return Err(AxisError::TooFewPoints {
            n,
            needed: 4,
            reason: "3 points fit plane and circle exactly, so the noise cannot be \
                     estimated: measure more points, or state the plane-fit noise \
                     (--axis-sigma-mm on the command line, AxisFitOptions::sigma in the library)",
        });
    }
    let order: Vec<usize> = match angles {
        None => (0..n).collect(),
        Some(a) => {
            if a.len() != n {
                return Err(AxisError::AngleCountMismatch {
                    points: n,
                    angles: a.len(),
                });
            }
            if let Some(index) = a.iter().position(|x| !x.is_finite()) {
                return Err(AxisError::NonFiniteAngle {
                    index,
                    value: a[index],
                });
            }
            let mut idx: Vec<usize> = (0..n).collect();
            idx.sort_by(|&i, &j| a[i].total_cmp(&a[j]));
            idx
        }
    };

    let mut plane = fit_plane(points, opts.plane_method)?;
    let mut q: Vec<Point2<f64>> = points.iter().map(|p| plane.project(p)).collect();
    let mut circle = fit_circle_2d(&q, opts.circle_max_iterations)?;

    // Rotation sense about the current normal, from all consecutive pairs.
    let steps = |q: &[Point2<f64>], c: &Point2<f64>| -> Vec<f64> {
        order
            .windows(2)
            .map(|w| {
                let (a, b) = (q[w[0]] - c, q[w[1]] - c);
                (a.x * b.y - a.y * b.x).atan2(a.dot(&b))
            })
            .collect()
    };
    let mut step = steps(&q, &circle.centre);
    if let Some(a) = angles {
        step = unwrap_steps(&step, &order, a);
    }
    let total: f64 = step.iter().sum();
    if total < 0.0 {
        plane = plane.flipped();
        for p in &mut q {
            p.y = -p.y;
        }
        circle.centre.y = -circle.centre.y;
        let flip = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        circle.unit_covariance = flip * circle.unit_covariance * flip;
        for s in &mut step {
            *s = -*s;
        }
    }
    let sweep = total.abs();
    if sweep < opts.min_sweep {
        return Err(AxisError::SweepTooSmall {
            what: "measured",
            sweep,
            sweep_deg: sweep.to_degrees(),
            min: opts.min_sweep,
            min_deg: opts.min_sweep.to_degrees(),
        });
    }

    let mut warnings = Vec::new();
    let commanded_sweep = angles.map(|a| a[order[n - 1]] - a[order[0]]);
    if let Some(c) = commanded_sweep {
        if c < opts.min_sweep {
            return Err(AxisError::SweepTooSmall {
                what: "commanded",
                sweep: c,
                sweep_deg: c.to_degrees(),
                min: opts.min_sweep,
                min_deg: opts.min_sweep.to_degrees(),
            });
        }
        if (sweep - c).abs() > opts.sweep_mismatch_tolerance * c {
            warnings.push(AxisWarning::SweepMismatch {
                measured: sweep,
                commanded: c,
            });
        }
    }
    if let (PlaneMethod::Regression, Some(info)) = (opts.plane_method, plane.regression) {
        if info.tls_normal_z.abs() < opts.vertical_threshold {
            warnings.push(AxisWarning::RegressionNearlyVertical {
                normal_z: info.tls_normal_z.abs(),
                condition: info.condition,
            });
        }
    }
    if !circle.converged {
        warnings.push(AxisWarning::CircleNotConverged {
            iterations: circle.iterations,
        });
    }
    // A step counts as backward if it exceeds 4x the angular noise of one point.
    let angular_noise = 4.0 * circle.rms.max(f64::EPSILON * circle.radius) / circle.radius;
    let backward: Vec<f64> = step
        .iter()
        .filter(|s| **s < -angular_noise)
        .copied()
        .collect();
    if !backward.is_empty() {
        warnings.push(AxisWarning::NonMonotonicSweep {
            backward_steps: backward.len(),
            largest: backward.iter().fold(0.0, |m: f64, s| m.max(-s)),
        });
    }

    // Noise level and covariances.
    let sum_d2: f64 = points
        .iter()
        .map(|p| plane.signed_distance(p).powi(2))
        .sum();
    let (sigma, sigma_estimated) = match opts.sigma {
        Some(s) => (s, false),
        None => ((sum_d2 / (n - 3) as f64).sqrt(), true),
    };
    let s2 = q
        .iter()
        .fold(Matrix2::zeros(), |s, p| s + p.coords * p.coords.transpose());
    let s2_inv = s2.try_inverse().ok_or_else(|| AxisError::CircleFitFailed {
        reason: format!("the in-plane scatter of the {n} points is singular: {s2}"),
    })?;
    let covariance_tangent = s2_inv * sigma.powi(2);
    let b = Matrix3x2::from_columns(&[plane.u.into_inner(), plane.v.into_inner()]);
    let covariance = b * covariance_tangent * b.transpose();
    let circle_var = match opts.sigma {
        Some(s) => s * s,
        None => circle.rms.powi(2) * n as f64 / (n - 3) as f64,
    };
    let cc = circle.unit_covariance.fixed_view::<2, 2>(0, 0) * circle_var;
    let point_covariance = b * cc * b.transpose();
    let radius_std = (circle.unit_covariance[(2, 2)] * circle_var).sqrt();

    Ok(AxisFit {
        direction: plane.normal,
        point_on_axis: plane.lift(&circle.centre),
        radius: circle.radius,
        flatness: plane.flatness,
        fit_rms: plane.fit_rms,
        circle_rms: circle.rms,
        n_points: n,
        sweep,
        commanded_sweep,
        sigma,
        sigma_estimated,
        covariance,
        covariance_tangent,
        point_covariance,
        radius_std,
        plane,
        circle,
        warnings,
    })
}
