//! The methods `compare` runs on the digital twin ([`crate::sim::twin`]), each with the
//! row of the paper's Table 6 it reproduces.
//!
//! The paper's rows use its own methods: the axis method (sweep planes; total least
//! squares here, the regression of its eq. 5 being degenerate on Baxter's vertical
//! planes, SPEC §3) followed by the Kalman filter with its settings (`P0 = Q = 1e-4 I`,
//! `R = 1e-2 I`, SI), least squares on the 17 identifiable positions and the tool, and
//! the axis method alone (orientations from the sweeps, nominal positions). Then
//! urdfcal's nonlinear fit of the geometry (positions, orientations, offsets, base,
//! tool): the base group absorbs the tracker frame.
//!
//! Given the robot's compliance model (its masses and gravity), [`twin_methods`] adds
//! `lm` and `ekf` with the `compliance` group (issue 9 item 5); `compare` prints them
//! after the geometry-only row.

use super::compare::MethodSpec;
use super::options::{CalibrateOptions, KfConfig, KfPreset, Method};
use crate::axis::PlaneMethod;
use crate::model::ComplianceModel;
use crate::params::Group;
use crate::sim::twin::{Table6Row, TABLE6};

/// One method of the twin's comparison and the paper's row it stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct TwinMethod {
    /// The method.
    pub spec: MethodSpec,
    /// The paper's figures for it (Table 6), when it is one of the paper's methods.
    pub paper: Option<Table6Row>,
}

/// The paper's Table 6 row with this label.
pub fn table6(label: &str) -> Option<Table6Row> {
    TABLE6.iter().copied().find(|r| r.label == label)
}

/// The groups of the geometry-only nonlinear fit on the twin.
pub const TWIN_GEOMETRY_GROUPS: [Group; 5] = [
    Group::Positions,
    Group::Orientations,
    Group::Offsets,
    Group::Base,
    Group::Tool,
];

/// The twin's methods (module docs), σ the pose noise where a file has no `sigma`;
/// with `compliance` (the nominal robot's masses and gravity) also `lm` and `ekf` with
/// the joint compliances.
pub fn twin_methods(sigma_m: f64, compliance: Option<&ComplianceModel>) -> Vec<TwinMethod> {
    let linear = |method, preset| {
        let mut o = CalibrateOptions {
            method,
            kf: KfConfig::preset(preset),
            sigma_m,
            ..CalibrateOptions::default()
        };
        o.axis.plane_method = PlaneMethod::TotalLeastSquares;
        o
    };
    let mut lm = CalibrateOptions {
        method: Method::Lm,
        sigma_m,
        ..CalibrateOptions::default()
    };
    lm.nonlinear.groups = TWIN_GEOMETRY_GROUPS.to_vec();
    lm.nonlinear.use_sweeps = false;
    let mut methods = vec![
        TwinMethod {
            spec: MethodSpec::new(
                "axis + kf (paper kf settings, tls planes)",
                linear(Method::AxisKf, KfPreset::Paper),
            ),
            paper: table6("axis + KF"),
        },
        TwinMethod {
            spec: MethodSpec::new(
                "lsq (positions)",
                linear(Method::Lsq, KfPreset::Statistical),
            ),
            paper: table6("least squares"),
        },
        TwinMethod {
            spec: MethodSpec::new(
                "axis (tls planes, nominal positions)",
                linear(Method::Axis, KfPreset::Statistical),
            ),
            paper: table6("axis method"),
        },
        TwinMethod {
            spec: MethodSpec::new("lm (geometry only)", lm.clone()),
            paper: None,
        },
    ];
    if let Some(model) = compliance {
        let mut groups = TWIN_GEOMETRY_GROUPS.to_vec();
        groups.push(Group::Compliance);
        for (name, method) in [
            ("lm (geometry + compliance)", Method::Lm),
            ("ekf (geometry + compliance)", Method::Ekf),
        ] {
            let mut o = lm.clone();
            o.method = method;
            o.nonlinear.groups = groups.clone();
            o.nonlinear.compliance = Some(model.clone());
            methods.push(TwinMethod {
                spec: MethodSpec::new(name, o),
                paper: None,
            });
        }
    }
    methods
}
