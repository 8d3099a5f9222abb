//! What the user says about the model of the nonlinear fit: weak parameters, names to
//! fix or free, priors, and cross-validated model selection.
//!
//! **Weak parameters** ([`WeakRule`]). After the first LM solution (see
//! [`crate::calibrate::nonlinear`]) the standard error `s_k` of each estimated
//! parameter is computed with the a-posteriori σ (the stated σ times the fit's
//! residual scale `s`, capped at `3 ×` the stated σ: a larger `s` says the model
//! misfits, which fixing parameters does not cure; the stated σ with `sigma_fixed`). A
//! parameter is *weak* when
//!
//! ```text
//! s_k > factor · scale_unit,   factor = 0.5, scale = 10 mm (lengths) or 20 mrad (angles)
//! ```
//!
//! i.e. when the data determine it no better than half the deviation a real robot's
//! parameter plausibly has (origins are off by millimetres, orientations by
//! milliradians; a parameter known to ±5 mm or ±10 mrad only follows the noise and
//! extrapolates badly). Weak parameters are fixed at nominal by default, one at a time
//! in [`crate::params::fix_order`] (the standard errors recomputed after each), and the
//! fit is repeated from nominal without them; [`WeakRule::keep`] (`--keep-weak`)
//! keeps them. The rule never fixes a parameter that has a prior ([`GroupPriors`]:
//! the prior regularises it) or that the user freed by name. On noise-free data the
//! a-posteriori σ is (numerically) zero and nothing is weak.
//!
//! **Names** (`--fix`, `--free`): parameter names as the [`crate::params::Registry`]
//! spells them (`left_w2.dphi.x`, `base.rz`, `tool.y`), or globs with `*` (any run of
//! characters) and `?` (one character). `fix` removes the matches from the candidates;
//! `free` adds them (whatever `groups` says) and exempts them from the weak rule. A
//! name or glob matching nothing is an error naming the option, with suggestions.
//!
//! **Priors** ([`GroupPriors`]): a standard deviation per group and unit
//! (`positions=5mm,orientations=10mrad,offsets=10mrad,base=20mm,base=20mrad,tool=5mm`).
//! Each estimated parameter `p_k` of such a group adds one residual row
//! `(p_k − nominal_k) / σ_prior` ([`crate::problem::ParamPriors`]), so LM finds the
//! maximum a posteriori estimate under independent Gaussian priors centred on the
//! nominal model; the statistical EKF uses the same σ as its `P0`.
//!
//! **Cross-validation** ([`CvOptions`], `--select cv[:K]`): see
//! [`crate::calibrate::select`].

use crate::params::{Group, Registry, Unit};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The rule that fixes weakly determined parameters (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WeakRule {
    /// Keep weak parameters (`--keep-weak`). Default `false`: fix them.
    pub keep: bool,
    /// A parameter is weak when its standard error exceeds `factor` times its unit's
    /// plausible deviation. Default `0.5`.
    pub factor: f64,
    /// Plausible deviation of a length (m). Default `0.01` (10 mm).
    pub scale_m: f64,
    /// Plausible deviation of an angle (rad). Default `0.02` (20 mrad).
    pub scale_rad: f64,
}

impl Default for WeakRule {
    fn default() -> Self {
        WeakRule {
            keep: false,
            factor: 0.5,
            scale_m: 0.01,
            scale_rad: 0.02,
        }
    }
}

impl WeakRule {
    /// The standard error above which a parameter of `unit` is weak. Compliances and
    /// the payload mass are never weak (infinite threshold): whether the data determine
    /// them is the bound of [`crate::calibrate::NonlinearOptions::max_std_compliance`].
    pub fn threshold(&self, unit: Unit) -> f64 {
        self.factor
            * match unit {
                Unit::Metre => self.scale_m,
                Unit::Radian => self.scale_rad,
                Unit::RadianPerNewtonMetre | Unit::MetrePerNewton | Unit::Kilogram => f64::INFINITY,
            }
    }
}

/// One prior: every parameter of `group` measured in `unit` gets σ `sigma`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GroupPrior {
    /// The group.
    pub group: Group,
    /// Which of its parameters (lengths or angles).
    pub unit: Unit,
    /// Prior standard deviation (m or rad).
    pub sigma: f64,
}

/// Priors per group (module docs). Parsed from `group=VALUEunit,...`, units `m`, `mm`,
/// `rad`, `mrad`, `deg`; the unit decides whether the lengths or the angles of the group
/// get it (`base=20mm,base=20mrad`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GroupPriors {
    /// The priors, one per (group, unit).
    pub entries: Vec<GroupPrior>,
}

impl GroupPriors {
    /// σ of the prior of a parameter of `group` in `unit`, if any.
    pub fn sigma(&self, group: Group, unit: Unit) -> Option<f64> {
        self.entries
            .iter()
            .find(|e| e.group == group && e.unit == unit)
            .map(|e| e.sigma)
    }

    /// Slots of `registry` among `slots` with a prior, each with its σ.
    pub fn for_slots(&self, registry: &Registry, slots: &[usize]) -> Vec<(usize, f64)> {
        slots
            .iter()
            .filter_map(|&i| {
                let p = &registry.params[i];
                self.sigma(p.group, p.unit).map(|s| (i, s))
            })
            .collect()
    }

    /// The groups named, in order, as `group=σ` with mm/mrad (for messages).
    pub fn describe(&self) -> String {
        self.entries
            .iter()
            .map(|e| match e.unit {
                Unit::Metre => format!("{} {} mm", e.group, fmt_num(e.sigma * 1e3)),
                Unit::Radian => format!("{} {} mrad", e.group, fmt_num(e.sigma * 1e3)),
                u => format!("{} {} {}", e.group, fmt_num(e.sigma), u.symbol()),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn fmt_num(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A prior specification that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ParsePriorError(pub String);

impl FromStr for GroupPriors {
    type Err = ParsePriorError;
    fn from_str(s: &str) -> Result<GroupPriors, ParsePriorError> {
        let mut out = GroupPriors::default();
        for item in s.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            let (g, v) = item.split_once('=').ok_or_else(|| {
                ParsePriorError(format!("'{item}' is not GROUP=VALUE (e.g. positions=5mm)"))
            })?;
            let group: Group = g
                .parse()
                .map_err(|e: crate::params::ParseGroupError| ParsePriorError(e.to_string()))?;
            let v = v.trim();
            // The unit is the trailing run of letters ("1e-3m": number "1e-3", unit "m").
            let split = v.trim_end_matches(|c: char| c.is_ascii_alphabetic()).len();
            if split == v.len() {
                return Err(ParsePriorError(format!(
                    "'{item}': the value needs a unit (m, mm, rad, mrad, deg)"
                )));
            }
            let (num, unit) = v.split_at(split);
            let x: f64 = num.trim().parse().map_err(|_| {
                ParsePriorError(format!("'{item}': '{}' is not a number", num.trim()))
            })?;
            let (unit, factor) = match unit.trim().to_ascii_lowercase().as_str() {
                "m" => (Unit::Metre, 1.0),
                "mm" => (Unit::Metre, 1e-3),
                "rad" => (Unit::Radian, 1.0),
                "mrad" => (Unit::Radian, 1e-3),
                "deg" => (Unit::Radian, std::f64::consts::PI / 180.0),
                u => {
                    return Err(ParsePriorError(format!(
                        "'{item}': unknown unit '{u}' (m, mm, rad, mrad, deg)"
                    )))
                }
            };
            let sigma = x * factor;
            if !(sigma.is_finite() && sigma > 0.0) {
                return Err(ParsePriorError(format!("'{item}': σ must be positive")));
            }
            let allowed = match group {
                Group::Positions | Group::Tool => unit == Unit::Metre,
                Group::Orientations => unit == Unit::Radian,
                Group::Offsets | Group::Base => true,
                Group::Compliance | Group::Payload => {
                    return Err(ParsePriorError(format!(
                        "'{item}': --prior takes geometric groups only (positions, \
                         orientations, offsets, base, tool), not {group}"
                    )))
                }
            };
            if !allowed {
                return Err(ParsePriorError(format!(
                    "'{item}': the {group} parameters are {}",
                    if unit == Unit::Metre {
                        "angles (use mrad, rad or deg)"
                    } else {
                        "lengths (use mm or m)"
                    }
                )));
            }
            out.entries
                .retain(|e| !(e.group == group && e.unit == unit));
            out.entries.push(GroupPrior { group, unit, sigma });
        }
        if out.entries.is_empty() {
            return Err(ParsePriorError(
                "no prior given (e.g. positions=5mm,orientations=10mrad)".into(),
            ));
        }
        Ok(out)
    }
}

/// Cross-validated model selection (`--select cv[:K]`; [`crate::calibrate::select`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CvOptions {
    /// Folds. Default 5.
    pub folds: usize,
    /// Seed of the fold assignment. Default 0.
    pub seed: u64,
}

impl Default for CvOptions {
    fn default() -> Self {
        CvOptions { folds: 5, seed: 0 }
    }
}

impl FromStr for CvOptions {
    type Err = ParsePriorError;
    /// `cv` or `cv:K` (`K ≥ 2`).
    fn from_str(s: &str) -> Result<CvOptions, ParsePriorError> {
        let t = s.trim().to_ascii_lowercase();
        let bad = || ParsePriorError(format!("'{s}': expected cv or cv:K with K ≥ 2 folds"));
        let folds = match t.as_str() {
            "cv" => 5,
            _ => t
                .strip_prefix("cv:")
                .and_then(|k| k.trim().parse::<usize>().ok())
                .ok_or_else(bad)?,
        };
        if folds < 2 {
            return Err(bad());
        }
        Ok(CvOptions { folds, seed: 0 })
    }
}

impl fmt::Display for CvOptions {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cv:{}", self.folds)
    }
}

/// Whether `name` matches `glob` (`*` any run, `?` one character; otherwise exact).
pub fn glob_match(glob: &str, name: &str) -> bool {
    let g: Vec<char> = glob.chars().collect();
    let n: Vec<char> = name.chars().collect();
    // Iterative matcher with backtracking on the last `*`.
    let (mut gi, mut ni) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while ni < n.len() {
        if gi < g.len() && (g[gi] == '?' || g[gi] == n[ni]) {
            gi += 1;
            ni += 1;
        } else if gi < g.len() && g[gi] == '*' {
            star = Some((gi, ni));
            gi += 1;
        } else if let Some((sg, sn)) = star {
            gi = sg + 1;
            ni = sn + 1;
            star = Some((sg, sn + 1));
        } else {
            return false;
        }
    }
    g[gi..].iter().all(|c| *c == '*')
}

/// Slots of `registry` matched by any of `patterns` (ascending), or an error naming
/// `option` (e.g. `--fix`) and the pattern that matches nothing, with suggestions.
pub fn resolve_names(
    registry: &Registry,
    patterns: &[String],
    option: &str,
) -> Result<Vec<usize>, String> {
    let mut out = Vec::new();
    for p in patterns.iter().map(|p| p.trim()).filter(|p| !p.is_empty()) {
        let hits: Vec<usize> = (0..registry.len())
            .filter(|&i| glob_match(p, &registry.params[i].name))
            .collect();
        if hits.is_empty() {
            let stem = p.trim_matches(|c| c == '*' || c == '?');
            let near = crate::names::suggest(stem, registry.params.iter().map(|q| q.name.as_str()));
            let hint = if near.is_empty() {
                "names as `urdfcal info` lists them, globs with * and ?".to_string()
            } else {
                format!("did you mean {}?", near.join(", "))
            };
            return Err(format!(
                "{option} {p}: no parameter of the chain matches\nhint: {hint}"
            ));
        }
        out.extend(hits);
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_match_runs_and_single_characters() {
        assert!(glob_match("left_w2.dphi.*", "left_w2.dphi.x"));
        assert!(!glob_match("left_w2.dphi.*", "left_w2.origin.x"));
        assert!(glob_match("left_?2.*", "left_w2.offset"));
        assert!(glob_match("*.offset", "left_s0.offset"));
        assert!(glob_match("tool.y", "tool.y"));
        assert!(!glob_match("tool.y", "tool.yy"));
        assert!(glob_match("*", ""));
        assert!(glob_match("a*b*c", "axxbyyc"));
        assert!(!glob_match("a*b*c", "axxbyy"));
    }

    #[test]
    fn priors_parse_units_and_refuse_nonsense() {
        let p: GroupPriors = "positions=5mm, orientations=10mrad,base=0.02m,base=1deg"
            .parse()
            .unwrap();
        assert_eq!(p.sigma(Group::Positions, Unit::Metre), Some(5e-3));
        assert_eq!(p.sigma(Group::Orientations, Unit::Radian), Some(1e-2));
        assert_eq!(p.sigma(Group::Base, Unit::Metre), Some(0.02));
        assert!((p.sigma(Group::Base, Unit::Radian).unwrap() - 1f64.to_radians()).abs() < 1e-15);
        assert_eq!(p.sigma(Group::Tool, Unit::Metre), None);
        for bad in [
            "positions=5",
            "positions=5mrad",
            "nope=5mm",
            "tool=-1mm",
            "x",
            "",
        ] {
            assert!(bad.parse::<GroupPriors>().is_err(), "{bad}");
        }
    }

    #[test]
    fn cv_spellings() {
        assert_eq!("cv".parse::<CvOptions>().unwrap().folds, 5);
        assert_eq!("CV:3".parse::<CvOptions>().unwrap().folds, 3);
        for bad in ["cv:1", "cv:x", "loo", "cv:"] {
            assert!(bad.parse::<CvOptions>().is_err(), "{bad}");
        }
    }
}
