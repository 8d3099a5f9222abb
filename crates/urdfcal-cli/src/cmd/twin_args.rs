//! The options of the digital twin (`--scenario paper-experiment`) and the tracker frame
//! (every scenario), shared by `simulate`, `demo` and `study` through `SimArgs`.

use crate::common::{CliError, CliResult};
use nalgebra::Vector3;
use urdfcal::sim::twin::{Effect, TwinOptions, DEFAULT_TRACKER_FRAME};

/// Twin and tracker-frame options.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct TwinArgs {
    /// The measurement (tracker) frame in the robot's base frame: position X,Y,Z
    /// (metres) and rpy R,P,Y (radians, URDF convention). Every scenario; default
    /// identity, for paper-experiment the twin's registration residual (README).
    #[arg(long, value_name = "X,Y,Z,R,P,Y", value_parser = parse_frame, allow_hyphen_values = true)]
    pub tracker_frame: Option<[f64; 6]>,
    /// paper-experiment: the effects switched on, `all`, `none` or a comma list of
    /// compliance, backlash, quantisation, jitter, tracker-noise. Default all.
    #[arg(long, value_name = "LIST")]
    pub effects: Option<String>,
    /// paper-experiment: effects switched off (a comma list as for --effects), applied
    /// after --effects, e.g. `--without backlash,jitter`.
    #[arg(long, value_name = "LIST")]
    pub without: Option<String>,
    /// paper-experiment: factor on every joint compliance (default 1).
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub compliance_scale: Option<f64>,
    /// paper-experiment: factor on every joint's backlash (default 1).
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub backlash_scale: Option<f64>,
    /// paper-experiment: factor on every joint's jitter σ (default 1).
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub jitter_scale: Option<f64>,
}

/// Six finite numbers separated by commas.
fn parse_frame(s: &str) -> Result<[f64; 6], String> {
    let v: [f64; 6] = crate::common::parse_numbers(s, "six numbers X,Y,Z,R,P,Y (metres, radians)")?;
    if let Some(x) = v[..3].iter().find(|x| x.abs() > crate::checks::MAX_COORD_M) {
        return Err(format!(
            "position {x} m is beyond the plausibility limit of {} m",
            crate::checks::MAX_COORD_M
        ));
    }
    Ok(v)
}

fn parse_effects(flag: &str, s: &str) -> CliResult<Vec<Effect>> {
    let t = s.trim().to_ascii_lowercase();
    if t == "all" {
        return Ok(Effect::ALL.to_vec());
    }
    if t == "none" || t.is_empty() {
        return Ok(vec![]);
    }
    s.split(',')
        .map(|p| {
            p.parse::<Effect>().map_err(|e| {
                CliError::with_hint(
                    format!("{flag}: {e}"),
                    "give all, none, or a comma list, e.g. --effects compliance,tracker-noise",
                )
            })
        })
        .collect()
}

impl TwinArgs {
    /// Whether any twin-only option was given.
    pub fn any_twin_option(&self) -> Option<&'static str> {
        [
            (self.effects.is_some(), "--effects"),
            (self.without.is_some(), "--without"),
            (self.compliance_scale.is_some(), "--compliance-scale"),
            (self.backlash_scale.is_some(), "--backlash-scale"),
            (self.jitter_scale.is_some(), "--jitter-scale"),
        ]
        .into_iter()
        .find_map(|(given, name)| given.then_some(name))
    }

    /// The twin's options, checked.
    pub fn twin_options(&self) -> CliResult<TwinOptions> {
        let mut t = TwinOptions::default();
        if let Some(e) = &self.effects {
            t.effects = parse_effects("--effects", e)?;
        }
        if let Some(w) = &self.without {
            let off = parse_effects("--without", w)?;
            t.effects.retain(|e| !off.contains(e));
        }
        t.effects.sort();
        t.effects.dedup();
        for (name, v) in [
            ("--compliance-scale", self.compliance_scale),
            ("--backlash-scale", self.backlash_scale),
            ("--jitter-scale", self.jitter_scale),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                    return Err(CliError::with_hint(
                        format!("{name} must be a number in [0, 100], got {v}"),
                        format!("{name} multiplies the twin's default magnitudes (1 = as tuned)"),
                    ));
                }
            }
        }
        let s = |v: Option<f64>| v.unwrap_or(1.0);
        t.compliance = t.compliance.map(|c| c * s(self.compliance_scale));
        t.backlash_rad = t.backlash_rad.map(|c| c * s(self.backlash_scale));
        t.jitter_rad = t.jitter_rad.map(|c| c * s(self.jitter_scale));
        Ok(t)
    }

    /// The tracker frame `(xyz, rpy)` for a scenario: the flag's, else identity, or the
    /// twin's default for paper-experiment.
    pub fn tracker_frame(&self, twin: bool) -> (Vector3<f64>, Vector3<f64>) {
        let f = self.tracker_frame.unwrap_or(if twin {
            DEFAULT_TRACKER_FRAME
        } else {
            [0.0; 6]
        });
        (
            Vector3::new(f[0], f[1], f[2]),
            Vector3::new(f[3], f[4], f[5]),
        )
    }
}
