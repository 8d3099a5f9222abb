//! Robust losses on the normalised norm of one block's residual.
//!
//! With `u = ‖r_i‖ / σ` and `s = u²`, block `i` contributes `½ σ² ρ(s)` to the cost:
//!
//! | loss     | `ρ(s)`                          | weight `ρ'(s)`        |
//! |----------|---------------------------------|-----------------------|
//! | none     | `s`                             | `1`                   |
//! | Huber k  | `s` if `u ≤ k`, else `2ku − k²` | `1`, else `k / u`     |
//! | Cauchy k | `k² ln(1 + s/k²)`               | `1 / (1 + s/k²)`      |
//!
//! Both robust `ρ` are concave in `s`, so `ρ(s) ≤ ρ(s₀) + ρ'(s₀)(s − s₀)`: the weighted
//! least-squares model built at `s₀` over-estimates the robust cost, which makes the
//! iteratively reweighted steps of the solver descent steps.

use serde::Serialize;

/// Robust loss applied per block (per pose) to `‖r_i‖ / σ`. The default is [`Loss::None`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum Loss {
    /// Plain least squares.
    #[default]
    None,
    /// Huber: quadratic up to `k` standard deviations, linear beyond (weight `k/u`).
    Huber(f64),
    /// Cauchy (Lorentzian): weight `1/(1 + u²/k²)`; outliers far beyond `k` are almost ignored.
    Cauchy(f64),
}

/// A loss that is not `none`, `huber:K` or `cauchy:K` with a positive `K`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{input}': {reason}")]
#[non_exhaustive]
pub struct ParseLossError {
    /// What was given.
    pub input: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl std::str::FromStr for Loss {
    type Err = ParseLossError;
    /// `none`, `huber:K` or `cauchy:K` (`K` in standard deviations, e.g. `huber:2`).
    fn from_str(s: &str) -> Result<Loss, ParseLossError> {
        let err = |reason| ParseLossError {
            input: s.to_string(),
            reason,
        };
        if s.trim() == "none" {
            return Ok(Loss::None);
        }
        let (kind, k) = s.split_once(':').ok_or_else(|| {
            err("expected huber:K or cauchy:K (K in standard deviations, e.g. huber:2)")
        })?;
        let k: f64 = k
            .trim()
            .parse()
            .ok()
            .filter(|k: &f64| k.is_finite() && *k > 0.0)
            .ok_or_else(|| err("K must be a positive number of standard deviations"))?;
        match kind.trim() {
            "huber" => Ok(Loss::Huber(k)),
            "cauchy" => Ok(Loss::Cauchy(k)),
            _ => Err(err("unknown loss; expected huber or cauchy")),
        }
    }
}

impl std::fmt::Display for Loss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Loss::None => f.write_str("none"),
            Loss::Huber(k) => write!(f, "huber:{k}"),
            Loss::Cauchy(k) => write!(f, "cauchy:{k}"),
        }
    }
}

impl Loss {
    /// The threshold `k`, if the loss is robust.
    pub fn threshold(&self) -> Option<f64> {
        match *self {
            Loss::None => None,
            Loss::Huber(k) | Loss::Cauchy(k) => Some(k),
        }
    }

    /// `(ρ(s), ρ'(s))` for `s = u²`.
    #[inline]
    pub fn rho(&self, s: f64) -> (f64, f64) {
        match *self {
            Loss::None => (s, 1.0),
            Loss::Huber(k) => {
                if s <= k * k {
                    (s, 1.0)
                } else {
                    let u = s.sqrt();
                    (2.0 * k * u - k * k, k / u)
                }
            }
            Loss::Cauchy(k) => {
                let k2 = k * k;
                (k2 * (s / k2).ln_1p(), 1.0 / (1.0 + s / k2))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ρ'` is the derivative of `ρ` (central differences) and `ρ(s) ≈ s` for small `s`.
    #[test]
    fn weights_are_derivatives() {
        for loss in [Loss::None, Loss::Huber(1.5), Loss::Cauchy(2.0)] {
            for s in [0.01, 0.5, 1.0, 3.0, 10.0, 400.0] {
                let h = 1e-6 * s;
                let fd = (loss.rho(s + h).0 - loss.rho(s - h).0) / (2.0 * h);
                assert!((fd - loss.rho(s).1).abs() < 1e-7, "{loss:?} s={s}");
            }
            assert!((loss.rho(1e-8).0 - 1e-8).abs() < 1e-15);
        }
    }
}
