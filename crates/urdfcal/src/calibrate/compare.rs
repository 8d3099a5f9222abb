//! Every method on one data set: the table of the paper's Table 6, with the yardsticks.
//!
//! [`compare`] runs each [`MethodSpec`] on the identification poses (and the sweeps,
//! when given: methods that need them are skipped without), measures each result on the
//! validation poses, and adds two estimation bounds ([`crate::report::estimation_bound`]):
//! one for the paper's identifiable positions ([`paper_scheme`]) and one for the
//! parameters the first `lm` without axis priors estimated. Both are evaluated at the
//! truth when it is known (simulations), else at the nominal parameters (the paper's
//! positions) and at `lm`'s estimate (its parameters).

use super::error::CalibError;
use super::options::{CalibrateOptions, KfConfig, KfPreset, Method};
use super::result::Calibration;
use super::run::calibrate;
use crate::axis::PlaneMethod;
use crate::data::{PoseSet, SweepSet};
use crate::model::{Chain, Params};
use crate::params::scheme::paper_scheme;
use crate::report::{estimation_bound, Bound, ErrorSummary, PoseErrors};

/// The methods of the paper's study and the corrected and nonlinear ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MethodId {
    /// The filter with the paper's settings (SI units).
    KfPaper,
    /// The filter with the paper's Table 4 unit mix.
    KfPaperTable4,
    /// The statistical filter (the default).
    KfStatistical,
    /// Least squares.
    Lsq,
    /// The paper's two-step pipeline as it did it: regression planes, paper filter.
    AxisKfPaper,
    /// The two-step pipeline corrected: total least squares, statistical filter.
    AxisKfTls,
    /// Levenberg–Marquardt on the poses alone.
    Lm,
    /// Levenberg–Marquardt with the sweeps' axes as priors.
    LmSweeps,
    /// The extended Kalman filter (statistical, one pass).
    Ekf,
}

impl MethodId {
    /// All nine.
    pub const ALL: [MethodId; 9] = [
        MethodId::KfPaper,
        MethodId::KfPaperTable4,
        MethodId::KfStatistical,
        MethodId::Lsq,
        MethodId::AxisKfPaper,
        MethodId::AxisKfTls,
        MethodId::Lm,
        MethodId::LmSweeps,
        MethodId::Ekf,
    ];

    /// One of the paper's six (the filter and least-squares variants and the two-step
    /// pipelines), not a nonlinear method.
    pub fn is_paper(self) -> bool {
        !matches!(self, MethodId::Lm | MethodId::LmSweeps | MethodId::Ekf)
    }

    /// The row label of the tables.
    pub fn label(self) -> &'static str {
        match self {
            MethodId::KfPaper => "kf (paper settings)",
            MethodId::KfPaperTable4 => "kf (paper-table4 units)",
            MethodId::KfStatistical => "kf (statistical, default)",
            MethodId::Lsq => "lsq",
            MethodId::AxisKfPaper => "axis+kf (paper: regression, paper kf)",
            MethodId::AxisKfTls => "axis+kf (tls, statistical kf)",
            MethodId::Lm => "lm",
            MethodId::LmSweeps => "lm + sweeps",
            MethodId::Ekf => "ekf",
        }
    }

    /// The options, with σ the pose noise (metres).
    pub fn options(self, sigma_m: f64) -> CalibrateOptions {
        let linear = |method, preset, plane_method| {
            let mut o = CalibrateOptions {
                method,
                kf: KfConfig::preset(preset),
                sigma_m,
                ..CalibrateOptions::default()
            };
            o.axis.plane_method = plane_method;
            o
        };
        let nonlinear = |method, use_sweeps| {
            let mut o = CalibrateOptions {
                method,
                sigma_m,
                ..CalibrateOptions::default()
            };
            o.nonlinear.use_sweeps = use_sweeps;
            o
        };
        let tls = PlaneMethod::TotalLeastSquares;
        match self {
            MethodId::KfPaper => linear(Method::Kf, KfPreset::Paper, tls),
            MethodId::KfPaperTable4 => linear(Method::Kf, KfPreset::PaperTable4, tls),
            MethodId::KfStatistical => linear(Method::Kf, KfPreset::Statistical, tls),
            MethodId::Lsq => linear(Method::Lsq, KfPreset::Statistical, tls),
            MethodId::AxisKfPaper => {
                linear(Method::AxisKf, KfPreset::Paper, PlaneMethod::Regression)
            }
            MethodId::AxisKfTls => linear(Method::AxisKf, KfPreset::Statistical, tls),
            MethodId::Lm => nonlinear(Method::Lm, false),
            MethodId::LmSweeps => nonlinear(Method::Lm, true),
            MethodId::Ekf => nonlinear(Method::Ekf, false),
        }
    }
}

/// A named method with its options.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodSpec {
    /// Which of the standard methods, if it is one.
    pub id: Option<MethodId>,
    /// The row label.
    pub name: String,
    /// The options.
    pub opts: CalibrateOptions,
}

impl MethodSpec {
    /// A method of the caller's own.
    pub fn new(name: &str, opts: CalibrateOptions) -> MethodSpec {
        MethodSpec {
            id: None,
            name: name.to_string(),
            opts,
        }
    }

    /// A standard method.
    pub fn standard(id: MethodId, sigma_m: f64) -> MethodSpec {
        MethodSpec {
            id: Some(id),
            name: id.label().to_string(),
            opts: id.options(sigma_m),
        }
    }

    /// Whether the method uses sweeps (the axis methods, and `lm` with axis priors).
    pub fn uses_sweeps(&self) -> bool {
        self.opts.method.needs_sweeps()
            || (self.opts.method == Method::Lm && self.opts.nonlinear.use_sweeps)
    }
}

/// The methods of the paper's study, and the corrected ones, with σ the pose noise:
/// the filter with the paper's settings (SI units, and the Table 4 unit mix), the
/// statistical filter, least squares, and the axis + filter pipeline both as the paper
/// did it (regression planes, paper settings) and corrected (total least squares,
/// statistical filter).
pub fn paper_methods(sigma_m: f64) -> Vec<MethodSpec> {
    MethodId::ALL
        .iter()
        .filter(|id| id.is_paper())
        .map(|&id| MethodSpec::standard(id, sigma_m))
        .collect()
}

/// [`paper_methods`] and the nonlinear ones over positions, orientations and the tool:
/// `lm` (poses only), `lm + sweeps` (the sweeps' axes as priors), `ekf` (default
/// statistical settings, one pass).
pub fn all_methods(sigma_m: f64) -> Vec<MethodSpec> {
    MethodId::ALL
        .iter()
        .map(|&id| MethodSpec::standard(id, sigma_m))
        .collect()
}

/// One method's outcome on the validation poses.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodOutcome {
    /// Which standard method, if one.
    pub id: Option<MethodId>,
    /// The row label.
    pub name: String,
    /// `Err` carries the reason a method failed on this data (e.g. a degenerate fit).
    pub result: Result<(Calibration, ErrorSummary), CalibError>,
}

/// The data of a comparison.
#[derive(Debug, Clone, Copy)]
pub struct CompareData<'a> {
    /// Identification poses.
    pub identify: &'a PoseSet,
    /// Validation poses.
    pub validate: &'a PoseSet,
    /// Sweeps, when measured.
    pub sweeps: Option<&'a SweepSet>,
    /// The true parameters, when known (simulations).
    pub truth: Option<&'a Params>,
    /// Pose σ (metres) where the poses files have no `sigma` column.
    pub sigma_m: f64,
}

/// Every method's outcome, the nominal model's errors and the bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The nominal model on the validation poses.
    pub before: ErrorSummary,
    /// Each method that ran, in the order given.
    pub methods: Vec<MethodOutcome>,
    /// Methods skipped because they need sweeps and there were none.
    pub skipped: Vec<String>,
    /// The bound for the paper's identifiable positions.
    pub bound: Option<Bound>,
    /// How many positions that is.
    pub bound_params: usize,
    /// The bound for the parameters the first `lm` without axis priors estimated.
    pub nonlinear_bound: Option<Bound>,
    /// How many parameters that `lm` estimated.
    pub nonlinear_bound_params: Option<usize>,
}

/// Runs every method of `methods` on `data` (see the module docs).
pub fn compare(
    chain: &Chain,
    nominal: &Params,
    data: &CompareData<'_>,
    methods: &[MethodSpec],
) -> Comparison {
    compare_with_progress(chain, nominal, data, methods, &|_, _| {})
}

/// [`compare`], calling `progress(done, total)` after each method (skipped ones too),
/// `total = methods.len()`.
pub fn compare_with_progress(
    chain: &Chain,
    nominal: &Params,
    data: &CompareData<'_>,
    methods: &[MethodSpec],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Comparison {
    let validate = data.validate;
    let before = PoseErrors::of(&chain.kinematics(nominal.as_slice()), validate).summary();
    let mut outcomes = Vec::new();
    let mut skipped = Vec::new();
    for (k, m) in methods.iter().enumerate() {
        if m.uses_sweeps() && data.sweeps.is_none() {
            skipped.push(m.name.clone());
            progress(k + 1, methods.len());
            continue;
        }
        let result =
            calibrate(chain, nominal, Some(data.identify), data.sweeps, &m.opts).map(|c| {
                let s = PoseErrors::of(
                    &chain.kinematics(c.params.as_slice()),
                    &c.model_poses(chain, validate),
                )
                .summary();
                (c, s)
            });
        outcomes.push(MethodOutcome {
            id: m.id,
            name: m.name.clone(),
            result,
        });
        progress(k + 1, methods.len());
    }
    let at = data.truth.unwrap_or(nominal);
    let positions = paper_scheme(chain).identifiable;
    let bound = estimation_bound(chain, at, &positions, data.identify, validate, data.sigma_m);
    let first_lm = outcomes
        .iter()
        .filter_map(|o| o.result.as_ref().ok())
        .find(|(c, _)| {
            c.method == Method::Lm && c.lm.as_ref().is_some_and(|l| l.axis_priors.is_empty())
        });
    let nonlinear_bound_params = first_lm.map(|(c, _)| c.estimated.len());
    let nonlinear_bound = first_lm.and_then(|(c, _)| {
        estimation_bound(
            chain,
            data.truth.unwrap_or(&c.params),
            &c.estimated,
            data.identify,
            validate,
            data.sigma_m,
        )
    });
    Comparison {
        before,
        methods: outcomes,
        skipped,
        bound_params: positions.len(),
        bound,
        nonlinear_bound,
        nonlinear_bound_params,
    }
}
