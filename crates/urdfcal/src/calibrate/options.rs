//! What a calibration is asked to do: the method and its settings.

use super::model::{CvOptions, GroupPriors, WeakRule};
use crate::axis::AxisFitOptions;
use crate::estimate::lm::Loss;
use crate::estimate::{Covariance, KfSettings};
use crate::names::{parse_name, ParseNameError};
use crate::params::Group;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A calibration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Orientations from the sweeps only.
    Axis,
    /// Orientations from the sweeps, then the Kalman filter on positions (the paper's).
    #[serde(rename = "axis+kf")]
    AxisKf,
    /// The Kalman filter on the identifiable positions and the tool point.
    Kf,
    /// Least squares on the same linear model.
    Lsq,
    /// Levenberg–Marquardt over the selected parameter groups (sweeps as axis priors).
    Lm,
    /// Extended Kalman filter over the selected parameter groups.
    Ekf,
}

impl Method {
    /// Every method, in the order the command line lists them.
    pub const ALL: [Method; 6] = [
        Method::AxisKf,
        Method::Axis,
        Method::Kf,
        Method::Lsq,
        Method::Lm,
        Method::Ekf,
    ];

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Axis => "axis",
            Method::AxisKf => "axis+kf",
            Method::Kf => "kf",
            Method::Lsq => "lsq",
            Method::Lm => "lm",
            Method::Ekf => "ekf",
        }
    }

    /// One line on what the method does.
    pub fn description(self) -> &'static str {
        match self {
            Method::AxisKf => {
                "Orientations from the sweeps, then the Kalman filter on positions (the paper's)"
            }
            Method::Axis => "Orientations from the sweeps only",
            Method::Kf => "The Kalman filter on the identifiable positions and the tool point",
            Method::Lsq => "Least squares on the same linear model",
            Method::Lm => {
                "Levenberg–Marquardt over the --params groups (sweeps enter as axis priors)"
            }
            Method::Ekf => "Extended Kalman filter over the --params groups",
        }
    }

    /// Whether the method needs measured poses.
    pub fn needs_poses(self) -> bool {
        self != Method::Axis
    }

    /// Whether the method needs sweeps.
    pub fn needs_sweeps(self) -> bool {
        matches!(self, Method::Axis | Method::AxisKf)
    }

    /// Whether the method runs the linear Kalman filter (and so has [`KfConfig`]).
    pub fn uses_kf(self) -> bool {
        matches!(self, Method::Kf | Method::AxisKf)
    }
}

/// Named Kalman filter settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KfPreset {
    /// `Q = 0`, `R = σ² I` (σ per pose from the file or the option), `P0 = 1 m² · I`.
    Statistical,
    /// The paper's `P0 = Q = 1e-4 I`, `R = 1e-2 I`, read in SI units.
    Paper,
    /// `P0 = Q = 1e-4 m²`, `R = 1e-2 mm² = 1e-8 m²`: the unit mix that reproduces the
    /// paper's Table 4 (SPEC §4).
    PaperTable4,
}

impl KfPreset {
    /// Every preset.
    pub const ALL: [KfPreset; 3] = [
        KfPreset::Statistical,
        KfPreset::Paper,
        KfPreset::PaperTable4,
    ];

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            KfPreset::Statistical => "statistical",
            KfPreset::Paper => "paper",
            KfPreset::PaperTable4 => "paper-table4",
        }
    }

    /// One line on the settings.
    pub fn description(self) -> &'static str {
        match self {
            KfPreset::Statistical => {
                "Q = 0, R = σ²I, P0 = 1 m²·I: equals least squares; P is the covariance"
            }
            KfPreset::Paper => "The paper's P0 = Q = 1e-4 I, R = 1e-2 I in SI units",
            KfPreset::PaperTable4 => {
                "P0 = Q = 1e-4 m², R = 1e-2 mm²: the unit mix that reproduces the paper's Table 4"
            }
        }
    }
}

/// Kalman filter configuration: a preset, and explicit overrides (SI units: m²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KfConfig {
    /// The preset.
    pub preset: KfPreset,
    /// Override of the initial covariance `P0` (isotropic, m²).
    pub p0: Option<f64>,
    /// Override of the random-walk covariance `Q` (isotropic, m²).
    pub q: Option<f64>,
    /// Override of the measurement covariance `R` (isotropic, m²).
    pub r: Option<f64>,
}

impl Default for KfConfig {
    fn default() -> Self {
        KfConfig {
            preset: KfPreset::Statistical,
            p0: None,
            q: None,
            r: None,
        }
    }
}

impl KfConfig {
    /// A preset without overrides.
    pub fn preset(preset: KfPreset) -> KfConfig {
        KfConfig {
            preset,
            ..KfConfig::default()
        }
    }

    /// The filter settings, and whether the poses' own σ should be used as `R`
    /// (a σ of 0, noise-free, is floored at [`crate::data::SIGMA_FLOOR_M`]).
    pub fn settings(&self, sigma_m: f64) -> (KfSettings, bool) {
        let (mut s, mut use_row_sigma) = match self.preset {
            KfPreset::Statistical => (
                KfSettings::statistical(crate::data::sigma_floored(sigma_m)),
                true,
            ),
            KfPreset::Paper => (KfSettings::paper(), false),
            KfPreset::PaperTable4 => (
                KfSettings::new(
                    Covariance::Isotropic(1e-4),
                    Covariance::Isotropic(1e-4),
                    Covariance::Isotropic(1e-8),
                ),
                false,
            ),
        };
        if let Some(p0) = self.p0 {
            s.p0 = Covariance::Isotropic(p0);
        }
        if let Some(q) = self.q {
            s.q = Covariance::Isotropic(q);
        }
        if let Some(r) = self.r {
            s.r = Covariance::Isotropic(r);
            use_row_sigma = false;
        }
        (s, use_row_sigma)
    }

    /// Whether `P` is the covariance of the estimate (`Q = 0` and `R` the real noise).
    pub fn is_statistical(&self) -> bool {
        self.preset == KfPreset::Statistical && self.q.unwrap_or(0.0) == 0.0 && self.r.is_none()
    }
}

/// Named EKF settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EkfPreset {
    /// `Q = 0`, `R = σ_i² I`, `P0 = diag(prior std²)` ([`EkfConfig`]).
    Statistical,
    /// The paper's `P0 = Q = 1e-4 I`, `R = 1e-2 I` (SI units); `P` is then no
    /// covariance.
    Paper,
}

impl EkfPreset {
    /// Every preset.
    pub const ALL: [EkfPreset; 2] = [EkfPreset::Statistical, EkfPreset::Paper];

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            EkfPreset::Statistical => "statistical",
            EkfPreset::Paper => "paper",
        }
    }

    /// One line on the settings.
    pub fn description(self) -> &'static str {
        match self {
            EkfPreset::Statistical => "Q = 0, R = σ²I, prior 5 mm / 10 mrad",
            EkfPreset::Paper => "The paper's P0 = Q = 1e-4 I, R = 1e-2 I (SI units)",
        }
    }
}

macro_rules! spelled {
    ($($t:ty => $what:literal),*) => {$(
        impl FromStr for $t {
            type Err = ParseNameError;
            /// The command-line spelling ([`Self::as_str`]), case-insensitive.
            fn from_str(s: &str) -> Result<Self, ParseNameError> {
                parse_name(s, $what, &<$t>::ALL, <$t>::as_str)
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    )*};
}
spelled!(Method => "method", KfPreset => "Kalman filter preset", EkfPreset => "EKF preset");

/// EKF configuration. Defaults: statistical, 5 mm / 10 mrad prior, one pass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EkfConfig {
    /// The preset.
    pub preset: EkfPreset,
    /// Prior standard deviation of translations (m): origins, base, tool, prismatic
    /// offsets. Default `5e-3`.
    pub prior_std_m: f64,
    /// Prior standard deviation of angles (rad): orientations, base rotation, revolute
    /// offsets. Default `10e-3`.
    pub prior_std_rad: f64,
    /// Passes over the poses (default 1 = the plain EKF; see [`crate::estimate::ekf`]).
    pub passes: usize,
    /// Prior standard deviation of compliances (rad/(N·m), or m/N), prior centred on
    /// the start value. Default `2e-3` (stiffness 500 N·m/rad).
    #[serde(default = "default_prior_compliance")]
    pub prior_std_compliance: f64,
    /// Prior standard deviation of the payload mass (kg). Default `2`.
    #[serde(default = "default_prior_payload")]
    pub prior_std_payload_kg: f64,
}

fn default_prior_compliance() -> f64 {
    2e-3
}

fn default_prior_payload() -> f64 {
    2.0
}

impl Default for EkfConfig {
    fn default() -> Self {
        EkfConfig {
            preset: EkfPreset::Statistical,
            prior_std_m: 5e-3,
            prior_std_rad: 10e-3,
            passes: 1,
            prior_std_compliance: default_prior_compliance(),
            prior_std_payload_kg: default_prior_payload(),
        }
    }
}

/// Options of the nonlinear methods. Each field's default is stated in its doc.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearOptions {
    /// Parameter groups to estimate. Default positions, orientations, tool.
    pub groups: Vec<Group>,
    /// Robust loss per pose, on `‖r_i‖ / σ_i` (so `Huber(k)`: `k` standard deviations of
    /// one axis). Default none.
    pub loss: Loss,
    /// LM trial steps at most. Default 100.
    pub max_iterations: usize,
    /// With method `lm`, use the sweeps, when given, as axis-direction priors. Default
    /// `true`.
    pub use_sweeps: bool,
    /// Floor on the standard deviation of a measured axis direction (rad), so that
    /// noise-free sweeps do not get infinite weight. Default `1e-5`.
    pub axis_min_std_rad: f64,
    /// Relative rank threshold of the identifiability analysis and of LM's covariance
    /// ([`crate::params::identifiability::IdentOptions::rank_tol`]). Default `1e-8`.
    pub rank_tol: f64,
    /// A length whose standard error at the LM solution exceeds this (m) is not
    /// determined by the data: it is fixed at nominal and the fit repeated
    /// ([`crate::calibrate::Refit`]). Default `0.1`, more than any plausible geometric
    /// error.
    pub max_std_m: f64,
    /// The same for angles (rad). Default `0.1`.
    pub max_std_rad: f64,
    /// The same for compliances (rad/(N·m), or m/N). Default `0.01` (a stiffness
    /// of 100 N·m/rad: softer than any robot joint that holds its own arm).
    pub max_std_compliance: f64,
    /// The same for the payload mass (kg). Default `10`.
    pub max_std_payload_kg: f64,
    /// The URDF's masses, gravity and payload point: needed by the groups
    /// `compliance` and `payload` ([`crate::model::compliance`]). Default none.
    pub compliance: Option<crate::model::ComplianceModel>,
    /// EKF settings.
    pub ekf: EkfConfig,
    /// Weakly determined parameters: fixed unless [`WeakRule::keep`]
    /// ([`crate::calibrate::model`]). Default: fixed, threshold 0.5 × (10 mm, 20 mrad).
    pub weak: WeakRule,
    /// Parameter names or globs never to estimate (`--fix`). Default none.
    pub fix: Vec<String>,
    /// Parameter names or globs to estimate whatever [`NonlinearOptions::groups`] says,
    /// exempt from the weak rule (`--free`). Default none.
    pub free: Vec<String>,
    /// Gaussian priors centred on nominal: the fit is then a maximum a posteriori
    /// estimate (`--prior`). Default none.
    pub priors: Option<GroupPriors>,
    /// Cross-validated choice among nested models (`--select cv[:K]`;
    /// [`crate::calibrate::select`]). Default none: the model of `groups`.
    pub select: Option<CvOptions>,
}

impl Default for NonlinearOptions {
    fn default() -> Self {
        NonlinearOptions {
            groups: vec![Group::Positions, Group::Orientations, Group::Tool],
            loss: Loss::None,
            max_iterations: 100,
            use_sweeps: true,
            axis_min_std_rad: 1e-5,
            rank_tol: 1e-8,
            max_std_m: 0.1,
            max_std_rad: 0.1,
            max_std_compliance: 0.01,
            max_std_payload_kg: 10.0,
            compliance: None,
            ekf: EkfConfig::default(),
            weak: WeakRule::default(),
            fix: Vec::new(),
            free: Vec::new(),
            priors: None,
            select: None,
        }
    }
}

/// Options of [`crate::calibrate::calibrate`]. Defaults: `axis+kf`, statistical filter,
/// σ = 1 mm, total least-squares planes, and the [`NonlinearOptions`] defaults for `lm`
/// and `ekf`.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrateOptions {
    /// The method.
    pub method: Method,
    /// The linear Kalman filter's settings (`kf`, `axis+kf`).
    pub kf: KfConfig,
    /// Pose measurement σ per axis, metres, when the poses file has no `sigma` column
    /// (default 1 mm).
    pub sigma_m: f64,
    /// Trust the stated σ (the file's `sigma` column or [`CalibrateOptions::sigma_m`])
    /// for the standard errors, the bound and the noise floor. Default `false`: they
    /// use the a-posteriori σ ([`crate::calibrate::Calibration::residual_scale`] times
    /// the stated one).
    pub sigma_fixed: bool,
    /// The axis fits of the sweeps.
    pub axis: AxisFitOptions,
    /// Options of `lm` and `ekf`.
    pub nonlinear: NonlinearOptions,
}

impl Default for CalibrateOptions {
    fn default() -> Self {
        CalibrateOptions {
            method: Method::AxisKf,
            kf: KfConfig::default(),
            sigma_m: 1e-3,
            sigma_fixed: false,
            axis: AxisFitOptions::default(),
            nonlinear: NonlinearOptions::default(),
        }
    }
}
