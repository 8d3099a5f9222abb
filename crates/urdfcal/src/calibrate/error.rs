//! Errors of a calibration, and whether they are the input's fault.

use crate::axis::SweepError;
use crate::estimate::lm::LmError;
use crate::estimate::EstimateError;
use crate::params::SelectError;
use crate::problem::ProblemError;
use crate::ErrorKind;

/// Errors of [`crate::calibrate::calibrate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibError {
    /// The method needs data that was not given.
    #[error("method '{method}' needs {what}")]
    Missing {
        /// The method.
        method: &'static str,
        /// What it needs.
        what: &'static str,
    },
    /// Fewer poses than parameters.
    #[error("{file}: {n} poses give {rows} equations for {params} parameters: at least {need} poses are needed")]
    TooFewPoses {
        /// The poses file.
        file: String,
        /// Poses given.
        n: usize,
        /// Equations (3 per pose).
        rows: usize,
        /// Parameters.
        params: usize,
        /// Poses needed.
        need: usize,
    },
    /// The sweeps could not be fitted or turned into orientations.
    #[error(transparent)]
    Sweeps(#[from] SweepError),
    /// The identifiability analysis refused the data.
    #[error(transparent)]
    Select(#[from] SelectError),
    /// A linear estimator failed.
    #[error("{0}")]
    Estimate(#[from] EstimateError),
    /// The nonlinear solver failed (`file` is the poses file).
    #[error("{file}: {source}")]
    Lm {
        /// The poses file.
        file: String,
        /// What failed.
        source: LmError,
    },
    /// The measurement model does not fit the chain.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// Inconsistent input (the message says which).
    #[error("{0}")]
    Invalid(String),
}

impl CalibError {
    /// Whether the input or urdfcal is at fault.
    pub fn kind(&self) -> ErrorKind {
        match self {
            CalibError::Select(SelectError::Analysis(_)) => ErrorKind::Internal,
            CalibError::Estimate(
                EstimateError::NonFinite { .. } | EstimateError::DimensionMismatch { .. },
            ) => ErrorKind::Internal,
            CalibError::Lm {
                source:
                    LmError::NonFinite { .. }
                    | LmError::DimensionMismatch { .. }
                    | LmError::NonFiniteStart { .. },
                ..
            } => ErrorKind::Internal,
            CalibError::Problem(_) => ErrorKind::Internal,
            _ => ErrorKind::Input,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numerical_failures_are_internal_and_bad_data_is_input() {
        let nan = CalibError::Lm {
            file: "p.csv".into(),
            source: LmError::NonFinite {
                block: 3,
                row: 1,
                what: "Jacobian".into(),
            },
        };
        assert_eq!(nan.kind(), ErrorKind::Internal);
        let option = CalibError::Lm {
            file: "p.csv".into(),
            source: LmError::InvalidOption {
                name: "ftol",
                value: -1.0,
                reason: "must be non-negative",
            },
        };
        assert_eq!(option.kind(), ErrorKind::Input);
        let rank = CalibError::Estimate(EstimateError::Underdetermined {
            rows: 3,
            params: 17,
        });
        assert_eq!(rank.kind(), ErrorKind::Input);
        let internal = CalibError::Estimate(EstimateError::NonFinite {
            what: "step 2: H".into(),
        });
        assert_eq!(internal.kind(), ErrorKind::Internal);
        let few = CalibError::Select(SelectError::InsufficientPoses {
            file: "p.csv".into(),
            poses: 5,
            rows: 15,
            rank: 15,
            structural_rank: 31,
            candidates: 52,
            need: 11,
        });
        assert_eq!(few.kind(), ErrorKind::Input);
        assert!(few.to_string().contains("at least 11"));
    }
}
